"""``sense_body``: a player's own state, in the field order of its protocol version.

rcssserver's BodySenderPlayerV1..V18 each append a field; here the version's field list comes
from ``protocol.sensor_formats.SENSE_BODY_FIELDS`` and is compiled once per version into a
byte template that compiled code (sense_body_render, below) fills for all players at once.
Clients such as Pyrus2D parse this message by token position, so order and single spaces
matter as much as the numbers.

The renderer: a version's message is a byte template in which placeholder bytes name a field:
``1 i`` prints field ``i`` as ``%g``, ``2 i`` as ``%d``, ``3 i`` as one of the field's words
(view quality and width, attentionto target, collisions, card). Field values follow
BodySenderPlayerV1..V18: speed quantised to 0.01, its direction and the head angle truncated to
degrees, the arm target rounded to 0.1.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from protocol.sensor_formats import (
    SPEED_DIR_VERSION,
    STAMINA_CAPACITY_VERSION,
    sense_body_fields,
)
from server.physics.compiled import njit
from server.sensors.see_kernel import deg_to_rad, heading, normalize_angle
from server.sensors.see_numtext import write_g, write_int, write_uint

# numba caches a compiled kernel per source file, with see_numtext's writers compiled into it:
# a change there (write_g printing inf, no longer looping for ever) must touch this file too.

# every value a sense_body can carry, in one fixed order; a version's template picks some
_FULL = (
    "time", "quality", "width", "stamina", "effort", "capacity", "speed", "speed_dir",
    "head_angle", "kick", "dash", "turn", "say", "turn_neck", "catch", "move", "change_view",
    "change_focus", "arm_movable", "arm_expires", "arm_dist", "arm_head", "arm_count",
    "focus_target", "focus_count", "tackle_expires", "tackle_count", "collision",
    "foul_charged", "card", "focus_dist", "focus_dir",
)
_POS = {n: i for i, n in enumerate(_FULL)}

_PIECES = {
    "view_mode": (" (view_mode %s %s)", ("quality", "width")),
    "head_angle": (" (head_angle %d)", ("head_angle",)),
    "kick": (" (kick %d)", ("kick",)),
    "dash": (" (dash %d)", ("dash",)),
    "turn": (" (turn %d)", ("turn",)),
    "say": (" (say %d)", ("say",)),
    "turn_neck": (" (turn_neck %d)", ("turn_neck",)),
    "catch": (" (catch %d)", ("catch",)),
    "move": (" (move %d)", ("move",)),
    "change_view": (" (change_view %d)", ("change_view",)),
    "change_focus": (" (change_focus %d)", ("change_focus",)),
    "arm": (
        " (arm (movable %d) (expires %d) (target %g %d) (count %d))",
        ("arm_movable", "arm_expires", "arm_dist", "arm_head", "arm_count"),
    ),
    "focus": (" (focus (target %s) (count %d))", ("focus_target", "focus_count")),
    "tackle": (" (tackle (expires %d) (count %d))", ("tackle_expires", "tackle_count")),
    "collision": (" (collision%s)", ("collision",)),
    "foul": (" (foul (charged %d) (card %s))", ("foul_charged", "card")),
    "focus_point": (" (focus_point %g %g)", ("focus_dist", "focus_dir")),
}


@lru_cache(maxsize=64)
def _template(version: float) -> tuple[str, tuple[str, ...]]:
    """The message as one ``%`` template and the names of the values it takes, in order."""
    parts = ["(sense_body %d"]
    names: list[str] = ["time"]
    for f in sense_body_fields(version):
        if f == "stamina":
            if version >= STAMINA_CAPACITY_VERSION:
                parts.append(" (stamina %g %g %g)")
                names += ["stamina", "effort", "capacity"]
            else:
                parts.append(" (stamina %g %g)")
                names += ["stamina", "effort"]
        elif f == "speed":
            if version >= SPEED_DIR_VERSION:
                parts.append(" (speed %g %d)")
                names += ["speed", "speed_dir"]
            else:
                parts.append(" (speed %g)")
                names += ["speed"]
        else:
            t, n = _PIECES[f]
            parts.append(t)
            names += list(n)
    parts.append(")")
    return "".join(parts), tuple(names)


RAD2DEG = 180.0 / math.pi
DEG2RAD = math.pi / 180.0
N_FIELDS = 32
G_MARK, D_MARK, WORD_MARK = 1, 2, 3
# field indexes (server.sensors.body_sensor._FULL order) of the word fields
QUALITY, WIDTH, FOCUS_TARGET, COLLISION, CARD = 1, 2, 23, 27, 29

_WORDS = (b"low", b"high", b"narrow", b"normal", b"wide", b"none", b" none", b" (ball)",
          b" (player)", b" (post)", b"yellow", b"red")


def _word_pool() -> tuple[np.ndarray, np.ndarray]:
    off = np.zeros(len(_WORDS) + 1, dtype=np.int64)
    for i, w in enumerate(_WORDS):
        off[i + 1] = off[i] + len(w)
    return np.frombuffer(b"".join(_WORDS), dtype=np.uint8).copy(), off


WORD_POOL, WORD_OFF = _word_pool()


@njit(cache=True)
def _word(i: int, buf, p: int, wpool, woff) -> int:
    for b in range(woff[i], woff[i + 1]):
        buf[p] = wpool[b]
        p += 1
    return p


@njit(cache=True)
def sense_body_render(
    slots, tpl, pool, offsets, time,
    stamina, effort, capacity, vel, pos, body, neck, view_width, view_quality,
    kick, dash, turn, say, turn_neck, catch, move, change_view, change_focus,
    arm_timer, arm_dest, arm_count, focus_target, focus_count, tackle_cycles, tackle_count,
    collide_ball, collide_player, collide_post, foul_cycles, card, focus_dist, focus_dir,
    ban, duration, wpool, woff, out, out_len,
):
    """Write the sense_body of ``slots[r]`` with template ``tpl[r]`` into ``out[r]``."""
    f = np.zeros(N_FIELDS)
    for r in range(slots.shape[0]):
        s = slots[r]
        b = deg_to_rad(body[s])
        n = deg_to_rad(neck[s])
        vx = vel[s, 0]
        vy = vel[s, 1]
        f[0] = time
        f[QUALITY] = 1.0 if view_quality[s] != 0 else 0.0
        f[WIDTH] = view_width[s]
        f[3] = stamina[s]
        f[4] = effort[s]
        f[5] = capacity[s]
        f[6] = np.rint(math.sqrt(vx * vx + vy * vy) / 0.01) * 0.01
        f[7] = int(normalize_angle(heading(vx, vy) - b - n) * RAD2DEG)
        f[8] = int(n * RAD2DEG)
        f[9] = kick[s]
        f[10] = dash[s]
        f[11] = turn[s]
        f[12] = say[s]
        f[13] = turn_neck[s]
        f[14] = catch[s]
        f[15] = move[s]
        f[16] = change_view[s]
        f[17] = change_focus[s]
        timer = arm_timer[s]
        pointing = timer < duration
        f[18] = 0 if timer >= ban else ban - timer
        f[19] = duration - timer if pointing else 0
        f[20] = 0.0
        f[21] = 0.0
        if pointing:
            orient = b + n
            rx = arm_dest[s, 0] - pos[s, 0]
            ry = arm_dest[s, 1] - pos[s, 1]
            c = math.cos(-orient)
            sn = math.sin(-orient)
            x = rx * c - ry * sn
            y = rx * sn + ry * c
            f[20] = np.rint(math.sqrt(x * x + y * y) * 10.0) * 0.1
            f[21] = int(np.rint(heading(x, y) * RAD2DEG * 10.0) * 0.1)
        f[22] = arm_count[s]
        f[FOCUS_TARGET] = focus_target[s]
        f[24] = focus_count[s]
        f[25] = tackle_cycles[s]
        f[26] = tackle_count[s]
        f[COLLISION] = (1 if collide_ball[s] else 0) + (2 if collide_player[s] else 0) + (
            4 if collide_post[s] else 0)
        f[28] = foul_cycles[s]
        f[CARD] = card[s]
        f[30] = focus_dist[s]
        f[31] = deg_to_rad(focus_dir[s]) * RAD2DEG
        buf = out[r]
        p = 0
        i = offsets[tpl[r]]
        end = offsets[tpl[r] + 1]
        while i < end:
            ch = pool[i]
            if ch == G_MARK:
                p = write_g(f[pool[i + 1]], buf, p)
                i += 2
            elif ch == D_MARK:
                p = write_int(f[pool[i + 1]], buf, p)
                i += 2
            elif ch == WORD_MARK:
                k = pool[i + 1]
                v = int(f[k])
                if k == QUALITY:
                    p = _word(v, buf, p, wpool, woff)
                elif k == WIDTH:
                    p = _word(2 + v, buf, p, wpool, woff)
                elif k == FOCUS_TARGET:
                    if v < 0:
                        p = _word(5, buf, p, wpool, woff)
                    else:
                        buf[p] = 108 if v < 11 else 114  # l / r
                        buf[p + 1] = 32
                        p = write_uint(v % 11 + 1, buf, p + 2)
                elif k == COLLISION:
                    if v == 0:
                        p = _word(6, buf, p, wpool, woff)
                    else:
                        if v & 1:
                            p = _word(7, buf, p, wpool, woff)
                        if v & 2:
                            p = _word(8, buf, p, wpool, woff)
                        if v & 4:
                            p = _word(9, buf, p, wpool, woff)
                else:  # card
                    p = _word(5 if v <= 0 else (10 if v == 1 else 11), buf, p, wpool, woff)
                i += 2
            else:
                buf[p] = ch
                p += 1
                i += 1
        out_len[r] = p


_MARK = {"g": G_MARK, "d": D_MARK, "s": WORD_MARK}


@lru_cache(maxsize=64)
def byte_template(version: float) -> bytes:
    """The version's template for the compiled renderer: each ``%x`` becomes the placeholder
    byte of its kind followed by the index of its field in the full field order."""
    template, names = _template(version)
    out = bytearray()
    pieces = template.split("%")
    out += pieces[0].encode()
    for name, piece in zip(names, pieces[1:], strict=True):
        out += bytes((_MARK[piece[0]], _POS[name]))
        out += piece[1:].encode()
    return bytes(out)


_POOLS: dict[tuple[float, ...], tuple[np.ndarray, np.ndarray]] = {}
_OUT: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def _pool(versions: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    hit = _POOLS.get(versions)
    if hit is None:
        chunks = [byte_template(v) for v in versions]
        off = np.zeros(len(chunks) + 1, dtype=np.int64)
        for i, c in enumerate(chunks):
            off[i + 1] = off[i] + len(c)
        hit = _POOLS[versions] = (np.frombuffer(b"".join(chunks), dtype=np.uint8).copy(), off)
    return hit


_RENDER_KEYS: dict[tuple, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}


def _render_key(key: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The slot and template arrays for one set of receivers and versions, kept: the same set
    comes back every cycle, and building them was most of the Python around the kernel."""
    slots, vers = key
    vers = tuple(float(v) for v in vers)
    distinct = tuple(dict.fromkeys(vers))
    pool, off = _pool(distinct)
    tpl = np.array([distinct.index(v) for v in vers], dtype=np.int64)
    if len(_RENDER_KEYS) > 1024:
        _RENDER_KEYS.clear()
    hit = _RENDER_KEYS[key] = (np.array(slots, dtype=np.int64), tpl, pool, off)
    return hit


def sense_body_messages(
    world: object, slots: list[int] | tuple[int, ...], versions: list[float] | float, sp: object = None
) -> list[str]:
    """sense_body of several slots of a ``server.physics.world.World`` (angles there in degrees)."""
    n = len(slots)
    if n == 0:
        return []
    w = world
    # ints and floats of equal value are equal keys, numpy's too: no per-item conversion
    vers = (versions,) * n if isinstance(versions, (int, float)) else tuple(versions)
    key = (tuple(slots), vers)
    hit = _RENDER_KEYS.get(key)
    if hit is None:
        hit = _render_key(key)
    slot_arr, tpl, pool, off = hit
    out = _OUT.get(n)
    if out is None:
        out = _OUT[n] = (np.zeros((n, 1024), dtype=np.uint8), np.zeros(n, dtype=np.int64))
    buf, lens = out
    ban = int(getattr(sp, "point_to_ban", 5)) if sp is not None else 5
    duration = int(getattr(sp, "point_to_duration", 20)) if sp is not None else 20
    sense_body_render(
        slot_arr, tpl, pool, off, int(w.time),
        w.stamina, w.effort, w.capacity, w.vel, w.pos, w.body, w.neck, w.view_width,
        w.view_quality, w.kick_count, w.dash_count, w.turn_count, w.say_count, w.turn_neck_count,
        w.catch_count, w.move_count, w.change_view_count, w.change_focus_count, w.arm_timer,
        w.arm_dest, w.arm_count, w.focus_target, w.focus_count, w.tackle_cycles, w.tackle_count,
        w.collide_ball, w.collide_player, w.collide_post, w.foul_cycles, w.card, w.focus_dist,
        w.focus_dir, ban, duration, WORD_POOL, WORD_OFF, buf, lens,
    )
    ls = lens.tolist()
    return [buf[r, :ls[r]].tobytes().decode("latin-1") for r in range(n)]


def sense_body_message(world: object, slot: int, version: float, sp: object = None) -> str:
    """sense_body for one slot of the world (what the server loop sends each cycle)."""
    return sense_body_messages(world, [slot], version, sp)[0]


def warm_up() -> None:
    """Compile (or load from numba's cache) the sense_body renderer now (see vision.warm_up)."""
    from server.physics.world import World

    w = World()
    sense_body_messages(w, [0, 1], [15.0, 19.0])
