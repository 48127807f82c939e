"""Resident memory of the server: idle after start, and after a short match; where it goes.

``run() -> dict``: VmRSS and VmHWM (peak) of ``rolesoccer-server`` read from /proc/PID/status
(1) idle, 3 s after its ports are bound, (2) after a 300-cycle synch-mode match of 11 v 11
scripted players (tests/scripted_team.py) with game and text logs on, read while the server
still runs. Then the breakdown: one fresh interpreter reports its own VmRSS after each step of
what the server loads (the interpreter, numpy, trio, the server's modules, the kernels built
ahead of time, one stadium), so each step's figure is what it adds; then the same with numba's
JIT serving the kernels (numba with llvmlite, the kernels from numba's cache), as a server
without a build for its sources runs.
With ``RCSSSERVER=/path/to/rcssserver`` the same two figures of rcssserver are printed beside.
``python -m bench.memory_bench`` runs it alone.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.soak.common import SoakServer, Udp, kill, spawn  # noqa: E402

MATCH_CYCLES = 300
_SHOW = re.compile(rb"^\(show (\d+) ")

# Each step runs after the ones before it, in one interpreter; VmRSS is read after each. The
# kernels are the built module's, or (ROLESOCCER_KERNELS=jit) numba's with LLVM, as the server
# would load them.
_STEPS = r"""
import sys, gc
def rss():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
print("interpreter", rss())
import numpy
print("numpy", rss())
from server.physics import compiled
if compiled.mode() == "jit":
    import numba, llvmlite.binding
    print("numba_llvmlite", rss())
else:
    print("the_built_module", rss())
import trio
print("trio", rss())
import server.cli, server.stadium, server.timer
print("server_modules", rss())
from server.kernel_build import warm_up_all
warm_up_all()
print("kernels_" + compiled.mode(), rss())
st = server.cli.build_stadium(["server::port=0", "server::coach_port=0",
                               "server::olcoach_port=0"], use_conf=False)
gc.collect()
print("one_stadium", rss())
"""


def breakdown(jit: bool = False) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("ROLESOCCER_KERNELS", None)
    if jit:
        env["ROLESOCCER_KERNELS"] = "jit"
    out = subprocess.run([sys.executable, "-c", _STEPS], capture_output=True, text=True,
                         cwd=ROOT, timeout=300, env=env).stdout.split("\n")
    figs: dict[str, float] = {}
    prev = 0
    tag = "_jit" if jit else ""
    for line in out:
        if line.strip():
            name, kb = line.split()
            figs[f"rss{tag}_added_by_{name}_mb"] = round((int(kb) - prev) / 1024, 1)
            prev = int(kb)
    figs[f"rss{tag}_total_of_the_steps_mb"] = round(prev / 1024, 1)
    return figs


def _wait_cycle(mon: Udp, cycle: int, timeout: float) -> int:
    deadline = time.monotonic() + timeout
    t = 0
    while time.monotonic() < deadline and t < cycle:
        m = _SHOW.match(mon.recv(1.0) or b"")
        if m:
            t = int(m.group(1))
    return t


def measure(command: list[str] | None, seed: int | None) -> dict[str, float]:
    """Idle and after-match memory of one server command (ours when ``command`` is None)."""
    with tempfile.TemporaryDirectory() as tmp:
        params = ["server::synch_mode=true", "server::auto_mode=true", "server::connect_wait=50",
                  "server::kick_off_wait=10", "server::game_over_wait=100000",
                  f"server::half_time={MATCH_CYCLES // 10}", "server::nr_normal_halfs=1",
                  "server::nr_extra_halfs=0", "server::penalty_shoot_outs=false",
                  f"server::game_log_dir={tmp}", f"server::text_log_dir={tmp}",
                  "server::keepaway_logging=false"]
        with SoakServer(params, seed=seed, command=command) as srv:
            time.sleep(3.0)
            idle = srv.memory_kb()
            mon = Udp()
            mon.hello("(dispinit version 4)", srv.port)
            teams = [spawn([str(ROOT / "tests" / "scripted_team.py"), str(srv.port), name, "11",
                            str(Path(tmp) / f"{name}.json"), "--idle", "5"])
                     for name in ("Lions", "Tigers")]
            try:
                reached = _wait_cycle(mon, MATCH_CYCLES, 300)
                after = srv.memory_kb()
            finally:
                mon.close()
                for t in teams:
                    kill(t)
    return {"idle_vmrss_mb": round(idle[0] / 1024, 1), "idle_vmhwm_mb": round(idle[1] / 1024, 1),
            "match_cycles": reached, "after_match_vmrss_mb": round(after[0] / 1024, 1),
            "after_match_vmhwm_mb": round(after[1] / 1024, 1)}


def run() -> dict[str, object]:
    figs: dict[str, object] = {f"rolesoccer_{k}": v for k, v in measure(None, 5).items()}
    rcss = os.environ.get("RCSSSERVER")
    if rcss:
        figs.update({f"rcssserver_{k}": v for k, v in measure([rcss], None).items()})
    figs.update(breakdown())
    figs.update(breakdown(jit=True))
    return figs


if __name__ == "__main__":
    for key, val in run().items():
        print(f"{key:58s} {val}")
