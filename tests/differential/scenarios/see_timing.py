"""When ``see`` comes, in every view mode and play mode, for the version classes that differ.

Before v18 ``see`` follows the 150 ms send_step schedule (its period scaled by the view width
and quality); from v18 (synch_see) it comes every 1, 2 or 3 cycles for narrow, normal and wide.
Each scenario changes the view through all six modes, before kick-off and during play_on, and
through a stoppage (a kick-in) and a goal.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, player, scenario, trainer

MODES = ["narrow high", "normal high", "wide high", "narrow low", "normal low", "wide low"]


def _see_timing(v: int) -> dict:
    s = Script()
    s.at(0, "trainer", "(move (player Probe 1) -10 0 0)", "(move (ball) 0 0)")
    phase = 1
    for mode in MODES[:3]:  # before kick-off
        s.at(phase, "p", f"(change_view {mode})")
        phase += 3
    s.at(phase, "trainer", "(change_mode play_on)")
    phase += 1
    for mode in MODES:
        s.at(phase, "p", f"(change_view {mode})")
        phase += 7
    s.at(phase, "trainer", "(change_mode kick_in_l)")
    s.at(phase + 2, "p", "(change_view wide high)")
    s.at(phase + 5, "trainer", "(change_mode play_on)")
    phase += 8
    s.at(phase, "trainer", "(change_mode goal_l)")
    s.at(phase + 4, "trainer", "(change_mode kick_off_r)")
    s.at(phase + 6, "trainer", "(change_mode play_on)")
    phase += 10
    clients = [trainer(15), player("p", "Probe", v), player("o", "Other", 15)]
    return scenario(f"see_timing_v{v}", f"see times at protocol {v} in all six view modes, "
                    "before kick-off, play_on, kick_in and after a goal", clients, s, phase)


SCENARIOS = [_see_timing(v) for v in (7, 12, 15, 18, 19)]
