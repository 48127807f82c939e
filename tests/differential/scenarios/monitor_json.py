"""The JSON monitor protocol (issue 10): ``(dispinit version -1)`` and rcssserver's answers to
other monitor versions.

``monitor_json``: a JSON monitor through a short game: the init documents (server_param,
player_param, every player_type), a show each cycle while players dash, turn, turn their necks,
point, change view and focus, the trainer moving the ball and changing play modes and team
names appearing; the message board (``send_comms``: the referee's and players' messages), the
monitor's own commands and their replies, a command without its NUL (the warning), malformed
ones.  ``monitor_odd_versions``: versions -2, -1.5 (C's cast makes it -1: JSON), 0, 0.5, 5.5,
6, a version that is no number, a huge one.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, monitor, player, scenario, trainer


def _monitor_json() -> dict:
    s = Script()
    s.at(1, "trainer", "(move (ball) 10 5 0 0.5 -0.25)", "(move (player Left 1) -10 0 45 0 0)",
         "(move (player Right 1) 12.3456 -7.5 -135 0 0)")
    s.at(2, "trainer", "(change_mode play_on)")
    s.at(3, "l1", "(dash 100)")
    s.at(4, "r1", "(turn 60)", "(turn_neck 45)")
    s.at(5, "l1", "(pointto 20 30)")
    s.at(6, "l1", "(change_view wide)")
    s.at(7, "r1", "(change_view narrow low)")
    s.at(8, "l1", "(attentionto opp 1)")
    s.at(9, "r1", "(change_focus 10 20)")
    s.at(10, "l1", "(say hello_monitor)")
    s.at(11, "mon", "(dispfoul 160 80 1)")                          # a free kick for the left
    s.at(13, "mon", "(dispfoul 0 0 0)")                              # a drop ball
    s.at(15, "mon", "(change_mode kick_in_r)")
    s.at(16, "mon", "(move (ball) -20.5 3.25 0 0 0)")
    s.at(17, "mon", "(dispfoul 1 2)", "(foo)", "((")
    s.at(18, "mon", "(check_ball)")
    s.at(19, "trainer", "(change_mode play_on)", "(move (ball) 30 -20 0 2.5 1.5)")
    s.at(20, "l1", "(dash 100 90)")
    s.at(21, "r1", "(kick 50 0)", "(dash -50)")
    s.at(22, "mon", "(recover)")
    s.at(23, "mon", "(dispdiscard 1 5)", "(dispdiscard 3 1)")  # nobody; a bad side
    s.at(24, "trainer", "(change_mode goal_kick_l)")
    s.at(26, "mon", "(start)")
    clients = [trainer(15), player("l1", "Left", 19), player("r1", "Right", 19),
               monitor("mon", -1)]
    clients.append({"name": "raw", "kind": "monitor", "init": "(dispinit version -1)",
                    "connect": 12, "no_nul": True})
    s.at(13, "raw", "(dispfoul 0 0 0)")
    return scenario("monitor_json", "a JSON monitor ((dispinit version -1)): the init documents, "
                    "shows of a short game with every player field, message boards, the "
                    "monitor's commands, malformed ones, a command without its NUL",
                    clients, s, 30, params=["server::send_comms=true"])


def _odd_versions() -> dict:
    versions = ["-2", "-1.5", "0", "0.5", "5.5", "6", "x", "99999999999", "-1e300"]
    clients = [trainer(15), player("p", "Left", 19)]
    for k, v in enumerate(versions):
        clients.append({"name": f"mon{k}", "kind": "monitor",
                        "init": f"(dispinit version {v})", "connect": 1})
    s = Script()
    s.at(2, "trainer", "(change_mode play_on)")
    return scenario("monitor_odd_versions", "monitor inits of versions -2, -1.5 (JSON), 0, 0.5, "
                    "5.5, 6, not a number, huge, -1e300", clients, s, 4)


SCENARIOS = [_monitor_json(), _odd_versions()]
