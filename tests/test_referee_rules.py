"""Each referee rule of rcssserver 19, with positions set by the trainer and steps run in process.

Expected positions and play modes come from rcssserver's referee.cpp (award*, callOffside,
callCatchFault, ...); see server/referee/referee.py for the constants.
"""

from __future__ import annotations

from server.physics.world import BACK_PASS, FREE_KICK_FAULT, RED_CARD, YELLOW_CARD, slot_of
from tests.refharness import Match


def play_on(m: Match) -> None:
    m.mode("play_on")


def test_goal_scored_announced_and_kick_off_after_wait(match) -> None:
    m = match()
    play_on(m)
    m.move("l", 2, -10, 0)
    m.move("r", 2, 10, 0)
    m.ball(50, 0, 2.5, 0)
    m.step(2)
    assert m.w.play_mode == "goal_l"
    assert list(m.w.score) == [1, 0]
    assert "goal_l_1" in m.messages() and "goal_l" not in m.messages()
    t = m.w.time
    m.step(50)  # AFTER_GOAL_WAIT is 50 cycles after the goal's own
    assert m.w.play_mode == "goal_l" and m.w.time == t  # the clock stands still
    m.step(1)
    assert m.w.play_mode == "kick_off_r"
    assert tuple(m.w.ball_pos) == (0.0, 0.0)
    assert m.w.time == t + 1


def test_ball_past_the_post_is_a_goal_kick_not_a_goal(match) -> None:
    m = match()
    play_on(m)
    m.move("l", 2, 40, 20)  # the left player kicks it out over the right goal line
    m.ball(40.5, 20)
    m.command("l", 2, "(kick 100 0)")
    m.step(10)
    assert m.w.play_mode == "goal_kick_r"
    assert list(m.w.score) == [0, 0]
    # Referee::awardGoalKick: the corner of the goal area on the ball's side
    assert tuple(m.w.ball_pos) == (52.5 - 5.5, 18.32 / 2)


def test_corner_kick_when_the_defender_touched_it_last(match) -> None:
    m = match()
    play_on(m)
    m.move("r", 2, 40, -20, 0)
    m.ball(40.5, -20)
    m.command("r", 2, "(kick 100 0)")  # body 0 for the right side is towards +x
    m.step(10)
    assert m.w.play_mode == "corner_kick_l"
    assert tuple(m.w.ball_pos) == (52.5 - 1.0, -34.0 + 1.0)


def test_kick_in_for_the_other_team_at_the_touch_line(match) -> None:
    m = match()
    play_on(m)
    m.move("l", 2, 0, 30, 90)
    m.ball(0, 30.5)
    m.command("l", 2, "(kick 60 0)")
    m.step(6)
    assert m.w.play_mode == "kick_in_r"
    assert m.w.ball_pos[1] == 34.0 and abs(m.w.ball_pos[0]) < 1e-9
    # the kicking side's players are cleared from the ball (KICK_OFF_CLEAR_DISTANCE + size)
    d = ((m.w.pos[slot_of(0, 2)] - m.w.ball_pos) ** 2).sum() ** 0.5
    assert d >= 9.15


def test_goalie_catch_gives_free_kick_and_ball_catcher(match) -> None:
    m = match(goalie_max_moves=2)
    play_on(m)
    m.move("l", 1, -45, 0)
    m.ball(-44.2, 0)
    m.command("l", 1, "(catch 0)")
    m.step(1)
    goalie = slot_of(0, 1)
    assert m.w.play_mode == "free_kick_l"
    assert m.w.ball_catcher == goalie
    assert "goalie_catch_ball_l" in m.messages()
    for x in (-40, -41):
        m.command("l", 1, f"(move {x} 5)")
        m.step(1)
        assert m.w.pos[goalie][0] == x
    m.command("l", 1, "(move -30 5)")  # a third move: too many
    m.step(1)
    assert m.w.pos[goalie][0] == -41
    m.command("l", 1, "(kick 50 0)")
    m.step(1)
    assert m.w.play_mode == "play_on" and m.w.ball_catcher == -1


def test_catch_outside_the_penalty_area_is_a_catch_fault(match) -> None:
    m = match()
    play_on(m)
    m.move("l", 1, -30, 0)
    m.ball(-29.2, 0)
    m.command("l", 1, "(catch 0)")
    m.step(1)
    assert m.w.play_mode == "catch_fault_l"
    m.step(29)  # the fault's own cycle plus 29: the wait is 30
    assert m.w.play_mode == "catch_fault_l"
    m.step(1)
    assert m.w.play_mode == "free_kick_r"


def test_back_pass_then_indirect_free_kick(match) -> None:
    m = match()
    play_on(m)
    m.move("l", 1, -48, 0)
    m.move("l", 2, -40, 0, 180)
    m.ball(-40.7, 0)
    m.command("l", 2, "(kick 30 0)")
    m.step(1)
    for _ in range(20):
        if ((m.w.ball_pos - m.w.pos[slot_of(0, 1)]) ** 2).sum() < 1.0:
            break
        m.step(1)
    m.command("l", 1, "(catch 0)" if m.w.ball_pos[0] > m.w.pos[slot_of(0, 1)][0]
              else "(catch 180)")
    m.step(1)
    assert m.w.play_mode == "back_pass_l"
    assert m.w.shown_state[slot_of(0, 2)] & BACK_PASS
    m.step(29)
    assert m.w.play_mode == "back_pass_l"
    m.step(1)
    assert m.w.play_mode == "indirect_free_kick_r"


def test_offside_then_free_kick_to_the_defenders(match) -> None:
    m = match(n_left=3)
    play_on(m)
    m.move("r", 1, 40, 0)
    m.move("r", 2, 10, 10)  # second-last defender at x = 10
    m.ball(0.7, 0)  # the ball first: a player put on the ball is pushed off at random
    m.move("l", 2, 0, 0)
    m.move("l", 3, 20, -5, 180)  # beyond the line when the pass is made
    m.command("l", 2, "(kick 100 0)")
    m.step(1)
    assert m.w.play_mode == "play_on"
    m.ball(19.4, -5)  # the trainer hands the pass on: no kick, the offside marks stay
    m.command("l", 3, "(kick 20 180)")
    m.step(1)
    assert m.w.play_mode == "offside_l"
    assert tuple(m.w.ball_pos) == (10.0, -5.0)  # the offside line, at the player's y
    m.step(29)
    assert m.w.play_mode == "offside_l"
    m.step(1)
    assert m.w.play_mode == "free_kick_r"


def test_free_kick_fault_when_the_taker_dribbles(match) -> None:
    m = match()
    m.mode("free_kick_l")
    m.ball(0.6, 0)  # the ball first: a player put on the ball is pushed off at random
    m.move("l", 2, 0, 0)
    m.command("l", 2, "(kick 10 0)")
    m.step(1)
    assert m.w.play_mode == "play_on"
    m.command("l", 2, "(dash 100)")
    m.step(1)
    m.command("l", 2, "(kick 10 0)")
    m.step(1)
    assert m.w.play_mode == "free_kick_fault_l"
    assert m.w.shown_state[slot_of(0, 2)] & FREE_KICK_FAULT
    m.step(29)
    assert m.w.play_mode == "free_kick_fault_l"
    m.step(1)
    assert m.w.play_mode == "free_kick_r"


def charge(m: Match, intentional: bool) -> None:
    """The right player 2 dribbles towards +x (it dashed last cycle), the left player 2 tackles
    it from behind: the charged player is between the tackler and the ball, facing the ball."""
    play_on(m)
    m.command("r", 2, "(dash 30)")
    m.step(1)
    m.move("r", 2, -0.4, 0.0, 0)
    m.move("l", 2, -1.0, 0.0, 0)
    m.ball(0.3, 0.0)
    m.command("l", 2, "(tackle 0 on)" if intentional else "(tackle 0)")
    m.step(1)


def test_tackle_on_a_dashing_ball_holder_is_a_foul(match) -> None:
    m = match(foul_detect_probability=1.0, red_card_probability=0.0)
    charge(m, intentional=False)
    assert m.w.play_mode == "foul_charge_l"
    assert m.w.foul_count[slot_of(0, 2)] == 1
    # Referee::callFoul: the free kick where the tackler was
    assert tuple(m.w.ball_pos) == (-1.0, 0.0)
    m.step(29)
    assert m.w.play_mode == "foul_charge_l"
    m.step(1)
    assert m.w.play_mode == "free_kick_r"


def test_intentional_foul_gives_a_yellow_then_a_red_card(match) -> None:
    m = match(foul_detect_probability=1.0, red_card_probability=0.0)
    tackler = slot_of(0, 2)
    charge(m, intentional=True)
    assert m.w.state[tackler] & YELLOW_CARD and m.w.play_mode == "foul_charge_l"
    m.step(30)
    charge(m, intentional=True)
    assert m.w.state[tackler] & RED_CARD
    assert "yellow_card_l_2" in m.messages() and "red_card_l_2" in m.messages()
    assert not m.w.active[tackler]  # sent off


def test_drop_ball_when_a_free_kick_is_not_taken(match) -> None:
    m = match(drop_ball_time=20)
    m.ball(10, 10)
    m.mode("free_kick_r")
    m.step(19)
    assert m.w.play_mode == "free_kick_r"
    m.step(1)
    assert m.w.play_mode == "play_on"
    assert m.messages()[-2:] == ["drop_ball", "play_on"]


def test_ball_stuck_gives_a_drop_ball(match) -> None:
    m = match(drop_ball_time=15, ball_stuck_area=3.0)
    play_on(m)
    m.ball(5, 5)
    m.step(16)
    assert "drop_ball" in m.messages()
    assert m.w.play_mode == "play_on"


def test_goal_kick_becomes_play_on_once_the_ball_leaves_the_area(match) -> None:
    m = match()
    m.ball(50, 5)
    m.mode("goal_kick_r")
    m.move("r", 1, 48, 3, 180)
    m.ball(47.3, 3)
    m.command("r", 1, "(kick 100 0)")
    for _ in range(15):
        m.step(1)
        if m.w.play_mode == "play_on":
            break
    assert m.w.play_mode == "play_on"
    assert m.w.ball_pos[0] < 52.5 - 16.5


def test_halves_time_over_and_game_over_wait(match) -> None:
    # half_time=1 s is 10 cycles; two halves, no extra time
    m = match(auto_mode=True, half_time=1, nr_normal_halfs=2, nr_extra_halfs=0,
              kick_off_wait=3, connect_wait=5, game_over_wait=4, penalty_shoot_outs=False)
    m.step(5)  # fewer than 22 players: connect_wait runs out
    assert m.w.play_mode == "kick_off_l"
    m.mode("play_on")
    m.step(10)
    assert m.w.time == 10 and m.w.play_mode == "before_kick_off"
    assert "half_time" in m.messages()
    m.step(2)  # kick_off_wait counts from the half-time cycle itself
    assert m.w.play_mode == "kick_off_r"
    m.mode("play_on")
    m.step(10)
    assert m.w.play_mode == "time_over" and m.w.time == 20
    assert m.messages()[-2:] == ["time_up", "time_over"]
    m.step(2)  # game_over_wait counts from the time_over cycle itself
    assert m.st.alive
    m.step(1)
    assert not m.st.alive


def test_referee_off_in_coach_mode_without_coach_w_referee(match) -> None:
    m = match(coach_w_referee=False)
    play_on(m)
    m.ball(40, 0, 3, 0)
    m.step(10)
    assert m.w.play_mode == "play_on" and list(m.w.score) == [0, 0]
    m.move("l", 1, -45, 0)
    m.ball(-44.2, 0)
    m.command("l", 1, "(catch 0)")
    m.step(1)
    assert "goalie_catch_ball_l" in m.messages()  # the stadium still announces the catch
    assert m.w.play_mode == "play_on"


def test_illegal_defense_when_too_many_defenders_stay_in_front_of_goal(match) -> None:
    m = match(n_left=3, illegal_defense_number=2, illegal_defense_duration=3)
    play_on(m)
    m.move("r", 2, 10, 0, 180)
    m.move("l", 2, -45, -5)
    m.move("l", 3, -45, 5)
    m.ball(9.4, 0)
    m.command("r", 2, "(kick 10 180)")  # the right team played the ball last
    m.step(1)
    m.ball(-5, 0)  # into the left half
    m.step(2)
    assert m.w.play_mode == "play_on"
    m.step(1)
    assert m.w.play_mode == "illegal_defense_l"
    assert tuple(m.w.ball_pos) == (-41.5, 0.0)
    m.step(30)  # called in the step's analysis: the 30-cycle wait starts with the next step
    assert m.w.play_mode == "illegal_defense_l"
    m.step(1)
    assert m.w.play_mode == "free_kick_r"
