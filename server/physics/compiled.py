"""The server's compiled kernels: from a module built ahead of time when there is one, else
numba's JIT.

numba compiles the physics and sensor kernels once and loads them from its cache at every
start, but importing numba and its first load are about half a second of a start that should
take well under one (issue 11), and every call goes through numba's dispatcher, which types its
arguments first. ``python -m server --warm-up`` (``make install``) therefore also builds the
kernels into one extension module with ``numba.pycc`` (``server/_kernels_<key>.*.so``, by
:mod:`server.kernel_build`), which imports without numba. Its key hashes every source file of
the server and the protocol and numba's, numpy's and Python's versions, so after any change
the server falls back to numba's JIT (the same code, only slower to start) until the next
warm-up builds the module again.

A kernel module writes ``from server.physics.compiled import njit`` instead of numba's. With
the built module, ``njit`` returns the built function for each kernel the build exported, and
for a kernel it did not a stand-in: if anything calls a stand-in from Python, every kernel of
the process turns into numba's dispatcher at once (:func:`use_jit`), because a kernel numba
compiles must find dispatchers, not built functions, among its globals.

A built function trusts its arguments (a float64 array read where it was built for int64 is
garbage, where numba would have compiled another version). ``ROLESOCCER_KERNEL_CHECK=1`` (the
test suite sets it) checks every call's arguments against the types it was built for, and
``ROLESOCCER_KERNELS=jit`` never loads the built module.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["njit", "mode", "use_jit", "source_key", "export_name", "kernels", "MODULE_PREFIX"]

_SERVER = Path(__file__).resolve().parent.parent
#: the built module's name, then its key: ``server._kernels_<key>``
MODULE_PREFIX = "_kernels_"
_KEY_CHARS = 20


class _Kernel:
    """One kernel of the process: its Python function, numba's options, what callers got."""

    __slots__ = ("func", "options", "obj")

    def __init__(self, func: Callable, options: dict[str, Any]) -> None:
        self.func = func
        self.options = options
        self.obj: Any = None


_KERNELS: list[_Kernel] = []
_state: dict[str, Any] = {"mode": None, "module": None, "specs": {}, "why": None}


def export_name(func: Callable) -> str:
    """The built module's name for ``func``: its module path and name, a C identifier."""
    return f"{func.__module__.replace('.', '_')}__{func.__name__}"


def source_key() -> str:
    """What the built module was built from: a change to any of it makes the module stale."""
    h = hashlib.sha256()
    for root in (_SERVER, _SERVER.parent / "protocol"):
        for path in sorted(root.rglob("*.py")):
            h.update(str(path.relative_to(root.parent)).encode())
            h.update(b"\0")
            h.update(path.read_bytes())
    h.update(f"numpy {np.__version__}; python {sys.version}".encode())
    spec = importlib.util.find_spec("numba")
    if spec is None or spec.origin is None:
        h.update(b"no numba")
    else:
        version = Path(spec.origin).with_name("_version.py")
        h.update(version.read_bytes() if version.exists() else spec.origin.encode())
    return h.hexdigest()[:_KEY_CHARS]


def _load_built() -> tuple[Any, dict[str, list]] | str:
    """The built module and its argument types, or why there is none to use."""
    if os.environ.get("ROLESOCCER_KERNELS", "").lower() == "jit":
        return "ROLESOCCER_KERNELS=jit"
    key = source_key()
    name = MODULE_PREFIX + key
    try:
        present = [f for f in os.listdir(_SERVER) if f.startswith(name + ".")]
    except OSError:
        present = []
    if not any(f.endswith(".so") for f in present) or name + ".json" not in present:
        return "no kernels built for this source (python -m server --warm-up builds them)"
    try:
        specs = json.loads((_SERVER / (name + ".json")).read_text())["exports"]
        module = importlib.import_module(f"server.{name}")
    except (ImportError, OSError, ValueError, KeyError) as exc:
        return f"the built kernels do not load ({exc})"
    return module, specs


def mode() -> str:
    """``"aot"`` while the built module serves the kernels, else ``"jit"`` (numba's)."""
    if _state["mode"] is None:
        built = _load_built()
        if isinstance(built, str):
            _state.update(mode="jit", why=built)
        else:
            _state.update(mode="aot", module=built[0], specs=built[1])
    return _state["mode"]


def why_jit() -> str | None:
    """Why numba's JIT serves the kernels (None while the built module does)."""
    mode()
    return _state["why"]


def kernels() -> list[tuple[Callable, dict[str, Any], Any]]:
    """Every kernel defined so far: (Python function, numba options, the object callers got)."""
    return [(k.func, k.options, k.obj) for k in _KERNELS]


def njit(*args: Any, **options: Any) -> Any:
    """numba's ``njit`` (bare or with options), served by the built module when there is one."""
    if len(args) == 1 and callable(args[0]) and not options:
        return _define(args[0], {})
    if args:
        raise TypeError("njit: signatures are not used here; give options only")
    return lambda func: _define(func, options)


def _define(func: Callable, options: dict[str, Any]) -> Any:
    kernel = _Kernel(func, options)
    _KERNELS.append(kernel)
    if mode() == "jit":
        import numba

        kernel.obj = numba.njit(**options)(func)
        return kernel.obj
    name = export_name(func)
    built = getattr(_state["module"], name, None)
    if built is None:
        kernel.obj = _StandIn(kernel)
    elif os.environ.get("ROLESOCCER_KERNEL_CHECK") == "1":
        kernel.obj = _checked(built, name, _state["specs"][name])
    else:
        kernel.obj = built
    return kernel.obj


class _StandIn:
    """A kernel the build did not export (one only kernels call). Called from Python, it hands
    every kernel to numba's JIT and runs as numba's dispatcher."""

    def __init__(self, kernel: _Kernel) -> None:
        self._kernel = kernel
        self.__name__ = kernel.func.__name__
        self.__doc__ = kernel.func.__doc__

    def __call__(self, *args: Any) -> Any:
        use_jit(f"{self._kernel.func.__module__}.{self.__name__} was not built ahead of time")
        return self._kernel.obj(*args)


def use_jit(why: str) -> None:
    """Serve every kernel from numba's JIT from now on: each module's names for the built
    functions and stand-ins are rebound to numba's dispatchers."""
    if mode() == "jit":
        return
    print(f"rolesoccer-server: {why}: numba compiles or loads the kernels now", file=sys.stderr,
          flush=True)
    import numba

    swap: dict[int, Any] = {}
    old = [kernel.obj for kernel in _KERNELS]  # alive until the end: ids stay theirs
    for kernel in _KERNELS:
        dispatcher = numba.njit(**kernel.options)(kernel.func)
        swap[id(kernel.obj)] = dispatcher
        kernel.obj = dispatcher
    _state.update(mode="jit", why=why)
    for module in list(sys.modules.values()):
        names = getattr(module, "__dict__", None)
        if not isinstance(names, dict):
            continue
        for attr, value in list(names.items()):
            if id(value) in swap and not isinstance(value, type):
                names[attr] = swap[id(value)]
    del old


# ------------------------------------------------------------------ checking the arguments

def _checked(built: Callable, name: str, spec: list) -> Callable:
    """``built`` behind a test of each argument against the types it was built for.

    An array is tested once per array object: the server passes the same world arrays every
    cycle, and a test of each of some 40 arguments at every call made a test server's cycle
    ten times slower. An ndarray's type, dtype and shape stay what they were (the server
    never reassigns them), so the same object passes again; a plain Python float, int or
    bool where one is wanted passes at once."""
    n = len(spec)
    seen: list[Any] = [None] * n
    plain = [{"float": float, "int": int, "bool": bool}.get(w[0]) for w in spec]

    def call(*args: Any) -> Any:
        if len(args) != n:
            raise TypeError(f"{name}: {len(args)} arguments, built for {n}")
        for i in range(n):
            arg = args[i]
            if arg is seen[i] or type(arg) is plain[i]:
                continue
            bad = _mismatch(arg, spec[i])
            if bad:
                raise TypeError(f"{name}: argument {i} is {bad}, built for {spec[i]}")
            if spec[i][0] == "array":
                seen[i] = arg
        return built(*args)

    call.__name__ = name
    return call


def _mismatch(arg: Any, want: list) -> str | None:
    kind = want[0]
    if kind == "array":
        _, dtype, ndim, layout, mutable = want
        if not isinstance(arg, np.ndarray):
            return type(arg).__name__
        if arg.dtype.name != dtype or arg.ndim != ndim:
            return f"a {arg.ndim}-d {arg.dtype.name} array"
        if layout == "C" and not arg.flags.c_contiguous:
            return "an array not C-contiguous"
        if layout == "F" and not arg.flags.f_contiguous:
            return "an array not Fortran-contiguous"
        if mutable and not arg.flags.writeable:
            return "a read-only array"
        return None
    if kind == "float":
        return None if isinstance(arg, (float, np.floating)) else type(arg).__name__
    if kind == "int":
        ok = isinstance(arg, (int, np.integer)) and not isinstance(arg, (bool, np.bool_))
        return None if ok else type(arg).__name__
    if kind == "bool":
        return None if isinstance(arg, (bool, np.bool_)) else type(arg).__name__
    if kind == "tuple":
        if not isinstance(arg, tuple) or len(arg) != len(want[1]):
            return type(arg).__name__
        for sub, w in zip(arg, want[1], strict=True):
            bad = _mismatch(sub, w)
            if bad:
                return f"a tuple holding {bad}"
        return None
    return None
