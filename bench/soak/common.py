"""What every soak check shares: a server process on free ports, UDP clients, kernel receive
timestamps, resident memory, and the one line a check prints.

The server is started as the tests start it (free 127.0.0.1 ports from
``tests.differential.runner``, ready once its three ports are bound), but in a process group of
its own, so that stopping it (SIGTERM, then SIGKILL) also stops anything it started.
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from tests.differential.runner import _bound_udp_ports, free_udp_ports, our_server_command

ROOT = Path(__file__).resolve().parents[2]
HOST = "127.0.0.1"
START_WAIT = 180.0  # kernels load before the ports are bound: slow on a loaded machine
SO_TIMESTAMPNS = getattr(socket, "SO_TIMESTAMPNS", 35)  # Linux; Python does not name it


@dataclass
class Result:
    """One check's verdict and the figures it measured (printed on one line)."""

    name: str
    ok: bool
    figures: dict[str, object] = field(default_factory=dict)

    def line(self) -> str:
        figs = "  ".join(f"{k}={v}" for k, v in self.figures.items())
        return f"{self.name:9s} {'PASS' if self.ok else 'FAIL'}  {figs}"


class SoakServer:
    """A ``rolesoccer-server`` on free ports; a context manager that always stops it."""

    def __init__(self, params: list[str], seed: int | None = 1,
                 command: list[str] | None = None, workdir: str | None = None) -> None:
        self.port, self.coach_port, self.olcoach_port = free_udp_ports(3)
        self.workdir = workdir or tempfile.mkdtemp(prefix="rolesoccer-soak-")
        self._own_workdir = workdir is None
        args = [*(command or our_server_command()), f"server::port={self.port}",
                f"server::coach_port={self.coach_port}",
                f"server::olcoach_port={self.olcoach_port}", *params]
        if seed is not None:
            args.append(f"server::random_seed={seed}")
        env = dict(os.environ, PYTHONUNBUFFERED="1",
                   PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
        self.out_path = Path(self.workdir) / "server.out"
        self._out = open(self.out_path, "w+b")  # noqa: SIM115 - closed in stop()
        self.proc = subprocess.Popen(args, cwd=self.workdir, stdout=self._out,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                     env=env, start_new_session=True)
        deadline = time.monotonic() + START_WAIT
        ports = {self.port, self.coach_port, self.olcoach_port}
        while not ports <= _bound_udp_ports():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                out = self.output()
                self.stop()
                raise RuntimeError(f"server did not start: {out[-800:]}")
            time.sleep(0.01)

    def __enter__(self) -> SoakServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    @property
    def pid(self) -> int:
        return self.proc.pid

    def alive(self) -> bool:
        return self.proc.poll() is None

    def output(self) -> str:
        return self.out_path.read_bytes().decode("latin-1") if self.out_path.exists() else ""

    def wait_line(self, text: str, timeout: float = 30.0, start: int = 0) -> bool:
        """Wait until ``text`` is in the server's output (from character ``start`` on)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.output()[start:]:
                return True
            if not self.alive():
                return text in self.output()[start:]
            time.sleep(0.02)
        return False

    def memory_kb(self) -> tuple[int, int]:
        """(VmRSS, VmHWM) of the server process in kB."""
        return memory_kb(self.pid)

    def stop(self, timeout: float = 10.0) -> int | None:
        """SIGTERM the process group, SIGKILL it if it lingers; return the exit status."""
        if self.proc.poll() is None:
            _signal_group(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                _signal_group(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout)
        _signal_group(self.proc.pid, signal.SIGKILL)  # anything the server left behind
        if not self._out.closed:
            self._out.close()
        if self._own_workdir:
            shutil.rmtree(self.workdir, ignore_errors=True)
        return self.proc.returncode


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def memory_kb(pid: int) -> tuple[int, int]:
    """(VmRSS, VmHWM) of process ``pid`` in kB, from /proc/PID/status."""
    vals = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(("VmRSS:", "VmHWM:")):
                vals[line.split(":")[0]] = int(line.split()[1])
    return vals.get("VmRSS", 0), vals.get("VmHWM", 0)


def spawn(args: list[str], **kw: object) -> subprocess.Popen:
    """A client process in its own process group (SIGKILLed as a whole by :func:`kill`)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT),
                                                       os.environ.get("PYTHONPATH", "")]))
    return subprocess.Popen([sys.executable, *args], cwd=ROOT, env=env,
                            start_new_session=True, **kw)  # type: ignore[arg-type]


def kill(proc: subprocess.Popen, sig: int = signal.SIGKILL) -> None:
    """Signal a client's whole group and reap it."""
    _signal_group(proc.pid, sig)
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        _signal_group(proc.pid, signal.SIGKILL)
        proc.wait(10)


class Udp:
    """A client socket: ``hello`` sends to an init port and remembers the port that replied."""

    def __init__(self, host: str = HOST, port: int = 0, timestamps: bool = False) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        if timestamps:
            self.sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
        self.sock.bind((host, port))
        self.peer: tuple[str, int] | None = None

    def hello(self, text: str, port: int, timeout: float = 10.0) -> bytes:
        self.sock.sendto(text.encode() + b"\0", (HOST, port))
        data, self.peer = self.recv_from(timeout)
        return data

    def recv_from(self, timeout: float) -> tuple[bytes, tuple[str, int]]:
        self.sock.settimeout(timeout)
        return self.sock.recvfrom(65536)

    def recv(self, timeout: float = 5.0) -> bytes | None:
        try:
            return self.recv_from(timeout)[0]
        except (TimeoutError, BlockingIOError):
            return None

    def send(self, text: str) -> None:
        assert self.peer is not None, "no reply yet"
        self.sock.sendto(text.encode() + b"\0", self.peer)

    def close(self) -> None:
        self.sock.close()


class Stamps(threading.Thread):
    """Read a socket in the background and keep the kernel's arrival time of every datagram
    that starts with ``prefix``: gaps then measure the server's cycle, not when this process
    happened to be scheduled (the checks share two cores with the server they load)."""

    def __init__(self, udp: Udp, prefix: bytes, on_other: object = None) -> None:
        super().__init__(daemon=True)
        self.udp = udp
        self.prefix = prefix
        self.times: list[float] = []
        self.texts: list[bytes] = []
        self.on_other = on_other
        self._halt = threading.Event()

    def run(self) -> None:
        self.udp.sock.settimeout(0.2)
        anc = socket.CMSG_SPACE(16)
        while not self._halt.is_set():
            try:
                data, ancdata, _, _ = self.udp.sock.recvmsg(65536, anc)
            except TimeoutError:
                continue
            except OSError:
                return
            if not data.startswith(self.prefix):
                if callable(self.on_other):
                    self.on_other(data)
                continue
            ts = time.time()
            for level, kind, raw in ancdata:
                if level == socket.SOL_SOCKET and kind == SO_TIMESTAMPNS and len(raw) >= 16:
                    sec, nsec = struct.unpack("qq", raw[:16])
                    ts = sec + nsec * 1e-9
            self.times.append(ts)
            self.texts.append(data[:40])

    def stop(self) -> None:
        self._halt.set()
        self.join(5)


def cycle_figures(times: list[float], step: float = 0.1) -> dict[str, float | int]:
    """Gaps between consecutive cycle messages: how late the worst cycle was beyond ``step``,
    how many exceeded 50 ms late, and the cycles the server skipped. A late cycle is not a lost
    one: the timer runs the step as soon as it can and the next one a step later. Only a gap of
    two steps or more means the virtual clock jumped over a cycle (``floor(gap / step) - 1`` of
    them: the wall time held room for more cycles than were run)."""
    gaps = [b - a for a, b in zip(times, times[1:], strict=False)]
    if not gaps:
        return {"cycles": len(times), "max_late_ms": 0.0, "late_gt_50ms": 0, "lost": 0}
    late = [max(0.0, g - step) for g in gaps]
    srt = sorted(gaps)
    return {
        "cycles": len(times),
        "mean_gap_ms": round(1000 * sum(gaps) / len(gaps), 2),
        "p99_gap_ms": round(1000 * srt[min(len(srt) - 1, int(0.99 * len(srt)))], 1),
        "max_late_ms": round(1000 * max(late), 1),
        "late_gt_50ms": sum(1 for x in late if x > 0.05),
        "lost": sum(max(0, math.floor(g / step) - 1) for g in gaps),
    }
