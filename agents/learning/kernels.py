"""The learning core compiled with numba, for the carry-track's fast training loops.

The functions are the ones of :mod:`agents.learning.selection` and :mod:`agents.learning.q_lambda`,
written once there as plain Python and compiled here unchanged (numba's cache keeps the machine
code beside their sources). Numba is imported only by this module: a process that needs no fast
loop (a soccer learner deciding every few cycles) never loads it.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from agents.learning import q_lambda, selection

__all__ = ["boltzmann", "greedy", "is_greedy", "uniform", "watkins_step", "warm_up"]

boltzmann = njit(cache=True)(selection.boltzmann)
greedy = njit(cache=True)(selection.greedy)
is_greedy = njit(cache=True)(selection.is_greedy)
uniform = njit(cache=True)(selection.uniform)
watkins_step = njit(cache=True)(q_lambda.watkins_step)


def warm_up() -> None:
    """Compile the kernels, or load them from numba's cache, now (``make install`` runs it)."""
    rng = np.random.default_rng(0)
    row = np.zeros(3)
    boltzmann(row, 1.0, rng)
    greedy(row)
    is_greedy(row, 0)
    uniform(3, rng)
    index, value = np.zeros(4, dtype=np.int64), np.zeros(4)
    watkins_step(np.zeros(4), index, value, 0, 1, 1.0, 0.2, 0.855, True, True)
