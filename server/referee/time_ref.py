"""rcssserver 19's TimeRef: half time, extra time, time up, golden goal."""

from __future__ import annotations

from typing import TYPE_CHECKING

from server.physics.world import (
    LEFT,
    RIGHT,
)
from server.referee.geometry import (
    extra_half_time_cycles,
    half_time_cycles,
)
from server.referee.rule import (
    STOPPED,
    Rule,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class TimeRef(Rule):
    """Half time, extra time, time up (and time_up_without_a_team, golden goal)."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.half_time_count = 0

    def analyse(self) -> None:
        pm = self.mode
        if pm in ("before_kick_off", "time_over") or pm in STOPPED:
            return
        sp = self.sp
        ref = self.ref
        half = half_time_cycles(sp)
        if half <= 0:
            return
        normal = half * int(sp.nr_normal_halfs)
        extra = extra_half_time_cycles(sp)
        maximum = normal + extra * int(sp.nr_extra_halfs)
        t = ref.world.time
        score = ref.world.score
        if t >= maximum:
            if not (sp.penalty_shoot_outs and score[0] == score[1]):
                self._time_up()  # else the penalty shoot-out (PenaltyRef) decides
        elif t >= normal:
            extra_count = (self.half_time_count + 1) - int(sp.nr_normal_halfs)
            if not (ref.team_enabled(LEFT) and ref.team_enabled(RIGHT)):
                ref.say("time_up_without_a_team")
                ref.change_play_mode("time_over")
            elif sp.golden_goal and score[0] != score[1]:
                self._time_up()
            elif t >= normal + extra * extra_count:
                if extra_count == 0 and score[0] != score[1]:
                    self._time_up()
                else:
                    self.half_time_count += 1
                    ref.say("time_extended")
                    self._half_time()
        elif t >= half * (self.half_time_count + 1):
            self.half_time_count += 1
            ref.say("half_time")
            self._half_time()

    def _time_up(self) -> None:
        self.ref.say("time_up")
        self.ref.change_play_mode("time_over")

    def _half_time(self) -> None:
        """Stadium::callHalfTime, then placePlayersInTheirField."""
        ref = self.ref
        sp = self.sp
        w = ref.world
        count = self.half_time_count
        kick_off_side = LEFT if count % 2 == 0 else RIGHT
        ref.clear_ball_catcher()
        ref.place_ball(None, kick_off_side, (0.0, 0.0))
        ref.change_play_mode("before_kick_off")
        half = half_time_cycles(sp)
        if count < int(sp.nr_normal_halfs):
            w.time = half * count
        else:
            w.time = (half * int(sp.nr_normal_halfs)
                      + extra_half_time_cycles(sp) * (count - int(sp.nr_normal_halfs)))
        if count == int(sp.nr_normal_halfs):
            w.capacity[w.active] = float(sp.stamina_capacity)  # recoverStaminaCapacity
        w.wind_vector = -w.wind_vector  # Weather::halfTime
        ref.place_players_in_their_field()
