"""A decision-level Q(lambda) learner: the shared Watkins core driven one meta-action at a time.

Why a wrapper: the soccer learners decide only when a meta-action ends, so a "step" of
Q(lambda) spans several server cycles. The reward of a step is the sum of what the agent
perceived between two decisions (an SMDP step with the thesis's per-decision discount). The
update for decision k is made at decision k+1, once its action is chosen, because Watkins'
trace cut needs to know whether that action is greedy. Every table of an agent lives in one
``agents.learning.QLambda`` so a step from one role into another bootstraps from the other
role's table and one set of traces spans both (the thesis's "as if one table").
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from agents.learning.q_lambda import QLambda
from agents.learning.selection import boltzmann, greedy

__all__ = ["LearnConfig", "DecisionLearner", "warm_up"]


@dataclass(frozen=True)
class LearnConfig:
    """The thesis's parameters: Watkins Q(lambda) alpha 0.2, gamma 0.95, lambda 0.9, T = 1."""

    alpha: float = 0.2
    gamma: float = 0.95
    lam: float = 0.9
    temperature: float = 1.0
    replacing: bool = True


class DecisionLearner:
    """Q(lambda) over named role tables; ``learn=False`` plays greedily and never updates."""

    def __init__(self, names: Sequence[str], shapes: Sequence[tuple[int, int]], cfg: LearnConfig,
                 rng: np.random.Generator, learn: bool = True) -> None:
        self.names = list(names)
        self.cfg = cfg
        self.rng = rng
        self.learn = learn
        # plain Python, not the numba kernels (the same numbers): a decision every few cycles
        # does not pay for the second numba takes to load at a client's start
        self.q = QLambda(shapes, alpha=cfg.alpha, gamma=cfg.gamma, lam=cfg.lam,
                         replacing=cfg.replacing, compiled=False)
        self.pending: tuple[int, int, int] | None = None
        self.acc = 0.0
        self.episode_return = 0.0
        self.decisions = 0

    def begin_episode(self) -> None:
        self.q.begin_episode()
        self.pending = None
        self.acc = 0.0
        self.episode_return = 0.0
        self.decisions = 0

    def reward(self, r: float) -> None:
        """Add a perceived reward to the step in progress."""
        self.acc += r
        self.episode_return += r

    def decide(self, role: int, state: int, action: int | None = None) -> int:
        """Choose an action in ``state`` of ``role``'s table and learn from the previous step.

        ``action`` given: a baseline policy chose it (random, oracle); the step is still counted
        and its rewards summed, so a baseline's returns read like the learner's."""
        row = self.q.row(role, state)
        if action is not None:
            a = int(action)
        elif self.learn:
            a = int(boltzmann(row, self.cfg.temperature, self.rng))
        else:
            a = int(greedy(row))
        if self.pending is not None and self.learn:
            self.q.update(*self.pending, self.acc, role, state, a, False)
        self.pending = (role, state, a)
        self.acc = 0.0
        self.decisions += 1
        return a

    def end_episode(self, final_reward: float, terminal: bool,
                    role: int = 0, state: int = 0) -> None:
        """Close the last step: a terminal target, or (time cap) a bootstrap from (role, state)."""
        self.reward(final_reward)
        if self.pending is not None and self.learn:
            if terminal:
                self.q.update(*self.pending, self.acc, 0, 0, -1, True)
            else:
                self.q.update(*self.pending, self.acc, role, state, -1, False)
        self.pending = None
        self.acc = 0.0

    def save(self, path: Path, **meta: object) -> None:
        tables = {n: np.asarray(t) for n, t in zip(self.names, self.q.tables, strict=True)}
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez(tmp, **tables, **{f"meta_{k}": np.asarray(v) for k, v in meta.items()})
        tmp.replace(path)

    def load(self, path: Path) -> None:
        with np.load(path) as data:
            for name, table in zip(self.names, self.q.tables, strict=True):
                arr = data[name]
                if arr.shape != table.shape:
                    raise ValueError(f"{path}: table {name} has shape {arr.shape}, "
                                     f"expected {table.shape}")
                table[...] = arr


def warm_up() -> None:
    """Run a scratch learner once, before connecting: the first decision in the game then finds
    its code paths loaded. (The learner is plain Python now; before, this loaded the compiled
    kernels, which on a busy machine outlasted a synch cycle.)"""
    scratch = DecisionLearner(["a", "b"], [(2, 2), (2, 3)], LearnConfig(),
                              np.random.default_rng(0))
    scratch.begin_episode()
    scratch.decide(0, 0)
    scratch.decide(1, 1)
    scratch.end_episode(1.0, terminal=True)
    greedy(scratch.q.row(0, 0))
