"""The compiled (numba) passes of the step against plain vectorised statements of the same rules.

The step's hot parts run as compiled loops over the 22 slots, with the random draws made between
the passes by ``rng.random`` (the doubles ``rng.uniform`` scales).  These tests pin that down bit
for bit, with noise on: the draw identity itself, the players' ``_inc`` (acceleration clamp,
noise, wind, ``pos += vel``, decay) and ``Stadium::collisions`` on a packed crowd (same-spot pairs
included), each against a numpy version written the straightforward way.
"""

from __future__ import annotations

import numpy as np
from physics_refdata import noisy_params

from server.physics import step as physics
from server.physics.collisions import collisions, inc_players
from server.physics.world import NUM_SLOTS, WIND_WEIGHT, enable_player, new_world

P = noisy_params()
SP = P.sp
EPS = 1.0e-10


def _world(positions: np.ndarray):
    w = new_world(SP, P.types)
    for s in range(NUM_SLOTS):
        enable_player(w, s, SP, P.types, ptype=s % len(P.types), goalie=s % 11 == 0)
    w.pos[:] = positions
    w.play_mode = "play_on"
    return w


def test_uniform_is_low_plus_range_times_random() -> None:
    """The identity the compiled passes rely on to keep the random stream as it was."""
    lo = np.array([0.0, -0.5, -3.0])
    hi = np.array([0.2, 0.5, 3.0])
    a = np.random.default_rng(7).uniform(lo, hi)
    b = lo + (hi - lo) * np.random.default_rng(7).random(3)
    assert a.tobytes() == b.tobytes()
    a = np.random.default_rng(8).uniform(-np.pi, np.pi, 5)
    b = -np.pi + (np.pi - -np.pi) * np.random.default_rng(8).random(5)
    assert a.tobytes() == b.tobytes()


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1])


def test_players_inc_is_the_vectorised_rule_bit_for_bit() -> None:
    g = np.random.default_rng(3)
    w = _world(g.uniform(-30.0, 30.0, (NUM_SLOTS, 2)))
    w.vel[:] = g.uniform(-1.0, 1.0, (NUM_SLOTS, 2))
    w.accel[:] = g.uniform(-1.5, 1.5, (NUM_SLOTS, 2))
    w.vel[3] = 0.0  # no noise draw for a player at rest
    w.accel[3] = 0.0
    w.wind_vector = np.array([3.0, -1.0])
    w.wind_rand = 0.2
    pos, vel, accel = w.pos.copy(), w.vel.copy(), w.accel.copy()
    inc_players(w, P, np.random.default_rng(11))

    rng = np.random.default_rng(11)
    types = w.ptype
    r = _norm(accel)
    max_a = float(SP.player_accel_max)
    accel = np.where((r > max_a)[:, None], accel * (max_a / np.maximum(r, EPS))[:, None], accel)
    moving = (accel[:, 0] != 0.0) | (accel[:, 1] != 0.0)
    v = vel + accel
    max_s = P.t_player_speed_max[types]
    r = _norm(v)
    v = np.where((r > max_s)[:, None], v * (max_s / np.maximum(r, EPS))[:, None], v)
    vel = np.where(moving[:, None], v, vel)
    maxrnd = float(SP.player_rand) * _norm(vel)
    m = maxrnd >= 1.0e-10
    rad = np.zeros(NUM_SLOTS)
    rad[m] = rng.uniform(0.0, maxrnd[m])
    ang = rng.uniform(-np.pi, np.pi, NUM_SLOTS)
    vel = vel + np.where(m[:, None], np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1), 0.0)
    jitter = rng.uniform(-0.2, 0.2, (NUM_SLOTS, 2))
    vel = vel + _norm(vel)[:, None] * (w.wind_vector + jitter) / (float(SP.player_weight) * WIND_WEIGHT)
    assert w.pos.tobytes() == (pos + vel).tobytes()
    assert w.vel.tobytes() == (vel * P.t_player_decay[types][:, None]).tobytes()
    assert not w.accel.any()


def _pair_positions(a, b, sa, sb, rng):
    """Stadium::calcCollisionPos for rows of pairs, the vectorised way."""
    mid = (a + b) / 2.0
    m2a, m2b = a - mid, b - mid
    length = (sa + sb) / 2.0 + EPS
    same = ((a[:, 0] == b[:, 0]) & (a[:, 1] == b[:, 1])) | ((_norm(m2a) < EPS) & (_norm(m2b) < EPS))
    m2a = m2a * (length / np.maximum(_norm(m2a), EPS))[:, None]
    m2b = m2b * (length / np.maximum(_norm(m2b), EPS))[:, None]
    if same.any():
        aa = rng.uniform(-np.pi, np.pi, int(same.sum()))
        ba = aa + np.pi
        ba = np.where(ba > np.pi, ba - 2.0 * np.pi, ba)
        m2a[same] = np.stack([length[same] * np.cos(aa), length[same] * np.sin(aa)], 1)
        m2b[same] = np.stack([length[same] * np.cos(ba), length[same] * np.sin(ba)], 1)
    ap, bp = mid + m2a, mid + m2b
    for _ in range(10):
        d = ap - bp
        short = (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) < (sa + sb) ** 2
        if not short.any():
            break
        for m2 in (m2a, m2b):
            n = _norm(m2[short])
            m2[short] = m2[short] * ((n * 1.0001) / np.maximum(n, EPS))[:, None]
        ap[short], bp[short] = mid[short] + m2a[short], mid[short] + m2b[short]
    return ap, bp


def _collisions_reference(pos, ball, size, bsize, rng):
    """Stadium::collisions in play_on (all players enabled), the vectorised way."""
    iu, ju = np.triu_indices(NUM_SLOTS, k=1)
    pos, ball = pos.copy(), ball.copy()
    for _ in range(10):
        d = ball[None, :] - pos
        hits = np.flatnonzero(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] < (bsize + size) ** 2)
        dp = pos[iu] - pos[ju]
        pairs = np.flatnonzero(dp[:, 0] * dp[:, 0] + dp[:, 1] * dp[:, 1] < (size[iu] + size[ju]) ** 2)
        if not hits.size and not pairs.size:
            break
        acc, cnt = np.zeros((NUM_SLOTS, 2)), np.zeros(NUM_SLOTS)
        if hits.size:
            nb, npos = _pair_positions(np.repeat(ball[None, :], hits.size, 0), pos[hits],
                                       np.full(hits.size, bsize), size[hits], rng)
            new_ball = np.zeros(2)
            for row in nb:
                new_ball = new_ball + row
            acc[hits] += npos
            cnt[hits] += 1
        if pairs.size:
            pi, pj = iu[pairs], ju[pairs]
            ni, nj = _pair_positions(pos[pi], pos[pj], size[pi], size[pj], rng)
            for k in range(pairs.size):
                acc[pi[k]] += ni[k]
                cnt[pi[k]] += 1
                acc[pj[k]] += nj[k]
                cnt[pj[k]] += 1
        moved = cnt > 0
        pos[moved] = acc[moved] / cnt[moved][:, None]
        if hits.size:
            ball = new_ball / hits.size
    return pos, ball


def test_collisions_of_a_packed_crowd_are_the_vectorised_rule_bit_for_bit() -> None:
    g = np.random.default_rng(4)
    start = g.uniform(-1.5, 1.5, (NUM_SLOTS, 2))
    start[5] = start[6]  # two players on the same spot: a random direction each
    start[9] = start[10] = start[11]
    ball = start[2].copy()  # and the ball on a player
    w = _world(start)
    w.ball_pos = ball.copy()
    w.vel[:] = 1.0
    collisions(w, P, np.random.default_rng(9))
    size = P.t_player_size[w.ptype]
    pos, b = _collisions_reference(start, ball, size, float(SP.ball_size), np.random.default_rng(9))
    assert w.pos.tobytes() == pos.tobytes()
    assert w.ball_pos.tobytes() == b.tobytes()
    assert w.collide_ball[2] and w.collide_player[[5, 6, 9, 10, 11]].all()
    assert (w.vel[w.collide_player | w.collide_ball] == -0.1).all()
    assert w.ball_vel.tobytes() == (np.zeros(2) * -0.1).tobytes()


def test_init_weather_warms_up_without_touching_the_callers_generator() -> None:
    w = new_world(SP, P.types)
    rng = np.random.default_rng(21)
    fresh = np.random.default_rng(21)
    physics.init_weather(w, SP, rng)
    assert rng.random() == fresh.random()
