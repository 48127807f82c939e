"""Team graphics: an online coach's ``(team_graphic (X Y XPM...))`` tiles (OnlineCoach::
team_graphic, XPMHolder, Team::addTeamGraphic) and their trickle to the monitors
(Monitor::sendTeamGraphics).

rcssserver reads the command with ``sscanf`` and the XPM with a small scanner of its own, and
monitors depend on what that accepts: a header re-printed as ``"W H C CPP"``, colour and pixel
lines of one or more characters, extra lines ignored, x and y as C's ``%u`` (``-1`` is
4294967295, a warning, and still stored). The tiles are kept per side in a map keyed by
``(x, y)``; a monitor is sent, after each show, the tiles it has not had yet, highest key
first, at most 32 before kick-off and 8 afterwards; a tile replaced later is not sent again.
"""

from __future__ import annotations

import re

__all__ = ["TeamGraphics", "parse_command", "parse_xpm", "tile_text"]

_WS = " \t\n\v\f\r"
_INT = re.compile(r"[+-]?\d+")
_LINE_MAX = 8191  # XPMHolder's "%8191[^\"]"


def _skip(s: str, i: int) -> int:
    while i < len(s) and s[i] in _WS:
        i += 1
    return i


def _c_uint(digits: str) -> int:
    """``%u``: strtoul (a minus sign negates modulo 2**64, overflow clamps to ULONG_MAX), then
    the store into an unsigned int keeps the low 32 bits."""
    neg = digits.startswith("-")
    body = digits.lstrip("+-").lstrip("0")
    v = 2**64 - 1 if len(body) > 20 else int(body or "0")
    if v > 2**64 - 1:
        v = 2**64 - 1
    elif neg:
        v = (-v) % 2**64
    return v & 0xFFFFFFFF


def _c_int(digits: str) -> int:
    """``%d``: strtol clamps to the long range, the store into an int wraps."""
    neg = digits.startswith("-")
    body = digits.lstrip("+-").lstrip("0")
    v = 2**63 if len(body) > 19 else int(body or "0")
    v = -v if neg else v
    v = max(-(2**63), min(2**63 - 1, v)) & 0xFFFFFFFF
    return v - 2**32 if v >= 2**31 else v


def parse_command(text: str) -> tuple[int, int] | None:
    """``sscanf(command, " ( team_graphic ( %u %u ", &x, &y) == 2``."""
    i = _skip(text, 0)
    for lit in ("(", "team_graphic", "("):
        i = _skip(text, i)
        if not text.startswith(lit, i):
            return None
        i += len(lit)
    got = _scan_numbers(text, i, 2, _c_uint)
    if got is None:
        return None
    (x, y), _ = got
    return x, y


def _scan_numbers(s: str, i: int, count: int, convert) -> tuple[list[int], int] | None:  # noqa: ANN001
    """``count`` conversions of ``%u`` or ``%d`` from ``i`` (white space skipped before each):
    (values, end), or None where one does not match."""
    out = []
    for _ in range(count):
        i = _skip(s, i)
        m = _INT.match(s, i)
        if not m:
            return None
        out.append(convert(m.group()))
        i = m.end()
    return out, i


def _quoted_line(s: str, i: int) -> tuple[str | None, int]:
    """``sscanf(cur, " \\"%8191[^\\"]\\" %n ", buf, &n)``: (the line or None, characters read;
    0 when the closing quote is missing after a line was read, as ``%n`` is then not set)."""
    j = _skip(s, i)
    if j >= len(s) or s[j] != '"':
        return None, 0
    j += 1
    k = j
    while k < len(s) and s[k] != '"' and k - j < _LINE_MAX:
        k += 1
    if k == j:
        return None, 0
    line = s[j:k]
    if k >= len(s) or s[k] != '"':
        return line, 0
    return line, _skip(s, k + 1) - i


def parse_xpm(command: str) -> tuple[list[str], int, int, int] | None:
    """XPMHolder(command): (lines, width, height, colours), or None where it is not valid."""
    cur = command.find('"')
    if cur < 0:
        return None
    # " \" %d %d %d %d \" %n "
    i = _skip(command, cur)
    if i >= len(command) or command[i] != '"':
        return None
    got = _scan_numbers(command, i + 1, 4, _c_int)
    if got is None:
        return None
    nums, i = got
    i = _skip(command, i)
    if i >= len(command) or command[i] != '"':
        return None
    cur = _skip(command, i + 1)
    width, height, colors, cpp = nums
    data = [f"{width} {height} {colors} {cpp}"]
    for _ in range(max(colors, 0)):
        line, n = _quoted_line(command, cur)
        if line is None or n == 0:
            # n == 0: a line past 8,191 characters with no closing quote; rcssserver reads it
            # again for every colour left (and spins for a huge count): refused here instead
            return None
        cur += n
        data.append(line)
    line_size = width * cpp
    for _ in range(max(height, 0)):
        line, n = _quoted_line(command, cur)
        if line is None or n == 0:
            return None
        cur += n
        if len(line) != line_size:
            return None
        data.append(line)
    return data, width, height, colors


def _std_quoted(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def tile_text(side: int, x: int, y: int, xpm: list[str]) -> str:
    """SerializerMonitorStdv1::serializeTeamGraphic (its outer parenthesis is never closed)."""
    rows = " ".join(_std_quoted(r.replace("\t", " ")) for r in xpm)
    return f"(team_graphic_{'l' if side == 0 else 'r'} ({x} {y} {rows})"


class TeamGraphics:
    """Both teams' tiles (Team::M_graphics) and what each monitor has been sent of them."""

    def __init__(self) -> None:
        self.tiles: tuple[dict[tuple[int, int], list[str]], ...] = ({}, {})

    def add(self, side: int, x: int, y: int, xpm: list[str]) -> None:
        self.tiles[side][(x, y)] = xpm

    def due(self, sent: tuple[set, set], before_kick_off: bool) -> list[tuple[int, int, int]]:
        """Monitor::sendTeamGraphics: the (side, x, y) to send now, marked as sent."""
        limit = 32 if before_kick_off else 8
        out: list[tuple[int, int, int]] = []
        for side in (0, 1):
            tiles = self.tiles[side]
            if len(sent[side]) >= len(tiles):
                continue
            for key in sorted(tiles, reverse=True):
                if len(out) >= limit:
                    break
                if key in sent[side]:
                    continue
                out.append((side, *key))
                sent[side].add(key)
        return out
