"""The see and sense_body layouts of the protocol versions not captured from rcssserver.

Each version's difference is one rcssserver serializer/sender subclass: long names before v6,
body direction from v4, head direction from v5, truncated directions before v7, pointing and the
tackle marker from v8, the kick marker from v13, outer flags from v4, the goalie marker only in
short names; sense_body fields by version (turn_neck v5, speed direction v6, catch/move/
change_view v7, arm/focus/tackle v8, collision v12, capacity v13, foul v14, change_focus and
focus_point v18).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from protocol.sensor_formats import LANDMARKS, sense_body_fields
from server.physics.world import World
from server.sensors.body_sensor import sense_body_message
from server.sensors.vision import Observers, SeeScene, see_messages

N = 22
_OBJ = re.compile(r"\(\(([^()]*)\)((?: [^ ()]+)*)\)")


def entries(msg: str) -> dict[str, list[str]]:
    return {m.group(1): m.group(2).split() for m in _OBJ.finditer(msg)}


def _scene(**kw) -> SeeScene:
    pos = np.zeros((N, 2))
    pos[1] = (5.0, 0.0)  # teammate: close enough for every field to be deterministic
    pos[11] = (8.0, 3.0)  # opponent goalie at 20.56 degrees
    body = np.zeros(N)
    body[1] = 90.0
    body[11] = -90.0
    active = np.zeros(N, bool)
    active[[0, 1, 11]] = True
    goalie = np.zeros(N, bool)
    goalie[11] = True
    return SeeScene(time=3, pos=pos, vel=np.zeros((N, 2)), body=body, neck=np.zeros(N), active=active,
                    ball_pos=np.array([2.0, 0.5]), ball_vel=np.zeros(2), team_names=("Left", "Right"),
                    goalie=goalie, **kw)


def see(version: float, high: bool = True, **kw) -> str:
    return see_messages(_scene(**kw), Observers.make([0], version, 90.0, high_quality=high), None,
                        np.random.default_rng(0))[0]


@pytest.mark.parametrize("version,n_values", [(3, 4), (4, 5), (5, 6)])
def test_long_names_and_player_fields_before_v6(version: int, n_values: int) -> None:
    e = entries(see(version))
    mate = e["player Left 2"]
    assert len(mate) == n_values
    assert mate[:4] == ["5", "0", "0", "0"]
    if version >= 4:
        assert mate[4] == "90"  # body direction relative to the observer's head
    assert "player Right 1" in e  # no goalie marker in long names
    assert "ball" in e and "flag c" in e and "flag p r c" in e and "line r" in e
    assert ("flag r 0" in e) == (version >= 4)  # outer flags are version 4 objects


def test_short_names_truncated_directions_v6_rounded_v7() -> None:
    e6, e7 = entries(see(6)), entries(see(7))
    assert e6['p "Right" 1 goalie'][1] == "20"  # 20.56 truncated
    assert e7['p "Right" 1 goalie'][1] == "21"  # rounded
    assert e6['p "Left" 2'] == ["5", "0", "0", "0", "90", "90"]
    assert "b" in e6 and "f p r c" in e6 and "l r" in e6


def test_pointing_and_tackle_from_v8_kick_marker_from_v13() -> None:
    pointing = np.zeros(N, bool)
    pointing[1] = True
    target = np.zeros((N, 2))
    target[1] = (5.0, 10.0)
    tackling = np.zeros(N, bool)
    tackling[1] = True
    kicked = np.zeros(N, bool)
    kicked[[1, 11]] = True
    kw = dict(pointing=pointing, point_target=target, tackling=tackling, kicked=kicked)
    assert entries(see(7, **kw))['p "Left" 2'] == ["5", "0", "0", "0", "90", "90"]
    m8 = entries(see(8, **kw))
    assert m8['p "Left" 2'][:6] == ["5", "0", "0", "0", "90", "90"]
    assert abs(int(m8['p "Left" 2'][6]) - 90) <= 6  # pointing: 90 deg plus ~1.25 deg noise
    assert m8['p "Left" 2'][7] == "t"
    assert m8['p "Right" 1 goalie'][-1] != "k"
    m13 = entries(see(13, **kw))
    assert m13['p "Left" 2'][-1] == "t"  # tackle wins over kick
    assert m13['p "Right" 1 goalie'][-1] == "k"


def test_low_quality_sends_directions_only() -> None:
    e = entries(see(15, high=False))
    assert e['p "Left" 2'] == ["0"]
    assert e["b"] == ["14"]
    assert e["l r"] == ["90"]
    assert all(len(v) == 1 for v in e.values())


def test_close_objects_in_capitals() -> None:
    pos = np.zeros((N, 2))
    pos[1] = (-2.0, 0.0)
    active = np.zeros(N, bool)
    active[[0, 1]] = True
    sc = SeeScene(time=1, pos=pos, vel=np.zeros((N, 2)), body=np.zeros(N), neck=np.zeros(N),
                  active=active, ball_pos=np.array([0.0, -1.0]), ball_vel=np.zeros(2),
                  team_names=("Left", "Right"))
    for version, names in ((5, ("Player", "Ball")), (15, ("P", "B"))):
        e = entries(see_messages(sc, Observers.make([0], version, 90.0), None, np.random.default_rng(0))[0])
        assert e[names[0]] == ["2", "180"] and e[names[1]] == ["1", "-90"]
    # the centre flag from 1 m behind it
    pos[0] = (1.0, 0.0)
    e = entries(see_messages(sc, Observers.make([0], 15, 90.0), None, np.random.default_rng(0))[0])
    assert e["F"] == ["1", "180"]


def test_all_landmarks_named_as_rcssserver() -> None:
    assert len(LANDMARKS) == 55 and sum(lm.goal for lm in LANDMARKS) == 2
    names = {lm.short_name for lm in LANDMARKS}
    assert {"(f c)", "(g l)", "(f p l t)", "(f t 0)", "(f b r 50)", "(f l b 30)", "(f r 0)"} <= names


def _world() -> World:
    w = World()
    w.active[0] = True
    w.stamina[0] = 7936.53
    w.effort[0] = 0.9
    w.capacity[0] = 120000.5
    w.vel[0] = (0.3, 0.4)
    w.body[0] = 30.0
    w.neck[0] = -20.0
    w.arm_timer[:] = 20
    w.focus_target[:] = -1
    w.kick_count[0] = 3
    w.turn_neck_count[0] = 2
    w.time = 9
    return w


@pytest.mark.parametrize("version", [3, 5, 6, 7, 8, 12, 13, 14, 18])
def test_sense_body_fields_by_version(version: int) -> None:
    msg = sense_body_message(_world(), 0, version)
    heads = re.findall(r"\((\w+)", msg)[1:]
    nested = {"movable", "expires", "target", "count", "charged", "card", "ball", "player", "post"}
    assert [h for h in heads if h not in nested] == list(sense_body_fields(version))
    assert msg.startswith("(sense_body 9 (view_mode high normal)")
    assert ("(stamina 7936.53 0.9 120000)" in msg) == (version >= 13)  # %g: 6 digits
    assert ("(stamina 7936.53 0.9)" in msg) == (version < 13)
    # speed 0.5 at 53.13 deg, minus body 30 and neck -20: 43.13 truncated to 43
    assert ("(speed 0.5 43)" in msg) == (version >= 6)
    assert ("(speed 0.5)" in msg) == (version < 6)
    assert ("(head_angle -20)" in msg) == (version >= 5)


def test_sense_body_arm_focus_collision_foul() -> None:
    w = _world()
    w.pos[0] = (1.0, 1.0)
    w.body[0] = 0.0
    w.neck[0] = 0.0
    w.arm_timer[0] = 2
    w.arm_dest[0] = (4.0, 5.0)
    w.arm_count[0] = 1
    w.focus_target[0] = 14
    w.focus_count[0] = 2
    w.tackle_cycles[0] = 7
    w.tackle_count[0] = 1
    w.collide_ball[0] = True
    w.collide_post[0] = True
    w.foul_cycles[0] = 4
    w.card[0] = 1
    w.focus_dist[0] = 12.5
    w.focus_dir[0] = -15.0
    msg = sense_body_message(w, 0, 18)
    assert "(arm (movable 3) (expires 18) (target 5 53) (count 1))" in msg
    assert "(focus (target r 4) (count 2))" in msg
    assert "(tackle (expires 7) (count 1))" in msg
    assert "(collision (ball) (post))" in msg
    assert "(foul (charged 4) (card yellow))" in msg
    assert msg.endswith("(focus_point 12.5 -15))")
