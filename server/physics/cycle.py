"""The compiled passes of one step that need no Python between them, run as two calls.

``Stadium::step`` runs, for every player: the dash (``Player::applyDashEffect``), the command
countdowns, then (when the play mode moves the objects) the first part of ``MPObject::_inc``
(acceleration, committed angles, noise bounds), the noise and wind draws and the move; later,
after the ball and the collisions, ``updateStamina`` and ``resetState``. Each was its own
compiled pass with its own call, and the draws between them went through the Generator from
Python. Here :func:`move_players` runs the first group and :func:`end_step` the last, drawing
from the Generator's own state (:mod:`server.physics.draws`) exactly where and as often as
the separate passes asked the Generator: the same numbers in the same order. The passes are
the same functions, compiled into these two.

Why: at one player a step made eight kernel calls with some 130 arguments and three
Generator calls, which cost more than the passes' own work.
"""

from __future__ import annotations

import math

import numpy as np

from server.physics import commands as C
from server.physics.collisions import _accelerate_players, _noise_wind_move
from server.physics.compiled import njit
from server.physics.draws import fill, permutation
from server.physics.stamina import _dash_kernel, _dash_turn_kernel, _update_stamina_kernel
from server.physics.vecmath import DEG2RAD, RAD2DEG, bound, normalize_angle
from server.physics.world import (
    DISCARD,
    FOUL_CHARGED,
    GOALIE,
    KICK,
    KICK_FAULT,
    RED_CARD,
    STAND,
    TACKLE,
    TACKLE_FAULT,
    YELLOW_CARD,
)

__all__ = ["countdowns", "reset_state", "move_players", "end_step", "think_turns"]


@njit(cache=True)
def countdowns(kick_cycles, dash_cycles, tackle_cycles, foul_cycles, arm_timer):  # pragma: no cover
    """``Player::resetCommandFlags`` countdowns (kick and dash run down to -1, tackle and foul
    to 0) and ``Arm::incTime``, for every slot."""
    for s in range(kick_cycles.shape[0]):
        if kick_cycles[s] >= 0:
            kick_cycles[s] -= 1
        if dash_cycles[s] >= 0:
            dash_cycles[s] -= 1
        if tackle_cycles[s] > 0:
            tackle_cycles[s] -= 1
        if foul_cycles[s] > 0:
            foul_cycles[s] -= 1
        arm_timer[s] += 1


_KEEP = STAND | GOALIE | DISCARD | YELLOW_CARD | RED_CARD


@njit(cache=True)
def reset_state(state, shown_state, kick_cycles, tackle_cycles, foul_cycles):  # pragma: no cover
    """``Player::resetState``: the step's state bits are kept for the monitor (shown_state), then
    the transient ones are cleared unless their action still runs."""
    for s in range(state.shape[0]):
        shown_state[s] = state[s]
        keep = np.int64(_KEEP)  # an int64 for every pipeline (numba.pycc types a bare global as its literal)
        if kick_cycles[s] > 0:
            keep |= KICK | KICK_FAULT
        if tackle_cycles[s] > 0:
            keep |= TACKLE | TACKLE_FAULT
        if foul_cycles[s] > 0:
            keep |= FOUL_CHARGED
        state[s] &= keep


_TURN = C.TURN
_POINT_NONE = C.POINT_NONE
_ATTENTION_NONE = C.ATTENTION_NONE


@njit(cache=True)
def _body_kinds(active, kick_cycles, tackle_cycles, foul_cycles, sent, kind, counts):  # pragma: no cover
    """``Player::M_command_done`` / busy checks: the body command each slot executes (none for
    a disabled player or one busy with a tackle, a foul charge or a kick) into ``kind``; per
    (kind, side) counts into ``counts``; returns the bit set of kinds present."""
    counts[:] = 0
    present = 0
    half = active.shape[0] // 2
    for s in range(active.shape[0]):
        k = sent[s]
        if not active[s] or tackle_cycles[s] > 0 or foul_cycles[s] > 0 or kick_cycles[s] > 0:
            k = 0
        kind[s] = k
        present |= 1 << k
        counts[2 * k + (0 if s < half else 1)] += 1
    return present


@njit(cache=True)
def _turn_kernel(kind, moment, body, vel, ptype, body_next, turn_count, t_inertia, minmoment,
                 maxmoment, rand_l, rand_r, u):  # pragma: no cover
    """``Player::turn``: moment * (1 + drand(-rand, rand)) / (1 + inertia_moment * speed), from
    the uniform draws ``u`` (one per turning player with a nonzero rand, in slot order)."""
    half = kind.shape[0] // 2
    k = 0
    for s in range(kind.shape[0]):
        if kind[s] != _TURN:
            continue
        m = bound(moment[s], minmoment, maxmoment) * DEG2RAD
        speed = math.sqrt(vel[s, 0] * vel[s, 0] + vel[s, 1] * vel[s, 1])
        r = rand_l if s < half else rand_r
        noise = 0.0
        if 2.0 * r >= 1e-10:
            noise = -r + (r - -r) * u[k]
            k += 1
        inertia = t_inertia[ptype[s]]
        turned = body[s] * DEG2RAD + (1.0 + noise) * m / (1.0 + inertia * speed)
        body_next[s] = normalize_angle(turned) * RAD2DEG
        turn_count[s] += 1


@njit(cache=True)
def _turn_neck_kernel(active, moment, neck, neck_next, turn_neck_count, minneckmoment,
                      maxneckmoment, minneckang, maxneckang):  # pragma: no cover
    """``Player::turn_neck``: the neck angle plus the clamped moment, clamped to the neck range
    (angles in radians; NaN moment = no turn_neck sent)."""
    for s in range(active.shape[0]):
        if not active[s] or np.isnan(moment[s]):
            continue
        mom = bound(moment[s], minneckmoment, maxneckmoment) * DEG2RAD
        neck_next[s] = bound(neck[s] * DEG2RAD + mom, minneckang, maxneckang) * RAD2DEG
        turn_neck_count[s] += 1


@njit(cache=True)
def _minor_kinds(active, say, say_count, point, attention, focus_dist, view_width):  # pragma: no cover
    """Adds the accepted say messages to each enabled player's count, and tells whether any
    enabled player sent a pointto, attentionto, change_focus or change_view."""
    present = False
    for s in range(active.shape[0]):
        if not active[s]:
            continue
        say_count[s] += say[s]
        if (point[s] != _POINT_NONE or attention[s] != _ATTENTION_NONE
                or not np.isnan(focus_dist[s]) or view_width[s] >= 0):
            present = True
    return present


@njit(cache=True)
def move_players(st, move, active, kick_cycles, tackle_cycles, foul_cycles, leg_kind, leg_power,
                 leg_dir, body, body_next, neck, neck_next, ptype, pos, vel, accel, stamina,
                 effort, consumed_stamina, dash_count, dash_cycles, arm_timer, t_extra_stamina,
                 t_dash_power_rate, t_player_size, t_speed_max, t_decay, dash_k, accel_k,
                 count_consumed, wind_rand, wind_x, wind_y, wind_k, goal_width, omega, rand,
                 maxrnd, near, u):  # pragma: no cover
    """The dash (with its turning-noise draws), the countdowns and, when ``move``, the players'
    ``MPObject::_inc`` up to the goal posts (the draws: noise radii, noise directions, wind).
    ``dash_k``: stamina._dash_consts; ``accel_k``: collisions._accelerate_consts; ``u`` a
    scratch of at least 4 * 22 doubles. Returns (players that dashed, whether a player is near
    a goal post: those are left to the caller, flagged in ``near``)."""
    pmin, pmax, amin, amax, astep, use_step, back_rate, side_rate, slow_l, slow_r, prand, \
        prand_l, prand_r, tan = dash_k
    n_dash, n_draws = _dash_kernel(
        active, kick_cycles, tackle_cycles, foul_cycles, leg_kind, leg_power, leg_dir, body,
        ptype, vel, accel, pos, stamina, effort, consumed_stamina, dash_count, dash_cycles,
        t_extra_stamina, t_dash_power_rate, t_player_size, pmin, pmax, amin, amax, astep,
        use_step, back_rate, side_rate, slow_l, slow_r, prand, prand_l, prand_r, tan,
        count_consumed, omega, rand)
    if n_dash:
        fill(st, u, n_draws)
        _dash_turn_kernel(body, body_next, omega, rand, prand > 0.0, u[:n_draws])
    countdowns(kick_cycles, dash_cycles, tackle_cycles, foul_cycles, arm_timer)
    if not move:
        return n_dash, False
    a_max, a_slow_l, a_slow_r, a_prand, a_prand_l, a_prand_r, a_tan = accel_k
    n, n_noise = _accelerate_players(active, ptype, pos, vel, accel, body, body_next, neck,
                                     neck_next, t_speed_max, a_max, a_slow_l, a_slow_r, a_prand,
                                     a_prand_l, a_prand_r, a_tan, maxrnd)
    if n == 0:
        return n_dash, False
    # the order inc_players asked the Generator for them: every radius, every direction, wind
    u_r = u[:n_noise]
    u_a = u[n_noise:n_noise + n]
    if n_noise:
        fill(st, u_r, n_noise)
        fill(st, u_a, n)
    windy = wind_rand >= 1.0e-10
    u_w = u[n_noise + n:n_noise + 3 * n]
    if windy:
        fill(st, u_w, 2 * n)
    any_near = _noise_wind_move(active, ptype, pos, vel, accel, maxrnd, u_r, u_a, u_w,
                                n_noise > 0, wind_rand, wind_x, wind_y, wind_k, t_player_size,
                                t_decay, goal_width, near)
    return n_dash, any_near


@njit(cache=True)
def end_step(active, ptype, stamina, recovery, effort, capacity, hear_tm, hear_op, catch_ban,
             state, shown_state, kick_cycles, tackle_cycles, foul_cycles, t_effort_min,
             t_effort_max, t_stamina_inc_max, stamina_k):  # pragma: no cover
    """``updateStamina`` (with the hear capacity and catch ban) then ``resetState``."""
    smax, rdt, rmin, rdec, edt, edec, eit, einc, use_cap, hmax, hinc = stamina_k
    _update_stamina_kernel(active, ptype, stamina, recovery, effort, capacity, hear_tm, hear_op,
                           catch_ban, t_effort_min, t_effort_max, t_stamina_inc_max, smax, rdt,
                           rmin, rdec, edt, edec, eit, einc, use_cap, hmax, hinc)
    reset_state(state, shown_state, kick_cycles, tackle_cycles, foul_cycles)


@njit(cache=True)
def think_turns(st, present, kind, arg1, body, vel, ptype, body_next, turn_count, t_inertia,
                turn_k, counts, u, active, turn_neck_moment, neck, neck_next, turn_neck_count,
                neck_k, say, say_count, point, attention, focus_dist, view_width):  # pragma: no cover
    """The end of the think phase's commands: the turns (with their noise draws, one per turning
    player of a team with noise, in slot order), the neck turns, the say counts; returns
    whether a pointto, attentionto, change_focus or change_view is left for the caller."""
    if present & (1 << _TURN):
        minmoment, maxmoment, r_l, r_r = turn_k
        draws = (counts[2 * _TURN] if 2.0 * r_l >= 1e-10 else 0) + (
            counts[2 * _TURN + 1] if 2.0 * r_r >= 1e-10 else 0)
        fill(st, u, draws)
        _turn_kernel(kind, arg1, body, vel, ptype, body_next, turn_count, t_inertia, minmoment,
                     maxmoment, r_l, r_r, u[:draws])
    n0, n1, n2, n3 = neck_k
    _turn_neck_kernel(active, turn_neck_moment, neck, neck_next, turn_neck_count, n0, n1, n2, n3)
    return _minor_kinds(active, say, say_count, point, attention, focus_dist, view_width)


@njit(cache=True)
def think_commands(st, buf, shuffle, order, in_order, kick_cycles, tackle_cycles, foul_cycles,
                   sent, kind, arg1, body, vel, ptype, body_next, turn_count, t_inertia, turn_k,
                   counts, u, active, turn_neck_moment, neck, neck_next, turn_neck_count, neck_k,
                   say, say_count, point, attention, focus_dist, view_width):  # pragma: no cover
    """The think phase's commands up to what needs Python: the body kinds (busy players
    excepted), the serving order's shuffle (``shuffle``: numpy's ``permutation`` into
    ``order``), and, unless a kind of ``in_order`` (move, catch, tackle, kick) is present,
    :func:`think_turns` (whose arguments after ``present`` are this one's after ``sent``).
    Returns (the kinds present, whether minor commands are left, whether the turns ran)."""
    present = _body_kinds(active, kick_cycles, tackle_cycles, foul_cycles, sent, kind, counts)
    if shuffle:
        permutation(st, buf, order.shape[0], order)
    if present & in_order:
        return present, False, False
    minor = think_turns(st, present, kind, arg1, body, vel, ptype, body_next, turn_count,
                        t_inertia, turn_k, counts, u, active, turn_neck_moment, neck, neck_next,
                        turn_neck_count, neck_k, say, say_count, point, attention, focus_dist,
                        view_width)
    return present, minor, True
