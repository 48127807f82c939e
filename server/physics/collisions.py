"""Movement and collisions: ``MPObject::_inc`` (acceleration, noise, wind, goal posts, decay)
for players and ball, and ball and players pushed apart (``Stadium::collisions``).

The players' ``_inc`` runs as compiled passes over all 22 slots (per-call numpy overhead on
22-element arrays dominated it); their random draws are made between the passes with
``rng.random`` (the doubles ``rng.uniform`` would scale), so the stream and the numbers are
what the earlier vectorised code gave.  The exact goal-post code runs in Python, only for an
object that may reach a post this step.

Overlapping objects are moved apart symmetrically about their midpoint to just beyond touching
distance; an object involved in several overlaps goes to the mean of the positions asked for, and
the check repeats (at most 10 rounds) until nothing overlaps.  Every object that collided gets its
velocity multiplied by -0.1 once at the end.  Outside play_on the ball does not move: a player
touching it is pushed off it.  Objects exactly on top of each other are separated in a random
direction.

Each round is computed for all pairs at once (positions change only at the end of a round in
rcssserver too, so this is the same arithmetic); accumulation follows rcssserver's order: ball
contacts first, then player pairs (i, j) in slot order.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from server.physics.compiled import njit
from server.physics.params_view import PhysicsParams, slowness_on_top, team_noise
from server.physics.world import (
    BALL_COLLIDE,
    BALL_TO_PLAYER,
    GOAL_POST_RADIUS,
    NUM_SLOTS,
    PITCH_LENGTH,
    PLAYER_COLLIDE,
    POST_COLLIDE,
    WIND_WEIGHT,
    World,
)

EPS = 1.0e-10


def collisions(world: World, params: PhysicsParams, rng: np.random.Generator,
               referee: Any = None) -> None:
    """``Stadium::collisions`` over the ball and all enabled players.

    Each round: a compiled pass finds the contacts (and how many pairs lie exactly on top of
    each other, which need a random direction), the ball contacts are reported, the draws are
    made (ball contacts first, then player pairs), and a second compiled pass moves everything.
    """
    bsize = float(params.sp.ball_size)
    t_size = params.t_player_size
    play_on = world.play_mode == "play_on"
    # the reused arrays serve the usual no-contact test; once something touches, the referee
    # is called mid-pass (and may resolve collisions itself), so this call gets its own
    hits, pi, pj = params.scratch_hits, params.scratch_pi, params.scratch_pj
    ball_collided = False
    for rnd in range(10):
        bx, by = float(world.ball_pos[0]), float(world.ball_pos[1])
        nb, npairs, same_b, same_p = _find_contacts(
            world.active, world.ptype, world.pos, bx, by, world.ball_catcher, t_size, bsize,
            play_on, hits, pi, pj)
        if nb == 0 and npairs == 0:
            if rnd == 0:
                return  # nothing touches: the usual case
            break
        if rnd == 0:
            hits, pi, pj = hits.copy(), pi.copy(), pj.copy()
            acc, cnt = np.zeros((NUM_SLOTS, 2)), np.zeros(NUM_SLOTS)
            collided = np.zeros(NUM_SLOTS, dtype=bool)
            new_ball = np.zeros(2)
        for k in range(nb):
            s = int(hits[k])
            world.collide_ball[s] = True
            world.state[s] |= BALL_TO_PLAYER | BALL_COLLIDE
            world.events.append(("ball_touched", s))
            if referee is not None and hasattr(referee, "ball_touched"):
                referee.ball_touched(world, s)
        u_b = rng.random(same_b) if same_b else _EMPTY
        u_p = rng.random(same_p) if same_p else _EMPTY
        if _resolve_contacts(world.ptype, world.pos, bx, by, t_size, bsize, play_on, hits, nb, pi,
                             pj, npairs, u_b, u_p, acc, cnt, collided, world.collide_player,
                             world.state, new_ball):
            world.ball_pos = new_ball.copy()
        ball_collided = ball_collided or nb > 0
    if ball_collided:
        world.ball_vel = world.ball_vel * -0.1
    world.vel[collided] *= -0.1


@njit(cache=True, inline="always")
def _same_spot(ax, ay, bx, by):  # pragma: no cover
    """``Stadium::calcCollisionPos``'s test for two objects on the same spot."""
    mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
    m2ax, m2ay = ax - mx, ay - my
    m2bx, m2by = bx - mx, by - my
    return (ax == bx and ay == by) or (math.sqrt(m2ax * m2ax + m2ay * m2ay) < EPS
                                       and math.sqrt(m2bx * m2bx + m2by * m2by) < EPS)


@njit(cache=True)
def _pair_positions(ax, ay, bx, by, sa, sb, same, u):  # pragma: no cover
    """``Stadium::calcCollisionPos``: the positions a and b are pushed to, symmetric about their
    midpoint, just beyond touching; ``same`` pairs go in the direction drawn from ``u``."""
    mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
    m2ax, m2ay = ax - mx, ay - my
    m2bx, m2by = bx - mx, by - my
    length = (sa + sb) / 2.0 + EPS
    if same:
        a_ang = -math.pi + (math.pi - -math.pi) * u
        b_ang = a_ang + math.pi
        if b_ang > math.pi:
            b_ang = b_ang - 2.0 * math.pi
        m2ax, m2ay = length * math.cos(a_ang), length * math.sin(a_ang)
        m2bx, m2by = length * math.cos(b_ang), length * math.sin(b_ang)
    else:
        k = length / max(math.sqrt(m2ax * m2ax + m2ay * m2ay), EPS)
        m2ax, m2ay = m2ax * k, m2ay * k
        k = length / max(math.sqrt(m2bx * m2bx + m2by * m2by), EPS)
        m2bx, m2by = m2bx * k, m2by * k
    apx, apy = mx + m2ax, my + m2ay
    bpx, bpy = mx + m2bx, my + m2by
    dist2 = (sa + sb) * (sa + sb)
    for _ in range(10):
        dx, dy = apx - bpx, apy - bpy
        if not dx * dx + dy * dy < dist2:
            break
        n = math.sqrt(m2ax * m2ax + m2ay * m2ay)
        k = (n * 1.0001) / max(n, EPS)
        m2ax, m2ay = m2ax * k, m2ay * k
        n = math.sqrt(m2bx * m2bx + m2by * m2by)
        k = (n * 1.0001) / max(n, EPS)
        m2bx, m2by = m2bx * k, m2by * k
        apx, apy = mx + m2ax, my + m2ay
        bpx, bpy = mx + m2bx, my + m2by
    return apx, apy, bpx, bpy


@njit(cache=True)
def _find_contacts(active, ptype, pos, bx, by, catcher, t_size, bsize, play_on, hits, pi,
                   pj):  # pragma: no cover
    """One round's contacts of ``Stadium::collisions``: players touching the ball (the goalie
    holding it excepted) into ``hits``, player pairs (i < j, in slot order) into ``pi``/``pj``.
    Returns (ball contacts, pairs, ball contacts on the same spot, pairs on the same spot)."""
    n = active.shape[0]
    nb = 0
    npairs = 0
    same_b = 0
    same_p = 0
    for i in range(n):
        if not active[i]:
            continue
        si = t_size[ptype[i]]
        if i != catcher:
            dx, dy = bx - pos[i, 0], by - pos[i, 1]
            r = bsize + si
            if dx * dx + dy * dy < r * r:
                hits[nb] = i
                nb += 1
                if play_on:
                    same_b += _same_spot(bx, by, pos[i, 0], pos[i, 1])
                else:
                    same_b += pos[i, 0] - bx == 0.0 and pos[i, 1] - by == 0.0
    for i in range(n):
        if not active[i]:
            continue
        si = t_size[ptype[i]]
        for j in range(i + 1, n):
            if not active[j]:
                continue
            dx, dy = pos[i, 0] - pos[j, 0], pos[i, 1] - pos[j, 1]
            r = si + t_size[ptype[j]]
            if dx * dx + dy * dy < r * r:
                pi[npairs] = i
                pj[npairs] = j
                npairs += 1
                same_p += _same_spot(pos[i, 0], pos[i, 1], pos[j, 0], pos[j, 1])
    return nb, npairs, same_b, same_p


@njit(cache=True)
def _resolve_contacts(ptype, pos, bx, by, t_size, bsize, play_on, hits, nb, pi, pj, npairs, u_b,
                      u_p, acc, cnt, collided, collide_player, state, new_ball):  # pragma: no cover
    """One round's moves of ``Stadium::collisions``: every object goes to the mean of the
    positions its contacts ask for (ball contacts first, then pairs in slot order).  Outside
    play_on the ball stays and the player is put just off it.  Writes the ball's new position
    into ``new_ball`` and returns whether it has one."""
    acc[:] = 0.0
    cnt[:] = 0.0
    bax, bay = 0.0, 0.0
    k = 0
    for h in range(nb):
        s = hits[h]
        px, py = pos[s, 0], pos[s, 1]
        if play_on:
            same = _same_spot(bx, by, px, py)
            nbx, nby, npx, npy = _pair_positions(bx, by, px, py, bsize, t_size[ptype[s]], same,
                                                 u_b[k] if same else 0.0)
            k += same
            bax, bay = bax + nbx, bay + nby
        else:
            length = bsize + t_size[ptype[s]] + EPS
            dx, dy = px - bx, py - by
            if dx == 0.0 and dy == 0.0:
                a = -math.pi + (math.pi - -math.pi) * u_b[k]
                k += 1
                dx, dy = length * math.cos(a), length * math.sin(a)
            else:
                f = length / max(math.sqrt(dx * dx + dy * dy), EPS)
                dx, dy = dx * f, dy * f
            npx, npy = bx + dx, by + dy
            bax, bay = bax + bx, bay + by
        acc[s, 0] += npx
        acc[s, 1] += npy
        cnt[s] += 1.0
        collided[s] = True
    k = 0
    for q in range(npairs):
        i, j = pi[q], pj[q]
        collide_player[i] = True
        collide_player[j] = True
        state[i] |= PLAYER_COLLIDE
        state[j] |= PLAYER_COLLIDE
        same = _same_spot(pos[i, 0], pos[i, 1], pos[j, 0], pos[j, 1])
        nix, niy, njx, njy = _pair_positions(pos[i, 0], pos[i, 1], pos[j, 0], pos[j, 1],
                                             t_size[ptype[i]], t_size[ptype[j]], same,
                                             u_p[k] if same else 0.0)
        k += same
        acc[i, 0] += nix
        acc[i, 1] += niy
        cnt[i] += 1.0
        acc[j, 0] += njx
        acc[j, 1] += njy
        cnt[j] += 1.0
        collided[i] = True
        collided[j] = True
    for s in range(cnt.shape[0]):
        if cnt[s] > 0.0:
            pos[s, 0] = acc[s, 0] / cnt[s]
            pos[s, 1] = acc[s, 1] / cnt[s]
    if nb > 0:
        new_ball[0] = bax / nb
        new_ball[1] = bay / nb
    return nb > 0


_EMPTY = np.zeros(0)


# ---------------------------------------------------------------- goal posts

def nearest_post(pos: np.ndarray, size: float, goal_width: float) -> tuple[np.ndarray, float]:
    """The goal post circle (centre, radius grown by the object's size) nearest to ``pos`` in
    rcssserver's sense: chosen by the quadrant of the field."""
    gx = PITCH_LENGTH * 0.5 - GOAL_POST_RADIUS
    gy = goal_width * 0.5 + GOAL_POST_RADIUS
    cx = gx if pos[0] > 0 else -gx
    cy = gy if pos[1] > 0 else -gy
    return np.array([cx, cy]), GOAL_POST_RADIUS + size


def near_posts(pos: np.ndarray, vel: np.ndarray, size: np.ndarray, goal_width: float) -> np.ndarray:
    """Rows that may touch a goal post this step: within post radius + size + speed of one
    (any point of the move segment is that close to its start).  A cheap vectorised filter
    before the exact per-object code."""
    gx = PITCH_LENGTH * 0.5 - GOAL_POST_RADIUS
    gy = goal_width * 0.5 + GOAL_POST_RADIUS
    speed = np.sqrt(vel[:, 0] ** 2 + vel[:, 1] ** 2)
    reach = GOAL_POST_RADIUS + size + speed + 1e-6
    dx = gx - np.abs(pos[:, 0])
    dy = gy - np.abs(pos[:, 1])
    return np.sqrt(dx * dx + dy * dy) <= reach


def _th(x: float, y: float) -> float:
    return 0.0 if (x == 0.0 and y == 0.0) else math.atan2(y, x)


def _between(px: float, py: float, bx: float, by: float, ex: float, ey: float) -> bool:
    """PVector::between: p inside the box spanned by begin and end."""
    if bx > ex:
        bx, by, ex, ey = ex, ey, bx, by
    if bx <= px <= ex:
        if by < ey:
            return by <= py <= ey
        return by >= py >= ey
    return False


def _intersect(b: tuple[float, float], e: tuple[float, float], c: tuple[float, float],
               r: float) -> tuple[float, float] | None:
    """The first crossing of segment b->e with the circle (c, r), rcssserver's ``intersect``."""
    if b == e:
        return None
    if math.hypot(b[0] - e[0], b[1] - e[1]) < math.hypot(b[0] - c[0], b[1] - c[1]) - r:
        return None
    bx, by = b[0] - c[0], b[1] - c[1]
    ex, ey = e[0] - c[0], e[1] - c[1]
    dx, dy = ex - bx, ey - by
    dr = math.sqrt(dx * dx + dy * dy)
    big_d = bx * ey - ex * by
    disc = r * r * dr * dr - big_d * big_d
    if disc <= 0.0:
        return None
    disc = math.sqrt(disc)
    x1 = (big_d * dy + dx * disc) / (dr * dr)
    x2 = (big_d * dy - dx * disc) / (dr * dr)
    y1 = (-big_d * dx + abs(dy) * disc) / (dr * dr)
    y2 = (-big_d * dx - abs(dy) * disc) / (dr * dr)
    if dy < 0:
        first, second = (x2, y1), (x1, y2)
    else:
        first, second = (x1, y1), (x2, y2)
    f_in = _between(first[0], first[1], bx, by, ex, ey)
    s_in = _between(second[0], second[1], bx, by, ex, ey)
    if not f_in and not s_in:
        return None
    if not f_in:
        inter, second = second, first
    elif not s_in:
        inter = first
    elif math.hypot(bx - first[0], by - first[1]) < math.hypot(bx - second[0], by - second[1]):
        inter = first
    else:
        inter, second = second, first
    if inter == (bx, by) and not _between(second[0], second[1], bx, by, ex, ey):
        return None
    return inter[0] + c[0], inter[1] + c[1]


def move_with_posts(pos: np.ndarray, vel: np.ndarray, size: float, goal_width: float,
                    rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, bool]:
    """The goal-post part of ``MPObject::_inc`` for one object: push it out of a post it is
    inside, then move it along ``vel`` bouncing off posts on the way.  Returns the new position,
    the velocity (before decay) and whether it hit a post."""
    hit = False
    px, py = float(pos[0]), float(pos[1])
    vx, vy = float(vel[0]), float(vel[1])

    def post_of(x: float, y: float) -> tuple[tuple[float, float], float]:
        c, rr = nearest_post(np.array([x, y]), size, goal_width)
        return (float(c[0]), float(c[1])), rr

    c, r = post_of(px, py)
    while math.hypot(px - c[0], py - c[1]) < r:
        ddx, ddy = px - c[0], py - c[1]
        if ddx == 0.0 and ddy == 0.0:
            a = rng.uniform(-math.pi, math.pi)
            ddx, ddy = r * math.cos(a), r * math.sin(a)
        else:
            k = r / max(math.hypot(ddx, ddy), EPS)
            ddx, ddy = ddx * k, ddy * k
        px, py = c[0] + ddx, c[1] + ddy
        while math.hypot(px - c[0], py - c[1]) < r:
            k = math.hypot(ddx, ddy) * 1.01 / max(math.hypot(ddx, ddy), EPS)
            ddx, ddy = ddx * k, ddy * k
            px, py = c[0] + ddx, c[1] + ddy
        if vx != 0.0 or vy != 0.0:
            t = _th(c[0] - px, c[1] - py)
            vx, vy = _rotate(vx, vy, -t)
            vx = -vx
            vx, vy = _rotate(vx, vy, t)
        c, r = post_of(px, py)
        hit = True
    nx, ny = px + vx, py + vy
    c2, r2 = post_of(nx, ny)
    second = False
    while (px, py) != (nx, ny):
        inter = _intersect((px, py), (nx, ny), c, r)
        if inter is None and (c2, r2) != (c, r):
            inter = _intersect((px, py), (nx, ny), c2, r2)
            second = inter is not None
        if inter is None:
            break
        px, py = inter
        remx, remy = nx - px, ny - py
        cc = c2 if second else c
        t = _th(cc[0] - px, cc[1] - py)
        # rcssserver adds 180.0 to an angle in radians here; keep its arithmetic
        px += EPS * math.cos(t + 180.0)
        py += EPS * math.sin(t + 180.0)
        remx, remy = _rotate(remx, remy, -t)
        remx = -remx
        remx, remy = _rotate(remx, remy, t)
        nx, ny = px + remx, py + remy
        c, r = post_of(px, py)
        c2, r2 = post_of(nx, ny)
        speed = math.hypot(vx, vy)
        a = _th(remx, remy)
        vx, vy = speed * math.cos(a), speed * math.sin(a)
        second = False
        hit = True
    return np.array([nx, ny]), np.array([vx, vy]), hit


def _rotate(x: float, y: float, ang: float) -> tuple[float, float]:
    c, s = math.cos(ang), math.sin(ang)
    return x * c - y * s, x * s + y * c


# ---------------------------------------------------------------- movement (MPObject::_inc)

def inc_players(world: World, params: PhysicsParams, rng: np.random.Generator) -> None:
    """``MPObject::_inc`` for every enabled player: two compiled passes around the draws (noise radii,
    noise directions, wind jitter, in that order), and the exact goal-post code in Python for
    the rare player near a post."""
    maxrnd = params.scratch_maxrnd
    n, n_noise = _accelerate_players(
        world.active, world.ptype, world.pos, world.vel, world.accel, world.body,
        world.body_next, world.neck, world.neck_next, params.t_player_speed_max,
        *params.consts("accelerate", _accelerate_consts), maxrnd)
    if n == 0:
        return
    if n_noise:
        u_r = rng.random(n_noise)
        u_a = rng.random(n)
    else:
        u_r = u_a = _EMPTY
    wr = float(world.wind_rand)
    u_w = rng.random(2 * n) if wr >= 1.0e-10 else _EMPTY
    near = params.scratch_near
    gw, wind_k = params.consts("move", _move_consts)
    wind = world.wind_vector
    if _noise_wind_move(world.active, world.ptype, world.pos, world.vel, world.accel, maxrnd,
                        u_r, u_a, u_w, bool(n_noise), wr, float(wind[0]), float(wind[1]), wind_k,
                        params.t_player_size, params.t_player_decay, gw, near):
        post_players(world, params, rng)


def post_players(world: World, params: PhysicsParams, rng: np.random.Generator) -> None:
    """The end of ``MPObject::_inc`` for the players the compiled move flagged in
    ``params.scratch_near``: the exact goal-post code, in Python (rare)."""
    gw = params.consts("move", _move_consts)[0]
    for s in np.flatnonzero(params.scratch_near):
        t = world.ptype[s]
        p, v, hit = move_with_posts(world.pos[s], world.vel[s], float(params.t_player_size[t]),
                                    gw, rng)
        world.pos[s] = p
        world.vel[s] = v * params.t_player_decay[t]
        world.accel[s] = 0.0
        if hit:
            world.collide_post[s] = True
            world.state[s] |= POST_COLLIDE


def _accelerate_consts(sp: Any) -> tuple:
    """_accelerate_players' scalar parameters, in its order."""
    tan, factor_l, factor_r = team_noise(sp)
    return (float(sp.player_accel_max), *slowness_on_top(sp), float(sp.player_rand), factor_l,
            factor_r, tan)


def _move_consts(sp: Any) -> tuple:
    """(goal width, the players' wind weight) for _noise_wind_move."""
    return float(sp.goal_width), float(sp.player_weight) * WIND_WEIGHT


_EMPTY = np.zeros(0)


@njit(cache=True)
def _accelerate_players(active, ptype, pos, vel, accel, body, body_next, neck, neck_next,
                        t_speed_max, accel_max, slow_left, slow_right, prand, prand_l, prand_r,
                        tan, maxrnd):  # pragma: no cover
    """The first part of ``MPObject::_inc`` for players: a nonzero acceleration is clamped to
    player_accel_max and the new speed to player_speed_max (both times the slowness on top);
    the angles are committed.  Leaves in ``maxrnd`` each player's noise radius bound (rand *
    |v|, ``MPObject::noise``) and returns (enabled players, players with a noise draw)."""
    n = 0
    n_noise = 0
    half = active.shape[0] // 2
    for s in range(active.shape[0]):
        if not active[s]:
            continue
        n += 1
        slow = 1.0
        if (slow_left != 1.0 or slow_right != 1.0) and pos[s, 1] < 0.0:
            slow = slow_left if s < half else slow_right
        vx, vy = vel[s, 0], vel[s, 1]
        ax, ay = accel[s, 0], accel[s, 1]
        if ax != 0.0 or ay != 0.0:
            max_a = accel_max * slow
            r = math.sqrt(ax * ax + ay * ay)
            if r > max_a:
                k = max_a / r
                ax, ay = ax * k, ay * k
            vx, vy = vx + ax, vy + ay
            max_s = t_speed_max[ptype[s]] * slow
            r = math.sqrt(vx * vx + vy * vy)
            if r > max_s:
                k = max_s / r
                vx, vy = vx * k, vy * k
            vel[s, 0], vel[s, 1] = vx, vy
        body[s] = body_next[s]
        neck[s] = neck_next[s]
        rp = prand
        if tan:
            rp = prand * (prand_l if s < half else prand_r)
        m = rp * math.sqrt(vx * vx + vy * vy)
        maxrnd[s] = m
        if m >= 1.0e-10:
            n_noise += 1
    return n, n_noise


@njit(cache=True)
def _noise_wind_move(active, ptype, pos, vel, accel, maxrnd, u_r, u_a, u_w, noisy, wind_rand,
                     wind_x, wind_y, wind_k, t_size, t_decay, goal_width, near):  # pragma: no cover
    """The rest of ``MPObject::_inc`` for players: noise (``drand(0, maxrnd)`` at
    ``drand(-pi, pi)``, from the uniform draws ``u_r``/``u_a``), wind (``MPObject::wind``), then
    ``pos += vel``, ``vel *= decay``, ``accel = 0`` for every player not near a goal post.
    Players that may touch a post are only flagged in ``near`` (returns whether any is)."""
    gx = PITCH_LENGTH * 0.5 - GOAL_POST_RADIUS
    gy = goal_width * 0.5 + GOAL_POST_RADIUS
    windy = wind_rand >= 1.0e-10
    j = 0
    k = 0
    any_near = False
    for s in range(active.shape[0]):
        near[s] = False
        if not active[s]:
            continue
        vx, vy = vel[s, 0], vel[s, 1]
        nx, ny = 0.0, 0.0
        if noisy:
            a = -math.pi + (math.pi + math.pi) * u_a[k]
            if maxrnd[s] >= 1.0e-10:
                r = maxrnd[s] * u_r[j]
                j += 1
                nx, ny = r * math.cos(a), r * math.sin(a)
        vx, vy = vx + nx, vy + ny
        if windy:
            speed = math.sqrt(vx * vx + vy * vy)
            jx = -wind_rand + (wind_rand + wind_rand) * u_w[2 * k]
            jy = -wind_rand + (wind_rand + wind_rand) * u_w[2 * k + 1]
            vx, vy = vx + speed * (wind_x + jx) / wind_k, vy + speed * (wind_y + jy) / wind_k
        else:
            vx, vy = vx + 0.0, vy + 0.0
        k += 1
        t = ptype[s]
        speed = math.sqrt(vx * vx + vy * vy)
        reach = GOAL_POST_RADIUS + t_size[t] + speed + 1e-6
        dx = gx - abs(pos[s, 0])
        dy = gy - abs(pos[s, 1])
        if math.sqrt(dx * dx + dy * dy) <= reach:
            near[s] = True
            any_near = True
            vel[s, 0], vel[s, 1] = vx, vy
            continue
        pos[s, 0], pos[s, 1] = pos[s, 0] + vx, pos[s, 1] + vy
        d = t_decay[t]
        vel[s, 0], vel[s, 1] = vx * d, vy * d
        accel[s, 0], accel[s, 1] = 0.0, 0.0
    return any_near


def inc_ball(world: World, params: PhysicsParams, rng: np.random.Generator) -> None:
    """``MPObject::_inc`` for the ball, on Python floats (one object: numpy's per-call cost dominates)."""
    sp = params.sp
    max_a, max_s, ball_rand, size, decay = params.consts("ball", _ball_consts)
    bx, by = map(float, world.ball_pos.tolist())
    vx, vy = map(float, world.ball_vel.tolist())
    ax, ay = map(float, world.ball_accel.tolist())
    if ax or ay:
        r = math.sqrt(ax * ax + ay * ay)
        if r > max_a:
            ax, ay = ax * (max_a / r), ay * (max_a / r)
        vx, vy = vx + ax, vy + ay
        r = math.sqrt(vx * vx + vy * vy)
        if r > max_s:
            vx, vy = vx * (max_s / r), vy * (max_s / r)
    maxrnd = ball_rand * math.sqrt(vx * vx + vy * vy)
    if maxrnd >= 1.0e-10:
        r = maxrnd * float(rng.random())  # uniform(0, maxrnd), which raises for an infinite one
        a = float(rng.uniform(-math.pi, math.pi))
        vx, vy = vx + r * math.cos(a), vy + r * math.sin(a)
    wr = world.wind_rand
    if wr >= 1.0e-10:
        sp_ = math.sqrt(vx * vx + vy * vy)
        jx, jy = rng.uniform(-wr, wr, 2)
        k = float(sp.ball_weight) * WIND_WEIGHT
        vx += sp_ * (float(world.wind_vector[0]) + float(jx)) / k
        vy += sp_ * (float(world.wind_vector[1]) + float(jy)) / k
    if abs(abs(bx) - _POST_X) <= 0.06 + size + math.sqrt(vx * vx + vy * vy) + 1e-6:
        pos, vel, _ = _posts(np.array([[bx, by]]), np.array([[vx, vy]]), np.array([size]),
                             float(sp.goal_width), rng)
        vx, vy = float(vel[0, 0]), float(vel[0, 1])
        world.ball_pos = pos[0].copy()
    else:
        world.ball_pos = np.array([bx + vx, by + vy])
    world.ball_vel = np.array([vx * decay, vy * decay])
    world.ball_accel = np.zeros(2)


def _ball_consts(sp: Any) -> tuple:
    return (float(sp.ball_accel_max), float(sp.ball_speed_max), float(sp.ball_rand),
            float(sp.ball_size), float(sp.ball_decay))


_POST_X = 52.5 - 0.06


def _posts(pos: np.ndarray, vel: np.ndarray, size: np.ndarray, goal_width: float,
           rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Goal posts, then ``pos += vel``: exact per-object code only for objects near a post."""
    hit = np.zeros(pos.shape[0], dtype=bool)
    near = near_posts(pos, vel, size, goal_width)
    new_pos = pos + vel
    if near.any():
        vel = vel.copy()
        for k in np.flatnonzero(near):
            new_pos[k], vel[k], hit[k] = move_with_posts(pos[k], vel[k], float(size[k]),
                                                         goal_width, rng)
    return new_pos, vel, hit
