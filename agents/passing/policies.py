"""Who chooses the attacker's meta-action: the learner, a uniform die, or the hand-written oracle.

Why baselines: a learning curve means nothing without its floor and its ceiling. ``random``
draws uniformly over the same actions the learner chooses between (the floor: what chance
gives); ``oracle`` is the behaviour the thesis names as the goal of 2 vs 1 passing (the
ceiling the learner is measured against):

* without the ball (the role design's "without ball" role, task 1): the attacker nearer the
  ball captures it, the other runs to open. "Nearer" is judged from the agent's own world
  model, like everything the learner sees: its distance to the ball against its teammate's
  (estimated from its last sighting, at most ``mate_max_age`` cycles old). A teammate not seen
  recently counts as farther, so the agent goes for the ball;
* with the ball (the "with ball" role, task 2): shoot when the goalie is far off the shooting
  line (more than ``line_clearance`` m from the segment between the ball and the point the
  shot aims at) and the goal is within ``shoot_range`` (``Shoot`` is kicked to score from
  about 10 m: from 20 m, where every episode starts, any goalie catches it); else pass. Out of
  range with the goalie still far from the ball (``goalie_near``), dribble in first: the
  thesis's own reading of its task-2 table ("when goal-keeper is far from the ball, a dribble
  action was the most preferred"). With no teammate known to pass to, shoot if the line is
  clear, else dribble.

The oracle reads only the agent's perception (no trainer knowledge), so it and the learner
play the same game; the learner's states are coarser than what the oracle reads (slices of
5 m, the view cone's thirds), which is why the oracle is a ceiling and not a target to equal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from agents.world_model import WorldModel

__all__ = ["POLICIES", "OracleConfig", "oracle_without_ball", "oracle_with_ball",
           "shooting_line_clearance", "random_action"]

POLICIES = ("learned", "random", "oracle")


@dataclass(frozen=True)
class OracleConfig:
    mate_max_age: int = 10
    line_clearance: float = 3.0
    #: shots are kicked to score from about 10 m (``Shoot``); from farther they are caught
    shoot_range: float = 12.0
    #: a goalie nearer the ball than this is "close" (dribbling into it loses the ball)
    goalie_near: float = 6.0
    #: the Shoot skill's aim: this far inside the post away from the goalie
    post_margin: float = 1.5


def random_action(n_actions: int, rng: np.random.Generator) -> int:
    """Uniform over the ``n_actions`` the learner would choose between."""
    return int(rng.integers(n_actions))


def _mate_ball_distance(wm: WorldModel, max_age: int) -> float | None:
    mate = wm.teammate()
    if mate is None or mate.age(wm.time) > max_age:
        return None
    return math.hypot(mate.x - wm.ball.x, mate.y - wm.ball.y)


def oracle_without_ball(wm: WorldModel, cfg: OracleConfig = OracleConfig()) -> str:
    """``captureBall`` if this agent is the nearer one to the ball, else ``runToOpen``."""
    mate = _mate_ball_distance(wm, cfg.mate_max_age)
    if mate is None or wm.ball_dist() <= mate:
        return "captureBall"
    return "runToOpen"


def _shot_aim(wm: WorldModel, cfg: OracleConfig) -> tuple[float, float]:
    """Where ``Shoot`` aims: inside the post away from the goalie (the centre if unknown)."""
    gx, gy = wm.attack_goal()
    opp = wm.opponent()
    if opp is None or opp.age(wm.time) >= 30:
        return gx, gy
    off = wm.goal_half_width() - cfg.post_margin
    return gx, gy + (off if opp.y < gy else -off)


def shooting_line_clearance(wm: WorldModel, cfg: OracleConfig = OracleConfig()) -> float:
    """Distance (m) of the goalie from the ball-to-aim segment; infinite if it is not known."""
    opp = wm.opponent()
    if opp is None or opp.age(wm.time) >= 30:
        return math.inf
    bx, by = wm.ball.x, wm.ball.y
    ax, ay = _shot_aim(wm, cfg)
    dx, dy = ax - bx, ay - by
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((opp.x - bx) * dx + (opp.y - by) * dy)
                                              / length2))
    return math.hypot(opp.x - (bx + t * dx), opp.y - (by + t * dy))


def oracle_with_ball(wm: WorldModel, cfg: OracleConfig = OracleConfig()) -> str:
    """Shoot from range past a goalie off the line; dribble in while the goalie is far; pass."""
    gx, gy = wm.attack_goal()
    goal = math.hypot(gx - wm.ball.x, gy - wm.ball.y)
    opp = wm.opponent()
    goalie = (math.inf if opp is None or opp.age(wm.time) >= 30
              else math.hypot(opp.x - wm.ball.x, opp.y - wm.ball.y))
    clear = shooting_line_clearance(wm, cfg) > cfg.line_clearance
    if clear and goal <= cfg.shoot_range:
        return "shoot"
    if goal > cfg.shoot_range and goalie > cfg.goalie_near:
        return "dribble"
    if _mate_ball_distance(wm, 50) is not None:
        return "pass"
    return "shoot" if clear else "dribble"
