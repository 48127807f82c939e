"""A player's plain datagram read and applied in one compiled call.

Most of a match's datagrams are a body command, maybe a ``turn_neck``, and ``(done)``:
``(dash 63.2)(turn_neck -12.5)(done)``. The stadium reads each one through the player grammar's
fast path (``server.net.player_parser``: the regular expression, a ``Command`` per command, the
numbers), then the command handlers (``server.player_commands``) and ``Commands``' methods; at
six players that was some 8 µs a datagram. :func:`take` does the same for datagrams made only
of ``dash`` (one or two numbers), ``turn``, ``turn_neck``, ``kick`` (two numbers), ``catch``
and ``done``, spelled as the fast path's pattern takes them (single spaces, numbers that are
an INT of at most 9 digits or a REAL without exponent), straight into the cycle's
``Commands`` arrays, with the handlers' rules: a body command only if the slot has none yet
this cycle, its legs only if they have none, the first ``turn_neck`` only, nothing for a
disabled player but ``done``. Anything else, however little, is left untouched for the Python
path (``take`` returns -1 having changed nothing), so every datagram still reads as it did.

Numbers: an INT is ``float(int(text))`` (``-0`` is 0.0), a REAL ``float(text)``, computed as
its digits over a power of ten when both are exact doubles (at most 15 digits and 22
decimals: one correctly rounded division, which is what ``float`` gives); a longer REAL is
left to the Python path.
"""

from __future__ import annotations

import numpy as np

from server.physics import commands as C
from server.physics.compiled import njit
from server.sensors.see_numtext import POW10  # exact doubles, shared with the number writer

__all__ = ["take", "warm_up"]

_MAX_COMMANDS = 16
_NONE = C.NONE
_DASH = C.DASH
_TURN = C.TURN
_KICK = C.KICK
_CATCH = C.CATCH
_LEG_NONE = C.LEG_NONE
_LEG_DASH = C.LEG_DASH
_LEG_OTHER = C.LEG_OTHER
# command codes of this reader (the body kinds above, then these)
_NECK = 100
_DONE = 101


@njit(cache=True)
def _word(buf, p, n):  # pragma: no cover
    """The command word at ``p`` (just after its "("): (code, arity low, arity high, end), or
    code -1."""
    # dash, turn, turn_neck, kick, catch, done; compared byte by byte (ASCII)
    e = p
    while e < n and buf[e] != 32 and buf[e] != 41:  # space, ")"
        e += 1
    k = e - p
    if k == 4:
        b0, b1, b2, b3 = buf[p], buf[p + 1], buf[p + 2], buf[p + 3]
        if b0 == 100 and b1 == 97 and b2 == 115 and b3 == 104:  # dash
            return _DASH, 1, 2, e
        if b0 == 116 and b1 == 117 and b2 == 114 and b3 == 110:  # turn
            return _TURN, 1, 1, e
        if b0 == 107 and b1 == 105 and b2 == 99 and b3 == 107:  # kick
            return _KICK, 2, 2, e
        if b0 == 100 and b1 == 111 and b2 == 110 and b3 == 101:  # done
            return _DONE, 0, 0, e
    elif k == 5:
        if (buf[p] == 99 and buf[p + 1] == 97 and buf[p + 2] == 116 and buf[p + 3] == 99
                and buf[p + 4] == 104):  # catch
            return _CATCH, 1, 1, e
    elif k == 9:
        # turn_neck
        if (buf[p] == 116 and buf[p + 1] == 117 and buf[p + 2] == 114 and buf[p + 3] == 110
                and buf[p + 4] == 95 and buf[p + 5] == 110 and buf[p + 6] == 101
                and buf[p + 7] == 99 and buf[p + 8] == 107):
            return _NECK, 1, 1, e
    return -1, 0, 0, e


@njit(cache=True)
def _number(buf, p, n):  # pragma: no cover
    """The number at ``p``, as the fast path reads it: (ok, value, end). ``end`` is the first
    byte after it, which must be a space or ")"."""
    neg = False
    if p < n and (buf[p] == 43 or buf[p] == 45):  # + -
        neg = buf[p] == 45
        p += 1
    m = 0
    digits = 0
    frac = -1  # decimals after the point; -1: no point
    while p < n:
        c = buf[p]
        if 48 <= c <= 57:
            if digits >= 15:
                return False, 0.0, p
            m = m * 10 + (c - 48)
            digits += 1
            if frac >= 0:
                frac += 1
        elif c == 46 and frac < 0:  # "."
            frac = 0
        else:
            break
        p += 1
    if p >= n or (buf[p] != 32 and buf[p] != 41):
        return False, 0.0, p
    if frac < 0:  # INT: 1 to 9 digits, through int (so -0 is 0.0)
        if digits == 0 or digits > 9:
            return False, 0.0, p
        return True, float(-m if neg else m), p
    if frac == 0 or frac > 22:  # REAL: at least one decimal
        return False, 0.0, p
    v = float(m) / POW10[frac]
    return True, (-v if neg else v), p


@njit(cache=True)
def take(buf, n, active, slot, kind, arg1, arg2, foul, leg_kind, leg_power, leg_dir,
         turn_neck_moment):  # pragma: no cover
    """Read ``buf[:n]`` and, when all of it is of the plain form, apply it to ``slot``'s row
    of the cycle's Commands arrays; returns -1 (nothing applied), else 1 if it held a
    ``(done)`` and 0 if not."""
    codes = np.empty(_MAX_COMMANDS, dtype=np.int64)
    a1 = np.zeros(_MAX_COMMANDS)
    a2 = np.zeros(_MAX_COMMANDS)
    k = 0
    p = 0
    if n == 0:
        return -1
    while p < n:
        if k >= _MAX_COMMANDS or buf[p] != 40:  # "("
            return -1
        code, lo, hi, p = _word(buf, p + 1, n)
        if code < 0:
            return -1
        count = 0
        while p < n and buf[p] == 32 and count < hi:
            ok, v, p = _number(buf, p + 1, n)
            if not ok:
                return -1
            if count == 0:
                a1[k] = v
            else:
                a2[k] = v
            count += 1
        if count < lo or p >= n or buf[p] != 41:  # ")"
            return -1
        codes[k] = code
        k += 1
        p += 1
    done = 0
    for i in range(k):
        code = codes[i]
        if code == _DONE:
            done = 1
            continue
        if not active[slot]:
            continue
        if code == _NECK:
            if np.isnan(turn_neck_moment[slot]):
                turn_neck_moment[slot] = a1[i]
            continue
        if kind[slot] != _NONE:
            continue
        kind[slot] = code
        arg1[slot] = a1[i]
        arg2[slot] = a2[i]
        foul[slot] = False
        if code == _DASH or code == _TURN:
            leg = _LEG_DASH if code == _DASH else _LEG_OTHER
            for side in range(2):
                if leg_kind[side, slot] != _LEG_NONE:
                    continue
                leg_kind[side, slot] = leg
                if leg == _LEG_DASH:
                    leg_power[side, slot] = a1[i]
                    leg_dir[side, slot] = a2[i]
    return done


def warm_up() -> None:
    """Compile (or load) the reader before the server listens."""
    cmds = C.Commands.blank()
    active = np.ones(cmds.kind.shape[0], dtype=np.bool_)
    data = b"(dash 50.5 -10)(turn_neck 3)(done)"
    take(np.frombuffer(data, dtype=np.uint8), len(data), active, 0, cmds.kind, cmds.arg1,
         cmds.arg2, cmds.foul, cmds.leg_kind, cmds.leg_power, cmds.leg_dir,
         cmds.turn_neck_moment)
