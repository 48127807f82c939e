"""The passing baselines (random, oracle), RunToOpen's open spot, and the attacker obeying them.

Offline: world models set by hand, and one attacker fed messages as in test_passing_attacker.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from agents.learning import QLambda
from agents.passing.attacker import AttackerConfig, PassingAttacker
from agents.passing.learner import DecisionLearner, LearnConfig
from agents.passing.policies import (
    OracleConfig,
    oracle_with_ball,
    oracle_without_ball,
    random_action,
    shooting_line_clearance,
)
from agents.passing.rewards import Rewards
from agents.skills import RunToOpen
from agents.world_model import PlayerState, WorldModel
from tests.test_passing_attacker import feed, sense

FLAGS = "((g r) 20.3 0) ((f r t) 39.5 -60) ((f r b) 39.5 60) ((f g r t) 21.5 -19)"


def world(me: tuple[float, float], ball: tuple[float, float],
          mate: tuple[float, float] | None = None,
          goalie: tuple[float, float] | None = None, now: int = 10) -> WorldModel:
    wm = WorldModel(unum=1)
    wm.time = now
    wm.x, wm.y = me
    wm.ball.x, wm.ball.y = ball
    wm.ball.seen_time = now
    if mate is not None:
        wm.players.append(PlayerState(x=mate[0], y=mate[1], seen_time=now, mate=True, unum=2))
    if goalie is not None:
        wm.players.append(PlayerState(x=goalie[0], y=goalie[1], seen_time=now, mate=False,
                                      goalie=True))
    return wm


def test_oracle_without_ball_nearer_captures_other_opens() -> None:
    assert oracle_without_ball(world((30, 0), (32.5, 0), mate=(40, 5))) == "captureBall"
    assert oracle_without_ball(world((45, 5), (32.5, 0), mate=(30, 0))) == "runToOpen"
    # a teammate not seen for longer than mate_max_age counts as farther: go for the ball
    wm = world((45, 5), (32.5, 0), mate=(30, 0))
    wm.players[0].seen_time = wm.time - OracleConfig().mate_max_age - 1
    assert oracle_without_ball(wm) == "captureBall"
    assert oracle_without_ball(world((45, 5), (32.5, 0))) == "captureBall"


def test_oracle_with_ball() -> None:
    # 10 m out, goalie far off the line to the far post: shoot
    assert oracle_with_ball(world((41.9, 0), (42.5, 0), mate=(40, 8), goalie=(50, 6))) == "shoot"
    # 10 m out, goalie come out onto the line to the post it leaves open: pass
    wm = world((41.9, 0), (42.5, 0), mate=(40, 8), goalie=(45, 0.5))
    assert shooting_line_clearance(wm) < OracleConfig().line_clearance
    assert oracle_with_ball(wm) == "pass"
    # 20 m out with the goalie far from the ball: dribble in first
    assert oracle_with_ball(world((31.9, 0), (32.5, 0), mate=(40, 8), goalie=(50, 0))) == "dribble"
    # out of range with the goalie close: pass; with nobody to pass to: dribble
    assert oracle_with_ball(world((31.9, 0), (32.5, 0), mate=(40, 8), goalie=(35, 1))) == "pass"
    assert oracle_with_ball(world((31.9, 0), (32.5, 0), goalie=(35, 1))) == "dribble"
    # an unseen goalie leaves the line clear
    assert math.isinf(shooting_line_clearance(world((41.9, 0), (42.5, 0))))


def test_random_action_is_uniform() -> None:
    rng = np.random.default_rng(5)
    counts = np.bincount([random_action(3, rng) for _ in range(6000)], minlength=3)
    assert counts.min() > 1800 and counts.max() < 2200


def test_open_spot_is_inside_the_task1_reward_slice() -> None:
    """The open spot lies 12.5 m from the ball: in the 10-15 m slice the reward asks for."""
    wm = world((30, 5), (32.5, 0))
    for side in (1, -1):
        tx, ty = RunToOpen(side).open_point(wm)
        d = math.hypot(tx - 32.5, ty)
        assert d > Rewards().receive_distance + 2.0 and d < 15.0
        assert abs(d - 12.5) < 1e-9
        assert ty * side > 0  # on the side it was told


@settings(max_examples=200, deadline=None)
@given(st.floats(-20, 20), st.floats(-20, 20), st.sampled_from([1, -1]))
def test_run_to_open_never_aims_nearer_the_ball_than_the_spot(dx: float, dy: float,
                                                             side: int) -> None:
    """Wherever the agent is, the point it runs to this cycle is the open spot or a point at
    the spot's distance from the ball, at most ``sweep`` degrees round from the agent."""
    wm = world((32.5 + dx, dy), (32.5, 0))
    r2o = RunToOpen(side)
    tx, ty = r2o.target(wm)
    sx, sy = r2o.open_point(wm)
    assert abs(math.hypot(tx - 32.5, ty) - math.hypot(sx - 32.5, sy)) < 1e-6
    if math.hypot(dx, dy) > 1e-3 and (tx, ty) != (sx, sy):
        own = math.atan2(dy, dx)
        tgt = math.atan2(ty, tx - 32.5)
        turn = abs((math.degrees(tgt - own) + 180) % 360 - 180)
        assert abs(turn - r2o.sweep) < 1e-6


def test_decide_with_a_given_action_keeps_the_table() -> None:
    learner = DecisionLearner(["t"], [(4, 3)], LearnConfig(), np.random.default_rng(0),
                              learn=False)
    learner.begin_episode()
    assert learner.decide(0, 1, action=2) == 2
    learner.reward(5.0)
    assert learner.decide(0, 2, action=0) == 0
    learner.end_episode(10.0, True)
    assert learner.decisions == 2 and learner.episode_return == 15.0
    assert isinstance(learner.q, QLambda) and not np.any(learner.q.tables[0])


def _see(t: int, ball: str, mate: str) -> str:
    return f'(see {t} {FLAGS} {ball} {mate} ((p "Goalie" 1 goalie) 18 2))'


def test_oracle_attacker_captures_when_nearer_and_writes_no_tables(tmp_path: Path) -> None:
    agent = PassingAttacker(AttackerConfig(design="task", seed=1, out=tmp_path, policy="oracle"))
    agent.on_init(["init", "l", 1, "before_kick_off"])
    feed(agent, "(hear 1 coach rs_start_1_t1_n1)")
    for t in range(2, 5):  # ball 4 m ahead, teammate 15 m off to the side: we are nearer
        feed(agent, sense(t), _see(t, "((b) 4 0)", '((p "Attackers" 2) 15 -40)'))
    feed(agent, "(hear 5 coach rs_end_1_time)")
    agent.on_close("test")
    decisions = list(csv.DictReader(open(tmp_path / "attacker1_decisions.csv")))
    assert decisions and all(r["action"] == "captureBall" for r in decisions)
    assert not list(tmp_path.glob("*.npz"))


def test_oracle_attacker_opens_when_the_teammate_is_nearer(tmp_path: Path) -> None:
    agent = PassingAttacker(AttackerConfig(design="task", seed=1, out=tmp_path, policy="oracle"))
    agent.on_init(["init", "l", 1, "before_kick_off"])
    feed(agent, "(hear 1 coach rs_start_1_t1_n2)")
    for t in range(2, 5):  # ball 12 m ahead, teammate 1 m from it
        feed(agent, sense(t), _see(t, "((b) 12 0)", '((p "Attackers" 2) 11.5 3)'))
    feed(agent, "(hear 5 coach rs_end_1_time)")
    agent.on_close("test")
    decisions = list(csv.DictReader(open(tmp_path / "attacker1_decisions.csv")))
    assert decisions and all(r["action"] == "runToOpen" for r in decisions)


def test_random_attacker_uses_every_action_and_never_learns(tmp_path: Path) -> None:
    agent = PassingAttacker(AttackerConfig(design="role", seed=2, out=tmp_path, policy="random"))
    agent.on_init(["init", "l", 1, "before_kick_off"])
    picked = set()
    for ep in range(1, 13):
        t0 = ep * 10
        feed(agent, f"(hear {t0} coach rs_start_{ep}_role)")
        for t in range(t0 + 1, t0 + 4):
            feed(agent, sense(t), _see(t, "((b) 8 10)", '((p "Attackers" 2) 15 -30)'))
        feed(agent, f"(hear {t0 + 5} coach rs_end_{ep}_time)")
        picked |= {a for a, n in agent.actions.items() if n}
    assert picked == {"captureBall", "runToOpen"}
    assert not np.any(agent.learners["role"].q.tables[0])
