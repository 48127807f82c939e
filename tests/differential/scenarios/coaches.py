"""Every trainer and online-coach command, with malformed variants, and what players hear."""

from __future__ import annotations

from tests.differential.scenarios.base import (
    BAD_TRAINER_INPUT,
    Script,
    olcoach,
    player,
    scenario,
    trainer,
)


def _trainer_commands(v: int) -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(ear on)", "(look)", "(team_names)", "(check_ball)")
    s.at(1, "trainer", "(move (player Left 1) -10 5 45)", "(move (player Right 1) 10 -5 -135)",
         "(move (ball) 1 2 0 0.5 -0.5)", "(look)")
    s.at(2, "trainer", "(change_mode play_on)", "(check_ball)")
    s.at(3, "trainer", '(say "trainer speaks")', "(say plain_word)")
    s.at(4, "trainer", "(change_mode free_kick_l)", "(look)")
    s.at(5, "trainer", "(change_mode corner_kick_r)")
    s.at(6, "trainer", "(change_mode play_on)")
    s.at(7, "a1", "(dash 100)")
    s.at(8, "trainer", "(recover)", "(check_ball)")
    s.at(9, "trainer", "(change_player_type Left 1 3)", "(change_player_type Right 1 17)",
         "(change_player_type Left 2 1)", "(change_player_type Right 1 18)")
    s.at(10, "trainer", "(move (player Left 1) 52 33.9)", "(move (ball) 60 40)", "(check_ball)")
    s.at(11, "trainer", "(move (ball) 0 0 0 0 0)", "(check_ball)", "(move (player Left 1) 1 1)")
    s.at(12, "trainer", "(eye off)")
    s.at(14, "trainer", "(eye on)", "(ear off)")
    s.at(15, "a1", "(say heard)")
    s.at(16, "trainer", "(change_mode before_kick_off)", "(start)")
    for k, bad in enumerate(BAD_TRAINER_INPUT):
        s.at(18 + k // 4, "trainer", bad)
    s.at(23, "trainer", "(done)")
    clients = [trainer(v), player("a1", "Left", 15), player("b1", "Right", 15)]
    return scenario(f"trainer_commands_v{v}", f"every trainer command at trainer version {v}: "
                    "move, change_mode, check_ball, look, team_names, eye, ear, say, recover, "
                    "start, change_player_type, done; malformed ones", clients, s, 26)


def _olcoach_commands(v: int) -> dict:
    s = Script()
    s.at(0, "coach_l", "(eye on)", "(look)", "(team_names)", "(check_ball)")
    s.at(0, "trainer", "(eye on)")
    s.at(1, "coach_l", "(change_player_type 1 2)", "(change_player_type 2 19)",
         "(change_player_type 9 1)")
    s.at(1, "coach_r", "(change_player_types (1 3) (2 4))")
    s.at(2, "coach_l", '(say (freeform "hold the line"))')
    s.at(2, "coach_r", "(team_graphic (0 0 \"8 8 1 1\" \"a c #000000\" \"aaaaaaaa\"))")
    s.at(3, "trainer", "(change_mode play_on)")
    s.at(5, "coach_l", '(say (freeform "during play"))', "(look)")
    s.at(6, "coach_l", "(say (info (10 (true) \"text\")))",
         "(say (advice (10 (true) (do our {1} (pos (pt 0 0))))))")
    s.at(7, "coach_r", "(say (define (definec \"c1\" (true))))", "(say (meta (ver 8)))")
    s.at(8, "coach_l", "(eye off)", "(check_ball)")
    s.at(9, "coach_l", "(foo)", "((", "(say)", "(change_player_type 99 1)",
         "(change_player_type 1 99)", "(look more)")
    s.at(10, "trainer", "(change_mode before_kick_off)")
    s.at(11, "coach_l", "(change_player_type 1 5)")
    s.at(12, "coach_l", "(done)")
    # the players first: an online coach can only join a team that exists
    clients = [trainer(15), player("a1", "Left", 15), player("a2", "Left", 15),
               player("b1", "Right", v), olcoach("coach_l", "Left", v),
               olcoach("coach_r", "Right", v)]
    return scenario(f"olcoach_commands_v{v}", f"every online-coach command at version {v}: "
                    "eye, look, team_names, check_ball, change_player_type(s), say (freeform, "
                    "info, advice, define, meta), team_graphic, malformed ones; what players "
                    "hear", clients, s, 16)


SCENARIOS = [_trainer_commands(v) for v in (5, 8, 15, 19)]
SCENARIOS += [_olcoach_commands(v) for v in (5, 8, 15, 19)]
