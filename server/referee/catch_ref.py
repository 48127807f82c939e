"""rcssserver 19's CatchRef: the goalie's catch, back passes and catch faults."""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.physics.world import (
    BACK_PASS,
    LEFT,
    RIGHT,
)
from server.referee.geometry import (
    Pos,
    in_penalty_area,
    is_penalty_shoot_out,
    mode_of,
    move_out_of_goal_area,
    move_out_of_penalty,
    truncate_to_pitch,
)
from server.referee.rule import (
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class CatchRef(Rule):
    """Goalie rules: a catch outside the penalty area is a catch_fault, a catch after a pass
    from a team-mate a back_pass; a good catch gives the goalie's free kick."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.last_back_passer: int | None = None
        self.before_last_back_passer: int | None = None
        self.last_back_passer_time = 0
        self.touched = [False, False]
        self.after_back_pass_time = 0
        self.after_catch_fault_time = 0

    def kick_taken(self, slot: int, accel_r: float) -> None:
        self.touched[side(slot)] = True
        if self.touched[0] and self.touched[1]:
            self.last_back_passer = self.before_last_back_passer = None
            return
        if self.last_back_passer != slot:
            self.before_last_back_passer = self.last_back_passer
            self.last_back_passer = slot
        self.last_back_passer_time = self.ref.world.time

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        self.kick_taken(slot, accel_r)

    def ball_touched(self, slot: int) -> None:
        self.touched[side(slot)] = True
        if self.touched[0] and self.touched[1]:
            self.last_back_passer = self.before_last_back_passer = None

    def _handling(self, slot: int) -> bool:
        """A catch or punch outside the goalie's penalty area: catch_fault."""
        pm = self.mode
        ball = self.ref.ball()
        if pm not in ("goal_l", "goal_r", "time_over") and not in_penalty_area(
                side(slot), ball, float(self.sp.ball_size)):
            self._call_catch_fault(side(slot), ball)
            return True
        return False

    def _keeper_after_opponent(self, slot: int) -> bool:
        lb, blb = self.last_back_passer, self.before_last_back_passer
        return lb == slot and blb is not None and side(blb) != side(slot)

    def ball_caught(self, slot: int) -> None:
        if is_penalty_shoot_out(self.mode) or self._handling(slot):
            return
        lb, blb = self.last_back_passer, self.before_last_back_passer
        if (self.sp.back_passes and self.mode not in ("goal_l", "goal_r", "time_over")
                and lb is not None and side(lb) == side(slot)):
            if self._keeper_after_opponent(slot):
                pass
            elif (self.ref.world.time == self.last_back_passer_time
                  and (blb is None or side(blb) != side(slot))):
                pass  # kick and catch in the same cycle
            else:
                self.ref.set_player_state(lb, BACK_PASS)
                self._call_back_pass(side(slot))
                return
        self.last_back_passer = self.before_last_back_passer = None
        self.ref.award_free_kick(side(slot), self.ref.ball())

    def ball_punched(self, slot: int) -> None:
        if is_penalty_shoot_out(self.mode) or self._handling(slot):
            return
        lb = self.last_back_passer
        if (self.mode not in ("goal_l", "goal_r", "time_over")
                and self.ref.world.time != self.last_back_passer_time
                and lb is not None and side(lb) == side(slot) and self.sp.back_passes):
            if not self._keeper_after_opponent(slot):
                self.ref.set_player_state(lb, BACK_PASS)
                self._call_back_pass(side(slot))
            return
        self.last_back_passer = self.before_last_back_passer = None

    def analyse(self) -> None:
        pm = self.mode
        ref = self.ref
        self.touched = [False, False]
        if is_penalty_shoot_out(pm):
            return
        if pm in ("back_pass_l", "back_pass_r"):
            fault = LEFT if pm.endswith("_l") else RIGHT
            self._after_stoppage("after_back_pass_time", fault,
                                 mode_of("indirect_free_kick", 1 - fault))
            return
        if pm in ("catch_fault_l", "catch_fault_r"):
            fault = LEFT if pm.endswith("_l") else RIGHT
            self._after_stoppage("after_catch_fault_time", fault, mode_of("free_kick", 1 - fault))
            return
        c = ref.world.ball_catcher
        if (c >= 0 and pm not in ("goal_l", "goal_r", "time_over")
                and not in_penalty_area(side(c), ref.ball(), float(self.sp.ball_size))):
            self._call_catch_fault(side(c), ref.ball())

    def play_mode_change(self, mode: str) -> None:
        if mode != "play_on":
            self.last_back_passer = self.before_last_back_passer = None
        # rcssserver tests the _l mode twice here, so only the left faults reset these
        if mode == "back_pass_l":
            self.ref.clear_ball_catcher()
            self.after_back_pass_time = 0
        elif mode == "catch_fault_l":
            self.ref.clear_ball_catcher()
            self.after_catch_fault_time = 0

    def _call_back_pass(self, fault_side: int) -> None:
        pos = move_out_of_goal_area(fault_side, truncate_to_pitch(self.ref.ball()))
        self.ref.clear_ball_catcher()
        self.ref.place_ball(mode_of("back_pass", fault_side), 1 - fault_side, pos)
        self.last_back_passer = None
        self.after_back_pass_time = 0

    def _call_catch_fault(self, fault_side: int, pos: Pos) -> None:
        pos = move_out_of_penalty(fault_side, truncate_to_pitch(pos))
        self.ref.clear_ball_catcher()
        self.ref.place_ball(mode_of("catch_fault", fault_side), 1 - fault_side, pos)
        self.after_catch_fault_time = 0
