"""Watkins' Q(lambda) with eligibility traces over one or more role tables.

This is the algorithm of the thesis's Figure II.6 (Sutton & Barto, 1998, Figure 7.14):

    Take a, observe r, s'; choose a' from s' (Boltzmann); a* <- argmax_b Q(s', b)
    (if a' ties for the max, a* <- a')
    delta  <- r + gamma Q(s', a*) - Q(s, a)        (delta <- r - Q(s, a) if s' is terminal)
    e(s,a) <- e(s,a) + 1   (accumulating)   or   e(s,a) <- 1   (replacing)
    for all (s, a): Q(s, a) <- Q(s, a) + alpha delta e(s, a)
                    e(s, a) <- gamma lambda e(s, a)   if a' = a*,   else e(s, a) <- 0

An agent with roles owns one table per role (e.g. "without object" and "with object"). The
thesis lets learning flow across a role switch "as if one table": the TD target of a step into
another role bootstraps from that role's table, and one set of traces spans all tables. We get
exactly that by storing every role table of an agent in one flat vector (each table a reshaped
view of its slice), so a trace is just a flat index.

Traces are kept sparse: an episode since the last cut touches at most one new (s, a) per step,
so the trace is a short list of (flat index, value) instead of a full-size array to decay. The
update ``watkins_step`` is written once, here, as plain Python; :mod:`agents.learning.kernels`
compiles it with numba, and the carry-track's fast training loops call that kernel directly on
the same arrays. ``QLambda`` is the readable face of both: compiled (the default) or plain
(``compiled=False``: the soccer learners, which then never load numba), the same numbers.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from agents.learning import selection


def watkins_step(
    q: np.ndarray,
    trace_index: np.ndarray,
    trace_value: np.ndarray,
    n_traces: int,
    k: int,
    target: float,
    alpha: float,
    gamma_lambda: float,
    replacing: bool,
    keep_traces: bool,
) -> int:
    """One Watkins Q(lambda) update of flat Q-vector ``q`` for the pair at flat index ``k``.

    ``target`` is r + gamma max_b Q(s', b) (or r at a terminal), computed by the caller before
    this update; ``keep_traces`` is "a' is greedy and the episode goes on". The first
    ``n_traces`` entries of ``trace_index``/``trace_value`` are the live traces; the new count
    is returned (0 after a cut). Returns the count so the caller owns no hidden state.
    """
    delta = target - q[k]
    found = False
    for j in range(n_traces):
        if trace_index[j] == k:
            if replacing:
                trace_value[j] = 1.0
            else:
                trace_value[j] += 1.0
            found = True
            break
    if not found:
        trace_index[n_traces] = k
        trace_value[n_traces] = 1.0
        n_traces += 1
    step = alpha * delta
    for j in range(n_traces):
        q[trace_index[j]] += step * trace_value[j]
    if not keep_traces:
        return 0
    for j in range(n_traces):
        trace_value[j] *= gamma_lambda
    return n_traces


class QLambda:
    """Watkins Q(lambda) for one agent over its role tables, all zero-initialised.

    ``shapes`` lists (n_states, n_actions) per role. ``tables[r]`` is role r's table, a view
    into the flat vector ``q``. Call ``begin_episode`` at every episode start, then ``update``
    once per step with the next action already chosen (Watkins needs it to decide the cut).
    """

    def __init__(
        self,
        shapes: Sequence[tuple[int, int]],
        alpha: float = 0.2,
        gamma: float = 0.95,
        lam: float = 0.9,
        replacing: bool = True,
        max_traces: int = 1024,
        compiled: bool = True,
    ) -> None:
        self.alpha, self.gamma, self.lam, self.replacing = alpha, gamma, lam, replacing
        if compiled:
            from agents.learning import kernels as k

            fns = (k.boltzmann, k.greedy, k.is_greedy, k.watkins_step)
        else:
            fns = (selection.boltzmann, selection.greedy, selection.is_greedy, watkins_step)
        self._boltzmann, self._greedy, self._is_greedy, self._watkins_step = fns
        self.shapes = [(int(s), int(a)) for s, a in shapes]
        self.offsets = np.cumsum([0] + [s * a for s, a in self.shapes])
        self.q = np.zeros(int(self.offsets[-1]))
        self.trace_index = np.zeros(max_traces, dtype=np.int64)
        self.trace_value = np.zeros(max_traces)
        self.n_traces = 0

    @property
    def tables(self) -> list[np.ndarray]:
        """Each role's table as a (n_states, n_actions) view of ``q`` (made afresh, so that a
        copied learner's tables are views of its own ``q``)."""
        return [
            self.q[self.offsets[r] : self.offsets[r + 1]].reshape(self.shapes[r])
            for r in range(len(self.shapes))
        ]

    def begin_episode(self) -> None:
        """Clear all eligibility traces (no credit flows across episodes)."""
        self.n_traces = 0

    def index(self, role: int, state: int, action: int) -> int:
        """Flat index of Q(role, state, action) in ``q``."""
        return int(self.offsets[role]) + state * self.shapes[role][1] + action

    def row(self, role: int, state: int) -> np.ndarray:
        """The action values of ``state`` in ``role``'s table (a view)."""
        n_actions = self.shapes[role][1]
        start = int(self.offsets[role]) + state * n_actions
        return self.q[start : start + n_actions]

    def select(self, role: int, state: int, temperature: float, rng: np.random.Generator) -> int:
        """A Boltzmann (equation IV.6) action for ``state`` in ``role``: the learning policy."""
        return int(self._boltzmann(self.row(role, state), temperature, rng))

    def best(self, role: int, state: int) -> int:
        """The greedy action (lowest index on ties): the evaluation policy."""
        return int(self._greedy(self.row(role, state)))

    def traces(self) -> dict[int, float]:
        """The live eligibility traces as {flat index: value}, for inspection and tests."""
        n = self.n_traces
        return dict(zip(self.trace_index[:n].tolist(), self.trace_value[:n].tolist(), strict=True))

    def update(
        self,
        role: int,
        state: int,
        action: int,
        reward: float,
        next_role: int,
        next_state: int,
        next_action: int,
        terminal: bool,
    ) -> None:
        """Learn from one step (s, a) -> r, s' where a' = ``next_action`` was already chosen.

        ``terminal``: s' ends the episode by the rules (target r, no bootstrap). An episode cut
        by a step cap is not terminal: it bootstraps from s' and passes ``next_action=-1`` (no
        next action is taken; the traces are cleared at the next ``begin_episode``).
        """
        if terminal:
            target, keep = float(reward), False
        else:
            nxt = self.row(next_role, next_state)
            target = float(reward) + self.gamma * float(nxt.max())
            keep = next_action >= 0 and bool(self._is_greedy(nxt, next_action))
        self.n_traces = self._watkins_step(
            self.q,
            self.trace_index,
            self.trace_value,
            self.n_traces,
            self.index(role, state, action),
            target,
            self.alpha,
            self.gamma * self.lam,
            self.replacing,
            keep,
        )
