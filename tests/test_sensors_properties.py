"""Properties of see that hold for any placement, and the probabilities of its random fields.

* an object is in the message iff it is in the view cone (and within the max observation
  length) or within visible_distance, checked with independent float geometry;
* quantised distances decode back within rcssserver's error bounds, directions within 0.5 deg;
* dist_chg/dir_chg, uniform numbers and (v<18) team names beyond the far lengths appear with
  rcssserver's linear probabilities; pointing and Gaussian noise have the right mean and spread.
"""

from __future__ import annotations

import math
import re

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from protocol.sensor_formats import LANDMARKS, MAX_DIST_IN_PITCH
from server.sensors.vision import Observers, SeeScene, see_messages

_OBJ = re.compile(r"\(\(([^()]*)\)((?: [^ ()]+)*)\)")
N = 22


def parse(msg: str) -> list[tuple[str, list[float | str]]]:
    out = []
    for m in _OBJ.finditer(msg):
        vals: list[float | str] = []
        for t in m.group(2).split():
            try:
                vals.append(float(t))
            except ValueError:
                vals.append(t)
        out.append((m.group(1), vals))
    return out


def scene(pos, body, neck, ball, active, vel=None, **kw) -> SeeScene:
    return SeeScene(time=7, pos=np.asarray(pos, float), vel=np.zeros((N, 2)) if vel is None else vel,
                    body=np.asarray(body, float), neck=np.asarray(neck, float),
                    active=np.asarray(active, bool), ball_pos=np.asarray(ball, float),
                    ball_vel=np.zeros(2), team_names=("Left", "Right"), **kw)


def norm_deg(a: float) -> float:
    while a > 180.0:
        a -= 360.0
    while a < -180.0:
        a += 360.0
    return a


coord = st.floats(-60.0, 60.0, allow_nan=False)
angle = st.floats(-180.0, 180.0, allow_nan=False)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    ox=coord, oy=coord, body=angle, neck=st.floats(-90.0, 90.0),
    width=st.sampled_from([60.0, 90.0, 120.0, 180.0, 45.0]),
    version=st.sampled_from([7.0, 15.0, 18.0, 19.0]),
    ball=st.tuples(coord, coord),
    others=st.lists(st.tuples(coord, coord), min_size=3, max_size=3),
)
def test_object_in_message_iff_in_cone_or_close(ox, oy, body, neck, width, version, ball, others):
    pos = np.zeros((N, 2))
    pos[0] = (ox, oy)
    active = np.zeros(N, bool)
    active[0] = True
    for slot, p in zip((1, 12, 13), others, strict=True):
        pos[slot] = p
        active[slot] = True
    # the ball may be close to the observer too
    sc = scene(pos, np.full(N, body), np.full(N, 0.0) + np.r_[neck, np.zeros(N - 1)], ball, active)
    obs = Observers.make([0], version, width)
    msg = see_messages(sc, obs, None, np.random.default_rng(0))[0]
    seen = parse(msg)
    names = [n for n, _ in seen]
    half = width / 2.0
    head = body + neck

    def expect(x: float, y: float) -> str:
        dx, dy = x - ox, y - oy
        d = math.sqrt(dx * dx + dy * dy)
        th = 0.0 if dx == 0 and dy == 0 else math.degrees(math.atan2(dy, dx))  # PVector::th()
        a = norm_deg(th - head)
        assume(abs(abs(a) - half) > 1e-6 and abs(d - 3.0) > 1e-6 and abs(d - MAX_DIST_IN_PITCH) > 1e-6)
        if abs(a) < half and d < MAX_DIST_IN_PITCH:
            return "cone"
        return "close" if d <= 3.0 else "none"

    want_close = 0
    for lm in LANDMARKS:
        e = expect(lm.x, lm.y)
        assert (lm.short_name[1:-1] in names) == (e == "cone"), (lm.short_name, e, msg)
        want_close += e == "close"
    e = expect(*ball)
    assert ("b" in names) == (e == "cone") and ("B" in names) == (e == "close"), (e, msg)
    want_players = 0
    want_pclose = 0
    for slot in (1, 12, 13):
        e = expect(*pos[slot])
        want_players += e == "cone"
        want_pclose += e == "close"
    assert sum(n.startswith("p") for n in names) == want_players, msg
    assert names.count("P") == want_pclose, msg
    assert names.count("F") + names.count("G") == want_close, msg


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    ox=st.floats(-50.0, 50.0), oy=st.floats(-32.0, 32.0), body=angle,
    version=st.sampled_from([7.0, 15.0, 18.0]),
    focus=st.floats(0.0, 40.0), focus_dir=st.floats(-60.0, 60.0),
    ball=st.tuples(coord, coord), mate=st.tuples(coord, coord),
)
def test_quantised_distances_decode_within_bounds(ox, oy, body, version, focus, focus_dir, ball, mate):
    """|d_seen - d| <= (d + f)/2 * (exp(q/2) - 1) + 0.05 (f: distance to the focus point, = d
    without focus) and the direction within 0.5 degrees (rounding from v7)."""
    pos = np.zeros((N, 2))
    pos[0] = (ox, oy)
    pos[1] = mate
    active = np.zeros(N, bool)
    active[[0, 1]] = True
    sc = scene(pos, np.full(N, body), np.zeros(N), ball, active)
    v18 = version >= 18
    obs = Observers.make([0], version, 180.0, focus_dist=focus if v18 else 0.0,
                         focus_dir=focus_dir if v18 else 0.0)
    msg = see_messages(sc, obs, None, np.random.default_rng(1))[0]
    fa = math.radians(body + (focus_dir if v18 else 0.0))
    fx = ox + (focus if v18 else 0.0) * math.cos(fa)
    fy = oy + (focus if v18 else 0.0) * math.sin(fa)
    where = {lm.short_name[1:-1]: (lm.x, lm.y, 0.01) for lm in LANDMARKS}
    where["b"] = (ball[0], ball[1], 0.1)
    where['p "Left" 2'] = (mate[0], mate[1], 0.1)
    where['p "Left"'] = where['p "Left" 2']
    checked = 0
    for name, vals in parse(msg):
        if name not in where:
            continue
        x, y, q = where[name]
        d = math.hypot(x - ox, y - oy)
        f = math.hypot(x - fx, y - fy)
        bound = (d + f) / 2.0 * (math.exp(q / 2.0) - 1.0) + 0.05 + 1e-9
        assert abs(vals[0] - d) <= bound, (name, vals, d, f, bound)
        true_dir = norm_deg(math.degrees(math.atan2(y - oy, x - ox)) - body)
        assert abs(norm_deg(vals[1] - true_dir)) <= 0.5 + 1e-6, (name, vals, true_dir)
        checked += 1
    assert checked > 0


def _binomial_ok(frac: float, p: float, n: int) -> bool:
    return abs(frac - p) <= 4.5 * math.sqrt(max(p * (1 - p), 1e-4) / n) + 1e-9


def test_flag_and_ball_velocity_probability() -> None:
    """Flags/ball between 20 and 40 m carry dist_chg dir_chg with probability 1 - (d - 20)/20."""
    n = 3000
    pos = np.zeros((N, 2))
    active = np.zeros(N, bool)
    active[0] = True
    sc = scene(pos, np.zeros(N), np.zeros(N), (27.0, 3.0), active)
    for version in (15.0, 18.0):
        msgs = see_messages(sc, Observers.make(np.zeros(n, int), version, 90.0), None,
                            np.random.default_rng(11))
        for target in ("f p r c", "b"):
            entries = [next(v for nm, v in parse(m) if nm == target) for m in msgs]
            d = entries[0][0]
            p_no_vel = (d - 20.0) / 20.0
            frac = sum(len(v) == 2 for v in entries) / n
            assert _binomial_ok(frac, p_no_vel, n), (version, target, d, frac, p_no_vel)
            # below 20 m always, above 40 m never
        near = [next(v for nm, v in parse(m) if nm == "f c") for m in msgs[:50]]
        assert all(len(v) == 4 for v in near)
        far = [next(v for nm, v in parse(m) if nm == "f r t") for m in msgs[:50]]
        assert all(len(v) == 2 for v in far)


def test_uniform_number_and_team_probability() -> None:
    n = 3000
    pos = np.zeros((N, 2))
    pos[1] = (30.0, 0.0)  # teammate at 30 m: no unum with p = (d - 20)/20
    pos[12] = (25.0, 25.0 * math.sqrt(3.0))  # opponent at 50 m, 60 deg: v<18 no team, p = (d - 40)/20
    active = np.zeros(N, bool)
    active[[0, 1, 12]] = True
    sc = scene(pos, np.zeros(N), np.zeros(N), (-30.0, 0.0), active)
    for version in (15.0, 18.0):
        obs = Observers.make(np.zeros(n, int), version, 180.0)
        msgs = see_messages(sc, obs, None, np.random.default_rng(12))
        mates = [next(nm for nm, v in parse(m) if nm.startswith("p") and v[1] == 0) for m in msgs]
        frac = sum(nm == 'p "Left"' for nm in mates) / n
        assert _binomial_ok(frac, (30.0 - 20.0) / 20.0, n), (version, frac)
        opp = [next((nm, v) for nm, v in parse(m) if nm.startswith("p") and v[1] == 60) for m in msgs]
        no_team = sum(nm == "p" for nm, _ in opp) / n
        no_unum = sum(nm == 'p "Right"' for nm, _ in opp) / n
        d = opp[0][1][0]
        if version < 18:
            assert _binomial_ok(no_team, (d - 40.0) / 20.0, n), (d, no_team)
            assert _binomial_ok(no_unum, 1.0 - (d - 40.0) / 20.0, n), (d, no_unum)
        else:  # v18: team_far_length is the pitch diagonal, the unum is beyond 40 m never seen
            assert no_team == 0.0 and no_unum == 1.0


def test_pointing_direction_noise() -> None:
    """A pointing player 10 m away: direction rcssserver's mean, sigma = 1.25 deg + tiny."""
    n = 4000
    pos = np.zeros((N, 2))
    pos[1] = (10.0, 0.0)
    active = np.zeros(N, bool)
    active[[0, 1]] = True
    body = np.zeros(N)
    body[1] = 90.0
    target = np.zeros((N, 2))
    target[1] = (10.0, 10.0)  # straight along its body: 0 relative to it, 90 for the observer
    pointing = np.zeros(N, bool)
    pointing[1] = True
    sc = scene(pos, body, np.zeros(N), (-5.0, 0.0), active, pointing=pointing, point_target=target)
    msgs = see_messages(sc, Observers.make(np.zeros(n, int), 15.0, 90.0), None, np.random.default_rng(13))
    dirs = np.array([next(v for nm, v in parse(m) if nm.startswith('p "Left"'))[-1] for m in msgs])
    sigma = ((10.0 / MAX_DIST_IN_PITCH) ** 4 * (math.pi - math.radians(1.25)) + math.radians(1.25))
    assert abs(dirs.mean() - 90.0) < 0.1
    # rounding to integers adds 1/12 deg^2 of variance
    assert abs(dirs.std() - math.sqrt(math.degrees(sigma) ** 2 + 1 / 12)) < 0.1


def test_gaussian_see_distance_noise() -> None:
    """v19 gaussian_see: distances ~ N(d, d * dist_noise_rate + f * focus_dist_noise_rate)."""
    n = 4000
    pos = np.zeros((N, 2))
    pos[1] = (20.0, 0.0)
    active = np.zeros(N, bool)
    active[[0, 1]] = True
    sc = scene(pos, np.zeros(N), np.zeros(N), (-5.0, 0.0), active)
    msgs = see_messages(sc, Observers.make(np.zeros(n, int), 19.0, 90.0, gaussian=True), None,
                        np.random.default_rng(14))
    d = np.array([next(v for nm, v in parse(m) if nm.startswith('p "Left"'))[0] for m in msgs])
    std = 20.0 * 0.0125 + 20.0 * 0.0125
    assert abs(d.mean() - 20.0) < 5 * std / math.sqrt(n)
    assert abs(d.std() - std) < 0.05 * std
    lm = np.array([next(v for nm, v in parse(m) if nm == "f p r c")[0] for m in msgs])
    lstd = 36.0 * 0.00125 * 2
    assert abs(lm.std() - lstd) < 0.1 * lstd


def test_seeded_see_is_reproducible() -> None:
    pos = np.random.default_rng(0).uniform(-40, 40, (N, 2))
    sc = scene(pos, np.zeros(N), np.zeros(N), (0.0, 0.0), np.ones(N, bool))
    obs = Observers.make(np.arange(N), 15.0, 180.0)
    a = see_messages(sc, obs, None, np.random.default_rng(5))
    b = see_messages(sc, obs, None, np.random.default_rng(5))
    c = see_messages(sc, obs, None, np.random.default_rng(6))
    assert a == b and a != c


def test_compiled_g_formatting_equals_printf() -> None:
    """see text is written by a compiled %g; it must equal C's printf("%g") (Python's '%g')
    for every kind of number see carries: quantised distances, changes, directions."""
    from server.sensors.see_numtext import write_g

    rng = np.random.default_rng(21)
    values = [0.0, -0.0, 1.0, 0.1, 0.06, 100000.0, 999999.4, 1234567.0, 1e-5, -0.0004, 52.5, 3.0]
    values += [k * 0.1 for k in range(0, 3000)]  # distances
    values += [rng.integers(1, 1300) * 0.1 * (rng.integers(-100, 100) * 0.02) for _ in range(3000)]
    values += [rng.integers(-2000, 2000) * 0.1 for _ in range(2000)]  # dir_chg
    values += [rng.integers(-500, 500) * 0.01 for _ in range(2000)]  # gaussian dist_chg
    values += list(rng.normal(0, 50, 2000))  # arbitrary doubles
    buf = np.zeros(64, dtype=np.uint8)
    for v in values:
        n = write_g(float(v), buf, 0)
        assert buf[:n].tobytes().decode() == f"{float(v):g}", v
