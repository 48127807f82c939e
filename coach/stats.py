"""Means and 95 % confidence intervals over seeds, the way a paper reports them.

Why Student's t and not ``1.96 * sd``: a study has a handful of seeds (5 by default), and with
n = 5 the normal quantile understates the interval by 30 %. The half-width is
``t(0.975, n - 1) * s / sqrt(n)`` with ``s`` the sample standard deviation (ddof = 1). The
quantiles are the standard table's (no scipy needed); a degree of freedom missing from it uses
the next smaller one listed, which only widens the interval.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["t975", "mean_ci", "format_ci"]

#: two-sided 95 % quantiles of Student's t by degrees of freedom
_T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
         9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131,
         16: 2.120, 17: 2.110, 18: 2.101, 19: 2.093, 20: 2.086, 25: 2.060, 30: 2.042,
         40: 2.021, 60: 2.000, 120: 1.980}


def t975(df: int) -> float:
    """The 0.975 quantile of Student's t with ``df`` degrees of freedom (>= 1)."""
    if df < 1:
        raise ValueError("need at least 1 degree of freedom")
    if df > 120:
        return 1.960
    return _T975[max(k for k in _T975 if k <= df)]


def mean_ci(values: Sequence[float | None]) -> tuple[float | None, float | None, int]:
    """(mean, 95 % half-width, n) of the values that are not None; half-width None if n < 2."""
    xs = [float(v) for v in values if v is not None and not math.isnan(float(v))]
    n = len(xs)
    if n == 0:
        return None, None, 0
    m = sum(xs) / n
    if n < 2:
        return m, None, n
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return m, t975(n - 1) * s / math.sqrt(n), n


def format_ci(mean: float | None, half: float | None, digits: int = 1) -> str:
    """``55.8 ± 2.1`` (or ``55.8`` for one seed, ``-`` for none)."""
    if mean is None:
        return "-"
    if half is None:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ± {half:.{digits}f}"
