"""Watkins Q(lambda) and Boltzmann selection against hand-computed values."""

import numpy as np
import pytest

from agents.learning import QLambda, boltzmann, greedy, is_greedy, uniform


def test_two_step_example_with_greedy_next_action_keeps_the_trace():
    # alpha 0.5, gamma 0.9, lambda 0.8; Q(s0) = [0.5, 0], Q(s1) = [1, 0].
    q = QLambda([(2, 2)], alpha=0.5, gamma=0.9, lam=0.8)
    q.tables[0][:] = [[0.5, 0.0], [1.0, 0.0]]
    q.begin_episode()
    # Step 1: (s0, a0) -> r = 1, s1, a' = 0 (greedy). delta = 1 + 0.9 * 1 - 0.5 = 1.4.
    q.update(0, 0, 0, 1.0, 0, 1, 0, terminal=False)
    assert q.tables[0][0, 0] == pytest.approx(0.5 + 0.5 * 1.4)  # 1.2
    assert q.traces() == {0: pytest.approx(0.9 * 0.8)}
    # Step 2: (s1, a0) -> r = 2, terminal. delta = 2 - 1 = 1; both visited pairs move.
    q.update(0, 1, 0, 2.0, 0, 0, -1, terminal=True)
    assert q.tables[0][1, 0] == pytest.approx(1.5)
    assert q.tables[0][0, 0] == pytest.approx(1.2 + 0.5 * 1.0 * 0.72)  # 1.56
    assert q.traces() == {}


def test_non_greedy_next_action_cuts_the_traces():
    q = QLambda([(2, 2)], alpha=0.5, gamma=0.9, lam=0.8)
    q.tables[0][:] = [[0.5, 0.0], [1.0, 0.0]]
    q.begin_episode()
    # a' = 1 is exploratory: the target still uses max Q(s1) (Watkins), but the trace is cut.
    q.update(0, 0, 0, 1.0, 0, 1, 1, terminal=False)
    assert q.tables[0][0, 0] == pytest.approx(1.2)
    assert q.traces() == {}
    q.update(0, 1, 1, 2.0, 0, 0, -1, terminal=True)  # delta = 2 - 0
    assert q.tables[0][1, 1] == pytest.approx(1.0)
    assert q.tables[0][0, 0] == pytest.approx(1.2)  # no credit flowed back


@pytest.mark.parametrize(
    ("replacing", "expected"), [(True, 0.475), (False, 0.95 - 0.5 * 0.95 * 1.72)]
)
def test_revisit_replacing_versus_accumulating(replacing, expected):
    q = QLambda([(1, 2)], alpha=0.5, gamma=0.9, lam=0.8, replacing=replacing)
    q.tables[0][0] = [1.0, 0.0]
    q.begin_episode()
    q.update(0, 0, 0, 0.0, 0, 0, 0, terminal=False)  # delta = 0.9 - 1 = -0.1 -> Q = 0.95
    assert q.tables[0][0, 0] == pytest.approx(0.95)
    q.update(0, 0, 0, 0.0, 0, 0, -1, terminal=True)  # delta = -0.95, e = 1 or 1.72
    assert q.tables[0][0, 0] == pytest.approx(expected)


def test_a_step_into_another_role_bootstraps_from_that_roles_table():
    q = QLambda([(2, 2), (1, 3)], alpha=0.5, gamma=0.9, lam=0.8)
    q.tables[1][0] = [0.0, 2.0, 1.0]
    q.begin_episode()
    q.update(0, 0, 0, 0.0, 1, 0, 1, terminal=False)  # delta = 0.9 * 2
    assert q.tables[0][0, 0] == pytest.approx(0.9)
    q.update(1, 0, 1, 10.0, 0, 0, -1, terminal=True)  # delta = 10 - 2 = 8
    assert q.tables[1][0, 1] == pytest.approx(6.0)
    assert q.tables[0][0, 0] == pytest.approx(0.9 + 0.5 * 8 * 0.72)  # one trace over both tables
    assert q.index(1, 0, 2) == 2 * 2 + 2


def test_boltzmann_follows_the_softmax_of_equation_iv6():
    rng = np.random.default_rng(3)
    row = np.array([1.0, 0.0, -1.0, 2.0])
    for temperature in (1.0, 0.5):
        counts = np.bincount([boltzmann(row, temperature, rng) for _ in range(20000)], minlength=4)
        p = np.exp(row / temperature) / np.exp(row / temperature).sum()
        assert np.allclose(counts / 20000, p, atol=0.015)


def test_boltzmann_is_reproducible_and_handles_large_values():
    row = np.array([1000.0, 999.0])
    a = [boltzmann(row, 1.0, np.random.default_rng(1)) for _ in range(5)]
    b = [boltzmann(row, 1.0, np.random.default_rng(1)) for _ in range(5)]
    assert a == b
    assert all(x in (0, 1) for x in a)


def test_greedy_and_uniform():
    assert greedy(np.array([0.0, 3.0, 3.0, 1.0])) == 1
    assert is_greedy(np.array([0.0, 3.0, 3.0]), 2)
    assert not is_greedy(np.array([0.0, 3.0, 3.0]), 0)
    rng = np.random.default_rng(0)
    counts = np.bincount([uniform(5, rng) for _ in range(5000)], minlength=5)
    assert counts.min() > 900


def test_a_copied_learner_reads_and_writes_its_own_vector():
    import copy

    q = QLambda([(2, 2), (1, 3)])
    twin = copy.deepcopy(q)
    twin.tables[1][0, 2] = 5.0
    assert twin.row(1, 0)[2] == 5.0 and twin.q[-1] == 5.0
    assert q.q[-1] == 0.0


def test_select_and_best_use_the_tables():
    q = QLambda([(1, 3)])
    q.tables[0][0] = [0.0, 50.0, 0.0]
    assert q.best(0, 0) == 1
    assert q.select(0, 0, 1.0, np.random.default_rng(0)) == 1  # exp(-50) elsewhere


def test_plain_and_compiled_learners_give_the_same_numbers() -> None:
    """The soccer learners run the core as plain Python (``compiled=False``), the carry-track's
    loops as numba kernels: the same functions, so the same choices, draws and tables bit for
    bit (``math.exp`` is the C library's exp, which numba calls too)."""
    shapes = [(5, 2), (3, 3)]
    plain, fast = (QLambda(shapes, alpha=0.3, gamma=0.9, lam=0.8, compiled=c) for c in (False, True))
    r_plain, r_fast, walk = (np.random.default_rng(s) for s in (11, 11, 12))
    for step in range(3000):
        if step % 40 == 0:
            plain.begin_episode()
            fast.begin_episode()
        role = int(walk.integers(0, 2))
        state = int(walk.integers(0, shapes[role][0]))
        temperature = float(walk.choice([0.05, 1.0, 7.0]))
        a = plain.select(role, state, temperature, r_plain)
        assert a == fast.select(role, state, temperature, r_fast)
        assert plain.best(role, state) == fast.best(role, state)
        nxt_role = int(walk.integers(0, 2))
        nxt = int(walk.integers(0, shapes[nxt_role][0]))
        args = (role, state, a, float(walk.normal(0, 3)), nxt_role, nxt,
                int(walk.integers(-1, shapes[nxt_role][1])), bool(walk.random() < 0.05))
        plain.update(*args)
        fast.update(*args)
    assert plain.q.tobytes() == fast.q.tobytes() and plain.traces() == fast.traces()
    assert r_plain.bit_generator.state == r_fast.bit_generator.state


def test_a_soccer_learner_does_not_load_numba() -> None:
    """An attacker's start: the learner is plain Python, so numba (a second of CPU to import
    and initialise) is never loaded; the carry-track's kernels still come from the package."""
    import subprocess
    import sys

    code = ("import sys, agents.passing.attacker as a; a.warm_up(); "
            "assert 'numba' not in sys.modules, 'numba loaded'; "
            "from agents.learning import boltzmann; assert hasattr(boltzmann, 'py_func')")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
