"""Dash and stamina: rcssserver 19's two-leg dash model and the v13 stamina-capacity model.

A dash is executed at the start of the step (``Player::applyDashEffect``): a one-power dash gives
both legs the same (power, dir), ``(dash (l P D) (r P D))`` each its own (a missing leg dashes
with power 0); stamina is paid (``power/2`` per leg forward, ``|power|`` per leg backward), and the
accepted stamina is turned back into an acceleration along ``body + dir`` scaled by the direction
rate (1 at 0 deg, side_dash_rate at 90 deg, back_dash_rate at 180 deg), effort and the type's
dash_power_rate.  The velocity gets the mean of the two legs' accelerations and, when the left
leg dashed, the body turns by the difference of the legs' speeds along it over twice the player
size (radians).  After the movement, ``Player::updateStamina`` adds recovery * stamina_inc_max
(capped by the remaining stamina capacity) and moves recovery and effort at their thresholds.

Both run as compiled (numba) loops over the 22 slots, player by player, with the arithmetic in
rcssserver's order of operations so that the numbers match it to the last printed digit (the
turning-noise draws are made between the dash's two passes, ``rng.random`` doubles scaled as
``rng.uniform`` would).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from server.physics.commands import LEG_BIPED, LEG_DASH
from server.physics.compiled import njit
from server.physics.params_view import PhysicsParams, slowness_on_top, team_noise
from server.physics.vecmath import DEG2RAD, RAD2DEG, _fmax, _fmin, bound, normalize_angle
from server.physics.world import World


def apply_dash(world: World, params: PhysicsParams, leg_kind: np.ndarray, leg_power: np.ndarray,
               leg_dir: np.ndarray, rng: np.random.Generator) -> int:
    """``Player::applyDashEffect`` for every enabled player whose legs were told to dash
    (``leg_kind``/``leg_power``/``leg_dir`` of :class:`server.physics.commands.Commands`, by
    leg and slot, as sent).  A one-power dash (both legs the same) is dropped for a player busy
    with a tackle, a foul charge or a kick; a bipedal one is not (it never checks
    ``M_command_done``).

    Counts the dash, sets dash_cycles, pushes the mean of the two legs' accelerations, pays
    stamina and sets the uncommitted body angle (the two-leg turning term, 0 for equal legs).
    Two compiled passes around the turning-noise draws; returns how many players moved."""
    k = params.consts("dash", _dash_consts)
    omega = params.scratch_omega
    rand = params.scratch_rand
    n, n_draws = _dash_kernel(
        world.active, world.kick_cycles, world.tackle_cycles, world.foul_cycles, leg_kind,
        leg_power, leg_dir, world.body, world.ptype, world.vel, world.accel, world.pos,
        world.stamina, world.effort, world.consumed_stamina, world.dash_count, world.dash_cycles,
        params.t_extra_stamina, params.t_dash_power_rate, params.t_player_size, *k,
        world.play_mode not in ("before_kick_off", "time_over"), omega, rand)
    if n:
        u = rng.random(n_draws) if n_draws else _EMPTY
        _dash_turn_kernel(world.body, world.body_next, omega, rand, k[10] > 0.0, u)
    return n


def _dash_consts(sp: Any) -> tuple:
    """_dash_kernel's scalar parameters, in its order (player_rand at index 10)."""
    tan, factor_l, factor_r = team_noise(sp)
    step = float(sp.dash_angle_step)
    return (float(sp.min_dash_power), float(sp.max_dash_power), float(sp.min_dash_angle),
            float(sp.max_dash_angle), step, step >= 1e-10, float(sp.back_dash_rate),
            float(sp.side_dash_rate), *slowness_on_top(sp), float(sp.player_rand), factor_l,
            factor_r, tan)


_EMPTY = np.zeros(0)
_LEG_DASH = LEG_DASH
_LEG_BIPED = LEG_BIPED


@njit(cache=True)
def _dir_rate(ad, back_rate, side_rate):  # pragma: no cover
    """``Leg::calcDashAccel``'s direction rate for ``|dir|`` = ``ad`` degrees."""
    if ad > 90.0:
        rate = back_rate - ((back_rate - side_rate) * (1.0 - (ad - 90.0) / 90.0))
    else:
        rate = side_rate + ((1.0 - side_rate) * (1.0 - ad / 90.0))
    return bound(rate, 0.0, 1.0)


@njit(cache=True)
def _dash_kernel(active, kick_cycles, tackle_cycles, foul_cycles, leg_kind, leg_power, leg_dir,
                 body, ptype, vel, accel, pos, stamina, effort,
                 consumed_stamina, dash_count, dash_cycles, t_extra_stamina, t_dash_power_rate,
                 t_player_size, pmin, pmax, amin, amax, astep, use_step, back_rate, side_rate,
                 slow_left, slow_right, prand, prand_l, prand_r, tan, count_consumed, omega_out,
                 rand_out):  # pragma: no cover
    """``Player::applyDashEffect`` with each leg's ``Leg::dash`` (``normalize_dash_power`` /
    ``normalize_dash_angle``) and ``Leg::calcDashAccel``, player by player.  Marks the slot as
    dashed (count, dash_cycles); for each that really moves, leaves its turning term in
    ``omega_out`` and its noise bound in ``rand_out`` (``rand_out < 0``: no dash).  Returns
    (players that move, turning-noise draws needed)."""
    n = 0
    n_draws = 0
    half = active.shape[0] // 2
    for s in range(active.shape[0]):
        rand_out[s] = -1.0
        if not active[s]:
            continue
        busy = tackle_cycles[s] > 0 or foul_cycles[s] > 0 or kick_cycles[s] > 0
        kl, kr = leg_kind[0, s], leg_kind[1, s]
        dash_l = kl == _LEG_BIPED or (kl == _LEG_DASH and not busy)
        dash_r = kr == _LEG_BIPED or (kr == _LEG_DASH and not busy)
        if not (dash_l or dash_r):
            continue
        dash_count[s] += 1
        dash_cycles[s] = 1
        # a leg without a dash keeps Leg::resetCommand's power 0 and direction 0
        lp_l, d_l, lp_r, d_r = 0.0, 0.0, 0.0, 0.0
        if dash_l:
            lp_l = bound(leg_power[0, s], pmin, pmax)
            d_l = bound(leg_dir[0, s], amin, amax)
            if use_step:
                d_l = astep * np.rint(d_l / astep)
        if dash_r:
            lp_r = bound(leg_power[1, s], pmin, pmax)
            d_r = bound(leg_dir[1, s], amin, amax)
            if use_step:
                d_r = astep * np.rint(d_r / astep)
        # per-leg consumption: |p| backward, p/2 forward
        leg_l = -lp_l if lp_l < 0.0 else lp_l * 0.5
        leg_r = -lp_r if lp_r < 0.0 else lp_r * 0.5
        consumed = leg_l + leg_r
        if not consumed >= 1.0e-5:
            continue
        t = ptype[s]
        consumed = _fmin(consumed, stamina[s] + t_extra_stamina[t])
        # rcssserver reuses the already rescaled left share for the right one: keep that.
        left_c = consumed * leg_l / (leg_l + leg_r)
        den = left_c + leg_r
        # one leg with no stamina left at all: rcssserver divides 0 by 0 here (a NaN
        # velocity); we take the share as 0 so the world stays finite
        right_c = consumed * leg_r / den if den != 0.0 else 0.0
        b = body[s] * DEG2RAD
        pw_l = bound(-left_c if lp_l < 0.0 else left_c * 2.0, pmin, pmax)
        pw_r = bound(-right_c if lp_r < 0.0 else right_c * 2.0, pmin, pmax)
        dpr = t_dash_power_rate[t]
        slow = 1.0
        if (slow_left != 1.0 or slow_right != 1.0) and pos[s, 1] < 0.0:
            slow = slow_left if s < half else slow_right
        factor = effort[s]
        mag_l = abs(factor * pw_l * _dir_rate(abs(d_l), back_rate, side_rate) * dpr) / slow
        mag_r = abs(factor * pw_r * _dir_rate(abs(d_r), back_rate, side_rate) * dpr) / slow
        ang_l = normalize_angle(b + d_l * DEG2RAD)
        ang_r = ang_l if d_r == d_l else normalize_angle(b + d_r * DEG2RAD)
        sg_l = -1.0 if pw_l < 0.0 else 1.0
        sg_r = -1.0 if pw_r < 0.0 else 1.0
        vx, vy = vel[s, 0], vel[s, 1]
        vlx, vly = vx + sg_l * (mag_l * math.cos(ang_l)), vy + sg_l * (mag_l * math.sin(ang_l))
        vrx, vry = vx + sg_r * (mag_r * math.cos(ang_r)), vy + sg_r * (mag_r * math.sin(ang_r))
        accel[s, 0] += (vrx + vlx) / 2.0 - vx
        accel[s, 1] += (vry + vly) / 2.0 - vy
        stamina[s] = _fmax(0.0, stamina[s] - consumed)
        if count_consumed:
            consumed_stamina[s] += consumed
        n += 1
        # two-leg turning (0 unless the legs differ); rcssserver tests the left leg twice,
        # so a right leg alone never turns the body
        if not dash_l:
            rand_out[s] = -2.0
            continue
        bc, bs = math.cos(b), math.sin(b)
        omega_out[s] = ((bc * vlx + bs * vly) - (bc * vrx + bs * vry)) / (t_player_size[t] * 2.0)
        r = prand
        if tan:
            r = prand * (prand_l if s < half else prand_r)
        rand_out[s] = abs(r)
        if 2.0 * abs(r) >= 1.0e-10:
            n_draws += 1
    return n, n_draws


@njit(cache=True)
def _dash_turn_kernel(body, body_next, omega, rand, noisy, u):  # pragma: no cover
    """The end of ``Player::applyDashEffect``: the turning term times ``1 + drand(-r, r)`` (from
    the uniform draws ``u``; the midpoint 0 without a draw when r ~ 0), and rcssserver
    re-normalises the uncommitted body angle from the committed one in any case."""
    k = 0
    for s in range(body.shape[0]):
        if rand[s] < 0.0:  # no dash (-1), or no turning term (-2)
            continue
        om = omega[s]
        if noisy:
            r = rand[s]
            noise = 0.0
            if 2.0 * r >= 1.0e-10:
                noise = -r + (r - -r) * u[k]
                k += 1
            om = (1.0 + noise) * om
        body_next[s] = normalize_angle(body[s] * DEG2RAD + om) * RAD2DEG


def update_stamina(world: World, params: PhysicsParams) -> None:
    """``Player::updateStamina`` and the catch-ban / hear parts of ``updateCapacity`` for every
    enabled player (one compiled pass, :func:`_update_stamina_kernel`)."""
    _update_stamina_kernel(
        world.active, world.ptype, world.stamina, world.recovery, world.effort, world.capacity,
        world.hear_capacity_teammate, world.hear_capacity_opponent, world.catch_ban,
        params.t_effort_min, params.t_effort_max, params.t_stamina_inc_max,
        *params.consts("stamina", _stamina_consts))


def _stamina_consts(sp: Any) -> tuple:
    return (float(sp.stamina_max), float(sp.recover_dec_thr), float(sp.recover_min),
            float(sp.recover_dec), float(sp.effort_dec_thr), float(sp.effort_dec),
            float(sp.effort_inc_thr), float(sp.effort_inc), float(sp.stamina_capacity) >= 0.0,
            int(sp.hear_max), int(sp.hear_inc))


@njit(cache=True)
def _update_stamina_kernel(active, ptype, stamina, recovery, effort, capacity, hear_tm, hear_op,
                           catch_ban, t_effort_min, t_effort_max, t_stamina_inc_max, smax,
                           recover_dec_thr, rmin, recover_dec, effort_dec_thr, effort_dec,
                           effort_inc_thr, effort_inc, use_cap, hmax, hinc):  # pragma: no cover
    """``Player::updateStamina`` then ``updateCapacity`` (hear capacity, catch ban), player by
    player, in rcssserver's order of operations."""
    for s in range(active.shape[0]):
        if not active[s]:
            continue
        t = ptype[s]
        st = stamina[s]
        rec = recovery[s]
        eff = effort[s]
        if st <= recover_dec_thr * smax:
            if rec > rmin:
                rec = rec - recover_dec
            if rec < rmin:
                rec = rmin
        emin = t_effort_min[t]
        emax = t_effort_max[t]
        if st <= effort_dec_thr * smax:
            if eff > emin:
                eff = eff - effort_dec
            if eff < emin:
                eff = emin
        if st >= effort_inc_thr * smax and eff < emax:
            eff = _fmin(eff + effort_inc, emax)
        inc = _fmin(rec * t_stamina_inc_max[t], smax - st)
        cap = capacity[s]
        if use_cap and inc > cap:
            inc = cap
        st = _fmin(st + inc, smax)
        if use_cap:
            cap = _fmax(cap - inc, 0.0)
        stamina[s] = st
        recovery[s] = rec
        effort[s] = eff
        capacity[s] = cap
        hear_tm[s] = min(hear_tm[s] + hinc, hmax)
        hear_op[s] = min(hear_op[s] + hinc, hmax)
        if catch_ban[s] > 0:
            catch_ban[s] -= 1
