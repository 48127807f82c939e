"""Angle and bound helpers every physics rule uses, in rcssserver's arithmetic.

They sit at the bottom of ``server/physics`` so that kick, the step and the sensors need not
import one rule's module (stamina) to normalise an angle: array forms for the vectorised
statements, compiled scalar forms (numba, inlined) for the kernels.
"""

from __future__ import annotations

import math

import numpy as np

from server.physics.compiled import njit

DEG2RAD = np.pi / 180.0
RAD2DEG = 180.0 / np.pi


INT_INDEFINITE = -0x80000000  # x86's (int) of NaN, infinity or a double outside int's range


def int_cast(v: float) -> int:
    """C's ``(int)v`` as rcssserver's x86 build computes it: truncation, and ``INT_MIN`` where
    Python's ``int`` would raise (a trainer may put the ball at nan or inf; the messages that
    print its angles must still go out, as rcssserver's do)."""
    if not math.isfinite(v):
        return INT_INDEFINITE
    n = math.trunc(v)
    return n if -0x80000000 <= n < 0x80000000 else INT_INDEFINITE


def c_cos(a: float) -> float:
    """``std::cos``: nan for an infinite angle, where ``math.cos`` raises."""
    return math.cos(a) if math.isfinite(a) else math.nan


def c_sin(a: float) -> float:
    """``std::sin``: nan for an infinite angle, where ``math.sin`` raises."""
    return math.sin(a) if math.isfinite(a) else math.nan


def rint_int(v: float) -> int:
    """``(int)rint(v)``: round half to even, then :func:`int_cast`."""
    return int_cast(float(round(v))) if math.isfinite(v) else INT_INDEFINITE


def normalize_rad(a: np.ndarray) -> np.ndarray:
    """rcssserver's ``normalize_angle``: fmod beyond 2 pi, then one wrap into [-pi, pi]."""
    a = np.asarray(a, dtype=np.float64)
    if a.size and -np.pi <= a.min() and a.max() <= np.pi:
        return a
    two_pi = 2.0 * np.pi
    a = np.where(np.abs(a) > two_pi, np.fmod(a, two_pi), a)
    a = np.where(a < -np.pi, a + two_pi, a)
    return np.where(a > np.pi, a - two_pi, a)


def clamp(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """rcss::bound / std::clamp (np.clip's per-call cost is high for 22 values)."""
    return np.minimum(np.maximum(x, lo), hi)


@njit(cache=True, inline="always")
def bound(x, lo, hi):  # pragma: no cover
    """``rcss::bound`` for one double, compiled (:func:`clamp` for arrays)."""
    return _fmin(_fmax(x, lo), hi)


@njit(cache=True, inline="always")
def normalize_angle(a):  # pragma: no cover
    """rcssserver's ``normalize_angle`` for one double, compiled (:func:`normalize_rad` for arrays)."""
    two_pi = 2.0 * math.pi
    if abs(a) > two_pi:
        a = np.fmod(a, two_pi)
    if a < -math.pi:
        a = a + two_pi
    if a > math.pi:
        a = a - two_pi
    return a


@njit(cache=True, inline="always")
def _fmin(a, b):  # pragma: no cover
    """np.minimum for two finite doubles."""
    return a if a <= b else b


@njit(cache=True, inline="always")
def _fmax(a, b):  # pragma: no cover
    """np.maximum for two finite doubles."""
    return a if a >= b else b
