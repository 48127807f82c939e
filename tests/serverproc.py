"""Start a real ``rolesoccer-server`` process on free 127.0.0.1 ports, for integration tests.

Tests never use the fixed ports 6000-6002: other programs may hold them. The ports are picked by
binding port 0, so a race with another process is possible but harmless (the server fails to
start and the fixture says so).
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# The configuration of every reference capture (tests/data/rcss19/README.md).
REFERENCE_ARGS = [
    "server::synch_mode=true", "server::coach=true", "server::coach_w_referee=false",
    "server::auto_mode=false", "server::player_rand=0", "server::ball_rand=0",
    "server::kick_rand=0", "server::tackle_rand_factor=0", "server::wind_none=true",
    "server::wind_force=0", "server::wind_rand=0", "server::wind_random=false",
    "player::random_seed=42", "server::text_logging=false", "server::game_logging=false",
    "server::keepaway_logging=false", "server::profile=false", "CSVSaver::save=false",
]


def free_udp_ports(n: int) -> list[int]:
    socks = []
    try:
        for _ in range(n):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("127.0.0.1", 0))
            socks.append(s)
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


class ServerProcess:
    def __init__(self, proc: subprocess.Popen, ports: list[int]) -> None:
        self.proc = proc
        self.port, self.coach_port, self.olcoach_port = ports
        self.lines: list[str] = []
        self._reader: threading.Thread | None = None

    def start_reader(self) -> None:
        """Keep reading the server's output so a full pipe never blocks it."""
        def read() -> None:
            assert self.proc.stdout is not None
            for line in self.proc.stdout:
                self.lines.append(line)

        self._reader = threading.Thread(target=read, daemon=True)
        self._reader.start()

    def stop(self) -> str:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        if self._reader is not None:
            self._reader.join(5)
        return "".join(self.lines)


@contextmanager
def running_server(extra_args: list[str] | None = None, seed: int | None = 1,
                   reference: bool = True):
    """Yield a :class:`ServerProcess`; stop it (and reap it) afterwards whatever happens."""
    ports = free_udp_ports(3)
    args = [sys.executable, "-m", "server", "--no-conf",
            f"server::port={ports[0]}", f"server::coach_port={ports[1]}",
            f"server::olcoach_port={ports[2]}"]
    if reference:
        args += REFERENCE_ARGS
    if seed is not None:
        args.append(f"server::random_seed={seed}")
    args += extra_args or []
    env = dict(os.environ, PYTHONUNBUFFERED="1",
               PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    # A scratch working directory: game logs a test did not turn off land there, not in the
    # checkout.
    workdir = tempfile.mkdtemp(prefix="rolesoccer-server-")
    proc = subprocess.Popen(args, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, env=env)
    server = ServerProcess(proc, ports)
    try:
        deadline = time.monotonic() + 120  # kernels load before the server listens
        while True:
            line = proc.stdout.readline() if proc.stdout else ""
            if "Listening on" in line:
                break
            if proc.poll() is not None or time.monotonic() > deadline:
                if proc.poll() is None:
                    proc.kill()  # else reading the rest would wait for it forever
                rest = proc.stdout.read() if proc.stdout else ""
                raise RuntimeError(f"server did not start: {line}{rest}")
        server.start_reader()
        yield server
    finally:
        server.stop()
        shutil.rmtree(workdir, ignore_errors=True)
