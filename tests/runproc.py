"""A ``rolesoccer`` command run as a real process tree, for the tests that stop it.

The runner is started in a session of its own (so a test can signal its process group as a
terminal would), its children are found from ``/proc`` (their parent PID), and whatever is
still alive at the end is killed: a failing test leaves no process behind.
"""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

needs_proc = pytest.mark.skipif(not Path("/proc/self/stat").exists(),
                                reason="finding a runner's children needs Linux /proc")


def _stat(pid: int) -> list[str] | None:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None


def alive(pid: int) -> bool:
    """Running (a zombie waiting for its new parent to reap it has exited)."""
    st = _stat(pid)
    return st is not None and st[0] != "Z"


def children_of(pid: int) -> list[int]:
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            st = _stat(int(d.name))
            if st is not None and int(st[1]) == pid and st[0] != "Z":
                out.append(int(d.name))
    return sorted(out)


def rows(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Runner:
    """``python -m coach.cli ARGV`` in its own session, stdout/stderr to files in ``logs``."""

    def __init__(self, argv: list[str], logs: Path) -> None:
        logs.mkdir(parents=True, exist_ok=True)
        self.stdout_path, self.stderr_path = logs / "runner.out", logs / "runner.err"
        with open(self.stdout_path, "w") as o, open(self.stderr_path, "w") as e:
            self.proc = subprocess.Popen([sys.executable, "-m", "coach.cli", *argv], stdout=o,
                                         stderr=e, start_new_session=True)
        self.children: list[int] = []

    @property
    def pid(self) -> int:
        return self.proc.pid

    def stderr(self) -> str:
        return self.stderr_path.read_text()

    def wait_for_rows(self, csv_path: Path, n: int, children: int = 5,
                      timeout: float = 120.0) -> None:
        """Until ``csv_path`` has ``n`` rows; then note the runner's ``children``."""
        deadline = time.monotonic() + timeout
        while len(rows(csv_path)) < n:
            assert self.proc.poll() is None, f"runner exited {self.proc.returncode}: " \
                                             f"{self.stderr()[-2000:]}"
            assert time.monotonic() < deadline, f"no {n} rows in {csv_path} in {timeout} s"
            time.sleep(0.05)
        self.note_children(children)

    def note_children(self, expected: int) -> None:
        deadline = time.monotonic() + 10.0
        while len(self.children) < expected and time.monotonic() < deadline:
            self.children = children_of(self.pid)
            time.sleep(0.02)

    def signal(self, signum: int, group: bool = False) -> float:
        """Send ``signum`` to the runner (or its process group); the time it was sent."""
        if group:
            os.killpg(self.pid, signum)
        else:
            self.proc.send_signal(signum)
        return time.monotonic()

    def wait(self, timeout: float = 60.0) -> int:
        return self.proc.wait(timeout=timeout)

    def wait_children_gone(self, timeout: float = 5.0) -> list[int]:
        """The noted children still alive after ``timeout`` s (none, when all is well)."""
        deadline = time.monotonic() + timeout
        while any(alive(c) for c in self.children) and time.monotonic() < deadline:
            time.sleep(0.01)
        return [c for c in self.children if alive(c)]

    def cleanup(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        for c in self.children:
            if alive(c):
                os.kill(c, signal.SIGKILL)
