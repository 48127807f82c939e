"""Policy maps: what the saved Q-tables would do, state by state (``rolesoccer plot policy``).

Why maps: the thesis describes its learned policies by looking at them (its Figure IV.13 table
of task 1, the task-2 preferences, the carrier's choices in Figure IV.6). A map puts the
greedy action of every state on a grid, so the same reading can be made of our tables, and a
reader sees where the learner has an opinion at all: a state never visited keeps a zero row
and is drawn blank.

Tables are pooled: the two attackers of a run (and every seed of a study) each give a greedy
action per state; the map shows the action most of them pick, its cell's strength the share of
tables that agree, and the text the state's share of all decisions taken (from the decisions
CSVs; carry-track records none, so its cells show the agreement only).

* task 1 (``task1_map.png``): own distance slice x teammate distance slice, {captureBall,
  runToOpen};
* task 2 (``task2_map.png``): goal distance x goalie distance, one panel per goalie quadrant
  around the ball-goal line, {pass, shoot, dribble};
* role design (``role_map.png``): the with-ball role's action per goalie state (unseen, or a
  third of the view cone x 5 distance slices);
* carry-track (``carrytrack_map.png``): the carrier's choice (a move or ``leave``) for every
  enemy position around it, the thesis's Figure IV.6.
"""

from __future__ import annotations

import csv
import json
from collections import Counter
from pathlib import Path

import numpy as np

__all__ = ["pooled_greedy", "visit_counts", "passing_tables",
           "write_policy_maps", "detect"]

TASK1_ACTIONS = ("captureBall", "runToOpen")
BALL_ACTIONS = ("pass", "shoot", "dribble")
COLOURS = {"captureBall": "tab:orange", "runToOpen": "tab:blue", "pass": "tab:purple",
           "shoot": "tab:red", "dribble": "tab:green", "N": "tab:blue", "S": "tab:cyan",
           "E": "tab:olive", "W": "tab:brown", "leave": "tab:red"}
SHORT = {"captureBall": "cap", "runToOpen": "open", "pass": "pass", "shoot": "shoot",
         "dribble": "drib", "N": "N", "S": "S", "E": "E", "W": "W", "leave": "leave"}


def pooled_greedy(tables: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(majority greedy action per state, share of the tables agreeing); -1 where no table has
    learned anything (all its row's values zero)."""
    stack = np.stack(tables)  # tables x states x actions
    greedy = stack.argmax(axis=2)
    learned = np.abs(stack).sum(axis=2) > 0
    n_states, n_actions = stack.shape[1], stack.shape[2]
    action = np.full(n_states, -1)
    share = np.zeros(n_states)
    for s in range(n_states):
        votes = greedy[learned[:, s], s]
        if len(votes):
            counts = np.bincount(votes, minlength=n_actions)
            action[s] = int(counts.argmax())
            share[s] = counts.max() / len(votes)
    return action, share


def detect(d: Path) -> str:
    """``study``, ``role``, ``task`` or ``carrytrack`` from the files in ``d``."""
    if (d / "study.json").exists():
        return "study"
    if (d / "q_tables.npz").exists() and (d / "config.json").exists():
        return "carrytrack"
    if (d / "attacker1_q.npz").exists():
        return "role"
    if (d / "attacker1_q_t1.npz").exists():
        return "task"
    raise ValueError(f"{d}: no Q-tables (attacker1_q.npz, attacker1_q_t1.npz or q_tables.npz)")


def run_dirs(d: Path) -> tuple[str, list[Path]]:
    """The design and the run directories whose tables a map pools (a study: its seeds)."""
    kind = detect(d)
    if kind != "study":
        return kind, [d]
    study = json.loads((d / "study.json").read_text())
    dirs = sorted(p for p in (d / "learned").glob("seed_*") if p.is_dir())
    if not dirs:
        raise ValueError(f"{d}: a study without learned runs (policy {study.get('policy')})")
    return study["design"], dirs


def passing_tables(dirs: list[Path], design: str) -> dict[str, list[np.ndarray]]:
    """Every attacker's tables by name (``with_ball``, ``task1``, ``task2``...)."""
    out: dict[str, list[np.ndarray]] = {}
    files = ["attacker{u}_q.npz"] if design == "role" else ["attacker{u}_q_t1.npz",
                                                           "attacker{u}_q_t2.npz"]
    for d in dirs:
        for u in (1, 2):
            for f in files:
                p = d / f.format(u=u)
                if not p.exists():
                    continue
                with np.load(p) as data:
                    for k in data.files:
                        if not k.startswith("meta_"):
                            out.setdefault(k, []).append(np.array(data[k]))
    if not out:
        raise ValueError(f"no {design}-design Q-tables in {', '.join(map(str, dirs))}")
    return out


def visit_counts(dirs: list[Path], kind: str, role: int | None = None) -> Counter[int]:
    """How often each state was decided in, over the runs' decisions CSVs."""
    c: Counter[int] = Counter()
    for d in dirs:
        for u in (1, 2):
            p = d / f"attacker{u}_decisions.csv"
            if not p.exists():
                continue
            with open(p, newline="") as f:
                for r in csv.DictReader(f):
                    if r["kind"] == kind and (role is None or int(r["role"]) == role):
                        c[int(r["state"])] += 1
    return c


def _cell(ax, x: float, y: float, name: str | None, share: float, text: str) -> None:
    import matplotlib.patches as mpatches

    if name is None:
        ax.add_patch(mpatches.Rectangle((x - 0.5, y - 0.5), 1, 1, fc="white", ec="0.85"))
        return
    ax.add_patch(mpatches.Rectangle((x - 0.5, y - 0.5), 1, 1, fc=COLOURS[name],
                                    alpha=0.25 + 0.6 * share, ec="white"))
    ax.text(x, y, f"{SHORT[name]}\n{text}", ha="center", va="center", fontsize=6.5)


def _legend(fig, names: tuple[str, ...]) -> None:
    import matplotlib.patches as mpatches

    fig.legend(handles=[mpatches.Patch(color=COLOURS[n], label=n) for n in names]
               + [mpatches.Patch(fc="white", ec="0.6", label="never learned")],
               loc="lower center", ncol=len(names) + 1, fontsize=8)


def _share_text(visits: Counter[int], s: int, total: int) -> str:
    return f"{100.0 * visits.get(s, 0) / total:.1f}%" if total else ""


def _task1_map(dirs: list[Path], tables: dict, plt, out: Path) -> Path:
    action, share = pooled_greedy(tables["task1"])
    visits = visit_counts(dirs, "t1")
    total = sum(visits.values())
    labels = ["unseen", "0-5", "5-10", "10-15", "15-20", "20-25", "25-30", "30+"]
    fig, ax = plt.subplots(figsize=(8, 7.4))
    for own in range(8):
        for mate in range(8):
            s = own * 8 + mate
            name = TASK1_ACTIONS[action[s]] if action[s] >= 0 else None
            _cell(ax, mate, own, name, share[s], _share_text(visits, s, total))
    ax.set(xlim=(-0.5, 7.5), ylim=(7.5, -0.5), xticks=range(8), yticks=range(8),
           xlabel="teammate's distance to the ball (m)", ylabel="own distance to the ball (m)",
           title=f"task 1: greedy action ({len(tables['task1'])} tables; text: share of "
                 f"{total} decisions)")
    ax.set_xticklabels(labels)
    ax.set_yticklabels(labels)
    _legend(fig, TASK1_ACTIONS)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    path = out / "task1_map.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _task2_map(dirs: list[Path], tables: dict, plt, out: Path) -> Path:
    action, share = pooled_greedy(tables["task2"])
    visits = visit_counts(dirs, "t2")
    total = sum(visits.values())
    # rel = goalie's bearing from the ball minus the goal's; the server's y points to the
    # attacker's right as it faces the goal, so a negative rel is on its left
    quadrants = ["behind the ball, left", "ahead of the ball, left", "ahead of the ball, right",
                 "behind the ball, right"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 11))
    dist = [f"{3 * k}-{3 * k + 3}" for k in range(7)] + ["21+"]
    for q, ax in enumerate(axes.flat):
        for g in range(8):
            for o in range(8):
                s = (g * 8 + o) * 4 + q
                name = BALL_ACTIONS[action[s]] if action[s] >= 0 else None
                _cell(ax, o, g, name, share[s], _share_text(visits, s, total))
        ax.set(xlim=(-0.5, 7.5), ylim=(7.5, -0.5), xticks=range(8), yticks=range(8),
               xlabel="goalie's distance to the ball (m; 21+ includes unseen)",
               ylabel="ball's distance to the goal (m)",
               title=f"goalie quadrant {q}: {quadrants[q]}")
        ax.set_xticklabels(dist, fontsize=7)
        ax.set_yticklabels(dist, fontsize=7)
    fig.suptitle(f"task 2: greedy action ({len(tables['task2'])} tables; text: share of "
                 f"{total} decisions)")
    _legend(fig, BALL_ACTIONS)
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    path = out / "task2_map.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _role_map(dirs: list[Path], tables: dict, plt, out: Path) -> Path:
    action, share = pooled_greedy(tables["with_ball"])
    visits = visit_counts(dirs, "role", role=1)
    total = sum(visits.values())
    fig, ax = plt.subplots(figsize=(9, 4.6))
    name = BALL_ACTIONS[action[0]] if action[0] >= 0 else None
    _cell(ax, -1.5, 1, name, share[0], _share_text(visits, 0, total))
    for d in range(3):
        for r in range(5):
            s = 1 + 5 * d + r
            name = BALL_ACTIONS[action[s]] if action[s] >= 0 else None
            _cell(ax, r, d, name, share[s], _share_text(visits, s, total))
    ax.set(xlim=(-2.0, 4.5), ylim=(2.5, -0.5), xticks=[-1.5, 0, 1, 2, 3, 4], yticks=range(3),
           xlabel="goalie's distance (m)", ylabel="goalie in the view cone",
           title=f"role design, with ball: greedy action by the goalie's state\n"
                 f"({len(tables['with_ball'])} tables; text: share of {total} decisions)")
    ax.set_xticklabels(["unseen", "0-5", "5-10", "10-15", "15-20", "20+"])
    ax.set_yticklabels(["left third", "centre", "right third"])
    _legend(fig, BALL_ACTIONS)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    path = out / "role_map.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def carrytrack_choices(d: Path, reach: int = 5) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(action index grid, agreement grid, action names) for enemy offsets -reach..reach
    around the carrier (rows: north to south, columns: west to east); -1 on the carrier."""
    from agents.carrytrack import rules

    config = json.loads((d / "config.json").read_text())
    far_from = int(config["options"]["far_from"])
    with np.load(d / "q_tables.npz") as data:
        tables = [np.array(data[k]) for k in sorted(data.files) if k.endswith("_with_object")]
    if not tables:
        raise ValueError(f"{d / 'q_tables.npz'}: no with_object table (a --policy flat run?)")
    action, share = pooled_greedy(tables)
    n = 2 * reach + 1
    grid = np.full((n, n), -1)
    agree = np.zeros((n, n))
    for row, dy in enumerate(range(-reach, reach + 1)):
        for col, dx in enumerate(range(-reach, reach + 1)):
            if dx == 0 and dy == 0:
                continue
            s = int(rules.sense(dx, dy, far_from))
            grid[row, col], agree[row, col] = action[s], share[s]
    return grid, agree, list(rules.ACTION_NAMES)


def _carrytrack_map(d: Path, plt, out: Path, reach: int = 5) -> Path:
    grid, agree, names = carrytrack_choices(d, reach)
    n = 2 * reach + 1
    fig, ax = plt.subplots(figsize=(7, 7.4))
    for row in range(n):
        for col in range(n):
            if row == reach and col == reach:
                ax.text(col, row, "C", ha="center", va="center", fontsize=12, weight="bold")
                continue
            a = grid[row, col]
            _cell(ax, col, row, names[a] if a >= 0 else None, agree[row, col],
                  f"{100 * agree[row, col]:.0f}%")
    ticks = list(range(n))
    ax.set(xlim=(-0.5, n - 0.5), ylim=(n - 0.5, -0.5), xticks=ticks, yticks=ticks,
           xlabel="enemy's column offset (east +)", ylabel="enemy's row offset (north up)",
           title="carry-track: the carrier's greedy choice by enemy position (Figure IV.6)\n"
                 "text: share of the agents' tables agreeing")
    ax.set_xticklabels([str(k - reach) for k in ticks])
    ax.set_yticklabels([str(k - reach) for k in ticks])
    _legend(fig, tuple(names))
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    path = out / "carrytrack_map.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_policy_maps(load: Path, out: Path | None = None) -> list[Path]:
    """Every map the tables under ``load`` allow, written to ``out`` (default ``load``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = out or load
    out.mkdir(parents=True, exist_ok=True)
    design, dirs = run_dirs(load)
    if design == "carrytrack":
        return [_carrytrack_map(load, plt, out)]
    tables = passing_tables(dirs, design)
    if design == "role":
        return [_role_map(dirs, tables, plt, out)]
    return [_task1_map(dirs, tables, plt, out), _task2_map(dirs, tables, plt, out)]
