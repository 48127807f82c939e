"""The step's compiled draws (server.physics.draws) and its fused passes (server.physics.cycle).

What they must do: draw exactly the doubles numpy's Generator draws, in the same order, on
the Generator's own state (so the Generator goes on as if it had drawn them itself); and the
fused step must leave the world and the Generator exactly as the separate passes do, in a
noisy, windy game with players and the ball at the goal posts, in every kind of play mode.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from protocol.params import player_params, server_params
from protocol.player_types import generate
from server.physics import step as physics
from server.physics.commands import Commands
from server.physics.draws import buffer_view, fill, permutation, permuted, state_view
from server.physics.params_view import ensure_params
from server.physics.world import NUM_SLOTS, enable_player, new_world


def test_compiled_draws_are_the_generators_own() -> None:
    ours, ref = np.random.default_rng(2024), np.random.default_rng(2024)
    view = state_view(ours)
    assert view is not None
    buf = np.zeros(50)
    for i in range(400):
        k = i % 7
        if i % 4 == 0:
            fill(view, buf, k)
            assert buf[:k].tolist() == ref.random(k).tolist()
        elif i % 4 == 1:
            assert ours.random() == ref.random()
        elif i % 4 == 2:  # the buffered 32-bit half the compiled draws must leave alone
            assert ours.integers(0, 2**32 - 1) == ref.integers(0, 2**32 - 1)
        else:
            assert ours.uniform(-math.pi, math.pi, 3).tolist() == \
                ref.uniform(-math.pi, math.pi, 3).tolist()
    assert ours.bit_generator.state == ref.bit_generator.state


def test_compiled_permutation_is_the_generators_own() -> None:
    ours, ref = np.random.default_rng(7), np.random.default_rng(7)
    view, kept = state_view(ours), buffer_view(ours)
    assert view is not None and kept is not None
    out = np.zeros(22, dtype=np.int64)
    for i in range(600):
        if i % 3 == 0:
            n = 1 + i % 22
            permutation(view, kept, n, out)
            assert out[:n].tolist() == ref.permutation(n).tolist()
        elif i % 3 == 1:
            assert ours.integers(0, 2**32 - 1) == ref.integers(0, 2**32 - 1)
        else:
            assert ours.random() == ref.random()
            n = i % 30
            assert permuted(ours, n) == ref.permutation(n).tolist()
    assert ours.bit_generator.state == ref.bit_generator.state
    other = np.random.Generator(np.random.MT19937(3))
    assert permuted(other, 9) == np.random.Generator(np.random.MT19937(3)).permutation(9).tolist()


def test_only_numpys_pcg64_is_drawn_from_compiled_code() -> None:
    assert state_view(np.random.Generator(np.random.MT19937(1))) is None
    rng = np.random.default_rng(5)
    assert state_view(rng) is state_view(rng)


def _world(sp, pts, params):
    w = new_world(sp, pts)
    w.params = params
    for s in range(NUM_SLOTS):
        enable_player(w, s, sp, pts, ptype=s % len(pts), goalie=s % 11 == 0)
    w.play_mode = "play_on"
    # a few players and the ball right at the goal posts, the rest spread
    w.pos[:] = [(-40.0 + 4.0 * (s % 11), -20.0 + 3.5 * (s // 2 % 11)) for s in range(NUM_SLOTS)]
    w.pos[1] = (52.4, 7.0)
    w.pos[2] = (-52.45, -6.9)
    w.pos[13] = (52.2, -7.1)
    w.ball_pos = np.array([52.3, 6.95])
    w.ball_vel = np.array([0.8, 0.3])
    return w


@pytest.mark.parametrize("mode", ["play_on", "before_kick_off", "kick_off_l", "time_over"])
def test_fused_step_equals_the_separate_passes(monkeypatch: pytest.MonkeyPatch, mode: str) -> None:
    sp = server_params({"player_rand": 0.1, "ball_rand": 0.05, "wind_none": False,
                        "wind_force": 10.0, "wind_rand": 0.3, "prand_factor_l": 1.5,
                        "team_actuator_noise": True})
    pts = generate(player_params(), sp)
    params = ensure_params(sp, pts)
    runs = []
    for fused in (True, False):
        if not fused:
            monkeypatch.setattr(physics, "state_view", lambda rng: None)
        w = _world(sp, pts, params)
        w.play_mode = mode
        w.wind_vector = np.array([3.0, -2.0])
        w.wind_rand = 0.3
        rng = np.random.default_rng(77)
        cmd_rng = np.random.default_rng(78)
        trail = []
        for t in range(60):
            # the stadium's own commands have no order (the think phase shuffles the players)
            c = Commands(order=None if t % 2 else list(range(NUM_SLOTS)))
            for s in range(NUM_SLOTS):
                a, b = cmd_rng.uniform(-100, 100, 2)
                kind = (s + t) % (9 if t % 3 else 3)  # every third cycle turns and dashes only
                if kind == 0:
                    c.dash(s, float(a), float(b))
                elif kind == 1:
                    c.turn(s, float(b))
                elif kind == 2:
                    c.dash_legs(s, (float(a), float(b)), (float(a) / 2, 0.0))
                elif kind == 3:
                    c.kick(s, abs(float(a)), float(b))
                elif kind == 4:
                    c.tackle(s, float(b), bool(t % 2))
                elif kind == 5:
                    c.catch(s, float(b))
                elif kind == 6:
                    c.pointto(s, abs(float(a)) / 4, float(b))
                if s % 4 == 0:
                    c.add_say(s)
                c.turn_neck(s, float(b) / 3)
            if t % 4:  # the think phase's end (as the stadium runs it), or inside the step
                physics.apply_commands(w, c, rng, params)
                physics.step(w, c, rng, params, commands_applied=True)
            else:
                physics.step(w, c, rng, params)
            trail.append(b"".join(np.ascontiguousarray(x).tobytes() for x in (
                w.pos, w.vel, w.accel, w.body, w.body_next, w.neck, w.stamina, w.effort,
                w.recovery, w.capacity, w.state, w.shown_state, w.dash_count, w.arm_timer,
                w.kick_cycles, w.dash_cycles, w.collide_post, w.ball_pos, w.ball_vel, w.turn_count,
                w.neck_next, w.turn_neck_count, w.say_count, w.arm_dest, w.arm_timer,
                w.tackle_cycles, w.tackle_count, w.kick_count))
                + str((w.time, w.stoppage_time)).encode())
        runs.append((trail, rng.bit_generator.state))
    assert runs[0][0] == runs[1][0]
    assert runs[0][1] == runs[1][1]
