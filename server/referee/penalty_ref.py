"""rcssserver 19's PenaltyRef: the penalty shoot-out after a drawn match (penalty_shoot_outs).

When normal and extra time end level, the referee picks a goal at random
(``penalty_onfield_l/r``) and a first taker, and the teams alternate: penalty_setup (the taker
near the ball on the penalty spot, pen_dist_x from the goal; team-mates in the centre circle;
the defending goalie on its line), penalty_ready, penalty_taken (the kick), then
penalty_score or penalty_miss.  Each phase has its wait (pen_setup_wait, pen_ready_wait,
pen_taken_wait, pen_before_setup_wait); with pen_coach_moves_players the referee puts
misplaced players right, else a misplacement is a penalty_foul.  After pen_nr_kicks each (and
up to pen_max_extra_kicks more, sudden death) the winner is announced (penalty_winner_l/r,
penalty_draw or a coin toss with pen_random_winner) and time is over.

Per-team penalty counts live in ``Referee.penalty`` (points, taken, won), which the logs and
the monitors' team records show.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from server.physics.world import (
    LEFT,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RIGHT,
    TEAM_SIZE,
)
from server.referee.foul_ref import FoulRef
from server.referee.geometry import (
    KICK_OFF_CLEAR_DISTANCE,
    NEUTRAL,
    PENALTY_AREA_WIDTH,
    circle_contains,
    circle_nearest_edge,
    extra_half_time_cycles,
    half_time_cycles,
    in_penalty_area,
    is_penalty_shoot_out,
    sign,
)
from server.referee.rule import (
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee




def _m(base: str, s: int) -> str:
    return f"{base}_{'l' if s == LEFT else 'r'}"


class PenaltyRef(Rule):
    """See the module docstring."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.timer = -1
        self.nr_taken = 0
        self.taker_side: int = LEFT
        self.pen_side: int = LEFT
        self.last_taker: int | None = None
        self.prev_ball = (0.0, 0.0)
        self.timeover = False
        self.started = False
        self.taken: list[set[int]] = [set(), set()]
        ref.penalty = [[0, 0, False], [0, 0, False]]

    # -------------------------------------------------------------- hooks
    def analyse(self) -> None:
        self._start()
        self._analyse()
        self.prev_ball = self.ref.ball()

    def _start(self) -> None:
        sp = self.sp
        ref = self.ref
        w = ref.world
        if self.started or not sp.penalty_shoot_outs or self.mode == "before_kick_off":
            return
        if w.score[0] != w.score[1]:
            return
        half = half_time_cycles(sp)
        total = half * int(sp.nr_normal_halfs) + extra_half_time_cycles(sp) * int(sp.nr_extra_halfs)
        if int(sp.half_time) < 0:
            if int(sp.nr_normal_halfs) + int(sp.nr_extra_halfs) != 0:
                return
        elif w.time < total:
            return
        rng = ref.host.rng
        self.pen_side = LEFT if rng.random() < 0.5 else RIGHT
        ref.clear_ball_catcher()
        ref.say("penalty_onfield_" + ("l" if self.pen_side == LEFT else "r"))
        self.taker_side = LEFT if rng.random() < 0.5 else RIGHT
        other = 1 - self.pen_side
        for s in ref.enabled_slots():
            if side(s) == other and w.goalie[s]:
                ref.move_player_to(s, (-sign(self.pen_side) * (PITCH_LENGTH / 2 - 10), 10.0))
        self._init()
        self.started = True

    def _analyse(self) -> None:
        ref = self.ref
        pm = self.mode
        if not is_penalty_shoot_out(pm):
            return
        if self.timeover:
            ref.change_play_mode("time_over")
            return
        ok_l, ok_r = self._check(LEFT), self._check(RIGHT)
        moves = bool(self.sp.pen_coach_moves_players)
        if moves and pm.startswith(("penalty_ready", "penalty_taken")):
            if not ok_l:
                self._place_all(LEFT)
            if not ok_r:
                self._place_all(RIGHT)
            ok_l = ok_r = True
        if self.timer == 0:
            self._timeout(ok_l, ok_r)
        elif self.timer > 0:
            self._tick(ok_l, ok_r)

    def _timeout(self, ok_l: bool, ok_r: bool) -> None:
        pm = self.mode
        if self.sp.pen_coach_moves_players and pm.startswith("penalty_setup"):
            if not ok_l:
                self._place_all(LEFT)
            if not ok_r:
                self._place_all(RIGHT)
            ok_l = ok_r = True
        if pm.startswith(("penalty_miss", "penalty_score")):
            self._init()
        elif ok_l and ok_r:
            if pm.startswith("penalty_setup"):
                self.ref.change_play_mode(_m("penalty_ready", LEFT if pm.endswith("_l") else RIGHT))
            elif pm.startswith(("penalty_taken", "penalty_ready")):
                self._miss(LEFT if pm.endswith("_l") else RIGHT)
        else:
            taker_ok = ok_l if self.taker_side == LEFT else ok_r
            self._foul(1 - self.taker_side if taker_ok else self.taker_side)

    def _tick(self, ok_l: bool, ok_r: bool) -> None:
        ref = self.ref
        pm = self.mode
        self.timer -= 1
        if pm.startswith(("penalty_miss", "penalty_score")):
            ref.place_ball(None, self.taker_side, ref.ball())
            return
        if ok_l and ok_r:
            bx, by = ref.ball()
            bs = float(self.sp.ball_size)
            if ref.cross_goal_line(self.pen_side, self.prev_ball):
                if pm.startswith("penalty_taken"):
                    self._score(LEFT if pm.endswith("_l") else RIGHT)
                ref.place_ball(None, self.pen_side, ref.ball())
            elif abs(bx) > PITCH_LENGTH * 0.5 + bs or abs(by) > PITCH_WIDTH * 0.5 + bs:
                ref.place_ball(None, self.pen_side, ref.ball())
                if pm.startswith("penalty_taken"):
                    self._miss(LEFT if pm.endswith("_l") else RIGHT)
        elif pm.startswith(("penalty_ready", "penalty_taken")):
            if self.sp.pen_coach_moves_players:
                if not ok_l:
                    self._place_all(LEFT)
                if not ok_r:
                    self._place_all(RIGHT)
            else:
                taker_ok = ok_l if self.taker_side == LEFT else ok_r
                self._foul(1 - self.taker_side if taker_ok else self.taker_side)

    def ball_caught(self, slot: int) -> None:
        ref = self.ref
        pm = self.mode
        if not is_penalty_shoot_out(pm):
            return
        if pm.startswith("penalty_taken"):
            if side(slot) == self.taker_side:
                self._foul(self.taker_side)
            elif not in_penalty_area(self.pen_side, ref.ball(), float(self.sp.ball_size)):
                self._foul(1 - self.taker_side)
            else:
                self._miss(self.taker_side)
        elif pm.startswith("penalty_ready"):
            self._foul(side(slot))
        ref.place_ball(None, NEUTRAL, ref.ball())

    def ball_punched(self, slot: int) -> None:
        self.ball_caught(slot)

    def kick_taken(self, slot: int, accel_r: float) -> None:
        ref = self.ref
        pm = self.mode
        w = ref.world
        if not is_penalty_shoot_out(pm):
            return
        unum = slot % TEAM_SIZE + 1
        if w.ball_catcher >= 0:
            pass
        elif pm.startswith("penalty_setup"):
            self._foul(side(slot))
        elif (not self.sp.pen_allow_mult_kicks and pm.startswith("penalty_taken")
              and side(slot) == self.taker_side):
            self._foul(self.taker_side)
        elif pm.startswith(("penalty_ready", "penalty_taken")):
            if (pm.startswith("penalty_ready") and side(slot) == self.taker_side
                    and unum in self.taken[self.taker_side]):
                self._foul(self.taker_side)
            elif (self.last_taker is not None and side(self.last_taker) == self.taker_side
                  and self.last_taker != slot):
                self._foul(self.taker_side)
            elif side(slot) != self.taker_side and not w.goalie[slot]:
                self._foul(1 - self.taker_side)
            else:
                self.last_taker = slot
        pm = self.mode
        if pm.startswith("penalty_ready"):
            s = LEFT if pm.endswith("_l") else RIGHT
            self.taken[s].add(unum)
            if len(self.taken[s]) == TEAM_SIZE:
                self.taken[s].clear()
            ref.change_play_mode(_m("penalty_taken", s))
        elif not pm.startswith("penalty_taken"):
            ref.place_ball(None, self.pen_side, ref.ball())

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        pm = self.mode
        if not is_penalty_shoot_out(pm) or pm.startswith(("penalty_miss", "penalty_score")):
            return

        charge, yellow, red = FoulRef(self.ref)._check_foul(slot, foul)
        if charge or yellow or red:
            self._foul(self.taker_side if side(slot) == self.taker_side else 1 - self.taker_side)
        else:
            self.kick_taken(slot, accel_r)

    def play_mode_change(self, mode: str) -> None:
        if not is_penalty_shoot_out(self.mode):
            return
        sp = self.sp
        if mode.startswith("penalty_setup"):
            self.last_taker = None
            self.timer = int(sp.pen_setup_wait)
        elif mode.startswith("penalty_ready"):
            self.last_taker = None
            self.timer = int(sp.pen_ready_wait)
        elif mode.startswith("penalty_taken"):
            self.timer = int(sp.pen_taken_wait)
        elif mode.startswith(("penalty_miss", "penalty_score")):
            self.last_taker = None
            self.timer = int(sp.pen_before_setup_wait)
        else:
            self.last_taker = None

    # -------------------------------------------------------------- outcomes
    def _init(self) -> None:
        self.taker_side = 1 - self.taker_side
        x = -sign(self.pen_side) * (PITCH_LENGTH / 2 - float(self.sp.pen_dist_x))
        self.ref.place_ball(_m("penalty_setup", self.taker_side), NEUTRAL, (x, 0.0))

    def _record(self, s: int, scored: bool) -> None:
        if self.ref.team_enabled(s):
            self.ref.penalty[s][1] += 1
            if scored:
                self.ref.penalty[s][0] += 1

    def _score(self, s: int) -> None:
        self.ref.change_play_mode(_m("penalty_score", s))
        self._record(s, True)
        self.nr_taken += 1
        self._check_score()

    def _miss(self, s: int) -> None:
        self.ref.change_play_mode(_m("penalty_miss", s))
        self.nr_taken += 1
        self._record(s, False)
        self._check_score()

    def _foul(self, s: int) -> None:
        self.ref.say("penalty_foul_" + ("l" if s == LEFT else "r"))
        if s == self.taker_side:
            self._miss(s)
        else:
            self._score(1 - s)

    def _check_score(self) -> None:
        ref = self.ref
        sp = self.sp
        pl, pr = ref.penalty[LEFT][0], ref.penalty[RIGHT][0]
        kicks, extra = int(sp.pen_nr_kicks), int(sp.pen_max_extra_kicks)
        n = self.nr_taken
        if n > 2 * (extra + kicks):
            if sp.pen_random_winner:
                win = LEFT if ref.host.rng.random() < 0.5 else RIGHT
                ref.say("penalty_winner_" + ("l" if win == LEFT else "r"))
                ref.penalty[win][2] = True
            else:
                ref.say("penalty_draw")
            self.timeover = True
        elif n > 2 * kicks:
            if n % 2 == 0 and pl != pr:
                ref.say("penalty_winner_l" if pl > pr else "penalty_winner_r")
                self.timeover = True
        else:
            left = kicks - n // 2
            max_l, max_r = pl + left, pr + left
            if n % 2 == 1:
                if self.taker_side == LEFT:
                    max_l -= 1
                else:
                    max_r -= 1
            if max_l < pr:
                ref.say("penalty_winner_r")
                ref.change_play_mode("time_over")
            elif max_r < pl:
                ref.say("penalty_winner_l")
                self.timeover = True

    # -------------------------------------------------------------- positions
    def _check(self, s: int) -> bool:
        """PenaltyRef::penalty_check_players for side ``s``."""
        ref = self.ref
        w = ref.world
        pm = self.mode
        if pm.startswith(("penalty_miss", "penalty_score")):
            return True
        outside = 0
        outside_player: int | None = None
        goalie: int | None = None
        for p in ref.enabled_slots():
            if side(p) != s:
                continue
            if w.goalie[p]:
                goalie = p
                continue
            if not circle_contains((0.0, 0.0), KICK_OFF_CLEAR_DISTANCE - ref.size(p), ref.pos(p)):
                outside += 1
                outside_player = p
        if goalie is None:
            return False
        gx, gy = ref.pos(goalie)
        ok = True
        bx, by = ref.ball()
        if s == self.taker_side:
            if outside == 0:
                if pm.startswith("penalty_setup") and math.hypot(gx - bx, gy - by) <= 2.0:
                    outside_player = goalie
            elif abs(gx) < PITCH_LENGTH / 2.0 - 1.5 or abs(gy) < PENALTY_AREA_WIDTH / 2.0 - 1.5:
                ok = False
            elif outside > 1:
                ok = False
            elif pm.startswith("penalty_setup") and outside_player is not None:
                px, py = ref.pos(outside_player)
                if math.hypot(px - bx, py - by) > 2.0:
                    ok = False
        else:
            if not pm.startswith("penalty_taken"):
                if (abs(gx) < PITCH_LENGTH / 2.0 - float(self.sp.pen_max_goalie_dist_x)
                        or abs(gy) > float(self.sp.goal_width) * 0.5):
                    ok = False
            if outside != 0:
                ok = False
        if ok and outside_player is not None and pm == _m("penalty_setup", s):
            if outside_player % TEAM_SIZE + 1 in self.taken[s]:
                ok = False
        return ok

    def _place_all(self, s: int) -> None:
        if s == self.taker_side:
            self._place_takers()
        else:
            self._place_defenders()

    def _candidate(self) -> int | None:
        ref = self.ref
        w = ref.world
        best, goalie, best_d = None, None, math.inf
        bx, by = ref.ball()
        for p in ref.enabled_slots():
            if side(p) != self.taker_side or p % TEAM_SIZE + 1 in self.taken[self.taker_side]:
                continue
            if w.goalie[p]:
                goalie = p
                continue
            px, py = ref.pos(p)
            d = (px - bx) ** 2 + (py - by) ** 2
            if d < best_d:
                best, best_d = p, d
        return best if best is not None else goalie

    def _place_takers(self) -> None:
        ref = self.ref
        w = ref.world
        taken = self.mode.startswith("penalty_taken")
        taker = self.last_taker if self.last_taker is not None else self._candidate()
        gx = -sign(self.pen_side) * (PITCH_LENGTH / 2 + 2.0)
        for p in ref.enabled_slots():
            if side(p) != self.taker_side:
                continue
            pos = ref.pos(p)
            if p == taker:
                bx, by = ref.ball()
                if not taken and math.hypot(pos[0] - bx, pos[1] - by) > 2.0:
                    ref.move_player_to(p, circle_nearest_edge((bx, by), 2.0, pos))
            elif w.goalie[p]:
                c = (gx, 25.0 if pos[1] > 0.0 else -25.0)
                if not circle_contains(c, 2.0, pos):
                    ref.move_player_to(p, circle_nearest_edge(c, 2.0, pos))
            else:
                r = KICK_OFF_CLEAR_DISTANCE - ref.size(p)
                if not circle_contains((0.0, 0.0), r, pos):
                    ref.move_player_to(p, circle_nearest_edge((0.0, 0.0), r, pos))

    def _place_defenders(self) -> None:
        ref = self.ref
        w = ref.world
        taken = self.mode.startswith("penalty_taken")
        dist = float(self.sp.pen_max_goalie_dist_x)
        line = -PITCH_LENGTH / 2.0 + dist if self.pen_side == LEFT else PITCH_LENGTH / 2.0 - dist
        for p in ref.enabled_slots():
            if side(p) == self.taker_side:
                continue
            pos = ref.pos(p)
            if w.goalie[p]:
                if not taken:
                    if self.pen_side == LEFT and pos[0] - line > 0.0:
                        ref.move_player_to(p, (line - 1.5, 0.0))
                    elif self.pen_side == RIGHT and pos[0] - line < 0.0:
                        ref.move_player_to(p, (line + 1.5, 0.0))
            else:
                r = KICK_OFF_CLEAR_DISTANCE - ref.size(p)
                if not circle_contains((0.0, 0.0), r, pos):
                    ref.move_player_to(p, circle_nearest_edge((0.0, 0.0), r, pos))
