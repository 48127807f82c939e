"""The numeric core of rcssserver's player vision, compiled with numba.

One call computes, for every (observer, object) pair, what ``visualsenderplayer.cpp`` computes
object by object: the cone test, the (focus-aware) quantised distance, the rounded direction,
dist_chg/dir_chg, the random "too far" decisions, seen body/head/pointing directions, and the
line rule. Each formula is the C++ one operation by operation in float64 with libm's functions
(numba calls the same log/exp/atan2 as the C++ server, and contracts nothing into FMAs), so
quantised distances and rounded directions are bit-identical to rcssserver's: librcsc
de-quantises them with tables built from these very formulas.

The kernel writes each see directly as a list of *items* in message order: a template id
(which object, in which form) and its numbers, so that the caller only joins precomputed
template strings and formats the numbers in one ``%`` operation.

Random draws are made by the caller from its seeded numpy Generator and passed in, so a run is
reproducible and independent of numba.
"""

from __future__ import annotations

import math

import numpy as np

from server.physics.compiled import njit
from server.sensors.see_numtext import D_MARK, G_MARK, write_g, write_int, write_uint

# numba caches a compiled kernel per source file, with see_numtext's writers compiled into it:
# a change there (write_g printing inf, no longer looping for ever) must touch this file too.

EPS = 1.0e-10
TWO_PI = 2.0 * math.pi
RAD2DEG = 180.0 / math.pi
DEG2RAD = math.pi / 180.0
HALF_PITCH_LENGTH = 52.5
HALF_PITCH_WIDTH = 34.0

# output variants of one object in one see (shared with server.sensors.vision)
NONE, VIS, VIS_VEL, CLOSE, LOW_VIS, LOW_CLOSE, TFAR, LOW_TFAR, UFAR, LOW_UFAR = range(10)
N_CODES = 10
# indexes into the feature-version array ``feat`` (see server.sensors.vision.FEATURE_VERSIONS)
F_OBJECTS, F_BODY, F_HEAD, F_ROUND, F_POINT, F_KICK, F_V18 = range(7)
N_LM = 55
# template id space: landmarks and ball obj * 6 + code, then lines, then players
LINE_BASE = (N_LM + 1) * 6
PLAYER_BASE = LINE_BASE + 8
N_MARKS = 3  # none, " t", " k"
N_TEMPLATES = PLAYER_BASE + 22 * N_CODES * 2 * N_MARKS
MAX_ITEMS = N_LM + 1 + 22 + 4
MAX_VALUES = MAX_ITEMS * 7
# far lengths [far, too_far]: v<18 (Player members) and v>=18 (player type defaults)
VEL_FAR = 20.0
VEL_TOO_FAR = 40.0
TEAM_FAR_V17 = 40.0
TEAM_TOO_FAR_V17 = 60.0


@njit(cache=True)
def decide(prob: float) -> bool:
    """rcssserver's ``decide``: certain at or beyond 0 and 1, else one Bernoulli draw."""
    if prob >= 1.0:
        return True
    if prob <= 0.0:
        return False
    return np.random.random() < prob


@njit(cache=True)
def player_template_id(j: int, code: int, pointing: bool, mark: int) -> int:
    """Template id of seen player ``j`` in form ``code`` with pointing and marker flags."""
    return PLAYER_BASE + ((j * N_CODES + code) * 2 + (1 if pointing else 0)) * N_MARKS + mark


@njit(cache=True)
def deg_to_rad(d: float) -> float:
    """The world's degrees as the radians rcssserver would hold.

    The world keeps angles in degrees, often computed as ``radians * RAD2DEG`` (a trainer's
    ``move ... 90`` becomes 90.00000000000001); converting back directly would differ from
    rcssserver's ``Deg2Rad(90)`` by an ulp and turn truncated directions (sense_body, hear) one
    degree off. Degrees within 1e-10 of a 10-decimal value are taken as that value first; for
    any other angle this moves it by less than 1e-10 degree.
    """
    s = np.rint(d * 1e10) / 1e10
    if abs(s - d) <= 1e-10:
        d = s
    return d * DEG2RAD


@njit(cache=True)
def normalize_angle(a: float) -> float:
    """rcssserver's ``normalize_angle``: fmod only beyond 2*pi, then one +/-2*pi fold."""
    if abs(a) > TWO_PI:
        a = np.fmod(a, TWO_PI)
    if a < -math.pi:
        a += TWO_PI
    if a > math.pi:
        a -= TWO_PI
    return a


@njit(cache=True)
def quantize(v: float, q: float) -> float:
    """``Quantize(v, q) = rint(v / q) * q`` (identity when q < EPS)."""
    if q < EPS:
        return v
    return np.rint(v / q) * q


@njit(cache=True)
def heading(x: float, y: float) -> float:
    """``PVector::th()``: atan2 with (0, 0) -> 0."""
    if x == 0.0 and y == 0.0:
        return 0.0
    return math.atan2(y, x)


@njit(cache=True)
def rad_to_deg(rad: float, rounded: bool) -> float:
    """``Rad2IDegRound`` (rint, v>=7) or ``Rad2IDeg`` (truncation), as an integral float."""
    d = rad * RAD2DEG
    if rounded:
        return np.rint(d)
    return float(math.trunc(d)) if d == d else d


@njit(cache=True)
def log_quantized(dist: float, qstep: float) -> float:
    """``exp(Quantize(log(dist + EPS), qstep))``."""
    return math.exp(quantize(math.log(dist + EPS), qstep))


@njit(cache=True)
def observed_dist(actual: float, focus: float, qstep: float) -> float:
    """QuantizeObservation::calcDistImpl (with no focus point this is the classic
    ``Quantize(exp(Quantize(log(d + EPS), qstep)), 0.1)``)."""
    quant = log_quantized(actual, qstep)
    quant_focus = quant if focus == actual else log_quantized(focus, qstep)
    observed = max(0.0, actual - ((focus - quant_focus) + (actual - quant)) / 2.0)
    return quantize(observed, 0.1)


@njit(cache=True)
def far_probability(d: float, far: float, too_far: float) -> float:
    """``(d - far) / (too_far - far)``; equal lengths give rcssserver's +/-inf step."""
    span = too_far - far
    if span == 0.0:
        return 1.0 if d > far else 0.0
    return (d - far) / span


@njit(cache=True)
def see_items(
    obs, version, half, high, gaussian, fdist, fdir_deg,
    pos, vel, body_deg, neck_deg, active, ball_pos, ball_vel,
    pointing, point_target, tackling, kicked, order,
    lm_xy, lm_version, qstep, qstep_l, rate, frate, max_obs, visible_distance, seed, feat,
    tids, vals, n_items, n_vals,
):
    """Write every observer's see as template ids ``tids[r, :n_items[r]]`` and numbers
    ``vals[r, :n_vals[r]]`` (message order: landmarks, ball, players in ``order``, lines).

    ``feat`` holds the first protocol version of each see feature (server.sensors.vision builds it from
    protocol.sensor_formats.SEE_FEATURES, indexed by the F_* constants).

    Random draws (rcssserver's ``decide``, Gaussian distances, pointing noise) come from
    numba's generator seeded with ``seed`` (drawn by the caller from its numpy Generator), and
    only where rcssserver draws: a decision with probability in (0, 1). ``max_obs`` is the
    player types' max observation length, in rcssserver 19 also their team_too_far_length
    (the pitch diagonal).
    """
    np.random.seed(seed)
    k = obs.shape[0]
    n_pl = pos.shape[0]
    n_obj = N_LM + 1 + n_pl
    body = np.empty(n_pl)
    neck = np.empty(n_pl)
    for j in range(n_pl):
        body[j] = deg_to_rad(body_deg[j])
        neck[j] = deg_to_rad(neck_deg[j])
    # relative direction each pointing player points at (Arm::getRelDir), once per target
    rel_point = np.zeros(n_pl)
    for j in range(n_pl):
        if pointing[j]:
            rdx = point_target[j, 0] - pos[j, 0]
            rdy = point_target[j, 1] - pos[j, 1]
            orient = body[j] + neck[j]
            c = math.cos(-orient)
            s = math.sin(-orient)
            rel_point[j] = heading(rdx * c - rdy * s, rdx * s + rdy * c)
    ox = np.empty(n_obj)
    oy = np.empty(n_obj)
    ovx = np.zeros(n_obj)
    ovy = np.zeros(n_obj)
    for j in range(N_LM):
        ox[j] = lm_xy[j, 0]
        oy[j] = lm_xy[j, 1]
    ox[N_LM] = ball_pos[0]
    oy[N_LM] = ball_pos[1]
    ovx[N_LM] = ball_vel[0]
    ovy[N_LM] = ball_vel[1]
    for j in range(n_pl):
        ox[N_LM + 1 + j] = pos[j, 0]
        oy[N_LM + 1 + j] = pos[j, 1]
        ovx[N_LM + 1 + j] = vel[j, 0]
        ovy[N_LM + 1 + j] = vel[j, 1]
    pcode = np.zeros(n_pl, dtype=np.int64)
    pnoisy = np.zeros(n_pl)
    pdir = np.zeros(n_pl)
    pdc = np.zeros(n_pl)
    pac = np.zeros(n_pl)
    for r in range(k):
        o = obs[r]
        sx = pos[o, 0]
        sy = pos[o, 1]
        sb = body[o]
        sn = neck[o]
        ver = version[r]
        rounded = ver >= feat[F_ROUND]
        v18 = ver >= feat[F_V18]
        hq = high[r]
        gs = gaussian[r]
        pat = ver >= feat[F_POINT]
        team_far = max_obs if v18 else TEAM_FAR_V17
        team_too_far = max_obs if v18 else TEAM_TOO_FAR_V17
        fx = sx
        fy = sy
        if v18 and fdist[r] != 0.0:
            fa = normalize_angle(sb + sn + deg_to_rad(fdir_deg[r]))
            fx = sx + fdist[r] * math.cos(fa)
            fy = sy + fdist[r] * math.sin(fa)
        ni = 0
        nv = 0
        for j in range(n_obj):
            t = j - N_LM - 1
            if j < N_LM:
                if lm_version[j] > ver:
                    continue
            elif ver < feat[F_OBJECTS]:
                continue
            elif t >= 0 and (not active[t] or t == o):
                continue
            dx = ox[j] - sx
            dy = oy[j] - sy
            actual = math.sqrt(dx * dx + dy * dy)
            ang = normalize_angle(normalize_angle(heading(dx, dy) - sb) - sn)
            in_cone = abs(ang) < half[r] and actual < max_obs
            close = actual <= visible_distance
            if not in_cone and not close:
                continue
            ddir = rad_to_deg(ang, rounded)
            qs = qstep_l if j < N_LM else qstep
            if v18:
                fdx = ox[j] - fx
                fdy = oy[j] - fy
                focus = math.sqrt(fdx * fdx + fdy * fdy)
            else:
                focus = actual
            if gs:
                rt = rate[1] if j < N_LM else rate[0]
                frt = frate[1] if j < N_LM else frate[0]
                std = actual * rt + focus * frt
                nd = max(0.0, actual + std * np.random.standard_normal())
            else:
                nd = observed_dist(actual, focus, qs)
            # dist_chg / dir_chg (QuantizeObservation / GaussianObservation::calcVel)
            dc = 0.0
            ac = 0.0
            if actual != 0.0:
                vx = ovx[j] - vel[o, 0]
                vy = ovy[j] - vel[o, 1]
                ex = dx / actual
                ey = dy / actual
                dc = vx * ex + vy * ey
                ac = vy * ex - vx * ey
                ac = ac / actual
                ac = ac * RAD2DEG
                ac = 0.0 if ac == 0.0 else quantize(ac, 0.1)
                if gs:
                    dc = quantize(dc * (nd / actual), 0.01)
                else:
                    dc = nd * quantize(dc / actual, 0.02)
            if t < 0:  # landmark or ball: written in place
                if in_cone:
                    if hq:
                        c = VIS if decide(far_probability(nd, VEL_FAR, VEL_TOO_FAR)) else VIS_VEL
                    else:
                        c = LOW_VIS
                else:
                    c = CLOSE if hq else LOW_CLOSE
                tids[r, ni] = j * 6 + c
                ni += 1
                if c == LOW_VIS or c == LOW_CLOSE:
                    vals[r, nv] = ddir
                    nv += 1
                else:
                    vals[r, nv] = nd
                    vals[r, nv + 1] = ddir
                    nv += 2
                    if c == VIS_VEL:
                        vals[r, nv] = dc
                        vals[r, nv + 1] = ac
                        nv += 2
            else:  # players: kept until the end, written in the send order
                if in_cone:
                    if decide(far_probability(nd, team_far, team_too_far)):
                        c = TFAR
                    elif decide(far_probability(nd, VEL_FAR, VEL_TOO_FAR)):
                        c = UFAR
                    else:
                        c = VIS_VEL
                    if not hq:
                        c = LOW_TFAR if c == TFAR else (LOW_UFAR if c == UFAR else LOW_VIS)
                else:
                    c = CLOSE if hq else LOW_CLOSE
                pcode[t] = c
                pnoisy[t] = nd
                pdir[t] = ddir
                pdc[t] = dc
                pac[t] = ac
        for oi in range(n_pl):
            t = order[oi]
            c = pcode[t]
            if c == NONE:
                continue
            pcode[t] = NONE
            rich = pat and (c == VIS_VEL or c == UFAR)
            pt = rich and pointing[t]
            mark = 0
            if rich:
                if tackling[t]:
                    mark = 1
                elif ver >= feat[F_KICK] and kicked[t]:
                    mark = 2
            tids[r, ni] = player_template_id(t, c, pt, mark)
            ni += 1
            if c == LOW_VIS or c == LOW_UFAR or c == LOW_TFAR or c == LOW_CLOSE:
                vals[r, nv] = pdir[t]
                nv += 1
                continue
            vals[r, nv] = pnoisy[t]
            vals[r, nv + 1] = pdir[t]
            nv += 2
            if c == VIS_VEL:
                vals[r, nv] = pdc[t]
                vals[r, nv + 1] = pac[t]
                nv += 2
                if ver >= feat[F_BODY]:
                    vals[r, nv] = rad_to_deg(normalize_angle(body[t] - sb - sn), rounded)
                    nv += 1
                if ver >= feat[F_HEAD]:
                    vals[r, nv] = rad_to_deg(normalize_angle(neck[t] + body[t] - sb - sn), rounded)
                    nv += 1
            if pt:
                dx = pos[t, 0] - sx
                dy = pos[t, 1] - sy
                d = math.sqrt(dx * dx + dy * dy)
                mean = rel_point[t] + neck[t] + body[t] - sb - sn
                sigma = d / max_obs
                sigma = sigma**4
                min_noise = (2.5 * DEG2RAD) * 0.5
                sigma *= math.pi - min_noise
                sigma += min_noise
                vals[r, nv] = rad_to_deg(normalize_angle(mean + sigma * np.random.standard_normal()), rounded)
                nv += 1
        ni, nv = _lines(pos[o, 0], pos[o, 1], sb, sn, qstep_l, ver, hq, feat, tids, vals, r, ni, nv)
        n_items[r] = ni
        n_vals[r] = nv


@njit(cache=True)
def _lines(x, y, sbody, sneck, qstep_l, ver, hq, feat, tids, vals, r, ni, nv):
    """rcssserver's sendLines/sendLine: lines l, r, t, b.

    A line is seen when its outward normal is within 90 degrees of the line of sight and the
    line of sight crosses it on the segment; inside the pitch only the first such line (in
    l, r, t, b order) is sent, outside at most two.
    """
    if ver < feat[F_OBJECTS]:
        return ni, nv
    rounded = ver >= feat[F_ROUND]
    inside = abs(x) < HALF_PITCH_LENGTH and abs(y) < HALF_PITCH_WIDTH
    max_count = 1 if inside else 2
    count = 0
    for li in range(4):
        if count >= max_count:
            break
        if li == 0:
            normal = 0.0 if x < -HALF_PITCH_LENGTH else math.pi
            p2l = -HALF_PITCH_LENGTH - x
        elif li == 1:
            normal = math.pi if x > HALF_PITCH_LENGTH else 0.0
            p2l = HALF_PITCH_LENGTH - x
        elif li == 2:
            normal = math.pi * 0.5 if y < -HALF_PITCH_WIDTH else -math.pi * 0.5
            p2l = -HALF_PITCH_WIDTH - y
        else:
            normal = -math.pi * 0.5 if y > HALF_PITCH_WIDTH else math.pi * 0.5
            p2l = HALF_PITCH_WIDTH - y
        s2l = normalize_angle(normal - sbody - sneck)
        if abs(s2l) >= math.pi * 0.5:
            continue
        inter = p2l * math.tan(s2l)
        if li < 2:
            inter = y - inter
            if inter < -HALF_PITCH_WIDTH or inter > HALF_PITCH_WIDTH:
                continue
        else:
            inter += x
            if inter < -HALF_PITCH_LENGTH or inter > HALF_PITCH_LENGTH:
                continue
        count += 1
        if s2l > 0:
            ldir = rad_to_deg(s2l - math.pi * 0.5, rounded)
        else:
            ldir = rad_to_deg(s2l + math.pi * 0.5, rounded)
        tids[r, ni] = LINE_BASE + li * 2 + (1 if hq else 0)
        ni += 1
        if hq:
            d = abs(p2l / math.cos(s2l))
            vals[r, nv] = quantize(log_quantized(d, qstep_l), 0.1)
            nv += 1
        vals[r, nv] = ldir
        nv += 1
    return ni, nv


@njit(cache=True)
def render(time, cfg, pool, offsets, tids, vals, n_items, n_vals, skip, out, out_len):
    """Write ``(see TIME ...)`` of every observer r (unless ``skip[r]``) into ``out[r]``.

    ``offsets[cfg[r], tid]`` .. ``offsets[cfg[r], tid + 1]`` is the template of ``tid`` in the
    byte ``pool``; a template byte 1 takes the next value as %g, 2 as %d.
    """
    head = np.array([40, 115, 101, 101, 32], dtype=np.uint8)  # "(see "
    for r in range(tids.shape[0]):
        if skip[r]:
            continue
        buf = out[r]
        p = 0
        for i in range(5):
            buf[p] = head[i]
            p += 1
        p = write_uint(time, buf, p)
        vi = 0
        c = cfg[r]
        for it in range(n_items[r]):
            t = tids[r, it]
            for b in range(offsets[c, t], offsets[c, t + 1]):
                ch = pool[b]
                if ch == G_MARK:
                    p = write_g(vals[r, vi], buf, p)
                    vi += 1
                elif ch == D_MARK:
                    p = write_int(vals[r, vi], buf, p)
                    vi += 1
                else:
                    buf[p] = ch
                    p += 1
        buf[p] = 41  # ")"
        out_len[r] = p + 1


@njit(cache=True)
def see_text(
    obs, version, half, high, gaussian, fdist, fdir_deg,
    pos, vel, body_deg, neck_deg, active, ball_pos, ball_vel,
    pointing, point_target, tackling, kicked, order,
    lm_xy, lm_version, qstep, qstep_l, rate, frate, max_obs, visible_distance, seed, feat,
    tids, vals, n_items, n_vals, time, cfg, pool, offsets, out, out_len,
):
    """see_items then render in one call (one dispatch from Python per batch of sees)."""
    see_items(obs, version, half, high, gaussian, fdist, fdir_deg, pos, vel, body_deg, neck_deg,
              active, ball_pos, ball_vel, pointing, point_target, tackling, kicked, order, lm_xy,
              lm_version, qstep, qstep_l, rate, frate, max_obs, visible_distance, seed, feat,
              tids, vals, n_items, n_vals)
    render(time, cfg, pool, offsets, tids, vals, n_items, n_vals, gaussian, out, out_len)


@njit(cache=True)
def see_text_world(
    obs, version, half, view_quality, gaussian, focus_dist, focus_dir,
    pos, vel, body_deg, neck_deg, active, ball_pos, ball_vel,
    arm_timer, point_duration, point_target, tackle_cycles, kick_cycles, order,
    lm_xy, lm_version, qstep, qstep_l, rate, frate, max_obs, visible_distance, seed, feat,
    tids, vals, n_items, n_vals, time, cfg, pool, offsets, out, out_len,
):
    """:func:`see_text` on the world's own per-slot arrays: the observers' view quality and
    focus, and every player's pointing, tackling and kicked flags, are read here rather than
    gathered and compared by numpy in the caller (a dozen small array operations a call, which
    in the server's cycle cost more than the rendering)."""
    k = obs.shape[0]
    n_pl = pos.shape[0]
    high = np.empty(k, dtype=np.bool_)
    fdist = np.empty(k)
    fdir = np.empty(k)
    for r in range(k):
        o = obs[r]
        high[r] = view_quality[o] != 0
        fdist[r] = focus_dist[o]
        fdir[r] = focus_dir[o]
    pointing = np.empty(n_pl, dtype=np.bool_)
    tackling = np.empty(n_pl, dtype=np.bool_)
    kicked = np.empty(n_pl, dtype=np.bool_)
    for j in range(n_pl):
        pointing[j] = arm_timer[j] < point_duration
        tackling[j] = tackle_cycles[j] > 0
        kicked[j] = kick_cycles[j] >= 0  # rcssserver's Player::kicked()
    see_items(obs, version, half, high, gaussian, fdist, fdir, pos, vel, body_deg, neck_deg,
              active, ball_pos, ball_vel, pointing, point_target, tackling, kicked, order, lm_xy,
              lm_version, qstep, qstep_l, rate, frate, max_obs, visible_distance, seed, feat,
              tids, vals, n_items, n_vals)
    render(time, cfg, pool, offsets, tids, vals, n_items, n_vals, gaussian, out, out_len)
