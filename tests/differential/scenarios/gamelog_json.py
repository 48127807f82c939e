"""The JSON game log (issue 10): ``server::game_log_version=-1``, read from the server's
working directory when it has stopped (``keep_files``) and compared document by document: the
version and timestamp header, the parameter documents, play modes, team names and scores, a
show each cycle (with the command counts), a team graphic tile, the result message, the closing
team document, and the file's dated name.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, olcoach, player, scenario, trainer


def _gamelog_json() -> dict:
    s = Script()
    s.at(1, "trainer", "(move (ball) 10 5 0 0.5 -0.25)", "(move (player Left 1) -10 0 45 0 0)",
         "(move (player Right 1) 12.3456 -7.5 -135 0 0)")
    s.at(2, "trainer", "(change_mode play_on)")
    rows = " ".join(['"abababab"', '"babababa"'] * 4)
    s.at(2, "coach", f'(team_graphic (1 0 "8 8 2 1" "a c #000000" "b c #ff00ff" {rows}))')
    s.at(3, "l1", "(dash 100)")
    s.at(4, "r1", "(turn 60)", "(turn_neck 45)")
    s.at(5, "l1", "(pointto 20 30)")
    s.at(6, "l1", "(change_view wide)", "(say hello)")
    s.at(7, "r1", "(change_focus 10 20)")
    s.at(8, "trainer", "(change_mode kick_in_r)")
    s.at(10, "trainer", "(change_mode play_on)", "(move (ball) 30 -20 0 2.5 1.5)")
    s.at(11, "l1", "(dash 100 90)")
    s.at(12, "r1", "(kick 50 0)", "(tackle 20)")
    s.at(13, "trainer", "(team_names)", "(change_mode goal_kick_l)")
    clients = [trainer(15), player("l1", "Left", 19), player("r1", "Right", 19),
               olcoach("coach", "Left", 19)]
    return scenario("gamelog_json", "the JSON game log (game_log_version=-1): header, "
                    "parameters, play modes, teams, shows with command counts, a team graphic, "
                    "the result and closing documents, the dated name", clients, s, 16,
                    params=["server::game_logging=true", "server::game_log_version=-1"],
                    keep_files=["*.rcg"])


SCENARIOS = [_gamelog_json()]
