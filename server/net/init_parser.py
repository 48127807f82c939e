"""The first datagram of a client, read the way rcssserver's ``sscanf`` calls read it.

rcssserver parses ``(init ...)``, ``(reconnect ...)`` and ``(dispinit ...)`` with sscanf format
strings rather than its command grammar, and their quirks are observable: the team-name set
``%15[+-_a-zA-Z0-9]`` is a scanf *range* from ``+`` to ``_`` (so ``.``, ``/``, ``:``, ``?``, ``@``
and ``[``..``^`` are accepted too), names stop after 15 characters, and anything that does not
start with exactly ``(init `` is an unknown command. These functions return plain tuples the
stadium acts on; they never raise.
"""

from __future__ import annotations

import re

__all__ = [
    "TEAM_CHARS",
    "parse_player_port_init",
    "parse_trainer_init",
    "parse_olcoach_init",
    "scan_double",
]

# scanf set "+-_a-zA-Z0-9": the range '+'..'_' plus the listed ranges.
TEAM_CHARS = "".join(chr(c) for c in range(ord("+"), ord("_") + 1)) + "abcdefghijklmnopqrstuvwxyz"
_TEAM_RE = re.compile("[" + re.escape(TEAM_CHARS) + "]{1,15}")
_COACH_NAME_RE = re.compile("[" + re.escape(TEAM_CHARS) + "]{1,127}")
_WS = " \t\n\r\v\f"
# What strtod accepts: decimal and hex floats, inf, nan.
_DOUBLE_RE = re.compile(
    r"[+-]?(?:(?:0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?[0-9]+)?)"
    r"|(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)"
    r"|inf(?:inity)?|nan(?:\([0-9A-Za-z_]*\))?)",
    re.IGNORECASE,
)


def c_int(text: str) -> int:
    """An integer as C reads it (``atoi``, sscanf's ``%d``): strtol clamps to the long range,
    then the store into an int wraps. Never Python's ``int`` on a client's digits alone: past
    4,300 digits it raises instead of answering."""
    t = text.strip()
    neg = t.startswith("-")
    digits = t.lstrip("+-").lstrip("0")
    if len(digits) > 19:
        v = -(2**63) if neg else 2**63 - 1
    else:
        v = (-int(digits) if neg else int(digits)) if digits else 0
        v = max(-(2**63), min(2**63 - 1, v))
    v &= 0xFFFFFFFF
    return v - 2**32 if v >= 2**31 else v


def _skip_ws(s: str, i: int) -> int:
    while i < len(s) and s[i] in _WS:
        i += 1
    return i


def scan_double(s: str, i: int) -> tuple[float, int] | None:
    """``%lf`` at position ``i`` (leading white space skipped): (value, end) or None."""
    i = _skip_ws(s, i)
    m = _DOUBLE_RE.match(s, i)
    if not m:
        return None
    text = m.group()
    try:
        if "x" in text.lower() and "n" not in text.lower():
            value = float.fromhex(text)
        else:
            value = float(text.split("(")[0])
    except (ValueError, OverflowError):
        return None
    return value, m.end()


def _scan_literal(s: str, i: int, lit: str) -> int | None:
    """Match a scanf literal where each space in ``lit`` skips any white space."""
    for ch in lit:
        if ch == " ":
            i = _skip_ws(s, i)
        elif i < len(s) and s[i] == ch:
            i += 1
        else:
            return None
    return i


def _scan_version(s: str, i: int) -> tuple[float, int] | None:
    """`` ( version %lf ) %n `` from position ``i``."""
    j = _scan_literal(s, i, " ( version")
    if j is None:
        return None
    got = scan_double(s, j)
    if got is None:
        return None
    value, j = got
    k = _scan_literal(s, j, " )")
    if k is None:
        return None
    return value, _skip_ws(s, k)


def parse_player_port_init(msg: str) -> tuple:
    """Classify a datagram from an unknown address on the player port.

    Returns one of ``("dispinit", version)``, ``("init", team, version, goalie)``,
    ``("reconnect", team, unum)`` or ``("error", reply_text)``.
    """
    if msg.startswith("(dispinit)"):
        return ("dispinit", 1.0)
    j = _scan_literal(msg, 0, " ( dispinit version")
    if j is not None:
        got = scan_double(msg, j)
        if got is not None:
            return ("dispinit", got[0])
    if msg.startswith("(init "):
        return _player_init(msg)
    if msg.startswith("(reconnect "):
        j = _scan_literal(msg, 0, " ( reconnect ")
        assert j is not None
        m = re.compile(r"[^\s]{1,127}").match(msg, j)
        if not m:
            return ("error", "(error illegal_command_form)")
        team = m.group()
        k = _skip_ws(msg, m.end())
        mi = re.compile(r"[+-]?[0-9]+").match(msg, k)
        if not mi:
            return ("error", "(error illegal_command_form)")
        return ("reconnect", team, c_int(mi.group()))
    return ("error", "(error unknown_command)")


def _player_init(msg: str) -> tuple:
    i = _scan_literal(msg, 0, " ( init ")
    assert i is not None
    m = _TEAM_RE.match(msg, i)
    if not m:
        return ("error", "(error illegal_teamname)")
    team = m.group()
    i = _skip_ws(msg, m.end())
    if i < len(msg) and msg[i] not in "()" and msg[i] not in _WS:
        return ("error", "(error illegal_teamname_or_too_long_teamname)")
    version = 3.0
    goalie = False
    while i < len(msg) and msg[i] != "(":
        i += 1
    while i < len(msg) and msg[i] != ")":
        if msg.startswith("(version ", i):
            got = _scan_version(msg, i)
            if got is None:
                return ("error", "(error illegal_command_form)")
            version, i = got
        elif msg.startswith("(goalie)", i):
            goalie = True
            i += len("(goalie)")
        else:
            return ("error", "(error illegal_command_form)")
        if i < len(msg) and msg[i] not in "()" and msg[i] not in _WS:
            return ("error", "(error illegal_command_form)")
        i = _skip_ws(msg, i)
    return ("init", team, version, goalie)


def parse_trainer_init(msg: str) -> tuple:
    """A datagram from an unknown address on the trainer port.

    Returns ``("init", version)``, ``("command", msg)`` (rcssserver runs trainer commands sent to
    the port without an init, after a kick-off) or ``("error", reply_text)``.
    """
    m = re.compile(r"[ \t\n\r\v\f]*\([ \t\n\r\v\f]*([-0-9a-zA-Z.+*/?<>_]{1,127})").match(msg)
    if not m:
        return ("error", "(error illegal_command_form)")
    if m.group(1) != "init":
        return ("command", msg)
    version = 3.0
    j = _scan_literal(msg, 0, " ( init ( version")
    if j is not None:
        got = scan_double(msg, j)
        if got is not None:
            version = got[0]
    if not version >= 1.0:
        return ("error", "(error illegal_command_form)")
    return ("init", version)


def parse_olcoach_init(msg: str) -> tuple:
    """A datagram from an unknown address on the online-coach port.

    Returns ``("init", team, coach_name, version)`` or ``("error", reply_text)``.
    """
    if not msg.startswith("(init"):
        return ("error", "(error illegal_command_form)")
    i = _scan_literal(msg, 0, " ( init ")
    if i is None:
        return ("error", "(error illegal_command_form)")
    m = _TEAM_RE.match(msg, i)
    if not m:
        return ("error", "(error illegal_command_form)")
    team = m.group()
    i = _skip_ws(msg, m.end())
    coach_name = ""
    if i < len(msg) and msg[i] != "(":
        mc = _COACH_NAME_RE.match(msg, i)
        if not mc:
            return ("error", "(error illegal_command_form)")
        coach_name = mc.group()
        i = _skip_ws(msg, mc.end())
        if i < len(msg) and msg[i] not in "()" and msg[i] not in _WS:
            return ("error", "(error illegal_coachname_or_too_long_coachname)")
    while i < len(msg) and msg[i] != "(":
        i += 1
    version = 5.0
    if msg.startswith("(version", i):
        got = _scan_version(msg, i)
        if got is None:
            return ("error", "(error illegal_command_form)")
        version, i = got
        if i < len(msg) and msg[i] not in "()" and msg[i] not in _WS:
            return ("error", "(error illegal_client_version)")
        if version < 5.0:
            return ("error", "(error illegal_client_version)")
    return ("init", team, coach_name, version)


# SAY_MESSAGE_SCAN_FORMAT, " ( %s %[-0-9a-zA-Z ().+*/?<>_]": no quotes; sscanf's whitespace
# and %s never give back what they read (possessive here), and the set must match once
_SAY = re.compile(r"[ \t\n\r\v\f]*+\([ \t\n\r\v\f]*+[^ \t\n\r\v\f]++[ \t\n\r\v\f]*+"
                  r"([-0-9a-zA-Z ().+*/?<>_]+)")


def scan_say_message(text: str, size: int) -> str | None:
    """A trainer's or pre-v7 online coach's ``(say …)`` as rcssserver reads it: the scan above,
    then ``chop_last_parenthesis`` (cut to ``size``, else drop one trailing ``)``); None when
    rcssserver answers ``(error illegal_command_form)``."""
    m = _SAY.match(text)
    if not m:
        return None
    msg = m.group(1)
    if len(msg) > size:
        return msg[:size]
    return msg[:-1] if msg.endswith(")") else msg
