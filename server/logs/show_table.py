"""The table a monitor show is printed from: every field of every slot, one row per slot.

``server.logs.monitor.show_body`` prints the show records of serializer v3, v4 and v5 from
it. One compiled pass fills it and quantises what rcssserver quantises (positions,
velocities, arm and focus points to 0.0001, body and neck to 0.001), so a cycle's show costs
one call where ``numpy.column_stack`` over thirty arrays, a type conversion and the
quantisation of the printed rows cost some forty, each a Python call in the server's cycle.
Every value is exact in a double; the quantisation is numpy's (``rint(v / q) * q``, halves to
even), operation by operation.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from server.physics.compiled import njit

# the columns, one row per slot
POS, VEL, BODY, NECK, ARM, FD, FA = 0, 2, 4, 5, 6, 8, 9
PTYPE, STATE, ARM_ON, WIDTH, SYNCH, HIGH = 10, 11, 12, 13, 14, 15
STAMINA, EFFORT, RECOVERY, CAPACITY, TARGET, ACTIVE, COUNTS = 16, 17, 18, 19, 20, 21, 22
N_COUNTS_V4 = 11  # kick dash turn catch move turn_neck change_view say tackle arm focus
N_COUNTS_V5 = 12  # and change_focus

_TABLES: dict[int, np.ndarray] = {}


def show_table(w: Any, version: int, point_to_duration: int) -> np.ndarray:
    """The table of world ``w`` for a text show of ``version`` (3-5), quantised. The array
    is reused from cycle to cycle: read it before the next call."""
    n = N_COUNTS_V5 if version >= 5 else N_COUNTS_V4
    out = _TABLES.get(n)
    if out is None:
        out = _TABLES[n] = np.zeros((w.pos.shape[0], COUNTS + n))
    _fill(w.pos, w.vel, w.body, w.neck, w.arm_dest, w.focus_dist, w.focus_dir, w.ptype,
          w.shown_state, w.arm_timer, point_to_duration, w.view_width, w.synch_see,
          w.view_quality, w.stamina, w.effort, w.recovery, w.capacity, w.focus_target, w.active,
          w.kick_count, w.dash_count, w.turn_count, w.catch_count, w.move_count,
          w.turn_neck_count, w.change_view_count, w.say_count, w.tackle_count, w.arm_count,
          w.focus_count, w.change_focus_count, n == N_COUNTS_V5, out)
    return out


@njit(cache=True, inline="always")
def _q(v, prec):  # pragma: no cover
    return np.rint(v / prec) * prec


@njit(cache=True)
def _fill(pos, vel, body, neck, arm_dest, focus_dist, focus_dir, ptype, state, arm_timer,
          point_to_duration, view_width, synch_see, view_quality, stamina, effort, recovery,
          capacity, focus_target, active, kick, dash, turn, catch, move, turn_neck, change_view,
          say, tackle, arm, focus, change_focus, with_change_focus, out):  # pragma: no cover
    for s in range(pos.shape[0]):
        r = out[s]
        r[POS] = _q(pos[s, 0], 0.0001)
        r[POS + 1] = _q(pos[s, 1], 0.0001)
        r[VEL] = _q(vel[s, 0], 0.0001)
        r[VEL + 1] = _q(vel[s, 1], 0.0001)
        r[BODY] = _q(body[s], 0.001)
        r[NECK] = _q(neck[s], 0.001)
        r[ARM] = _q(arm_dest[s, 0], 0.0001)
        r[ARM + 1] = _q(arm_dest[s, 1], 0.0001)
        r[FD] = _q(focus_dist[s], 0.0001)
        r[FA] = _q(focus_dir[s], 0.0001)
        r[PTYPE] = ptype[s]
        r[STATE] = state[s]
        r[ARM_ON] = 1.0 if arm_timer[s] < point_to_duration else 0.0
        r[WIDTH] = view_width[s]
        r[SYNCH] = 1.0 if synch_see[s] else 0.0
        r[HIGH] = view_quality[s]
        r[STAMINA] = stamina[s]
        r[EFFORT] = effort[s]
        r[RECOVERY] = recovery[s]
        r[CAPACITY] = capacity[s]
        r[TARGET] = focus_target[s]
        r[ACTIVE] = 1.0 if active[s] else 0.0
        c = COUNTS
        r[c] = kick[s]
        r[c + 1] = dash[s]
        r[c + 2] = turn[s]
        r[c + 3] = catch[s]
        r[c + 4] = move[s]
        r[c + 5] = turn_neck[s]
        r[c + 6] = change_view[s]
        r[c + 7] = say[s]
        r[c + 8] = tackle[s]
        r[c + 9] = arm[s]
        r[c + 10] = focus[s]
        if with_change_focus:
            r[c + 11] = change_focus[s]


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel before the server listens."""
    from server.physics.world import World

    show_table(World(), 5, 20)
