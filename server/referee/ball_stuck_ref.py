"""rcssserver 19's BallStuckRef: a drop ball when the ball stays in one place too long."""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.referee.geometry import (
    Pos,
)
from server.referee.rule import (
    Rule,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class BallStuckRef(Rule):
    """A drop ball when the ball stays within ball_stuck_area for drop_ball_time cycles."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.last_ball_pos: Pos = (0.0, 0.0)
        self.counter = 0

    def analyse(self) -> None:
        area = float(self.sp.ball_stuck_area)
        drop = int(self.sp.drop_ball_time)
        if area <= 0.0 or drop <= 0:
            return
        ball = self.ref.ball()
        if self.mode != "play_on":
            self.last_ball_pos, self.counter = ball, 0
            return
        d2 = (ball[0] - self.last_ball_pos[0]) ** 2 + (ball[1] - self.last_ball_pos[1]) ** 2
        if d2 <= area ** 2:
            self.counter += 1
            if self.counter >= drop:
                self.last_ball_pos, self.counter = ball, 0
                self.ref.award_drop_ball(ball)
        else:
            self.last_ball_pos, self.counter = ball, 0
