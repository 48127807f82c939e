"""Replay rcssserver 19 traces through server.physics.step.step (no sockets) and match every number.

rcss_trace_basic.json: one type-0 player and a trainer; per time T the see_global and sense_body
after the step that produced T, then the commands of the think phase of T (they act in T -> T+1;
trainer moves act at once).  rcss_trace_ball.json: the ball alone after a trainer move.
Positions and velocities must agree to 1e-4 absolute or 1e-5 relative (rcssserver prints 6
significant digits), angles and sense_body fields exactly as rcssserver prints them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from physics_refdata import (
    apply_trainer_moves,
    commands_for,
    load_json,
    one_player_world,
    reference_params,
    vec,
)

from server.physics import step as physics
from server.physics.world import NUM_SLOTS, VIEW_WIDTH_NAMES, reset_collision_flags

PARAMS = reference_params()


def close(ours: float, ref: float) -> bool:
    return abs(ours - ref) <= 1e-4 or abs(ours - ref) <= 1e-5 * abs(ref)


def rad2ideg(a: float) -> int:
    """rcssserver's Rad2IDeg: truncation toward zero."""
    return int(a * (180.0 / math.pi))


def quantize(v: float, q: float) -> float:
    return round(v / q) * q


def sense_body_physics(w, slot: int) -> dict:
    """The physics fields of a v15 sense_body as rcssserver computes them."""
    vel = w.vel[slot]
    speed = quantize(math.hypot(vel[0], vel[1]), 0.01)
    th = 0.0 if (vel[0] == 0 and vel[1] == 0) else math.atan2(vel[1], vel[0])
    body = math.radians(w.body[slot])
    neck = math.radians(w.neck[slot])
    rel = th - body - neck
    rel = float(physics.normalize_rad(rel))
    collision = []
    if w.collide_ball[slot]:
        collision.append("(ball)")
    if w.collide_player[slot]:
        collision.append("(player)")
    if w.collide_post[slot]:
        collision.append("(post)")
    return {
        "view_mode": ["high" if w.view_quality[slot] else "low", VIEW_WIDTH_NAMES[w.view_width[slot]]],
        "stamina": [round(float(w.stamina[slot])), float(w.effort[slot]), round(float(w.capacity[slot]))],
        "speed": [round(speed, 2), rad2ideg(rel)],
        "head_angle": rad2ideg(neck),
        "kick": int(w.kick_count[slot]), "dash": int(w.dash_count[slot]),
        "turn": int(w.turn_count[slot]), "say": int(w.say_count[slot]),
        "turn_neck": int(w.turn_neck_count[slot]), "catch": int(w.catch_count[slot]),
        "move": int(w.move_count[slot]), "change_view": int(w.change_view_count[slot]),
        "tackle": {"expires": int(w.tackle_cycles[slot]), "count": int(w.tackle_count[slot])},
        "collision": " ".join(collision) if collision else "none",
    }


def check_state(w, entry: dict, failures: list) -> None:
    t = entry["time"]
    ball, pl = entry["ball"], entry["player"]
    ours = {"bx": w.ball_pos[0], "by": w.ball_pos[1], "bvx": w.ball_vel[0], "bvy": w.ball_vel[1],
            "px": w.pos[0, 0], "py": w.pos[0, 1], "pvx": w.vel[0, 0], "pvy": w.vel[0, 1]}
    ref = {"bx": ball["x"], "by": ball["y"], "bvx": ball["vx"], "bvy": ball["vy"],
           "px": pl["x"], "py": pl["y"], "pvx": pl["vx"], "pvy": pl["vy"]}
    for k in ours:
        if not close(float(ours[k]), float(ref[k])):
            failures.append((t, k, float(ours[k]), ref[k]))
    # see_global (v7+ trainer) prints angles rounded
    if round(float(w.body[0])) != pl["body"]:
        failures.append((t, "body", float(w.body[0]), pl["body"]))
    if round(float(w.neck[0])) != pl["neck"]:
        failures.append((t, "neck", float(w.neck[0]), pl["neck"]))
    sb = entry["sense_body"]
    mine = sense_body_physics(w, 0)
    for k, v in mine.items():
        r = sb[k]
        if k == "stamina":
            ok = v[0] == r[0] and abs(v[1] - r[1]) < 1e-6 and v[2] == r[2]
        elif k == "speed":
            ok = abs(v[0] - r[0]) < 1e-9 and v[1] == r[1]
        else:
            ok = v == r
        if not ok:
            failures.append((t, "sense_body." + k, v, r))
    assert w.time == t


def test_basic_trace_matches_rcssserver() -> None:
    trace = load_json("rcss_trace_basic.json")
    rng = np.random.default_rng(1)
    w = one_player_world(PARAMS, -20.0, 0.0)
    w.team_names[0] = "ProbeTeam"
    w.time = 0
    physics.move_ball(w, -5.0, 10.0)
    physics.step(w, None, rng, PARAMS)
    failures: list = []
    for entry in trace["cycles"]:
        check_state(w, entry, failures)
        reset_collision_flags(w)  # sense_body was sent
        apply_trainer_moves(w, entry["commands"]["trainer"], PARAMS)
        look = entry.get("look_after_commands")
        if look:
            assert close(w.ball_pos[0], look["ball"]["x"]) and close(w.ball_pos[1], look["ball"]["y"])
        physics.step(w, commands_for(0, entry["commands"]["player"]), rng, PARAMS)
    assert not failures, failures[:10]


@pytest.mark.parametrize("index", [0, 1, 2])
def test_ball_trace_matches_rcssserver(index: int) -> None:
    traj = load_json("rcss_trace_ball.json")["trajectories"][index]
    w = one_player_world(PARAMS, 0.0, 0.0)
    w.active[:] = False
    words = traj["move_command"].strip("()").replace("(", " ").replace(")", " ").split()
    x, y, _a, vx, vy = map(float, words[2:7])
    physics.move_ball(w, x, y, vx, vy)
    w.time = traj["move_sent_in_think_phase_of_time"]
    rng = np.random.default_rng(2)
    for st in traj["states"]:
        physics.step(w, None, rng, PARAMS)
        assert w.time == st["time"]
        ref_pos, ref_vel = vec(st["ball"]), vec(st["ball"], "vx", "vy")
        for o, r in zip(list(w.ball_pos) + list(w.ball_vel), list(ref_pos) + list(ref_vel), strict=True):
            assert close(float(o), float(r)), (st["time"], w.ball_pos, w.ball_vel, st["ball"])


def test_seeded_run_is_reproducible() -> None:
    """Same seed, same 22-player noisy run, bit for bit."""
    from physics_refdata import noisy_match

    a = noisy_match(seed=7)
    b = noisy_match(seed=7)
    for name in ("pos", "vel", "body", "stamina", "ball_pos", "ball_vel"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    c = noisy_match(seed=8)
    assert not np.array_equal(a.pos, c.pos)
    assert NUM_SLOTS == a.pos.shape[0]
