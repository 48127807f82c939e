"""The trainer (offline coach) that runs the 2 vs 1 passing episodes on the trainer port.

Why a separate process: in the thesis the trainer is the soccer server's offline coach. It sees
the whole field (``see_global``), puts the ball and players where an episode starts
(``move``), refills stamina (``recover``) and says when an episode begins and ends; the players
learn only from their own sensors. Episode layouts (global frame, the attackers play left to
right towards the goal at x = +52.5, the goalie guards it):

* test field: x in [22.5, 52.5], y in [-20, 20] (30 m x 40 m in front of the right goal);
* ``role`` episodes and task 1 (``t1``): the ball at ``ball_start`` (32.5, 0), 20 m from the
  goal (our reading of the thesis's Figure IV.9), the goalie at (50, 0), each attacker at a
  uniform random point within ``spawn_radius`` (20 m) of the ball inside the test field, at
  least ``min_spawn_gap`` m from the ball and from each other, facing the ball;
* task 2 (``t2``): the ball at a random point 10-20 m from the goal centre inside the test
  field, the learner ``behind_ball`` m behind it facing the goal, the other attacker (still)
  within 20 m of the ball.

An episode ends on a goal (the ball over the goal line between the posts), a goalie catch (the
server's ``goalie_catch_ball_r`` referee message), the ball leaving the test field, or the time
cap ``max_cycles``; task 1 also ends when an attacker has the ball within its kickable area,
task 2 when the still teammate has (the pass arrived). The end is said at cycle T, the next
layout is placed at T+1 while every player is paused, so no command of the old episode can act
on the new one; this is what makes a seeded synch-mode run repeatable.

``rolesoccer trainer --host H --port P ...`` runs one by hand (see :func:`main`). ``--state``
names where its random state and episode count are written when it stops (however it stops);
``--resume`` reads such a file, numbers episodes on from it and appends to the CSV, so a run
cut into segments (checkpoints) lays out exactly the episodes an unbroken one would.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trio

from agents.client import (
    Agent,
    ClientError,
    ClientStopped,
    add_connection_arguments,
    connection_options,
    run_agent,
)
from agents.passing.announce import FINISH, end_word, start_word
from agents.sensors import GlobalObject, Hear, SeeGlobal

__all__ = ["TrainerConfig", "PassingTrainer", "main", "add_arguments", "run", "EPISODE_FIELDS"]

EPISODE_FIELDS = [
    "episode",
    "kind",
    "outcome",
    "length",
    "start_time",
    "captor",
    "nearest",
    "learner",
    "ball_x",
    "ball_y",
]


@dataclass
class TrainerConfig:
    design: str = "role"  # role | task
    episodes: int = 100
    seed: int = 0
    attackers: str = "Attackers"
    goalie_team: str = "Goalie"
    ball_start: tuple[float, float] = (32.5, 0.0)
    goalie_start: tuple[float, float] = (50.0, 0.0)
    field_x: tuple[float, float] = (22.5, 52.5)
    field_y: tuple[float, float] = (-20.0, 20.0)
    spawn_radius: float = 20.0
    min_spawn_gap: float = 3.0
    behind_ball: float = 0.6
    max_cycles: int = 200
    goal_half_width: float = 7.01
    kickable_area: float = 1.085
    out_csv: Path | None = None
    #: where the random state and episode count go when the trainer stops
    state_out: Path | None = None
    #: a state file written by an earlier trainer: go on from it, appending to the CSV
    resume: Path | None = None
    version: int = 15
    extra: dict = field(default_factory=dict)


class PassingTrainer(Agent):
    one_command_per_datagram = True
    act_after = "see_global"
    bye_on_finish = False  # the trainer has no (bye)

    def __init__(self, cfg: TrainerConfig) -> None:
        self.cfg = cfg
        self.rng = np.random.default_rng(cfg.seed)
        self.state = "wait"  # wait | running | ended | finishing
        self.episode = 0
        self.kind = ""
        self.start_time = 0
        self.nearest = 0
        self.learner = 0
        self.caught = False
        self.see: SeeGlobal | None = None
        self.pending: list[str] = []
        self.outcomes: list[str] = []
        self.finish_wait = 0
        self._csv_file = None
        self._csv = None
        if cfg.resume is not None:
            state = json.loads(cfg.resume.read_text())
            if state["design"] != cfg.design:
                raise ValueError(f"{cfg.resume}: a {state['design']}-design trainer state")
            self.rng.bit_generator.state = state["rng"]
            self.episode = int(state["episode"])
        if cfg.out_csv is not None:
            cfg.out_csv.parent.mkdir(parents=True, exist_ok=True)
            append = (cfg.resume is not None and cfg.out_csv.exists()
                      and cfg.out_csv.stat().st_size > 0)
            self._csv_file = open(cfg.out_csv, "a" if append else "w", newline="")  # noqa: SIM115
            self._csv = csv.DictWriter(self._csv_file, fieldnames=EPISODE_FIELDS)
            if not append:
                self._csv.writeheader()
            self._csv_file.flush()

    # ---------------------------------------------------------------- protocol hooks
    def init_message(self) -> str:
        return f"(init (version {self.cfg.version}))"

    def after_init(self) -> list[str]:
        return ["(eye on)", "(ear on)"]

    def on_message(self, head: str, record: object) -> None:
        if head == "see_global":
            assert isinstance(record, SeeGlobal)
            self.see = record
            if self.synch is False:
                return
        elif head == "hear":
            assert isinstance(record, Hear)
            if record.sender == "referee" and record.message.startswith("goalie_catch_ball"):
                self.caught = True

    def on_close(self, reason: str) -> None:
        if self._csv_file is not None:
            self._csv_file.close()
            self._csv_file = None
        self.save_state()

    def save_state(self) -> None:
        """The random state and the episode count, written then renamed (never half a file)."""
        path = self.cfg.state_out
        if path is None:
            return
        state = {"design": self.cfg.design, "episode": self.episode,
                 "rng": self.rng.bit_generator.state}
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(state) + "\n")
        os.replace(tmp, path)

    # ---------------------------------------------------------------- episode logic
    def _players(self) -> tuple[dict[int, GlobalObject], GlobalObject | None]:
        att: dict[int, GlobalObject] = {}
        goalie = None
        for p in self.see.players if self.see else []:
            if len(p.name) >= 3 and p.name[1] == self.cfg.attackers:
                att[int(p.name[2])] = p
            elif len(p.name) >= 2 and p.name[1] == self.cfg.goalie_team:
                goalie = p
        return att, goalie

    def act(self) -> list[str]:
        if self.see is None:
            return []
        out, self.pending = self.pending, []
        att, goalie = self._players()
        if self.state == "wait":
            if len(att) >= 2 and goalie is not None:
                out.append("(change_mode play_on)")
                out += self._start()
        elif self.state == "running":
            outcome, captor = self._check(att)
            if outcome:
                out.append(f"(say {end_word(self.episode, outcome, captor)})")
                self._record(outcome, captor)
                self.state = "ended"
        elif self.state == "ended":
            if self.episode >= self.cfg.episodes:
                out.append(f"(say {FINISH})")
                self.state = "finishing"
            else:
                out += self._start()
        elif self.state == "finishing":
            self.finish_wait += 1
            if self.finish_wait >= 2:
                self.finished = True
        return out

    def _check(self, att: dict[int, GlobalObject]) -> tuple[str, int]:
        cfg = self.cfg
        b = self.see.ball if self.see else None
        if b is None:
            return "", 0
        if self.caught:
            return "catch", 0
        if b.x > 52.5:
            return ("goal" if abs(b.y) < cfg.goal_half_width else "out"), 0
        if not (cfg.field_x[0] <= b.x and cfg.field_y[0] <= b.y <= cfg.field_y[1]):
            return "out", 0
        if self.kind in ("t1", "t2"):
            for unum, p in sorted(att.items()):
                if self.kind == "t2" and unum == self.learner:
                    continue
                if math.hypot(p.x - b.x, p.y - b.y) <= cfg.kickable_area:
                    return "capture", unum
        if self.see.time - self.start_time >= cfg.max_cycles:
            return "time", 0
        return "", 0

    def _record(self, outcome: str, captor: int) -> None:
        self.outcomes.append(outcome)
        if self._csv is None or self.see is None:
            return
        self._csv.writerow(
            {
                "episode": self.episode,
                "kind": self.kind,
                "outcome": outcome,
                "length": self.see.time - self.start_time,
                "start_time": self.start_time,
                "captor": captor,
                "nearest": self.nearest,
                "learner": self.learner,
                "ball_x": f"{self._ball0[0]:.3f}",
                "ball_y": f"{self._ball0[1]:.3f}",
            }
        )
        self._csv_file.flush()  # type: ignore[union-attr]

    def _in_field(self, x: float, y: float, margin: float = 1.0) -> bool:
        c = self.cfg
        return (
            c.field_x[0] + margin <= x <= c.field_x[1] - margin
            and c.field_y[0] + margin <= y <= c.field_y[1] - margin
        )

    def _spawn_near(
        self, bx: float, by: float, taken: list[tuple[float, float]]
    ) -> tuple[float, float]:
        c = self.cfg
        for _ in range(1000):
            r = c.spawn_radius * math.sqrt(self.rng.random())
            a = 2 * math.pi * self.rng.random()
            x, y = bx + r * math.cos(a), by + r * math.sin(a)
            if self._in_field(x, y) and all(
                math.hypot(x - tx, y - ty) >= c.min_spawn_gap for tx, ty in [(bx, by), *taken]
            ):
                return x, y
        return bx - c.min_spawn_gap, by  # not reached for the default field

    def _start(self) -> list[str]:
        c = self.cfg
        self.episode += 1
        if c.design == "role":
            self.kind = "role"
        else:
            self.kind = "t1" if self.episode % 2 == 1 else "t2"
        self.nearest = self.learner = 0
        gx = 52.5
        cmds: list[str] = []
        if self.kind == "t2":
            while True:
                r = 10.0 + 10.0 * self.rng.random()
                a = math.pi + (self.rng.random() - 0.5) * math.pi  # in front of the goal
                bx, by = gx + r * math.cos(a), r * math.sin(a)
                if self._in_field(bx, by, margin=2.0):
                    break
            self.learner = 1 + (self.episode // 2) % 2
            d = math.hypot(gx - bx, by) or 1.0
            lx, ly = bx - (gx - bx) / d * c.behind_ball, by + by / d * c.behind_ball
            mate = self._spawn_near(bx, by, [(lx, ly)])
            pos = {self.learner: (lx, ly), 3 - self.learner: mate}
            face = {self.learner: math.degrees(math.atan2(-by, gx - bx))}
        else:
            bx, by = c.ball_start
            p1 = self._spawn_near(bx, by, [])
            p2 = self._spawn_near(bx, by, [p1])
            pos = {1: p1, 2: p2}
            face = {}
            d1, d2 = (math.hypot(p[0] - bx, p[1] - by) for p in (p1, p2))
            if self.kind == "t1":
                self.nearest = 1 if d1 <= d2 else 2
        self._ball0 = (bx, by)
        for unum, (x, y) in pos.items():
            f = face.get(unum, math.degrees(math.atan2(by - y, bx - x)))
            cmds.append(f"(move (player {c.attackers} {unum}) {x:.3f} {y:.3f} {f:.2f} 0 0)")
        gxp, gyp = c.goalie_start
        gface = math.degrees(math.atan2(by - gyp, bx - gxp))
        cmds.append(f"(move (player {c.goalie_team} 1) {gxp:.3f} {gyp:.3f} {gface:.2f} 0 0)")
        cmds.append(f"(move (ball) {bx:.3f} {by:.3f} 0 0 0)")
        cmds.append("(recover)")
        cmds.append(f"(say {start_word(self.episode, self.kind, self.nearest, self.learner)})")
        self.caught = False
        self.start_time = self.see.time if self.see else 0
        self.state = "running"
        return cmds


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=6001, help="the server's trainer (coach) port")
    ap.add_argument("--design", choices=("role", "task"), default="role")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-cycles", type=int, default=200)
    ap.add_argument("--csv", type=Path, default=None, help="write one line per episode here")
    ap.add_argument("--state", type=Path, default=None,
                    help="write the random state and episode count here when stopping")
    ap.add_argument("--resume", type=Path, default=None,
                    help="go on from this --state file (episodes numbered on, CSV appended)")
    add_connection_arguments(ap)


def run(args: argparse.Namespace) -> int:
    if args.episodes < 1 or args.max_cycles < 1:
        print("rolesoccer trainer: --episodes and --max-cycles must be at least 1",
              file=sys.stderr)
        return 2
    cfg = TrainerConfig(design=args.design, episodes=args.episodes, seed=args.seed,
                        max_cycles=args.max_cycles, out_csv=args.csv, state_out=args.state,
                        resume=args.resume)
    try:
        trainer = PassingTrainer(cfg)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"rolesoccer trainer: cannot resume from {args.resume}: {e}", file=sys.stderr)
        return 2
    try:
        trio.run(lambda: run_agent(trainer, args.host, args.port, timeout=args.timeout,
                                   **connection_options(args)))
    except ClientError as e:
        print(f"rolesoccer trainer: {e}", file=sys.stderr)
        return 1
    except ClientStopped as e:
        print(f"rolesoccer trainer: {e}; CSV written", file=sys.stderr)
        return e.status
    except KeyboardInterrupt:
        return 130
    finally:
        trainer.on_close("exit")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="rolesoccer trainer",
                                 description="Run 2 vs 1 passing episodes as the trainer.")
    add_arguments(ap)
    return run(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
