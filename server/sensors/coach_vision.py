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


def _angle(deg: float, version: float) -> str:
    """VisualSenderCoachV1 truncates (Rad2IDeg); from v7 it rounds half to even (rint)."""
    if version >= 7:
        return str(rint_int(deg))
    return str(int_cast(deg))


def _point_dir(world: World, slot: int, point_to_duration: int) -> str | None:
    if world.arm_timer[slot] >= point_to_duration:
        return None
    dx = world.arm_dest[slot, 0] - world.pos[slot, 0]
    dy = world.arm_dest[slot, 1] - world.pos[slot, 1]
    # rcssserver: Rad2IDegRound(normalize(arm_dir_rel + neck + body)) == the absolute direction.
    d = math.degrees(math.atan2(dy, dx))
    d = (d + 180.0) % 360.0 - 180.0
    return str(rint_int(d))


def _objects(world: World, version: float, look: bool, point_to_duration: int) -> list[str]:
    short = version >= 7
    parts = [
        f" ({'(g r)' if short else '(goal r)'} 52.5 0)",
        f" ({'(g l)' if short else '(goal l)'} -52.5 0)",
    ]
    b = world.ball_pos
    v = world.ball_vel
    parts.append(
        f" ({'(b)' if short else '(ball)'} {fmt(float(b[0]))} {fmt(float(b[1]))} "
        f"{fmt(float(v[0]))} {fmt(float(v[1]))})"
    )
    for slot in range(len(world.active)):
        if not world.active[slot]:
            continue
        p = world.pos[slot]
        pv = world.vel[slot]
        if short:
            text = (
                f" ({player_name(world, slot, version)} {fmt(float(p[0]))} {fmt(float(p[1]))} "
                f"{fmt(float(pv[0]))} {fmt(float(pv[1]))} {_angle(world.body[slot], version)} "
                f"{_angle(world.neck[slot], version)}"
            )
        else:  # SerializerCoachStdv1: the angles before the velocity
            text = (
                f" ({player_name(world, slot, version)} {fmt(float(p[0]))} {fmt(float(p[1]))} "
                f"{_angle(world.body[slot], version)} {_angle(world.neck[slot], version)} "
                f"{fmt(float(pv[0]))} {fmt(float(pv[1]))}"
            )
        # Which sender formats this: see_global uses the client's version; look uses one
        # version lower in rcssserver's class hierarchy (V13 looks like V8, V8 like V1).
        style = 1 if version < 8 else (8 if version < 13 else 13)
        if look:
            style = 1 if style < 13 else 8
        if style >= 8:
            pd = _point_dir(world, slot, point_to_duration)
            if pd is not None:
                text += " " + pd
            # rcssserver asks the Player, not its state bits: isTackling() is
            # tackle_cycles > 0, kicked() is kick_cycles >= 0.
            if world.tackle_cycles[slot] > 0:
                text += " t"
            elif style >= 13 and world.kick_cycles[slot] >= 0:
                text += " k"
            elif style >= 13 and version >= 14 and pd is None and world.foul_cycles[slot] > 0:
                text += " f"
            if style >= 13 and version >= 14:
                if world.card[slot] == CARD_RED:
                    text += " r"
                elif world.card[slot] == CARD_YELLOW:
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
