"""The simulation step of rcssserver 19 as a pure function of (world, commands, rng).

``step(world, commands, rng[, params, player_types, referee])`` MUTATES ``world`` in place and returns
None.  It does, in rcssserver's order:

1. the think-phase commands (rcssserver runs them as datagrams arrive, before its step): moves,
   catches, tackles, kicks, turns, turn_necks, pointto, attentionto, change_focus, change_view,
   say counts.  A player busy with a tackle, a foul charge or a kick (``*_cycles``) ignores body
   commands, as rcssserver's ``M_command_done`` does.
2. ``Stadium::step``: the dashes (``applyLegsEffect``), the countdowns (``resetCommandFlags``),
   the arm's age; then by play mode: before_kick_off only commits angles and stops players;
   the "stopped" modes (goal_l, offside_r, foul_charge_l, ...) move objects but keep the time
   until the referee changes the mode; other modes move objects and advance ``time``;
   time_over only counts stoppage time.  Movement (``MPObject::_inc``): acceleration clamped to
   the max accel, velocity clamped to the max speed, angles committed, noise (uniform radius in
   [0, rand * |v|], uniform direction), wind, goal posts, ``pos += vel``, ``vel *= decay``;
   then collisions and the caught ball kept in front of its goalie.
3. stamina, recovery, effort and capacity (``updateStamina``), catch ban and hear capacity.

``params`` is a :class:`server.physics.params_view.PhysicsParams`, or a server-param object (then pass
``player_types``), or omitted: then ``world.params`` (set by ``new_world(sp, types)``);
``referee`` is optional: an object with any of ``kick_taken``,
``failed_kick_taken``, ``tackle_taken``, ``failed_tackle_taken``, ``ball_caught``,
``ball_punched``, ``ball_touched`` (each ``(world, slot, ...)``) and ``analyse(world)``, called
where rcssserver calls its referees.  Every such event is also appended to ``world.events``
(cleared at the start of each step) as a tuple ``(name, slot, ...)``.

Randomness comes only from ``rng``; with the same seed a run repeats bit for bit.  Because numpy
draws are vectorised the random stream is not rcssserver's; with every noise parameter at 0 the
numbers are rcssserver's (see tests/test_physics_trace.py).

Speed: the per-slot work (think-phase kinds, turn, turn_neck, dash, movement, collisions,
stamina, countdowns, state reset) runs in small numba kernels (``cache=True``), each mirroring
one rcssserver function; Python is left for what is rare or calls back (moves, catches, tackles,
kicks, goal posts, referee calls).  Draws are made between kernels with ``rng.random`` (the
doubles ``rng.uniform`` would scale), so the stream is what the vectorised numpy code drew
(tests/test_physics_kernels.py).  :func:`warm_up` compiles or loads the kernels; init_weather
calls it at server start.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from server.physics import commands as C
from server.physics.collisions import (
    _accelerate_consts,
    _move_consts,
    collisions,
    inc_ball,
    inc_players,
    post_players,
)
from server.physics.cycle import (
    _body_kinds,
    _minor_kinds,
    _turn_kernel,
    _turn_neck_kernel,
    end_step,
    move_players,
    think_commands,
    think_turns,
)
from server.physics.cycle import countdowns as _countdowns
from server.physics.cycle import reset_state as _reset_state
from server.physics.draws import buffer_view, state_view
from server.physics.kick import _notify, goalie_catch, kick, tackle
from server.physics.modes import MOVE_MODES, STOPPED_MOVING_MODES
from server.physics.params_view import PhysicsParams, ensure_params, team_noise
from server.physics.stamina import _dash_consts, _stamina_consts, apply_dash, update_stamina
from server.physics.vecmath import (
    DEG2RAD,
    RAD2DEG,
    c_cos,
    c_sin,
    normalize_rad,
)
from server.physics.world import (
    NUM_SLOTS,
    SIDE_SIGN,
    VIEW_HIGH,
    World,
    enable_player,
    recover_player,
)

__all__ = ["step", "apply_commands", "move_ball", "move_player", "recover", "PhysicsParams", "init_weather", "warm_up"]


# ------------------------------------------------------------------ think phase

def apply_commands(world: World, commands: C.Commands, rng: np.random.Generator,
                   params: PhysicsParams, referee: Any = None) -> None:
    """Run one think phase's commands (rcssserver runs them on arrival, before the step).

    Dashes are only recorded by rcssserver's legs at this point; :func:`step` applies them.
    With numpy's PCG64 Generator the compiled part runs as one call with its draws inside
    (:func:`server.physics.cycle.think_commands`), else as separate passes; the same
    numbers either way.
    """
    active = world.active
    kind = params.scratch_kind
    counts = params.scratch_counts
    st = state_view(rng)
    buf = buffer_view(rng) if st is not None else None
    order = commands.order
    if buf is None:
        present = _body_kinds(active, world.kick_cycles, world.tackle_cycles, world.foul_cycles,
                              commands.kind, kind, counts)
        if order is None:
            order = rng.permutation(NUM_SLOTS).tolist()
    else:
        present, minor, turned = think_commands(
            st, buf, order is None, params.scratch_order, _IN_ORDER_KINDS, world.kick_cycles,
            world.tackle_cycles, world.foul_cycles, commands.kind,
            *_turn_args(world, commands, params, world.body))
        if turned:
            _apply_minor(world, commands, params, active, minor)
            return
        if order is None:
            order = params.scratch_order.tolist()
    body = world.body
    if present & _IN_ORDER_KINDS:
        body = world.body.copy()  # the turns below use the body angles from before these
        body_rad = body * DEG2RAD
        kinds = kind.tolist()
        queued: dict[int, list[int]] = {C.MOVE: [], C.CATCH: [], C.TACKLE: [], C.KICK: []}
        for s in order:
            q = queued.get(kinds[s])
            if q is not None:
                q.append(s)
        # move (before kick-off / after a goal, or the catching goalie in its free kick)
        for s in queued[C.MOVE]:
            _player_move(world, params, s, commands.arg1[s], commands.arg2[s], rng, referee)
        for s in queued[C.CATCH]:
            goalie_catch(world, params, s, float(commands.arg1[s]), body_rad, rng, referee)
        for s in queued[C.TACKLE]:
            tackle(world, params, s, float(commands.arg1[s]), bool(commands.foul[s]), body_rad,
                   rng, referee)
        if queued[C.KICK]:
            k = np.array(queued[C.KICK], dtype=np.int64)
            kick(world, params, k, commands.arg1[k], commands.arg2[k], body_rad, rng, referee)
    if buf is not None:
        minor = think_turns(st, present, *_turn_args(world, commands, params, body))
        _apply_minor(world, commands, params, active, minor)
        return
    if present & (1 << C.TURN):
        minmoment, maxmoment, r_l, r_r = params.consts("turn", _turn_consts)
        draws = (counts[2 * C.TURN] if 2.0 * r_l >= 1e-10 else 0) + (
            counts[2 * C.TURN + 1] if 2.0 * r_r >= 1e-10 else 0)
        _turn_kernel(kind, commands.arg1, body, world.vel, world.ptype, world.body_next,
                     world.turn_count, params.t_inertia_moment, minmoment, maxmoment, r_l, r_r,
                     rng.random(draws) if draws else _EMPTY)
    _turn_neck_kernel(active, commands.turn_neck_moment, world.neck, world.neck_next,
                      world.turn_neck_count, *params.consts("turn_neck", _turn_neck_consts))
    _apply_minor(world, commands, params, active)


def _turn_args(world: World, commands: C.Commands, params: PhysicsParams,
               body: np.ndarray) -> tuple:
    """The arguments of :func:`server.physics.cycle.think_turns` after ``present`` (the turns
    read ``body``: the body angles from before the cycle's kicks, tackles and moves)."""
    return (params.scratch_kind, commands.arg1, body, world.vel, world.ptype, world.body_next,
            world.turn_count, params.t_inertia_moment, params.consts("turn", _turn_consts),
            params.scratch_counts, params.scratch_u, world.active, commands.turn_neck_moment,
            world.neck, world.neck_next, world.turn_neck_count,
            params.consts("turn_neck", _turn_neck_consts), commands.say, world.say_count,
            commands.point, commands.attention, commands.focus_moment_dist, commands.view_width)


def _turn_consts(sp: Any) -> tuple:
    """(minmoment, maxmoment, the left and right teams' turn noise) for _turn_kernel."""
    _tan, factor_l, factor_r = team_noise(sp)
    return (float(sp.minmoment), float(sp.maxmoment), float(sp.player_rand) * factor_l,
            float(sp.player_rand) * factor_r)


def _turn_neck_consts(sp: Any) -> tuple:
    return (float(sp.minneckmoment), float(sp.maxneckmoment), float(sp.minneckang) * DEG2RAD,
            float(sp.maxneckang) * DEG2RAD)


_EMPTY = np.zeros(0)
_IN_ORDER_KINDS = (1 << C.MOVE) | (1 << C.CATCH) | (1 << C.TACKLE) | (1 << C.KICK)


def _visible_angle(sp: Any, width: int, synch: bool) -> float:
    base = float(sp.visible_angle) * DEG2RAD
    if synch:
        return base * ((2.0, 4.0, 6.0)[width] / 3.0)
    return base * (0.5, 1.0, 2.0)[width]


def _apply_minor(world: World, commands: C.Commands, params: PhysicsParams,
                 active: np.ndarray, present: bool | None = None) -> None:
    """pointto, attentionto, change_focus, change_view and say counts (``present``: the say
    counts were added already, and whether any of the others was sent)."""
    sp = params.sp
    if present is None:
        present = _minor_kinds(active, commands.say, world.say_count, commands.point,
                               commands.attention, commands.focus_moment_dist,
                               commands.view_width)
    if not present:
        return
    for s in np.flatnonzero(active & (commands.point != C.POINT_NONE)):
        movable = world.arm_timer[s] >= int(sp.point_to_ban)
        if not movable:
            continue
        if commands.point[s] == C.POINT_OFF:
            world.arm_dest[s] = 0.0
            world.arm_timer[s] = int(sp.point_to_duration)
        else:
            ori = float(world.body[s] + world.neck[s]) * DEG2RAD
            d = float(commands.point_dist[s])
            a = float(commands.point_dir[s]) * DEG2RAD
            rx, ry = d * c_cos(a), d * c_sin(a)  # (pointto 10 inf) gives nan, as in C
            c, sn = c_cos(ori), c_sin(ori)
            world.arm_dest[s] = (world.pos[s, 0] + rx * c - ry * sn, world.pos[s, 1] + rx * sn + ry * c)
            world.arm_timer[s] = 0
        world.arm_count[s] += 1
    for s in np.flatnonzero(active & (commands.attention != C.ATTENTION_NONE)):
        target = int(commands.attention[s])
        if target == C.ATTENTION_OFF:
            world.focus_target[s] = -1
            world.focus_count[s] += 1
        elif target != s and 0 <= target < NUM_SLOTS and world.active[target]:
            world.focus_target[s] = target
            world.focus_count[s] += 1
    for s in np.flatnonzero(active & ~np.isnan(commands.focus_moment_dist)):
        half = _visible_angle(sp, int(world.view_width[s]), bool(world.synch_see[s])) * 0.5
        world.focus_dist[s] = min(max(world.focus_dist[s] + commands.focus_moment_dist[s], 0.0), 40.0)
        d = float(normalize_rad(world.focus_dir[s] * DEG2RAD + commands.focus_moment_dir[s] * DEG2RAD))
        world.focus_dir[s] = min(max(d, -half), half) * RAD2DEG
        world.change_focus_count[s] += 1
    for s in np.flatnonzero(active & (commands.view_width >= 0)):
        width, quality = int(commands.view_width[s]), int(commands.view_quality[s])
        synch = bool(world.synch_see[s])
        if quality >= 0:
            # rcssserver: a synch_see client may not choose low quality
            if synch and quality != VIEW_HIGH:
                continue
            world.view_width[s] = width
            world.view_quality[s] = quality
        else:
            world.view_width[s] = width
            world.view_quality[s] = VIEW_HIGH
            half = _visible_angle(sp, width, synch) * 0.5
            world.focus_dir[s] = min(max(world.focus_dir[s] * DEG2RAD, -half), half) * RAD2DEG
        world.change_view_count[s] += 1


def _player_move(world: World, params: PhysicsParams, s: int, x: float, y: float,
                 rng: np.random.Generator, referee: Any) -> None:
    """``Player::move``: only before kick-off, after a goal, or by the goalie holding the ball
    in its free kick (at most goalie_max_moves times)."""
    sp = params.sp
    side = SIDE_SIGN[s]
    if world.play_mode in MOVE_MODES:
        world.pos[s] = (x * side, y * side)
        collisions(world, params, rng, referee)
    elif world.play_mode in ("free_kick_l", "free_kick_r") and world.ball_catcher == s:
        gmm = int(sp.goalie_max_moves)
        if gmm < 0 or world.goalie_moves_since_catch[s] < gmm:
            world.pos[s] = (x * side, y * side)
            world.goalie_moves_since_catch[s] += 1
        else:
            world.events.append(("too_many_moves", s))
    else:
        return
    world.move_count[s] += 1


# ------------------------------------------------------------------ step

def step(world: World, commands: C.Commands | None, rng: np.random.Generator,
         params: PhysicsParams | Any = None, player_types: Sequence[Any] | None = None,
         referee: Any = None, *, move_objects: bool | None = None,
         commands_applied: bool = False) -> None:
    """Advance ``world`` by one simulation cycle in place (see the module docstring).

    With ``move_objects`` left at None the step is all of ``Stadium::step``, play-mode branch,
    ``time`` and ``stoppage_time`` included.  A caller that runs the play-mode branch itself
    passes ``move_objects=True/False``: then this does commands, dashes, countdowns, the
    movement (or, when False before kick-off, rcssserver's turnMovableObjects), stamina and
    state reset, and leaves ``time``, ``stoppage_time`` and the ball catcher to the caller.
    ``params`` defaults to ``world.params`` (set by ``new_world``). ``commands_applied`` says
    the caller ran :func:`apply_commands` already, at the end of the think phase (as
    rcssserver runs them on arrival, a ``see`` sent between the think phase and the step shows
    a goalie's catch or a player's move); the dashes are still applied here.
    """
    params = ensure_params(params, player_types, world)
    if commands is None:
        commands = C.Commands(order=list(range(NUM_SLOTS)))
    if not commands_applied:
        world.events = []
        apply_commands(world, commands, rng, params, referee)

    # Stadium::step: dashes, countdowns, arm age (then, when the objects move, the players'
    # move: in one compiled call with the draws when the Generator is numpy's PCG64)
    pm = world.play_mode
    if move_objects is not None:
        moving = bool(move_objects)
    else:
        moving = pm != "before_kick_off" and pm != "time_over"
    st = state_view(rng)
    moved: bool | None = None  # the players moved already (True: some wait for the posts)
    if st is None:
        apply_dash(world, params, commands.leg_kind, commands.leg_power, commands.leg_dir, rng)
        _countdowns(world.kick_cycles, world.dash_cycles, world.tackle_cycles,
                    world.foul_cycles, world.arm_timer)
    else:
        wind = world.wind_vector
        goal_width, wind_k = params.consts("move", _move_consts)
        _, moved = move_players(
            st, moving, world.active, world.kick_cycles, world.tackle_cycles, world.foul_cycles,
            commands.leg_kind, commands.leg_power, commands.leg_dir, world.body, world.body_next,
            world.neck, world.neck_next, world.ptype, world.pos, world.vel, world.accel,
            world.stamina, world.effort, world.consumed_stamina, world.dash_count,
            world.dash_cycles, world.arm_timer, params.t_extra_stamina, params.t_dash_power_rate,
            params.t_player_size, params.t_player_speed_max, params.t_player_decay,
            params.consts("dash", _dash_consts), params.consts("accelerate", _accelerate_consts),
            pm not in ("before_kick_off", "time_over"), float(world.wind_rand), float(wind[0]),
            float(wind[1]), wind_k, goal_width, params.scratch_omega, params.scratch_rand,
            params.scratch_maxrnd, params.scratch_near, params.scratch_u)

    if move_objects is not None:
        if move_objects:
            _move_objects(world, params, rng, referee, moved)
        elif pm == "before_kick_off":
            _turn_objects(world)
    elif pm == "before_kick_off":
        _turn_objects(world)
        world.stoppage_time += 1
        _notify(referee, "analyse", world)
    elif pm in STOPPED_MOVING_MODES:
        world.ball_catcher = -1
        _move_objects(world, params, rng, referee, moved)
        world.stoppage_time += 1
        _notify(referee, "analyse", world)
        if world.play_mode != pm:
            world.time += 1
            world.stoppage_time = 0
    elif pm != "time_over":
        _move_objects(world, params, rng, referee, moved)
        world.time += 1
        world.stoppage_time = 0
        _notify(referee, "analyse", world)
    else:
        world.stoppage_time += 1

    if st is None:
        update_stamina(world, params)
        _reset_state(world.state, world.shown_state, world.kick_cycles, world.tackle_cycles,
                     world.foul_cycles)
    else:
        end_step(world.active, world.ptype, world.stamina, world.recovery, world.effort,
                 world.capacity, world.hear_capacity_teammate, world.hear_capacity_opponent,
                 world.catch_ban, world.state, world.shown_state, world.kick_cycles,
                 world.tackle_cycles, world.foul_cycles, params.t_effort_min,
                 params.t_effort_max, params.t_stamina_inc_max,
                 params.consts("stamina", _stamina_consts))


def _turn_objects(world: World) -> None:
    """``Stadium::turnMovableObjects`` (before kick-off): commit angles, players stop."""
    world.body[:] = world.body_next
    world.neck[:] = world.neck_next
    world.vel[:] = 0.0
    world.accel[:] = 0.0


def _move_objects(world: World, params: PhysicsParams, rng: np.random.Generator,
                 referee: Any = None, moved: bool | None = None) -> None:
    """``Stadium::incMovableObjects``: every enabled player and the ball moves, then
    collisions, then a caught ball is put in front of its goalie. ``moved``: the players'
    compiled move ran already (:func:`server.physics.cycle.move_players`), and True leaves
    the players near a goal post to finish here."""
    if moved is None:
        inc_players(world, params, rng)
    elif moved:
        post_players(world, params, rng)
    inc_ball(world, params, rng)

    collisions(world, params, rng, referee)
    c = world.ball_catcher
    if c >= 0:
        r = params.t_player_size[world.ptype[c]] + float(params.sp.ball_size)
        a = world.body[c] * DEG2RAD
        world.ball_pos = world.pos[c] + np.array([r * math.cos(a), r * math.sin(a)])


# ------------------------------------------------------------------ trainer and setup

def init_weather(world: World, sp: Any, rng: np.random.Generator) -> None:
    """``Weather::init``: no wind (wind_none), a random wind (wind_random), or wind_force at
    wind_dir with wind_rand."""
    if int(sp.wind_none):
        world.wind_vector = np.zeros(2)
        world.wind_rand = 0.0
    elif int(sp.wind_random):
        r, a = rng.uniform(0.0, 100.0), rng.uniform(-np.pi, np.pi)
        world.wind_vector = np.array([r * math.cos(a), r * math.sin(a)])
        world.wind_rand = float(rng.uniform(0.0, 0.5))
    else:
        a = float(sp.wind_dir) * DEG2RAD
        f = float(sp.wind_force)
        world.wind_vector = np.array([f * math.cos(a), f * math.sin(a)])
        world.wind_rand = float(sp.wind_rand)
    if isinstance(world.params, PhysicsParams):
        warm_up(world.params)


def warm_up(params: PhysicsParams) -> None:
    """Compile (or load from numba's cache) the step's kernels now, on a throwaway world with
    its own Generator, rather than at the first cycle (a fresh install compiles for seconds).
    Called by :func:`init_weather`, which the server runs at start."""
    w = World()
    for s in range(NUM_SLOTS):
        enable_player(w, s, params.sp, params.types, goalie=s % 11 == 0)
        w.pos[s] = (0.3 * (s % 5), 0.3 * (s // 5))
    w.play_mode = "play_on"
    cmds = C.Commands(order=list(range(NUM_SLOTS)))
    for s in range(NUM_SLOTS):
        if s % 3 == 0:
            cmds.dash(s, 50.0, 10.0)
        elif s % 3 == 1:
            cmds.turn(s, 30.0)
        else:
            cmds.kick(s, 50.0, 10.0)
        cmds.turn_neck(s, 10.0)
    rng = np.random.default_rng(0)
    step(w, cmds, rng, params)
    step(w, None, rng, params)


def move_ball(world: World, x: float, y: float, vx: float = 0.0, vy: float = 0.0,
              *_unused: Any) -> None:
    """Trainer ``(move (ball) x y [dir vx vy])``: frees a caught ball, puts the ball there with
    that velocity and no acceleration.  rcssserver resolves no collision here (extra
    positional arguments, e.g. params and rng, are accepted and ignored)."""
    world.ball_catcher = -1
    world.ball_pos = np.array([float(x), float(y)])
    world.ball_vel = np.array([float(vx), float(vy)])
    world.ball_accel = np.zeros(2)


def move_player(world: World, slot: int, x: float, y: float, body: float | None = None,
                vel: tuple[float, float] | float | None = None,
                params: PhysicsParams | float | Any = None,
                player_types: Sequence[Any] | None = None,
                rng: np.random.Generator | None = None, referee: Any = None) -> None:
    """Trainer ``(move (player T U) x y [body [vx vy]])`` (``Stadium::movePlayer``): body in
    degrees (clamped to minmoment..maxmoment), velocity kept unless given; then collisions are
    resolved at once (a player put exactly on the ball is pushed off it in a random direction
    and gets a ball collision in its next sense_body).  ``move_player(world, slot, x, y, body,
    vx, vy)`` (velocity as two numbers, the world's own params) is accepted too."""
    if isinstance(vel, (int, float)) and isinstance(params, (int, float)):
        vel, params = (float(vel), float(params)), None
    params = ensure_params(params, player_types, world)
    sp = params.sp
    world.pos[slot] = (float(x), float(y))
    if body is not None:
        b = min(max(float(body), float(sp.minmoment)), float(sp.maxmoment)) * DEG2RAD
        world.body[slot] = b * RAD2DEG
    # Player::place sets the committed and the uncommitted body angle alike
    world.body_next[slot] = world.body[slot]
    if vel is not None:
        world.vel[slot] = (float(vel[0]), float(vel[1]))
    collisions(world, params, rng if rng is not None else np.random.default_rng(0), referee)


def recover(world: World, params: PhysicsParams | Any = None,
            player_types: Sequence[Any] | None = None) -> None:
    """Trainer ``(recover)``: stamina, recovery, effort, capacity and hear capacity of every
    enabled player back to full (``Player::recoverAll``)."""
    params = ensure_params(params, player_types, world)
    idx = np.flatnonzero(world.active)
    if idx.size:
        recover_player(world, idx, params.sp, params.types)
