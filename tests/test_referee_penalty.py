"""The penalty shoot-out after a drawn match (server/referee/penalty.py), in process."""

from __future__ import annotations

import math

from server.logs.monitor import team_text
from server.physics.world import slot_of
from tests.refharness import Match


def drawn_match(**sp) -> Match:
    args = {"auto_mode": True, "half_time": 1, "nr_normal_halfs": 2, "nr_extra_halfs": 0,
            "kick_off_wait": 1, "connect_wait": 1, "game_over_wait": 3,
            "penalty_shoot_outs": True, **sp}
    return Match(3, 3, **args)


def run_until(m: Match, pred, limit: int = 400) -> None:
    for _ in range(limit):
        if m.w.play_mode.startswith("kick_off"):
            m.mode("play_on")
        if pred():
            return
        m.step(1)
    raise AssertionError(f"not reached; mode {m.w.play_mode} at {m.w.time}")


def test_a_scored_penalty_and_a_missed_one_decide_the_match() -> None:
    m = drawn_match(pen_nr_kicks=1, pen_max_extra_kicks=0)
    try:
        run_until(m, lambda: m.w.play_mode.startswith("penalty_setup"))
        assert m.w.time == 20 and list(m.w.score) == [0, 0]
        onfield = [x for x in m.messages() if x.startswith("penalty_onfield_")]
        assert len(onfield) == 1
        goal_x = -52.5 if onfield[0].endswith("_l") else 52.5
        assert abs(m.w.ball_pos[0]) == 10.0 and m.w.ball_pos[0] * goal_x > 0
        run_until(m, lambda: m.w.play_mode.startswith("penalty_ready"))
        taker = 0 if m.w.play_mode.endswith("_l") else 1
        # the taker faces the goal beside the ball and shoots past the goalie
        bx = float(m.w.ball_pos[0])
        toward = 1.0 if goal_x > 0 else -1.0
        side = "l" if taker == 0 else "r"
        m.move(side, 2, bx - 0.5 * toward, 0.0, 0.0 if toward > 0 else 180.0)
        m.command(side, 2, f"(kick 100 {7 * toward})")
        m.step(1)
        assert m.w.play_mode == f"penalty_taken_{side}"
        run_until(m, lambda: not m.w.play_mode.startswith("penalty_taken"), 120)
        assert m.w.play_mode == f"penalty_score_{side}"
        assert m.st.referee.penalty[taker][:2] == [1, 1]
        assert team_text(m.st).endswith(("1 0 0 0", "0 0 1 0"))
        # the other team never kicks: its penalty times out as a miss, and the match is over
        run_until(m, lambda: m.w.play_mode == "time_over", 400)
        assert m.st.referee.penalty[1 - taker][:2] == [0, 1]
        assert f"penalty_winner_{side}" in m.messages()
        m.step(3)
        assert not m.st.alive
    finally:
        m.close()


def test_all_missed_ends_in_a_draw_after_the_extra_kicks() -> None:
    m = drawn_match(pen_nr_kicks=1, pen_max_extra_kicks=1, pen_setup_wait=5)
    try:
        run_until(m, lambda: m.w.play_mode == "time_over", 400)
        assert m.messages()[-2:] == ["penalty_draw", "time_over"]
        assert sum(p[1] for p in m.st.referee.penalty) == 5  # 2 * (1 + 1) + 1 kicks
    finally:
        m.close()


def test_players_are_placed_for_the_kick() -> None:
    m = drawn_match(pen_setup_wait=3)
    try:
        run_until(m, lambda: m.w.play_mode.startswith("penalty_ready"))
        taker = 0 if m.w.play_mode.endswith("_l") else 1
        ball = m.w.ball_pos
        for u in (2, 3):
            s = slot_of(1 - taker, u)  # the defending team's field players: in the centre circle
            assert math.hypot(*m.w.pos[s]) <= 9.15
        near = [math.hypot(*(m.w.pos[slot_of(taker, u)] - ball)) for u in (2, 3)]
        assert min(near) <= 2.0 + 1e-9  # one taker at the ball
    finally:
        m.close()
