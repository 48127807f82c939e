"""µs per cycle to build see + sense_body for 22 players (``python -m bench.sensors_bench``).

A 22-player world with random positions, bodies, necks and velocities, the ball in play and a
few players pointing and tackling. Figures: the batched see (one numpy pass for all 22
observers), one see_message call per player (what a per-client loop costs), sense_body for 22,
and the total per cycle of batched see + sense_body.
"""

from __future__ import annotations

import time

import numpy as np

from protocol.params import server_params
from protocol.player_types import default_type
from server.physics.world import enable_player, new_world
from server.sensors.body_sensor import sense_body_message, sense_body_messages
from server.sensors.vision import see_message, see_messages_world


def _world(seed: int = 0):
    sp = server_params()
    types = [default_type(sp, 0)]
    w = new_world(sp, types)
    w.team_names[:] = ["Left", "Right"]
    rng = np.random.default_rng(seed)
    for s in range(22):
        enable_player(w, s, sp, types, goalie=(s % 11 == 0))
    w.pos[:] = rng.uniform((-50, -32), (50, 32), (22, 2))
    w.vel[:] = rng.normal(0, 0.3, (22, 2))
    w.body[:] = rng.uniform(-180, 180, 22)
    w.neck[:] = rng.uniform(-90, 90, 22)
    w.ball_pos[:] = rng.uniform(-20, 20, 2)
    w.ball_vel[:] = rng.normal(0, 1, 2)
    w.kick_cycles[:] = -1
    w.tackle_cycles[3] = 5
    w.arm_timer[[5, 16]] = 2
    w.arm_dest[[5, 16]] = (10.0, 10.0)
    w.time = 100
    w.play_mode = "play_on"
    return w, sp


def _per_cycle(fn, reps: int, rounds: int = 5) -> float:
    """Best of ``rounds`` mean CPU times (µs): the machine is shared, so CPU time of this process
    and the minimum over rounds are the signal."""
    fn()
    best = float("inf")
    n = max(reps // rounds, 1)
    for _ in range(rounds):
        t0 = time.process_time()
        for _ in range(n):
            fn()
        best = min(best, (time.process_time() - t0) / n)
    return best * 1e6


def run(reps: int = 200) -> dict:
    w, sp = _world()
    rng = np.random.default_rng(1)
    slots = list(range(22))
    va = sp.visible_angle * 4.0 / 3.0  # v18 synch_see normal view

    def see_batch() -> None:
        see_messages_world(w, slots, 18.0, sp, rng, visible_angles=va)

    def see_loop() -> None:
        for s in slots:
            see_message(w, s, 18.0, sp, rng, visible_angle=va)

    def body() -> None:
        sense_body_messages(w, slots, 18.0, sp)

    def body_loop() -> None:
        for s in slots:
            sense_body_message(w, s, 18.0, sp)

    def cycle() -> None:
        see_batch()
        body()

    b = _per_cycle(see_batch, reps)
    loop = _per_cycle(see_loop, max(reps // 4, 10))
    sb = _per_cycle(body, reps)
    sb_loop = _per_cycle(body_loop, reps)
    total = _per_cycle(cycle, reps)
    return {
        "see, 22 players batched (µs/cycle)": round(b, 1),
        "see, 22 see_message calls (µs/cycle)": round(loop, 1),
        "sense_body, 22 players batched (µs/cycle)": round(sb, 1),
        "sense_body, 22 sense_body_message calls (µs/cycle)": round(sb_loop, 1),
        "see batched + sense_body, 22 players (µs/cycle)": round(total, 1),
    }


if __name__ == "__main__":
    for k, v in run().items():
        print(f"{k:50s} {v}")
