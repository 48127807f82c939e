"""Benchmark: 2 vs 1 passing episodes per minute in synch mode, five processes over UDP.

``run()`` trains the role design for ``EPISODES`` episodes through ``rolesoccer train passing``
(rolesoccer-server, trainer, goalie, two attackers on free 127.0.0.1 ports) and reports the
episodes and cycles per wall-clock second plus each process's CPU seconds: in synch mode the
server waits for every ``(done)``, so the CPU split shows whether the time goes to the clients'
thinking or to waiting. The wall time is split in two: until the last client has connected (the
server's and the clients' start, side by side) and the episodes (per cycle). Set
``ROLESOCCER_BENCH_SERVER`` to another server command (e.g. the real rcssserver) to compare, or
``RCSSSERVER`` to run it beside. Runs alone: ``python bench/passing_bench.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if __package__ in (None, ""):
    sys.path.insert(0, str(ROOT))

EPISODES = 150


def run(episodes: int = EPISODES, design: str = "role") -> dict:
    """Ours; with ``RCSSSERVER=/path/to/rcssserver`` also rcssserver right after, with the same
    clients and seed, and the ratio of episodes per minute (above 1: ours is faster)."""
    rcss = os.environ.get("RCSSSERVER")
    ours = one(episodes, design, os.environ.get("ROLESOCCER_BENCH_SERVER"))
    if not rcss:
        return ours
    theirs = one(episodes, design, rcss)
    out = dict(ours)
    out.update({f"rcssserver_{k}": v for k, v in theirs.items() if k != "design"})
    a, b = ours["passing_episodes_per_minute"], theirs["passing_episodes_per_minute"]
    out["episodes_per_minute_ratio_ours_to_rcssserver"] = round(a / b, 2) if b else None
    a, b = ours["episodes_us_per_cycle"], theirs["episodes_us_per_cycle"]
    out["episodes_cycle_time_ratio_rcssserver_to_ours"] = round(b / a, 2) if a else None
    return out


def one(episodes: int, design: str, server: str | None) -> dict:
    """One run of ``rolesoccer train passing``, as a process of its own: each server's run
    pays the same runner start (run in this process, the first run also imported the runner's
    plotting while its clients played, and the second found it loaded)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench"
        argv = [sys.executable, "-m", "coach.cli", "train", "passing", "--design", design,
                "--episodes", str(episodes), "--seed", "1", "--out", str(out), "--no-progress"]
        if server:
            argv += ["--server-cmd", server]
        started = time.time()
        status = subprocess.run(argv, cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, check=False).returncode
        summary = json.loads((out / "summary.json").read_text())
        # the run in its two parts: until the last client has connected (the server's and the
        # clients' start), then the episodes (the trainer's CSV gets its last row at the end)
        connected = (out / "logs" / "trainer.ready").stat().st_mtime
        last_row = (out / "trainer_episodes.csv").stat().st_mtime
    if status != 0:
        raise RuntimeError(f"passing run failed with status {status}")
    secs = summary["wall_seconds"]
    cpu = summary.get("cpu_seconds", {})
    clients = sum(v for k, v in cpu.items() if k != "server")
    return {
        "design": design,
        "server": server or "rolesoccer-server",
        "episodes": summary["episodes"],
        "passing_episodes_per_minute": summary["episodes_per_minute"],
        "cycles_per_second": round(summary["cycles"] / secs, 1) if secs else None,
        "mean_episode_cycles": summary["mean_length"],
        "wall_seconds": secs,
        "seconds_until_every_client_connected": round(connected - started, 2),
        "episodes_seconds": round(last_row - connected, 2),
        "episodes_us_per_cycle": round((last_row - connected) / summary["cycles"] * 1e6)
        if summary["cycles"] else None,
        "cpu_seconds": cpu,
        "client_cpu_share_of_wall": round(clients / secs, 2) if secs else None,
        "server_cpu_share_of_wall": round(cpu.get("server", 0.0) / secs, 2) if secs else None,
    }


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
