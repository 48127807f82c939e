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
from server.physics.vecmath import INT_INDEFINITE, int_cast, rint_int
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


_INDEFINITE = str(INT_INDEFINITE)


def _rint_texts(values: list[float]) -> list[str]:
    """``_angle(v, version >= 7)`` of each value in one call: ``round`` is rint (half to
    even) and exact for a float, so a finite angle in int's range is ``str(round(v))``;
    anything else is x86's INT_MIN, as :func:`rint_int` says. Why: six function calls per
    player in the trainer's see_global, every cycle."""
    out = []
    for v in values:
        if v - v == 0.0:  # finite: nan - nan and inf - inf are nan
            n = round(v)
            out.append(str(n) if -0x80000000 <= n < 0x80000000 else _INDEFINITE)
        else:
            out.append(_INDEFINITE)
    return out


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
    rows = _rows(world, slots)
    # Which sender formats this: see_global uses the client's version; look uses one
    # version lower in rcssserver's class hierarchy (V13 looks like V8, V8 like V1).
    style = 1 if version < 8 else (8 if version < 13 else 13)
    if look:
        style = 1 if style < 13 else 8
    names = _player_names(world, version)
    if short:  # from v7 the angles are rounded: all of them in one pass (see _rint_texts)
        body_t = _rint_texts([r[4] for r in rows])
        neck_t = _rint_texts([r[5] for r in rows])
    for i, slot in enumerate(slots):
        x, y, vx, vy, body, neck, arm_timer, tackle, kick, foul, card = rows[i]
        if short:
            # no NaN (x == x): C's %g and Python's agree, and one % is a quarter of four fmt
            nums = (_G4 % (x, y, vx, vy) if x == x and y == y and vx == vx and vy == vy
                    else f"{fmt(x)} {fmt(y)} {fmt(vx)} {fmt(vy)}")
            text = f" ({names[slot]} {nums} {body_t[i]} {neck_t[i]}"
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


def _rows(world: World, slots: list[int]) -> list[tuple]:
    """(x, y, vx, vy, body, neck, arm_timer, tackle, kick, foul, card) of each slot, as Python
    numbers. Why two ways: ``tolist`` converts all 22 slots of a dozen arrays (9 us), which
    for the few players of a training run costs three times reading theirs one by one."""
    w = world
    pos, vel, body, neck = w.pos, w.vel, w.body, w.neck
    arm, tackle, kick, foul, card = w.arm_timer, w.tackle_cycles, w.kick_cycles, w.foul_cycles, w.card
    if len(slots) <= 6:
        return [(pos.item(s, 0), pos.item(s, 1), vel.item(s, 0), vel.item(s, 1), body.item(s),
                 neck.item(s), arm.item(s), tackle.item(s), kick.item(s), foul.item(s),
                 card.item(s)) for s in slots]
    p, v, b, n = pos.tolist(), vel.tolist(), body.tolist(), neck.tolist()
    a, t, k, f, c = arm.tolist(), tackle.tolist(), kick.tolist(), foul.tolist(), card.tolist()
    return [(p[s][0], p[s][1], v[s][0], v[s][1], b[s], n[s], a[s], t[s], k[s], f[s], c[s])
            for s in slots]


def see_global_message(world: World, version: float, point_to_duration: int) -> str:
    """The coach visual of this cycle (``see_global`` from v7, ``see`` before)."""
    head = "(see_global " if version >= 7 else "(see "
    return head + str(world.time) + "".join(_objects(world, version, False, point_to_duration)) + ")"


def look_message(world: World, version: float, point_to_duration: int) -> str:
    """The reply to the trainer's ``(look)``."""
    return "(ok look " + str(world.time) + "".join(_objects(world, version, True, point_to_duration)) + ")"
