"""rcssserver 19's IllegalDefenseRef: too many defenders in the defended zone."""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.physics.world import (
    ILLEGAL_DEFENSE,
    LEFT,
    PITCH_LENGTH,
    RIGHT,
)
from server.referee.geometry import (
    is_penalty_shoot_out,
    mode_of,
)
from server.referee.rule import (
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class IllegalDefenseRef(Rule):
    """Too many defenders in front of their goal for too long (use_illegal_defense)."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.last_kick_time = -1
        self.last_kicker_side: int | None = None
        self.counters = [0, 0]
        self.after_time = 0

    def _enabled(self) -> bool:
        """ServerParam::useIllegalDefense: on when illegal_defense_number is not 0."""
        return int(self.sp.illegal_defense_number) != 0

    def kick_taken(self, slot: int, accel_r: float) -> None:
        if not self._enabled():
            return
        t = self.ref.world.time
        if self.last_kick_time == t and (side(slot) != self.last_kicker_side
                                         or self.last_kicker_side is None):
            self.last_kicker_side = None
            return
        self.last_kick_time = t
        self.last_kicker_side = side(slot)

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        self.kick_taken(slot, accel_r)

    def analyse(self) -> None:
        if not self._enabled() or is_penalty_shoot_out(self.mode):
            return
        pm = self.mode
        ref = self.ref
        if pm in ("illegal_defense_l", "illegal_defense_r"):
            fault = LEFT if pm.endswith("_l") else RIGHT
            self._after_stoppage("after_time", fault, mode_of("free_kick", 1 - fault))
            return
        if pm != "play_on":
            return
        dist_x = float(self.sp.illegal_defense_dist_x)
        half_w = float(self.sp.illegal_defense_width) * 0.5
        bx = ref.ball()[0]
        w = ref.world
        illegal = [0, 0]
        for s in ref.enabled_slots():
            x, y = ref.pos(s)
            sd = side(s)
            if (sd == LEFT and self.last_kicker_side == RIGHT and bx < 0.0
                    and x < -PITCH_LENGTH * 0.5 + dist_x and abs(y) < half_w) or (
                    sd == RIGHT and self.last_kicker_side == LEFT and bx > 0.0
                    and x > PITCH_LENGTH * 0.5 - dist_x and abs(y) < half_w):
                illegal[sd] += 1
                w.state[s] |= ILLEGAL_DEFENSE
        number = int(self.sp.illegal_defense_number)
        for sd in (LEFT, RIGHT):
            if illegal[sd] >= number:
                self.counters[sd] += 1
            else:
                self.counters[sd] = 0
                for s in range(sd * 11, sd * 11 + 11):
                    w.state[s] &= ~ILLEGAL_DEFENSE
        for sd in (LEFT, RIGHT):
            if self.counters[sd] >= int(self.sp.illegal_defense_duration):
                ref.clear_ball_catcher()
                ref.place_ball(mode_of("illegal_defense", sd), 1 - sd,
                               (-41.5 if sd == LEFT else 41.5, 0.0))
                self.counters[sd] = 0
                self.after_time = 0

    def play_mode_change(self, mode: str) -> None:
        if mode in ("illegal_defense_l", "illegal_defense_r"):
            self.after_time = 0
