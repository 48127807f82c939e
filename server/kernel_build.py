"""Build the server's kernels ahead of time into one extension module (``numba.pycc``).

Why: a start that imports numba and loads its cached kernels spends about half a second on
it, and each call pays numba's dispatcher; the built module imports in milliseconds and calls
straight into the compiled code (:mod:`server.physics.compiled` explains how it is used and
when it is not).

``python -m server --warm-up`` runs this in a fresh process (``python -m server.kernel_build``,
beside its own filling of numba's cache) with numba's JIT and an empty numba cache of its own: then every kernel the warm-ups reach is
compiled in that process, kernels called only by kernels too, and numba knows each one's
argument types, which the build exports them with. A kernel compiled for more than one set of
types is left to numba (a built function has one). The module and a file with each export's
argument types (for ``ROLESOCCER_KERNEL_CHECK``) go beside the server's sources; older builds
are removed. Without a C compiler, numba.pycc or a writable folder the build says why and the
server keeps numba's JIT.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import Any

__all__ = ["build", "start_build", "PendingBuild", "arg_spec",
           "warm_up_all", "warm_up_sensors"]

_SERVER = Path(__file__).resolve().parent


def arg_spec(t: Any) -> list | None:
    """What :mod:`server.physics.compiled` checks an argument of numba type ``t`` against;
    None for a type a built function cannot take."""
    from numba.core import types

    if isinstance(t, types.Array):
        return ["array", str(t.dtype), t.ndim, t.layout, bool(t.mutable)]
    if isinstance(t, (types.Literal, types.Omitted)):
        return None
    if isinstance(t, types.Boolean):
        return ["bool"]
    if isinstance(t, types.Integer):
        return ["int"]
    if isinstance(t, types.Float):
        return ["float"]
    if isinstance(t, types.BaseTuple):
        subs = [arg_spec(x) for x in t.types]
        return None if any(s is None for s in subs) else ["tuple", subs]
    return None


def _types_alone(func: Any, signature: Any) -> bool:
    """Whether numba.pycc can type ``func`` as an export of its own. A few kernels that numba
    compiles as callees fail there (two module constants assigned to one local are typed as
    two literals); they are only called by kernels, which compile them as callees."""
    from numba.core import compiler, typed_passes
    from numba.core.errors import TypingError
    from numba.core.registry import cpu_target

    try:
        typed_passes.type_inference_stage(cpu_target.typing_context, cpu_target.target_context,
                                          compiler.run_frontend(func), signature.args,
                                          signature.return_type, {})
    except TypingError:
        return False
    return True


def warm_up_sensors() -> None:
    """Compile, or load, the sensor kernels and the datagram reader's (the physics' load in
    ``init_weather``)."""
    from server import intake
    from server.logs import show_table
    from server.sensors import body_sensor, coach_vision, vision

    vision.warm_up()
    body_sensor.warm_up()
    coach_vision.warm_up()
    show_table.warm_up()
    intake.warm_up()


def warm_up_all() -> None:
    """Run every kernel the server calls from Python, on throwaway inputs (``--warm-up``)."""
    from protocol import params as P
    from protocol.player_types import generate
    from server.physics import step as physics
    from server.sensors import vision

    warm_up_sensors()
    vision.warm_up_scene()
    sp = P.server_params({})
    physics.warm_up(physics.PhysicsParams(sp, generate(P.player_params({}), sp)))


def build() -> str:
    """Compile the kernels into ``server/_kernels_<key>``; return what was built (one line).
    Must run with ``ROLESOCCER_KERNELS=jit`` and a fresh ``NUMBA_CACHE_DIR``."""
    from server.physics import compiled

    if compiled.mode() != "jit":
        raise RuntimeError("the build needs ROLESOCCER_KERNELS=jit")
    out_dir = _SERVER
    warm_up_all()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numba.pycc's pending deprecation
        from numba.pycc import CC
    key = compiled.source_key()
    name = compiled.MODULE_PREFIX + key
    cc = CC(name)
    exports: dict[str, list] = {}
    left: list[str] = []
    for func, _options, dispatcher in compiled.kernels():
        sigs = list(getattr(dispatcher, "signatures", ()))
        if len(sigs) != 1:
            if len(sigs) > 1:
                left.append(func.__name__)
            continue
        full = dispatcher.overloads[sigs[0]].signature
        specs = [arg_spec(t) for t in full.args]
        if any(s is None for s in specs):
            left.append(f"{func.__name__} (argument types {full.args})")
            continue
        if not _types_alone(func, full):
            left.append(func.__name__)
            continue
        export = compiled.export_name(func)
        cc.export(export, full)(func)
        exports[export] = specs
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="rolesoccer-kernels-") as tmp:
        cc.output_dir = tmp
        cc.verbose = False
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cc.compile()
        built = [f for f in os.listdir(tmp) if f.startswith(name + ".") and f.endswith(".so")]
        if len(built) != 1:
            raise RuntimeError(f"numba.pycc left {sorted(os.listdir(tmp))}")
        (Path(tmp) / (name + ".json")).write_text(json.dumps({"key": key, "exports": exports}))
        for old in os.listdir(out_dir):
            if old.startswith(compiled.MODULE_PREFIX):
                (out_dir / old).unlink(missing_ok=True)
        # the module first, then the file that makes it usable (see compiled._load_built)
        os.replace(Path(tmp) / built[0], out_dir / built[0])
        os.replace(Path(tmp) / (name + ".json"), out_dir / (name + ".json"))
    line = (f"built {len(exports)} kernels ahead of time in {time.perf_counter() - t0:.1f} s "
            f"(server/{built[0]})")
    if left:
        line += ("; not exported (kernels call them; more than one set of argument types, or "
                 "not typed on their own): " + ", ".join(left))
    return line


class PendingBuild:
    """A build running in a process of its own (numba's JIT, an empty numba cache of its own),
    so that ``--warm-up`` fills numba's cache on the other core meanwhile."""

    def __init__(self) -> None:
        self._cache = tempfile.mkdtemp(prefix="rolesoccer-numba-")
        env = {**os.environ, "ROLESOCCER_KERNELS": "jit", "NUMBA_CACHE_DIR": self._cache}
        env.pop("ROLESOCCER_KERNEL_CHECK", None)
        self._out = tempfile.TemporaryFile(mode="w+")
        self._err = tempfile.TemporaryFile(mode="w+")
        self.proc: subprocess.Popen | None
        self.why = ""
        try:
            self.proc = subprocess.Popen([sys.executable, "-m", "server.kernel_build"], env=env,
                                         stdout=self._out, stderr=self._err, text=True,
                                         cwd=str(_SERVER.parent))
        except OSError as exc:
            self.proc, self.why = None, str(exc)

    def result(self, timeout: float = 900.0) -> str:
        """Its line, once it has ended, or why nothing was built."""
        try:
            if self.proc is None:
                return _nothing_built(self.why)
            try:
                status = self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
                return _nothing_built(f"no result within {timeout:.0f} s")
            self._out.seek(0)
            self._err.seek(0)
            lines = self._out.read().strip().splitlines()
            if status == 0 and lines:
                return lines[-1]
            return _nothing_built(
                (self._err.read().strip().splitlines() or ["no output"])[-1][:300])
        finally:
            self._out.close()
            self._err.close()
            shutil.rmtree(self._cache, ignore_errors=True)


def _nothing_built(why: str) -> str:
    return f"no kernels built ahead of time ({why}); the server uses numba's cache"


def start_build() -> PendingBuild | str:
    """A build of the kernels, begun, unless one for the current sources is there (then the
    line that says so)."""
    from server.physics import compiled

    name = compiled.MODULE_PREFIX + compiled.source_key()
    present = os.listdir(_SERVER)
    if name + ".json" in present and any(
            f.startswith(name + ".") and f.endswith(".so") for f in present):
        return "the kernels built ahead of time are up to date"
    return PendingBuild()


def main() -> int:
    if shutil.which(os.environ.get("CC", "cc")) is None and shutil.which("gcc") is None:
        print("no C compiler (cc or gcc)", file=sys.stderr)
        return 1
    if not os.access(_SERVER, os.W_OK):
        print(f"the server's folder cannot be written ({_SERVER.name})", file=sys.stderr)
        return 1
    print(build(), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
