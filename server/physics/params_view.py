"""Parameters as the physics reads them: the server-param object plus per-player-type arrays.

The physics takes any object with rcssserver's server_param names as attributes (``sp.ball_decay``)
and a list of player types with the names of the ``player_type`` message (``player_decay``,
``kickable_margin``, ...).  Looking a type's value up for 22 players every step would be a Python
loop, so this bundle turns each type attribute into an array indexed by type id once.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

TEAM_SIZE = 11
NUM_SLOTS = 2 * TEAM_SIZE  # player slots: left 0-10, right 11-21 (world.py builds on them)


_TYPE_FIELDS = (
    "player_speed_max", "stamina_inc_max", "player_decay", "inertia_moment", "dash_power_rate",
    "player_size", "kickable_margin", "kick_rand", "extra_stamina", "effort_max", "effort_min",
    "kick_power_rate", "foul_detect_probability", "catchable_area_l_stretch",
)


class PhysicsParams:
    """``sp`` (server params) and ``types`` (player types by id), with ``t_<name>`` arrays."""

    def __init__(self, sp: Any, player_types: Sequence[Any]) -> None:
        self.sp = sp
        self.types = list(player_types)
        for name in _TYPE_FIELDS:
            setattr(self, "t_" + name,
                    np.array([float(getattr(t, name)) for t in self.types], dtype=np.float64))
        self.kickable_area = self.t_player_size + float(sp.ball_size) + self.t_kickable_margin
        # per-step scratch arrays of the compiled physics passes (reused, never read across steps)
        self.scratch_maxrnd = np.zeros(NUM_SLOTS)
        self.scratch_near = np.zeros(NUM_SLOTS, dtype=bool)
        self.scratch_u = np.zeros(4 * NUM_SLOTS)  # the step's uniform draws (cycle.py)
        self.scratch_order = np.zeros(NUM_SLOTS, dtype=np.int64)  # a serving order (cycle.py)
        self.scratch_omega = np.zeros(NUM_SLOTS)
        self.scratch_rand = np.zeros(NUM_SLOTS)
        self.scratch_kind = np.zeros(NUM_SLOTS, dtype=np.int64)
        self.scratch_counts = np.zeros(16, dtype=np.int64)
        self.scratch_hits = np.zeros(NUM_SLOTS, dtype=np.int64)
        self.scratch_pi = np.zeros(NUM_SLOTS * (NUM_SLOTS - 1) // 2, dtype=np.int64)
        self.scratch_pj = np.zeros(NUM_SLOTS * (NUM_SLOTS - 1) // 2, dtype=np.int64)
        # the scalar arguments each compiled pass takes, read off ``sp`` once (see consts)
        self._consts: dict[str, tuple] = {}

    def consts(self, name: str, build: Any) -> tuple:
        """The scalar parameters one compiled pass takes, as ``build(sp)`` made them the first
        time. Why: a step read some forty server parameters through ``float(getattr(...))``
        every cycle, which at one player cost more than several of the passes themselves.
        Like the type arrays, they are read once: a changed parameter needs a new bundle."""
        hit = self._consts.get(name)
        if hit is None:
            hit = self._consts[name] = tuple(build(self.sp))
        return hit

    def get(self, name: str, default: Any) -> Any:
        """A server parameter that older parameter tables may lack."""
        return getattr(self.sp, name, default)


def team_noise(sp: Any) -> tuple[bool, float, float]:
    """(team_actuator_noise, the left and right teams' player_rand factors): the factors are
    prand_factor_l/r with team_actuator_noise on, 1 without."""
    tan = bool(int(getattr(sp, "team_actuator_noise", 0)))
    return (tan, float(sp.prand_factor_l) if tan else 1.0, float(sp.prand_factor_r) if tan else 1.0)


def slowness_on_top(sp: Any) -> tuple[float, float]:
    """slowness_on_top_for_left_team / _right_team (1 where the parameter table has none)."""
    return (float(getattr(sp, "slowness_on_top_for_left_team", 1.0)),
            float(getattr(sp, "slowness_on_top_for_right_team", 1.0)))


_last: list[Any] = [None, None, None]


def ensure_params(params: Any, player_types: Sequence[Any] | None = None,
                  world: Any = None) -> PhysicsParams:
    """Accept a ready PhysicsParams, or build one from (server params, player types); the last
    one built is reused while the caller passes the same two objects (a server passes them
    every step).  Changing a parameter in place needs a new PhysicsParams.  With no params
    at all, the world's own (``world.params``, set by ``new_world``) are used."""
    if isinstance(params, PhysicsParams):
        return params
    if params is None:
        if world is not None and isinstance(getattr(world, "params", None), PhysicsParams):
            return world.params
        raise TypeError("no physics parameters: pass them or build the world with new_world")
    if player_types is None:
        raise TypeError("player types are needed with a bare server-param object")
    if _last[0] is params and _last[1] is player_types:
        return _last[2]
    built = PhysicsParams(params, player_types)
    _last[:] = [params, player_types, built]
    return built
