"""The cost of a synch-mode cycle as the work grows, ours beside rcssserver's in the same run.

For 1, 2, 4, 6, 8, 16 and 22 v15 players (bench/throughput_client.py: each answers every
``(think)`` with a dash or a turn and ``(done)``; a trainer starts play_on, so the referees
run as in a match) and 0, 1 and 4 v4 monitors (drained by a thread here), the server's CPU
seconds (from /proc) over the cycles player 1 saw. Printed as cycles per server-CPU second.
With ``RCSSSERVER=/path/to/rcssserver`` the same is measured on rcssserver right after ours,
config by config, and the ratio ours / rcssserver is printed beside (above 1: ours is
cheaper). Each server runs in a scratch directory with its logs off.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.server_bench import _cpu_seconds  # noqa: E402
from tests.differential.runner import _bound_udp_ports, free_udp_ports  # noqa: E402

PLAYERS = (1, 2, 4, 6, 8, 16, 22)
MONITORS = (0, 1, 4)
SECONDS = 3.0
ARGS = ["server::synch_mode=true", "server::game_logging=false", "server::text_logging=false",
        "server::keepaway_logging=false", "server::coach=true"]


class _Monitors:
    """``n`` v4 monitors that read (and drop) everything the server sends them."""

    def __init__(self, n: int, port: int) -> None:
        self.socks = []
        for _ in range(n):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("127.0.0.1", 0))
            s.sendto(b"(dispinit version 4)\0", ("127.0.0.1", port))
            s.setblocking(False)
            self.socks.append(s)
        self.stop = False
        self.thread = threading.Thread(target=self._drain, daemon=True)
        self.thread.start()

    def _drain(self) -> None:
        while not self.stop:
            for s in self.socks:
                try:
                    while True:
                        s.recv(65536)
                except OSError:  # BlockingIOError: nothing queued; a refused send: gone
                    pass
            time.sleep(0.002)

    def close(self) -> None:
        self.stop = True
        self.thread.join(2)
        for s in self.socks:
            s.close()


def measure(command: list[str], players: int, monitors: int, seconds: float = SECONDS) -> float:
    """Cycles per server-CPU second of one configuration."""
    return measure_full(command, players, monitors, seconds)["cycles_per_server_cpu_s"]


def measure_full(command: list[str], players: int, monitors: int, seconds: float = SECONDS
                 ) -> dict[str, float]:
    """One configuration: cycles per wall second (player 1's sense_body clock) and per
    server-CPU second."""
    port, coach, olcoach = free_udp_ports(3)
    workdir = tempfile.mkdtemp(prefix="rolesoccer-bench-")
    proc = subprocess.Popen([*command, f"server::port={port}", f"server::coach_port={coach}",
                             f"server::olcoach_port={olcoach}", *ARGS], cwd=workdir,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            stdin=subprocess.DEVNULL)
    mons = None
    try:
        deadline = time.monotonic() + 120
        while not {port, coach, olcoach} <= _bound_udp_ports():
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"{command[0]} did not start")
            time.sleep(0.01)
        mons = _Monitors(monitors, port)
        cpu0 = _cpu_seconds(proc.pid)
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, str(ROOT / "bench" / "throughput_client.py"),
                              str(port), str(coach), str(players), str(seconds)],
                             capture_output=True, text=True, timeout=seconds + 60)
        wall = time.perf_counter() - t0
        cpu = _cpu_seconds(proc.pid) - cpu0
        if out.returncode != 0:
            raise RuntimeError(out.stderr.strip()[-300:])
        res = json.loads(out.stdout.strip().splitlines()[-1])
    finally:
        if mons is not None:
            mons.close()
        proc.kill()
        proc.wait()
        shutil.rmtree(workdir, ignore_errors=True)
    # the server's CPU over the client's whole run, scaled to the cycles it counted
    cycles_whole_run = max(res["cycles"], 1) * wall / res["wall_s"]
    return {"cycles_per_s": max(res["cycles"], 1) / res["wall_s"],
            "cycles_per_server_cpu_s": cycles_whole_run / cpu if cpu > 0 else float("inf")}


def ours() -> list[str]:
    return [sys.executable, "-m", "server", "--no-conf"]


def run(players_list: tuple[int, ...] = PLAYERS, monitors_list: tuple[int, ...] = MONITORS
        ) -> dict:
    """``BENCH_REPEAT=N`` (default 1) measures each configuration N times, ours and rcssserver
    alternating, and prints the medians (the ratio is the median of the N side-by-side
    ratios)."""
    rcss = os.environ.get("RCSSSERVER")
    repeat = max(1, int(os.environ.get("BENCH_REPEAT", "1")))
    out: dict[str, object] = {}
    for monitors in monitors_list:
        for players in players_list:
            if players == 6 and monitors:
                continue
            key = f"{players:2d} players, {monitors} monitors: cycles per server-CPU s"
            a_runs, b_runs = [], []
            for _ in range(repeat):
                a_runs.append(measure(ours(), players, monitors))
                if rcss:
                    b_runs.append(measure([rcss], players, monitors))
            a = statistics.median(a_runs)
            if rcss:
                b = statistics.median(b_runs)
                ratio = statistics.median(x / y for x, y in zip(a_runs, b_runs, strict=True))
                out[key] = f"ours {a:8.0f}   rcssserver {b:8.0f}   ratio {ratio:5.2f}"
            else:
                out[key] = f"ours {a:8.0f}"
    return out


if __name__ == "__main__":
    # python -m bench.cycle_cost_bench [PLAYERS,... [MONITORS,...]]
    pl = tuple(int(x) for x in sys.argv[1].split(",")) if len(sys.argv) > 1 else PLAYERS
    mo = tuple(int(x) for x in sys.argv[2].split(",")) if len(sys.argv) > 2 else MONITORS
    for k, v in run(pl, mo).items():
        print(f"{k:58s} {v}")
