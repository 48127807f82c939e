"""The bipedal dash, long_kick and ``(compression N)`` (issue 10, items 1 and 2).

``dash_legs_vN``: a player of protocol N dashes with its two legs — both alike, one alone
(left, right), the two different (the body turns), sideways, backward, out of range (clamped),
combined with other body commands in one datagram (which goes first), during a tackle, and
until its stamina runs short (the shares of the two legs); malformed variants between; then
``long_kick`` with the ball at its feet.  A trainer with its eye on shows every step's position,
velocity and body through ``see_global``; the player's sense_body its stamina and dash count.

``compression_vN``: a player of protocol N turns zlib on at several levels, sends compressed
commands, a plain one, garbage and a truncated stream, asks for levels out of range and turns
it off again.  ``compression_coaches``: the same for a trainer (eye on), an online coach and a
v4 monitor (whose shows then come compressed).
"""

from __future__ import annotations

from tests.differential.scenarios.base import (
    Script,
    monitor,
    olcoach,
    player,
    scenario,
    trainer,
)

_HOME = "(move (player Probe 1) -20 -10 30 0 0)"


def _dash_legs(v: int) -> dict:
    s = Script()
    s.at(0, "trainer", "(move (ball) 30 20 0 0 0)", _HOME, "(move (player Other 1) 45 0 180)",
         "(change_mode play_on)")
    seq = [
        "(dash (l 100 0) (r 100 0))", "(dash (l 100 0))", "(dash (r 100 0))",
        "(dash (l 100 0) (r -50 0))", "(dash (r 80 30) (l 60 -45))", "(dash (left 70 90))",
        "(dash (l 100 90) (r 100 -90))", "(dash (right -100 0) (left -100 0))",
        "(dash (l 250 500) (r -300 -500))", "(dash (l 0 0) (r 100 0))", "(dash (l 30.5 12.25))",
        "(dash (l 100 0))(dash (r 100 0))", "(dash (l 100 0))(turn 30)",
        "(turn 30)(dash (l 100 0))", "(dash 100)(dash (l 50 0))", "(dash (l 50 0))(dash 100)",
        "(dash (l 100 0) (r 40 170))(turn_neck 30)",
    ]
    phase = 1
    for text in seq:
        s.at(phase, "p", text)
        phase += 1
    for bad in ["(dash (l 100))", "(dash (l 100 0) (l 50 0))", "(dash (x 1 2))",
                "(dash (l a b))", "(dash (l 100 0) 50)", "(dash ())", "(dash (l 1 2)(r 3 4)(l 5 6))",
                "(dash (r 100 0)", "(dash (l 100 0)) (dash (foo))"]:
        s.at(phase, "p", bad)
        phase += 1
    # with the ball at its feet: a kick and a leg dash in one datagram (both act in rcssserver:
    # a kick does not tell the legs), then a tackle and a leg dash in the tackle's cycles
    s.at(phase, "trainer", "(move (player Probe 1) 0 0 0 0 0)", "(move (ball) 0.7 0 0 0 0)")
    s.at(phase + 1, "p", "(kick 50 0)(dash (l 100 0))")
    phase += 3
    s.at(phase, "trainer", "(move (player Probe 1) 0 0 0 0 0)", "(move (ball) 0.7 0 0 0 0)")
    s.at(phase + 1, "p", "(tackle 40)")
    s.at(phase + 2, "p", "(dash (l 100 0) (r 100 0))")
    s.at(phase + 3, "p", "(dash 100)")
    s.at(phase + 4, "p", "(dash (r 100 0))")
    phase += 14
    # long_kick: parsed, then nothing (rcssserver 19's Player::long_kick returns at once)
    s.at(phase, "trainer", "(move (player Probe 1) 0 0 0 0 0)", "(move (ball) 0.7 0 0 0 0)")
    s.at(phase + 1, "p", "(long_kick 100 0)")
    s.at(phase + 2, "p", "(long_kick 100 0)(dash 100)")
    s.at(phase + 3, "p", "(long_kick 100)", "(long_kick)", "(long_kick 1 2 3)")
    s.at(phase + 4, "p", "(dash (l 80 0))(long_kick 100 0)")
    phase += 6
    # stamina: backward leg dashes cost |power| per leg; brought home every 8 cycles
    for k in range(48):
        if k % 8 == 0:
            s.at(phase, "trainer", _HOME)
        s.at(phase, "p", "(dash (l -100 0) (r -100 0))" if k < 40 else
             ("(dash (l -100 0) (r 60 0))" if k % 2 else "(dash (l 100 0))"))
        phase += 1
    clients = [trainer(max(v, 1)), player("p", "Probe", v), player("g", "Other", v, goalie=True)]
    return scenario(f"dash_legs_v{v}", f"the bipedal dash and long_kick at protocol {v}: legs "
                    "alike, alone, different, clamped, with other commands, in a tackle, short of "
                    "stamina; malformed variants", clients, s, phase + 2)


def _compression(v: int) -> dict:
    s = Script()
    s.at(0, "trainer", "(move (ball) 30 20 0 0 0)", _HOME, "(change_mode play_on)")
    steps = [
        ["(compression 6)"], ["(dash 100)", "(turn 20)"], ["(sense_body)"],
        ["@plain:(turn 30)"], ["@hex:00112233445566778899"], ["@hex:789c"],
        ["@hex:789c4b4c4a06000249012700ff"], ["@cut:(turn 45)(dash 70)(turn_neck 20)"],
        ["(compression 10)"], ["(compression 12)", "(dash 50)"], ["(compression 0)"],
        ["(dash 60)(turn_neck -30)"], ["(compression 9)"], ["(score)"],
        ["(compression -1)"], ["(dash 40)"], ["(compression 99999999999)"],
        ["(compression)"], ["(compression x)"], ["(compression 3)(dash 80)"], ["(dash 30)"],
        ["@plain:(compression -2)"], ["(compression 1)"], ["(say hello)"],
        ["(turn 10)"], ["(compression -5)"], ["(turn 10)"],
    ]
    phase = 1
    for texts in steps:
        s.at(phase, "p", *texts)
        phase += 1
    clients = [trainer(max(v, 1)), player("p", "Probe", v), player("mate", "Probe", v)]
    return scenario(f"compression_v{v}", f"(compression N) for a v{v} player: levels 0-9, "
                    "compressed input, plain text, garbage, a truncated stream, levels out of "
                    "range, off again", clients, s, phase + 2)


def _compression_coaches() -> dict:
    s = Script()
    s.at(0, "trainer", "(move (ball) 30 20 0 0 0)", _HOME, "(change_mode play_on)")
    per_client = {
        "trainer": ["(compression 3)", "(look)", "@plain:(look)", "@hex:ffffffff",
                    "@cut:(change_mode play_on)(look)", "(compression 10)", "(compression x)",
                    "(move (ball) 10 10 0 0 0)", "(compression -1)", "(look)",
                    "(compression 99999999999)", "(look)"],
        "coach": ["(compression 5)", "(look)", "@plain:(look)", "@hex:789c",
                  "(compression 11)", "(compression)", "(team_names)", "(compression -1)",
                  "(look)"],
        "mon4": ["(compression 0)", "@plain:(compression 4)", "(compression 2)",
                 "(compression x)"],
    }
    for name, texts in per_client.items():
        for k, text in enumerate(texts):
            s.at(1 + 2 * k, name, text)
    clients = [trainer(15), player("p", "Probe", 15), olcoach("coach", "Probe"),
               monitor("mon4", 4)]
    # (one monitor: rcssserver's v3 and v4 monitors share one cached show, so one of each
    # gets whichever version was built first in a cycle; a v1/v2 monitor's binary msg ends in
    # uninitialised bytes)
    return scenario("compression_coaches", "(compression N) for a trainer, an online coach and "
                    "a v4 monitor: on, compressed and plain input, garbage, a truncated "
                    "stream, bad levels, off", clients, s, 27)


SCENARIOS = [_dash_legs(v) for v in (5, 15, 19)] + [_compression(v) for v in (15, 19)]
SCENARIOS.append(_compression_coaches())
