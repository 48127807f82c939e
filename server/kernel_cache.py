"""Where the compiled kernels are cached, and a word when the server has to compile them.

The physics and sensor kernels are compiled by numba once and then loaded from its cache:
about 0.4 s at a start, against 20-60 s to compile them. ``make install`` fills the cache. Two
cases still compile at a start, and a user should know why the server is silent for that long:

- the cache is empty or stale (a first start without ``make install``, an upgrade): compiled
  once, loaded at every later start;
- no cache can be written at all (a read-only install, and no writable user cache folder):
  numba would refuse to load the kernels ("no locator available"), so the server points
  ``NUMBA_CACHE_DIR`` at a fresh temporary folder and compiles at every start.

Either way the server says so when the first compilation begins (:class:`CompileWatch`), and
once more before its Listening line how many kernels it compiled and how long that took
(:func:`report`). :func:`ensure_writable` must run before numba is imported.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

__all__ = ["ensure_writable", "CompileWatch", "report", "compiled_kernels"]

#: the server's folders with compiled kernels: numba caches each beside its source
KERNEL_DIRS = ("physics", "sensors", "logs")


def _writable(path: Path) -> bool:
    """numba's own test: the folder can be made and a file written in it."""
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


def _user_cache() -> Path | None:
    """numba's user-wide cache folder on Linux (appdirs: $XDG_CACHE_HOME or ~/.cache); None
    when there is no home to put it in (not a folder relative to wherever the server runs)."""
    base = os.environ.get("XDG_CACHE_HOME")
    if not base:
        home = os.path.expanduser("~")
        if home.startswith("~"):
            return None
        base = os.path.join(home, ".cache")
    return Path(base) / "numba"


def ensure_writable(dirs: Sequence[Path] | None = None, user_dir: Path | None = None,
                    env: dict[str, str] | None = None) -> str | None:
    """Make sure numba can cache every kernel; return why not, after falling back, else None.

    numba looks, for each kernel, in ``NUMBA_CACHE_DIR`` if set, then beside the kernel's
    source (``__pycache__``), then in the user-wide folder. Only when none can be written
    does this set ``NUMBA_CACHE_DIR`` (in ``env``, default ``os.environ``) to a new temporary
    folder, and say so."""
    env = os.environ if env is None else env
    given = env.get("NUMBA_CACHE_DIR")
    if given and _writable(Path(given)):
        return None
    root = Path(__file__).resolve().parent
    dirs = [root / d / "__pycache__" for d in KERNEL_DIRS] if dirs is None else list(dirs)
    user = _user_cache() if user_dir is None else user_dir
    unwritable = [d for d in dirs if not _writable(d)]
    if not unwritable or (user is not None and _writable(user)):
        return None
    where = ", ".join(str(d.parent) for d in unwritable)
    env["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="rolesoccer-kernels-")
    return (f"no cache can be written (a read-only install: {where}; nor "
            + (str(user) if user is not None else "a user cache folder (no home)")
            + (f", nor NUMBA_CACHE_DIR={given}" if given else "") + ")")


class CompileWatch:
    """Says once, through ``say``, that numba has started to compile a kernel (it loaded none
    of this start's from its cache), and keeps when (``started``, ``time.perf_counter``; None
    while nothing was compiled). Imports numba: make it after :func:`ensure_writable`. With the
    kernels built ahead of time (server.physics.compiled) nothing compiles: it watches nothing
    and numba is not imported."""

    def __init__(self, say: Callable[[str], None], why: str | None) -> None:
        from server.physics import compiled

        self.started: float | None = None
        self._event = None
        if compiled.mode() == "aot":
            return
        from numba.core import event

        watch = self

        class _FirstCompile(event.Listener):
            def on_start(self, ev: object) -> None:
                if watch.started is None:
                    watch.started = time.perf_counter()
                    say("compiling the physics and sensor kernels, 20-60 s: "
                        + (f"{why}, so again at every start" if why else
                           "numba's cache is empty or stale (make install fills it), so once"))

            def on_end(self, ev: object) -> None:
                pass

        self._event, self._listener = event, _FirstCompile()
        event.register("numba:compile", self._listener)

    def stop(self) -> None:
        if self._event is not None:
            self._event.unregister("numba:compile", self._listener)
            self._event = None

    def report(self, why: str | None) -> str | None:
        """:func:`report` of the time since the first compilation began, or None."""
        if self.started is None:
            return None
        return report(time.perf_counter() - self.started, why)


def compiled_kernels(modules: Iterable[object] | None = None) -> list[str]:
    """The names of the numba kernels of ``modules`` (default: the server's loaded modules)
    that were compiled in this process rather than loaded from the cache."""
    if modules is None:
        modules = [m for n, m in list(sys.modules.items())
                   if (n == "server" or n.startswith("server.")) and m is not None]
    seen: set[int] = set()
    out: list[str] = []
    for module in modules:
        for value in list(vars(module).values()):
            stats = getattr(value, "stats", None)
            if stats is None or not hasattr(value, "py_func") or id(value) in seen:
                continue
            seen.add(id(value))
            if sum(stats.cache_misses.values()):
                out.append(value.py_func.__qualname__)
    return sorted(out)


def report(seconds: float, why: str | None, modules: Iterable[object] | None = None) -> str | None:
    """The line to print before Listening when kernels were compiled at this start, or None."""
    names = compiled_kernels(modules)
    if not names:
        return None
    head = f"compiled {len(names)} kernel{'s' if len(names) != 1 else ''} in {seconds:.1f} s"
    if why:
        return f"{head}: {why}; they are compiled again at every start"
    return f"{head} (numba's cache was empty or stale; later starts load them)"
