"""rcssserver 19's FoulRef: fouls in tackles, cards."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from server.physics.kick import kickable
from server.physics.world import (
    FOUL_CHARGED,
    LEFT,
    RIGHT,
)
from server.referee.geometry import (
    NEUTRAL,
    in_penalty_area,
    is_penalty_shoot_out,
    mode_of,
    move_out_of_goal_area,
    move_out_of_penalty,
    truncate_to_pitch,
)
from server.referee.rule import (
    Rule,
    side,
)

if TYPE_CHECKING:
    from server.referee.referee import Referee


class FoulRef(Rule):
    """Tackles that charge a dashing ball holder (or intentional fouls): foul_charge, yellow and
    red cards; the free kick (indirect inside the penalty area) 30 cycles later."""

    def __init__(self, ref: Referee) -> None:
        super().__init__(ref)
        self.after_foul_time = 0

    def tackle_taken(self, slot: int, accel_r: float, foul: bool) -> None:
        if is_penalty_shoot_out(self.mode) or getattr(self.sp, "keepaway", False):
            return
        charge, yellow, red = self._check_foul(slot, foul)
        if red:
            self._call_foul(slot)
            self.ref.red_card(slot)
        elif yellow:
            self._call_foul(slot)
            self.ref.yellow_card(slot)
        elif charge:
            self._call_foul(slot)

    def _check_foul(self, tackler: int, foul: bool) -> tuple[bool, bool, bool]:
        """Referee::checkFoul (Bernoulli draws from the seeded generator)."""
        ref = self.ref
        w = ref.world
        rng = ref.host.rng
        params = ref.host.pparams
        p_detect = float(params.t_foul_detect_probability[int(w.ptype[tackler])])
        p_red = float(self.sp.red_card_probability)
        tx, ty = ref.pos(tackler)
        bx, by = ref.ball()
        ball_dist2 = (bx - tx) ** 2 + (by - ty) ** 2
        ball_angle = 0.0 if (bx == tx and by == ty) else math.atan2(by - ty, bx - tx)
        charge = yellow = red = False
        for s in ref.enabled_slots():
            if side(s) == side(tackler):
                continue
            if not bool(kickable(w, params, np.array([s]))[0]):
                continue
            pre_check = False
            if foul:
                w.foul_cycles[s] = int(self.sp.foul_cycles)
                w.state[s] |= FOUL_CHARGED
                if rng.random() < p_detect:
                    pre_check = charge = True
            if w.dash_cycles[s] < 0:
                continue  # not dashing
            rx, ry = ref.pos(s)[0] - tx, ref.pos(s)[1] - ty
            if rx * rx + ry * ry > ball_dist2:
                continue
            c, si = math.cos(-ball_angle), math.sin(-ball_angle)
            rx, ry = rx * c - ry * si, rx * si + ry * c
            if rx < 0.0 or abs(ry) > ref.size(s) + ref.size(tackler):
                continue
            body_diff = abs((math.radians(float(w.body[s])) - ball_angle + math.pi)
                            % (2 * math.pi) - math.pi)
            if body_diff > math.pi * 0.5:
                continue
            if foul:
                if pre_check:
                    yellow = True
                    if rng.random() < p_red:
                        yellow, red = False, True
            elif rng.random() < p_detect:
                charge = True
                if rng.random() < p_red:
                    yellow = True
        return charge, yellow, red

    def analyse(self) -> None:
        pm = self.mode
        if is_penalty_shoot_out(pm) or pm not in ("foul_charge_l", "foul_push_l",
                                                  "foul_charge_r", "foul_push_r"):
            return
        fault = LEFT if pm.endswith("_l") else RIGHT
        indirect = in_penalty_area(fault, self.ref.ball(), float(self.sp.ball_size))
        self._after_stoppage("after_foul_time", fault,
                             mode_of("indirect_free_kick" if indirect else "free_kick",
                                     1 - fault))

    def play_mode_change(self, mode: str) -> None:
        if mode in ("foul_charge_l", "foul_charge_r", "foul_push_l", "foul_push_r"):
            self.after_foul_time = 0

    def _call_foul(self, tackler: int) -> None:
        ref = self.ref
        pos = move_out_of_goal_area(NEUTRAL, truncate_to_pitch(ref.pos(tackler)))
        ref.clear_ball_catcher()
        s = side(tackler)
        pos = move_out_of_penalty(1 - s, pos)
        ref.place_ball(mode_of("foul_charge", s), 1 - s, pos)
        ref.world.foul_count[tackler] += 1
        self.after_foul_time = 0
