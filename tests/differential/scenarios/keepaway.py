"""Keepaway mode (issue 10): rcssserver's KeepawayRef and its ``.kwy`` episode log.

The keepers are the left team, the takers the right one.  Each episode's end is brought about
by the trainer, so that its cycle does not depend on where the reset put the players (that is
random, and compared as distributions): the ball moved out of the region or rolled out of it
(``o``), a taker put beside the ball for 4 cycles (``t``), a keeper beside it in between (the
count starts again), a keeper's kick out of the region.  Every player hears the referee's
``training Keepaway 1``; the trainer's ``see_global`` shows each reset (keepers at the corners
in turn, takers at the top left one, the ball 4 m inside the bottom left corner, everyone at
rest and recovered).  The server's ``.kwy`` file is read when it stops and compared too.

``keepaway_episodes``: 3 keepers and 2 takers, started by the trainer's ``start`` (no kick-off
in keepaway mode), the default 20 x 20 region and dated log name.
``keepaway_no_takers``: 4 keepers (the fourth goes near the centre spot) and no takers, a
30 x 24 region, started by ``change_mode play_on``, a fixed log name in a directory the server
creates; a taker who joins later is not counted in the header but is placed by the resets and
takes the ball away.  ``keepaway_no_keepers``: 2 takers and no keeper (the first team to
connect is the left one, the keepers, whatever its name: here its only player says ``bye``
before the start).
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, player, scenario, trainer

# the reset's corners are coin tosses (one in 3 or 4): two runs would often agree by chance
_RUNS = 6
_KEEP = ["server::keepaway=true", "server::keepaway_logging=true", "server::coach_w_referee=true"]


def _take(s: Script, phase: int, who: str, x: float, y: float, cycles: int) -> int:
    """``who`` put beside the ball (at rest at x, y) for ``cycles`` think phases."""
    for k in range(cycles):
        s.at(phase + k, "trainer", f"(move (player {who}) {x - 0.6} {y} 0 0 0)")
    return phase + cycles


def _chance(clients: list[dict], times: tuple[int, ...]) -> list[list]:
    """The players' sees of the cycles that end with a reset: they see the field from corners
    rcssserver chose by a coin toss (``compare``: draws, not values to match)."""
    return [[c["name"], t] for c in clients if c["kind"] == "player" for t in times]


def _home(s: Script, phase: int, keepers: int, takers: int) -> None:
    """Everyone to a fixed place outside the region, the cycle after a reset: the reset's
    places show in the trainer's see_global (compared as distributions), and the players' sees
    of the rest of the episode do not depend on them."""
    moves = [f"(move (player Keepers {i}) 22 {-18 + 6 * i} 0 0 0)" for i in range(1, keepers + 1)]
    moves += [f"(move (player Takers {i}) -22 {-18 + 6 * i} 0 0 0)" for i in range(1, takers + 1)]
    s.at(phase, "trainer", *moves)


def _episodes() -> dict:
    s = Script()
    s.at(1, "trainer", "(start)")                                   # reset in phase 1
    for p in (2, 7, 14, 24, 37, 41):                                # after each reset
        _home(s, p, 3, 2)
    s.at(4, "k1", "(dash 60)")
    s.at(5, "t1", "(turn 40)")
    s.at(6, "trainer", "(move (ball) 15 0 0 0 0)")                  # out: episode 1, o
    _take(s, 9, "Takers 1", -6, -6, 5)                              # taken away: 2, t
    _take(s, 16, "Takers 2", -6, -6, 2)
    s.at(18, "trainer", "(move (player Takers 2) -22 -6 0 0 0)",
         "(move (player Keepers 2) -6 -5.4 0 0 0)")                 # a keeper's touch
    s.at(19, "trainer", "(move (player Keepers 2) 22 -6 0 0 0)")
    _take(s, 19, "Takers 2", -6, -6, 5)                             # 2, keeper, then 4: t
    s.at(26, "trainer", "(move (ball) -6 -6 0 2 0)")                # rolls out: o
    s.at(38, "trainer", "(move (player Keepers 3) -6 -5.3 -90 0 0)")
    s.at(39, "k3", "(kick 100 0)")                                  # a keeper kicks it out: o
    s.at(46, "trainer", "(change_mode play_on)")                    # no second header
    clients = [trainer(15), player("k1", "Keepers", 19), player("k2", "Keepers", 15),
               player("k3", "Keepers", 19), player("t1", "Takers", 19), player("t2", "Takers", 15)]
    return scenario("keepaway_episodes", "keepaway with 3 keepers and 2 takers: the start, the "
                    "field resets, episodes ending out of the region and taken away, the "
                    "referee's training message, the .kwy log and its dated name",
                    clients, s, 50, params=_KEEP, keep_files=["*.kwy"], runs=_RUNS,
                    chance_sees=_chance(clients, (1, 6, 13, 23, 36, 40)))


def _no_takers() -> dict:
    s = Script()
    s.at(2, "trainer", "(change_mode play_on)")                     # reset in phase 2
    for p, takers in ((3, 0), (6, 0), (11, 0), (25, 1), (29, 1)):
        _home(s, p, 4, takers)
    s.at(5, "trainer", "(move (ball) 0 12.5 0 0 0)")                # out of 30 x 24: o
    s.at(8, "trainer", "(move (ball) 14 0 0 0 0)")                  # still inside
    s.at(10, "trainer", "(move (ball) 16 0 0 0 0)")                 # out: o
    _take(s, 20, "Takers 1", -11, -8, 5)                            # the late taker: t
    s.at(28, "trainer", "(move (ball) -16 0 0 0 0)")
    clients = [trainer(15)] + [player(f"k{i}", "Keepers", 19) for i in range(1, 5)]
    clients.append(player("late", "Takers", 19, connect=14))
    return scenario("keepaway_no_takers", "keepaway with 4 keepers and no takers in a 30 x 24 "
                    "region: the game goes on; a taker who joins later; a fixed log name in a "
                    "new directory", clients, s, 32, runs=_RUNS,
                    params=[*_KEEP, "server::keepaway_length=30", "server::keepaway_width=24",
                            "server::keepaway_log_fixed=true",
                            "server::keepaway_log_fixed_name=kwy_fixed",
                            "server::keepaway_log_dir=logs/kwy"],
                    keep_files=["logs/kwy/*.kwy"],
                    chance_sees=_chance(clients, (1, 4, 9, 23, 27)))


def _no_keepers() -> dict:
    s = Script()
    s.at(1, "gone", "(bye)")                                        # the only keeper leaves
    s.at(3, "trainer", "(change_mode play_on)")
    p = _take(s, 5, "Takers 2", -6, -6, 5)
    s.at(p + 2, "trainer", "(move (ball) 0 -10 0 0 0)")             # |y| = 10 is out: o
    clients = [trainer(15), player("gone", "Keepers", 19), player("t1", "Takers", 19),
               player("t2", "Takers", 19)]
    return scenario("keepaway_no_keepers", "keepaway with 2 takers and no keeper (the left "
                    "team's only player left before the start): the game goes on, taken away "
                    "and out episodes, the undated log name",
                    clients, s, p + 6, runs=_RUNS,
                    params=[*_KEEP, "server::keepaway_log_dated=false"], keep_files=["*.kwy"])


SCENARIOS = [_episodes(), _no_takers(), _no_keepers()]
