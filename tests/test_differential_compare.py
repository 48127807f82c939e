"""compare.py on made-up records: what counts as random, and the statistical tests of it."""

from __future__ import annotations

import numpy as np

from tests.differential.compare import compare


def _trials(values: list[float], period: int = 2) -> dict[str, list[list]]:
    """A trainer record of one trial per value: its ball x at phase 0 of each trial, and a
    field that is the same in every trial."""
    return {"trainer": [[k * period, f"(see_global {k * period} ((b) {v:.6g} 0 0 0))"]
                        for k, v in enumerate(values)]}


def test_a_trial_where_the_references_agree_is_still_a_draw() -> None:
    rng = np.random.default_rng(3)
    ref1, ref2 = list(rng.normal(size=60)), list(rng.normal(size=60))
    ref2[5] = ref1[5]  # the two references agree by chance in trial 5
    ours = list(rng.normal(size=60))
    res = compare([_trials(ref1), _trials(ref2)], _trials(ours), period=2)
    assert res.mismatched == 0, res.mismatches
    # without trials the same chance agreement is a value to match
    res = compare([_trials(ref1), _trials(ref2)], _trials(ours))
    assert any("t10|" in m for m in res.mismatches)


def test_the_spread_of_a_noise_is_tested() -> None:
    rng = np.random.default_rng(4)
    refs = [_trials(list(rng.uniform(-1, 1, 100))) for _ in range(2)]
    same = compare(refs, _trials(list(rng.uniform(-1, 1, 100))), period=2)
    twice = compare(refs, _trials(list(rng.uniform(-2, 2, 100))), period=2)
    assert same.mismatched == 0, same.mismatches
    assert any("differ" in m for m in twice.mismatches)


def _tossed(side: str, n: int = 30) -> dict[str, list[list]]:
    """A player that, after one coin toss of the run, sees the ball in every cycle or never."""
    see = "(see {t} ((b) 5 0))" if side == "l" else "(see {t} ((g r) 40 0))"
    return {"p": [[0, f"(hear 0 referee penalty_onfield_{side})"]]
            + [[t, see.format(t=t)] for t in range(n)]}


def test_a_coin_toss_of_the_run_decides_presence_for_the_whole_run() -> None:
    refs = [_tossed("l"), _tossed("r"), _tossed("l"), _tossed("r")]
    assert compare(refs, _tossed("r")).mismatched == 0
    assert compare(refs, _tossed("l")).mismatched == 0


def test_randomness_is_decided_over_all_reference_runs() -> None:
    refs = [_tossed("l"), _tossed("l"), _tossed("r")]
    # the first two runs agree: with only those, "r" would be a mismatch everywhere
    assert compare(refs[:2], _tossed("r")).mismatched > 0
    assert compare(refs, _tossed("r")).mismatched == 0


def test_json_documents_are_compared_value_by_value() -> None:
    from tests.differential.compare import message_leaves

    doc = '{"show":{"time":3,"stime":2,"ball":{"x":0.1,"y":-5},"players":[{"a":true},{"b":null}]}}'
    out = message_leaves("mon", 4, [doc])
    assert out == {"mon|p4|show#0|/time": "3", "mon|p4|show#0|/stime": "2",
                   "mon|p4|show#0|/ball/x": "0.1", "mon|p4|show#0|/ball/y": "-5",
                   "mon|p4|show#0|/players#0/a": "true", "mon|p4|show#0|/players#1/b": "null"}
    # the stoppage time at time 0 counts the idle cycles before the runner connected
    assert "mon|p0|msg#0|/stime" not in message_leaves("mon", 0, ['{"msg":{"time":0,"stime":5}}'])
