"""Handshakes of every protocol version 1–19, and clients that connect late.

``handshake_all_versions`` connects one player of each version (left team 1–11, right team
12–19 and a goalie) and a third team; the late scenarios connect a player after the online
coach has substituted player types, after kick-off, and after a goal.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, olcoach, player, scenario, trainer


def _all_versions() -> dict:
    clients = [trainer(15)]
    clients += [player(f"a{v}", "Left", v) for v in range(1, 12)]
    clients += [player(f"b{v}", "Right", v) for v in range(12, 20)]
    clients += [player("b_goalie", "Right", 15, goalie=True), player("c", "Third", 15),
                player("noversion", "Right", None), player("a12th", "Left", 15)]
    s = Script()
    for i, _v in enumerate(range(1, 12)):
        s.at(0, "trainer", f"(move (player Left {i + 1}) {-5 - 3 * i} {-10 + 2 * i} {10 * i})")
    for i, _v in enumerate(range(12, 20)):
        s.at(0, "trainer", f"(move (player Right {i + 1}) {5 + 3 * i} {10 - 2 * i} {180 - 10 * i})")
    s.at(0, "trainer", "(move (ball) 0 0)")
    s.at(2, "trainer", "(change_mode play_on)")
    return scenario("handshake_all_versions", "player handshakes of versions 1-19, (init Team) "
                    "without version, a goalie, a third team, a 12th player, then see and "
                    "sense_body of each version", clients, s, 6)


def _late_after_substitution() -> dict:
    clients = [trainer(15), player("a1", "Left", 15), player("b1", "Right", 15),
               olcoach("coach_l", "Left", 15), player("a2", "Left", 15, connect=4),
               player("b2", "Right", 18, connect=4), player("a3", "Left", 19, connect=5)]
    s = Script()
    s.at(1, "coach_l", "(change_player_type 2 3)", "(change_player_type 1 4)")
    s.at(2, "coach_l", "(change_player_type 3 5)")
    s.at(7, "trainer", "(change_mode play_on)")
    return scenario("late_after_substitution", "players that connect after the online coach "
                    "changed player types get the earlier change_player_type messages", clients,
                    s, 12)


def _late_after_kickoff() -> dict:
    clients = [trainer(15), player("a1", "Left", 15), player("b1", "Right", 19),
               player("a2", "Left", 19, connect=5), player("b2", "Right", 15, connect=7)]
    s = Script()
    s.at(0, "trainer", "(change_mode play_on)")
    s.at(3, "a1", "(dash 100)")
    s.at(6, "a2", "(dash 50)")
    return scenario("late_after_kickoff", "handshake, first see and sense_body of players that "
                    "connect during play_on (v15 and v19)", clients, s, 14)


def _late_after_goal() -> dict:
    clients = [trainer(15), player("a1", "Left", 15), player("b1", "Right", 15),
               player("a2", "Left", 18, connect=6)]
    s = Script()
    s.at(0, "trainer", "(change_mode play_on)")
    s.at(3, "trainer", "(change_mode goal_l)")
    s.at(9, "trainer", "(change_mode kick_off_r)")
    return scenario("late_after_goal", "a player that connects in goal_l, after a goal",
                    clients, s, 14)


SCENARIOS = [_all_versions(), _late_after_substitution(), _late_after_kickoff(),
             _late_after_goal()]
