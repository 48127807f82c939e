"""fullstate layouts v5 / v8 / v13 / v14 / v18 (rcssserver's FullStateSenderPlayerV5..V18)."""

from __future__ import annotations

from physics_refdata import reference_params

from server.physics.world import enable_player, new_world
from server.sensors.fullstate import fullstate_message

PARAMS = reference_params()
SP = PARAMS.sp


def _world():
    w = new_world(SP, PARAMS.types)
    w.team_names[:] = ["A", "B"]
    enable_player(w, 0, SP, PARAMS.types, goalie=True)
    enable_player(w, 12, SP, PARAMS.types)
    w.pos[0] = (1.23456, 2.5)
    w.pos[12] = (-3.0, 4.0)
    w.body[12] = 180.0
    w.ball_pos[:] = (0.1, 0.2)
    w.ball_vel[:] = (0.5, -0.25)
    w.kick_cycles[:] = -1
    w.score[:] = (2, 1)
    w.time = 77
    w.play_mode = "play_on"
    w.arm_timer[12] = 3
    w.arm_dest[12] = (0.0, 8.0)
    w.card[12] = 1
    w.tackle_cycles[0] = 2
    return w


HEAD = "(fullstate 77 (pmode play_on) (vmode high normal)"
ARM0 = " (arm (movable 0) (expires 0) (target 0 0) (count 0))"


def test_v5_quantised_positions_and_score_quirk() -> None:
    assert fullstate_message(_world(), 0, 5, SP) == (
        HEAD + " (score 1 0) (ball 0.1 0.2 0.5 -0.25)"
        " (l_1 1.235 2.5 0 0 0 0 8000 1 1) (r_2 -3 4 0 0 180 0 8000 1 1))")


def test_v8_counts_arm_types_and_pointing() -> None:
    assert fullstate_message(_world(), 0, 8, SP) == (
        HEAD + " (count 0 0 0 0 0 0 0 0)" + ARM0 + " (score 2 1) ((b) 0.1 0.2 0.5 -0.25)"
        " ((p l 1 g) 1.23456 2.5 0 0 0 0 (stamina 8000 1 1))"
        " ((p r 2 0) -3 4 0 0 180 0 5 -2.2143 (stamina 8000 1 1)))")


def test_v13_capacity_and_state_v14_cards() -> None:
    w = _world()
    assert fullstate_message(w, 0, 13, SP).endswith(
        " ((p l 1 g) 1.23456 2.5 0 0 0 0 (stamina 8000 1 1 130600) t)"
        " ((p r 2 0) -3 4 0 0 180 0 5 -2.2143 (stamina 8000 1 1 130600)))")
    assert fullstate_message(w, 0, 14, SP).endswith(
        " ((p l 1 g 0) 1.23456 2.5 0 0 0 0 (stamina 8000 1 1 130600) t)"
        " ((p r 2 0) -3 4 0 0 180 0 5 -2.2143 (stamina 8000 1 1 130600) y))")


def test_v18_focus_point_change_focus_count_and_own_view() -> None:
    w = _world()
    w.focus_dist[0] = 4.5
    w.focus_dir[0] = 10.0
    w.change_focus_count[12] = 3
    msg = fullstate_message(w, 12, 18, SP)
    assert msg.startswith(HEAD + " (count 0 0 0 0 0 0 0 0 3)"
                          " (arm (movable 2) (expires 17) (target 5 -127) (count 0)) (score 1 2)")
    assert " ((p l 1 g 0) 1.23456 2.5 0 0 0 0 (focus_point 4.5 10) (stamina 8000 1 1 130600) t)" in msg
    assert fullstate_message(w, 0, 4, SP) == ""
