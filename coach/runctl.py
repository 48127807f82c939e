"""Process control of an experiment run: how it stops, its children dying with it, one run a folder.

Why a module of its own: an experiment is a runner with five children (server, two attackers,
goalie, trainer), and every way a user or a tool stops it must leave complete files and no
process behind. Tools send different signals: a terminal's Ctrl-C is SIGINT, ``timeout``,
systemd, Slurm and Docker send SIGTERM, a closed terminal SIGHUP, and a runner can be SIGKILLed.

* :class:`StopSignals` turns SIGINT, SIGTERM and SIGHUP into one request to stop, which the
  runner acts on at points it chooses (:meth:`StopSignals.check` raises :class:`Stopped`), never
  in the middle of starting a child or writing a checkpoint. The run then stops its children in
  order (clients first, so they write their files; the server last), writes its summary and
  exits with 128 + the signal's number (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP).
* Children run in sessions of their own, so a signal to the runner's process group reaches the
  runner alone and the stop is the same ordered one as for a signal to its PID.
* :func:`guarded` wraps a child's command in ``python -m coach.runctl --parent PID -- CMD``:
  it asks Linux to send the child SIGTERM when the runner dies (``prctl(PR_SET_PDEATHSIG)``,
  which survives ``exec``), checks the runner is still there, then ``exec``s CMD. So a
  SIGKILLed runner leaves no server spinning and no client waiting: each gets SIGTERM at once
  (our clients then save and exit; they also watch their parent's PID, which covers systems
  without ``prctl``).
* :func:`lock_out` takes an ``flock`` on ``OUT/.lock`` for the whole run: a second run on the
  same folder refuses to start, and the kernel drops the lock of a killed runner, so no stale
  lock ever blocks a ``--resume``.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import functools
import os
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from types import FrameType, TracebackType
from typing import TypeVar

__all__ = ["STOP_SIGNALS", "Stopped", "StopSignals", "stoppable", "exit_status", "guarded",
           "set_parent_death_signal", "RunLock", "lock_out"]

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
PR_SET_PDEATHSIG = 1
LOCK_NAME = ".lock"


class Stopped(KeyboardInterrupt):
    """A stop signal arrived: a KeyboardInterrupt (every Ctrl-C path handles it) that knows
    which signal it was, for the exit status."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)

    @property
    def status(self) -> int:
        return 128 + self.signum


def exit_status(exc: BaseException) -> int:
    """The exit status a stopped run returns: 128 + signal (plain Ctrl-C: 130)."""
    return exc.status if isinstance(exc, Stopped) else 128 + signal.SIGINT


_active: list[StopSignals] = []


class StopSignals:
    """``with StopSignals() as stop: ... stop.check() ...``: record the first stop signal.

    The handler only records, so a signal never interrupts what the runner is doing; ``check``
    raises :class:`Stopped` where stopping is safe. Contexts nest (``demo`` around each
    experiment): an inner one starts with the outer one's pending signal, and passes its own to
    the outer one when it exits. In a thread other than the main one (where Python cannot
    install handlers) it records nothing.
    """

    def __init__(self) -> None:
        self.signum: int | None = None
        self._old: dict[int, object] = {}

    def _handler(self, signum: int, _frame: FrameType | None) -> None:
        if self.signum is None:
            self.signum = signum

    def __enter__(self) -> StopSignals:
        if _active and self.signum is None:
            self.signum = _active[-1].signum
        if threading.current_thread() is threading.main_thread():
            for s in STOP_SIGNALS:
                self._old[s] = signal.signal(s, self._handler)
            _active.append(self)
        return self

    def __exit__(self, et: type[BaseException] | None, e: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self in _active:
            _active.remove(self)
            for s, old in self._old.items():
                signal.signal(s, old)  # type: ignore[arg-type]
            if self.signum is not None and _active:
                _active[-1]._handler(self.signum, None)

    @property
    def requested(self) -> bool:
        return self.signum is not None

    def check(self) -> None:
        """Raise :class:`Stopped` if a stop signal has arrived."""
        if self.signum is not None:
            raise Stopped(self.signum)


F = TypeVar("F", bound=Callable[..., int])


def stoppable(fn: F) -> F:
    """Run a command (returning its exit status) under :class:`StopSignals`: a stop signal
    anywhere in it waits for the command's next ``check``, and a :class:`Stopped` it lets out
    becomes its exit status."""

    @functools.wraps(fn)
    def wrapper(*args: object, **kwargs: object) -> int:
        with StopSignals():
            try:
                return fn(*args, **kwargs)
            except Stopped as exc:
                return exc.status

    return wrapper  # type: ignore[return-value]


# ---------------------------------------------------------------------------- parent death
def set_parent_death_signal(signum: int = signal.SIGTERM) -> bool:
    """Ask the kernel to send ``signum`` to this process when its parent dies (Linux only);
    False where ``prctl`` is not available."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, int(signum), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def guarded(cmd: list[str], parent: int | None = None) -> list[str]:
    """``cmd`` run so that it gets SIGTERM when ``parent`` (default: this process) dies."""
    return [sys.executable, "-m", "coach.runctl", "--parent", str(parent or os.getpid()),
            "--", *cmd]


def _guard_main(argv: list[str]) -> int:
    """``python -m coach.runctl --parent PID -- CMD...``: die with PID, then become CMD."""
    if len(argv) < 4 or argv[0] != "--parent" or argv[2] != "--" or not argv[1].isdigit():
        sys.stderr.write("usage: python -m coach.runctl --parent PID -- CMD [ARG...]\n")
        return 2
    set_parent_death_signal(signal.SIGTERM)
    if os.getppid() != int(argv[1]):  # the parent died before the request was made
        return 1
    cmd = argv[3:]
    try:
        os.execvp(cmd[0], cmd)
    except OSError as exc:
        sys.stderr.write(f"cannot run {cmd[0]}: {exc.strerror}\n")
        return 127
    return 0  # not reached


# ---------------------------------------------------------------------------- one run a folder
class RunLock:
    """An exclusive ``flock`` on ``OUT/.lock`` holding this runner's PID, released by
    :meth:`release` or by the kernel when the process ends however it ends."""

    def __init__(self, out: Path) -> None:
        import fcntl

        self.path = Path(out) / LOCK_NAME
        self._fd: int | None = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            holder = os.pread(self._fd, 32, 0).decode(errors="replace").strip()
            os.close(self._fd)
            self._fd = None
            if exc.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                raise
            raise _usage_error(f"another run{f' (pid {holder})' if holder else ''} is writing "
                               f"to {out}; wait for it or choose another --out") from None
        os.ftruncate(self._fd, 0)
        os.pwrite(self._fd, f"{os.getpid()}\n".encode(), 0)

    def release(self) -> None:
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.ftruncate(self._fd, 0)
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> RunLock:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    def __del__(self) -> None:
        self.release()


def lock_out(out: Path) -> RunLock:
    """Lock ``out`` (which must exist) for this run; a usage error (exit 2) if it is taken."""
    return RunLock(out)


def _usage_error(message: str) -> Exception:
    try:
        from coach.cli import UsageError

        return UsageError(message)
    except ImportError:  # pragma: no cover - the CLI is always there in the package
        return RuntimeError(message)


if __name__ == "__main__":
    sys.exit(_guard_main(sys.argv[1:]))
