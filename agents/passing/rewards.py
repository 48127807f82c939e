"""Each design's rewards, computed from what the agent itself perceives.

The thesis rewards agents for what *they* sense, not for what the trainer knows. Here an agent
perceives the episode's outcome by hearing the trainer's announcement (as players hear the
referee call a goal) and perceives distances with its own world model.

Role design (both roles, one agent):
  +10 the agent sees a goal; -1 it sees the goalie catch the ball; +0.1 at a decision when the
  agent is at the ball (kickable) and the teammate is more than 10 m from the ball.
Task 1 ("prepare for a pass"), at the capture that ends the episode, both agents:
  +10 if the captor is the agent marked nearest at the start and the other attacker is farther
  than ``receive_distance`` (10 m) from the ball; -1 if both attackers are at the ball (within
  ``at_ball_distance``, 2 m); 0 otherwise. The thesis writes the condition in its state's
  slices, "distance(other) > 2"; the task-1 state numbers the 5 m slices from 1 (1: 0-5 m,
  2: 5-10 m, 3: 10-15 m, ...; 0 is "unseen"), so "> 2" is "farther than 10 m". The open spot
  of ``RunToOpen`` is 12.5 m from the ball, the middle of slice 3, so an agent that has run to
  open earns the reward through its own estimate's noise (at exactly 10 m, as it was, it
  earned it about half the time).
Task 2 ("act with the ball"), the learner only, per decision:
  +10 goal, -1 catch, ``other`` (1, as the thesis states) for any other step or ending.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from agents.world_model import WorldModel

__all__ = ["Rewards", "teammate_far_from_ball", "task1_reward"]


@dataclass(frozen=True)
class Rewards:
    goal: float = 10.0
    catch: float = -1.0
    at_ball_mate_far: float = 0.1
    mate_far_distance: float = 10.0
    task1_success: float = 10.0
    task1_both_at_ball: float = -1.0
    receive_distance: float = 10.0
    at_ball_distance: float = 2.0
    task2_other: float = 1.0


def _mate_ball_distance(wm: WorldModel, max_age: int = 20) -> float | None:
    mate = wm.teammate()
    if mate is None or mate.age(wm.time) > max_age:
        return None
    return math.hypot(mate.x - wm.ball.x, mate.y - wm.ball.y)


def teammate_far_from_ball(wm: WorldModel, distance: float = 10.0) -> bool:
    """True when the agent believes its teammate is more than ``distance`` m from the ball."""
    d = _mate_ball_distance(wm)
    return d is not None and d > distance


def task1_reward(wm: WorldModel, captor: int, nearest: int, rw: Rewards) -> float:
    """The task-1 reward at a capture, from this agent's own estimates."""
    own = wm.ball_dist()
    mate = _mate_ball_distance(wm)
    if mate is None:
        mate = math.inf
    if own <= rw.at_ball_distance and mate <= rw.at_ball_distance:
        return rw.task1_both_at_ball
    other = own if captor != wm.unum else mate
    if captor == nearest and other > rw.receive_distance:
        return rw.task1_success
    return 0.0
