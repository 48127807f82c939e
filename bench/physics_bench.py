"""Benchmark: microseconds per ``server.physics.step.step`` with 22 players and the ball.

``run()`` is called by the bench harness (``python -m bench``); the file also runs alone:
``python bench/physics_bench.py``.  Scenarios: all players dashing (rcssserver's own throughput
capture uses ``(dash 50)``), a mixed cycle (dash / turn / kick / tackle / turn_neck), a crowd
(players packed at the start; they spread within a few cycles), and a scrum (the 22 players and
the ball put back on a 1.2 m grid before every cycle, so collisions resolve every cycle; the
reset is inside the timing).  Defaults: rcssserver's parameters with its
default noise (player_rand 0.1, ball_rand 0.05), 18 heterogeneous types.  Best of three.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from protocol.params import player_params, server_params  # noqa: E402
from protocol.player_types import generate  # noqa: E402
from server.physics import step as physics  # noqa: E402
from server.physics.commands import Commands  # noqa: E402
from server.physics.params_view import PhysicsParams  # noqa: E402
from server.physics.world import NUM_SLOTS, enable_player, new_world  # noqa: E402


def _world(params: PhysicsParams, spread: float, seed: int):
    rng = np.random.default_rng(seed)
    w = new_world(params.sp, params.types)
    for s in range(NUM_SLOTS):
        enable_player(w, s, params.sp, params.types, ptype=s % len(params.types),
                      goalie=s % 11 == 0)
        w.pos[s] = rng.uniform(-spread, spread, 2)
    w.play_mode = "play_on"
    return w


def _dash_all(_: int) -> Commands:
    c = Commands(order=list(range(NUM_SLOTS)))
    for s in range(NUM_SLOTS):
        c.dash(s, 50.0)
    return c


def _mixed(i: int) -> Commands:
    c = Commands(order=list(range(NUM_SLOTS)))
    for s in range(NUM_SLOTS):
        r = (s + i) % 5
        if r == 0:
            c.dash(s, 100.0, 30.0)
        elif r == 1:
            c.turn(s, 40.0)
        elif r == 2:
            c.kick(s, 80.0, 10.0)
        elif r == 3:
            c.tackle(s, 0.0)
        else:
            c.dash(s, 60.0)
        c.turn_neck(s, 10.0 if i % 2 else -10.0)
    return c


def _time(params: PhysicsParams, make_cmds, spread: float, n: int, repack: bool = False) -> float:
    best = float("inf")
    for rep in range(3):
        w = _world(params, spread, rep)
        rng = np.random.default_rng(rep)
        cmds = [make_cmds(i) for i in range(n)]
        packed = np.array([(0.6 * (s % 5), 0.6 * (s // 5)) for s in range(NUM_SLOTS)])
        ball = np.array([0.3, 0.3])
        t0 = time.perf_counter()
        for c in cmds:
            if repack:
                w.pos[:] = packed
                w.ball_pos = ball.copy()
            physics.step(w, c, rng, params)
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def run(n: int = 2000) -> dict:
    sp = server_params()
    params = PhysicsParams(sp, generate(player_params(), sp))
    return {
        "us per step, 22 players dash 50": round(_time(params, _dash_all, 30.0, n), 1),
        "us per step, 22 players mixed commands": round(_time(params, _mixed, 30.0, n), 1),
        "us per step, 22 players crowded (collisions)": round(_time(params, _mixed, 2.0, n), 1),
        "us per step, 22 players scrum (collide every cycle)": round(
            _time(params, _mixed, 2.0, n // 4, repack=True), 1),
        "us per step, no commands": round(_time(params, lambda i: Commands(order=[]), 30.0, n), 1),
    }


if __name__ == "__main__":
    for k, v in run().items():
        print(f"{k:50s} {v}")
