"""``fullstate``: the whole world, sent with sense_body when server::fullstate_l / _r is on.

Layouts by protocol version (rcssserver's FullStateSenderPlayerV5/V8/V13/V18 and the
serializers' FS* methods):

* v5-v7: ``(fullstate T (pmode M) (vmode Q W) (score L R) (ball x y vx vy) (l_1 x y vx vy body
  neck stamina effort recovery) ...)`` with positions quantised to 0.001 (a float step, as the
  C++ code has it) and rcssserver's score bug (left shows the right team's points, right 0);
* v8-v12: the listener's own counts and arm, the score as (our opp), ``((b) ...)``,
  ``((p l 1 TYPE|g) x y vx vy body neck [arm_dist arm_dir] (stamina s e r))``;
* v13: stamina capacity and the t/k state; v14-v17: ``g`` and the type, foul ``f`` and cards
  ``y``/``r``; v18-v19: change_focus count and each player's ``(focus_point d dir)``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from protocol.sensor_formats import fullstate_format
from server.physics.vecmath import rint_int

__all__ = ["fullstate_message"]

RAD2DEG = 180.0 / math.pi
DEG2RAD = math.pi / 180.0
_G = "%g"
_F001 = float(np.float32(0.001))  # ``const float quantize_step = .001`` promoted to double


def _q(v: float, step: float) -> float:
    return round(v / step) * step


def _view(world: Any, s: int) -> str:
    q = "high" if world.view_quality[s] else "low"
    return f" (vmode {q} {('narrow', 'normal', 'wide')[int(world.view_width[s])]})"


def _pmode(world: Any) -> str:
    pm = world.play_mode
    if pm in ("free_kick_l", "free_kick_r") and int(getattr(world, "ball_catcher", -1)) >= 0:
        return f" (pmode goalie_catch_ball_{pm[-1]})"
    return f" (pmode {pm})"


def _rel_arm(world: Any, s: int, duration: int) -> tuple[float, float] | None:
    """The arm's target relative to position and body+neck (Arm::getRelDest), if pointing."""
    if int(world.arm_timer[s]) >= duration:
        return None
    orient = float(world.body[s]) * DEG2RAD + float(world.neck[s]) * DEG2RAD
    rx = float(world.arm_dest[s, 0] - world.pos[s, 0])
    ry = float(world.arm_dest[s, 1] - world.pos[s, 1])
    c, sn = math.cos(-orient), math.sin(-orient)
    return rx * c - ry * sn, rx * sn + ry * c


def _state_marks(world: Any, p: int, cards: bool) -> str:
    out = ""
    if int(world.tackle_cycles[p]) > 0:
        out = " t"
    elif int(world.kick_cycles[p]) >= 0:
        out = " k"
    elif cards and int(world.foul_cycles[p]) > 0:
        out = " f"
    if cards:
        card = int(world.card[p])
        if card >= 2:
            out += " r"
        elif card == 1:
            out += " y"
    return out


def fullstate_message(world: Any, slot: int, version: float, sp: Any = None,
                      order: list[int] | None = None) -> str:
    """The fullstate message for the player in ``slot`` (empty before v5: none is sent)."""
    fmt = fullstate_format(float(version))
    if fmt.layout == 0:
        return ""
    w = world
    s = slot
    duration = int(getattr(sp, "point_to_duration", 20)) if sp is not None else 20
    ban = int(getattr(sp, "point_to_ban", 5)) if sp is not None else 5
    players = [p for p in (order if order is not None else range(len(w.active))) if w.active[p]]
    parts = [f"(fullstate {int(w.time)}", _pmode(w), _view(w, s)]
    names = w.team_names
    left = int(w.score[0]) if names[0] else 0
    right = int(w.score[1]) if names[1] else 0

    if fmt.layout == 5:
        # rcssserver's sendScore tests the left team twice and so reports (right, 0)
        parts.append(f" (score {int(w.score[1]) if names[0] else 0} 0)")
        bx, by = (float(v) for v in w.ball_pos)
        bvx, bvy = (float(v) for v in w.ball_vel)
        parts.append(" (ball " + " ".join(_G % _q(v, _F001) for v in (bx, by, bvx, bvy)) + ")")
        for p in players:
            side = "lr"[p // 11]
            vals = (float(w.pos[p, 0]), float(w.pos[p, 1]), float(w.vel[p, 0]), float(w.vel[p, 1]),
                    float(w.body[p]) * DEG2RAD * RAD2DEG, float(w.neck[p]) * DEG2RAD * RAD2DEG)
            nums = " ".join(_G % _q(v, _F001) for v in vals)
            parts.append(f" ({side}_{p % 11 + 1} {nums} {int(float(w.stamina[p]))} "
                         f"{_G % _q(float(w.effort[p]), 0.0001)} {_G % _q(float(w.recovery[p]), 0.0001)})")
        parts.append(")")
        return "".join(parts)

    # v8+: own counts and arm
    counts = [w.kick_count[s], w.dash_count[s], w.turn_count[s], w.catch_count[s], w.move_count[s],
              w.turn_neck_count[s], w.change_view_count[s], w.say_count[s]]
    if fmt.layout >= 18:
        counts.append(w.change_focus_count[s])
    parts.append(" (count " + " ".join(str(int(c)) for c in counts) + ")")
    rel = _rel_arm(w, s, duration) or (0.0, 0.0)
    timer = int(w.arm_timer[s])
    movable = 0 if timer >= ban else ban - timer
    expires = duration - timer if timer < duration else 0
    mag = math.sqrt(rel[0] ** 2 + rel[1] ** 2)
    head = 0.0 if rel == (0.0, 0.0) else math.atan2(rel[1], rel[0])
    parts.append(f" (arm (movable {movable}) (expires {expires}) (target {_G % mag} "
                 f"{rint_int(head * RAD2DEG)}) (count {int(w.arm_count[s])}))")
    if s // 11 == 1:
        left, right = right, left
    parts.append(f" (score {left} {right})")
    parts.append(" ((b) " + " ".join(_G % float(v) for v in (*w.ball_pos, *w.ball_vel)) + ")")
    for p in players:
        side = "lr"[p // 11]
        head_s = f" ((p {side} {p % 11 + 1}"
        if fmt.layout >= 13 and version >= 14:
            head_s += (" g" if w.goalie[p] else "") + f" {int(w.ptype[p])})"
        else:
            head_s += " g)" if w.goalie[p] else f" {int(w.ptype[p])})"
        nums = (float(w.pos[p, 0]), float(w.pos[p, 1]), float(w.vel[p, 0]), float(w.vel[p, 1]),
                float(w.body[p]) * DEG2RAD * RAD2DEG, float(w.neck[p]) * DEG2RAD * RAD2DEG)
        item = [head_s, " ", " ".join(_G % v for v in nums)]
        arm = _rel_arm(w, p, duration)
        if arm is not None:
            amag = math.sqrt(arm[0] ** 2 + arm[1] ** 2)
            ahead = 0.0 if arm == (0.0, 0.0) else math.atan2(arm[1], arm[0])
            item.append(f" {_G % amag} {_G % ahead}")
        if fmt.layout >= 18:
            fd = float(w.focus_dir[p]) * DEG2RAD * RAD2DEG
            item.append(f" (focus_point {_G % float(w.focus_dist[p])} {_G % fd})")
        st = [_G % float(w.stamina[p]), _G % float(w.effort[p]), _G % float(w.recovery[p])]
        if fmt.layout >= 13:
            st.append(_G % float(w.capacity[p]))
        item.append(" (stamina " + " ".join(st) + ")")
        if fmt.layout >= 13:
            item.append(_state_marks(w, p, fmt.card_markers))
        item.append(")")
        parts.append("".join(item))
    parts.append(")")
    return "".join(parts)
