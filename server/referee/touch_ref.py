"""rcssserver 19's TouchRef: goals and the ball leaving the field."""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.physics.world import (
    LEFT,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RIGHT,
)
from server.referee.geometry import (
    Pos,
    half_time_cycles,
    is_penalty_shoot_out,
    mode_of,
)
from server.referee.rule import (
    AFTER_GOAL_WAIT,
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class TouchRef(Rule):
    """Goals (and the wait after them), corner kicks, goal kicks, kick-ins."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.last_touched: int | None = None
        self.last_touched_time = 0
        self.last_touched_accel_r = 0.0
        self.last_indirect_kicker: int | None = None
        self.indirect_mode = False
        self.after_goal_time = 0
        self.prev_ball_pos: Pos = (0.0, 0.0)

    def analyse(self) -> None:
        self._analyse()
        self.prev_ball_pos = self.ref.ball()

    def _analyse(self) -> None:
        pm = self.mode
        ref = self.ref
        if is_penalty_shoot_out(pm):
            return
        if pm in ("goal_l", "goal_r"):
            self.after_goal_time += 1
            if self.after_goal_time > AFTER_GOAL_WAIT:
                kick_side = RIGHT if pm == "goal_l" else LEFT
                ref.place_ball(mode_of("kick_off", kick_side), kick_side, (0.0, 0.0))
                ref.place_players_in_their_field()
            return
        if self._check_goal() or pm == "time_over":
            return
        bx, by = ref.ball()
        bs = float(self.sp.ball_size)
        if abs(bx) > PITCH_LENGTH * 0.5 + bs:
            touched = None if self.last_touched is None else side(self.last_touched)
            catcher = ref.world.ball_catcher
            if bx > PITCH_LENGTH * 0.5 + bs:
                if touched == RIGHT:
                    ref.award_corner_kick(LEFT, (bx, by))
                elif catcher < 0:
                    ref.award_goal_kick(RIGHT, (bx, by))
            elif bx < PITCH_LENGTH * 0.5 - bs:
                if touched == LEFT:
                    ref.award_corner_kick(RIGHT, (bx, by))
                elif catcher < 0:
                    ref.award_goal_kick(LEFT, (bx, by))
        elif abs(by) > PITCH_WIDTH * 0.5 + bs:
            if self.last_touched is None:
                ref.award_drop_ball((bx, by))
            else:
                ref.award_kick_in(1 - side(self.last_touched), (bx, by))

    def _touch(self, slot: int, accel_r: float) -> None:
        ref = self.ref
        if abs(ref.ball()[0]) > PITCH_LENGTH * 0.5 + float(self.sp.ball_size):
            return
        if (self.mode == "play_on" and self.last_indirect_kicker is not None
                and self.last_indirect_kicker != slot):
            self.last_indirect_kicker = None
            self.indirect_mode = False
        if self.indirect_mode:
            self.last_indirect_kicker = slot
        t = ref.world.time
        if self.last_touched_time == t and self.last_touched_accel_r <= accel_r:
            self.last_touched = slot
            self.last_touched_accel_r = accel_r
        elif self.last_touched_time < t:
            self.last_touched = slot
            self.last_touched_time = t
            self.last_touched_accel_r = accel_r

    def kick_taken(self, slot: int, accel_r: float) -> None:
        self._touch(slot, accel_r)

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        self._touch(slot, accel_r)

    def ball_touched(self, slot: int) -> None:
        self._touch(slot, 0.0)

    def play_mode_change(self, mode: str) -> None:
        if mode != "play_on":
            self.last_touched = None
        if mode in ("indirect_free_kick_l", "indirect_free_kick_r"):
            self.last_indirect_kicker = None
            self.indirect_mode = True
        elif mode not in ("play_on", "drop_ball"):
            self.last_indirect_kicker = None
            self.indirect_mode = False

    def _check_goal(self) -> bool:
        pm = self.mode
        ref = self.ref
        sp = self.sp
        if pm in ("goal_l", "goal_r", "time_over") or self.indirect_mode:
            return False
        if abs(ref.ball()[0]) <= PITCH_LENGTH * 0.5 + float(sp.ball_size):
            return False
        catcher = ref.world.ball_catcher
        catcher_side = None if catcher < 0 else side(catcher)
        for goal_side, scorer in ((LEFT, RIGHT), (RIGHT, LEFT)):
            if (catcher_side in (None, goal_side) and ref.cross_goal_line(goal_side,
                                                                          self.prev_ball_pos)
                    and not is_penalty_shoot_out(pm)):
                ref.score(scorer)
                ref.say(f"goal_{'l' if scorer == LEFT else 'r'}_{int(ref.world.score[scorer])}")
                self.after_goal_time = 0
                ref.place_ball(None, goal_side, ref.ball())

                if (int(sp.half_time) >= 0 and sp.golden_goal
                        and ref.world.time >= half_time_cycles(sp) * int(sp.nr_normal_halfs)):
                    ref.change_play_mode("time_over")
                else:
                    ref.change_play_mode(mode_of("goal", scorer))
                return True
        return False
