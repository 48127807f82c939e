"""Numbers as C's printf writes them, from compiled code, into byte buffers.

rcssserver prints every number through ``std::ostream`` with its default precision, i.e.
``printf("%g")`` for doubles and ``%d`` for ints. The see and sense_body renderers (numba) need
the same text without calling back into Python: :func:`write_g` is ``%g`` for finite doubles,
:func:`write_int` / :func:`write_uint` are ``%d``. Templates are byte strings in which the bytes
``G_MARK`` and ``D_MARK`` stand for the next number.
"""

from __future__ import annotations

import math

import numpy as np

from server.physics.compiled import njit

G_MARK = 1
D_MARK = 2
MAX_MESSAGE = 16384  # buffer per message; a see is at most ~5 KB


@njit(cache=True)
def write_uint(n: int, buf, p: int) -> int:
    k = 1
    m = n
    while m >= 10:
        m //= 10
        k += 1
    for i in range(k - 1, -1, -1):
        buf[p + i] = 48 + n % 10
        n //= 10
    return p + k


@njit(cache=True)
def write_int(v: float, buf, p: int) -> int:
    n = int(v)
    if n < 0:
        buf[p] = 45
        p += 1
        n = -n
    return write_uint(n, buf, p)


POW10 = np.array([10.0**i for i in range(23)])  # exact doubles


@njit(cache=True)
def _pow10(n: int) -> float:
    n = abs(n)
    if n < 23:
        return POW10[n]
    r = POW10[22]
    for _ in range(min(n, 400) - 22):  # inf long before 400; never loop 2**63 times
        r *= 10.0
    return r


@njit(cache=True)
def _scaled(v: float, e: int) -> float:
    """rint(v * 10**(5 - e)) with one correctly rounded scaling step."""
    k = 5 - e
    if k >= 0:
        return np.rint(v * _pow10(k))
    return np.rint(v / _pow10(-k))


@njit(cache=True)
def _write_decimal(m: int, d: int, buf, p: int) -> int:
    """``m / 10**d`` with trailing zeros (and a bare point) removed, as %g prints it."""
    while d > 0 and m % 10 == 0:
        m //= 10
        d -= 1
    if d == 0:
        return write_uint(m, buf, p)
    ip = m // int(POW10[d])
    frac = m - ip * int(POW10[d])
    p = write_uint(ip, buf, p)
    buf[p] = 46
    p += 1
    for k in range(d - 1, -1, -1):
        buf[p] = 48 + (frac // int(POW10[k])) % 10
        p += 1
    return p


@njit(cache=True)
def _digit(mi: int, i: int) -> int:
    """ASCII of digit ``i`` (0 = most significant) of the 6-digit integer ``mi``."""
    return 48 + (mi // int(POW10[5 - i])) % 10


@njit(cache=True)
def write_g(v: float, buf, p: int) -> int:
    """C's ``printf("%g", v)`` (precision 6) into ``buf`` at ``p`` (nan and inf too).

    The 6 significant digits are obtained by one scaling and a rint, which equals printf's
    exact-binary rounding except for values within an ulp of a rounding midpoint; see values
    (quantised to decimal steps) are never there.
    """
    if v != v:
        buf[p] = 110
        buf[p + 1] = 97
        buf[p + 2] = 110
        return p + 3
    if v == math.inf or v == -math.inf:
        # "inf" / "-inf" as printf prints them (a ball the trainer sent to inf); log10 of it
        # used to make the exponent 2**63 and the scaling loop run for ever
        if v < 0.0:
            buf[p] = 45
            p += 1
        buf[p] = 105
        buf[p + 1] = 110
        buf[p + 2] = 102
        return p + 3
    if v == 0.0:
        if math.copysign(1.0, v) < 0.0:
            buf[p] = 45
            p += 1
        buf[p] = 48
        return p + 1
    if v < 0.0:
        buf[p] = 45
        p += 1
        v = -v
    if 1e-4 <= v < 1e5:
        # fast path: v is a decimal with at most 3 places and 6 significant digits (what see
        # carries: k/10 distances, dist_chg products, k/10 dir_chg), printed exactly so
        for d in range(4):
            scaled = v * POW10[d]
            m = np.rint(scaled)
            if abs(scaled - m) <= 1e-9 * m and m < 1000000.0:
                return _write_decimal(int(m), d, buf, p)
    e = int(math.floor(math.log10(v)))
    m = _scaled(v, e)
    if m >= 1000000.0:
        e += 1
        m = _scaled(v, e)
    elif m < 100000.0:
        e -= 1
        m = _scaled(v, e)
    if m >= 1000000.0:  # rounded up to the next power of ten
        e += 1
        m = 100000.0
    mi = int(m)
    last = 5  # index of the last non-zero digit of the 6
    while last > 0 and mi % int(POW10[5 - last + 1]) == 0:
        last -= 1
    if e < -4 or e >= 6:
        buf[p] = _digit(mi, 0)
        p += 1
        if last > 0:
            buf[p] = 46
            p += 1
            for i in range(1, last + 1):
                buf[p] = _digit(mi, i)
                p += 1
        buf[p] = 101
        p += 1
        if e < 0:
            buf[p] = 45
            e = -e
        else:
            buf[p] = 43
        p += 1
        if e < 10:
            buf[p] = 48
            p += 1
        return write_uint(e, buf, p)
    if e >= 0:
        for i in range(e + 1):
            buf[p] = _digit(mi, i)
            p += 1
        if last > e:
            buf[p] = 46
            p += 1
            for i in range(e + 1, last + 1):
                buf[p] = _digit(mi, i)
                p += 1
        return p
    buf[p] = 48
    buf[p + 1] = 46
    p += 2
    for _ in range(-e - 1):
        buf[p] = 48
        p += 1
    for i in range(last + 1):
        buf[p] = _digit(mi, i)
        p += 1
    return p
