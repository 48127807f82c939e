"""What the trainer and online coaches see: ``see_global`` and the ``(ok look ...)`` reply.

Coaches see the whole field without noise. The format is rcssserver's VisualSenderCoach: goals,
ball, then every enabled player in slot order (left 1..11, right 1..11). Body and neck angles are
printed as integers: truncated before v7, rounded (``rint``) from v7. From v8 a
pointing player gets its pointing direction (rounded) after the neck, and a tackling player a
``t``; from v13 a kicking player ``k``; from v14 a charged foul ``f`` and cards ``y``/``r``.
Names follow the version: ``(p "Team" 3 goalie)`` and ``(b)`` from v7, ``(player Team 3)``
(no goalie mark) and ``(ball)`` before, when the angles also come before the velocity.
"""

from __future__ import annotations

import math

import numpy as np

from protocol.numfmt import fmt
from server.physics.compiled import njit
from server.physics.vecmath import int_cast, rint_int
from server.physics.world import (
    CARD_RED,
    CARD_YELLOW,
    NUM_SLOTS,
    SLOT_SIDE,
    SLOT_UNUM,
    World,
)

__all__ = ["see_global_message", "look_message", "player_name"]


def player_name(world: World, slot: int, version: float) -> str:
    team = world.team_names[int(SLOT_SIDE[slot])] or ""
    unum = int(SLOT_UNUM[slot])
    goalie = " goalie" if world.goalie[slot] else ""
    if version >= 7:
        return f'(p "{team}" {unum}{goalie})'
    return f"(player {team} {unum})"  # Player::name(): no goalie mark before v7


_NAMES: dict[tuple, list[str]] = {}


def _player_names(world: World, version: float) -> list[str]:
    """``player_name`` of every slot, kept per team names, goalies and naming style."""
    key = (tuple(world.team_names), world.goalie.tobytes(), version >= 7)
    hit = _NAMES.get(key)
    if hit is None:
        if len(_NAMES) > 256:
            _NAMES.clear()
        hit = _NAMES[key] = [player_name(world, s, version) for s in range(len(world.active))]
    return hit


def _angle(deg: float, version: float) -> str:
    """VisualSenderCoachV1 truncates (Rad2IDeg); from v7 it rounds half to even (rint)."""
    if version >= 7:
        return str(rint_int(deg))
    return str(int_cast(deg))


def _point_dir(ax: float, ay: float, px: float, py: float) -> str:
    dx = ax - px
    dy = ay - py
    # rcssserver: Rad2IDegRound(normalize(arm_dir_rel + neck + body)) == the absolute direction.
    d = math.degrees(math.atan2(dy, dx))
    d = (d + 180.0) % 360.0 - 180.0
    return str(rint_int(d))


def _objects(world: World, version: float, look: bool, point_to_duration: int) -> list[str]:
    """The objects' texts, from one table of the ball and the enabled players (see
    :func:`_table`): the coach's eye sends this every cycle, and reading the arrays field by
    field, or a dozen of them as lists, was most of it."""
    short = version >= 7
    table = _TABLE
    k = _table(world.active, world.ball_pos, world.ball_vel, world.pos, world.vel, world.body,
               world.neck, world.arm_timer, world.tackle_cycles, world.kick_cycles,
               world.foul_cycles, world.card, table)
    rows = table[:k + 1].tolist()
    bx, by, bvx, bvy = rows[0][1:5]
    parts = [
        f" ({'(g r)' if short else '(goal r)'} 52.5 0)",
        f" ({'(g l)' if short else '(goal l)'} -52.5 0)",
        f" ({'(b)' if short else '(ball)'} {fmt(bx)} {fmt(by)} {fmt(bvx)} {fmt(bvy)})",
    ]
    if not k:
        return parts
    # Which sender formats this: see_global uses the client's version; look uses one
    # version lower in rcssserver's class hierarchy (V13 looks like V8, V8 like V1).
    style = 1 if version < 8 else (8 if version < 13 else 13)
    if look:
        style = 1 if style < 13 else 8
    names = _player_names(world, version)
    for i in range(1, k + 1):
        s, x, y, vx, vy, body, neck, arm_timer, tackle, kick, foul, card, rb, rn = rows[i]
        slot = int(s)
        if short:
            # no NaN (x == x): C's %g and Python's agree, and one % is a quarter of four fmt
            if x == x and y == y and vx == vx and vy == vy:
                text = _PLAYER % (names[slot], x, y, vx, vy, rb, rn)
            else:
                text = f" ({names[slot]} {fmt(x)} {fmt(y)} {fmt(vx)} {fmt(vy)} {int(rb)} {int(rn)}"
        else:  # SerializerCoachStdv1: the angles before the velocity
            text = (
                f" ({names[slot]} {fmt(x)} {fmt(y)} "
                f"{_angle(body, version)} {_angle(neck, version)} "
                f"{fmt(vx)} {fmt(vy)}"
            )
        if style >= 8:
            pointing = arm_timer < point_to_duration
            if pointing:
                dest = world.arm_dest
                text += " " + _point_dir(dest.item(slot, 0), dest.item(slot, 1), x, y)
            # rcssserver asks the Player, not its state bits: isTackling() is
            # tackle_cycles > 0, kicked() is kick_cycles >= 0.
            if tackle > 0:
                text += " t"
            elif style >= 13 and kick >= 0:
                text += " k"
            elif style >= 13 and version >= 14 and not pointing and foul > 0:
                text += " f"
            if style >= 13 and version >= 14:
                if card == CARD_RED:
                    text += " r"
                elif card == CARD_YELLOW:
                    text += " y"
        parts.append(text + ")")
    return parts


_PLAYER = " (%s %g %g %g %g %d %d"
_TABLE = np.zeros((NUM_SLOTS + 1, 14))


@njit(cache=True)
def _table(active, ball_pos, ball_vel, pos, vel, body, neck, arm_timer, tackle, kick, foul, card,
           out):  # pragma: no cover
    """Row 0: the ball (x, y, vx, vy at columns 1-4); then per enabled player, in slot order:
    slot, x, y, vx, vy, body, neck, arm_timer, tackle_cycles, kick_cycles, foul_cycles, card,
    and body and neck as ``rint_int`` gives them (round half to even, INT_MIN for a
    non-finite or out-of-range angle). Returns the number of players. Why: one call and one
    ``tolist`` instead of a dozen array reads per cycle (each a Python call)."""
    out[0, 1] = ball_pos[0]
    out[0, 2] = ball_pos[1]
    out[0, 3] = ball_vel[0]
    out[0, 4] = ball_vel[1]
    k = 0
    for s in range(active.shape[0]):
        if not active[s]:
            continue
        k += 1
        r = out[k]
        r[0] = s
        r[1] = pos[s, 0]
        r[2] = pos[s, 1]
        r[3] = vel[s, 0]
        r[4] = vel[s, 1]
        r[5] = body[s]
        r[6] = neck[s]
        r[7] = arm_timer[s]
        r[8] = tackle[s]
        r[9] = kick[s]
        r[10] = foul[s]
        r[11] = card[s]
        r[12] = _rint(body[s])
        r[13] = _rint(neck[s])
    return k


@njit(cache=True, inline="always")
def _rint(v):  # pragma: no cover
    if v - v != 0.0:  # nan or inf
        return -2147483648.0
    r = np.rint(v)
    if -2147483648.0 <= r < 2147483648.0:
        return r
    return -2147483648.0


def warm_up() -> None:
    """Compile (or load from numba's cache) the table kernel before the server listens."""
    from server.physics.world import World

    see_global_message(World(), 19.0, 20)


def see_global_message(world: World, version: float, point_to_duration: int) -> str:
    """The coach visual of this cycle (``see_global`` from v7, ``see`` before)."""
    head = "(see_global " if version >= 7 else "(see "
    return head + str(world.time) + "".join(_objects(world, version, False, point_to_duration)) + ")"


def look_message(world: World, version: float, point_to_duration: int) -> str:
    """The reply to the trainer's ``(look)``."""
    return "(ok look " + str(world.time) + "".join(_objects(world, version, True, point_to_duration)) + ")"
