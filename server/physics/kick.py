"""Player actions on the ball: kick, tackle and the goalie's catch (rcssserver's Player::kick,
Player::tackle, Player::goalieCatch).

All three push an acceleration onto the ball (``ball_accel``), which the movement step clamps to
ball_accel_max and the resulting speed to ball_speed_max.  A kick's power falls with the angle of
the ball off the body (``dir_diff``, down to 75 % at 180 deg) and with its distance beyond touching
(``dist_diff``, down to 75 % at the edge of the kickable area).  The referee, if given, is told of
every kick, tackle, catch and punch at the moment rcssserver tells its referees.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from server.physics.collisions import collisions
from server.physics.modes import KICK_FAULT_MODES, PENALTY_SHOOT_OUT_MODES, TACKLE_NO_EFFECT_MODES
from server.physics.params_view import PhysicsParams
from server.physics.vecmath import DEG2RAD, clamp, normalize_rad
from server.physics.world import (
    CATCH,
    CATCH_FAULT,
    KICK,
    KICK_FAULT,
    SLOT_SIDE,
    TACKLE,
    TACKLE_FAULT,
    World,
)


def _th(v: np.ndarray) -> np.ndarray:
    """PVector::th for rows: atan2, and 0 for the zero vector."""
    zero = (v[..., 0] == 0.0) & (v[..., 1] == 0.0)
    return np.where(zero, 0.0, np.arctan2(v[..., 1], v[..., 0]))


def _notify(referee: Any, name: str, *args: Any) -> None:
    if referee is not None:
        fn = getattr(referee, name, None)
        if fn is not None:
            fn(*args)


def kick_rand(world: World, params: PhysicsParams, idx: np.ndarray) -> np.ndarray:
    """Each player's kick noise rate: its type's kick_rand (times kick_rand_factor_l/r with
    team_actuator_noise)."""
    sp = params.sp
    kr = params.t_kick_rand[world.ptype[idx]]
    if int(getattr(sp, "team_actuator_noise", 0)):
        kr = kr * np.where(SLOT_SIDE[idx] == 0, float(sp.kick_rand_factor_l),
                           float(sp.kick_rand_factor_r))
    return kr


def _noise(rng: np.random.Generator, max_rand: np.ndarray) -> np.ndarray:
    """``PVector::fromPolar(drand(0, max_rand), drand(-pi, pi))`` for rows."""
    r = max_rand / 2.0
    m = max_rand >= 1.0e-10
    if m.any():
        r = r.copy()
        # drand(0, h) = h * u: numpy's uniform(0, h) draws and computes the same, but raises
        # for an infinite h (a ball the trainer sent at 1e308), where rcssserver goes on
        r[m] = max_rand[m] * rng.random(int(m.sum()))
    a = rng.uniform(-np.pi, np.pi, max_rand.shape)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)


def kickable(world: World, params: PhysicsParams, idx: np.ndarray) -> np.ndarray:
    """``Player::ballKickable`` for players ``idx``."""
    d = world.ball_pos[None, :] - world.pos[idx]
    return (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) <= params.kickable_area[world.ptype[idx]] ** 2


def kick(world: World, params: PhysicsParams, idx: np.ndarray, power: np.ndarray,
         direction: np.ndarray, body_rad: np.ndarray, rng: np.random.Generator,
         referee: Any = None) -> None:
    """``Player::kick`` for players ``idx`` (power, direction in degrees as sent)."""
    if idx.size == 0:
        return
    sp = params.sp
    world.kick_cycles[idx] = 1
    world.state[idx] |= KICK
    if world.play_mode in KICK_FAULT_MODES:
        world.state[idx] |= KICK_FAULT
        return
    ok = kickable(world, params, idx)
    for s in idx[~ok]:
        world.state[s] |= KICK_FAULT
        world.events.append(("kick_fault", int(s)))
        _notify(referee, "failed_kick_taken", world, int(s))
    idx, power, direction = idx[ok], power[ok], direction[ok]
    if idx.size == 0:
        return
    power = clamp(power, float(sp.minpower), float(sp.maxpower))
    dir_rad = clamp(direction, float(sp.minmoment), float(sp.maxmoment)) * DEG2RAD
    types = world.ptype[idx]
    body = body_rad[idx]
    rpos = world.ball_pos[None, :] - world.pos[idx]
    dir_diff = np.abs(normalize_rad(_th(rpos) - body))
    dist_ball = np.sqrt(rpos[:, 0] ** 2 + rpos[:, 1] ** 2) - params.t_player_size[types] - float(sp.ball_size)
    km = params.t_kickable_margin[types]
    eff = power * params.t_kick_power_rate[types] * (
        1.0 - 0.25 * dir_diff / np.pi - 0.25 * dist_ball / km)
    ang = dir_rad + body
    accel = np.stack([eff * np.cos(ang), eff * np.sin(ang)], axis=1)
    pos_rate = 0.5 + 0.25 * (dir_diff / np.pi + dist_ball / km)
    bv = world.ball_vel
    speed_rate = 0.5 + 0.5 * (math.sqrt(bv[0] * bv[0] + bv[1] * bv[1])
                              / (float(sp.ball_speed_max) * float(sp.ball_decay)))
    max_rand = kick_rand(world, params, idx) * (power / float(sp.maxpower)) * (pos_rate + speed_rate)
    accel = accel + _noise(rng, max_rand)
    world.ball_catcher = -1
    for k, s in enumerate(idx):
        world.ball_accel = world.ball_accel + accel[k]
        r = math.sqrt(accel[k, 0] ** 2 + accel[k, 1] ** 2)
        world.events.append(("kick", int(s), r))
        _notify(referee, "kick_taken", world, int(s), r)
    world.kick_count[idx] += 1


def tackle(world: World, params: PhysicsParams, slot: int, power_or_angle: float, foul: bool,
           body_rad: np.ndarray, rng: np.random.Generator, referee: Any = None) -> None:
    """``Player::tackle`` (v12+ angle model, or the v11 power model for older clients)."""
    sp = params.sp
    world.tackle_cycles[slot] = int(sp.tackle_cycles)
    world.tackle_count[slot] += 1
    body = float(body_rad[slot])
    rel = world.ball_pos - world.pos[slot]
    c, s = math.cos(-body), math.sin(-body)
    px, py = rel[0] * c - rel[1] * s, rel[0] * s + rel[1] * c
    tackle_dist = float(sp.tackle_dist) if px > 0.0 else float(sp.tackle_back_dist)
    if abs(tackle_dist) <= 1.0e-5:
        world.state[slot] |= TACKLE_FAULT
        return
    exponent = float(sp.tackle_exponent)
    if foul:
        opp = np.flatnonzero(world.active & (SLOT_SIDE != SLOT_SIDE[slot]))
        foul = bool(opp.size and kickable(world, params, opp).any())
        if foul:
            exponent = float(sp.foul_exponent)
    prob = (abs(px) / tackle_dist) ** exponent + (abs(py) / float(sp.tackle_width)) ** exponent
    if prob < 1.0 and rng.random() < 1.0 - prob:
        world.state[slot] |= TACKLE
        if world.play_mode in TACKLE_NO_EFFECT_MODES:
            return
        if foul:
            world.tackle_cycles[slot] = 0
        power_rate = 1.0
        th_p2b = 0.0 if (px == 0.0 and py == 0.0) else math.atan2(py, px)
        max_t = float(sp.max_tackle_power)
        max_back = float(sp.max_back_tackle_power)
        if world.version[slot] >= 12.0:
            angle = min(max(power_or_angle, float(sp.minmoment)), float(sp.maxmoment)) * float(DEG2RAD)
            eff = (max_back + ((max_t - max_back) * (1.0 - (abs(angle) / math.pi)))) * float(
                sp.tackle_power_rate)
            eff *= 1.0 - 0.5 * (abs(th_p2b) / math.pi)
            a = angle + body
        else:
            power = min(max(power_or_angle, -max_back), max_t)
            eff = power * float(sp.tackle_power_rate)
            if power >= 0.0:
                power_rate = power / max_t
            elif abs(power) < 1.0e-10:
                power_rate = 0.0
            elif abs(max_back) > 1.0e-10:
                power_rate = -power / max_back
            eff *= 1.0 - 0.5 * (abs(th_p2b) / math.pi)
            a = body
        accel = np.array([eff * math.cos(a), eff * math.sin(a)])
        pos_rate = 0.5 + 0.5 * (1.0 - prob)
        bv = world.ball_vel
        speed_rate = 0.5 + 0.5 * (math.sqrt(bv[0] * bv[0] + bv[1] * bv[1])
                                  / (float(sp.ball_speed_max) * float(sp.ball_decay)))
        max_rand = (kick_rand(world, params, np.array([slot]))[0] * float(sp.tackle_rand_factor)
                    * power_rate * (pos_rate + speed_rate))
        accel = accel + _noise(rng, np.array([max_rand]))[0]
        world.ball_catcher = -1
        world.ball_accel = world.ball_accel + accel
        r = math.sqrt(accel[0] ** 2 + accel[1] ** 2)
        world.events.append(("tackle", slot, r, foul))
        _notify(referee, "tackle_taken", world, slot, r, foul)
    else:
        world.state[slot] |= (TACKLE | TACKLE_FAULT) if prob < 1.0 else TACKLE_FAULT
        world.events.append(("tackle_fault", slot, foul))
        _notify(referee, "failed_tackle_taken", world, slot, foul)


def goalie_catch(world: World, params: PhysicsParams, slot: int, direction: float,
                 body_rad: np.ndarray, rng: np.random.Generator, referee: Any = None) -> None:
    """``Player::goalieCatch`` with the heterogeneous catchable area (catchable_area_l_stretch)."""
    sp = params.sp
    direction = min(max(direction, float(sp.min_catch_angle)), float(sp.max_catch_angle))
    world.state[slot] |= CATCH
    if (not world.goalie[slot] or world.catch_ban[slot] > 0
            or (world.play_mode != "play_on" and world.play_mode not in PENALTY_SHOOT_OUT_MODES)):
        world.state[slot] |= CATCH_FAULT
        return
    world.catch_ban[slot] = int(sp.catch_ban_cycle)
    length = float(sp.catchable_area_l)
    width = float(sp.catchable_area_w)
    delta = length * (params.t_catchable_area_l_stretch[world.ptype[slot]] - 1.0)
    l_max = length + delta
    l_min = length - delta
    catch_angle = float(body_rad[slot]) + min(max(direction, float(sp.minmoment)),
                                              float(sp.maxmoment)) * float(DEG2RAD)
    rel = world.ball_pos - world.pos[slot]
    c, s = math.cos(-catch_angle), math.sin(-catch_angle)
    rx, ry = rel[0] * c - rel[1] * s, rel[0] * s + rel[1] * c

    def in_area(lx: float) -> bool:
        return 0.0 <= rx <= lx and -width * 0.5 <= ry <= width * 0.5

    if not in_area(l_max):
        world.state[slot] |= CATCH_FAULT
        return
    cp = float(sp.catch_probability)
    if in_area(l_min):
        success = rng.random() < cp
    else:
        prob = cp - cp * ((rx - l_min) / (l_max - l_min))
        success = rng.random() < min(max(0.0, prob), 1.0)
    if success:
        new_pos = world.ball_pos - world.pos[slot]
        mag = math.sqrt(new_pos[0] ** 2 + new_pos[1] ** 2)
        mag -= float(sp.ball_size) + params.t_player_size[world.ptype[slot]]
        new_pos = new_pos * (mag / max(math.sqrt(new_pos[0] ** 2 + new_pos[1] ** 2), 1.0e-10))
        world.pos[slot] = world.pos[slot] + new_pos
        th = 0.0 if (new_pos[0] == 0.0 and new_pos[1] == 0.0) else math.atan2(new_pos[1], new_pos[0])
        world.body_next[slot] = math.degrees(th)
        world.vel[slot] = 0.0
        world.events.append(("catch", slot))
        collisions(world, params, rng, referee)
        _notify(referee, "ball_caught", world, slot)
        if world.play_mode in ("free_kick_l", "free_kick_r"):
            world.ball_catcher = slot
    else:
        world.state[slot] |= CATCH_FAULT
        v = world.ball_vel
        c1, s1 = math.cos(-catch_angle), math.sin(-catch_angle)
        x, y = v[0] * c1 - v[1] * s1, v[0] * s1 + v[1] * c1
        x = -x
        c2, s2 = math.cos(catch_angle), math.sin(catch_angle)
        nv = np.array([x * c2 - y * s2, x * s2 + y * c2])
        world.ball_accel = world.ball_accel + (nv - v)
        world.events.append(("punch", slot))
        _notify(referee, "ball_punched", world, slot)
    world.catch_count[slot] += 1
    world.goalie_moves_since_catch[slot] = 0
