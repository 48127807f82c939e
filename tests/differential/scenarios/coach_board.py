"""Coaches' messages on the monitors' board and in the game log (issue 10): with ``send_comms``
and ``record_messages`` on, rcssserver puts the trainer's ``say`` (as the referee), an online
coach's freeform message (protocol below 7) and a CLang message (7 and up, with the cycle the
coach said it) on every monitor's message board and in the game log's ``(msg ...)`` lines;
before kick-off only the board has them. A long freeform message shows where the line is cut.
"""

from __future__ import annotations

from tests.differential.scenarios.base import Script, monitor, olcoach, player, scenario, trainer


def _coach_board() -> dict:
    s = Script()
    s.at(1, "trainer", '(say "before kick off")')
    s.at(1, "cl", "(say hello_before)")
    s.at(1, "cr", '(say (freeform "right before"))')
    s.at(3, "trainer", "(change_mode play_on)")
    s.at(5, "trainer", "(say trainer_in_play)")
    s.at(6, "cr", '(say (info (10 (true) (do our {1} (pos (pt 0 0))))))')
    s.at(7, "cr", '(say (advice (20 (bpos (rec (pt -10 -10) (pt 10 10))) '
         '(dont opp {2 3} (mark {4})))))')
    s.at(9, "trainer", "(change_mode free_kick_l)")
    s.at(10, "cl", "(say " + "w" * 120 + ")")
    s.at(11, "cr", '(say (define (definec "c1" (true))))')
    s.at(13, "trainer", "(change_mode play_on)")
    clients = [trainer(15), player("l1", "Left", 19), player("r1", "Right", 19),
               olcoach("cl", "Left", 6), olcoach("cr", "Right", 19),
               monitor("m4", 4), monitor("mj", -1)]
    return scenario("coach_board", "coaches' messages (the trainer's say, a freeform say "
                    "below protocol 7, CLang) on the monitors' board and in the game log, "
                    "with send_comms and record_messages", clients, s, 18,
                    params=["server::send_comms=true", "server::record_messages=true",
                            "server::game_logging=true", "server::clang_mess_delay=2"],
                    keep_files=["*.rcg"])


SCENARIOS = [_coach_board()]
