"""Unit tests of rcssserver 19's action rules as server.physics.step implements them (noise off,
the reference configuration): kick, tackle, catch, collisions, goal posts, move, stamina."""

from __future__ import annotations

import math

import numpy as np
import pytest
from physics_refdata import one_player_world, reference_params

from server.physics import step as physics
from server.physics.commands import Commands
from server.physics.world import (
    CATCH_FAULT,
    KICK_FAULT,
    TACKLE_FAULT,
    enable_player,
    new_world,
    slot_of,
)

P = reference_params()
SP = P.sp


def rng() -> np.random.Generator:
    return np.random.default_rng(5)


def world_with_ball(dx: float, dy: float, body: float = 0.0):
    w = one_player_world(P, 0.0, 0.0)
    w.body[0] = w.body_next[0] = body
    physics.move_ball(w, dx, dy)
    return w


def speed(v: np.ndarray) -> float:
    return float(math.hypot(v[0], v[1]))


# ------------------------------------------------------------------ kick

def test_kick_power_falls_with_distance_and_angle() -> None:
    w = world_with_ball(0.6, 0.0)
    c = Commands()
    c.kick(0, 100, 0)
    physics.step(w, c, rng(), P)
    dist_diff = 0.6 - 0.3 - 0.085
    eff = 100 * 0.027 * (1 - 0.25 * dist_diff / 0.7)
    assert w.ball_vel[0] == pytest.approx(eff * SP.ball_decay, rel=1e-12)
    assert w.kick_count[0] == 1 and w.events[0][0] == "kick"
    # the same kick with the ball at 90 deg off the body loses another 12.5 %
    w = world_with_ball(0.0, 0.6)
    c = Commands()
    c.kick(0, 100, 90)
    physics.step(w, c, rng(), P)
    eff90 = 100 * 0.027 * (1 - 0.25 * 0.5 - 0.25 * dist_diff / 0.7)
    assert w.ball_vel[1] == pytest.approx(eff90 * SP.ball_decay, rel=1e-12)


def test_kick_outside_kickable_area_fails() -> None:
    w = world_with_ball(P.kickable_area[0] + 0.01, 0.0)
    c = Commands()
    c.kick(0, 100, 0)
    physics.step(w, c, rng(), P)
    assert w.kick_count[0] == 0 and np.all(w.ball_vel == 0)
    assert w.shown_state[0] & KICK_FAULT
    assert ("kick_fault", 0) in w.events


def test_kick_before_kick_off_has_no_effect() -> None:
    w = world_with_ball(0.5, 0.0)
    w.play_mode = "before_kick_off"
    c = Commands()
    c.kick(0, 100, 0)
    physics.step(w, c, rng(), P)
    assert np.all(w.ball_vel == 0) and w.time == 0 and w.stoppage_time == 1


def test_ball_speed_is_capped_only_when_accelerated() -> None:
    w = world_with_ball(0.4, 0.0)
    w.ball_vel = np.array([2.9, 0.0])
    c = Commands()
    c.kick(0, 100, 0)
    physics.step(w, c, rng(), P)
    assert speed(w.ball_vel) == pytest.approx(SP.ball_speed_max * SP.ball_decay)
    # a trainer-set speed above ball_speed_max is not clamped
    w = world_with_ball(20.0, 0.0)
    w.ball_vel = np.array([5.0, 0.0])
    physics.step(w, None, rng(), P)
    assert w.ball_vel[0] == pytest.approx(5.0 * SP.ball_decay)


def test_kickable_area_is_per_player_type() -> None:
    for t in P.types:
        assert P.kickable_area[t.id] == pytest.approx(t.player_size + SP.ball_size + t.kickable_margin)
    assert len(set(np.round(P.kickable_area, 6))) > 1


# ------------------------------------------------------------------ tackle

def test_tackle_success_and_busy_cycles() -> None:
    w = world_with_ball(0.5, 0.0)
    c = Commands()
    c.tackle(0, 0.0)
    physics.step(w, c, rng(), P)
    # prob of failure (0.5/2)^6 ~ 2.4e-4: with this seed the tackle succeeds at full power
    assert w.events[0][0] == "tackle"
    assert w.ball_vel[0] == pytest.approx(SP.max_tackle_power * SP.tackle_power_rate * SP.ball_decay)
    assert w.tackle_count[0] == 1 and w.tackle_cycles[0] == SP.tackle_cycles - 1
    # while the tackle lasts, body commands are ignored (M_command_done)
    for _ in range(SP.tackle_cycles - 1):
        c = Commands()
        c.dash(0, 100)
        physics.step(w, c, rng(), P)
    assert w.dash_count[0] == 0 and w.tackle_cycles[0] == 0
    c = Commands()
    c.dash(0, 100)
    physics.step(w, c, rng(), P)
    assert w.dash_count[0] == 1


def test_tackle_behind_fails_with_zero_back_dist() -> None:
    w = world_with_ball(-0.5, 0.0)
    c = Commands()
    c.tackle(0, 0.0)
    physics.step(w, c, rng(), P)
    assert w.shown_state[0] & TACKLE_FAULT and np.all(w.ball_vel == 0)
    assert w.tackle_count[0] == 1


def test_tackle_probability_matches_exponent_rule() -> None:
    # ball 1.9 m ahead, 0.5 m aside: success probability 1 - ((1.9/2)^6 + (0.5/1.25)^6)
    p_fail = (1.9 / SP.tackle_dist) ** SP.tackle_exponent + (0.5 / SP.tackle_width) ** SP.tackle_exponent
    g = np.random.default_rng(11)
    n, ok = 400, 0
    for _ in range(n):
        w = world_with_ball(1.9, 0.5)
        c = Commands()
        c.tackle(0, 0.0)
        physics.step(w, c, g, P)
        ok += w.events[0][0] == "tackle"
    assert abs(ok / n - (1 - p_fail)) < 0.08


# ------------------------------------------------------------------ catch

def goalie_world(dx: float, dy: float):
    w = new_world(SP, P.types)
    enable_player(w, 0, SP, P.types, ptype=0, goalie=True)
    w.pos[0] = (-45.0, 0.0)
    w.play_mode = "play_on"
    physics.move_ball(w, -45.0 + dx, dy)
    return w


def test_goalie_catch_moves_goalie_to_the_ball() -> None:
    w = goalie_world(1.0, 0.0)
    c = Commands()
    c.catch(0, 0.0)
    physics.step(w, c, rng(), P)
    assert w.catch_count[0] == 1 and ("catch", 0) in w.events
    # goalie stepped to touching distance of the ball, facing it, and stopped
    assert w.pos[0, 0] == pytest.approx(-45.0 + 1.0 - SP.ball_size - P.types[0].player_size)
    assert w.body[0] == pytest.approx(0.0)
    assert w.catch_ban[0] == SP.catch_ban_cycle - 1


def test_catch_needs_goalie_area_and_no_ban() -> None:
    w = one_player_world(P, -45.0, 0.0)
    physics.move_ball(w, -44.0, 0.0)
    c = Commands()
    c.catch(0, 0.0)
    physics.step(w, c, rng(), P)
    assert w.catch_count[0] == 0 and w.shown_state[0] & CATCH_FAULT
    # outside catchable_area_l: fault, counted as nothing
    w = goalie_world(SP.catchable_area_l + 0.2, 0.0)
    c = Commands()
    c.catch(0, 0.0)
    physics.step(w, c, rng(), P)
    assert w.catch_count[0] == 0 and w.shown_state[0] & CATCH_FAULT
    # during the catch ban a catch is a fault
    w = goalie_world(1.0, 0.0)
    w.catch_ban[0] = 2
    c = Commands()
    c.catch(0, 0.0)
    physics.step(w, c, rng(), P)
    assert w.catch_count[0] == 0


def test_catch_direction_rotates_the_area() -> None:
    w = goalie_world(0.0, 1.0)
    c = Commands()
    c.catch(0, 90.0)
    physics.step(w, c, rng(), P)
    assert ("catch", 0) in w.events
    assert w.body[0] == pytest.approx(90.0)


# ------------------------------------------------------------------ collisions and posts

def test_overlapping_players_are_pushed_apart() -> None:
    w = new_world(SP, P.types)
    a, b = slot_of(0, 1), slot_of(1, 1)
    for s in (a, b):
        enable_player(w, s, SP, P.types)
    w.play_mode = "play_on"
    w.pos[a] = (0.0, 0.0)
    w.pos[b] = (0.3, 0.0)
    w.vel[a] = (0.5, 0.0)
    physics.move_ball(w, 20, 20)
    physics.step(w, None, rng(), P)
    d = speed(w.pos[a] - w.pos[b])
    assert d >= 0.6 - 1e-12
    assert w.collide_player[a] and w.collide_player[b]
    assert w.vel[a, 0] == pytest.approx(0.5 * 0.4 * -0.1)


def test_trainer_move_onto_ball_pushes_player_off() -> None:
    for mode in ("play_on", "before_kick_off"):
        w = one_player_world(P, -10.0, 0.0)
        w.play_mode = mode
        physics.move_ball(w, 3.0, 4.0)
        physics.move_player(w, 0, 3.0, 4.0, 0.0, (0.0, 0.0), P, rng=rng())
        d = speed(w.pos[0] - w.ball_pos)
        assert d == pytest.approx(SP.ball_size + P.types[0].player_size, abs=1e-3)
        assert w.collide_ball[0]
        if mode == "before_kick_off":
            assert np.all(w.ball_pos == (3.0, 4.0))


def test_ball_bounces_off_goal_post() -> None:
    post_y = SP.goal_width / 2 + 0.06
    w = one_player_world(P, -40.0, 0.0)
    physics.move_ball(w, 50.0, post_y, 2.0, 0.0)
    physics.step(w, None, rng(), P)
    # hits the post (centre x 52.44, radius 0.06 + ball_size) and comes back
    assert w.ball_pos[0] < 52.44 - 0.06 - SP.ball_size + 1e-6
    physics.step(w, None, rng(), P)
    assert w.ball_vel[0] < 0.0


def test_player_post_collision_flag() -> None:
    post_y = SP.goal_width / 2 + 0.06
    w = one_player_world(P, 52.44 - 0.5, post_y)
    w.vel[0] = (0.6, 0.0)
    physics.step(w, None, rng(), P)
    assert w.collide_post[0]
    assert speed(w.pos[0] - np.array([52.44, post_y])) >= 0.06 + 0.3


# ------------------------------------------------------------------ move, turn, neck, stamina

def test_move_only_before_kick_off_and_mirrored_for_right() -> None:
    w = new_world(SP, P.types)
    r = slot_of(1, 3)
    enable_player(w, r, SP, P.types)
    c = Commands()
    c.move(r, -10.0, 5.0)
    physics.step(w, c, rng(), P)
    assert tuple(w.pos[r]) == (10.0, -5.0) and w.move_count[r] == 1
    w.play_mode = "play_on"
    c = Commands()
    c.move(r, -20.0, 5.0)
    physics.step(w, c, rng(), P)
    assert tuple(w.pos[r]) == (10.0, -5.0) and w.move_count[r] == 1


def test_turn_neck_is_limited() -> None:
    w = one_player_world(P, 0.0, 0.0)
    for moment, expect in ((60, 60), (60, 90), (-200, -90)):
        c = Commands()
        c.turn_neck(0, moment)
        physics.step(w, c, rng(), P)
        assert w.neck[0] == pytest.approx(expect)


def test_turn_uses_type_inertia() -> None:
    w = one_player_world(P, 0.0, 0.0)
    t = 5
    w.ptype[0] = t
    w.vel[0] = (0.5, 0.0)
    c = Commands()
    c.turn(0, 60)
    physics.step(w, c, rng(), P)
    assert w.body[0] == pytest.approx(60 / (1 + P.types[t].inertia_moment * 0.5))


def test_low_stamina_lowers_effort_and_recovery_and_extra_stamina_helps() -> None:
    w = one_player_world(P, 0.0, 0.0)
    physics.move_ball(w, 30.0, 30.0)
    w.stamina[0] = 0.0
    c = Commands()
    c.dash(0, 100)
    physics.step(w, c, rng(), P)
    # stamina 0 + extra_stamina 50 pays 50 of the 100 asked.  rcssserver splits it between the
    # legs reusing the rescaled left share: left 50*50/100 = 25, right 50*50/(25+50); each leg
    # dashes with twice its share.
    left, right = 25.0, 50.0 * 50.0 / 75.0
    accel = (2 * left + 2 * right) / 2 * 0.006
    assert w.vel[0, 0] == pytest.approx(accel * P.types[0].player_decay)
    assert w.effort[0] == pytest.approx(1 - SP.effort_dec)
    assert w.recovery[0] == pytest.approx(1 - SP.recover_dec)
    assert w.stamina[0] == pytest.approx(w.recovery[0] * 45)


def test_before_kick_off_stops_players_and_keeps_time() -> None:
    w = one_player_world(P, 0.0, 0.0)
    w.play_mode = "before_kick_off"
    w.vel[0] = (1.0, 0.0)
    c = Commands()
    c.turn(0, 30)
    physics.step(w, c, rng(), P)
    # the turn is damped by the speed the player had when it was sent
    assert np.all(w.vel[0] == 0) and w.time == 0 and w.body[0] == pytest.approx(30 / (1 + 5 * 1.0))


def test_recover_restores_stamina() -> None:
    w = one_player_world(P, 0.0, 0.0)
    w.stamina[0], w.effort[0], w.recovery[0], w.capacity[0] = 10.0, 0.7, 0.6, 5.0
    physics.recover(w, P)
    assert (w.stamina[0], w.effort[0], w.recovery[0], w.capacity[0]) == (
        SP.stamina_max, P.types[0].effort_max, 1.0, SP.stamina_capacity)


# ------------------------------------------------------------------ noise and wind

def test_ball_noise_is_uniform_within_rand_times_speed() -> None:
    from physics_refdata import noisy_params

    params = noisy_params()
    g = np.random.default_rng(3)
    devs = []
    for _ in range(300):
        w = new_world(params.sp, params.types)
        w.play_mode = "play_on"
        physics.move_ball(w, 0.0, 0.0, 1.0, 0.0)
        physics.step(w, None, g, params)
        devs.append(speed(w.ball_pos - np.array([1.0, 0.0])))
    devs = np.array(devs)
    rand = params.sp.ball_rand
    assert devs.max() <= rand * 1.0 + 1e-12
    # radius uniform in [0, rand |v|]: mean rand/2
    assert abs(devs.mean() - rand / 2) < rand * 0.1


def test_player_noise_scales_with_speed() -> None:
    from physics_refdata import noisy_params

    params = noisy_params()
    g = np.random.default_rng(4)
    w = new_world(params.sp, params.types)
    enable_player(w, 0, params.sp, params.types)
    w.play_mode = "play_on"
    physics.move_ball(w, 30.0, 30.0)
    w.vel[0] = (0.5, 0.0)
    physics.step(w, None, g, params)
    dev = speed(w.pos[0] - np.array([-3.0 + 0.5, -37.0]))
    assert 0.0 < dev <= params.sp.player_rand * 0.5 + 1e-12


def test_wind_pushes_moving_ball() -> None:
    w = one_player_world(P, -40.0, 0.0)
    w.wind_vector = np.array([0.0, 100.0])
    w.wind_rand = 0.0  # rcssserver ignores the wind vector when wind_rand < EPS
    physics.move_ball(w, 0.0, 0.0, 1.0, 0.0)
    physics.step(w, None, rng(), P)
    assert w.ball_pos[1] == 0.0
    w.wind_rand = 0.01
    physics.move_ball(w, 0.0, 0.0, 1.0, 0.0)
    physics.step(w, None, rng(), P)
    # speed * (wind + jitter) / (ball_weight * 10000)
    expect = 1.0 * 100.0 / (SP.ball_weight * 10000.0)
    assert w.ball_pos[1] == pytest.approx(expect, rel=0.01)


def test_heterogeneous_kick_rand_adds_noise() -> None:
    t = next(t.id for t in P.types if t.kick_rand > 0)
    outs = []
    for seed in range(5):
        w = world_with_ball(0.5, 0.0)
        w.ptype[0] = t
        c = Commands()
        c.kick(0, 100, 0)
        physics.step(w, c, np.random.default_rng(seed), P)
        outs.append(tuple(w.ball_vel))
    assert len(set(outs)) == 5


def test_step_uses_the_worlds_own_params() -> None:
    w = new_world(SP, P.types)
    enable_player(w, 0, SP, P.types)
    w.play_mode = "play_on"
    physics.move_ball(w, 30.0, 30.0)
    c = Commands()
    c.dash(0, 100)
    physics.step(w, c, rng())
    assert w.vel[0, 0] == pytest.approx(0.6 * 0.4) and w.time == 1
    assert w.copy().params is w.params


@pytest.mark.parametrize("t", [1, 7, 13])
def test_heterogeneous_dash_uses_type_rate_decay_and_speed_max(t: int) -> None:
    pt = P.types[t]
    w = one_player_world(P, 0.0, 10.0)
    w.ptype[0] = t
    physics.move_ball(w, 40.0, 30.0)
    c = Commands()
    c.dash(0, 100)
    physics.step(w, c, rng(), P)
    assert w.vel[0, 0] == pytest.approx(100 * pt.dash_power_rate * pt.player_decay, rel=1e-12)
    for _ in range(60):
        w.stamina[0] = SP.stamina_max
        c = Commands()
        c.dash(0, 100)
        physics.step(w, c, rng(), P)
    # terminal speed: the type's speed max (when reachable), then decayed
    terminal = min(pt.player_speed_max, 100 * pt.dash_power_rate / (1 - pt.player_decay))
    assert w.vel[0, 0] == pytest.approx(terminal * pt.player_decay, rel=1e-6)


def test_move_player_accepts_velocity_as_two_numbers() -> None:
    w = new_world(SP, P.types)
    enable_player(w, 0, SP, P.types)
    physics.move_ball(w, 30.0, 30.0)
    physics.move_player(w, 0, 1.0, 2.0, 90.0, 0.5, -0.25)
    assert tuple(w.pos[0]) == (1.0, 2.0) and tuple(w.vel[0]) == (0.5, -0.25)
    assert w.body[0] == pytest.approx(90.0) and w.body_next[0] == w.body[0]
