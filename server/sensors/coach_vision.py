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

from protocol.numfmt import fmt
from server.physics.vecmath import int_cast, rint_int
from server.physics.world import (
    CARD_RED,
    CARD_YELLOW,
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


_G4 = "%g %g %g %g"


def _point_dir(ax: float, ay: float, px: float, py: float) -> str:
    dx = ax - px
    dy = ay - py
    # rcssserver: Rad2IDegRound(normalize(arm_dir_rel + neck + body)) == the absolute direction.
    d = math.degrees(math.atan2(dy, dx))
    d = (d + 180.0) % 360.0 - 180.0
    return str(rint_int(d))


def _objects(world: World, version: float, look: bool, point_to_duration: int) -> list[str]:
    """The objects' texts. Every array is read once as a list: the coach's eye sends this
    every cycle, and element-wise numpy indexing (a dozen reads per player) was most of it."""
    short = version >= 7
    b = world.ball_pos.tolist()
    v = world.ball_vel.tolist()
    parts = [
        f" ({'(g r)' if short else '(goal r)'} 52.5 0)",
        f" ({'(g l)' if short else '(goal l)'} -52.5 0)",
        f" ({'(b)' if short else '(ball)'} {fmt(b[0])} {fmt(b[1])} {fmt(v[0])} {fmt(v[1])})",
    ]
    slots = world.active.nonzero()[0].tolist()
    if not slots:
        return parts
    pos, vel = world.pos.tolist(), world.vel.tolist()
    body, neck = world.body.tolist(), world.neck.tolist()
    arm_timer, arm_dest = world.arm_timer.tolist(), world.arm_dest.tolist()
    tackle, kick = world.tackle_cycles.tolist(), world.kick_cycles.tolist()
    foul, card = world.foul_cycles.tolist(), world.card.tolist()
    # Which sender formats this: see_global uses the client's version; look uses one
    # version lower in rcssserver's class hierarchy (V13 looks like V8, V8 like V1).
    style = 1 if version < 8 else (8 if version < 13 else 13)
    if look:
        style = 1 if style < 13 else 8
    names = _player_names(world, version)
    for slot in slots:
        p = pos[slot]
        pv = vel[slot]
        if short:
            x, y, vx, vy = p[0], p[1], pv[0], pv[1]
            # no NaN (x == x): C's %g and Python's agree, and one % is a quarter of four fmt
            nums = (_G4 % (x, y, vx, vy) if x == x and y == y and vx == vx and vy == vy
                    else f"{fmt(x)} {fmt(y)} {fmt(vx)} {fmt(vy)}")
            text = (
                f" ({names[slot]} {nums} {_angle(body[slot], version)} "
                f"{_angle(neck[slot], version)}"
            )
        else:  # SerializerCoachStdv1: the angles before the velocity
            text = (
                f" ({names[slot]} {fmt(p[0])} {fmt(p[1])} "
                f"{_angle(body[slot], version)} {_angle(neck[slot], version)} "
                f"{fmt(pv[0])} {fmt(pv[1])}"
            )
        if style >= 8:
            pointing = arm_timer[slot] < point_to_duration
            if pointing:
                text += " " + _point_dir(arm_dest[slot][0], arm_dest[slot][1], p[0], p[1])
            # rcssserver asks the Player, not its state bits: isTackling() is
            # tackle_cycles > 0, kicked() is kick_cycles >= 0.
            if tackle[slot] > 0:
                text += " t"
            elif style >= 13 and kick[slot] >= 0:
                text += " k"
            elif style >= 13 and version >= 14 and not pointing and foul[slot] > 0:
                text += " f"
            if style >= 13 and version >= 14:
                if card[slot] == CARD_RED:
                    text += " r"
                elif card[slot] == CARD_YELLOW:
                    text += " y"
        parts.append(text + ")")
    return parts


def see_global_message(world: World, version: float, point_to_duration: int) -> str:
    """The coach visual of this cycle (``see_global`` from v7, ``see`` before)."""
    head = "(see_global " if version >= 7 else "(see "
    return head + str(world.time) + "".join(_objects(world, version, False, point_to_duration)) + ")"


def look_message(world: World, version: float, point_to_duration: int) -> str:
    """The reply to the trainer's ``(look)``."""
    return "(ok look " + str(world.time) + "".join(_objects(world, version, True, point_to_duration)) + ")"
