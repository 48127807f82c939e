"""The player command language, parsed as rcssserver's flex lexer and bison grammar parse it.

rcssserver parses a player datagram as a list of commands; actions run as each command is
reduced, so the commands before a syntax error take effect and the error is answered once with
``(error illegal_command_form)``. Unknown words, ``nan``, ``5.`` and the like are lexer errors
and end the parse the same way. Numbers follow the lexer's rules: integers go through ``atoi``
(so huge integers wrap as a C ``int`` does), reals through ``atof``.

The parser never raises: :func:`parse_player_commands` returns the commands it could read and a
flag saying whether the datagram was malformed.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from functools import lru_cache
from typing import NamedTuple

from server.net.init_parser import c_int

__all__ = ["Command", "parse_player_commands", "STR_MAX"]

STR_MAX = 8192

_KEYWORDS = {
    "dash", "turn", "turn_neck", "change_focus", "kick", "long_kick", "catch", "say",
    "sense_body", "score", "move", "change_view", "compression", "bye", "done", "pointto",
    "attentionto", "tackle", "clang", "ear", "synch_see", "gaussian_see",
    "narrow", "normal", "wide", "low", "high", "on", "off", "our", "opp", "left", "right",
    "l", "r", "partial", "complete", "p", "c", "ver", "true", "false",
}
_COMMANDS = _KEYWORDS & {
    "dash", "turn", "turn_neck", "change_focus", "kick", "long_kick", "catch", "say",
    "sense_body", "score", "move", "change_view", "compression", "bye", "done", "pointto",
    "attentionto", "tackle", "clang", "ear", "synch_see", "gaussian_see",
}

# One alternation, tried at each position. flex takes the longest match and, among equally long
# matches, the earliest rule; we emulate that by matching every rule and keeping the best.
_SAY_CHARS = r"[0-9A-Za-z().+\-*/?<>_ ]"
_RULES: list[tuple[str, re.Pattern[str]]] = [
    ("LP", re.compile(r"\(")),
    ("RP", re.compile(r"\)")),
    ("INT", re.compile(r"[+\-]?[0-9]+")),
    ("REAL", re.compile(r"[+\-]?[0-9]*\.[0-9]+")),
    ("EXP", re.compile(r"(?:[+\-]?[0-9]*\.[0-9]+|[+\-]?[0-9]+)[eE][+\-]?[0-9]+")),
    ("STR", re.compile(r"[\-_a-zA-Z0-9]+")),
    ("QSTR", re.compile(r"\"" + _SAY_CHARS + r"+\"")),
    ("UNQ_SAY", re.compile(r"\(say " + _SAY_CHARS + r"+\)")),
]
_WS = re.compile(r"[ \t\n]+")


class Command(NamedTuple):
    """One parsed player command: its name and its arguments (floats, ints or words)."""

    name: str
    args: tuple


class _Tok(NamedTuple):
    kind: str  # LP RP NUM INT KW STR QSTR UNQ_SAY ERR
    value: object


_c_int = c_int  # ``atoi``: strtol clamps to the long range, then the cast to int wraps


def _c_double(text: str) -> float:
    try:
        return float(text)
    except (ValueError, OverflowError):
        return float("inf")


def _lex(text: str) -> Iterator[_Tok]:
    """Tokens on demand, as bison asks flex for them: a parse that fails at the second
    token never lexes the other 8,000 (a 4,000-deep nesting cost 36 ms, an inflated 20 KB one
    more than half a second: the fuzz soak check saw the game stall on it)."""
    pos, n = 0, len(text)
    while pos < n:
        m = _WS.match(text, pos)
        if m:
            pos = m.end()
            continue
        best_len, best_kind, best_text = 0, "", ""
        for kind, rx in _RULES:
            m = rx.match(text, pos)
            if m and m.end() - pos > best_len:
                best_len, best_kind, best_text = m.end() - pos, kind, m.group()
        if best_len == 0:
            yield _Tok("ERR", text[pos])
            return
        pos += best_len
        if best_kind in ("INT",):
            yield _Tok("INT", _c_int(best_text))
        elif best_kind in ("REAL", "EXP"):
            yield _Tok("NUM", _c_double(best_text))
        elif best_kind == "STR":
            if best_len > STR_MAX:
                yield _Tok("ERR", best_text)
                return
            yield _Tok("KW" if best_text in _KEYWORDS else "STR", best_text)
        elif best_kind == "QSTR":
            yield _Tok("QSTR", best_text)
        elif best_kind == "UNQ_SAY":
            yield _Tok("UNQ_SAY", best_text[5:-1])
        else:
            yield _Tok(best_kind, best_text)


class _Fail(Exception):
    pass


class _Reader:
    def __init__(self, toks: Iterator[_Tok]) -> None:
        self.toks: list[_Tok] = []
        self._more = toks
        self.i = 0
        self.out: list[Command] = []  # the commands read so far

    def peek(self, k: int = 0) -> _Tok | None:
        j = self.i + k
        while j >= len(self.toks):
            t = next(self._more, None)
            if t is None:
                return None
            self.toks.append(t)
        return self.toks[j]

    def take(self) -> _Tok:
        t = self.peek()
        if t is None or t.kind == "ERR":
            raise _Fail
        self.i += 1
        return t

    def lp(self) -> None:
        if self.take().kind != "LP":
            raise _Fail

    def rp(self) -> None:
        if self.take().kind != "RP":
            raise _Fail

    def is_num(self, k: int = 0) -> bool:
        t = self.peek(k)
        return t is not None and t.kind in ("INT", "NUM")

    def num(self) -> float:
        t = self.take()
        if t.kind not in ("INT", "NUM"):
            raise _Fail
        return float(t.value)

    def int_(self) -> int:
        t = self.take()
        if t.kind != "INT":
            raise _Fail
        return int(t.value)

    def kw(self, *words: str) -> str:
        t = self.take()
        if t.kind != "KW" or t.value not in words:
            raise _Fail
        return str(t.value)

    def is_kw(self, *words: str, k: int = 0) -> bool:
        t = self.peek(k)
        return t is not None and t.kind == "KW" and t.value in words


_TEAM = ("our", "opp", "l", "r", "left", "right")
_TEAM_NAME = {"our": "our", "opp": "opp", "l": "l", "r": "r", "left": "l", "right": "r"}
_EAR_MODE = {"partial": "partial", "p": "partial", "complete": "complete", "c": "complete"}


def _command(rd: _Reader) -> Command | None:
    t = rd.take()
    if t.kind == "UNQ_SAY":
        return Command("say", (str(t.value),))
    if t.kind != "LP":
        raise _Fail
    head = rd.take()
    if head.kind != "KW" or head.value not in _COMMANDS:
        raise _Fail
    name = str(head.value)
    if name == "dash":
        if rd.is_num():
            power = rd.num()
            if rd.is_num():
                d = rd.num()
                rd.rp()
                return Command("dash", (power, d))
            rd.rp()
            return Command("dash", (power,))
        # bison runs each leg's action as soon as its ")" is read: a leg parsed before an
        # error in the rest of the datagram still dashes (one dash_legs command per leg)
        legs: set[str] = set()
        for _ in range(2):
            if rd.peek() is not None and rd.peek().kind == "LP" and rd.is_kw("l", "left", "r", "right", k=1):
                rd.lp()
                side = _TEAM_NAME[rd.kw("l", "left", "r", "right")]
                if side in legs:
                    raise _Fail
                legs.add(side)
                leg = (rd.num(), rd.num())
                rd.rp()
                rd.out.append(Command("dash_legs", (leg, None) if side == "l" else (None, leg)))
        if not legs:
            raise _Fail
        rd.rp()
        return None
    if name in ("turn", "turn_neck", "catch"):
        v = rd.num()
        rd.rp()
        return Command(name, (v,))
    if name in ("kick", "long_kick", "change_focus", "move"):
        a = rd.num()
        b = rd.num()
        rd.rp()
        return Command(name, (a, b))
    if name == "say":
        t = rd.take()
        if t.kind != "QSTR":
            raise _Fail
        rd.rp()
        return Command("say", (str(t.value)[1:-1],))
    if name in ("sense_body", "score", "bye", "done", "synch_see", "gaussian_see"):
        rd.rp()
        return Command(name, ())
    if name == "change_view":
        width = rd.kw("narrow", "normal", "wide")
        if rd.is_kw("low", "high"):
            quality = rd.kw("low", "high")
            rd.rp()
            return Command("change_view", (width, quality))
        rd.rp()
        return Command("change_view", (width,))
    if name == "compression":
        level = rd.int_()
        rd.rp()
        return Command("compression", (level,))
    if name == "pointto":
        if rd.is_kw("off"):
            rd.take()
            rd.rp()
            return Command("pointto", (False, 0.0, 0.0))
        a = rd.num()
        b = rd.num()
        rd.rp()
        return Command("pointto", (True, a, b))
    if name == "attentionto":
        if rd.is_kw("off"):
            rd.take()
            rd.rp()
            return Command("attentionto", (False, "", 0))
        t = rd.take()
        if t.kind == "KW" and t.value in _TEAM:
            team = _TEAM_NAME[str(t.value)]
        elif t.kind == "STR":
            team = "name:" + str(t.value)
        else:
            raise _Fail
        unum = rd.int_()
        rd.rp()
        return Command("attentionto", (True, team, unum))
    if name == "tackle":
        power = rd.num()
        if rd.is_kw("on", "off", "true", "false"):
            foul = rd.kw("on", "off", "true", "false") in ("on", "true")
            rd.rp()
            return Command("tackle", (power, foul))
        rd.rp()
        return Command("tackle", (power,))
    if name == "clang":
        rd.lp()
        rd.kw("ver")
        lo = rd.int_()
        hi = rd.int_()
        rd.rp()
        rd.rp()
        return Command("clang", (lo, hi))
    if name == "ear":
        rd.lp()
        on = rd.kw("on", "off") == "on"
        team = ""
        mode = ""
        t = rd.peek()
        if t is not None and t.kind == "KW" and t.value in _TEAM:
            team = _TEAM_NAME[str(rd.take().value)]
        elif t is not None and t.kind == "STR":
            team = "name:" + str(rd.take().value)
        if rd.is_kw("partial", "p", "complete", "c"):
            mode = _EAR_MODE[rd.kw("partial", "p", "complete", "c")]
        rd.rp()
        rd.rp()
        return Command("ear", (on, team, mode))
    raise _Fail  # pragma: no cover - every command word is handled above


def parse_player_commands(text: str) -> tuple[tuple[Command, ...], bool]:
    """Parse a player datagram; return (commands read, malformed?).

    An empty datagram is malformed (bison needs at least one command), as in rcssserver.
    Clients repeat the same few texts (``(dash 50)(done)``), so results of short texts are
    cached: the result is immutable, and the cache is bounded in entries and (texts of at most
    ``_CACHED_LEN`` characters) in bytes, so a flood of distinct or inflated 64 KB texts only
    costs parsing time, not memory.
    """
    return _parse_cached(text) if len(text) <= _CACHED_LEN else _parse(text)


_CACHED_LEN = 512

# The fast path: a datagram made only of the common commands in their plain spelling (single
# spaces, numbers that are unambiguously INT or REAL tokens followed by a space or ")"), read by
# one regular expression. Why: a learning client's turns and neck turns carry fresh floats every
# cycle, so its datagrams miss the cache, and the token-by-token lexer (every rule tried at every
# position, as flex's longest match) cost 25-50 µs a datagram. Anything else (another command,
# other spacing, an exponent, a syntax error) goes the full way, so the results are the same
# (tests/test_server_player_parser_fast.py compares the two on generated datagrams).
_NUM = r"([+\-]?(?:[0-9]{1,9}|[0-9]*\.[0-9]+))"
_FAST_CMD = re.compile(
    r"\((?:(dash|kick|move|change_focus|long_kick) " + _NUM + " " + _NUM
    + r"|(dash|turn|turn_neck|catch) " + _NUM
    + r"|(done|sense_body|score|bye|synch_see|gaussian_see)"
    + r"|change_view (narrow|normal|wide)(?: (low|high))?)\)")


def _number(s: str) -> float:
    # as the lexer and Reader.num: an INT token through atoi (at most 9 digits here: no wrap),
    # then float; a REAL through atof ("-0" is 0.0, "-0.0" is -0.0)
    return float(s) if "." in s else float(int(s))


def _fast(text: str) -> tuple[tuple[Command, ...], bool] | None:
    out = []
    pos, n = 0, len(text)
    match = _FAST_CMD.match
    while pos < n:
        m = match(text, pos)
        if m is None:
            return None
        two, a, b, one, v, bare, width, quality = m.groups()
        if two is not None:
            out.append(Command(two, (_number(a), _number(b))))
        elif one is not None:
            out.append(Command(one, (_number(v),)))
        elif bare is not None:
            out.append(Command(bare, ()))
        else:
            out.append(Command("change_view", (width, quality) if quality else (width,)))
        pos = m.end()
    if not out:
        return None
    return tuple(out), False


@lru_cache(maxsize=4096)
def _parse_cached(text: str) -> tuple[tuple[Command, ...], bool]:
    # a text seen before is a cache hit; a fresh one (new floats) takes the fast path first
    hit = _fast(text)
    return hit if hit is not None else _parse(text)


def _parse(text: str) -> tuple[tuple[Command, ...], bool]:
    rd = _Reader(_lex(text))
    cmds = rd.out
    try:
        while rd.peek() is not None:
            cmd = _command(rd)
            if cmd is not None:
                cmds.append(cmd)
    except _Fail:
        return tuple(cmds), True
    return tuple(cmds), not cmds
