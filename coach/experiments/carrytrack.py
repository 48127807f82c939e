"""Experiment: the thesis's carry-track grid world (chapter IV.2), trained and evaluated.

    rolesoccer train carrytrack --episodes 10000 --seed 0 --out runs/carrytrack
    rolesoccer eval carrytrack --load runs/carrytrack --render 1

Training reads top to bottom like a CleanRL script: parse and check the arguments, seed one
numpy Generator, run the compiled learning loop in chunks (a progress bar between chunks, and a
Ctrl-C, SIGTERM or SIGHUP lands between chunks too: the episodes done so far are saved and the
exit status is 128 + the signal, see ``coach.runctl``), then write the Q-tables
(``q_tables.npz``), the per-episode CSV, the configuration, the summary and two PNG plots.
``--seeds N`` repeats the run for seeds S..S+N-1 and reports the mean (the option table of
``docs/carrytrack.md`` is made that way).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from agents.carrytrack import rules
from agents.carrytrack.learner import (
    GREEDY,
    POLICIES,
    REC_OUTCOME,
    RECORD_COLUMNS,
    TRACES,
    FastTrainer,
    LearnerSettings,
    new_agents,
    play_episode,
)
from agents.carrytrack.world import CarryTrack, Options
from agents.learning import QLambda
from coach import runctl
from coach.cli import UsageError
from coach.progress import Progress

HELP = "the carry-track grid world: two role-based Q(lambda) agents carry an object past an enemy"
CONFIG_FILE, TABLES_FILE, EPISODES_FILE, SUMMARY_FILE = (
    "config.json",
    "q_tables.npz",
    "episodes.csv",
    "summary.json",
)
WINDOW = 100  # episodes per point of the plots
MAX_EPISODES = 5_000_000  # the records of a run are held in memory (48 bytes an episode)


# --------------------------------------------------------------------------------------------
# Arguments.


def _add_common(p: argparse.ArgumentParser, episodes: int) -> None:
    p.add_argument("--episodes", type=int, default=episodes, help=f"default {episodes}")
    p.add_argument("--seed", type=int, default=0, help="seed of the numpy Generator (default 0)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON, last line")
    p.add_argument(
        "--render", type=int, default=0, metavar="K", help="print K greedy episodes as ASCII grids"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_train_arguments(p: argparse.ArgumentParser) -> None:
    d, s = Options(), LearnerSettings()
    _add_common(p, 10_000)
    p.add_argument("--out", type=Path, default=None, help="directory for tables, CSV, plots")
    p.add_argument(
        "--seeds",
        type=int,
        default=1,
        metavar="N",
        help="repeat for seeds S..S+N-1 and report the mean (default 1)",
    )
    p.add_argument(
        "--policy",
        choices=POLICIES,
        default=s.policy,
        help=f"roles (thesis), flat (no roles), random (default {s.policy})",
    )
    p.add_argument("--traces", choices=TRACES, default=s.traces, help=f"default {s.traces}")
    p.add_argument("--jump", choices=rules.JUMP_NAMES, default=d.jump, help=f"default {d.jump}")
    p.add_argument(
        "--far-from",
        type=int,
        default=d.far_from,
        help=f"Manhattan distance sensed as far (default {d.far_from})",
    )
    p.add_argument(
        "--start",
        choices=rules.START_NAMES,
        default=d.start,
        help=f"start positions (default {d.start})",
    )
    p.add_argument(
        "--step-cap",
        type=int,
        default=d.step_cap,
        help=f"steps before an episode ends undecided (default {d.step_cap})",
    )
    p.add_argument("--alpha", type=float, default=s.alpha, help=f"default {s.alpha}")
    p.add_argument("--gamma", type=float, default=s.gamma, help=f"default {s.gamma}")
    p.add_argument("--lam", type=float, default=s.lam, help=f"lambda (default {s.lam})")
    p.add_argument(
        "--temperature",
        type=float,
        default=s.temperature,
        help=f"Boltzmann T (default {s.temperature})",
    )


def add_eval_arguments(p: argparse.ArgumentParser) -> None:
    _add_common(p, 1_000)
    p.add_argument("--load", type=Path, required=True, help="a directory written by train")


def _check_common(args: argparse.Namespace) -> None:
    if args.episodes <= 0:
        raise UsageError(f"--episodes must be positive, not {args.episodes}")
    if args.episodes > MAX_EPISODES:
        raise UsageError(f"--episodes must be at most {MAX_EPISODES}, not {args.episodes}")
    if args.render < 0:
        raise UsageError(f"--render must be >= 0, not {args.render}")


def _make_out(out: Path) -> None:
    """Create ``out`` and prove it writable now, not after a long run."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UsageError(f"cannot write to --out {out}: {exc.strerror or exc}") from exc


# --------------------------------------------------------------------------------------------
# Results.


def summarize(records: np.ndarray, seconds: float, requested: int) -> dict[str, object]:
    """The run's figures; ``records`` are the episodes actually played."""
    outcome = records[:, REC_OUTCOME]
    n = len(records)
    last = outcome[-1000:]
    captures = outcome == rules.CAPTURE
    per_window = [int(captures[i : i + WINDOW].sum()) for i in range(0, min(n, 5 * WINDOW), WINDOW)]
    return {
        "episodes": n,
        "episodes_requested": requested,
        "wins": int((outcome == rules.WIN).sum()),
        "wins_last_1000": int((last == rules.WIN).sum()),
        "captures": int(captures.sum()),
        "step_cap_failures": int((outcome == rules.CAP).sum()),
        "captures_per_100_first_500": per_window,
        "captures_per_100_last_1000": round(float((last == rules.CAPTURE).mean()) * 100, 2),
        "mean_steps": round(float(records[:, 1].mean()), 2) if n else 0.0,
        "seconds": round(seconds, 4),
    }


def write_tables(path: Path, agents: list[QLambda]) -> None:
    arrays = {
        f"agent{i}_{rules.ROLE_NAMES[r]}": agent.tables[r]
        for i, agent in enumerate(agents)
        for r in range(len(rules.ROLE_NAMES))
    }
    np.savez_compressed(path, **arrays)


def read_tables(path: Path, agents: list[QLambda]) -> None:
    try:
        with np.load(path) as data:
            for i, agent in enumerate(agents):
                for r, role in enumerate(rules.ROLE_NAMES):
                    table = data[f"agent{i}_{role}"]
                    if table.shape != agent.tables[r].shape:
                        raise UsageError(f"{path}: table agent{i}_{role} has shape {table.shape}")
                    agent.tables[r][:] = table
    except (OSError, KeyError, ValueError) as exc:
        raise UsageError(f"cannot read Q-tables {path}: {exc}") from exc


def write_csv(path: Path, records: np.ndarray) -> None:
    with path.open("w") as f:
        f.write("episode," + ",".join(RECORD_COLUMNS) + "\n")
        for e, row in enumerate(records.tolist()):
            cols = [rules.OUTCOME_NAMES[row[0]]] + [str(v) for v in row[1:]]
            f.write(f"{e + 1}," + ",".join(cols) + "\n")


def write_plots(out: Path, records: np.ndarray, title: str) -> None:
    """success_rate.png (wins per 100 episodes) and captures.png (enemy captures of the carrier
    per 100 episodes: over the whole run, and over the first 500 episodes in steps of 10, where
    the thesis's "avoidance within ~100 episodes" shows)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outcome = records[:, REC_OUTCOME]

    def per_100(kind: int, window: int, upto: int) -> tuple[np.ndarray, np.ndarray]:
        n = min(len(outcome), upto) // window * window
        hits = (outcome[:n].reshape(-1, window) == kind).sum(1) * (100 / window)
        return np.arange(1, len(hits) + 1) * window, hits

    if len(outcome) < 10:
        return
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(*per_100(rules.WIN, WINDOW, len(outcome)), lw=1)
    ax.set(xlabel="episode", ylabel="wins per 100 episodes", ylim=(0, 100), title=title)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "success_rate.png", dpi=100)
    plt.close(fig)
    fig, (early, whole) = plt.subplots(1, 2, figsize=(10, 3.5))
    early.plot(*per_100(rules.CAPTURE, 10, 500), lw=1, marker=".")
    early.set(
        xlabel="episode (windows of 10)",
        ylabel="captures per 100 episodes",
        title="first 500 episodes",
        ylim=(0, 100),
    )
    whole.plot(*per_100(rules.CAPTURE, WINDOW, len(outcome)), lw=1)
    whole.set(xlabel="episode (windows of 100)", title=title, ylim=(0, 100))
    for ax in (early, whole):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "captures.png", dpi=100)
    plt.close(fig)


def render_episodes(
    options: Options, settings: LearnerSettings, agents: list[QLambda], count: int, seed: int
) -> None:
    """Print ``count`` greedy episodes (the thesis's figures), from an rng of their own."""
    world = CarryTrack(options, np.random.default_rng([seed, 1]), flat=settings.flat)
    for k in range(count):
        frames: list[str] = []
        play_episode(world, agents, settings, mode=GREEDY, frames=frames)
        print(f"--- episode {k + 1} ({world.outcome} after {world.steps} steps)")
        print("\n\n".join(frames))


def print_summary(summary: dict[str, object], as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary))
        return
    for key, value in summary.items():
        if key != "per_seed":
            print(f"{key:28s} {value}")


# --------------------------------------------------------------------------------------------
# Commands.


def _run(
    trainer: FastTrainer, episodes: int, label: str, quiet: bool
) -> tuple[np.ndarray, float, int]:
    """Run ``episodes`` in chunks with a progress bar; return (records, seconds, interrupted),
    ``interrupted`` the exit status of a stop (0: ran to the end).

    A stop signal is acted on between chunks (a chunk is a few milliseconds of compiled code):
    the records of the episodes done so far are returned.
    """
    records = np.zeros((episodes, len(RECORD_COLUMNS)), dtype=np.int64)
    chunk = max(1, min(1000, episodes // 50))
    done = 0
    interrupted = 0
    start = time.perf_counter()
    with Progress(episodes, label, enabled=not quiet) as bar, runctl.StopSignals() as stop:
        try:
            while done < episodes:
                n = min(chunk, episodes - done)
                records[done : done + n] = trainer.run(n)
                done += n
                wins = (records[:done, REC_OUTCOME] == rules.WIN).mean()
                bar.update(done, f"wins {wins:.1%}")
                stop.check()
        except KeyboardInterrupt as exc:
            interrupted = runctl.exit_status(exc)
    return records[:done], time.perf_counter() - start, interrupted


def _warm_up(options: Options, settings: LearnerSettings, greedy_eval: bool = False) -> float:
    """Compile (or load from numba's cache) the loop on a throwaway run, so ``seconds`` is the
    learning alone."""
    start = time.perf_counter()
    FastTrainer(options, settings, np.random.default_rng(0), greedy_eval).run(1)
    return time.perf_counter() - start


def _save(
    out: Path,
    trainer: FastTrainer,
    records: np.ndarray,
    summary: dict[str, object],
    config: dict[str, object],
) -> None:
    write_tables(out / TABLES_FILE, trainer.agents)
    write_csv(out / EPISODES_FILE, records)
    (out / CONFIG_FILE).write_text(json.dumps(config, indent=2) + "\n")
    (out / SUMMARY_FILE).write_text(json.dumps(summary, indent=2) + "\n")
    write_plots(out, records, f"carry-track, {config['settings']['policy']}, seed {config['seed']}")


@runctl.stoppable
def train(args: argparse.Namespace) -> int:
    _check_common(args)
    if args.seeds < 1:
        raise UsageError(f"--seeds must be at least 1, not {args.seeds}")
    try:
        options = Options(args.jump, args.far_from, args.start, args.step_cap)
        settings = LearnerSettings(
            args.policy, args.traces, args.alpha, args.gamma, args.lam, args.temperature
        )
    except ValueError as exc:
        raise UsageError(str(exc)) from exc
    if args.out is not None:
        _make_out(args.out)
        _lock = runctl.lock_out(args.out)  # held until train returns: one run a folder
    compile_seconds = _warm_up(options, settings)
    summaries = []
    for seed in range(args.seed, args.seed + args.seeds):
        out = args.out if args.seeds == 1 or args.out is None else args.out / f"seed_{seed}"
        if out is not None:
            _make_out(out)
        config = {
            "seed": seed,
            "episodes": args.episodes,
            "options": options.as_dict(),
            "settings": settings.as_dict(),
        }
        trainer = FastTrainer(options, settings, np.random.default_rng(seed))
        records, seconds, interrupted = _run(trainer, args.episodes, f"seed {seed}", args.quiet)
        if interrupted:
            summary = summarize(records, seconds, args.episodes) | {"interrupted": True}
            if out is not None:
                _save(out, trainer, records, summary, config)
                sys.stderr.write(f"interrupted: {len(records)} episodes saved in {out}\n")
            print_summary(summary, args.json)
            return interrupted
        summary = summarize(records, seconds, args.episodes)
        if out is not None:
            _save(out, trainer, records, summary, config)
        summaries.append(summary)
    if args.render:
        render_episodes(options, settings, trainer.agents, args.render, args.seed)
    summary = summaries[0] if args.seeds == 1 else mean_summary(summaries)
    summary["compile_seconds"] = round(compile_seconds, 3)
    print_summary(summary, args.json)
    return 0


def mean_summary(summaries: list[dict[str, object]]) -> dict[str, object]:
    """Means (and the standard deviation of wins) over seeds, with each seed's summary kept."""
    keys = (
        "episodes",
        "wins",
        "wins_last_1000",
        "captures",
        "step_cap_failures",
        "captures_per_100_last_1000",
        "mean_steps",
        "seconds",
    )
    out: dict[str, object] = {k: round(float(np.mean([s[k] for s in summaries])), 2) for k in keys}
    out["wins_std"] = round(float(np.std([s["wins"] for s in summaries])), 2)
    first = np.mean([s["captures_per_100_first_500"] for s in summaries], axis=0)
    out["captures_per_100_first_500"] = [round(float(v), 1) for v in first]
    out["seeds"] = len(summaries)
    out["per_seed"] = summaries
    return out


@runctl.stoppable
def evaluate(args: argparse.Namespace) -> int:
    _check_common(args)
    try:
        config = json.loads((args.load / CONFIG_FILE).read_text())
        options = Options(**config["options"])
        settings = LearnerSettings(**config["settings"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise UsageError(f"cannot load a carrytrack run from {args.load}: {exc}") from exc
    agents = new_agents(settings, options.step_cap)
    read_tables(args.load / TABLES_FILE, agents)
    trainer = FastTrainer(
        options, settings, np.random.default_rng(args.seed), greedy_eval=True, agents=agents
    )
    _warm_up(options, settings, greedy_eval=True)
    records, seconds, interrupted = _run(trainer, args.episodes, "eval", args.quiet)
    if args.render and not interrupted:
        render_episodes(options, settings, agents, args.render, args.seed)
    summary = summarize(records, seconds, args.episodes) | {"policy": "greedy"}
    if interrupted:
        summary["interrupted"] = True
    print_summary(summary, args.json)
    return interrupted
