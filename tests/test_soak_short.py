"""The short version of every ``make soak`` check (bench/soak/), so make test runs them all.

Each starts real server processes on free ports and stops them (SoakServer is a context manager
that SIGKILLs its process group at the end; client processes are killed in the checks' finally
blocks). No timing is asserted here beyond what a check needs to work at all: on two cores
shared with other work, a 50 ms stall of one cycle is the machine's, not the server's, so the
match's short version counts late cycles and does not fail on them (the full ``make soak`` run
does); the fuzz and monitors checks require no *lost* cycle, i.e. no gap of two cycles, which
only a server that stopped its clock produces.
"""

from __future__ import annotations

import pytest

from bench.soak import fuzz, kill, match, monitors, signals, spoof


@pytest.mark.parametrize("check", [fuzz, spoof, monitors, signals, kill, match],
                         ids=lambda m: m.__name__.rsplit(".", 1)[-1])
def test_soak_check_short(check) -> None:
    result = check.run(short=True)
    print(result.line())
    assert result.ok, result.line()
