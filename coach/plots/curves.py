"""Learning curves of a passing study: the mean over seeds with a 95 % band, baselines beside.

Why bands and baseline bands on one plot: a reader must see floor (``random``), ceiling
(``oracle``) and learning at once, and how much of a rise is seed noise. Each learned seed's
run is cut into blocks of episodes (about 25 per run); a block's figure is computed from that
seed's CSVs exactly as the run's summary computes it over the whole run; the line is the mean
over seeds and the band its 95 % interval (``coach.stats.mean_ci``). A baseline never learns,
so it is one figure per seed over its whole run, drawn as a horizontal band (mean and 95 %
interval over seeds) across the plot.

Panels: role design: goal %, catch %, passes per episode, coordination; task design: task-1
success % (agent-episodes earning the +10), coordination (task 1), task-2 goal %, task-2
catch %.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from coach.stats import mean_ci

__all__ = ["RunData", "load_run", "METRICS", "block_values", "write_study_curves"]


def _rows(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@dataclass
class RunData:
    """One run's CSVs, read once."""

    trainer: list[dict[str, str]]
    attackers: dict[int, list[dict[str, str]]]
    decisions: dict[int, list[dict[str, str]]]

    @property
    def episodes(self) -> int:
        return len(self.trainer)


def load_run(d: Path, decisions: bool = True) -> RunData:
    return RunData(_rows(d / "trainer_episodes.csv"),
                   {u: _rows(d / f"attacker{u}_episodes.csv") for u in (1, 2)},
                   {u: _rows(d / f"attacker{u}_decisions.csv") for u in (1, 2)}
                   if decisions else {1: [], 2: []})


def _in(rows: list[dict[str, str]], lo: int, hi: int) -> list[dict[str, str]]:
    return [r for r in rows if lo < int(r["episode"]) <= hi]


def _outcome_pct(outcome: str, kind: str | None) -> Callable[[RunData, int, int], float | None]:
    def f(run: RunData, lo: int, hi: int) -> float | None:
        rows = [r for r in _in(run.trainer, lo, hi) if kind is None or r["kind"] == kind]
        return 100.0 * sum(r["outcome"] == outcome for r in rows) / len(rows) if rows else None
    return f


def _t1_success(run: RunData, lo: int, hi: int) -> float | None:
    rows = [r for u in (1, 2) for r in _in(run.attackers[u], lo, hi) if r["kind"] == "t1"]
    return 100.0 * sum(float(r["return"]) >= 10.0 for r in rows) / len(rows) if rows else None


def _passes(run: RunData, lo: int, hi: int) -> float | None:
    n = len(_in(run.trainer, lo, hi))
    if not n:
        return None
    return sum(int(r["passes"]) for u in (1, 2) for r in _in(run.attackers[u], lo, hi)) / n


def _coordination(run: RunData, lo: int, hi: int) -> float | None:
    from coach.experiments.passing import coordination

    value, _n = coordination({u: _in(rows, lo, hi) for u, rows in run.decisions.items()})
    return value


#: name -> (label, function of (run, first episode exclusive, last episode inclusive))
METRICS: dict[str, tuple[str, Callable[[RunData, int, int], float | None]]] = {
    "goal_pct": ("goal %", _outcome_pct("goal", None)),
    "catch_pct": ("catch %", _outcome_pct("catch", None)),
    "passes_per_episode": ("passes per episode", _passes),
    "coordination": ("coordination", _coordination),
    "t1_success_pct": ("task-1 success %", _t1_success),
    "t2_goal_pct": ("task-2 goal %", _outcome_pct("goal", "t2")),
    "t2_catch_pct": ("task-2 catch %", _outcome_pct("catch", "t2")),
}
PANELS = {"role": ("goal_pct", "catch_pct", "passes_per_episode", "coordination"),
          "task": ("t1_success_pct", "coordination", "t2_goal_pct", "t2_catch_pct")}


def block_values(run: RunData, metric: str, block: int) -> list[float | None]:
    """The metric over episodes (0, block], (block, 2 block], ... of one run."""
    f = METRICS[metric][1]
    return [f(run, lo, lo + block) for lo in range(0, run.episodes - block + 1, block)]


def _seed_dirs(policy_dir: Path) -> list[Path]:
    return sorted((d for d in policy_dir.glob("seed_*") if (d / "trainer_episodes.csv").exists()),
                  key=lambda d: int(d.name.split("_")[1]))


def write_study_curves(study_dir: Path) -> list[Path]:
    """``curves.png`` of a study directory (see ``coach.experiments.seeds``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    study = json.loads((study_dir / "study.json").read_text())
    design, policy = study["design"], study["policy"]
    runs = [load_run(d) for d in _seed_dirs(study_dir / policy)]
    runs = [r for r in runs if r.episodes]
    if not runs:
        raise ValueError(f"no {policy} run with episodes in {study_dir}")
    longest = max(r.episodes for r in runs)
    block = max(10, longest // 25)
    if design == "task":
        block += block % 2  # whole task-1/task-2 pairs per block
    baselines = {p: [load_run(d) for d in _seed_dirs(study_dir / p)]
                 for p in ("random", "oracle") if p != policy}
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    colours = {"random": "tab:grey", "oracle": "tab:green"}
    for ax, metric in zip(axes.flat, PANELS[design], strict=True):
        label, f = METRICS[metric]
        per_seed = [block_values(r, metric, block) for r in runs]
        xs, mean, lo, hi = [], [], [], []
        for k in range(max(len(v) for v in per_seed)):
            m, h, n = mean_ci([v[k] for v in per_seed if k < len(v)])
            if m is None:
                continue
            xs.append((k + 1) * block)
            mean.append(m)
            lo.append(m - (h or 0.0))
            hi.append(m + (h or 0.0))
        ax.plot(xs, mean, color="tab:blue", label=f"{policy} (mean of {len(runs)} seeds)")
        ax.fill_between(xs, lo, hi, color="tab:blue", alpha=0.25, lw=0)
        for p, bruns in baselines.items():
            m, h, n = mean_ci([f(r, 0, r.episodes) for r in bruns if r.episodes])
            if m is None:
                continue
            ax.axhline(m, color=colours[p], ls="--", lw=1, label=f"{p} ({n} seeds)")
            if h:
                ax.axhspan(m - h, m + h, color=colours[p], alpha=0.15, lw=0)
        ax.set(xlabel=f"episode (blocks of {block})", ylabel=label, title=label)
        if metric.endswith("_pct"):
            ax.set_ylim(0, 100)
        elif metric == "coordination":
            ax.set_ylim(0, 1)
        else:
            ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle(f"2 vs 1 passing, {design} design: mean over seeds {study['seeds'][0]}-"
                 f"{study['seeds'][-1]}, 95 % bands; baselines as bands")
    fig.tight_layout()
    path = study_dir / "curves.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [path]
