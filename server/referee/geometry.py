"""Geometry, play-mode names and match-length helpers every referee shares (rcssserver's
``Referee`` base class statics and ``Stadium`` helpers), so no referee module needs another."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from server.physics.modes import PENALTY_SHOOT_OUT_MODES
from server.physics.world import (
    LEFT,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RIGHT,
)

PITCH_MARGIN = 5.0
PENALTY_AREA_LENGTH = 16.5
PENALTY_AREA_WIDTH = 40.32
GOAL_AREA_LENGTH = 5.5
GOAL_AREA_WIDTH = 18.32
KICK_OFF_CLEAR_DISTANCE = 9.15  # CENTER_CIRCLE_R
EPS = 1.0e-10
CLEAR_PLAYER_TIME = 5
NEUTRAL = None

Pos = tuple[float, float]


def sign(side: int | None) -> int:
    """rcssserver's Side value: LEFT +1, RIGHT -1, NEUTRAL 0."""
    return 0 if side is None else (1 if side == LEFT else -1)


def opp(side: int | None) -> int | None:
    return None if side is None else 1 - side


def mode_of(base: str, side: int) -> str:
    """``mode_of("free_kick", LEFT)`` -> ``"free_kick_l"``."""
    return f"{base}_{'l' if side == LEFT else 'r'}"


def side_of_mode(mode: str) -> int | None:
    if mode.endswith("_l"):
        return LEFT
    if mode.endswith("_r"):
        return RIGHT
    return None


# ------------------------------------------------------------------ areas (RArea / CArea)

class RArea:
    """rcssserver's axis-aligned rectangle (top is the smaller y)."""

    __slots__ = ("left", "right", "top", "bottom")

    def __init__(self, left: float, right: float, top: float, bottom: float) -> None:
        self.left, self.right, self.top, self.bottom = left, right, top, bottom

    @classmethod
    def centred(cls, cx: float, cy: float, sx: float, sy: float) -> RArea:
        return cls(cx - sx * 0.5, cx + sx * 0.5, cy - sy * 0.5, cy + sy * 0.5)

    def contains(self, p: Pos) -> bool:
        return self.left <= p[0] <= self.right and self.top <= p[1] <= self.bottom

    def nearest_h_edge(self, p: Pos) -> Pos:
        return (min(max(p[0], self.left), self.right),
                self.top if abs(p[1] - self.top) < abs(p[1] - self.bottom) else self.bottom)

    def nearest_v_edge(self, p: Pos) -> Pos:
        return (self.left if abs(p[0] - self.left) < abs(p[0] - self.right) else self.right,
                min(max(p[1], self.top), self.bottom))

    def nearest_edge(self, p: Pos) -> Pos:
        if (min(abs(p[0] - self.left), abs(p[0] - self.right))
                < min(abs(p[1] - self.top), abs(p[1] - self.bottom))):
            return self.nearest_v_edge(p)
        return self.nearest_h_edge(p)

    def randomize(self, rng: np.random.Generator) -> Pos:
        """drand(left, right), drand(bottom, top): uniform between the bounds, either order."""
        u, v = rng.random(2)
        return (self.left + (self.right - self.left) * float(u),
                self.bottom + (self.top - self.bottom) * float(v))


def circle_contains(c: Pos, r: float, p: Pos) -> bool:
    return math.hypot(p[0] - c[0], p[1] - c[1]) <= r


def circle_nearest_edge(c: Pos, r: float, p: Pos) -> Pos:
    dx, dy = p[0] - c[0], p[1] - c[1]
    if dx == 0.0 and dy == 0.0:
        dx, dy = EPS, EPS
    n = math.hypot(dx, dy)
    return (c[0] + dx * r / n, c[1] + dy * r / n)


# ------------------------------------------------------------------ static geometry

def truncate_to_pitch(p: Pos) -> Pos:
    return (min(max(p[0], -PITCH_LENGTH * 0.5), PITCH_LENGTH * 0.5),
            min(max(p[1], -PITCH_WIDTH * 0.5), PITCH_WIDTH * 0.5))


def move_out_of_penalty(side: int | None, p: Pos) -> Pos:
    x, y = p
    if side != RIGHT:
        if x <= -PITCH_LENGTH * 0.5 + PENALTY_AREA_LENGTH and abs(y) <= PENALTY_AREA_WIDTH * 0.5:
            x = -PITCH_LENGTH * 0.5 + PENALTY_AREA_LENGTH + EPS
            y = PENALTY_AREA_WIDTH * 0.5 + EPS if y > 0 else -PENALTY_AREA_WIDTH * 0.5 - EPS
    if side != LEFT:
        if x >= PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH and abs(y) <= PENALTY_AREA_WIDTH * 0.5:
            x = PITCH_LENGTH * 0.5 - PENALTY_AREA_LENGTH - EPS
            y = PENALTY_AREA_WIDTH * 0.5 + EPS if y > 0 else -PENALTY_AREA_WIDTH * 0.5 - EPS
    return (x, y)


def move_out_of_goal_area(side: int | None, p: Pos) -> Pos:
    x, y = p
    if side != RIGHT:
        if x <= -PITCH_LENGTH * 0.5 + GOAL_AREA_LENGTH and abs(y) <= GOAL_AREA_WIDTH * 0.5:
            x = -PITCH_LENGTH * 0.5 + GOAL_AREA_LENGTH + EPS
    if side != LEFT:
        if x >= PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH and abs(y) <= GOAL_AREA_WIDTH * 0.5:
            x = PITCH_LENGTH * 0.5 - GOAL_AREA_LENGTH - EPS
    return (x, y)


def in_penalty_area(side: int | None, p: Pos, ball_size: float) -> bool:
    """Referee::inPenaltyArea: the ball counts when at least partly inside (ball size added)."""
    sx, sy = PENALTY_AREA_LENGTH + ball_size * 2, PENALTY_AREA_WIDTH + ball_size * 2
    if side != RIGHT and RArea.centred(-PITCH_LENGTH / 2 + PENALTY_AREA_LENGTH / 2.0, 0.0,
                                       sx, sy).contains(p):
        return True
    return side != LEFT and RArea.centred(PITCH_LENGTH / 2 - PENALTY_AREA_LENGTH / 2.0, 0.0,
                                          sx, sy).contains(p)


def is_penalty_shoot_out(mode: str) -> bool:
    return mode in PENALTY_SHOOT_OUT_MODES


def _time_scaler(sp: Any) -> float:
    value = 1000.0 / (float(sp.simulator_step) / float(sp.slow_down_factor))
    return value if value != 0.0 else EPS


def half_time_cycles(sp: Any) -> int:
    """ServerParam::halfTime(): ``half_time`` seconds as cycles (3000 by default)."""
    return int(int(sp.half_time) * _time_scaler(sp) + 0.5)


def extra_half_time_cycles(sp: Any) -> int:
    return int(int(sp.extra_half_time) * _time_scaler(sp) + 0.5)
