"""``make conform`` plays a scenario again with the next seed only when every difference is a
random series' presence rate, and passes it only if that second run is clean: a chance
outlier of one seeded sample does not fail the suite, a real difference still does."""

from __future__ import annotations

import pytest

from tests.differential import conform
from tests.differential.compare import Result

NAME = "trainer_commands_v8"
PRESENT = "random b1|see|/(f c t)/2: present 12/30 in rcssserver, 14/15 in ours"


def _result(*mismatches: str) -> Result:
    return Result(compared=10, mismatched=len(mismatches), mismatches=list(mismatches))


@pytest.fixture
def seeds_played(monkeypatch):
    """Replaces the plays by canned results per seed; returns the seeds asked for."""
    asked: list[int] = []

    def install(by_seed: dict[int, Result]) -> list[int]:
        def fake(sc, ref, command, seed):
            asked.append(seed)
            return by_seed[seed]

        monkeypatch.setattr(conform, "_check_with_seed", fake)
        return asked

    return install


def test_a_presence_outlier_is_played_again_and_passes_when_the_next_seed_is_clean(
        seeds_played) -> None:
    asked = seeds_played({conform.SEED: _result(PRESENT), conform.SEED + 1: _result()})
    assert conform.check(NAME).mismatched == 0
    assert asked == [conform.SEED, conform.SEED + 1]


def test_a_presence_difference_seen_with_both_seeds_fails(seeds_played) -> None:
    again = PRESENT.replace("14/15", "15/15")
    seeds_played({conform.SEED: _result(PRESENT), conform.SEED + 1: _result(again)})
    res = conform.check(NAME)
    assert res.mismatched == 1
    assert res.mismatches == [PRESENT, f"(seed {conform.SEED + 1}) {again}"]


def test_any_other_difference_fails_at_once(seeds_played) -> None:
    other = "b1|t3|see: '(f c t) 30.6 26' in rcssserver, '(f c t) 30.7 26' in ours"
    asked = seeds_played({conform.SEED: _result(PRESENT, other)})
    assert conform.check(NAME).mismatched == 2
    assert asked == [conform.SEED]
