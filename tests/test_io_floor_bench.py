"""bench/io_floor_bench.py's floor is a real exchange: the dummy clients connect to
bench/io_floor_server.py over UDP on 127.0.0.1, count cycles from its sense_bodys and answer
its thinks, so its CPU per cycle is the I/O of real cycles, not of an idle process."""

from __future__ import annotations

import math

from bench import io_floor_bench
from bench.cycle_cost_bench import measure_full


def test_the_floor_runs_cycles_with_two_players() -> None:
    r = measure_full(io_floor_bench.floor(), 2, 0, seconds=0.5)
    assert r["cycles_per_s"] > 50  # a cycle is a few hundred microseconds, even on a busy machine
    assert 0 < r["cycles_per_server_cpu_s"] and math.isfinite(r["cycles_per_server_cpu_s"])
