"""The referee base class: rcssserver's ``Referee`` hooks with no opinion, and the play-mode sets
and waits the rules share. Players are slots, sides LEFT=0 / RIGHT=1 / None (neutral)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from server.physics.world import (
    SLOT_SIDE,
)
from server.referee.geometry import (
    CLEAR_PLAYER_TIME,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


# Stadium::step / TimeRef: modes in which the clock stands still.
STOPPED = frozenset({
    "goal_l", "goal_r", "offside_l", "offside_r", "illegal_defense_l", "illegal_defense_r",
    "foul_charge_l", "foul_charge_r", "foul_push_l", "foul_push_r", "back_pass_l",
    "back_pass_r", "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l", "catch_fault_r",
})
FREE_KICKS = frozenset({
    "kick_off_l", "kick_off_r", "kick_in_l", "kick_in_r", "free_kick_l", "free_kick_r",
    "corner_kick_l", "corner_kick_r", "indirect_free_kick_l", "indirect_free_kick_r",
})
GOAL_KICKS = frozenset({"goal_kick_l", "goal_kick_r"})
AFTER_WAIT = 30
AFTER_GOAL_WAIT = 50


def side(slot: int) -> int:
    return int(SLOT_SIDE[slot])


class Rule:
    """A referee with no opinion; the rules override the hooks they use."""

    def __init__(self, ref: Referee) -> None:
        self.ref = ref

    @property
    def sp(self) -> Any:
        return self.ref.sp

    @property
    def mode(self) -> str:
        return self.ref.mode

    def kick_taken(self, slot: int, accel_r: float) -> None: ...
    def failed_kick_taken(self, slot: int) -> None: ...
    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None: ...
    def failed_tackle_taken(self, slot: int, foul: bool) -> None: ...
    def ball_touched(self, slot: int) -> None: ...
    def ball_caught(self, slot: int) -> None: ...
    def ball_punched(self, slot: int) -> None: ...
    def analyse(self) -> None: ...
    def play_mode_change(self, mode: str) -> None: ...

    def _after_stoppage(self, counter: str, fault_side: int, next_mode: str) -> None:
        """The 30-cycle wait of offside/fouls/faults: clear the offender's players from the ball
        in the last 5 cycles, then the opponents' free kick."""
        n = getattr(self, counter) + 1
        setattr(self, counter, n)
        if n > AFTER_WAIT - CLEAR_PLAYER_TIME:
            self.ref.clear_players_from_ball(fault_side)
        if n > AFTER_WAIT:
            self.ref.change_play_mode(next_mode)
