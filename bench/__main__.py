"""``make bench``: every benchmark's figures, one per line.

Each section is a module with ``run() -> dict``; a section that fails prints its error and the
others still run. Timings are figures to read, never test assertions.
"""

from __future__ import annotations

import importlib
import sys
import time
import traceback

SECTIONS = [
    ("server throughput (synch mode, v15 clients in another process)", "bench.server_bench"),
    ("cost of a synch cycle by players and monitors (RCSSSERVER=path: rcssserver beside)",
     "bench.cycle_cost_bench"),
    ("a synch cycle's I/O alone in CPython, beside ours (RCSSSERVER=path: rcssserver too)",
     "bench.io_floor_bench"),
    ("start: launch to a v19 player's first sense_body (RCSSSERVER=path: beside)",
     "bench.start_bench"),
    ("physics step", "bench.physics_bench"),
    ("sensors (see + sense_body for 22 players)", "bench.sensors_bench"),
    ("carry-track learning", "bench.carrytrack_bench"),
    ("2 vs 1 passing over UDP", "bench.passing_bench"),
    ("the passing clients' own CPU per cycle (a traced run replayed, no sockets)",
     "bench.client_bench"),
    ("RL env steps/s (1, 2, 4 envs in parallel) and overhead", "bench.env_bench"),
    ("full 6,000-cycle synch match", "bench.match_bench"),
    ("bytes per cycle to a v4 monitor, plain and zlib", "bench.monitor_compression_bench"),
    ("server resident memory (idle, after a short match) and where it goes",
     "bench.memory_bench"),
]


def main(argv: list[str]) -> int:
    only = set(argv)
    failed = 0
    for title, mod_name in SECTIONS:
        if only and not any(o in mod_name for o in only):
            continue
        print(f"== {title}", flush=True)
        t0 = time.perf_counter()
        try:
            mod = importlib.import_module(mod_name)
        except ModuleNotFoundError as exc:
            print(f"   (not available: {exc})")
            continue
        try:
            figures = mod.run()
        except Exception:  # noqa: BLE001 - one failing section must not hide the others
            failed += 1
            traceback.print_exc()
            continue
        for key, val in figures.items():
            print(f"   {key:58s} {val}")
        print(f"   ({time.perf_counter() - t0:.1f} s)", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
