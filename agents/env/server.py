"""The soccer server an environment plays on: one process per env, or one given by address.

Why the env owns its server: a seeded, synch-mode server is what makes an episode repeat. Our
``rolesoccer-server`` restarts its random stream from ``server::random_seed`` at the first
kick-off, so a fresh server per seeded ``reset`` is the one way to replay the same noise. Any
other server command (a real rcssserver, say) is started the same way but cannot be seeded;
a server given by address is used as it is and never restarted.

The process is started on free 127.0.0.1 ports with its output in a log file, so that when it
dies the error can say which server it was, how it ended and what it last printed.
"""

from __future__ import annotations

import os
import shlex
import shutil
import signal
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from coach.experiments.passing import SERVER_ARGS, default_server_cmd, free_udp_ports

__all__ = ["ServerDied", "EnvError", "ServerAddress", "SoccerServer"]


class EnvError(RuntimeError):
    """A misuse or a failure of the environment a user should read in one line."""


class ServerDied(EnvError):
    """The soccer server stopped answering (exited, was killed, or went silent)."""


@dataclass(frozen=True)
class ServerAddress:
    """Where a server listens: its player port and its trainer (offline coach) port."""

    host: str = "127.0.0.1"
    port: int = 6000
    coach_port: int = 6001


class SoccerServer:
    """A server process started by the env (``cmd`` None: this environment's rolesoccer-server),
    or a server given by ``address`` (never started nor stopped here)."""

    def __init__(self, cmd: str | None = None, seed: int | None = None, extra_args: str = "",
                 address: ServerAddress | None = None, start_timeout: float = 60.0) -> None:
        self.cmd = cmd
        self.seed = seed if (cmd is None and address is None) else None
        self.extra_args = extra_args
        self.given = address
        self.start_timeout = start_timeout
        self.proc: subprocess.Popen | None = None
        self.paused = False
        self.log_path: Path | None = None
        self._tmp: str | None = None
        if address is not None:
            self.address = address
        else:
            port, coach, olcoach = free_udp_ports(3)
            self.address = ServerAddress("127.0.0.1", port, coach)
            self._olcoach = olcoach

    @property
    def name(self) -> str:
        """How errors name this server: the program, its pid and its ports."""
        a = self.address
        if self.given is not None:
            return f"the soccer server at {a.host}:{a.port} (trainer port {a.coach_port})"
        prog = "rolesoccer-server" if self.cmd is None else shlex.split(self.cmd)[0]
        pid = self.proc.pid if self.proc is not None else "-"
        return f"{prog} (pid {pid}, {a.host}:{a.port}, trainer port {a.coach_port})"

    def start(self, attempts: int = 5) -> None:
        """Start the process; ports another program took meanwhile are picked again."""
        if self.given is not None:
            return
        for k in range(attempts):
            try:
                self._start_once()
                return
            except ServerDied:
                if k + 1 == attempts or "already in use" not in self.output():
                    raise
                self.stop()
                port, coach, self._olcoach = free_udp_ports(3)
                self.address = ServerAddress("127.0.0.1", port, coach)

    def _start_once(self) -> None:
        if self.cmd is None:
            cmd = default_server_cmd()
            seed_args = [f"server::random_seed={self.seed}"] if self.seed is not None else []
        else:
            cmd = shlex.split(self.cmd)
            if not cmd or shutil.which(cmd[0]) is None:
                raise EnvError(f"server command {self.cmd!r}: cannot run {cmd[:1]}")
            seed_args = []
        a = self.address
        args = [*cmd, f"server::port={a.port}", f"server::coach_port={a.coach_port}",
                f"server::olcoach_port={self._olcoach}", *SERVER_ARGS, *seed_args,
                *shlex.split(self.extra_args)]
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        exe = shutil.which(cmd[0])
        if exe:  # a locally built rcssserver finds its libraries beside it
            lib = str(Path(exe).resolve().parent)
            env["LD_LIBRARY_PATH"] = lib + (":" + env["LD_LIBRARY_PATH"]
                                            if env.get("LD_LIBRARY_PATH") else "")
        # a scratch working directory: logs the server writes land there, not in the caller's
        self._tmp = tempfile.mkdtemp(prefix="rolesoccer-env-")
        self.log_path = Path(self._tmp) / "server.log"
        with open(self.log_path, "w") as log:
            self.proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                                         cwd=self._tmp, env=env, start_new_session=True)
        if self.cmd is None:
            self._wait_ready()

    def _wait_ready(self) -> None:
        """Our server prints ``Listening on`` once its sockets are open: connect only after."""
        deadline = time.monotonic() + self.start_timeout
        while "Listening on" not in self.output():
            if self.proc is not None and self.proc.poll() is not None:
                raise ServerDied(f"{self.name} exited with status {self.proc.returncode} while "
                                 f"starting: {self.tail()}")
            if time.monotonic() > deadline:
                raise ServerDied(f"{self.name} did not start within {self.start_timeout:.0f} s")
            time.sleep(0.02)

    def output(self) -> str:
        if self.log_path is None or not self.log_path.exists():
            return ""
        return self.log_path.read_text(errors="replace")

    def tail(self, lines: int = 3) -> str:
        out = [ln for ln in self.output().splitlines() if ln.strip()]
        return " | ".join(out[-lines:]) if out else "(no output)"

    def pause(self) -> None:
        """Freeze the process (SIGSTOP) while the env waits for its caller.

        A synch-mode server waits at most 1.25 s for a cycle's ``(done)`` and then plays the
        cycle without it (and stops after 20 such cycles): a caller that thinks longer, or
        steps another env meanwhile, would see a game that went on by itself and draws
        from the random stream at its own pace. Frozen between calls, the server only ever
        runs while the env steps it. Only a server the env started can be frozen.
        """
        if self.proc is not None and not self.paused and self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGSTOP)
            self.paused = True

    def resume(self) -> None:
        """Thaw it (SIGCONT) once every ``(done)`` of this cycle is in its sockets: it then
        reads them before it looks at the clock, so the time it was frozen is no missed cycle."""
        if self.paused and self.proc is not None:
            self.paused = False
            try:
                os.kill(self.proc.pid, signal.SIGCONT)
            except ProcessLookupError:
                pass

    def alive(self) -> bool:
        return self.given is not None or (self.proc is not None and self.proc.poll() is None)

    def death(self, during: str) -> ServerDied:
        """The error for a server that stopped answering ``during`` something."""
        if self.proc is not None and self.proc.poll() is not None:
            return ServerDied(f"{self.name} exited with status {self.proc.returncode} during "
                              f"{during}; last output: {self.tail()}")
        return ServerDied(f"{self.name} stopped answering during {during}")

    def stop(self, wait: bool = True) -> None:
        """SIGTERM (the server closes its logs and stops within a think phase), then SIGKILL
        after 5 s. ``wait=False`` reaps it in the background: a seeded reset need not wait
        for the old server to go before it starts the new one."""
        p, self.proc = self.proc, None
        if p is not None and p.poll() is None:
            p.terminate()
            if self.paused:
                self.paused = False
                os.kill(p.pid, signal.SIGCONT)  # a frozen process handles SIGTERM once thawed
            if wait:
                _reap(p)
            else:
                threading.Thread(target=_reap, args=(p,), daemon=True).start()
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None
            self.log_path = None


def _reap(p: subprocess.Popen) -> None:
    try:
        p.wait(5)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait(5)
