"""The bipedal dash (``Player::applyDashEffect`` with two ``Leg``s), checked against the formulas
of rcssserver 19's source (noise off); the differential scenarios ``dash_legs_v*`` compare it
with the real server value by value."""

from __future__ import annotations

import math

import numpy as np
from physics_refdata import one_player_world, reference_params

from server.physics import step as physics
from server.physics.commands import Commands

P = reference_params()
SP = P.sp
T0 = P.types[0]


def _dash(setup) -> object:  # noqa: ANN001
    w = one_player_world(P, -20.0, 10.0)
    physics.move_ball(w, 30.0, 20.0)
    c = Commands(order=list(range(22)))
    setup(c)
    physics.step(w, c, np.random.default_rng(0), P)
    return w


def test_two_equal_legs_are_the_one_power_dash() -> None:
    a = _dash(lambda c: c.dash(0, 80.0, 30.0))
    b = _dash(lambda c: c.dash_legs(0, (80.0, 30.0), (80.0, 30.0)))
    for name in ("pos", "vel", "body", "stamina", "dash_count"):
        assert np.array_equal(getattr(a, name)[0], getattr(b, name)[0]), name


def test_the_left_leg_alone_pushes_half_and_turns_the_body() -> None:
    w = _dash(lambda c: c.dash_legs(0, (100.0, 0.0), None))
    accel = 100.0 * float(T0.dash_power_rate)  # effort 1, direction rate 1
    omega = accel / (2.0 * float(T0.player_size))  # radians: the legs' speeds differ by accel
    assert math.isclose(w.body[0], math.degrees(omega), rel_tol=1e-12)
    # half the acceleration, along the body as it was when the dash was taken (0 deg)
    assert math.isclose(w.vel[0, 0], accel / 2.0 * float(T0.player_decay), rel_tol=1e-12)
    # one leg forward pays power/2, then the cycle's recovery comes back
    smax = float(SP.stamina_max)
    assert w.stamina[0] == min(smax, smax - 50.0 + float(T0.stamina_inc_max))
    assert int(w.dash_count[0]) == 1


def test_the_right_leg_alone_never_turns() -> None:
    """rcssserver tests the left leg twice before turning: a right leg alone only pushes."""
    w = _dash(lambda c: c.dash_legs(0, None, (100.0, 0.0)))
    assert w.body[0] == 0.0
    assert w.vel[0, 0] > 0.0


def test_legs_after_a_turn_are_ignored_but_go_with_a_kick() -> None:
    w = _dash(lambda c: (c.turn(0, 30.0), c.dash_legs(0, (100.0, 0.0), None)))
    assert int(w.dash_count[0]) == 0 and int(w.turn_count[0]) == 1
    w = _dash(lambda c: (c.kick(0, 50.0, 0.0), c.dash_legs(0, (100.0, 0.0), None)))
    assert int(w.dash_count[0]) == 1  # (the kick fails: the ball is far; the legs still dash)


def test_clamped_and_exhausted_legs_stay_finite() -> None:
    w = one_player_world(P, 0.0, 0.0)
    physics.move_ball(w, 30.0, 20.0)
    w.stamina[0] = 0.0
    c = Commands(order=list(range(22)))
    c.dash_legs(0, (1e9, 1e9), None)  # out of range, and only the extra stamina left
    physics.step(w, c, np.random.default_rng(0), P)
    assert np.isfinite(w.pos[0]).all() and np.isfinite(w.vel[0]).all()
    assert np.isfinite(w.body[0])
