"""The kernels built ahead of time (server.physics.compiled, server.kernel_build).

What they must do: give exactly what numba's JIT gives, in a noisy 22-player game with every
kind of command, its sees, sense_bodys, hears, a coach's see_global and a monitor's show; load
without numba; and, under ``ROLESOCCER_KERNEL_CHECK``, refuse an argument of a type they were
not built for instead of reading it as the wrong one.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from server.physics import compiled

ROOT = Path(__file__).resolve().parent.parent

needs_build = pytest.mark.skipif(
    compiled.mode() != "aot" and os.environ.get("ROLESOCCER_KERNELS", "") != "jit",
    reason=f"no kernels built for this source ({compiled.why_jit()}): make test builds them")

COMMANDS = ("dash", "turn", "kick", "tackle", "catch", "turn_neck", "change_view", "say",
            "pointto", "attentionto", "move", "dash2")


def play(cycles: int = 120, seed: int = 11) -> dict[str, str]:
    """A noisy 11 v 11 game of random commands, every message hashed (run in a process of
    its own, under one kernel mode)."""
    from tests.refharness import Match

    rng = np.random.default_rng(seed)
    m = Match(11, 11, version=19, seed=seed, player_rand=0.1, ball_rand=0.05, kick_rand=0.1,
              wind_none=False, wind_force=10.0, wind_rand=0.3, tackle_rand_factor=2.0,
              random_seed=seed)
    monitor = m.endpoint()
    m.st._on_player_port(b"(dispinit version 5)\0", monitor.getsockname())
    coach_sock, coach = m.connect_coach("l", 19)
    m.coach(coach, "(eye on)")
    digests = {"players": hashlib.sha256(), "coach": hashlib.sha256(),
               "monitor": hashlib.sha256(), "world": hashlib.sha256()}
    m.mode("play_on")
    for t in range(cycles):
        for side in ("l", "r"):
            for u in range(1, 12):
                kind = COMMANDS[int(rng.integers(len(COMMANDS)))]
                a, b = (float(x) for x in rng.uniform(-180, 180, 2))
                text = {
                    "dash": f"(dash {a:.3f} {b / 2:.3f})", "dash2": f"(dash {abs(a)})",
                    "turn": f"(turn {a:.2f})", "kick": f"(kick {abs(a):.2f} {b:.2f})",
                    "tackle": f"(tackle {a:.1f} {'true' if b > 0 else 'false'})",
                    "catch": f"(catch {a:.1f})", "turn_neck": f"(turn_neck {a / 2:.1f})",
                    "change_view": "(change_view " + ("narrow", "normal", "wide")[t % 3] + ")",
                    "say": f'(say "m{t}x{u}")', "pointto": f"(pointto {abs(a) / 4:.1f} {b:.1f})",
                    "attentionto": f"(attentionto {'our' if b > 0 else 'opp'} {1 + t % 11})",
                    "move": f"(move {a / 4:.2f} {b / 6:.2f})",
                }[kind]
                m.command(side, u, text)
                if kind != "turn_neck":
                    m.command(side, u, f"(turn_neck {b / 3:.1f})")
        if t % 17 == 0:
            m.ball(float(rng.uniform(-50, 50)), float(rng.uniform(-30, 30)),
                   float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)))
        m.step()
        m.st.send_sense_body()
        m.st.send_synch_visuals()
        m.st.send_coach_messages()
        for side in ("l", "r"):
            for u in range(1, 12):
                for msg in m.inbox(side, u):
                    digests["players"].update(msg.encode("latin-1"))
        for data in m.drain(coach_sock):
            digests["coach"].update(data)
        for data in m.drain(monitor):
            digests["monitor"].update(data)
        w = m.w
        for arr in (w.pos, w.vel, w.body, w.neck, w.stamina, w.ball_pos, w.ball_vel):
            digests["world"].update(np.ascontiguousarray(arr).tobytes())
    m.close()
    return {k: v.hexdigest() for k, v in digests.items()}


def _python(code: str, env: dict[str, str] | None = None, timeout: float = 300
            ) -> subprocess.CompletedProcess:
    """``code`` in a fresh interpreter (its own kernel mode); it must succeed."""
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                         text=True, timeout=timeout)
    assert out.returncode == 0, out.stderr[-2000:]
    return out


def _play_in(env_mode: str | None) -> tuple[dict[str, str], str]:
    env = {k: v for k, v in os.environ.items() if k != "ROLESOCCER_KERNELS"}
    if env_mode:
        env["ROLESOCCER_KERNELS"] = env_mode
    out = _python("import json, sys\nfrom tests.test_server_compiled_kernels import play\n"
                  "from server.physics import compiled\nd = play()\n"
                  "print(json.dumps({'digests': d, 'mode': compiled.mode(), "
                  "'numba': 'numba' in sys.modules}))", env, timeout=600)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert res["numba"] == (res["mode"] == "jit"), res
    return res["digests"], res["mode"]


@needs_build
def test_built_kernels_give_what_numba_jit_gives() -> None:
    built, mode = _play_in(None)
    assert mode == "aot"
    jit, mode = _play_in("jit")
    assert mode == "jit"
    assert built == jit


@needs_build
def test_a_server_with_built_kernels_does_not_load_numba() -> None:
    out = _python("import sys\nfrom server.cli import build_stadium\n"
                  "st = build_stadium(['server::port=0', 'server::coach_port=0', "
                  "'server::olcoach_port=0'], use_conf=False)\n"
                  "st.close()\nprint(sorted(m for m in sys.modules if m.split('.')[0] in "
                  "('numba', 'llvmlite')))")
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_a_checked_kernel_refuses_what_it_was_not_built_for() -> None:
    spec = [["array", "float64", 1, "C", True], ["int"], ["float"], ["bool"],
            ["tuple", [["float"], ["float"]]]]
    calls = []
    f = compiled._checked(lambda *a: calls.append(a) or 7, "k", spec)
    good = (np.zeros(3), 2, 1.5, True, (1.0, 2.0))
    assert f(*good) == 7 and len(calls) == 1
    bad = [
        (np.zeros(3, dtype=np.int64), 2, 1.5, True, (1.0, 2.0)),   # dtype
        (np.zeros((3, 1)), 2, 1.5, True, (1.0, 2.0)),              # ndim
        (np.zeros(6)[::2], 2, 1.5, True, (1.0, 2.0)),              # layout
        (np.zeros(3), 2.0, 1.5, True, (1.0, 2.0)),                 # int wanted
        (np.zeros(3), True, 1.5, True, (1.0, 2.0)),                # a bool is not an int
        (np.zeros(3), 2, 1, True, (1.0, 2.0)),                     # float wanted
        (np.zeros(3), 2, 1.5, 1, (1.0, 2.0)),                      # bool wanted
        (np.zeros(3), 2, 1.5, True, (1.0, 2)),                     # inside a tuple
        (np.zeros(3), 2, 1.5, True),                               # too few
        ([0.0, 0.0, 0.0], 2, 1.5, True, (1.0, 2.0)),               # not an array
    ]
    ro = np.zeros(3)
    ro.flags.writeable = False
    bad.append((ro, 2, 1.5, True, (1.0, 2.0)))
    for args in bad:
        with pytest.raises(TypeError):
            f(*args)
    assert len(calls) == 1


def test_every_kernel_module_uses_the_shim() -> None:
    """numba's own njit in a server module would import numba at every start."""
    own = {"compiled.py", "kernel_build.py"}  # the shim itself, and the build
    offenders = [str(p.relative_to(ROOT)) for p in (ROOT / "server").rglob("*.py")
                 if p.name not in own and ("from numba import" in p.read_text()
                                           or "numba.njit" in p.read_text())]
    assert offenders == []


def test_a_stand_in_hands_every_kernel_to_numba() -> None:
    """A kernel the build left out, called from Python, turns the process over to the JIT and
    gives numba's answer (run where the built module serves)."""
    out = _python("from server.physics import compiled\n"
                  "from server.sensors import see_numtext, body_sensor\n"
                  "import numpy as np\n"
                  "print(compiled.mode())\n"
                  "buf = np.zeros(32, dtype=np.uint8)\n"
                  "n = see_numtext.write_g(12.5, buf, 0)\n"
                  "print(compiled.mode(), bytes(buf[:n]).decode(), "
                  "type(body_sensor.sense_body_render).__name__)\n")
    lines = out.stdout.strip().splitlines()
    if lines[0] == "aot":
        assert "not built ahead of time" in out.stderr
    assert lines[-1] == "jit 12.5 CPUDispatcher"
