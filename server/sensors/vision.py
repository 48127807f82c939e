"""Player vision: the ``see`` message of every protocol version, for many observers at once.

The pipeline mirrors rcssserver's VisualSenderPlayer: for every observer and every object
(55 landmarks, the ball, the 22 player slots, the 4 lines) decide whether it is in the view
cone, only within ``visible_distance`` (a "close" object in capitals) or unseen; quantise the
distance, round the direction, draw the random parts (dist_chg/dir_chg, team and uniform
number beyond the far lengths, pointing noise) and write the text in the order rcssserver writes
it: landmarks, ball, players (connection order), lines.

All the work is one compiled call (server.sensors.see_kernel.see_text): it decides each object's form
(template id) and numbers, then writes the text from a byte pool of templates (one table per
naming configuration: short or long names, observer's side, team names, goalies, version
features) with C printf %g semantics. Python only decodes the finished messages.
"""

from __future__ import annotations

import math
import operator
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from protocol.sensor_formats import (
    LANDMARKS,
    LINES,
    MAX_DIST_IN_PITCH,
    MOVING_OBJECT_VERSION,
    SEE_FEATURES,
    object_names,
    player_names,
    see_format,
)
from server.sensors import see_kernel as k_
from server.sensors import see_numtext as numtext
from server.sensors.see_kernel import (
    CLOSE,
    LOW_CLOSE,
    LOW_TFAR,
    LOW_UFAR,
    LOW_VIS,
    N_CODES,
    TFAR,
    UFAR,
    VIS,
    VIS_VEL,
)

# numba caches a compiled kernel per source file, with see_numtext's writers compiled into it:
# a change there (write_g printing inf, no longer looping for ever) must touch this file too.

__all__ = [
    "Observers",
    "SeeParams",
    "SeeScene",
    "cone_angle",
    "see_message",
    "see_messages",
    "see_messages_world",
]

N_SLOTS = 22
N_LM = len(LANDMARKS)
_LM_XY = np.array([(lm.x, lm.y) for lm in LANDMARKS], dtype=np.float64)
_LM_VERSION = np.array([lm.version for lm in LANDMARKS], dtype=np.float64)
_MAX_OBS = MAX_DIST_IN_PITCH  # every player type's max observation / team_too_far length
_DEFAULT_ORDER = np.arange(N_SLOTS, dtype=np.int64)
_MARKS = ("", " t", " k")
#: first protocol version of each see feature, in see_kernel's F_* order (versions as data)
FEATURE_VERSIONS = np.array([
    MOVING_OBJECT_VERSION, SEE_FEATURES["body_dir"], SEE_FEATURES["head_dir"],
    SEE_FEATURES["round_dirs"], SEE_FEATURES["point_and_tackle"], SEE_FEATURES["kick_marker"],
    SEE_FEATURES["observation_v18"],
], dtype=np.float64)


@dataclass
class Observers:
    """The players a see is built for, with their view settings (one entry per observer).

    ``visible_angle`` is the full cone width in degrees (Player::M_visible_angle: visible_angle
    times the view-width factor, which depends on synch_see); ``focus_dir`` degrees relative to
    the neck (v18 change_focus); ``high_quality`` False for a classic-timer low-quality view.
    """

    slots: np.ndarray
    version: np.ndarray
    visible_angle: np.ndarray
    high_quality: np.ndarray
    gaussian: np.ndarray
    focus_dist: np.ndarray
    focus_dir: np.ndarray

    @classmethod
    def make(
        cls,
        slots: Sequence[int] | np.ndarray,
        version: float | Sequence[float] | np.ndarray,
        visible_angle: float | Sequence[float] | np.ndarray = 90.0,
        high_quality: bool | Sequence[bool] | np.ndarray = True,
        gaussian: bool | Sequence[bool] | np.ndarray = False,
        focus_dist: float | Sequence[float] | np.ndarray = 0.0,
        focus_dir: float | Sequence[float] | np.ndarray = 0.0,
    ) -> Observers:
        s = np.atleast_1d(np.asarray(slots, dtype=np.int64))
        n = s.size

        def arr(v: object, dt: type) -> np.ndarray:
            if np.ndim(v) == 0:
                return np.full(n, v, dtype=dt)
            a = np.ascontiguousarray(v, dtype=dt)
            if a.shape != (n,):
                raise ValueError(f"expected {n} values, got shape {a.shape}")
            return a

        return cls(s, arr(version, np.float64), arr(visible_angle, np.float64),
                   arr(high_quality, np.bool_), arr(gaussian, np.bool_),
                   arr(focus_dist, np.float64), arr(focus_dir, np.float64))


@dataclass
class SeeScene:
    """What the observers look at, indexed by the fixed slots (0-10 left, 11-21 right).

    Angles in degrees as the world keeps them; ``neck`` is relative to ``body``.
    """

    time: int
    pos: np.ndarray  # (22, 2)
    vel: np.ndarray  # (22, 2)
    body: np.ndarray  # (22,) deg
    neck: np.ndarray  # (22,) deg
    active: np.ndarray  # (22,) bool: connected and enabled
    ball_pos: np.ndarray  # (2,)
    ball_vel: np.ndarray  # (2,)
    team_names: tuple[str, str] = ("", "")
    goalie: np.ndarray | None = None  # (22,) bool
    tackling: np.ndarray | None = None  # (22,) bool: tackle_cycles > 0
    kicked: np.ndarray | None = None  # (22,) bool: rcssserver's Player::kicked()
    pointing: np.ndarray | None = None  # (22,) bool: arm is pointing
    point_target: np.ndarray | None = None  # (22, 2) absolute point the arm points at
    order: Sequence[int] | None = None  # player send order (rcssserver: connection order)
    opponent_names: tuple[str, str] | None = None  # fixed_teamname_l / _r as opponents see them

    def flag(self, name: str) -> np.ndarray:
        v = getattr(self, name)
        return _FALSE if v is None else np.ascontiguousarray(v, dtype=np.bool_)


_FALSE = np.zeros(N_SLOTS, dtype=np.bool_)
_ZERO_TARGET = np.zeros((N_SLOTS, 2))


@dataclass(frozen=True)
class SeeParams:
    """The server parameters vision reads (rcssserver names)."""

    visible_angle: float = 90.0
    visible_distance: float = 3.0
    quantize_step: float = 0.1
    quantize_step_l: float = 0.01
    dist_noise_rate: float = 0.0125
    focus_dist_noise_rate: float = 0.0125
    land_dist_noise_rate: float = 0.00125
    land_focus_dist_noise_rate: float = 0.00125

    @classmethod
    def from_server_params(cls, sp: object | None) -> SeeParams:
        """Read the fields from any object exposing rcssserver parameter names (cached)."""
        if sp is None:
            return _DEFAULT_PARAMS
        if isinstance(sp, SeeParams):
            return sp
        if isinstance(sp, dict):
            raw = tuple(sp.get(name) for name in _SEE_PARAM_NAMES)
        else:
            try:
                raw = _GET_SEE_PARAMS(sp)  # one C call for all eight (the server's case)
            except AttributeError:
                raw = tuple(getattr(sp, name, None) for name in _SEE_PARAM_NAMES)
        hit = _SEE_PARAMS_CACHE.get(raw)
        if hit is None:
            kw = {n: float(v) for n, v in zip(_SEE_PARAM_NAMES, raw, strict=True) if v is not None}
            hit = _SEE_PARAMS_CACHE[raw] = cls(**kw)
        return hit

    @property
    def rates(self) -> tuple[np.ndarray, np.ndarray]:
        """Gaussian noise rates [moving objects, landmarks] and their focus rates."""
        return (np.array([self.dist_noise_rate, self.land_dist_noise_rate]),
                np.array([self.focus_dist_noise_rate, self.land_focus_dist_noise_rate]))


_SEE_PARAM_NAMES = tuple(SeeParams.__dataclass_fields__)
_GET_SEE_PARAMS = operator.attrgetter(*_SEE_PARAM_NAMES)
_SEE_PARAMS_CACHE: dict[tuple, SeeParams] = {}
_DEFAULT_PARAMS = SeeParams()
_RATES: dict[SeeParams, tuple[np.ndarray, np.ndarray]] = {}


def _visible_angle_rad(width: np.ndarray, synch: np.ndarray, base_deg: float) -> np.ndarray:
    """Player::M_visible_angle: classic narrow/normal/wide 1/2, 1, 2 x visible_angle; synch_see
    2/3, 4/3, 2 x visible_angle (a see every 1, 2, 3 cycles)."""
    default = base_deg * k_.DEG2RAD
    classic = np.array([default / 2.0, default, default * 2.0])
    synched = np.array([default * (2.0 / 3.0), default * (4.0 / 3.0), default * (6.0 / 3.0)])
    w = np.asarray(width, dtype=np.int64)
    return np.where(np.asarray(synch, dtype=bool), synched[w], classic[w])


def cone_angle(view_width: int, synch_see: bool, visible_angle: float = 90.0) -> float:
    """Full view-cone width in degrees (Player::change_view / synch_see)."""
    return float(_visible_angle_rad(np.array([view_width]), np.array([synch_see]), visible_angle)[0]) * k_.RAD2DEG


def _half_cone(deg: np.ndarray, base_deg: float) -> np.ndarray:
    """Half cone widths in radians, snapped to rcssserver's own expressions.

    rcssserver computes ``Deg2Rad(visible_angle) * factor``; a width passed in degrees and
    converted back can differ by an ulp, which flips objects exactly on the cone edge.
    """
    key = (deg.tobytes(), base_deg)
    hit = _HALF_CACHE.get(key)
    if hit is None:
        hit = np.empty(deg.size)
        for i, d in enumerate(deg.tolist()):
            v = _CONE_CACHE.get((d, base_deg))
            if v is None:
                default = base_deg * k_.DEG2RAD
                canon = (default / 2.0, default, default * 2.0,
                         default * (2.0 / 3.0), default * (4.0 / 3.0), default * (6.0 / 3.0))
                rad = d * k_.DEG2RAD
                best = min(canon, key=lambda c: abs(c - rad))
                v = _CONE_CACHE[(d, base_deg)] = (best if abs(best - rad) < 1e-9 else rad) * 0.5
            hit[i] = v
        if len(_HALF_CACHE) > 1024:
            _HALF_CACHE.clear()
        _HALF_CACHE[key] = hit
    return hit


_CONE_CACHE: dict[tuple[float, float], float] = {}
_HALF_CACHE: dict[tuple[bytes, float], np.ndarray] = {}


# ---------------------------------------------------------------------------------------------
# templates


def _escape(s: str) -> str:
    return s.replace("%", "%%")


def _object_table(short: bool) -> list[str]:
    """Templates of landmarks and ball (obj * 6 + code) and lines (LINE_BASE + 2 li + high)."""
    names = object_names(short)
    table = [""] * k_.PLAYER_BASE
    objs = [(lm.short_name if short else lm.long_name,
             names["goal_close" if lm.goal else "flag_close"]) for lm in LANDMARKS]
    objs.append((names["ball"], names["ball_close"]))
    for j, (name, close) in enumerate(objs):
        table[j * 6 + VIS] = f" ({name} %g %d)"
        table[j * 6 + VIS_VEL] = f" ({name} %g %d %g %g)"
        table[j * 6 + CLOSE] = f" ({close} %g %d)"
        table[j * 6 + LOW_VIS] = f" ({name} %d)"
        table[j * 6 + LOW_CLOSE] = f" ({close} %d)"
    for li, line in enumerate(LINES):
        name = line[2] if short else line[1]
        table[k_.LINE_BASE + li * 2] = f" ({name} %d)"
        table[k_.LINE_BASE + li * 2 + 1] = f" ({name} %g %d)"
    return table


_OBJECT_TABLES = {False: _object_table(False), True: _object_table(True)}


def _player_templates(full: list[str], far: list[str], fmt: object, short: bool) -> list[str]:
    """Templates of every (player, form, pointing, marker) in player_template_id order."""
    on = object_names(short)
    out = []
    for j in range(N_SLOTS):
        for code in range(N_CODES):
            for pt in (False, True):
                for mark in _MARKS:
                    if code == CLOSE:
                        t = f" ({on['player_close']} %g %d)"
                    elif code == LOW_CLOSE:
                        t = f" ({on['player_close']} %d)"
                    elif code == TFAR:
                        t = f" ({on['player_too_far']} %g %d)"
                    elif code == LOW_TFAR:
                        t = f" ({on['player_too_far']} %d)"
                    elif code == LOW_UFAR:
                        t = f" ({far[j]} %d)"
                    elif code == LOW_VIS:
                        t = f" ({full[j]} %d)"
                    elif code in (VIS_VEL, UFAR):
                        parts = [" (", full[j] if code == VIS_VEL else far[j], " %g %d"]
                        if code == VIS_VEL:
                            parts.append(" %g %g")
                            if fmt.body_dir:
                                parts.append(" %d")
                            if fmt.head_dir:
                                parts.append(" %d")
                        if pt:
                            parts.append(" %d")
                        parts.append(mark)
                        parts.append(")")
                        t = "".join(parts)
                    else:
                        t = ""
                    out.append(t)
    return out


_TABLES: dict[tuple, list[str]] = {}


def _table_key(version: float, side: int, names: tuple[str, str], opp: tuple[str, str],
               goalie: tuple[bool, ...]) -> tuple:
    fmt = see_format(version)
    return (fmt.short_names, fmt.body_dir, fmt.head_dir, side, names, opp, goalie)


def _table(version: float, side: int, names: tuple[str, str], opp: tuple[str, str],
           goalie: tuple[bool, ...]) -> list[str]:
    """The full template table (objects, lines, players) for one naming configuration."""
    fmt = see_format(version)
    key = (fmt.short_names, fmt.body_dir, fmt.head_dir, side, names, opp, goalie)
    hit = _TABLES.get(key)
    if hit is None:
        full, far = [], []
        for slot in range(N_SLOTS):
            team_side = slot // 11
            team = names[team_side] if team_side == side else opp[team_side]
            f, t = player_names(_escape(team), slot % 11 + 1, goalie[slot], fmt.short_names)
            full.append(f)
            far.append(t)
        hit = _OBJECT_TABLES[fmt.short_names] + _player_templates(full, far, fmt, fmt.short_names)
        if len(_TABLES) > 64:
            _TABLES.clear()
        _TABLES[key] = hit
    return hit


def _encode(table: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """A template table as one byte pool (``%g`` -> 1, ``%d`` -> 2, ``%%`` -> ``%``) and
    the offset of each template (plus the end)."""
    chunks = []
    offsets = np.zeros(len(table) + 1, dtype=np.int64)
    total = 0
    for i, t in enumerate(table):
        b = _PLACEHOLDER.sub(lambda m: _MARKS_OF[m.group(1)], t).encode("latin-1")
        chunks.append(b)
        total += len(b)
        offsets[i + 1] = total
    return np.frombuffer(b"".join(chunks), dtype=np.uint8).copy(), offsets


_PLACEHOLDER = re.compile(r"%(.)")
_MARKS_OF = {"g": chr(numtext.G_MARK), "d": chr(numtext.D_MARK), "%": "%"}
_POOLS: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}


def _pool(keys: tuple[tuple, ...], tables: list[list[str]]) -> tuple[np.ndarray, np.ndarray]:
    """Byte pool and (n_configs, n_templates + 1) offsets for the configurations ``keys``."""
    hit = _POOLS.get(keys)
    if hit is None:
        pools, offs, base = [], [], 0
        for t in tables:
            pb, off = _encode(t)
            pools.append(pb)
            offs.append(off + base)
            base += pb.size
        hit = (np.concatenate(pools), np.stack(offs))
        if len(_POOLS) > 64:
            _POOLS.clear()
        _POOLS[keys] = hit
    return hit


# ---------------------------------------------------------------------------------------------
# the pipeline

_BUFFERS: dict[int, tuple[np.ndarray, ...]] = {}


def _buffers(k: int) -> tuple[np.ndarray, ...]:
    b = _BUFFERS.get(k)
    if b is None:
        b = _BUFFERS[k] = (np.zeros((k, k_.MAX_ITEMS), dtype=np.int64), np.zeros((k, k_.MAX_VALUES)),
                           np.zeros(k, dtype=np.int64), np.zeros(k, dtype=np.int64))
    return b


class _CDouble(float):
    """A nan or inf that ``%d`` prints as C's printf prints ``(int)`` of it on x86 (INT_MIN),
    where Python's ``%d`` raises (a ball the trainer moved to nan, seen with gaussian_see)."""

    def __int__(self) -> int:
        return -0x80000000

    __index__ = __int__


def _run(time: int, obs: np.ndarray, version: np.ndarray, visible_angle: np.ndarray,
         high: np.ndarray, gaussian: np.ndarray, focus_dist: np.ndarray, focus_dir: np.ndarray,
         pos: np.ndarray, vel: np.ndarray, body: np.ndarray, neck: np.ndarray, active: np.ndarray,
         ball_pos: np.ndarray, ball_vel: np.ndarray, pointing: np.ndarray, target: np.ndarray,
         tackling: np.ndarray, kicked: np.ndarray, order: np.ndarray,
         names: tuple[str, str], opp: tuple[str, str], goalie: tuple[bool, ...],
         sp: SeeParams, rng: np.random.Generator) -> list[str]:
    k = obs.size
    seed = int(rng.integers(0, 2**32 - 1))
    tids, vals, n_items, n_vals = _buffers(k)
    rates = _RATES.get(sp)
    if rates is None:
        rates = _RATES[sp] = sp.rates
    cfg, tables, pool, offsets = _configs(version.tolist(), obs.tolist(), names, opp, goalie)
    out_buf, out_len = _text_buffers(k)
    # Gaussian distances are arbitrary doubles: those messages use Python's exact %g below
    k_.see_text(
        obs, version, _half_cone(visible_angle, sp.visible_angle), high, gaussian, focus_dist,
        focus_dir, pos, vel, body, neck, active, ball_pos, ball_vel, pointing, target, tackling,
        kicked, order, _LM_XY, _LM_VERSION, sp.quantize_step, sp.quantize_step_l,
        rates[0], rates[1], _MAX_OBS, sp.visible_distance, seed, FEATURE_VERSIONS,
        tids, vals, n_items, n_vals, int(time), cfg, pool, offsets, out_buf, out_len,
    )
    return _texts(int(time), k, gaussian.tolist(), tables, cfg, tids, vals, n_items, n_vals,
                  out_buf, out_len)


_CONFIGS: dict[tuple, tuple[np.ndarray, list[list[str]], np.ndarray, np.ndarray]] = {}


def _configs(versions: list[float], slots: list[int], names: tuple[str, str],
             opp: tuple[str, str], goalie: tuple[bool, ...]
             ) -> tuple[np.ndarray, list[list[str]], np.ndarray, np.ndarray]:
    """Each observer's naming configuration (index into the tables), the tables and their byte
    pool. Kept per observers, versions and names: a match asks for the same few sets every
    cycle, and building them was a third of a one-player see."""
    key = (tuple(versions), tuple(slots), names, opp, goalie)
    hit = _CONFIGS.get(key)
    if hit is None:
        pairs = list(zip(versions, (s // 11 for s in slots), strict=True))
        firsts = dict.fromkeys(pairs)  # distinct (version, side), in first-seen order
        index = {pair: i for i, pair in enumerate(firsts)}
        cfg = np.array([index[pair] for pair in pairs], dtype=np.int64)
        distinct = tuple(_table_key(v, side, names, opp, goalie) for v, side in firsts)
        tables = [_table(v, side, names, opp, goalie) for v, side in firsts]
        pool, offsets = _pool(distinct, tables)
        if len(_CONFIGS) > 1024:
            _CONFIGS.clear()
        hit = _CONFIGS[key] = (cfg, tables, pool, offsets)
    return hit


_TEXT: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def _text_buffers(k: int) -> tuple[np.ndarray, np.ndarray]:
    b = _TEXT.get(k)
    if b is None:
        b = _TEXT[k] = (np.zeros((k, numtext.MAX_MESSAGE), dtype=np.uint8), np.zeros(k, dtype=np.int64))
    return b


def _f64(a: object) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def see_messages(
    scene: SeeScene,
    observers: Observers,
    params: SeeParams | object | None,
    rng: np.random.Generator,
) -> list[str]:
    """The ``see`` message of each observer (same order), all computed in one kernel call."""
    if observers.slots.size == 0:
        return []
    sp = SeeParams.from_server_params(params)
    pointing = scene.flag("pointing")
    target = _ZERO_TARGET if scene.point_target is None else _f64(scene.point_target)
    order = _DEFAULT_ORDER if scene.order is None else np.asarray(scene.order, dtype=np.int64)
    names = tuple(scene.team_names)
    return _run(
        scene.time, observers.slots, observers.version, observers.visible_angle,
        observers.high_quality, observers.gaussian, observers.focus_dist, observers.focus_dir,
        _f64(scene.pos), _f64(scene.vel), _f64(scene.body), _f64(scene.neck), scene.flag("active"),
        _f64(scene.ball_pos), _f64(scene.ball_vel), pointing, target, scene.flag("tackling"),
        scene.flag("kicked"), order, names, tuple(scene.opponent_names or names),
        tuple(scene.flag("goalie").tolist()), sp, rng,
    )


# ---------------------------------------------------------------------------------------------
# on server.physics.world.World


def _world_names(world: object, sp: object) -> tuple[tuple[str, str], tuple[str, str]]:
    names = getattr(world, "team_names", None) or [None, None]
    own = (names[0] or "", names[1] or "")
    left = getattr(sp, "fixed_teamname_l", "") or ""
    right = getattr(sp, "fixed_teamname_r", "") or ""
    return own, (left or own[0], right or own[1])


def scene_from_world(world: object, sp: object = None, order: Sequence[int] | None = None) -> SeeScene:
    """A :class:`SeeScene` viewing a ``server.physics.world.World`` (no copies of the big arrays)."""
    w = world
    names, opp = _world_names(w, sp)
    duration = int(getattr(sp, "point_to_duration", 20)) if sp is not None else 20
    return SeeScene(
        time=int(w.time), pos=w.pos, vel=w.vel, body=w.body, neck=w.neck, active=w.active,
        ball_pos=w.ball_pos, ball_vel=w.ball_vel, team_names=names, goalie=w.goalie,
        tackling=w.tackle_cycles > 0,
        kicked=w.kick_cycles >= 0,  # rcssserver's Player::kicked()
        pointing=w.arm_timer < duration, point_target=w.arm_dest, order=order,
        opponent_names=opp if opp != names else None,
    )


def see_messages_world(
    world: object,
    slots: Sequence[int] | np.ndarray,
    versions: float | Sequence[float] | np.ndarray,
    sp: object,
    rng: np.random.Generator,
    visible_angles: float | Sequence[float] | np.ndarray | None = None,
    gaussian: bool | Sequence[bool] | np.ndarray = False,
    order: Sequence[int] | None = None,
) -> list[str]:
    """``see`` for several players of the world in one kernel call (the fast path).

    ``visible_angles``: full cone widths in degrees; by default from the world's view_width and
    synch_see. ``order``: the players' send order (rcssserver: connection order; default slots).
    """
    w = world
    slot_t = _ints(slots)
    n = len(slot_t)
    if n == 0:
        return []
    params = SeeParams.from_server_params(sp)
    if visible_angles is None:
        s = np.array(slot_t, dtype=np.int64)
        synch = getattr(w, "synch_see", _FALSE)
        va = _visible_angle_rad(w.view_width[s], synch[s], params.visible_angle) * k_.RAD2DEG
        va_t = tuple(va.tolist())
    else:
        va_t = _floats(visible_angles, n)
    return see_for(w, slot_t, _floats(versions, n), va_t, _bools(gaussian, n), sp, rng, order)


def see_for(world: object, slot_t: tuple[int, ...], ver_t: tuple[float, ...],
            va_t: tuple[float, ...], gs_t: tuple[bool, ...], sp: object,
            rng: np.random.Generator, order: Sequence[int] | None = None) -> list[str]:
    """:func:`see_messages_world` for a caller that has the observers as tuples of Python
    numbers already (the server's sensor hub, every see tick). Why: turning the lists into
    tuples and looking the parameters up again cost more than the kernel at one player."""
    w = world
    n = len(slot_t)
    params, rates = _see_params(sp)
    duration = int(getattr(sp, "point_to_duration", 20)) if sp is not None else 20
    names, opp = _world_names(w, sp)
    key = (slot_t, ver_t, va_t, gs_t, params.visible_angle, names, opp, tuple(w.goalie.tolist()))
    obs = _OBSERVERS.get(key)
    if obs is None:
        obs = _observers(key)
    s, ver, half, gs, cfg, tables, pool, offsets = obs
    time = int(w.time)
    seed = int(rng.integers(0, 2**32 - 1))
    tids, vals, n_items, n_vals = _buffers(n)
    out_buf, out_len = _text_buffers(n)
    k_.see_text_world(
        s, ver, half, w.view_quality, gs, w.focus_dist, w.focus_dir, w.pos, w.vel, w.body,
        w.neck, w.active, w.ball_pos, w.ball_vel, w.arm_timer, duration, w.arm_dest,
        w.tackle_cycles, w.kick_cycles,
        _DEFAULT_ORDER if order is None else np.asarray(order, dtype=np.int64),
        _LM_XY, _LM_VERSION, params.quantize_step, params.quantize_step_l, rates[0], rates[1],
        _MAX_OBS, params.visible_distance, seed, FEATURE_VERSIONS, tids, vals, n_items, n_vals,
        time, cfg, pool, offsets, out_buf, out_len,
    )
    return _texts(time, n, gs_t, tables, cfg, tids, vals, n_items, n_vals, out_buf, out_len)


_SEE_PARAMS_OF: dict[tuple, tuple[SeeParams, tuple[np.ndarray, np.ndarray]]] = {}


def _see_params(sp: object) -> tuple[SeeParams, tuple[np.ndarray, np.ndarray]]:
    """The see parameters of ``sp`` with their noise-rate arrays, looked up by the eight values
    (one C call for the server's parameter object): hashing the frozen dataclass to find its
    rates cost as much as the rest of the lookup."""
    try:
        raw = _GET_SEE_PARAMS(sp) if sp is not None else None
    except AttributeError:
        raw = None
    hit = _SEE_PARAMS_OF.get(raw) if raw is not None else None
    if hit is None:
        params = SeeParams.from_server_params(sp)
        rates = _RATES.get(params)
        if rates is None:
            rates = _RATES[params] = params.rates
        hit = (params, rates)
        if raw is not None:
            if len(_SEE_PARAMS_OF) > 64:
                _SEE_PARAMS_OF.clear()
            _SEE_PARAMS_OF[raw] = hit
    return hit


_OBSERVERS: dict[tuple, tuple] = {}


def _observers(key: tuple) -> tuple:
    """The arrays and naming tables of one set of observers (slots, versions, cones, gaussian,
    names), kept: a match asks for the same few sets every cycle, and building them each time
    was a dozen small numpy calls per see."""
    slot_t, ver_t, va_t, gs_t, base, names, opp, goalie = key
    s = np.array(slot_t, dtype=np.int64)
    ver = np.array(ver_t, dtype=np.float64)
    half = _half_cone(np.array(va_t, dtype=np.float64), base)
    gs = np.array(gs_t, dtype=np.bool_)
    cfg, tables, pool, offsets = _configs(list(ver_t), list(slot_t), names, opp, goalie)
    if len(_OBSERVERS) > 1024:
        _OBSERVERS.clear()
    hit = _OBSERVERS[key] = (s, ver, half, gs, cfg, tables, pool, offsets)
    return hit


def _texts(time: int, k: int, gaussian: Sequence[bool], tables: list[list[str]], cfg: np.ndarray,
           tids: np.ndarray, vals: np.ndarray, n_items: np.ndarray, n_vals: np.ndarray,
           out_buf: np.ndarray, out_len: np.ndarray) -> list[str]:
    """The rendered sees; a Gaussian observer's numbers are arbitrary doubles, printed by
    Python's exact %g from the template ids and values."""
    out = []
    lens = out_len.tolist()
    for r in range(k):
        if gaussian[r]:
            table = tables[cfg[r]]
            t = "".join(map(table.__getitem__, tids[r, :n_items[r]].tolist()))
            vs = tuple(v if math.isfinite(v) else _CDouble(v) for v in vals[r, :n_vals[r]].tolist())
            out.append(f"(see {time}" + (t % vs) + ")")
        else:
            out.append(out_buf[r, :lens[r]].tobytes().decode("latin-1"))
    return out


def _ints(v: object) -> tuple[int, ...]:
    if isinstance(v, (int, np.integer)):
        return (int(v),)
    if isinstance(v, np.ndarray):
        return tuple(np.atleast_1d(v).astype(np.int64).tolist())
    return tuple(int(x) for x in v)


def _floats(v: object, n: int) -> tuple[float, ...]:
    if isinstance(v, (int, float, np.number)):
        return (float(v),) * n
    if isinstance(v, np.ndarray):
        return tuple(np.atleast_1d(v).astype(np.float64).tolist())
    return tuple(float(x) for x in v)


def _bools(v: object, n: int) -> tuple[bool, ...]:
    if isinstance(v, (bool, np.bool_)):
        return (bool(v),) * n
    if isinstance(v, np.ndarray):
        return tuple(np.atleast_1d(v).astype(np.bool_).tolist())
    return tuple(bool(x) for x in v)


def see_message(
    world: object,
    slot: int,
    version: float,
    sp: object,
    rng: np.random.Generator,
    visible_angle: float | None = None,
    player_types: object = None,
    gaussian: bool = False,
    order: Sequence[int] | None = None,
) -> str:
    """``see`` for one player. ``player_types`` is accepted for symmetry: every rcssserver 19
    player type has the same observation lengths, so vision does not need it."""
    del player_types
    return see_messages_world(world, [slot], version, sp, rng, visible_angle, gaussian, order)[0]


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel the server's sees use
    (:func:`see_messages_world`) now rather than at the first see: a fresh install compiles
    for several seconds, which would delay that see. The scene path (:func:`see_messages`,
    for library users and tests) loads its own kernel at its first call."""
    from server.physics.world import World

    see_messages_world(World(), [0, 1], [15.0, 19.0], None, np.random.default_rng(0),
                       visible_angles=[90.0, 90.0], gaussian=[False, True])


def warm_up_scene() -> None:
    """The scene path's kernel into numba's cache (``make install``), so a library user's or a
    test's first :func:`see_messages` does not compile it."""
    z = np.zeros((N_SLOTS, 2))
    scene = SeeScene(0, z, z, np.zeros(N_SLOTS), np.zeros(N_SLOTS), np.ones(N_SLOTS, dtype=bool),
                     np.zeros(2), np.zeros(2))
    see_messages(scene, Observers.make([0, 1], [15.0, 19.0], 90.0, gaussian=[False, True]), None,
                 np.random.default_rng(0))
