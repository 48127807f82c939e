"""The "thesis vs ours" table: each claim of Cilden (2001) beside our measured figure.

Why one module: ``make demo``'s report and ``docs/passing.md`` print the same table, from the
same files, so a claim and its measurement cannot drift apart. Every figure is a mean over
seeds with its 95 % interval (``coach.stats``), computed from the saved runs of a carry-track
``--seeds`` summary and two passing studies (``coach.experiments.seeds``): per seed, the
figure is read from that seed's CSVs over a window of episodes, exactly as
``coach.plots.curves`` computes a block. The thesis only observed its agents, so each row
quotes its words and says which of our numbers stands for them:

* roles: the with-ball role "learned to take correct action" -> goal % of the learned role
  design over its last 1,000 episodes, beside random and oracle; "no passing coordination"
  -> the coordination figure (share of decisions with one attacker at the ball and the other
  running to open) over the same window;
* tasks, "after running 1000 episodes ... the nearer agent captures and the other goes to
  open" -> task-1 success (the +10 of both conditions) and coordination over episodes
  501-1,000; the 3,000-episode target of the issue -> task-1 success over the last 500 task-1
  episodes of the first 3,000 episodes (a seeded run repeats, so these are the 3,000-episode
  run's), as a share of the oracle's;
* task 2 after 5,000 episodes, "goalie far from the ball: dribble most preferred; goalie at
  left or right: shoot or pass more likely" -> from the learned task-2 tables, the share of
  decisions (visit-weighted states) whose greedy action is dribble with the goalie at least
  ``FAR_GOALIE`` m from the ball, and the share whose greedy action is shoot or pass with the
  goalie nearer;
* carry-track: 8,998 wins of 10,000, enemy avoidance within about 100 episodes -> wins over
  10,000 episodes, and captures per 100 episodes in episodes 1-100, 101-200 and the last 1,000.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from coach.plots.curves import METRICS, load_run
from coach.stats import format_ci, mean_ci

__all__ = ["FAR_GOALIE", "window_figure", "task2_preferences", "passing_claims",
           "carrytrack_claims", "thesis_table"]

#: task 2's goalie distance slices are 3 m wide: slices 3 and up are "far" (>= 9 m)
FAR_GOALIE = 9.0


def _seed_dirs(study: Path, policy: str) -> list[Path]:
    return sorted((d for d in (study / policy).glob("seed_*")
                   if (d / "trainer_episodes.csv").exists()),
                  key=lambda d: int(d.name.split("_")[1]))


def window_figure(study: Path, policy: str, metric: str, lo: int | None = None,
                  hi: int | None = None, last: int | None = None,
                  last_t1: tuple[int, int] | None = None) -> list[float | None]:
    """One value per seed of ``policy``: ``metric`` over episodes (lo, hi], or the last
    ``last`` episodes, or (``last_t1`` = (n, upto)) the last n task-1 episodes up to
    episode ``upto``. A seed that did not reach the window gives None."""
    f = METRICS[metric][1]
    values: list[float | None] = []
    for d in _seed_dirs(study, policy):
        run = load_run(d, decisions=metric == "coordination")
        n = run.episodes
        if last_t1 is not None:
            count, upto = last_t1
            t1 = [int(r["episode"]) for r in run.trainer
                  if r["kind"] == "t1" and int(r["episode"]) <= upto]
            if n < upto or len(t1) < count:
                values.append(None)
                continue
            values.append(f(run, t1[-count] - 1, upto))
            continue
        a, b = (max(0, n - last), n) if last is not None else (lo or 0, hi or n)
        values.append(f(run, a, b) if n >= b and b > a else None)
    return values


def task2_preferences(study: Path) -> tuple[list[float | None], list[float | None]]:
    """Per learned seed: (share of far-goalie decisions whose greedy action is dribble, share of
    near-goalie decisions whose greedy action is shoot or pass), from its task-2 tables and
    decisions (each attacker's own table weighted by its own visits)."""
    far_slice = int(FAR_GOALIE // 3)
    dribble: list[float | None] = []
    shoot_pass: list[float | None] = []
    for d in _seed_dirs(study, "learned"):
        far = [0.0, 0.0]
        near = [0.0, 0.0]
        for u in (1, 2):
            p = d / f"attacker{u}_q_t2.npz"
            if not p.exists():
                continue
            with np.load(p) as data:
                q = np.array(data["task2"])
            visits = _unit_visits(d, u)
            for s, c in visits.items():
                if not np.abs(q[s]).sum():
                    continue
                greedy = int(q[s].argmax())  # pass, shoot, dribble
                goalie = (s // 4) % 8
                if goalie >= far_slice:
                    far[0] += c * (greedy == 2)
                    far[1] += c
                else:
                    near[0] += c * (greedy in (0, 1))
                    near[1] += c
        dribble.append(100.0 * far[0] / far[1] if far[1] else None)
        shoot_pass.append(100.0 * near[0] / near[1] if near[1] else None)
    return dribble, shoot_pass


def _unit_visits(d: Path, unum: int) -> dict[int, int]:
    import csv

    counts: dict[int, int] = {}
    p = d / f"attacker{unum}_decisions.csv"
    if p.exists():
        with open(p, newline="") as f:
            for r in csv.DictReader(f):
                if r["kind"] == "t2":
                    s = int(r["state"])
                    counts[s] = counts.get(s, 0) + 1
    return counts


def _ci(values: list[float | None], digits: int = 1, unit: str = "") -> str:
    m, h, n = mean_ci(values)
    if m is None:
        return "-"
    return f"{format_ci(m, h, digits)}{unit} (n = {n})"


def _episodes(study: Path) -> int:
    try:
        return int(json.loads((study / "study.json").read_text())["episodes_requested"])
    except (OSError, ValueError, KeyError):
        return 0


def _cmd(design: str, study: Path) -> str:
    try:
        s = json.loads((study / "study.json").read_text())
    except (OSError, ValueError):
        return "-"
    if s.get("command"):
        return f"`{s['command']}`"
    seeds = s["seeds"]
    extra = ""
    snaps = sorted(int(d.name.split("_")[-1]) for d in study.glob("learned/seed_*/q_at_*"))
    if snaps:
        extra += f" --snapshot-every {snaps[0]}"
    evals = [r["episodes_requested"] for r in s.get("runs", []) if r["policy"] == "greedy"]
    if evals:
        extra += f" --eval-episodes {evals[0]}"
    return (f"`rolesoccer train passing --design {design} --seeds {len(seeds)} --seed {seeds[0]} "
            f"--episodes {s['episodes_requested']} --baseline-episodes "
            f"{s['baseline_episodes_requested']}{extra}`")


def passing_claims(role: Path | None, task: Path | None) -> list[tuple[str, str, str, str]]:
    """Rows (claim, thesis, ours, command) of the passing experiments that have a study."""
    rows: list[tuple[str, str, str, str]] = []
    if role is not None and (role / "study.json").exists():
        n = _episodes(role)
        w = min(1000, n)
        cmd = _cmd("role", role)
        goal = {p: _ci(window_figure(role, p, "goal_pct", last=w if p == "learned" else None),
                       unit=" %") for p in ("learned", "random", "oracle")}
        rows.append(("roles: the with-ball role learns the right action",
                     "\"agents effectively learned to take correct action when ball is captured\"",
                     f"goal %: learned {goal['learned']} over its last {w} of {n} episodes; "
                     f"random {goal['random']}, oracle {goal['oracle']} (whole baseline runs)",
                     cmd))
        coord = {p: _ci(window_figure(role, p, "coordination",
                                      last=w if p == "learned" else None), digits=3)
                 for p in ("learned", "random", "oracle")}
        rows.append(("roles: no passing coordination", "no passing coordination observed",
                     f"coordination: learned {coord['learned']} over its last {w} episodes; "
                     f"random {coord['random']}, oracle {coord['oracle']}", cmd))
    if task is not None and (task / "study.json").exists():
        n = _episodes(task)
        cmd = _cmd("task", task)
        if n >= 1000:
            t1 = _ci(window_figure(task, "learned", "t1_success_pct", lo=500, hi=1000),
                     unit=" %")
            co = _ci(window_figure(task, "learned", "coordination", lo=500, hi=1000), digits=3)
            rows.append(("tasks: after 1,000 episodes the nearer captures, the other opens",
                         "\"after running 1000 episodes, the agents mostly succeeded in taking "
                         "positions necessary for a passing coordination\"",
                         f"episodes 501-1,000: task-1 success {t1}, coordination {co}; "
                         f"oracle (whole run) "
                         f"{_ci(window_figure(task, 'oracle', 't1_success_pct'), unit=' %')}, "
                         f"random {_ci(window_figure(task, 'random', 't1_success_pct'), unit=' %')}",
                         cmd))
        if n >= 3000:
            learned = window_figure(task, "learned", "t1_success_pct", last_t1=(500, 3000))
            oracle = window_figure(task, "oracle", "t1_success_pct")
            om = mean_ci(oracle)[0]
            ratio = [100.0 * v / om for v in learned if v is not None] if om else []
            text = (f"last 500 task-1 episodes of 3,000 (learning, Boltzmann T = 1): learned "
                    f"{_ci(learned, unit=' %')}; oracle {_ci(oracle, unit=' %')}; learned / "
                    f"oracle mean {_ci(ratio, unit=' %')}")
            greedy = window_figure(task, "greedy_at_3000", "t1_success_pct")
            if any(v is not None for v in greedy):
                gratio = [100.0 * v / om for v in greedy if v is not None] if om else []
                text += (f"; the tables after 3,000 episodes played greedily: "
                         f"{_ci(greedy, unit=' %')}, {_ci(gratio, unit=' %')} of the oracle")
            rows.append(("tasks: task 1 learned to >= 90 % of the oracle (issue's target)",
                         "(no figure in the thesis)", text, cmd))
        dribble, shoot_pass = task2_preferences(task)
        rows.append(("task 2: dribble when the goalie is far; shoot or pass when it is to a side",
                     "after 5,000 episodes, \"when goal-keeper is far from the ball, a dribble "
                     "action was the most preferred, and if goal-keeper is at left or right "
                     "slice of visible angle, a shoot or pass action was more likely\"",
                     f"after {n} episodes, greedy action of the learned task-2 tables, "
                     f"weighted by visits: dribble in {_ci(dribble, unit=' %')} of decisions "
                     f"with the goalie >= {FAR_GOALIE:.0f} m from the ball; shoot or pass in "
                     f"{_ci(shoot_pass, unit=' %')} with it nearer (our task-2 state has no "
                     f"centre slice: its quadrants split at the ball-goal line)", cmd))
    return rows


def carrytrack_claims(summary: dict | None) -> list[tuple[str, str, str, str]]:
    """Rows of the carry-track claims from a ``train carrytrack --seeds K --json`` summary."""
    if not summary:
        return []
    per_seed = summary.get("per_seed") or [summary]
    n = int(per_seed[0].get("episodes", 0))
    first = summary.get("first_seed")
    command = (f"`rolesoccer train carrytrack --episodes {n} --seeds {len(per_seed)}"
               + (f" --seed {first}" if first is not None else "") + " --json`")
    wins = [s.get("wins") for s in per_seed]
    first = [s.get("captures_per_100_first_500", []) for s in per_seed]
    c1 = [f[0] if len(f) > 0 else None for f in first]
    c2 = [f[1] if len(f) > 1 else None for f in first]
    last = [s.get("captures_per_100_last_1000") for s in per_seed]
    return [
        ("carry-track: wins", "8,998 of 10,000 episodes",
         f"{_ci(wins, digits=0)} of {n}", command),
        ("carry-track: enemy avoidance within ~100 episodes",
         "enemy avoidance learned within about 100 episodes",
         f"captures of the carrier per 100 episodes: episodes 1-100 {_ci(c1)}, 101-200 "
         f"{_ci(c2)}, last 1,000 {_ci(last)}", command),
    ]


def thesis_table(carrytrack: dict | None, role: Path | None, task: Path | None) -> list[str]:
    """The markdown table (claim | thesis | ours, mean ± 95 % interval over seeds | command)."""
    rows = passing_claims(role, task) + carrytrack_claims(carrytrack)
    lines = ["| claim | thesis | ours (mean ± 95 % interval over seeds) | measured by |",
             "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return lines
