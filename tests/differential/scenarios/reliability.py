"""Odd paths of the init ports (issue 15): rcssserver's answer to each, captured.

``reconnect_odd_paths``: a reconnect with a 4,873-digit number (sscanf's ``%d`` clamps it; no
such player), malformed reconnects before kick-off (rcssserver answers illegal_command_form and
then, going on with what sscanf left unset, no_such_team_or_player), and any reconnect during
play_on (refused before it is parsed). ``olcoach_odd_paths``: a v5 online coach gets
``(init ok)`` without a side; after a team's coach says bye, another coach for that team gets
``(error connection_failed)`` (rcssserver reconnects the closed socket without reopening it).
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, olcoach, player, scenario, trainer


def _odd(name: str, init: str, connect: int) -> dict:
    return {"name": name, "kind": "player", "init": init, "connect": connect}


def _reconnect_odd_paths() -> dict:
    huge = "9" * 4873
    clients = [trainer(15), player("a1", "Left", 15), player("b1", "Right", 15),
               _odd("huge", f"(reconnect Left {huge})", 1),
               _odd("huge_neg", f"(reconnect Left -{huge})", 1),
               _odd("no_unum", "(reconnect Left)", 2),
               _odd("no_team", "(reconnect )", 2),
               _odd("playon_bad", "(reconnect Left)", 5),
               _odd("playon_good", "(reconnect Left 1)", 5),
               _odd("playon_huge", f"(reconnect Left {huge})", 6)]
    s = Script()
    s.at(3, "trainer", "(change_mode play_on)")
    return scenario("reconnect_odd_paths", "reconnect with a 4,873-digit unum, malformed "
                    "reconnects before kick-off and any reconnect during play_on", clients, s, 8)


def _olcoach_odd_paths() -> dict:
    clients = [trainer(15), player("a1", "Left", 15), player("b1", "Right", 15),
               olcoach("coach_v5", "Left", 5, connect=1), olcoach("coach_r", "Right", 15,
                                                                  connect=1),
               olcoach("coach_r_again", "Right", 15, connect=4),
               olcoach("coach_l_second", "Left", 15, connect=4)]
    s = Script()
    s.at(2, "coach_r", "(bye)")
    return scenario("olcoach_odd_paths", "a v5 online coach's init reply; a second coach for a "
                    "team whose coach said bye; a second coach while one is connected",
                    clients, s, 6)


SCENARIOS = [_reconnect_odd_paths(), _olcoach_odd_paths()]
