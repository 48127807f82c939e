"""Start: from launching the server to a v19 player's first ``sense_body`` (warm caches).

A user's first impression of a server is how long it takes to come up, and a learning run
restarts its server at every checkpoint. The player sends ``(init Bench (version 19))`` every
20 ms from the moment of launch until it is answered (what a team script that does not wait
does), then waits for its first ``sense_body``. ``RUNS`` runs each, medians, with the kernels
built ahead of time and, beside, with numba's JIT loading them from its cache; with
``RCSSSERVER=/path/to/rcssserver`` rcssserver's runs alternate with ours.
"""

from __future__ import annotations

import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.cycle_cost_bench import ours  # noqa: E402
from tests.differential.runner import free_udp_ports  # noqa: E402

RUNS = 5


def measure(command: list[str], timeout: float = 60.0, env: dict[str, str] | None = None
            ) -> float:
    """Seconds from launch to the first sense_body."""
    port, coach, olcoach = free_udp_ports(3)
    workdir = tempfile.mkdtemp(prefix="rolesoccer-bench-")
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(0.02)
    t0 = time.perf_counter()
    proc = subprocess.Popen([*command, f"server::port={port}", f"server::coach_port={coach}",
                             f"server::olcoach_port={olcoach}", "server::game_logging=false",
                             "server::text_logging=false", "server::keepaway_logging=false"],
                            cwd=workdir, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            stdin=subprocess.DEVNULL, env=env)
    try:
        answered = False
        while time.perf_counter() - t0 < timeout:
            if proc.poll() is not None:
                raise RuntimeError(f"{command[0]} exited with status {proc.returncode}")
            if not answered:
                sock.sendto(b"(init Bench (version 19))\0", ("127.0.0.1", port))
            try:
                data = sock.recv(65536)
            except (TimeoutError, ConnectionRefusedError):
                continue
            answered = answered or data.startswith(b"(init ")
            if data.startswith(b"(sense_body "):
                return time.perf_counter() - t0
        raise RuntimeError(f"no sense_body within {timeout} s")
    finally:
        sock.close()
        proc.kill()
        proc.wait()
        shutil.rmtree(workdir, ignore_errors=True)


def run(runs: int = RUNS) -> dict:
    rcss = os.environ.get("RCSSSERVER")
    jit = {**os.environ, "ROLESOCCER_KERNELS": "jit"}
    measure(ours())  # the first start after an edit may still write caches: not counted
    a, b, j = [], [], []
    for _ in range(runs):
        a.append(measure(ours()))
        j.append(measure(ours(), env=jit))
        if rcss:
            b.append(measure([rcss]))
    out: dict[str, object] = {
        "launch to a v19 player's first sense_body, median s": round(statistics.median(a), 3),
        "  runs": " ".join(f"{x:.2f}" for x in a),
        "  the same with numba's JIT (no build for the sources), s": round(
            statistics.median(j), 3)}
    if rcss:
        out["rcssserver: launch to first sense_body, median s"] = round(statistics.median(b), 3)
        out["  rcssserver runs"] = " ".join(f"{x:.2f}" for x in b)
    return out


if __name__ == "__main__":
    for k, v in run().items():
        print(f"{k:58s} {v}")
