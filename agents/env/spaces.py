"""What a learner of the env sees and may do: observation and action spaces, checked.

Observations (``observation=``):

* ``thesis``: the thesis's discrete states as one ``Discrete`` index, read by the attacker's own
  state functions (``agents.passing.states``). Role design and half field: ``Discrete(4112)``,
  the without-ball state (ball x teammate x opponent view slices, 0..4095) or ``4096 +`` the
  with-ball state (the opponent's slice, 16). In the half field the teammate and the opponent
  are the nearest ones of the latest ``see``. Task 1: ``Discrete(64)``; task 2: ``Discrete(256)``.
* ``features``: a continuous HFO-style vector (``Box(-1, 1)``, float32) from the agent's own
  world model: its position, body direction (sin, cos), velocity, stamina, whether it can kick;
  the ball, the goal it attacks, then every teammate and every opponent (nearest first), each
  as position and velocity relative to the agent in its body frame plus a "known" flag (seen in
  the last ``KNOWN_AGE`` cycles); last, the share of the episode's time cap used. Distances are
  divided by 60 m, speeds by 3 m/cycle, then clipped to [-1, 1].

Actions (``action=``):

* ``meta``: the thesis's meta-actions, ``Discrete``. Role design and half field: 5 actions
  (captureBall, runToOpen, pass, shoot, dribble) with ``info["action_mask"]`` marking the two
  of the agent's role (without ball: the first two; with ball: the last three); a masked action
  ends at once and the agent idles that cycle. Task 1: {captureBall, runToOpen}; task 2:
  {pass, shoot, dribble}.
* ``primitive``: one body command a cycle, ``Dict(kind=Discrete(4), dash=Box(2), turn=Box(1),
  kick=Box(2))``: kind 0 dash (power -100..100, direction -180..180), 1 turn (moment
  -180..180), 2 kick (power 0..100, direction -180..180), 3 nothing; only the chosen kind's
  numbers are used. The neck keeps the ball in view by itself.

An action outside its space is an :class:`~agents.env.server.EnvError` naming the agent, the
action and the space, before anything is sent.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from gymnasium import spaces

from agents.env.server import EnvError
from agents.passing import states
from agents.world_model import WorldModel

__all__ = ["META_NAMES", "PRIMITIVE_KINDS", "KNOWN_AGE", "meta_names", "observation_space",
           "action_space", "check_action", "primitive_command", "thesis_state", "features",
           "feature_size", "role_mask"]

META_NAMES = ("captureBall", "runToOpen", "pass", "shoot", "dribble")
PRIMITIVE_KINDS = ("dash", "turn", "kick", "none")
KNOWN_AGE = 10
DIST_SCALE = 60.0
SPEED_SCALE = 3.0


def meta_names(task: str, kind: str) -> tuple[str, ...]:
    if task == "passing" and kind == "t1":
        return META_NAMES[:2]
    if task == "passing" and kind == "t2":
        return META_NAMES[2:]
    return META_NAMES


def feature_size(mates: int, opponents: int) -> int:
    return 8 + 5 + 2 + 5 * mates + 5 * opponents + 1


def observation_space(kind_obs: str, task: str, kind: str, mates: int,
                      opponents: int) -> spaces.Space:
    if kind_obs == "features":
        n = feature_size(mates, opponents)
        return spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)
    if task == "passing" and kind == "t1":
        return spaces.Discrete(states.N_TASK1)
    if task == "passing" and kind == "t2":
        return spaces.Discrete(states.N_TASK2)
    return spaces.Discrete(states.N_WITHOUT_BALL + states.N_WITH_BALL)


def action_space(kind_act: str, task: str, kind: str) -> spaces.Space:
    if kind_act == "primitive":
        return spaces.Dict({
            "kind": spaces.Discrete(len(PRIMITIVE_KINDS)),
            "dash": spaces.Box(np.array([-100.0, -180.0], np.float32),
                               np.array([100.0, 180.0], np.float32), dtype=np.float32),
            "turn": spaces.Box(-180.0, 180.0, (1,), dtype=np.float32),
            "kick": spaces.Box(np.array([0.0, -180.0], np.float32),
                               np.array([100.0, 180.0], np.float32), dtype=np.float32),
        })
    return spaces.Discrete(len(meta_names(task, kind)))


def role_mask(kickable: bool, n: int) -> np.ndarray:
    """Legal meta-actions of the role (5-action spaces; the task spaces are all legal)."""
    if n != len(META_NAMES):
        return np.ones(n, dtype=np.int8)
    return np.array([0, 0, 1, 1, 1] if kickable else [1, 1, 0, 0, 0], dtype=np.int8)


def _describe(space: spaces.Space) -> str:
    if isinstance(space, spaces.Discrete):
        return f"Discrete({space.n}): an integer 0..{space.n - 1}"
    return ("a dict kind (0 dash, 1 turn, 2 kick, 3 none), dash [power -100..100, dir "
            "-180..180], turn [moment -180..180], kick [power 0..100, dir -180..180]")


def check_action(agent: str, space: spaces.Space, action: object) -> object:
    """The action as the env uses it (int, or dict of float arrays); EnvError if outside."""
    bad = EnvError(f"{agent}: action {action!r} is outside its space, {_describe(space)}")
    if isinstance(space, spaces.Discrete):
        if isinstance(action, bool | np.bool_):
            raise bad
        try:
            arr = np.asarray(action)
        except (TypeError, ValueError):
            raise bad from None
        if arr.shape != () or arr.dtype.kind not in "iu":
            raise bad
        a = int(arr)
        if not space.start <= a < space.start + space.n:
            raise bad
        return a
    assert isinstance(space, spaces.Dict)
    if not isinstance(action, Mapping) or "kind" not in action:
        raise bad
    kind = check_action(agent, space["kind"], action["kind"])
    out: dict[str, object] = {"kind": kind}
    for key in ("dash", "turn", "kick"):
        if key not in action:
            if PRIMITIVE_KINDS[kind] == key:  # type: ignore[index]
                raise bad
            continue
        box = space[key]
        try:
            v = np.asarray(action[key], dtype=np.float64).reshape(box.shape)
        except (TypeError, ValueError):
            raise bad from None
        if not np.all(np.isfinite(v)) or np.any(v < box.low - 1e-6) or np.any(v > box.high + 1e-6):
            raise bad
        out[key] = v
    return out


def primitive_command(action: dict) -> str | None:
    kind = PRIMITIVE_KINDS[action["kind"]]
    if kind == "dash":
        p, d = action["dash"]
        return f"(dash {p:.2f} {d:.2f})"
    if kind == "turn":
        return f"(turn {float(action['turn'][0]):.2f})"
    if kind == "kick":
        p, d = action["kick"]
        return f"(kick {p:.2f} {d:.2f})"
    return None


# ---------------------------------------------------------------------------- thesis states
def _nearest_seen(wm: WorldModel, mate: bool):
    cands = [p for p in wm.players if p.mate is mate and wm.seen_now(p) and p.rel_dist is not None]
    return min(cands, key=lambda p: p.rel_dist, default=None)


def _slice(wm: WorldModel, obj, cone: float, max_see_age: int = 2) -> int:
    if obj is None or not wm.seen_now(obj) or obj.rel_dist is None \
            or wm.time - wm.last_see_time > max_see_age:
        return 0
    return states.view_slice(obj.rel_dist, obj.rel_dir, cone)


def thesis_state(wm: WorldModel, task: str, kind: str) -> int:
    """The thesis state index of the observation space above."""
    if task == "passing" and kind == "t1":
        return states.task1_state(wm)
    if task == "passing" and kind == "t2":
        return states.task2_state(wm)
    if task == "passing":  # exactly the attacker's role states
        if wm.ball_kickable():
            return states.N_WITHOUT_BALL + states.with_ball_state(wm)
        return states.without_ball_state(wm)
    cone = wm.view_cone()
    o = _slice(wm, _nearest_seen(wm, False), cone)
    if wm.ball_kickable():
        return states.N_WITHOUT_BALL + o
    b = _slice(wm, wm.ball, cone)
    m = _slice(wm, _nearest_seen(wm, True), cone)
    return (b * states.N_ROLE_OBJECT + m) * states.N_ROLE_OBJECT + o


# ---------------------------------------------------------------------------- features
def features(wm: WorldModel, mates: int, opponents: int, progress: float) -> np.ndarray:
    """The HFO-style vector described in the module docstring."""
    c, s = math.cos(math.radians(wm.body)), math.sin(math.radians(wm.body))

    def rel(x: float, y: float, vx: float, vy: float) -> list[float]:
        dx, dy, dvx, dvy = x - wm.x, y - wm.y, vx - wm.vx, vy - wm.vy
        return [(dx * c + dy * s) / DIST_SCALE, (-dx * s + dy * c) / DIST_SCALE,
                (dvx * c + dvy * s) / SPEED_SCALE, (-dvx * s + dvy * c) / SPEED_SCALE]

    out = [wm.x / 52.5, wm.y / 34.0, s, c, wm.vx / SPEED_SCALE, wm.vy / SPEED_SCALE,
           wm.stamina / float(wm.params.get("stamina_max", 8000.0)),
           1.0 if wm.ball_kickable() else 0.0]
    b = wm.ball
    known = b.age(wm.time) <= KNOWN_AGE
    out += [*rel(b.x, b.y, b.vx, b.vy), 1.0] if known else [0.0] * 5
    gx, gy = wm.attack_goal()
    out += rel(gx, gy, 0.0, 0.0)[:2]
    for mate, n in ((True, mates), (False, opponents)):
        seen = sorted((p for p in wm.players if p.mate is mate and p.age(wm.time) <= KNOWN_AGE),
                      key=lambda p: math.hypot(p.x - wm.x, p.y - wm.y))[:n]
        for p in seen:
            out += [*rel(p.x, p.y, p.vx, p.vy), 1.0]
        out += [0.0] * (5 * (n - len(seen)))
    out.append(progress)
    return np.clip(np.asarray(out, dtype=np.float32), -1.0, 1.0)
