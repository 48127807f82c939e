"""Team graphics (issue 10): online coaches' ``(team_graphic ...)`` tiles, rcssserver's replies
to each odd form, and what monitors of every kind are sent of them, cycle by cycle.

The left coach sends 40 valid tiles before kick-off (more than the 32 a monitor is sent after
one show), the right coach a few, one replaced later, and every odd form: a tile out of the 32x8
grid (a warning, then stored), ``-1`` as x (C's ``%u``), a wrong size, broken XPM data, a line
of the wrong width, extra lines, a header with spaces inside its quotes, a tab and a backslash
in a colour line, no numbers at all. (Not ``(team_graphic (7 7))``: with no ``"`` in the
command, XPMHolder's scan runs past its end into whatever the receive buffer held before; in a
capture after other tiles rcssserver stopped answering.) Monitors v1 (binary), v3, v4, v5 and JSON watch from the
start (not v2: rcssserver sends it binary parameter structs at its init that we do not); one v4 monitor connects later before kick-off, one after play_on (8 tiles per show
then); a tile sent in play_on is refused.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, monitor, olcoach, player, scenario, trainer

_PIX = " ".join(['"abababab"', '"babababa"'] * 4)


def _tile(x: object, y: object, colours: str = '"a c #000000" "b c #ff00ff"',
          header: str = '"8 8 2 1"', rows: str = _PIX) -> str:
    return f"(team_graphic ({x} {y} {header} {colours} {rows}))"


def _team_graphics() -> dict:
    s = Script()
    s.at(1, "cl", *(_tile(x, y) for x in range(10) for y in range(4)))
    s.at(1, "cr", _tile(0, 0), _tile(31, 7), _tile(32, 0), _tile(-1, 2), _tile(5, 9),
         _tile(1, 1, header='"4 4 2 1"', rows=" ".join(['"abab"'] * 4)),
         _tile(2, 2, colours='"a c #000000"', rows=_PIX.replace("abababab", "abababa", 1)),
         _tile(3, 3, colours=""),
         _tile(4, 4, rows=_PIX + ' "extra"'),
         _tile(5, 5, header='" 8  8 2  1 "'),
         _tile(6, 6, colours='"a c #000000" "b\tc #ff00ff"'),
         _tile(6, 7, colours='"a c #000000" "b c #ff\\\\00ff"'),
         "(team_graphic (x 1 \"8 8 1 1\"))", "(team_graphic)",
         "(team_graphic (1 2 \"8 8 2 1\" \"\" \"b c #000000\"))")
    s.at(3, "cr", _tile(0, 0, colours='"a c #ffffff" "b c #00ff00"'))  # replaced, not re-sent
    s.at(6, "trainer", "(change_mode play_on)")
    s.at(8, "cl", _tile(12, 0))  # only before kick-off
    clients = [trainer(15), player("l1", "Left", 19), player("r1", "Right", 19),
               olcoach("cl", "Left", 15), olcoach("cr", "Right", 19),
               monitor("m1", 1), monitor("m3", 3), monitor("m4", 4),
               monitor("m5", 5), monitor("mj", -1), monitor("late", 4, connect=4),
               monitor("later", 5, connect=8)]
    return scenario("team_graphics", "online coaches' team graphic tiles (40 valid, a "
                    "replaced one, every odd form) and their trickle to monitors v1, v3-v5 and "
                    "JSON: 32 per show before kick-off, 8 after, late monitors too",
                    clients, s, 16, params=["server::game_logging=true"], keep_files=["*.rcg"])


SCENARIOS = [_team_graphics()]
