"""The env's trainer: places an episode when ``reset`` asks and tells when it is over.

For 2 vs 1 passing it is the built-in experiment's trainer (``coach.trainer.PassingTrainer``):
the same layouts from the same random stream and the same end checks, so an episode of the env
is an episode of ``rolesoccer train passing``. What differs is who decides when: the built-in
trainer starts the next episode one cycle after the last ended, the env's waits for ``reset``.
Two more differences, both so that every episode starts alike: each start switches the play
mode back to ``play_on`` (after a goal or a catch the referee is in a goal or free-kick mode,
and would later put the ball on the centre spot), and the start word the scripted players wait for is said with the
first ``step``, so they do not move while the learners wait for their first look at the new
layout.

The half-field layout (N attackers against M defenders and a goalie, HFO's setting):

* half field x in [0, 52.5], y in [-34, 34]; the attackers play left to right;
* the ball at a uniform point x in [0, 15], y in [-15, 15]; attacker 1 ``behind_ball`` m
  behind it facing the goal; the other attackers uniform in x in [0, 25], y in [-20, 20];
* the goalie at (50, 0); the defenders uniform in x in [30, 45], y in [-15, 15]; every player at
  least ``min_spawn_gap`` m from the ball and from each other, the others facing the ball;
* the episode ends on a goal, a goalie catch (``catch``), a defender with the ball in its
  kickable area (``captured``, HFO's CAPTURED_BY_DEFENSE), the ball leaving the half field
  (``out``) or the time cap (``time``).
"""

from __future__ import annotations

import math

from agents.passing.announce import end_word, start_word
from coach.trainer import PassingTrainer, TrainerConfig

__all__ = ["EnvTrainer", "HALF_X", "HALF_Y", "PASSING_KINDS"]

HALF_X = (0.0, 52.5)
HALF_Y = (-34.0, 34.0)
GOAL_X = 52.5
PASSING_KINDS = ("role", "t1", "t2")


class EnvTrainer(PassingTrainer):
    """``task`` is ``passing`` (``kind`` role, t1 or t2) or ``halffield`` (N v M + goalie)."""

    def __init__(self, cfg: TrainerConfig, task: str = "passing", kind: str = "role",
                 attackers: int = 2, defenders: int = 1) -> None:
        cfg.design = "role" if kind == "role" else "task"
        super().__init__(cfg)
        self.task = task
        self.env_kind = kind
        self.n_attackers = attackers
        self.n_defenders = defenders
        self.env_episode = 0
        self.start_say = ""
        self.kicked_off = False

    def act(self) -> list[str]:
        out, self.pending = self.pending, []
        return out

    # ---------------------------------------------------------------- episodes
    def place(self) -> None:
        """Queue the next episode's layout (sent with the next cycle)."""
        self.env_episode += 1
        cmds = ["(change_mode play_on)"]
        if self.task == "passing":
            # the built-in trainer picks the kind from its episode number: 1, 3, ... are task 1,
            # 4, 8, ... task 2 with attacker 1 learning
            self.episode = {"role": self.env_episode - 1,
                            "t1": 2 * (self.env_episode - 1),
                            "t2": 4 * self.env_episode - 1}[self.env_kind]
            layout = self._start()
            self.start_say = layout.pop()  # "(say rs_start_...)": said at the first step
        else:
            layout = self._start_halffield()
        self.pending += cmds + layout

    def kick_off(self) -> None:
        """Start the game (alone in its cycle): a seeded server restarts its random stream."""
        self.pending.append("(change_mode play_on)")
        self.kicked_off = True

    def go(self) -> None:
        """The first step of an episode: the scripted players may move, the clock runs."""
        self.pending.append(self.start_say)
        self.caught = False
        self.start_time = self.see.time if self.see else 0

    def end(self, outcome: str) -> None:
        word = {"captured": "catch"}.get(outcome, outcome)
        self.pending.append(f"(say {end_word(self.env_episode, word)})")

    def outcome(self) -> tuple[str, int]:
        """(outcome, captor) of this cycle's ``see_global``; ("", 0) while the episode runs."""
        if self.task == "passing":
            att, _goalie = self._players()
            return self._check(att)
        return self._check_halffield()

    # ---------------------------------------------------------------- half field
    def _half_players(self) -> tuple[dict[int, object], dict[int, object]]:
        att: dict[int, object] = {}
        dfn: dict[int, object] = {}
        for p in self.see.players if self.see else []:
            if len(p.name) >= 3 and p.name[1] == self.cfg.attackers:
                att[int(p.name[2])] = p
            elif len(p.name) >= 3 and p.name[1] == self.cfg.goalie_team:
                dfn[int(p.name[2])] = p
        return att, dfn

    def _check_halffield(self) -> tuple[str, int]:
        b = self.see.ball if self.see else None
        if b is None:
            return "", 0
        if self.caught:
            return "catch", 0
        if b.x > GOAL_X:
            return ("goal" if abs(b.y) < self.cfg.goal_half_width else "out"), 0
        if not (HALF_X[0] <= b.x and HALF_Y[0] <= b.y <= HALF_Y[1]):
            return "out", 0
        _att, dfn = self._half_players()
        for unum, p in sorted(dfn.items()):
            if unum != 1 and math.hypot(p.x - b.x, p.y - b.y) <= self.cfg.kickable_area:
                return "captured", unum
        if self.see.time - self.start_time >= self.cfg.max_cycles:
            return "time", 0
        return "", 0

    def _free_point(self, xs: tuple[float, float], ys: tuple[float, float],
                    taken: list[tuple[float, float]]) -> tuple[float, float]:
        gap = self.cfg.min_spawn_gap
        for _ in range(1000):
            x = xs[0] + (xs[1] - xs[0]) * self.rng.random()
            y = ys[0] + (ys[1] - ys[0]) * self.rng.random()
            if all(math.hypot(x - tx, y - ty) >= gap for tx, ty in taken):
                return x, y
        return xs[0], ys[0]  # not reached with at most 9 players in these boxes

    def _start_halffield(self) -> list[str]:
        c = self.cfg
        bx = 15.0 * self.rng.random()
        by = -15.0 + 30.0 * self.rng.random()
        d = math.hypot(GOAL_X - bx, by) or 1.0
        first = (bx - (GOAL_X - bx) / d * c.behind_ball, by + by / d * c.behind_ball)
        taken = [(bx, by), first]
        att = {1: first}
        for unum in range(2, self.n_attackers + 1):
            att[unum] = self._free_point((0.0, 25.0), (-20.0, 20.0), taken)
            taken.append(att[unum])
        dfn = {1: c.goalie_start}
        for unum in range(2, self.n_defenders + 2):
            dfn[unum] = self._free_point((30.0, 45.0), (-15.0, 15.0), taken)
            taken.append(dfn[unum])
        cmds = []
        for team, pos in ((c.attackers, att), (c.goalie_team, dfn)):
            for unum, (x, y) in pos.items():
                f = math.degrees(math.atan2(by - y, bx - x))
                if team == c.attackers and unum == 1:
                    f = math.degrees(math.atan2(-by, GOAL_X - bx))
                cmds.append(f"(move (player {team} {unum}) {x:.3f} {y:.3f} {f:.2f} 0 0)")
        cmds.append(f"(move (ball) {bx:.3f} {by:.3f} 0 0 0)")
        cmds.append("(recover)")
        self.kind = "role"
        self._ball0 = (bx, by)
        self.start_say = f"(say {start_word(self.env_episode, 'role')})"
        return cmds
