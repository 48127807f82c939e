"""Every referee decision of rcssserver 19, with its real referees on.

``server::coach=false server::coach_w_referee=true`` keeps rcssserver's referees and still
accepts a trainer, so each scenario sets up its situation with trainer moves (the ball first:
a player put where the ball lies is pushed off in a random direction) and then plays it with
real player commands: the referee's decision shows in what every client hears and in the
trainer's ``see_global`` of each step. Play stays deterministic where rcssserver allows it
(noise off, tackles and catches well inside their certain zones); what rcssserver leaves to
chance (the side and first taker of a penalty shoot-out, a player put in the wrong half before
kick-off) is compared statistically by ``compare.py``.

The team on the left is ``Left`` (goalie 1, players 2 and 3), on the right ``Right`` (goalie 1,
player 2). Malformed player commands are sent while the play is stopped.
"""

from __future__ import annotations

from tests.differential.scenarios.base import (
    BAD_PLAYER_INPUT,
    BAD_TRAINER_INPUT,
    Script,
    player,
    scenario,
    trainer,
)

# the referees on, a trainer still allowed; no kick noise from the player types the first
# kick-off assigns (their kick_rand grows with kick_rand_delta_factor)
RULES = ["server::coach=false", "server::coach_w_referee=true", "player::kick_rand_delta_factor=0"]


def mv(who: str, x: float, y: float, body: float = 0.0, vx: float = 0.0, vy: float = 0.0
       ) -> str:
    """A trainer move of ``"ball"`` or ``"Left 2"``, at rest unless a velocity is given."""
    if who == "ball":
        return f"(move (ball) {x} {y} 0 {vx} {vy})"  # rcssserver wants a (dummy) direction
    return f"(move (player {who}) {x} {y} {body} {vx} {vy})"


def narrow_view(s: Script, clients: list[dict]) -> None:
    """Every player to the narrow view at phase 0: from v18 it then sees every cycle, so no
    ``see`` depends on the phase of its view cycle (set by when it connected, which differs
    from run to run in rcssserver)."""
    for c in clients:
        if c["kind"] in ("player", "goalie"):
            s.at(0, c["name"], "(change_view narrow high)")


def _scenario(name: str, covers: str, clients: list[dict], s: Script, cycles: int,
              **kw: object) -> dict:
    narrow_view(s, clients)
    return scenario(name, covers, clients, s, cycles, **kw)  # type: ignore[arg-type]


def _clients(left_v: int = 19, right_v: int = 19) -> list[dict]:
    return [trainer(15), player("lg", "Left", left_v, goalie=True), player("l2", "Left", left_v),
            player("l3", "Left", left_v), player("rg", "Right", right_v, goalie=True),
            player("r2", "Right", right_v)]


def _bad(s: Script, phase: int, who: str, part: int) -> None:
    """A quarter of the malformed player commands (``part`` 0..3) at ``phase``."""
    n = len(BAD_PLAYER_INPUT) // 4
    s.at(phase, who, *BAD_PLAYER_INPUT[part * n:(part + 1) * n])


def _kick_off_goal() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", mv("ball", 0, 0), mv("Left 1", -50, 0), mv("Left 2", -0.6, 0),
         mv("Left 3", -10, 10), mv("Right 1", 50, 10, 180), mv("Right 2", 10, -5, 180))
    # before kick-off: a move to x >= -player_size is warned about (moving_to_opponent_field);
    # this one stays in the own half (one beyond it would be put back at a random spot)
    s.at(1, "l3", "(move -0.2 5)")
    s.at(1, "r2", "(move -20 10)")
    _bad(s, 1, "l2", 0)
    s.at(2, "trainer", mv("Left 3", -10, 10))
    s.at(3, "trainer", "(start)")
    # kick_off_l: a player in the opponents' half is put back on the half-way line
    s.at(4, "trainer", mv("Left 3", 5, 5))
    s.at(4, "r2", "(kick 100 0)")          # not kickable: a failed kick
    s.at(4, "l2", "(move -5 0)")           # no move during kick-off
    s.at(6, "l2", "(kick 100 0)")          # the kick-off: play_on
    s.at(9, "trainer", mv("ball", 45, 0), mv("Left 2", 44.4, 0))
    s.at(10, "l2", "(kick 100 0)")         # into the right goal: goal_l
    _bad(s, 16, "l2", 1)
    s.at(17, "l2", "(move -10 0)")         # players may move after a goal
    s.at(17, "r2", "(kick 50 0)", "(dash 100)")
    _bad(s, 18, "r2", 2)
    # 50 cycles after the goal: kick_off_r, the ball in the centre
    s.at(68, "trainer", mv("Right 2", 0.6, 0, 180))
    s.at(69, "r2", "(kick 40 0)")
    s.at(70, "l3", "(dash 100)")
    return _scenario("referee_kick_off_goal", "referee: warning and placement before kick-off, "
                    "trainer start, kick_off_l, kick-off offside placement, play_on by the "
                    "kick-off, goal_l and the score, moves after a goal, kick_off_r 50 cycles "
                    "later", _clients(), s, 74, runs=4, params=RULES)


def _out_of_field() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", 0, 30),
         mv("Left 1", -50, 0), mv("Left 2", 0, 29.4, 90), mv("Left 3", -20, 0),
         mv("Right 1", 50, 0, 180), mv("Right 2", 10, 20, 180))
    s.at(1, "l2", "(kick 100 0)")          # over the bottom touch line: kick_in_r
    _bad(s, 5, "l2", 3)
    # nobody takes the kick-in for drop_ball_time cycles: drop_ball
    s.at(24, "trainer", mv("ball", 10, -30), mv("Right 2", 10, -29.4, -90))
    s.at(25, "r2", "(kick 100 0)")         # over the top touch line: kick_in_l
    s.at(29, "trainer", mv("Left 2", 10, -33.4, -90))
    s.at(30, "l2", "(kick 50 180)")        # the kick-in taken: play_on
    s.at(33, "trainer", mv("ball", 48, 20), mv("Right 2", 47.4, 20, 0), mv("Left 2", 20, 0))
    s.at(34, "r2", "(kick 100 0)")         # over its own goal line: corner_kick_l
    s.at(39, "trainer", mv("Left 2", 50.9, 33))
    s.at(40, "l2", "(kick 60 180)")        # the corner kick taken: play_on
    s.at(43, "trainer", mv("ball", 48, -20), mv("Left 2", 47.4, -20), mv("Right 2", 40, 0))
    s.at(44, "l2", "(kick 100 0)")         # over the opponents' goal line: goal_kick_r
    s.at(45, "l3", "(dash 100)")
    s.at(49, "trainer", mv("Right 1", 47.6, -9.16, 180))
    s.at(50, "rg", "(kick 100 0)")         # out of the penalty area: play_on
    _bad(s, 52, "rg", 0)
    return _scenario("referee_out_of_field", "referee: kick_in_r, drop_ball when a free kick "
                    "is not taken within drop_ball_time, kick_in_l taken, corner_kick_l, "
                    "goal_kick_r with opponents put out of the penalty area, play_on when the "
                    "goal kick leaves the area", _clients(), s, 62,
                    params=[*RULES, "server::drop_ball_time=15"])


def _offside_free_kick_fault() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", 10.6, 0),
         mv("Left 1", -50, 0), mv("Left 2", 10, 0), mv("Left 3", 30, 5),
         mv("Right 1", 50, 0, 180), mv("Right 2", 20, -10, 180))
    s.at(1, "l2", "(kick 100 14.45)")      # to l3, beyond the second-last defender
    for k in range(2, 14):
        s.at(k, "l3", "(kick 100 0)")      # l3 plays the ball: offside_l
    _bad(s, 14, "l3", 1)
    s.at(15, "l2", "(kick 50 0)", "(dash 50)")
    _bad(s, 16, "l2", 2)
    # 30 cycles later: free_kick_r; the taker kicks, dashes and kicks again: free_kick_fault_r
    s.at(48, "trainer", mv("Right 2", 20.6, 5, 180))
    s.at(49, "r2", "(kick 10 0)")
    s.at(50, "r2", "(dash 100)")
    s.at(51, "r2", "(kick 10 0)")
    _bad(s, 53, "r2", 3)
    # 30 cycles later: free_kick_l
    return _scenario("referee_offside_free_kick_fault", "referee: offside_l when a player "
                    "beyond the second-last defender plays the pass, players cleared from the "
                    "ball and from the offside area, free_kick_r, free_kick_fault_r (the taker "
                    "kicks twice after dashing), free_kick_l", _clients(), s, 90, params=RULES)


def _back_pass_catch_fault() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", -40.6, 0),
         mv("Left 1", -45, 0), mv("Left 2", -40, 0, 180), mv("Left 3", -20, 10),
         mv("Right 1", 50, 0, 180), mv("Right 2", -20, -10, 180))
    s.at(1, "l2", "(kick 30 0)")           # to its own goalie
    s.at(6, "lg", "(catch 0)")             # caught: back_pass_l
    _bad(s, 8, "lg", 0)
    s.at(9, "l2", "(kick 50 0)")           # no kick while the play is stopped
    # l2 away, or it and the goalie are both put on the same spot of the cleared circle
    # (then pushed apart in a random direction)
    s.at(10, "trainer", mv("Left 2", -30, 10, 180))
    # 30 cycles later: indirect_free_kick_r; a shot straight into the goal is no goal
    s.at(40, "trainer", mv("Right 2", -43.316, 0, 180))
    s.at(41, "r2", "(kick 100 -20)")       # between the posts, indirect: goal_kick_l
    s.at(49, "trainer", mv("Left 1", -47.6, 9.16, 0))
    s.at(50, "lg", "(kick 100 0)")         # out of the area: play_on
    # a catch after an opponent's pass: free_kick_l, the goalie moves twice, not thrice
    s.at(59, "trainer", mv("ball", -38.6, 0), mv("Right 2", -38, 0, 180), mv("Left 1", -43, 0))
    s.at(60, "r2", "(kick 30 0)")
    s.at(65, "lg", "(catch 0)")
    s.at(67, "lg", "(move -40 5)")
    s.at(68, "lg", "(move -42 -5)")
    s.at(69, "lg", "(move -41 0)")
    s.at(71, "lg", "(kick 50 0)")          # the free kick taken: play_on
    # a catch outside the penalty area: catch_fault_l, 30 cycles later free_kick_r
    s.at(73, "trainer", mv("ball", -29, 0), mv("Left 1", -30, 0))
    s.at(75, "lg", "(catch 0)")
    _bad(s, 77, "lg", 1)
    s.at(78, "lg", "(catch 0)", "(kick 50 0)")
    return _scenario("referee_back_pass_catch_fault", "referee: goalie_catch_ball and "
                    "back_pass_l after a pass to the own goalie, indirect_free_kick_r where a "
                    "shot into the goal gives goal_kick_l, a legal catch and free_kick_l with "
                    "goalie_max_moves, catch_fault_l outside the penalty area", _clients(), s,
                    110, params=RULES)


def _foul(s: Script, phase: int, foul: bool) -> None:
    """r2 dashes beside the ball, l2 tackles it from behind (intentionally with ``foul``).

    The dash comes a cycle before the tackle: rcssserver reads the players' datagrams of one
    cycle in a shuffled order, and the victim must have dashed when the tackle is read. The
    free kick puts the ball on the tackler: standing still it would be pushed off in a random
    direction, still drifting back it is pushed straight back (tackle_dist is long, so the
    tackle from there is sure). The trainer then puts it back.
    """
    s.at(phase, "trainer", "(change_mode play_on)", mv("ball", 1.6, 0),
         mv("Left 2", 0, 0, 0, -0.5, 0), mv("Right 2", 1.1, 0.3))
    s.at(phase + 1, "r2", "(dash 20 90)")
    s.at(phase + 2, "l2", "(tackle 0 on)" if foul else "(tackle 0)")
    s.at(phase + 3, "trainer", mv("Left 2", -12, 3))  # back from where it was pushed


def _fouls_cards() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", mv("Left 1", -50, 0), mv("Left 3", -20, 10),
         mv("Right 1", 50, 0, 180))
    _foul(s, 0, foul=False)                # a charge: foul_charge_l, 30 cycles, free_kick_r
    _bad(s, 4, "l2", 0)
    s.at(5, "l2", "(tackle 0 on)")         # no tackle while the play is stopped
    _foul(s, 36, foul=True)                # intentional: yellow card
    _bad(s, 40, "r2", 1)
    _foul(s, 71, foul=True)                # a second yellow: red card, l2 leaves the field
    s.at(75, "l2", "(dash 100)", "(move 1 1)")
    s.at(77, "trainer", mv("Left 2", -5, 5))
    _bad(s, 78, "l2", 2)
    s.at(106, "l3", "(dash 100)")
    return _scenario("referee_fouls_cards", "referee: foul_charge_l for a tackle into a "
                    "dashing ball holder, free_kick_r after 30 cycles, yellow_card for an "
                    "intentional foul, red_card for a second one (the player leaves the field)",
                    _clients(), s, 110,
                    params=[*RULES, "server::foul_detect_probability=1", "server::tackle_dist=10",
                            "server::drop_ball_time=1000"])


def _red_card() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", mv("Left 1", -50, 0), mv("Left 3", -20, 10),
         mv("Right 1", 50, 0, 180))
    _foul(s, 0, foul=False)                # with red_card_probability 1: a yellow card
    _foul(s, 36, foul=True)                # intentional: a red card at once
    s.at(40, "l2", "(dash 100)")
    _bad(s, 41, "r2", 3)
    return _scenario("referee_red_card", "referee: red_card_probability, a charge that "
                     "gives a yellow card and an intentional foul that gives a red card at "
                     "once", _clients(), s, 70,
                     params=[*RULES, "server::foul_detect_probability=1",
                             "server::red_card_probability=1", "server::tackle_dist=10",
                             "server::drop_ball_time=1000"])


def _one_team() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", 0, 0),
         mv("Left 1", -50, 0), mv("Left 2", -10, 0), mv("Left 3", -10, 10))
    s.at(3, "l2", "(dash 100)")
    _bad(s, 5, "l2", 0)
    clients = [c for c in _clients() if c["name"] in ("trainer", "lg", "l2", "l3")]
    return _scenario("referee_one_team", "referee: time_up_without_a_team at the end of "
                     "normal time with one team on the field", clients, s, 16,
                     params=[*RULES, "server::half_time=1", "server::nr_normal_halfs=1"])


def _ball_stuck() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", 20, 30),
         mv("Left 1", -50, 0), mv("Left 2", 19, 26), mv("Left 3", 23, 31),
         mv("Right 1", 50, 0, 180), mv("Right 2", 21, 30.5, 180))
    # the ball stays within ball_stuck_area for drop_ball_time cycles: drop_ball
    s.at(3, "l2", "(dash 60)")
    s.at(5, "trainer", mv("ball", 20.5, 30.2))
    s.at(16, "trainer", "(change_mode free_kick_l)")
    s.at(17, "l3", "(turn 30)")
    _bad(s, 18, "l3", 3)
    return _scenario("referee_ball_stuck", "referee: drop_ball when the ball stays within "
                    "ball_stuck_area for drop_ball_time cycles (players cleared from it), and "
                    "when a free kick is not taken in time", _clients(), s, 40,
                    params=[*RULES, "server::drop_ball_time=8", "server::ball_stuck_area=3"])


def _half_extra_time() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", mv("ball", 0, 0), mv("Left 1", -50, 0), mv("Left 2", -0.6, 0),
         mv("Left 3", -10, 10), mv("Right 1", 50, 0, 180), mv("Right 2", 5, -3, 180))
    s.at(1, "trainer", "(start)")
    s.at(3, "l2", "(kick 30 0)")
    s.at(6, "r2", "(dash 80)")
    # half time at 20: before_kick_off, players put back in their half and out of the
    # centre circle; kick_off_r after kick_off_wait cycles (auto mode)
    s.at(22, "l2", "(move -20 -5)")
    s.at(22, "r2", "(move -0.6 0)")
    _bad(s, 23, "r2", 0)
    s.at(27, "r2", "(kick 30 0)")
    # 40: time_extended, kick_off_l; 50: time_extended, kick_off_r; 60: time_up
    s.at(57, "l2", "(dash 100)")
    _bad(s, 75, "l3", 1)
    s.at(76, "trainer", "(change_mode play_on)")
    return _scenario("referee_half_extra_time", "referee: half_time at half_time*10 cycles, "
                    "auto kick-off after kick_off_wait, time_extended twice for extra time "
                    "(nr_extra_halfs), time_up and time_over at the end, trainer change_mode "
                    "after time over", _clients(), s, 82,
                    params=[*RULES, "server::auto_mode=true", "server::kick_off_wait=4",
                            "server::connect_wait=100000", "server::game_over_wait=1000",
                            "server::half_time=2", "server::extra_half_time=1",
                            "server::nr_normal_halfs=2", "server::nr_extra_halfs=2",
                            "server::penalty_shoot_outs=false"])


def _golden_goal() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", 0, 0),
         mv("Left 1", -50, 0), mv("Left 2", -10, 0), mv("Left 3", -10, 10),
         mv("Right 1", 50, 10, 180), mv("Right 2", 10, -5, 180))
    # normal time ends 0:0 at 10: time_extended; a goal in extra time ends the match
    s.at(14, "trainer", "(change_mode play_on)", mv("ball", 45, 0), mv("Left 2", 44.4, 0))
    s.at(15, "l2", "(kick 100 0)")
    s.at(22, "l2", "(dash 100)")
    _bad(s, 23, "l2", 2)
    return _scenario("referee_golden_goal", "referee: time_extended after a draw in normal "
                    "time, golden goal: a goal in extra time gives time_over", _clients(), s,
                    28, params=[*RULES, "server::half_time=1", "server::nr_normal_halfs=1",
                                "server::extra_half_time=3", "server::nr_extra_halfs=1",
                                "server::golden_goal=true", "server::penalty_shoot_outs=false"])


def _penalties() -> dict:
    s = Script()
    s.at(0, "trainer", "(eye on)", "(change_mode play_on)", mv("ball", 0, 0),
         mv("Left 1", -50, 0), mv("Left 2", -5, 0), mv("Right 1", 50, 0, 180),
         mv("Right 2", 5, 0, 180))
    # 0:0 after normal time: the shoot-out (its side and first taker are rcssserver's coin
    # tosses); nobody kicks, so each kick is missed when pen_ready_wait runs out; the players
    # are placed by the referee (pen_coach_moves_players); after the kicks: penalty_draw
    for k in range(12, 60, 6):
        s.at(k, "lg", "(catch 0)")
        s.at(k, "rg", "(catch 0)")
        s.at(k + 1, "l2", "(kick 100 0)")
        s.at(k + 1, "r2", "(kick 100 0)")
    _bad(s, 40, "l2", 3)
    s.at(30, "trainer", *BAD_TRAINER_INPUT[:4])
    clients = [c for c in _clients() if c["name"] != "l3"]
    # two runs repeat both coin tosses one time in four: eight runs show what they decide
    return _scenario("referee_penalties", "referee: penalty shoot-out after a draw "
                    "(penalty_onfield, penalty_setup, penalty_ready, penalty_miss on timeouts, "
                    "players placed by the referee, penalty_draw and time_over)", clients, s,
                    64, runs=8, params=[*RULES, "server::half_time=1", "server::nr_normal_halfs=1",
                                "server::nr_extra_halfs=0", "server::penalty_shoot_outs=true",
                                "server::pen_before_setup_wait=3", "server::pen_setup_wait=6",
                                "server::pen_ready_wait=5", "server::pen_taken_wait=10",
                                "server::pen_nr_kicks=1", "server::pen_max_extra_kicks=0"])


SCENARIOS = [_kick_off_goal(), _out_of_field(), _offside_free_kick_fault(),
             _back_pass_catch_fault(), _fouls_cards(), _red_card(), _ball_stuck(),
             _half_extra_time(),
             _golden_goal(), _one_team(), _penalties()]
