"""Every player command, in each protocol-version class where rcssserver's behaviour changes.

One scenario per class (1–3, 4–6, 7, 8–11, 12, 13, 14–17, 18, 19): a player of that version
with a teammate of the same version, an opposing goalie of that version and a trainer with
its eye on (so every step's ball and player state is compared through ``see_global``). The
player dashes (forward, side, back), turns at rest and at speed, turns its neck, kicks, tackles
with the ball near (a power below v12, a direction from v12), says, points, attends, changes
view and focus, asks for score and sense_body, sets its ear, asks for clang; the goalie catches
(then every angle of its sense_body is compared); malformed variants of the commands go in
between.
"""

from __future__ import annotations

from tests.differential.scenarios.base import BAD_PLAYER_INPUT, Script, player, scenario, trainer

CLASSES = [3, 5, 7, 9, 12, 13, 15, 18, 19]


def _commands(v: int) -> dict:
    s = Script()
    tv = max(v, 1)
    # the ball first: a player put where the ball lies is pushed off in a random direction
    s.at(0, "trainer", "(move (ball) 0.6 0)", "(move (player Probe 1) 0 0 0)",
         "(move (player Probe 2) 10 10 90)", "(move (player Other 1) 45 0 180)",
         "(change_mode play_on)")
    p = "p"
    seq = [
        ["(kick 50 0)"], ["(dash 100)"], ["(dash 100)"], ["(turn 30)"], ["(turn_neck 40)"],
        ["(dash 80 45)"], ["(dash 100 -90)"], ["(dash 100 180)"], ["(dash -50)"],
        ["(change_view wide high)"], ["(say hello)"], ['(say "a quoted message")'],
        ["(pointto 10 20)"], ["(attentionto our 2)"], ["(change_view narrow low)"],
        ["(turn -60)"], ["(turn_neck -200)"], ["(score)"], ["(sense_body)"],
        ["(ear (off opp))"], ["(clang (ver 7 8))"], ["(change_focus 5 0)"],
        ["(attentionto off)"], ["(pointto off)"], ["(change_view normal high)"],
    ]
    phase = 1
    for cmds in seq:
        s.at(phase, p, *cmds)
        phase += 1
    # the teammate hears, and talks back
    s.at(12, "mate", "(say back)")
    # tackle with the ball just ahead: v<12 reads a power, v>=12 a direction
    s.at(phase, "trainer", "(move (player Probe 1) 0 0 0 0 0)", "(move (ball) 0.7 0 0 0 0)")
    phase += 1
    s.at(phase, p, "(tackle 50)")
    phase += 3
    s.at(phase, "trainer", "(move (player Probe 1) 0 0 0 0 0)", "(move (ball) 0.7 0.3 0 0 0)")
    phase += 1
    s.at(phase, p, "(tackle -30 on)")
    phase += 3
    # turning at speed: integer angles of sense_body after each turn
    s.at(phase, "trainer", "(move (player Probe 1) -20 -20 17.3 0.8 0.6)")
    for k in range(8):
        s.at(phase + 1 + k, p, f"(turn {23 + 17 * k})" if k % 2 else "(dash 73 11)",
             f"(turn_neck {7 * k - 20})")
    phase += 10
    # the goalie catches a ball put before it, then moves and kicks
    s.at(phase, "trainer", "(move (player Other 1) 45 0 180 0 0)", "(move (ball) 44.3 0.2 0 0 0)")
    s.at(phase + 1, "g", "(catch 10)")
    s.at(phase + 3, "g", "(move 40 5)")
    s.at(phase + 5, "g", "(kick 80 170)")
    phase += 8
    for k, bad in enumerate(BAD_PLAYER_INPUT):
        s.at(phase + k // 4, p, bad)
    phase += len(BAD_PLAYER_INPUT) // 4 + 1
    s.at(phase, p, "(move 1 2)", "(dash 100)(turn 10)", "(turn 10)(dash 100)")
    phase += 2
    clients = [trainer(tv), player("p", "Probe", v), player("mate", "Probe", v),
               player("g", "Other", v, goalie=True)]
    return scenario(f"commands_v{v}", f"every player command at protocol {v}, goalie catch, "
                    "tackle, turning at speed, malformed commands", clients, s, phase + 2)


SCENARIOS = [_commands(v) for v in CLASSES]


def _angles(v: int) -> dict:
    """Integer angles of sense_body (speed direction, head_angle) after many turns at speed,
    neck turns and catches at odd angles: each is rcssserver's truncation of a radian value."""
    s = Script()
    s.at(0, "trainer", "(move (ball) 30 20 0 0 0)", "(move (player Probe 1) -20 -10 13.7 0.9 0.4)",
         "(move (player Other 1) 45 0 180 0 0)", "(change_mode play_on)")
    x = 12345
    phase = 1
    for _ in range(60):
        x = (1103515245 * x + 12345) % 2**31
        turn = (x % 3600) / 10.0 - 180.0
        neck = ((x >> 8) % 1800) / 10.0 - 90.0
        kind = (x >> 16) % 3
        cmd = (f"(turn {turn:g})" if kind == 0 else f"(dash {40 + x % 61} {turn / 2:g})"
               if kind == 1 else f"(dash {60 + x % 41})")
        s.at(phase, "p", cmd, f"(turn_neck {neck:g})")
        phase += 1
    catches = [(44.45 - 0.02 * k, ((k * 37) % 17 - 8) / 10.0) for k in range(20)]
    for k, (bx, by) in enumerate(catches):
        s.at(phase, "trainer", f"(move (player Other 1) 45 0 {170 - 13 * k} 0 0)",
             f"(move (ball) {bx} {by} 0 0 0)")
        s.at(phase + 1, "g", f"(catch {(-37 + 29 * k) % 90 - 45})")
        # not 180: a ball sent exactly behind lands on the +-180 fold, where our degrees and
        # rcssserver's radians differ in the last bit (docs/conformance.md, "Left alone")
        s.at(phase + 3, "g", f"(kick 30 {90 * k + 7})")
        phase += 5
    clients = [trainer(v), player("p", "Probe", v), player("g", "Other", v, goalie=True)]
    return scenario(f"sense_body_angles_v{v}", f"sense_body speed direction and head angle at "
                    f"protocol {v} after 60 turns/dashes at speed and 20 catches", clients, s,
                    phase + 2)


SCENARIOS += [_angles(v) for v in (12, 15, 19)]
