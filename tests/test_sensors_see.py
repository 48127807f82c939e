"""see against rcssserver 19: the captured placements of every version and the basic trace.

rcssserver draws some see fields at random with an unseeded generator: dist_chg/dir_chg of
objects and the uniform number of players whose (quantised) distance is between 20 and 40 m,
and for v<18 the team name of players between 40 and 60 m. Those fields may differ in presence
(their probabilities are tested statistically in test_sensors_properties.py); every other field
must be identical, and when a random field is present in both messages it must be identical too.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from physics_refdata import (
    apply_trainer_moves,
    commands_for,
    load_json,
    one_player_world,
    reference_params,
)

from server.physics import step as physics
from server.physics.world import enable_player, new_world, reset_collision_flags
from server.sensors.body_sensor import sense_body_message
from server.sensors.vision import see_messages_world

PARAMS = reference_params()
SP = PARAMS.sp
MESSAGES = load_json("rcss_messages_by_version.json")["versions"]
VERSIONS = sorted(MESSAGES, key=lambda k: MESSAGES[k]["version"])

_OBJ = re.compile(r"\(\(([^()]*)\)((?: [^ ()]+)*)\)")


def parse_see(msg: str) -> tuple[int, list[tuple[str, list[str]]]]:
    head = re.match(r"\(see (\d+)", msg)
    assert head, msg
    objs = [(m.group(1), m.group(2).split()) for m in _OBJ.finditer(msg)]
    # nothing else in the message
    body = "".join(f" (({n}){''.join(' ' + t for t in v)})" for n, v in objs)
    rebuilt = f"(see {head.group(1)}{body})"
    assert rebuilt == msg, (rebuilt, msg)
    return int(head.group(1)), objs


def _is_player(name: str) -> bool:
    return name.startswith("p") or name.startswith("player")


def _team_only(name: str) -> str:
    """'p "T" 2' -> 'p "T"'; 'p "T" 2 goalie' -> 'p "T"'."""
    m = re.match(r'(p "[^"]*")', name)
    return m.group(1) if m else name


def compatible(ours: str, ref: str, version: float) -> list[str]:
    """Differences between our see and rcssserver's that rcssserver's own randomness cannot
    explain (empty list = equal up to the random fields)."""
    to, oo = parse_see(ours)
    tr, ro = parse_see(ref)
    errors = []
    if to != tr:
        errors.append(f"time {to} != {tr}")
    if len(oo) != len(ro):
        return errors + [f"objects {[n for n, _ in oo]} != {[n for n, _ in ro]}"]
    for (on, ov), (rn, rv) in zip(oo, ro, strict=True):
        if on != rn:
            d = float(ov[0])
            if _is_player(on) and _team_only(on) == _team_only(rn) and 20.0 < d < 40.0:
                # unum random: compare distance and direction only
                if ov[:2] != rv[:2]:
                    errors.append(f"{on}: {ov} != {rv}")
                continue
            if _is_player(on) and (on == "p" or rn == "p") and version < 18 and 40.0 < d < 60.0:
                if ov[:2] != rv[:2]:
                    errors.append(f"{on}: {ov} != {rv}")
                continue
            errors.append(f"name {on} != {rn}")
            continue
        if ov == rv:
            continue
        if not _is_player(on) and on not in ("P", "F", "G", "B") and on[0] != "l":
            d = float(ov[0])
            if ov[:2] == rv[:2] and {len(ov), len(rv)} == {2, 4} and 20.0 < d < 40.0:
                continue  # dist_chg/dir_chg drawn at random
        errors.append(f"{on}: {ov} != {rv}")
    return errors


def placement_world(version: float, pre_kick_off: bool = False):
    """The capture's placement: probe (ProbeTeam 1, the version under test), ProbeTeam 2 and
    OtherTeam 1 (v15), ball at (5, 1), after play_on; or all at their home positions."""
    w = new_world(SP, PARAMS.types)
    w.team_names[:] = ["ProbeTeam", "OtherTeam"]
    for s in (0, 1, 11):
        enable_player(w, s, SP, PARAMS.types)
    w.kick_cycles[:] = -1  # a step has run since they connected
    if pre_kick_off:
        w.body[11] = 0.0  # rcssserver: M_angle_body stays 0 until the first step commits it
        w.ball_pos[:] = (0.0, 0.0)
        return w
    w.pos[0] = (0.0, 0.0)
    w.body[0] = 0.0
    w.pos[1] = (8.0, -4.0)
    w.body[1] = 180.0
    w.pos[11] = (12.0, 6.0)
    w.body[11] = 180.0
    w.ball_pos[:] = (5.0, 1.0)
    w.play_mode = "play_on"
    return w


def _see(w, version: float, rng) -> str:
    synch = version >= 18
    va = SP.visible_angle * ((4.0 / 3.0) if synch else 1.0)
    return see_messages_world(w, [0], version, SP, rng, visible_angles=va)[0]


@pytest.mark.parametrize("key", VERSIONS)
def test_see_play_on_placement_every_version(key: str) -> None:
    v = MESSAGES[key]
    version = float(v["version"])
    w = placement_world(version)
    rng = np.random.default_rng(3)
    for ref in v["see_samples_play_on"]:
        w.time = int(ref.split()[1])
        ours = _see(w, version, rng)
        assert compatible(ours, ref, version) == [], (ours, ref)


@pytest.mark.parametrize("key", VERSIONS)
def test_see_before_kick_off_every_version(key: str) -> None:
    """The last see at time 0 of the capture, the players at their home positions (the
    opponent only if it had connected by then)."""
    v = MESSAGES[key]
    version = float(v["version"])
    ref = [m for m in v["first_messages_after_handshake"] if m.startswith("(see")][-1]
    w = placement_world(version, pre_kick_off=True)
    w.active[11] = "OtherTeam" in ref
    ours = _see(w, version, np.random.default_rng(4))
    assert compatible(ours, ref, version) == [], (ours, ref)


@pytest.mark.parametrize("key", VERSIONS)
def test_sense_body_every_version(key: str) -> None:
    v = MESSAGES[key]
    version = float(v["version"])
    w = placement_world(version)
    for ref in v["sense_body_samples_play_on"]:
        w.time = int(ref.split()[1])
        assert sense_body_message(w, 0, version, SP) == ref


def test_basic_trace_see_and_sense_body() -> None:
    """Replay the v15 trace through the physics; every see and sense_body must match.

    A see of time T that reached the client in entry T was sent before the think phase, one
    that reached it in entry T+1 after it (after the trainer's moves of time T).
    """
    trace = load_json("rcss_trace_basic.json")
    cycles = trace["cycles"]
    arrived: dict[tuple[int, bool], list[str]] = {}
    for c in cycles:
        for s in c["see_raw_received_this_cycle"]:
            t = int(s.split()[1])
            arrived.setdefault((t, t < c["time"]), []).append(s)
    rng = np.random.default_rng(5)
    w = one_player_world(PARAMS, -20.0, 0.0)
    w.team_names[0] = "ProbeTeam"
    w.time = 0
    physics.move_ball(w, -5.0, 10.0)
    failures: list = []
    checked = 0

    def check(t: int, after_think: bool) -> None:
        nonlocal checked
        for ref in arrived.get((t, after_think), []):
            ours = see_messages_world(w, [0], 15.0, SP, rng)[0]
            errs = compatible(ours, ref, 15.0)
            checked += 1
            if errs:
                failures.append((t, errs, ours, ref))

    check(0, True)
    physics.step(w, None, rng, PARAMS)
    for entry in cycles:
        t = entry["time"]
        assert w.time == t
        assert sense_body_message(w, 0, 15.0, SP) == entry["sense_body_raw"], t
        reset_collision_flags(w)
        check(t, False)
        apply_trainer_moves(w, entry["commands"]["trainer"], PARAMS)
        check(t, True)
        physics.step(w, commands_for(0, entry["commands"]["player"]), rng, PARAMS)
    assert checked >= 40
    assert not failures, failures[:3]
