"""Play-mode sets the physics needs (rcssserver's play-mode names, as ``world.play_mode`` holds)."""

from __future__ import annotations

# Stadium::step: modes in which objects move but time stands still until the mode changes.
STOPPED_MOVING_MODES = frozenset({
    "goal_l", "goal_r", "offside_l", "offside_r", "illegal_defense_l", "illegal_defense_r",
    "foul_charge_l", "foul_charge_r", "foul_push_l", "foul_push_r", "back_pass_l",
    "back_pass_r", "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l", "catch_fault_r",
})

# Player::kick: a kick in these modes is a KICK_FAULT with no effect.
KICK_FAULT_MODES = STOPPED_MOVING_MODES | {"before_kick_off", "time_over"}

# Player::tackle: a successful tackle in these modes does not move the ball.
TACKLE_NO_EFFECT_MODES = KICK_FAULT_MODES - {"catch_fault_l", "catch_fault_r"}

PENALTY_SHOOT_OUT_MODES = frozenset({
    "penalty_setup_l", "penalty_setup_r", "penalty_ready_l", "penalty_ready_r",
    "penalty_taken_l", "penalty_taken_r", "penalty_miss_l", "penalty_miss_r",
    "penalty_score_l", "penalty_score_r",
})

# Player::move: a player may place itself before kick-off and after a goal.
MOVE_MODES = frozenset({"before_kick_off", "goal_l", "goal_r"})

# rcssserver's PlayMode enum, in its order (the monitor protocol sends the index).
PLAY_MODES = (
    "", "before_kick_off", "time_over", "play_on", "kick_off_l", "kick_off_r", "kick_in_l",
    "kick_in_r", "free_kick_l", "free_kick_r", "corner_kick_l", "corner_kick_r", "goal_kick_l",
    "goal_kick_r", "goal_l", "goal_r", "drop_ball", "offside_l", "offside_r", "penalty_kick_l",
    "penalty_kick_r", "first_half_over", "pause", "human_judge", "foul_charge_l",
    "foul_charge_r", "foul_push_l", "foul_push_r", "foul_multiple_attack_l",
    "foul_multiple_attack_r", "foul_ballout_l", "foul_ballout_r", "back_pass_l", "back_pass_r",
    "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l", "catch_fault_r",
    "indirect_free_kick_l", "indirect_free_kick_r", "penalty_setup_l", "penalty_setup_r",
    "penalty_ready_l", "penalty_ready_r", "penalty_taken_l", "penalty_taken_r",
    "penalty_miss_l", "penalty_miss_r", "penalty_score_l", "penalty_score_r",
    "illegal_defense_l", "illegal_defense_r",
)
