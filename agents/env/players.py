"""The env's players: the learners' bodies, the still teammate of task 2, the defenders.

A learner is a :class:`agents.player.SoccerAgent` (world model, parameter messages, the neck
kept on the ball) whose body command is whatever the env set for this cycle: the policy lives
outside, in the user's code. The scripted players are small hand-written policies driven by
the same lockstep; with the goalie (``agents.goalie.Goalie``) they idle until the trainer says
an episode started and again once it ended, so nothing of one episode acts on the next.
"""

from __future__ import annotations

import math

from agents.passing.announce import TRAINER_SENDERS
from agents.passing.announce import read as read_announcement
from agents.passing.attacker import AttackerConfig
from agents.player import SoccerAgent
from agents.sensors import Hear, See
from agents.skills import (
    CaptureBall,
    Dribble,
    MetaAction,
    Pass,
    RunToOpen,
    Shoot,
    go_to,
    kick_towards,
    turn_command,
)
from agents.world_model import WorldModel

__all__ = ["Learner", "StillPlayer", "Defender", "EpisodeListener", "make_skill", "start_side"]

_ATTACKER = AttackerConfig()  # the built-in attacker's meta-action parameters


class EpisodeListener(SoccerAgent):
    """A player that acts only between the trainer's ``rs_start`` and ``rs_end``."""

    def __init__(self, team: str, version: int, goalie: bool = False) -> None:
        super().__init__(team, version, goalie)
        self.active = False
        self.start_heard = -1

    def on_heard(self, h: Hear) -> None:
        if h.sender not in TRAINER_SENDERS:
            return
        ann = read_announcement(h.message)
        if ann is None:
            return
        if ann.what == "start":
            self.active = True
            self.start_heard = h.time
            self.wm.forget_objects()
            self.realign_view()
            self.on_start()
        elif ann.what in ("end", "finish"):
            self.active = False

    def on_start(self) -> None:
        """Hook: an episode began."""

    def act(self) -> list[str]:
        return super().act() if self.active else []


class Learner(SoccerAgent):
    """A learning agent's body: sends ``body`` (set by the env each cycle) and keeps its neck on
    the ball. ``sees`` counts the ``see`` messages of the new layout (taken after the cycle it
    was placed in) at the normal view width (after the see schedule was restarted): the ones an
    episode's first state is read from."""

    def __init__(self, team: str, version: int) -> None:
        super().__init__(team, version)
        self.body: str | None = None
        self.active = False
        self.sees = 0
        self.placed_at = 0
        self.skill: MetaAction | None = None
        self.skill_role = -1
        self.side_sign = 0
        self.kicked_at = -1
        self.decisions = 0

    def on_message(self, head: str, record: object) -> None:
        super().on_message(head, record)
        if head == "see" and isinstance(record, See) and self._view_step == 0 \
                and record.time > self.placed_at:
            self.sees += 1

    def begin(self, now: int) -> None:
        """A new layout is placed at time ``now``: a fresh world model (nothing of the last
        episode, nor of the handshake, may steer this one), the see schedule restarted."""
        old = self.wm
        self.wm = WorldModel(team=old.team, side=old.side, unum=old.unum, params=old.params,
                             time=old.time, play_mode=old.play_mode, stamina=old.stamina,
                             view_width=old.view_width, synch_see=old.synch_see)
        self.realign_view()
        self.placed_at = now
        self.sees = 0
        self.body = None
        self.skill = None
        self.skill_role = -1
        self.side_sign = 0
        self.kicked_at = -1
        self.decisions = 0
        self.active = True

    def decide(self) -> str | None:
        body, self.body = self.body, None
        return body

    def act(self) -> list[str]:
        return super().act() if self.active else []


class StillPlayer(EpisodeListener):
    """Task 2's teammate: stands where the trainer put it, its head on the ball."""


class Defender(EpisodeListener):
    """A half-field defender: marks an attacker between it and the goal, goes for a near ball.

    The defender that believes itself nearest to the ball among its team (``chase`` metres of
    margin), or any defender within ``attack_distance`` of the ball, runs at the ball's
    predicted position (``CaptureBall.intercept_point``) and, once it can kick, clears it
    towards the far side of the field. The others take the attacker of their rank (defender
    ``k`` of the team marks the ``k``-th attacker nearest to their goal) and stand
    ``mark_distance`` metres from it on its line to the goal. Ties in beliefs can send two
    defenders to the ball, as in any team without communication.
    """

    def __init__(self, team: str, version: int, rank: int, attack_distance: float = 5.0,
                 mark_distance: float = 2.5) -> None:
        super().__init__(team, version)
        self.rank = rank
        self.attack_distance = attack_distance
        self.mark_distance = mark_distance

    def decide(self) -> str | None:
        wm = self.wm
        if wm.last_see_time <= self.start_heard:
            return None
        if wm.localised_time < 0 or wm.ball.age(wm.time) > 5:
            return turn_command(wm, 60.0)
        if wm.ball_kickable():
            gx, _gy = wm.own_goal()
            return kick_towards(wm, -gx * 0.4, math.copysign(30.0, wm.ball.y or 1.0), 2.5)
        bd = wm.ball_dist()
        mates = [p for p in wm.players if p.mate is True and p.age(wm.time) < 20]
        nearest = all(math.hypot(p.x - wm.ball.x, p.y - wm.ball.y) > bd - 1.0 for p in mates)
        if bd < self.attack_distance or nearest:
            tx, ty = CaptureBall.intercept_point(wm)
            return go_to(wm, tx, ty)
        tx, ty = self._mark_point(wm)
        if wm.dist_to(tx, ty) > 1.0:
            return go_to(wm, tx, ty, power=80.0)
        ang = wm.dir_to(wm.ball.x, wm.ball.y)
        return turn_command(wm, ang) if abs(ang) > 20.0 else None

    def _mark_point(self, wm: WorldModel) -> tuple[float, float]:
        gx, gy = wm.own_goal()
        opps = sorted((p for p in wm.players if p.mate is False and p.age(wm.time) < 30),
                      key=lambda p: math.hypot(p.x - gx, p.y - gy))
        if not opps:
            bx, by = wm.ball.x, wm.ball.y
            d = math.hypot(bx - gx, by - gy) or 1.0
            return gx + (bx - gx) / d * min(d, 12.0), gy + (by - gy) / d * min(d, 12.0)
        o = opps[min(self.rank - 1, len(opps) - 1)]
        d = math.hypot(o.x - gx, o.y - gy) or 1.0
        k = max(0.0, d - self.mark_distance) / d
        return gx + (o.x - gx) * k, gy + (o.y - gy) * k


def make_skill(name: str, side_sign: int) -> MetaAction:
    """One of the thesis's meta-actions with the built-in attacker's parameters."""
    c = _ATTACKER
    if name == "captureBall":
        return CaptureBall(c.capture_dashes)
    if name == "runToOpen":
        return RunToOpen(side_sign or 1, c.open_dashes, c.open_advance, c.open_lateral)
    if name == "pass":
        return Pass()
    if name == "shoot":
        return Shoot()
    if name == "dribble":
        return Dribble()
    raise ValueError(f"unknown meta-action {name!r}")


def start_side(wm: WorldModel) -> int:
    """+1/-1: the side of the ball-goal line the agent is on (runToOpen keeps to it)."""
    gx, gy = wm.attack_goal()
    bx, by = wm.ball.x, wm.ball.y
    cross = (gx - bx) * (wm.y - by) - (gy - by) * (wm.x - bx)
    return 1 if cross >= 0 else -1

