"""Action selection over one row of a Q-table: Boltzmann (softmax) exploration and greedy.

The thesis explores with the Boltzmann distribution of its equation IV.6,

    P(a | s) = exp(Q(s, a) / T) / sum_b exp(Q(s, b) / T),

with temperature T = 1. The functions are written once, here, as plain Python.
:mod:`agents.learning.kernels` compiles these same functions with numba for the carry-track's fast
training loops; the soccer learners, one decision every few cycles, call them as they are and
need not load numba at all (a second of a client's start). Both give the same numbers bit for
bit: ``math.exp`` is the C library's ``exp``, which numba calls too, and numba draws from the
numpy ``Generator`` passed in exactly as numpy does (sharing its state with the caller), one
uniform draw per selection.
"""

from __future__ import annotations

import math

import numpy as np


def boltzmann(q_row: np.ndarray, temperature: float, rng: np.random.Generator) -> int:
    """Draw an action index with probability proportional to exp(Q / T).

    The maximum is subtracted before exponentiating (same distribution, no overflow for large
    Q-values or small T). Exactly one ``rng.random()`` draw is consumed.
    """
    n = q_row.shape[0]
    top = q_row[0]
    for i in range(1, n):
        if q_row[i] > top:
            top = q_row[i]
    weights = np.empty(n)
    total = 0.0
    for i in range(n):
        weights[i] = math.exp((q_row[i] - top) / temperature)
        total += weights[i]
    u = rng.random() * total
    acc = 0.0
    for i in range(n):
        acc += weights[i]
        if u < acc:
            return i
    return n - 1


def greedy(q_row: np.ndarray) -> int:
    """The index of the largest Q-value; ties go to the lowest index (deterministic)."""
    best = 0
    for i in range(1, q_row.shape[0]):
        if q_row[i] > q_row[best]:
            best = i
    return best


def is_greedy(q_row: np.ndarray, action: int) -> bool:
    """True when ``action`` ties for the maximum of the row.

    Watkins' Q(lambda) keeps its traces after such an action (Sutton & Barto's "if a' ties for
    the max, then a* <- a'") and cuts them after any other.
    """
    top = q_row[0]
    for i in range(1, q_row.shape[0]):
        if q_row[i] > top:
            top = q_row[i]
    return q_row[action] == top


def uniform(n_actions: int, rng: np.random.Generator) -> int:
    """A uniformly random action index (the random-policy baseline); one ``rng.random()`` draw."""
    a = int(rng.random() * n_actions)
    return min(a, n_actions - 1)
