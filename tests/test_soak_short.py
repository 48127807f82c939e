"""The short version of every ``make soak`` check (bench/soak/), so make test runs them all.

Each starts real server processes on free ports and stops them (SoakServer is a context manager
that SIGKILLs its process group at the end; client processes are killed in the checks' finally
blocks). No timing is asserted here beyond what a check needs to work at all: on two cores
shared with other work, a 50 ms stall of one cycle is the machine's, not the server's, so the
match's short version counts late cycles and does not fail on them (the full ``make soak`` run
does). For the same reason the fuzz and monitors checks count lost cycles (gaps of two cycles)
without failing on them here: at a load average of 10 on two cores the scheduler alone makes
them (the fuzz check measures the same figure before its flood to show it).
"""

from __future__ import annotations

import pytest

from bench.soak import fuzz, kill, match, monitors, signals, spoof


@pytest.mark.parametrize("check", [fuzz, spoof, monitors, match, kill, signals],
                         ids=lambda m: m.__name__.rsplit(".", 1)[-1])
def test_soak_check_short(check) -> None:
    result = check.run(short=True)
    print(result.line())
    assert result.ok, result.line()
