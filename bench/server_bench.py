"""Server throughput in synch mode with 1, 6 and 22 v15 clients (another process).

Prints cycles per wall second and server CPU seconds per 1,000 cycles. With
``RCSSSERVER=/path/to/rcssserver``, rcssserver's are measured in the same run and printed
beside as ratios; without it, its stored figures (tests/data/rcss19/rcss_throughput.json,
measured the same way on a quiet 2-core machine).
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests.serverproc import running_server  # noqa: E402

RCSS = {1: (7700, 15700), 6: (4000, 6400), 22: (1500, 1870)}


def _cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    import os

    tck = os.sysconf("SC_CLK_TCK")
    return (int(fields[11]) + int(fields[12])) / tck


def measure(k: int, seconds: float = 5.0) -> dict:
    with running_server(seed=7) as srv:
        cpu_before = _cpu_seconds(srv.proc.pid)
        t0 = time.perf_counter()
        out = subprocess.run(
            [sys.executable, str(ROOT / "bench" / "throughput_client.py"), str(srv.port),
             str(srv.coach_port), str(k), str(seconds)],
            capture_output=True, text=True, timeout=seconds + 60)
        wall = time.perf_counter() - t0
        cpu_after = _cpu_seconds(srv.proc.pid)
        if out.returncode != 0:
            raise RuntimeError(out.stderr)
        res = json.loads(out.stdout.strip().splitlines()[-1])
    cycles = max(res["cycles"], 1)
    # Server CPU over the whole client run (warm-up included) scaled to the measured cycles.
    total_cycles_est = cycles * wall / res["wall_s"]
    cpu_per_k = (cpu_after - cpu_before) / total_cycles_est * 1000.0
    return {"clients": k, "cycles_per_s": cycles / res["wall_s"],
            "server_cpu_s_per_1000_cycles": cpu_per_k,
            "cycles_per_server_cpu_s": 1000.0 / cpu_per_k if cpu_per_k > 0 else float("inf")}


def run(seconds: float = 5.0) -> dict:
    """Ours; with ``RCSSSERVER=/path/to/rcssserver`` rcssserver measured right after each of
    ours the same way (logs off, bench.cycle_cost_bench), with the ratios (above 1: ours is
    faster or cheaper). Without it, the stored quiet-machine reference is printed beside."""
    import os

    from bench.cycle_cost_bench import measure_full, ours

    rcss = os.environ.get("RCSSSERVER")
    out: dict[str, object] = {}
    for k in (1, 6, 22):
        r = measure(k, seconds)
        out[f"server_synch_{k}_clients_cycles_per_s"] = round(r["cycles_per_s"], 1)
        out[f"server_synch_{k}_clients_cpu_s_per_1000_cycles"] = round(
            r["server_cpu_s_per_1000_cycles"], 3)
        if not rcss:
            out[f"rcssserver_synch_{k}_clients_cycles_per_s (stored reference)"] = RCSS[k][0]
            continue
        a = measure_full(ours(), k, 0, seconds)
        b = measure_full([rcss], k, 0, seconds)
        out[f"rcssserver_synch_{k}_clients_cycles_per_s"] = round(b["cycles_per_s"], 1)
        out[f"rcssserver_synch_{k}_clients_cpu_s_per_1000_cycles"] = round(
            1000.0 / b["cycles_per_server_cpu_s"], 3)
        out[f"ratio_synch_{k}_clients_cycles_per_s (same method, logs off)"] = round(
            a["cycles_per_s"] / b["cycles_per_s"], 2)
        out[f"ratio_synch_{k}_clients_cycles_per_server_cpu_s"] = round(
            a["cycles_per_server_cpu_s"] / b["cycles_per_server_cpu_s"], 2)
    return out


if __name__ == "__main__":
    for key, val in run().items():
        print(f"{key:55s} {val}")
