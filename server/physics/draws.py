"""numpy's ``Generator.random()`` inside compiled code, on the Generator's own state.

Why: a step asked the stadium's Generator for a few uniform draws between its compiled passes
(the dash's turning noise, the players' noise radii, directions and wind), each a Python call
and a new array, and every pass around them a call of its own. Drawing inside the passes lets
the step run them as one call. The draws must stay numpy's, bit for bit and in the same order,
so that a seeded game is the same game: so the compiled code advances the very state of the
Generator's PCG64 bit generator (through a view of its memory) exactly as numpy's
``pcg64_next64`` does, and turns it into a double as ``next_double`` does. Before and after,
the Generator itself goes on from where the compiled draws left it. Doubles leave the
bit generator's kept 32-bit half alone, as numpy's ``random`` does; a permutation draws
32-bit halves and keeps one, as numpy's ``permutation`` does (:func:`buffer_view`).

:func:`state_view` gives the view, or None for another bit generator (the caller then draws
through the Generator as before). The compiled draws do not take the bit generator's lock: a
stadium and its Generator live in one thread.
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np

from server.physics.compiled import njit

__all__ = ["state_view", "buffer_view", "next_double", "fill", "permutation", "permuted"]

# PCG_DEFAULT_MULTIPLIER_128 of numpy's pcg64.h, as its two 64-bit halves
_MULT_HI = np.uint64(2549297995355413924)
_MULT_LO = np.uint64(4865540595714422341)
_MASK32 = np.uint64(0xFFFFFFFF)
_S11 = np.uint64(11)
_S32 = np.uint64(32)
_S58 = np.uint64(58)
_S63 = np.uint64(63)
_ONE = np.uint64(1)
_ZERO = np.uint64(0)
_TO_DOUBLE = 1.0 / 9007199254740992.0  # 2**-53


@njit(cache=True, inline="always")
def _next64(st):  # pragma: no cover
    """``pcg64_next64``: ``state = state * MULT + inc`` (128 bits, kept as the low and high
    words ``st[0]``, ``st[1]``; ``inc`` in ``st[2]``, ``st[3]``), then the XSL-RR output of the
    new state."""
    lo = st[0]
    hi = st[1]
    a0 = lo & _MASK32
    a1 = lo >> _S32
    b0 = _MULT_LO & _MASK32
    b1 = _MULT_LO >> _S32
    p00 = a0 * b0
    p01 = a0 * b1
    p10 = a1 * b0
    mid = (p00 >> _S32) + (p01 & _MASK32) + (p10 & _MASK32)
    carry_hi = a1 * b1 + (p01 >> _S32) + (p10 >> _S32) + (mid >> _S32)  # high word of lo * M_lo
    new_lo = lo * _MULT_LO
    new_hi = carry_hi + hi * _MULT_LO + lo * _MULT_HI
    out_lo = new_lo + st[2]
    out_hi = new_hi + st[3] + (_ONE if out_lo < new_lo else _ZERO)
    st[0] = out_lo
    st[1] = out_hi
    x = out_hi ^ out_lo
    rot = out_hi >> _S58
    if rot != _ZERO:
        x = (x >> rot) | (x << ((_ZERO - rot) & _S63))
    return x


@njit(cache=True, inline="always")
def next_double(st):  # pragma: no cover
    """One ``Generator.random()``: the top 53 bits of ``_next64`` times 2**-53."""
    return np.float64(_next64(st) >> _S11) * _TO_DOUBLE


@njit(cache=True, inline="always")
def _next32(st, buf):  # pragma: no cover
    """``pcg64_next32``: the half kept from the last 64-bit draw if there is one
    (``buf[0]`` has_uint32, ``buf[1]`` uinteger), else the low half of a new one, keeping the
    high half."""
    if buf[0] != 0:
        buf[0] = 0
        return np.uint64(buf[1])
    x = _next64(st)
    buf[0] = 1
    buf[1] = np.uint32(x >> _S32)
    return x & _MASK32


@njit(cache=True)
def permutation(st, buf, n, out):  # pragma: no cover
    """``out[:n] = Generator.permutation(n)``: Fisher-Yates from the end, each index drawn by
    numpy's ``random_interval`` (32-bit draws masked to the bound's bits, rejected above it)."""
    for i in range(n):
        out[i] = i
    for i in range(n - 1, 0, -1):
        mx = np.uint64(i)
        mask = mx
        mask |= mask >> np.uint64(1)
        mask |= mask >> np.uint64(2)
        mask |= mask >> np.uint64(4)
        mask |= mask >> np.uint64(8)
        mask |= mask >> np.uint64(16)
        v = _next32(st, buf) & mask
        while v > mx:
            v = _next32(st, buf) & mask
        j = np.int64(v)
        t = out[j]
        out[j] = out[i]
        out[i] = t


@njit(cache=True)
def fill(st, out, n):  # pragma: no cover
    """``out[:n] = Generator.random(n)``."""
    for i in range(n):
        out[i] = next_double(st)


_VIEWS: dict[int, tuple[Any, np.ndarray]] = {}
_BUFFERS: dict[int, tuple[Any, np.ndarray]] = {}


def buffer_view(rng: np.random.Generator) -> np.ndarray | None:
    """``rng``'s PCG64 kept 32-bit half (has_uint32, uinteger) as a uint32 array over the bit
    generator's memory (``pcg64_state``, after its pointer), or None where
    :func:`state_view` is None or the memory does not hold what the state says."""
    hit = _BUFFERS.get(id(rng))
    if hit is not None and hit[0] is rng:
        return hit[1]
    if state_view(rng) is None:
        return None
    bitgen = rng.bit_generator
    view = np.ctypeslib.as_array((ctypes.c_uint32 * 2).from_address(
        bitgen.ctypes.state_address + ctypes.sizeof(ctypes.c_void_p)))
    state = bitgen.state
    if (int(view[0]) != int(state["has_uint32"]) or int(view[1]) != int(state["uinteger"])):
        return None
    if len(_BUFFERS) > 8:
        _BUFFERS.clear()
    _BUFFERS[id(rng)] = (rng, view)
    return view


def state_view(rng: np.random.Generator) -> np.ndarray | None:
    """The four 64-bit words of ``rng``'s PCG64 state (low, high, inc low, inc high) as a
    uint64 array over the bit generator's own memory, or None if it is not numpy's PCG64 on a
    little-endian machine (whose 128-bit words numpy keeps low half first)."""
    hit = _VIEWS.get(id(rng))
    if hit is not None and hit[0] is rng:
        return hit[1]
    bitgen = getattr(rng, "bit_generator", None)
    if type(bitgen) is not np.random.PCG64 or np.little_endian is False:
        return None
    ptr = ctypes.c_void_p.from_address(bitgen.ctypes.state_address).value
    view = np.ctypeslib.as_array((ctypes.c_uint64 * 4).from_address(ptr))
    state = bitgen.state["state"]
    words = (state["state"] & 0xFFFFFFFFFFFFFFFF, state["state"] >> 64,
             state["inc"] & 0xFFFFFFFFFFFFFFFF, state["inc"] >> 64)
    if tuple(int(w) for w in view) != words:  # not the layout numpy's source has: draw as before
        return None
    if len(_VIEWS) > 8:
        _VIEWS.clear()
    _VIEWS[id(rng)] = (rng, view)  # the Generator is kept: its id stays its own
    return view


_ORDER = np.zeros(64, dtype=np.int64)


def permuted(rng: np.random.Generator, n: int) -> list[int]:
    """``rng.permutation(n).tolist()``, drawn by :func:`permutation` when ``rng`` is numpy's
    PCG64 (the same list, the Generator left the same). Why: the stadium shuffles its players
    for every sense_body and visual tick, and numpy's call and its array were most of that."""
    st = state_view(rng)
    buf = buffer_view(rng) if st is not None else None
    if buf is None or n > _ORDER.shape[0]:
        return rng.permutation(n).tolist()
    permutation(st, buf, n, _ORDER)
    return _ORDER[:n].tolist()
