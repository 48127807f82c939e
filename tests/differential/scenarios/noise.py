"""Noise and randomness of rcssserver 19 as distributions over many draws.

Each scenario is a run of identical trials of ``period`` phases: the trainer puts the ball and
the players back in the same state, then the same command is sent, so each field of each phase
of a trial is one draw per trial, and ``compare.py`` compares its distribution with
rcssserver's (two-sample Kolmogorov-Smirnov, presence rates) rather than value by value. The
noise of one scenario is turned up (well above the printed precision) and every other noise is
off (``runner.BASE_ARGS``); the referees are off (coach mode), so a trial never changes the
play mode. An observing player sees it all, and sends malformed commands in the first trial.
"""

from __future__ import annotations

from tests.differential.scenarios.base import BAD_PLAYER_INPUT, Script, player, scenario, trainer
from tests.differential.scenarios.referee import mv, narrow_view

Steps = dict[int, list[tuple[str, str]]]


def _noise(name: str, covers: str, clients: list[dict], steps: Steps, params: list[str],
           trials: int, period: int = 3, setup: tuple[str, ...] = ()) -> dict:
    """``trials`` trials of ``period`` phases; ``steps[k]``: the ``(client, command)`` pairs of
    phase ``k`` of every trial (the trainer's moves that reset the state among them)."""
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("Obs 1", -30, 20, -30), *setup)
    for t in range(trials):
        for k, items in sorted(steps.items()):
            for client, text in items:
                s.at(t * period + k, client, text)
    # after the observer was put in place (a trainer's move and a player's command in one
    # phase race each other); what they do to it is the same in every run
    for k, bad in enumerate(BAD_PLAYER_INPUT):
        s.at(1 + k // 2, "obs", bad)
    s.at(10, "trainer", mv("Obs 1", -30, 20, -30))  # back from what they did
    clients = [trainer(15), *clients, player("obs", "Obs", 19)]
    narrow_view(s, clients)
    # the messages after the last phase close the last trial (like those of a phase 0)
    return scenario(name, covers, clients, s, trials * period, params=params, period=period)


def _tr(*moves: str) -> list[tuple[str, str]]:
    return [("trainer", m) for m in moves]


def _kick_rand() -> dict:
    return _noise(
        "noise_kick_rand", "kick noise (kick_rand): the ball after a kick 100 of a ball at rest "
        "in front, as distributions over 100 trials",
        [player("k", "Kick", 19)],
        {0: _tr(mv("ball", 0.6, 0), mv("Kick 1", 0, 0)), 1: [("k", "(kick 100 0)")]},
        ["server::kick_rand=0.5"], trials=100, period=2)


def _kick_rand_rolling() -> dict:
    return _noise(
        "noise_kick_rand_rolling", "kick noise (kick_rand) growing with the ball's speed and "
        "its angle off the body: a kick 60 of a rolling ball 45 deg off the body, as "
        "distributions over 80 trials",
        [player("k", "Kick", 19)],
        {0: _tr(mv("ball", 0.42, 0.42, 0, 0.3, 0), mv("Kick 1", 0, 0)),
         1: [("k", "(kick 60 30)")]},
        ["server::kick_rand=0.5"], trials=80, period=2)


def _ball_rand() -> dict:
    return _noise(
        "noise_ball_rand", "ball movement noise (ball_rand) of a rolling ball, as "
        "distributions over 150 one-step trials",
        [player("p", "Far", 19)],
        {0: _tr(mv("ball", 0, 0, 0, 2.0, 0.5), mv("Far 1", -40, -20))},
        ["server::ball_rand=0.2"], trials=150, period=1)


def _player_rand() -> dict:
    return _noise(
        "noise_player_rand", "player movement and turn noise (player_rand): a moving player "
        "that turns, a player that dashes from rest, as distributions over 100 trials",
        [player("m", "Move", 19), player("d", "Move", 19)],
        {0: _tr(mv("ball", 0, -30), mv("Move 1", 0, 0, 0, 0.8, 0), mv("Move 2", 0, 10, 90)),
         1: [("m", "(turn 60)"), ("d", "(dash 100)")]},
        ["server::player_rand=0.3"], trials=100, period=2)


def _wind() -> dict:
    return _noise(
        "noise_wind", "wind (wind_force, wind_dir, wind_rand) on a rolling ball and a running "
        "player, as distributions over 150 one-step trials",
        [player("m", "Move", 19)],
        {0: _tr(mv("ball", 0, 0, 0, 2.0, 0), mv("Move 1", 0, 10, 0, 0.8, 0))},
        ["server::wind_none=false", "server::wind_force=50", "server::wind_dir=30",
         "server::wind_rand=2"], trials=150, period=1)


def _tackle() -> dict:
    return _noise(
        "noise_tackle", "tackle success probability ((dist/tackle_dist)^tackle_exponent, about "
        "one in two here) and tackle noise (kick_rand * tackle_rand_factor) at protocol 19, as "
        "distributions over 150 trials",
        [player("t", "Tackle", 19)],
        {0: _tr(mv("ball", 1.8, 0.2), mv("Tackle 1", 0, 0)), 1: [("t", "(tackle 0)")]},
        ["server::kick_rand=0.3", "server::tackle_rand_factor=2", "server::tackle_cycles=1"],
        trials=150, period=2)


def _catch() -> dict:
    return _noise(
        "noise_catch", "goalie catch probability: catch_probability, falling linearly over the "
        "stretched part of a heterogeneous goalie's catchable area, as distributions over 100 "
        "trials (who caught shows in the goalie's move and the referee's goalie_catch_ball)",
        [player("g", "Keep", 19, goalie=True)],
        {0: _tr(mv("ball", 41.2, 0), mv("Keep 1", 40, 0)), 1: [("g", "(catch 0)")]},
        ["server::catch_probability=0.9", "server::catch_ban_cycle=1"], trials=100, period=2,
        setup=("(change_player_type Keep 1 2)",))


SCENARIOS = [_kick_rand(), _kick_rand_rolling(), _ball_rand(), _player_rand(), _wind(), _tackle(), _catch()]
