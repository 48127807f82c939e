"""Benchmark: RL env steps per second, one env and K envs in parallel processes, and the env's
overhead against the built-in learner on the same task.

* ``env_steps_per_second_k{K}``: K = 1, 2, 4 ``EnvVector`` workers, each with its own
  rolesoccer-server on free ports, 2 vs 1 passing (role design) with primitive actions, so a
  step is one server cycle (random actions from the caller's process, auto-reset); the figure
  is all K envs' steps over ``SECONDS`` of wall time after a warm-up.
* ``env_meta_cycles_per_second``: one env, role design, meta-actions chosen at random from the
  role's legal ones (what a learner against the env does), server cycles per second.
* ``builtin_cycles_per_second``: ``rolesoccer train passing --design role`` (five processes:
  server, trainer, goalie, two learning attackers) measured in the same run; the ratio of the
  two is the env's overhead, CPU of learning included on the built-in side. On a shared
  machine the CPU milliseconds per cycle (the env's process and its server; the built-in's
  four clients summed and its server) say more than wall-clock rates.

Timings are figures to read, never assertions; the machine is shared (quote medians side by
side). Runs alone: ``python bench/env_bench.py``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

SECONDS = 8.0
KS = (1, 2, 4)


def _primitive_env():
    from agents.env import passing_env

    return passing_env(kind="role", action="primitive")


def _vector_steps(k: int, seconds: float) -> float:
    from agents.env.vector import EnvVector

    vec = EnvVector(_primitive_env, k)
    try:
        starts = vec.reset(seed=100)
        agents = [list(o) for o, _i in starts]
        space = vec.action_space(vec.possible_agents[0])
        space.seed(0)

        def actions() -> list[dict]:
            return [{a: space.sample() for a in ag} for ag in agents]

        t_end = time.perf_counter() + 1.0  # warm-up
        while time.perf_counter() < t_end:
            for i, res in enumerate(vec.step(actions())):
                agents[i] = list(res[4]["next"][0]) if "next" in res[4] else list(res[0])
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            for i, res in enumerate(vec.step(actions())):
                agents[i] = list(res[4]["next"][0]) if "next" in res[4] else list(res[0])
            n += k
        return n / (time.perf_counter() - t0)
    finally:
        vec.close()


def _proc_cpu(pid: int) -> float:
    """CPU seconds (user + system) of a live process, from /proc (Linux)."""
    import os

    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _meta_cycles(seconds: float) -> tuple[float, float, float]:
    """(cycles/s, env process CPU ms per cycle, server CPU ms per cycle)."""
    import numpy as np

    from agents.env import passing_env

    env = passing_env(kind="role")
    rng = np.random.default_rng(0)
    try:
        obs, info = env.reset(seed=100)
        pid = env.server.proc.pid
        c0, t0, cpu0, srv0 = env.cycles, time.perf_counter(), time.process_time(), \
            _proc_cpu(pid)
        while time.perf_counter() - t0 < seconds:
            if not env.agents:
                obs, info = env.reset()
            acts = {a: int(rng.choice(np.flatnonzero(info[a]["action_mask"])))
                    for a in env.agents if info[a]["needs_action"]}
            obs, _r, _te, _tr, info = env.step(acts)
        n = env.cycles - c0
        wall, cpu, srv = (time.perf_counter() - t0, time.process_time() - cpu0,
                          _proc_cpu(pid) - srv0)
        return n / wall, 1000 * cpu / n, 1000 * srv / n
    finally:
        env.close()


def _builtin(episodes: int = 120) -> tuple[float, float, float]:
    """(cycles/s, client CPU ms per cycle, server CPU ms per cycle) of the built-in run."""
    from bench.passing_bench import run as passing_run

    fig = passing_run(episodes=episodes)
    cycles = fig["cycles_per_second"] * fig["wall_seconds"]
    cpu = fig["cpu_seconds"]
    clients = sum(v for k, v in cpu.items() if k != "server")
    return fig["cycles_per_second"], 1000 * clients / cycles, 1000 * cpu.get("server", 0) / cycles


def run(seconds: float = SECONDS) -> dict:
    out: dict[str, object] = {}
    for k in KS:
        out[f"env_steps_per_second_k{k}"] = round(_vector_steps(k, seconds), 1)
    meta, cpu, srv = _meta_cycles(seconds)
    b_cps, b_cpu, b_srv = _builtin()
    out["env_meta_cycles_per_second"] = round(meta, 1)
    out["builtin_cycles_per_second"] = round(b_cps, 1)
    out["env_over_builtin_cycles"] = round(meta / b_cps, 2) if b_cps else None
    out["env_process_cpu_ms_per_cycle"] = round(cpu, 2)
    out["env_server_cpu_ms_per_cycle"] = round(srv, 2)
    out["builtin_clients_cpu_ms_per_cycle"] = round(b_cpu, 2)
    out["builtin_server_cpu_ms_per_cycle"] = round(b_srv, 2)
    return out


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
