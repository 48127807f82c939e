"""The referee: rcssserver 19's referees run in its order, plus the stadium's game-flow calls.

rcssserver keeps a list of referees (TimeRef, BallStuckRef, OffsideRef, FreeKickRef, TouchRef,
CatchRef, FoulRef, IllegalDefenseRef, KeepawayRef, PenaltyRef) and calls each, in that order,
when a kick, tackle, touch, catch or punch happens, when the play mode changes and after every
step (``analyse``).  :class:`Referee` is the object :func:`server.physics.step.step` is given: it
forwards each event to the rules, one module per rcssserver referee (``*_ref.py`` beside this one),
in rcssserver's order.

What rcssserver does in the stadium rather than in a referee is here too, because it must run
even when the rules are off: the ``goalie_catch_ball_l/r`` announcement of a catch, and
``Stadium::checkAutoMode`` (kick-off after ``kick_off_wait`` / ``connect_wait``, and the end of
the match ``game_over_wait`` cycles after time_over).  With ``server::coach=true`` and
``server::coach_w_referee=false`` rcssserver deletes every referee (``Stadium::init``): then
``rules`` is empty and only those stadium parts act.

The referee talks to the match through a *host* (the :class:`server.stadium.Stadium`): it reads
``world``, ``sp``, ``pparams``, ``rng``, ``players``, ``kick_off_side`` and calls
``change_play_mode``, ``referee_say``, ``kick_off`` and ``finalize``.  Geometry helpers and the
``award_*`` calls mirror rcssserver's ``Referee`` base class; positions are (x, y) tuples.  The
Stadium's own calls a monitor can make (dropBall, callFoul, discardPlayer, yellowCard,
redCard) are here as well.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from server.physics.collisions import collisions
from server.physics.world import (
    CARD_RED,
    CARD_YELLOW,
    DISCARD,
    GOAL_POST_RADIUS,
    LEFT,
    NUM_SLOTS,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RED_CARD,
    RIGHT,
    SLOT_SIDE,
    STAND,
    YELLOW_CARD,
    World,
    disable_player,
)
from server.referee.ball_stuck_ref import BallStuckRef
from server.referee.catch_ref import CatchRef
from server.referee.foul_ref import FoulRef
from server.referee.free_kick_ref import FreeKickRef
from server.referee.geometry import (
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    KICK_OFF_CLEAR_DISTANCE,
    NEUTRAL,
    PITCH_MARGIN,
    Pos,
    RArea,
    circle_contains,
    circle_nearest_edge,
    extra_half_time_cycles,
    half_time_cycles,
    in_penalty_area,
    is_penalty_shoot_out,
    mode_of,
    move_out_of_penalty,
    opp,
    sign,
    truncate_to_pitch,
)
from server.referee.illegal_defense_ref import IllegalDefenseRef
from server.referee.keepaway_ref import KeepawayRef
from server.referee.offside_ref import OffsideRef
from server.referee.penalty_ref import PenaltyRef
from server.referee.rule import (
    Rule,
)
from server.referee.time_ref import TimeRef
from server.referee.touch_ref import TouchRef

# ------------------------------------------------------------------ the referee

class Referee:
    """See the module docstring.  ``rules=False`` keeps only the stadium's own game flow."""

    def __init__(self, host: Any, rules: bool = True) -> None:
        self.host = host
        # per team: penalty shoot-out points, kicks taken, coin toss won (Team::M_pen_*)
        self.penalty: list[list[Any]] = [[0, 0, False], [0, 0, False]]
        self.rules: list[Any] = make_rules(self) if rules else []
        sp = host.sp
        self.kick_off_wait = max(0, int(sp.kick_off_wait))
        self.connect_wait = max(0, int(sp.connect_wait))
        self.game_over_wait = int(sp.game_over_wait)

    # -------------------------------------------------------------- accessors
    @property
    def world(self) -> World:
        return self.host.world

    @property
    def sp(self) -> Any:
        return self.host.sp

    @property
    def mode(self) -> str:
        return self.host.world.play_mode

    def ball(self) -> Pos:
        b = self.host.world.ball_pos
        return (float(b[0]), float(b[1]))

    def size(self, slot: int) -> float:
        return float(self.host.pparams.t_player_size[int(self.world.ptype[slot])])

    def pos(self, slot: int) -> Pos:
        p = self.world.pos[slot]
        return (float(p[0]), float(p[1]))

    def enabled_slots(self) -> list[int]:
        return [int(s) for s in np.flatnonzero(self.world.active)]

    def team_enabled(self, side: int) -> bool:
        return self.world.team_names[side] is not None

    # -------------------------------------------------------------- stadium calls
    def say(self, msg: str) -> None:
        self.host.referee_say(msg)

    def change_play_mode(self, mode: str) -> None:
        self.host.change_play_mode(mode)

    def clear_ball_catcher(self) -> None:
        self.world.ball_catcher = -1

    def place_ball(self, mode: str | None, side: int | None, pos: Pos) -> None:
        """Stadium::placeBall: ball at rest at ``pos``, kick-off side set, then the mode (never
        play_on/drop_ball during a penalty shoot-out)."""
        w = self.world
        w.ball_pos[:] = pos
        w.ball_vel[:] = 0.0
        w.ball_accel[:] = 0.0
        self.host.kick_off_side = side
        if mode is None:
            return
        if is_penalty_shoot_out(self.mode) and mode in ("play_on", "drop_ball"):
            return
        self.change_play_mode(mode)

    def move_player_to(self, slot: int, pos: Pos, stop: bool = False) -> None:
        """MPObject::moveTo (position only) or, with ``stop``, Player::place (at rest)."""
        self.world.pos[slot] = pos
        if stop:
            self.world.vel[slot] = 0.0
            self.world.accel[slot] = 0.0

    def collisions(self) -> None:
        collisions(self.world, self.host.pparams, self.host.rng, self)

    def place_players_in_field(self) -> None:
        """Stadium::placePlayersInField: nobody beyond the pitch margin."""
        fld = RArea.centred(0.0, 0.0, PITCH_LENGTH + PITCH_MARGIN * 2.0,
                            PITCH_WIDTH + PITCH_MARGIN * 2.0)
        for s in self.enabled_slots():
            p = self.pos(s)
            if not fld.contains(p):
                self.move_player_to(s, fld.nearest_edge(p))

    def set_player_state(self, slot: int, bit: int) -> None:
        if self.world.active[slot]:
            self.world.state[slot] |= bit

    def score(self, side: int) -> None:
        if self.team_enabled(side):
            self.world.score[side] += 1

    # -------------------------------------------------------------- Stadium's own calls
    def drop_ball(self, pos: Pos) -> None:
        """Stadium::dropBall (a monitor's dispfoul with no side)."""
        self.clear_ball_catcher()
        self.place_ball("drop_ball", NEUTRAL, truncate_to_pitch(pos))
        self.place_players_in_field()
        if not is_penalty_shoot_out(self.mode):
            self.change_play_mode("play_on")

    def call_foul(self, side: int, pos: Pos) -> None:
        """Stadium::callFoul: a free kick for ``side`` (a monitor's dispfoul)."""
        if is_penalty_shoot_out(self.mode):
            return
        self.say("foul_" + ("r" if side == LEFT else "l"))
        self.clear_ball_catcher()
        self.place_ball(mode_of("free_kick", side), side, truncate_to_pitch(pos))
        self.place_players_in_field()
        self.clear_ball_catcher()

    def discard_player(self, slot: int) -> None:
        """Player::discard: a standing player leaves the field (disable() clears DISCARD first, so
        the toggle always ends with it set)."""
        w = self.world
        if not w.active[slot] or not w.state[slot] & STAND:
            return
        keep = int(w.state[slot])
        disable_player(w, slot)
        w.state[slot] = (keep & (YELLOW_CARD | RED_CARD)) | DISCARD
        # Player::disable also closes the player's connection: a player sent off gets no more
        # messages and what it sends is not answered (not even a malformed command)
        client = self.host.players.get(slot)
        if client is not None:
            self.host._drop_client(client)

    def _card_name(self, slot: int) -> str:
        return f"{'l' if SLOT_SIDE[slot] == LEFT else 'r'}_{slot % 11 + 1}"

    def yellow_card(self, slot: int) -> None:
        """Stadium::yellowCard: a second yellow is also announced as a red card."""
        w = self.world
        if not w.active[slot]:
            return
        self.say(f"yellow_card_{self._card_name(slot)}")
        if w.state[slot] & YELLOW_CARD:
            self.say(f"red_card_{self._card_name(slot)}")
            self._send_off(slot)
        else:
            w.state[slot] |= YELLOW_CARD
            w.card[slot] = CARD_YELLOW

    def red_card(self, slot: int) -> None:
        if not self.world.active[slot]:
            return
        self.say(f"red_card_{self._card_name(slot)}")
        self._send_off(slot)

    def _send_off(self, slot: int) -> None:
        w = self.world
        self.discard_player(slot)
        w.state[slot] = (w.state[slot] & ~YELLOW_CARD) | RED_CARD
        w.card[slot] = CARD_RED

    def card(self, slot: int, kind: str) -> None:
        (self.yellow_card if kind == "yellow" else self.red_card)(slot)

    # -------------------------------------------------------------- awards (Referee::award*)
    def award_free_kick(self, side: int, pos: Pos) -> None:
        pos = move_out_of_penalty(opp(side), truncate_to_pitch(pos))
        self.place_ball(mode_of("free_kick", side), side, pos)

    def award_goal_kick(self, side: int, pos: Pos) -> None:
        y = GOAL_AREA_WIDTH * 0.5 if pos[1] > 0 else -GOAL_AREA_WIDTH * 0.5
        self.clear_ball_catcher()
        x = (-PITCH_LENGTH * 0.5 + GOAL_AREA_LENGTH if side == LEFT
             else PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH)
        self.place_ball(mode_of("goal_kick", side), side, (x, y))

    def award_drop_ball(self, pos: Pos) -> None:
        self.clear_ball_catcher()
        pos = move_out_of_penalty(NEUTRAL, truncate_to_pitch(pos))
        self.place_ball("drop_ball", NEUTRAL, pos)
        self.place_players_in_field()
        if not is_penalty_shoot_out(self.mode):
            self.change_play_mode("play_on")

    def award_kick_in(self, side: int, pos: Pos) -> None:
        self.clear_ball_catcher()
        self.place_ball(mode_of("kick_in", side), side, truncate_to_pitch(pos))

    def award_corner_kick(self, side: int, pos: Pos) -> None:
        self.clear_ball_catcher()
        m = float(self.sp.ckick_margin)
        y = PITCH_WIDTH * 0.5 - m if pos[1] > 0 else -PITCH_WIDTH * 0.5 + m
        x = PITCH_LENGTH * 0.5 - m if side == LEFT else -PITCH_LENGTH * 0.5 + m
        self.place_ball(mode_of("corner_kick", side), side, (x, y))

    # -------------------------------------------------------------- player placement
    def place_players_in_their_field(self) -> None:
        """Referee::placePlayersInTheirField (after a goal, at half time, kick-off offside)."""
        fld_l = RArea.centred(-PITCH_LENGTH / 4, 0.0, PITCH_LENGTH / 2, PITCH_WIDTH)
        fld_r = RArea.centred(PITCH_LENGTH / 4, 0.0, PITCH_LENGTH / 2, PITCH_WIDTH)
        kick_off_offside = bool(self.sp.forbid_kick_off_offside) and self.mode in (
            "kick_off_l", "kick_off_r")
        rng = self.host.rng
        for s in sorted(self.host.players):
            if not self.world.active[s]:
                continue
            side = int(SLOT_SIDE[s])
            p = self.pos(s)
            if side == LEFT and p[0] > 0:
                self.move_player_to(s, (-self.size(s), p[1]) if kick_off_offside
                                    else fld_l.randomize(rng))
            elif side == RIGHT and p[0] < 0:
                self.move_player_to(s, (self.size(s), p[1]) if kick_off_offside
                                    else fld_r.randomize(rng))
            if side != self.host.kick_off_side:
                r = KICK_OFF_CLEAR_DISTANCE + self.size(s)
                if circle_contains((0.0, 0.0), r, self.pos(s)):
                    self.move_player_to(s, circle_nearest_edge((0.0, 0.0), r, self.pos(s)))

    def clear_players_from_ball(self, side: int | None) -> None:
        """Referee::clearPlayersFromBall: the side's players out of the circle round the ball."""
        pm = self.mode
        ball = self.ball()
        bs = float(self.sp.ball_size)
        goal_area_clear = (
            pm in ("illegal_defense_l", "illegal_defense_r", "back_pass_l", "back_pass_r")
            or (pm in ("foul_charge_l", "foul_push_l") and in_penalty_area(LEFT, ball, bs))
            or (pm in ("foul_charge_r", "foul_push_r") and in_penalty_area(RIGHT, ball, bs)))
        clear_dist = GOAL_AREA_LENGTH if goal_area_clear else KICK_OFF_CLEAR_DISTANCE
        indirect = pm in ("back_pass_l", "back_pass_r", "foul_charge_l", "foul_charge_r",
                          "foul_push_l", "foul_push_r", "indirect_free_kick_l",
                          "indirect_free_kick_r")
        max_x = PITCH_LENGTH * 0.5 + PITCH_MARGIN
        max_y = PITCH_WIDTH * 0.5 + PITCH_MARGIN
        ball_at_corner = abs(ball[0]) > max_x - clear_dist and abs(ball[1]) > max_y - clear_dist
        for _ in range(10):
            exist = False
            ball = self.ball()
            for s in range(NUM_SLOTS):
                if not self.world.active[s]:
                    continue
                if side is not None and int(SLOT_SIDE[s]) != side:
                    continue
                p = self.pos(s)
                if indirect and abs(p[0]) >= PITCH_LENGTH * 0.5:
                    continue  # a defender may stand on the goal line
                r = clear_dist + self.size(s)
                if not circle_contains(ball, r, p):
                    continue
                nx, ny = circle_nearest_edge(ball, r + 1.0e-5, p)
                if ball_at_corner and abs(nx) > PITCH_LENGTH * 0.5 and abs(ny) > PITCH_WIDTH * 0.5:
                    nx, ny = 2 * ball[0] - nx, 2 * ball[1] - ny
                if indirect and abs(nx) > PITCH_LENGTH * 0.5:
                    tangent = (ny - ball[1]) / (nx - ball[0])
                    nx = PITCH_LENGTH * 0.5 * (1.0 if nx > 0.0 else -1.0)
                    ny = ball[1] + tangent * (nx - ball[0])
                if abs(nx) > max_x:
                    theta = math.acos(max(-1.0, min(1.0, (max_x - abs(ball[0])) / r)))
                    tmp_y = abs(r * math.sin(theta))
                    nx = -max_x if nx < 0.0 else max_x
                    ny = ball[1] + (-tmp_y - 1.0e-5 if ny < ball[1] else tmp_y + 1.0e-5)
                if abs(ny) > max_y:
                    theta = math.acos(max(-1.0, min(1.0, (max_y - abs(ball[1])) / r)))
                    tmp_x = abs(r * math.sin(theta))
                    nx = ball[0] + (-tmp_x - 1.0e-5 if nx < ball[0] else tmp_x + 1.0e-5)
                    ny = -max_y if ny < 0.0 else max_y
                if abs(nx) > max_x or abs(ny) > max_y:
                    nx, ny = 2 * ball[0] - nx, 2 * ball[1] - ny
                self.move_player_to(s, (nx, ny), stop=True)
                exist = True
            if not exist:
                break
            self.collisions()

    def cross_goal_line(self, side: int, prev: Pos) -> bool:
        """Referee::crossGoalLine: did the ball pass between ``side``'s posts this cycle?"""
        bx, by = self.ball()
        bs = float(self.sp.ball_size)
        half_goal = float(self.sp.goal_width) * 0.5 + GOAL_POST_RADIUS
        if prev[0] == bx or abs(bx) <= PITCH_LENGTH * 0.5 + bs:
            return False
        if abs(prev[0]) > PITCH_LENGTH * 0.5 + bs or sign(side) * bx >= 0:
            return False
        if abs(prev[1]) > half_goal and abs(prev[0]) > PITCH_LENGTH * 0.5:
            return False
        gradient = (by - prev[1]) / (bx - prev[0])
        offset = prev[1] - gradient * prev[0]
        x = (PITCH_LENGTH * 0.5 + bs) * -sign(side)
        return abs(gradient * x + offset) <= half_goal

    # -------------------------------------------------------------- events from the physics
    def kick_taken(self, world: World, slot: int, accel_r: float) -> None:
        for r in self.rules:
            r.kick_taken(slot, accel_r)

    def failed_kick_taken(self, world: World, slot: int) -> None:
        for r in self.rules:
            r.failed_kick_taken(slot)

    def tackle_taken(self, world: World, slot: int, accel_r: float, foul: bool) -> None:
        for r in self.rules:
            r.tackle_taken(slot, accel_r, foul)

    def failed_tackle_taken(self, world: World, slot: int, foul: bool) -> None:
        for r in self.rules:
            r.failed_tackle_taken(slot, foul)

    def ball_touched(self, world: World, slot: int) -> None:
        for r in self.rules:
            r.ball_touched(slot)

    def ball_caught(self, world: World, slot: int) -> None:
        """Stadium::ballCaught: announce it, then every referee's ballTouched and ballCaught
        (the caller sets ball_catcher afterwards when the mode is a free kick)."""
        if not is_penalty_shoot_out(self.mode):
            self.say("goalie_catch_ball_" + ("l" if SLOT_SIDE[slot] == LEFT else "r"))
        for r in self.rules:
            r.ball_touched(slot)
        for r in self.rules:
            r.ball_caught(slot)

    def ball_punched(self, world: World, slot: int) -> None:
        for r in self.rules:
            r.ball_touched(slot)
        for r in self.rules:
            r.ball_punched(slot)

    def analyse(self, world: World) -> None:
        for r in self.rules:
            r.analyse()

    def play_mode_change(self, mode: str) -> None:
        for r in self.rules:
            r.play_mode_change(mode)

    # -------------------------------------------------------------- Stadium::checkAutoMode
    def check_auto_mode(self, connected_players: int) -> None:
        """After each step: kick off after the waits, end the match after game_over_wait."""
        sp = self.sp
        if not sp.auto_mode:
            return
        w = self.world
        total = (half_time_cycles(sp) * int(sp.nr_normal_halfs)
                 + extra_half_time_cycles(sp) * int(sp.nr_extra_halfs))
        if w.play_mode == "before_kick_off" and w.time < total:
            # rcssserver prints each wait's line when it starts (its counter still full)
            if connected_players == NUM_SLOTS or w.time > 0:
                if self.kick_off_wait == int(sp.kick_off_wait):
                    self.host.log("Waiting to kick off")
                if self.kick_off_wait > 0:
                    self.kick_off_wait -= 1
            else:
                if self.connect_wait == int(sp.connect_wait):
                    self.host.log("Waiting for players to connect")
                if self.connect_wait > 0:
                    self.connect_wait -= 1
            if self.kick_off_wait <= 0 or self.connect_wait <= 0:
                self.host.kick_off()
        else:
            self.kick_off_wait = max(0, int(sp.kick_off_wait))
            self.connect_wait = max(0, int(sp.connect_wait))
        if w.play_mode == "time_over":
            if self.game_over_wait == int(sp.game_over_wait):
                self.host.log("Waiting after end of match")
            if self.game_over_wait > 0:
                self.game_over_wait -= 1
            if self.game_over_wait <= 0:
                self.host.finalize("Game Over. Exiting...")
        else:
            self.game_over_wait = int(sp.game_over_wait)


def make_rules(ref: Referee) -> list[Rule]:
    """rcssserver's Stadium constructor order."""
    return [TimeRef(ref), BallStuckRef(ref), OffsideRef(ref), FreeKickRef(ref), TouchRef(ref),
            CatchRef(ref), FoulRef(ref), IllegalDefenseRef(ref), KeepawayRef(ref),
            PenaltyRef(ref)]
