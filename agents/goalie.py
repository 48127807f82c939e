"""The goalie: stands in front of its goal tracking the ball, attacks it when it is near.

Behaviour (the thesis's opponent in 2 vs 1 passing, not a learner):

* it guards a point ``guard_radius`` metres out from its goal centre on the goal-ball line,
  turning to face the ball when it is there; with ``track_shots`` (off by default: the issue's
  goalie only tracks the ball) a ball rolling at the goal makes it guard instead the point where
  the ball's path crosses that guard line, a much stronger goalie;
* when the ball is closer than ``attack_distance`` (4 m) it runs at the ball's predicted
  position;
* when the ball is inside its catchable area (``catchable_area_l``, straight ahead of the
  catch direction) and play is on it sends ``(catch dir)``, then waits ``catch_ban_cycle``
  cycles as the server requires before trying again.

``rolesoccer goalie --host H --port P`` starts one (see :func:`main`).
"""

from __future__ import annotations

import argparse
import math
import sys

import trio

from agents.client import (
    ClientError,
    ClientStopped,
    add_connection_arguments,
    connection_options,
    run_agent,
)
from agents.passing.announce import TRAINER_SENDERS
from agents.passing.announce import read as read_announcement
from agents.player import SoccerAgent
from agents.sensors import Hear
from agents.skills import CaptureBall, go_to, turn_command

__all__ = ["Goalie", "main", "add_arguments", "run"]


class Goalie(SoccerAgent):
    def __init__(self, team: str = "Goalie", version: int = 15, guard_radius: float = 2.0,
                 attack_distance: float = 4.0, wait_for_start: bool = True,
                 track_shots: bool = False) -> None:
        super().__init__(team, version, goalie=True)
        self.guard_radius = guard_radius
        self.attack_distance = attack_distance
        self.track_shots = track_shots
        self.start_heard = -1
        self.catch_wait = 0
        self.catches = 0
        # Idle (not even the neck moves) until the trainer's first rs_start: what a player does
        # while the others connect must not carry into episode 1 (reproducible runs).
        self.paused = wait_for_start

    def on_heard(self, h: Hear) -> None:
        if h.sender not in TRAINER_SENDERS:
            return
        ann = read_announcement(h.message)
        if ann is None:
            return
        if ann.what == "finish":
            self.finished = True
        elif ann.what == "end":
            self.paused = True
            self.hold_view()
        elif ann.what == "start":
            self.paused = False
            self.catch_wait = 0
            self.start_heard = h.time
            self.wm.forget_objects()
            self.realign_view()

    def on_message(self, head: str, record: object) -> None:
        super().on_message(head, record)
        if head == "ok" and self.paused and self.wm.synch_see:
            self.hold_view()  # waiting for the first start (see SoccerAgent.hold_view)

    def act(self) -> list[str]:
        return self.view_commands() if self.paused else super().act()

    def decide(self) -> str | None:
        wm = self.wm
        if wm.last_see_time <= self.start_heard:
            return None  # no see of the new layout yet
        if self.catch_wait > 0:
            self.catch_wait -= 1
        if wm.localised_time < 0:
            return turn_command(wm, 60.0)
        if wm.ball.age(wm.time) > 3:
            return turn_command(wm, 45.0)
        bx, by = wm.ball.x, wm.ball.y
        bd = wm.ball_dist()
        if wm.ball.rel_dist is not None and wm.ball.seen_time == wm.time:
            bd = wm.ball.rel_dist
        reach = wm.params["catchable_area_l"] * 0.95
        if bd <= reach and self.catch_wait == 0 and wm.play_mode == "play_on":
            self.catch_wait = int(wm.params["catch_ban_cycle"]) + 1
            self.catches += 1
            return f"(catch {wm.dir_to(bx, by):.2f})"
        if bd < self.attack_distance:
            tx, ty = CaptureBall.intercept_point(wm)
            return go_to(wm, tx, ty)
        gx, gy = wm.own_goal()
        dx, dy = bx - gx, by - gy
        d = math.hypot(dx, dy) or 1.0
        tx, ty = gx + dx / d * self.guard_radius, gy + dy / d * self.guard_radius
        shot = self.shot_crossing(bx, by) if self.track_shots else None
        if shot is not None:
            tx, ty = shot
        if wm.dist_to(tx, ty) > 0.7:
            return go_to(wm, tx, ty, power=100.0 if shot else 80.0)
        ang = wm.dir_to(bx, by)
        if abs(ang) > 15.0:
            return turn_command(wm, ang)
        return None


    def shot_crossing(self, bx: float, by: float) -> tuple[float, float] | None:
        """Where a ball rolling at the goal crosses the guard line x = goal -/+ guard_radius."""
        wm = self.wm
        vx, vy = wm.ball.vx, wm.ball.vy
        gx, _gy = wm.own_goal()
        line_x = gx - math.copysign(self.guard_radius, gx)
        if math.hypot(vx, vy) < 0.3 or (line_x - bx) * vx <= 0:
            return None
        t = (line_x - bx) / vx
        y = by + vy * t
        if abs(y) > wm.goal_half_width() + 2.0:
            return None
        return line_x, y


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=6000)
    ap.add_argument("--team", default="Goalie")
    ap.add_argument("--version", type=int, default=15, choices=(15, 18, 19))
    ap.add_argument("--track-shots", action="store_true",
                    help="move onto a rolling ball's path to the goal (a stronger goalie)")
    add_connection_arguments(ap)


def run(args: argparse.Namespace) -> int:
    goalie = Goalie(args.team, args.version, track_shots=args.track_shots)
    try:
        trio.run(lambda: run_agent(goalie, args.host, args.port, timeout=args.timeout,
                                   **connection_options(args)))
    except ClientError as e:
        print(f"rolesoccer goalie: {e}", file=sys.stderr)
        return 1
    except ClientStopped as e:
        print(f"rolesoccer goalie: {e}", file=sys.stderr)
        return e.status
    except KeyboardInterrupt:
        return 130
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="rolesoccer goalie", description=__doc__.splitlines()[0])
    add_arguments(ap)
    return run(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
