"""rcssserver 19's KeepawayRef (``server::keepaway=true``): the keepaway task of Stone, Sutton
and Kuhlmann (2005).

The left team's players are the keepers, the right team's the takers.  When play_on first starts
(the trainer's ``change_mode play_on`` or ``start``, which in keepaway mode goes straight to
play_on, or ``keepaway_start`` seconds of wall clock after the first step) the referee counts the
enabled keepers and takers, writes the ``.kwy`` header and resets the field.  Then, after every
step in play_on, an episode ends when the ball leaves the ``keepaway_length`` x
``keepaway_width`` region centred on the centre spot (``o``) or when a taker has had the ball
within ``kickable_area`` (``kickable_margin + player_size + ball_size``, the server parameters,
not a heterogeneous type's) for 4 cycles in a row without a keeper touching it in between
(``t``): the episode is logged, the referee says ``training Keepaway 1`` and the field is reset.

The reset, as rcssserver places them: the keepers go to the region's corners in turn, starting
at a random corner (0: bottom left, 1: bottom right, 2: top right; a fourth keeper and more go
near the centre spot), each up to 3 m inside the corner; every taker goes near the top left
corner (up to 3 m inside); the ball at rest 4 m inside the bottom left corner; every player is
placed at rest and fully recovered.  Nothing checks how many keepers or takers there are: a game
with none of one side goes on (a side that is absent never has the ball), as rcssserver's does.

The counts are the ones of the first play_on; a player who joins later is still placed by the
reset (keepers' corners then cycle modulo the first count).  The draws are numpy's (rcssserver's
are its mt19937's): the positions agree in distribution.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from server.physics.world import (
    LEFT,
    RIGHT,
    SLOT_SIDE,
)
from server.referee.rule import (
    Rule,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee

TRAINING_MSG = "training Keepaway 1"
TURNOVER_TIME = 4


class KeepawayRef(Rule):
    """See the module docstring; a no-op unless ``server::keepaway`` is on."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.episode = 0
        self.keepers = 0
        self.takers = 0
        self.start = 0  # the episode's start time (KeepawayRef::M_time)
        self.take_time = 0
        self._wall_start: int | None = None  # the static s_start_time of KeepawayRef::analyse

    def analyse(self) -> None:
        if not self.sp.keepaway:
            return
        if self._wall_start is None:
            self._wall_start = int(time.time())
        if self.mode == "play_on":
            if not self.ball_in_area():
                self._end_episode("o")
            elif self.take_time >= TURNOVER_TIME:
                self._end_episode("t")
            else:
                self._count_possession()
        elif int(self.sp.keepaway_start) >= 0:
            # difftime of two time_t: whole seconds on the wall clock
            if int(time.time()) - self._wall_start > int(self.sp.keepaway_start):
                self.ref.change_play_mode("play_on")

    def _count_possession(self) -> None:
        """A taker near the ball counts a cycle of possession; else a keeper near it resets it."""
        ref = self.ref
        bx, by = ref.ball()
        ka = float(self.sp.kickable_margin) + float(self.sp.player_size) \
            + float(self.sp.ball_size)
        keeper = False
        for s in ref.enabled_slots():
            px, py = ref.pos(s)
            if (px - bx) ** 2 + (py - by) ** 2 < ka * ka:
                if int(SLOT_SIDE[s]) == LEFT:
                    keeper = True
                elif int(SLOT_SIDE[s]) == RIGHT:
                    self.take_time += 1
                    return
        if keeper:
            self.take_time = 0

    def _end_episode(self, cond: str) -> None:
        self.log_episode(cond)
        self.ref.say(TRAINING_MSG)
        self.reset_field()

    def play_mode_change(self, mode: str) -> None:
        if not self.sp.keepaway or mode != "play_on" or self.episode != 0:
            return
        self.episode = 1
        for s in self.ref.enabled_slots():
            if int(SLOT_SIDE[s]) == LEFT:
                self.keepers += 1
            else:
                self.takers += 1
        log = self._log()
        if log is not None:
            log.header(self.keepers, self.takers)
        self.reset_field()

    def ball_in_area(self) -> bool:
        bx, by = self.ref.ball()
        return (abs(bx) < float(self.sp.keepaway_length) * 0.5
                and abs(by) < float(self.sp.keepaway_width) * 0.5)

    def _log(self) -> object | None:
        return getattr(self.ref.host, "keepaway_log", None)

    def log_episode(self, cond: str) -> None:
        now = int(self.ref.world.time)
        log = self._log()
        if log is not None:
            log.episode(self.episode, self.start, now, cond)  # type: ignore[attr-defined]
        self.episode += 1
        self.start = now

    def reset_field(self) -> None:
        """KeepawayRef::resetField (see the module docstring)."""
        ref = self.ref
        rng = ref.host.rng
        half_l = float(self.sp.keepaway_length) * 0.5
        half_w = float(self.sp.keepaway_width) * 0.5

        def d3() -> float:
            return float(rng.uniform(0.0, 3.0))

        corner = int(rng.integers(0, self.keepers)) if self.keepers > 1 else 0
        for s in ref.enabled_slots():
            if int(SLOT_SIDE[s]) == LEFT:
                if corner == 0:
                    x = -half_l + d3()
                    y = -half_w + d3()
                elif corner == 1:
                    x = half_l - d3()
                    y = -half_w + d3()
                elif corner == 2:
                    x = half_l - d3()
                    y = half_w - d3()
                else:
                    x = float(rng.uniform(-1.0, 1.0))
                    y = float(rng.uniform(-1.0, 1.0))
                ref.move_player_to(s, (x, y), stop=True)
                corner = (corner + 1) % max(self.keepers, 1)
            else:
                x = -half_l + d3()
                y = half_w - d3()
                ref.move_player_to(s, (x, y), stop=True)
        ref.place_ball(None, None, (-half_l + 4.0, -half_w + 4.0))
        ref.host.recover_players()
        self.take_time = 0
