"""Reference configuration and command parsing shared by the physics tests.

The server parameters and player types come from the captured rcssserver's own handshake
(tests/data/rcss19), so the physics is checked against the exact configuration that produced the
traces, independently of protocol/params.py.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from server.physics import step as physics
from server.physics.commands import Commands
from server.physics.params_view import PhysicsParams
from server.physics.world import World, enable_player, new_world

DATA = Path(__file__).parent / "data" / "rcss19"
_PAIR = re.compile(r"\((\w+) (\"[^\"]*\"|[^()\s]+)\)")


def _value(text: str) -> object:
    if text.startswith('"'):
        return text.strip('"')
    try:
        return int(text)
    except ValueError:
        return float(text)


def parse_params_message(msg: str) -> SimpleNamespace:
    return SimpleNamespace(**{k: _value(v) for k, v in _PAIR.findall(msg)})


def load_json(name: str) -> dict:
    return json.loads((DATA / name).read_text())


def reference_params() -> PhysicsParams:
    """rcssserver 19's server_param (v19 handshake) and its 18 player types (random_seed 42)."""
    hs = load_json("rcss_messages_by_version.json")["versions"]["v19"]["handshake"]
    sp = parse_params_message(next(m for m in hs if m.startswith("(server_param")))
    types = [parse_params_message(m) for m in hs if m.startswith("(player_type")]
    types.sort(key=lambda t: t.id)
    return PhysicsParams(sp, types)


def parse_command(text: str) -> tuple:
    """'(dash 80 45)' -> ('dash', 80.0, 45.0); '(change_view narrow)' -> ('change_view', 'narrow')."""
    words = text.strip().strip("()").split()
    out: list[object] = [words[0]]
    for w in words[1:]:
        try:
            out.append(float(w))
        except ValueError:
            out.append(w)
    return tuple(out)


def commands_for(slot: int, texts: list[str]) -> Commands:
    return Commands.from_dict({slot: [parse_command(t) for t in texts]}, order=[slot])


def apply_trainer_moves(w: World, texts: list[str], params: PhysicsParams) -> None:
    """The trainer's ``(move (ball) ...)`` / ``(move (player T 1) ...)`` lines of a trace, at
    once, as the trainer port does (slot 0 is the trace's one player)."""
    for text in texts:
        words = text.strip("()").replace("(", " ").replace(")", " ").split()
        if words[0] != "move":
            continue
        if words[1] == "ball":
            x, y, _ang, vx, vy = map(float, words[2:7])
            physics.move_ball(w, x, y, vx, vy)
        else:
            x, y, ang, vx, vy = map(float, words[4:9])
            physics.move_player(w, 0, x, y, ang, (vx, vy), params, rng=np.random.default_rng(0))


def one_player_world(params: PhysicsParams, x: float, y: float) -> World:
    w = new_world(params.sp, params.types)
    enable_player(w, 0, params.sp, params.types, ptype=0)
    w.pos[0] = (x, y)
    w.play_mode = "play_on"
    return w


def vec(d: dict, kx: str = "x", ky: str = "y") -> np.ndarray:
    return np.array([float(d[kx]), float(d[ky])])


def noisy_params() -> PhysicsParams:
    """The reference configuration with rcssserver's default noise and some wind."""
    ref = reference_params()
    sp = SimpleNamespace(**vars(ref.sp))
    sp.player_rand, sp.ball_rand, sp.kick_rand, sp.tackle_rand_factor = 0.1, 0.05, 0.1, 2.0
    return PhysicsParams(sp, ref.types)


def noisy_match(seed: int, cycles: int = 50) -> World:
    """22 players of mixed types doing random dashes, turns, kicks and tackles with noise on."""
    from server.physics import step as physics

    params = noisy_params()
    rng = np.random.default_rng(seed)
    w = new_world(params.sp, params.types)
    w.wind_vector = np.array([3.0, 1.0])
    w.wind_rand = 0.2
    for s in range(22):
        enable_player(w, s, params.sp, params.types, ptype=s % 18, goalie=(s % 11 == 0))
        w.pos[s] = rng.uniform(-10, 10, 2)
    w.play_mode = "play_on"
    script = np.random.default_rng(1234)
    for _ in range(cycles):
        c = Commands()
        for s in range(22):
            r = script.integers(5)
            if r == 0:
                c.dash(s, script.uniform(-100, 100), script.uniform(-180, 180))
            elif r == 1:
                c.turn(s, script.uniform(-180, 180))
            elif r == 2:
                c.kick(s, script.uniform(0, 100), script.uniform(-180, 180))
            elif r == 3:
                c.tackle(s, script.uniform(-180, 180), bool(script.integers(2)))
            else:
                c.catch(s, script.uniform(-90, 90))
        physics.step(w, c, rng, params)
    return w
