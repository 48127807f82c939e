"""The learning attacker of 2 vs 1 passing, in the role design or the task design.

One process per attacker (``rolesoccer player``). It waits for the trainer's ``rs_start``,
decides at every decision point (episode start, end of a meta-action, change of role) with its
Q(lambda) tables, executes the chosen meta-action cycle by cycle, and learns when the trainer
says ``rs_end``. It writes, under ``--out``:

* ``attacker<U>_episodes.csv``: episode, kind, outcome, length (cycles the agent perceived),
  return, decisions, the count of each action taken, passes;
* ``attacker<U>_decisions.csv``: every decision (episode, time, kind, role, state, action), from
  which the experiment computes the coordination figure;
* ``attacker<U>_q.npz``: its Q-tables (``without_ball``/``with_ball`` or ``task1``/``task2``),
  written at the end and whenever the run stops (Ctrl-C, SIGTERM, SIGHUP, the runner's death),
  so files are complete;
* ``attacker<U>_state.json``: what else a resumed run needs to go on exactly where this one
  ended (the random generator's state, the episode count); ``--resume DIR`` reads it and the
  tables from DIR and appends to the CSVs.

``--policy random|oracle`` (``agents.passing.policies``) replaces the learner's choice by a
baseline's: uniform over the same actions, or the hand-written oracle; a baseline never
updates its tables and writes none.

Roles (role design): "with ball" when the ball is kickable, actions {pass, shoot, dribble};
"without ball" otherwise, actions {captureBall, runToOpen}. Tasks (task design): task 1 "prepare
for a pass" {captureBall, runToOpen}, Q(lambda); task 2 "act with the ball" {pass, shoot,
dribble}, plain Q-learning (lambda = 0), the learner capturing the ball again (not a decision)
after a dribble.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from collections import Counter
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import trio

from agents.client import (
    ClientError,
    ClientStopped,
    add_connection_arguments,
    connection_options,
    run_agent,
)
from agents.passing import states
from agents.passing.announce import TRAINER_SENDERS, Announcement
from agents.passing.announce import read as read_announcement
from agents.passing.learner import DecisionLearner, LearnConfig, warm_up
from agents.passing.policies import POLICIES, oracle_with_ball, oracle_without_ball, random_action
from agents.passing.rewards import Rewards, task1_reward, teammate_far_from_ball
from agents.player import SoccerAgent
from agents.sensors import Hear
from agents.skills import CaptureBall, Dribble, MetaAction, Pass, RunToOpen, Shoot

__all__ = ["AttackerConfig", "PassingAttacker", "main", "WITHOUT_BALL", "WITH_BALL",
           "ROLE_ACTIONS", "TASK_ACTIONS", "EPISODE_FIELDS", "DECISION_FIELDS"]

WITHOUT_BALL, WITH_BALL = 0, 1
ROLE_ACTIONS = {WITHOUT_BALL: ("captureBall", "runToOpen"),
                WITH_BALL: ("pass", "shoot", "dribble")}
TASK_ACTIONS = {1: ("captureBall", "runToOpen"), 2: ("pass", "shoot", "dribble")}
ACTION_NAMES = ("captureBall", "runToOpen", "pass", "shoot", "dribble")
EPISODE_FIELDS = ["episode", "kind", "outcome", "length", "return", "decisions", "passes",
                  *ACTION_NAMES]
DECISION_FIELDS = ["episode", "time", "kind", "role", "state", "action"]


@dataclass
class AttackerConfig:
    design: str = "role"  # role | task
    team: str = "Attackers"
    version: int = 15
    seed: int = 0
    out: Path | None = None
    load: Path | None = None
    #: a checkpoint folder: its tables and state, and the CSVs in ``out`` are appended to
    resume: Path | None = None
    learn: bool = True
    #: who chooses: ``learned`` (the Q-tables), ``random`` or ``oracle`` (never learn)
    policy: str = "learned"
    learning: LearnConfig = field(default_factory=LearnConfig)
    rewards: Rewards = field(default_factory=Rewards)
    capture_dashes: int = 10
    open_dashes: int = 10
    open_advance: float = RunToOpen.ADVANCE
    open_lateral: float = RunToOpen.LATERAL
    #: every this many episodes, a copy of the tables in ``out/q_at_<episodes>/`` (0: none)
    snapshot_every: int = 0
    #: after a kick, cycles to wait at most for the ball to leave the kickable area
    release_cycles: int = 4


class PassingAttacker(SoccerAgent):
    def __init__(self, cfg: AttackerConfig) -> None:
        super().__init__(cfg.team, cfg.version)
        self.cfg = cfg
        self.rng = np.random.default_rng(cfg.seed)
        if cfg.policy not in POLICIES:
            raise ValueError(f"unknown policy {cfg.policy!r}")
        if cfg.policy != "learned":
            cfg = replace(cfg, learn=False)
            self.cfg = cfg
        lc = cfg.learning
        if cfg.design == "role":
            self.learners = {"role": DecisionLearner(
                ["without_ball", "with_ball"],
                [(states.N_WITHOUT_BALL, 2), (states.N_WITH_BALL, 3)], lc, self.rng, cfg.learn)}
        elif cfg.design == "task":
            self.learners = {
                "t1": DecisionLearner(["task1"], [(states.N_TASK1, 2)], lc, self.rng, cfg.learn),
                "t2": DecisionLearner(["task2"], [(states.N_TASK2, 3)], replace(lc, lam=0.0),
                                      self.rng, cfg.learn),
            }
        else:
            raise ValueError(f"unknown design {cfg.design!r}")
        self.active = False
        self.ann: Announcement | None = None
        self.start_heard = 0
        self.skill: MetaAction | None = None
        self.skill_role = -1
        self.side_sign = 0
        self.kicked_at = -1
        self.view_ready = -1
        self.actions: Counter[str] = Counter()
        self.episodes_done = 0
        self._files: dict[str, tuple] = {}
        self._saved = True  # nothing to save until the tables are set up (see on_init)

    # ---------------------------------------------------------------- files
    def _writer(self, name: str, fields: list[str]) -> csv.DictWriter | None:
        if self.cfg.out is None:
            return None
        if name not in self._files:
            self.cfg.out.mkdir(parents=True, exist_ok=True)
            path = self.cfg.out / f"attacker{self.wm.unum}_{name}.csv"
            append = self.cfg.resume is not None and path.exists() and path.stat().st_size > 0
            f = open(path, "a" if append else "w", newline="")  # noqa: SIM115
            w = csv.DictWriter(f, fieldnames=fields)
            if not append:
                w.writeheader()
            self._files[name] = (f, w)
        return self._files[name][1]

    def q_path(self, base: Path) -> Path:
        return base / f"attacker{self.wm.unum}_q.npz"

    def state_path(self, base: Path) -> Path:
        return base / f"attacker{self.wm.unum}_state.json"

    def save(self) -> None:
        if self.cfg.out is None:
            return
        if self.cfg.policy != "learned":  # a baseline has no tables worth keeping
            for f, _w in self._files.values():
                f.flush()
            return
        self._save_tables(self.cfg.out)
        # what a resumed run needs besides the tables (write, then rename: never half a file)
        state = {"design": self.cfg.design, "episodes": self.episodes_done,
                 "rng": self.rng.bit_generator.state}
        path = self.state_path(self.cfg.out)
        path.with_name(path.name + ".tmp").write_text(json.dumps(state) + "\n")
        os.replace(path.with_name(path.name + ".tmp"), path)
        for f, _w in self._files.values():
            f.flush()

    def _save_tables(self, base: Path) -> None:
        for key, learner in self.learners.items():
            learner_path = self.q_path(base)
            if len(self.learners) > 1:
                learner_path = learner_path.with_name(f"attacker{self.wm.unum}_q_{key}.npz")
            learner.save(learner_path, design=self.cfg.design, episodes=self.episodes_done)

    def on_init(self, reply: list) -> None:
        super().on_init(reply)
        tables = self.cfg.resume if self.cfg.resume is not None else self.cfg.load
        if tables is not None:
            for key, learner in self.learners.items():
                p = self.q_path(tables)
                if len(self.learners) > 1:
                    p = p.with_name(f"attacker{self.wm.unum}_q_{key}.npz")
                learner.load(p)
        if self.cfg.resume is not None:
            state = json.loads(self.state_path(self.cfg.resume).read_text())
            if state["design"] != self.cfg.design:
                raise ValueError(f"{self.cfg.resume}: a {state['design']}-design checkpoint")
            self.rng.bit_generator.state = state["rng"]
            self.episodes_done = int(state["episodes"])
        self._saved = False  # from now on closing writes the tables (never over them before)

    def on_close(self, reason: str) -> None:
        if not self._saved:
            self.save()
            self._saved = True
        for f, _w in self._files.values():
            f.close()
        self._files.clear()

    # ---------------------------------------------------------------- episodes
    def on_heard(self, h: Hear) -> None:
        if h.sender not in TRAINER_SENDERS:
            return
        ann = read_announcement(h.message)
        if ann is None:
            return
        if ann.what == "finish":
            self.save()
            self._saved = True
            self.finished = True
        elif ann.what == "start":
            self._begin(ann, h.time)
        elif ann.what == "end" and self.active and self.ann and ann.episode == self.ann.episode:
            self._end(ann, h.time)

    def _learner(self) -> DecisionLearner:
        kind = self.ann.kind if self.ann else "role"
        return self.learners["role" if kind == "role" else kind]

    def _begin(self, ann: Announcement, t: int) -> None:
        self.ann = ann
        self.active = True
        self.start_heard = t
        self.skill = None
        self.skill_role = -1
        self.side_sign = 0
        self.kicked_at = -1
        self.view_ready = -1
        self.actions = Counter()
        self.wm.forget_objects()
        self.realign_view()
        self._learner().begin_episode()

    def _end(self, ann: Announcement, t: int) -> None:
        assert self.ann is not None
        rw = self.cfg.rewards
        kind = self.ann.kind
        learner = self._learner()
        outcome = ann.outcome
        terminal = outcome != "time"
        final = 0.0
        role, state = WITHOUT_BALL, 0
        if kind == "role":
            final = {"goal": rw.goal, "catch": rw.catch}.get(outcome, 0.0)
            role, state = self._role_state()
        elif kind == "t1":
            if outcome == "capture":
                final = task1_reward(self.wm, ann.captor, self.ann.nearest, rw)
            state = states.task1_state(self.wm)
        elif kind == "t2":
            if self.ann.learner == self.wm.unum:
                final = {"goal": rw.goal, "catch": rw.catch}.get(outcome, rw.task2_other)
                if outcome == "time":
                    final = 0.0
                state = states.task2_state(self.wm)
        learner.end_episode(final, terminal, role, state)
        self.active = False
        self.hold_view()  # see SoccerAgent.hold_view: the next start then repeats
        self.episodes_done += 1
        every = self.cfg.snapshot_every
        if every and self.episodes_done % every == 0 and self.cfg.out is not None \
                and self.cfg.policy == "learned":
            # the tables as they were after this many episodes, loadable by eval --load
            self._save_tables(self.cfg.out / f"q_at_{self.episodes_done}")
        if kind == "t2" and self.ann.learner != self.wm.unum:
            return  # the still teammate of task 2 takes no decisions: no row
        w = self._writer("episodes", EPISODE_FIELDS)
        if w is not None:
            row = {"episode": ann.episode, "kind": kind, "outcome": outcome,
                   "length": t - self.start_heard, "return": f"{learner.episode_return:.4f}",
                   "decisions": learner.decisions, "passes": self.actions["pass"]}
            row.update({a: self.actions[a] for a in ACTION_NAMES})
            w.writerow(row)
            self._files["episodes"][0].flush()

    # ---------------------------------------------------------------- decisions
    def _role_state(self) -> tuple[int, int]:
        if self.wm.ball_kickable():
            return WITH_BALL, states.with_ball_state(self.wm)
        return WITHOUT_BALL, states.without_ball_state(self.wm)

    def _make(self, name: str) -> MetaAction:
        c = self.cfg
        if name == "captureBall":
            return CaptureBall(c.capture_dashes)
        if name == "runToOpen":
            return RunToOpen(self.side_sign or 1, c.open_dashes, c.open_advance, c.open_lateral)
        if name == "pass":
            return Pass()
        if name == "shoot":
            return Shoot()
        return Dribble()

    def _log_decision(self, kind: str, role: int, state: int, action: str) -> None:
        self.actions[action] += 1
        w = self._writer("decisions", DECISION_FIELDS)
        if w is not None and self.ann is not None:
            w.writerow({"episode": self.ann.episode, "time": self.wm.time, "kind": kind,
                        "role": role, "state": state, "action": action})

    def _start_side(self) -> int:
        """+1/-1: which side of the ball-goal line the agent starts on (for runToOpen)."""
        wm = self.wm
        gx, gy = wm.attack_goal()
        bx, by = wm.ball.x, wm.ball.y
        cross = (gx - bx) * (wm.y - by) - (gy - by) * (wm.x - bx)
        return 1 if cross >= 0 else -1

    def _baseline(self, names: tuple[str, ...], with_ball: bool) -> int | None:
        """The action index a baseline policy picks; None when the learner chooses."""
        if self.cfg.policy == "random":
            return random_action(len(names), self.rng)
        if self.cfg.policy == "oracle":
            pick = oracle_with_ball(self.wm) if with_ball else oracle_without_ball(self.wm)
            return names.index(pick)
        return None

    def _decide_role(self) -> None:
        role, state = self._role_state()
        learner = self._learner()
        if role == WITH_BALL and teammate_far_from_ball(self.wm, self.cfg.rewards.mate_far_distance):
            learner.reward(self.cfg.rewards.at_ball_mate_far)
        a = learner.decide(role, state, self._baseline(ROLE_ACTIONS[role], role == WITH_BALL))
        name = ROLE_ACTIONS[role][a]
        self._log_decision("role", role, state, name)
        self.skill, self.skill_role = self._make(name), role

    def _decide_task(self, task: int) -> None:
        learner = self._learner()
        if task == 1:
            state = states.task1_state(self.wm)
        else:
            state = states.task2_state(self.wm)
            if learner.pending is not None:
                learner.reward(self.cfg.rewards.task2_other)
        a = learner.decide(0, state, self._baseline(TASK_ACTIONS[task], task == 2))
        name = TASK_ACTIONS[task][a]
        self._log_decision(f"t{task}", 0, state, name)
        self.skill, self.skill_role = self._make(name), (WITH_BALL if task == 2 else WITHOUT_BALL)

    def on_message(self, head: str, record: object) -> None:
        super().on_message(head, record)
        if head == "ok" and not self.active and self.wm.synch_see:
            self.hold_view()  # waiting for the first start (see SoccerAgent.hold_view)

    def act(self) -> list[str]:
        # nothing between episodes but the view's hold (not even the neck): no command of a
        # finished episode may act on the next one, and nothing done before the first start
        # carries into it
        return super().act() if self.active else self.view_commands()

    def decide(self) -> str | None:
        if not self.active or self.ann is None:
            return None
        wm = self.wm
        if wm.last_see_time <= self.start_heard:
            return None  # no see of the new layout yet
        if self.ann.kind != "t2" and self.view_ready < 0:
            # the first decision without the ball waits for a see of the normal width: the
            # narrow see (60 degrees) of the schedule's realignment shows the teammate in only
            # half of the layouts, and "teammate unseen" is no state to choose on. Task 2's
            # learner has the ball at once and acts on its first see (waiting lets the goalie in)
            if self._view_step != 0 or wm.view_width != "normal":
                return None
            self.view_ready = wm.time
        if wm.last_see_time < self.view_ready:
            return None
        if not self.side_sign:
            self.side_sign = self._start_side()
        kind = self.ann.kind
        if kind == "t2" and self.ann.learner != wm.unum:
            return None  # the still teammate
        if self.kicked_at >= 0:
            # just kicked: a soft kick (dribble) leaves the ball kickable for a cycle or two;
            # the next decision waits until it has rolled out of reach (or release_cycles pass)
            if wm.ball_kickable() and wm.time - self.kicked_at < self.cfg.release_cycles:
                return None
            self.kicked_at = -1
        for _ in range(3):
            kickable = wm.ball_kickable()
            role = WITH_BALL if kickable else WITHOUT_BALL
            need = self.skill is None or self.skill.done
            if kind == "role":
                if need or role != self.skill_role:
                    self._decide_role()
            elif kind == "t1":
                if need:
                    self._decide_task(1)
            else:  # t2: decide with the ball, capture it again without
                if kickable and (need or self.skill_role != WITH_BALL):
                    self._decide_task(2)
                elif not kickable and (need or self.skill_role == WITH_BALL):
                    self.skill, self.skill_role = CaptureBall(self.cfg.capture_dashes), WITHOUT_BALL
            assert self.skill is not None
            cmd = self.skill.step(wm)
            if cmd is not None:
                if cmd.startswith("(kick"):
                    self.kicked_at = wm.time
                return cmd
        return None


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=6000)
    ap.add_argument("--team", default="Attackers")
    ap.add_argument("--design", choices=("role", "task"), default="role")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=None, help="directory for CSVs and Q-tables")
    ap.add_argument("--load", type=Path, default=None, help="start from these Q-tables")
    ap.add_argument("--resume", type=Path, default=None,
                    help="go on from this checkpoint folder (tables and random state); the "
                         "CSVs in --out are appended to")
    ap.add_argument("--eval", action="store_true", help="play greedily, do not learn")
    ap.add_argument("--policy", choices=POLICIES, default="learned",
                    help="learned (Q-tables), random (uniform) or oracle (hand-written); the "
                         "baselines never learn")
    ap.add_argument("--snapshot-every", type=int, default=0, metavar="N",
                    help="every N episodes, copy the tables to OUT/q_at_<episodes>/")
    ap.add_argument("--version", type=int, default=15, choices=(15, 18, 19))
    ap.add_argument("--alpha", type=float, default=0.2)
    ap.add_argument("--gamma", type=float, default=0.95)
    ap.add_argument("--lam", type=float, default=0.9)
    ap.add_argument("--temperature", type=float, default=1.0)
    ap.add_argument("--task2-other-reward", type=float, default=1.0)
    add_connection_arguments(ap)


def config_from_args(args: argparse.Namespace) -> AttackerConfig:
    return AttackerConfig(
        design=args.design, team=args.team, version=args.version, seed=args.seed,
        out=args.out, load=args.load, resume=args.resume, learn=not args.eval,
        policy=args.policy,
        learning=LearnConfig(args.alpha, args.gamma, args.lam, args.temperature),
        rewards=Rewards(task2_other=args.task2_other_reward),
        snapshot_every=max(0, args.snapshot_every))


def run(args: argparse.Namespace) -> int:
    if args.temperature <= 0 or not (0 <= args.lam <= 1) or not (0 < args.alpha <= 1):
        print("rolesoccer player: need temperature > 0, 0 <= lam <= 1, 0 < alpha <= 1",
              file=sys.stderr)
        return 2
    agent = PassingAttacker(config_from_args(args))
    warm_up()  # before connecting: the first decision must not outlast a synch cycle
    try:
        trio.run(lambda: run_agent(agent, args.host, args.port, timeout=args.timeout,
                                         **connection_options(args)))
    except ClientError as e:
        print(f"rolesoccer player: {e}", file=sys.stderr)
        return 1
    except ClientStopped as e:
        print(f"rolesoccer player: {e}; tables written", file=sys.stderr)
        return e.status
    except (OSError, KeyError, ValueError, TypeError) as e:  # unreadable --load/--resume files
        print(f"rolesoccer player: cannot load Q-tables or state: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="rolesoccer player",
                                 description="A learning 2 vs 1 passing attacker.")
    add_arguments(ap)
    return run(ap.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
