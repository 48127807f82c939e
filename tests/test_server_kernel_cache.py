"""server/kernel_cache.py: a server that must compile its kernels says so, and one that cannot
write numba's cache anywhere falls back to a temporary one instead of failing to load.

Paths under /proc stand for folders nobody may write (not even root, who runs CI)."""

from __future__ import annotations

import os
import types
from pathlib import Path

from server import kernel_cache

UNWRITABLE = Path("/proc/rolesoccer-no-such-folder")


def test_a_writable_place_changes_nothing(tmp_path: Path) -> None:
    env: dict[str, str] = {}
    assert kernel_cache.ensure_writable([tmp_path / "a"], UNWRITABLE, env) is None
    assert kernel_cache.ensure_writable([UNWRITABLE / "a"], tmp_path / "user", env) is None
    assert env == {}
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "given")}
    assert kernel_cache.ensure_writable([UNWRITABLE / "a"], UNWRITABLE, env) is None
    assert env == {"NUMBA_CACHE_DIR": str(tmp_path / "given")}


def test_a_read_only_install_gets_a_temporary_cache_and_a_reason() -> None:
    env = {"NUMBA_CACHE_DIR": str(UNWRITABLE / "given")}
    why = kernel_cache.ensure_writable([UNWRITABLE / "physics" / "__pycache__"],
                                       UNWRITABLE / "user", env)
    assert why is not None and "read-only" in why and str(UNWRITABLE / "physics") in why
    assert "NUMBA_CACHE_DIR=" in why
    cache = Path(env["NUMBA_CACHE_DIR"])
    try:
        assert cache.is_dir() and os.access(cache, os.W_OK)
        assert cache.name.startswith("rolesoccer-kernels-")
    finally:
        cache.rmdir()


def test_a_compiled_kernel_is_said_once_and_counted(tmp_path: Path, monkeypatch) -> None:
    """A kernel numba compiles (no cache: a fresh folder) triggers the one message and is
    counted by report(); the same kernel loaded from that cache is not."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    src = tmp_path / "kernels_under_test.py"
    src.write_text("from numba import njit\n\n@njit(cache=True)\ndef twice(x):\n"
                   "    return 2.0 * x\n\n@njit(cache=True)\ndef thrice(x):\n"
                   "    return 3.0 * x\n")
    said: list[str] = []

    def load() -> types.ModuleType:
        module = types.ModuleType("kernels_under_test")
        module.__file__ = str(src)
        exec(compile(src.read_text(), str(src), "exec"), module.__dict__)  # noqa: S102
        return module

    import numba

    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    watch = kernel_cache.CompileWatch(said.append, None)
    try:
        first = load()
        assert first.twice(2.0) == 4.0 and first.thrice(1.0) == 3.0
    finally:
        watch.stop()
    assert watch.started is not None
    assert len(said) == 1 and "once" in said[0]
    assert kernel_cache.compiled_kernels([first]) == ["thrice", "twice"]
    line = kernel_cache.report(12.34, None, [first])
    assert line is not None and line.startswith("compiled 2 kernels in 12.3 s")
    again = load()
    assert again.twice(2.0) == 4.0
    assert kernel_cache.compiled_kernels([again]) == []
    assert kernel_cache.report(1.0, None, [again]) is None
    assert "every start" in kernel_cache.report(1.0, "no cache can be written", [first])
