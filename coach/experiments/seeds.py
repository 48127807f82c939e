"""``rolesoccer train|eval passing --seeds K``: one experiment over K seeds, beside its baselines.

Why a study and not one run: a single seed cannot tell learning from luck. A study runs the
chosen policy for seeds S..S+K-1 and, unless ``--baseline-episodes 0``, the ``random`` and
``oracle`` baselines for the same seeds, so every figure has its floor and its ceiling. Each
run is a child ``rolesoccer train|eval passing`` process with its own five processes and its
own server on free ports (so runs never share a server), and up to ``--jobs`` runs go at once
(default: the cores this process may use; in synch mode the five processes of one run take
turns, so one run keeps about one core busy). Baselines are queued first: they are short, and
an interrupted study still has its floor and ceiling.

Output (``--out``, default ``runs/passing-<design>-seeds<S>-<E>``): ``<policy>/seed_<s>/`` per
run (the single-run files: CSVs, Q-tables, ``summary.json``, ``run.log`` with its output),
``study.json`` (every figure per policy as mean, 95 % interval (``coach.stats``), n and the
per-seed values; the runs with the episodes each actually played), ``curves.png`` (the
learning curves' mean over seeds with a 95 % band, the baselines as bands beside them). The
summary table goes to stdout; with ``--json`` the study summary is one JSON object on the last
line. Ctrl-C is passed on to every run, which saves what it has; the study then summarises the
complete episodes.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from coach.stats import format_ci, mean_ci

__all__ = ["FIGURES", "Job", "plan", "aggregate", "run_study", "figure_value", "study_table"]

#: (key in study.json, label, path into a run's summary.json, digits)
FIGURES: list[tuple[str, str, tuple[str, ...], int]] = [
    ("episodes", "episodes per seed", ("episodes",), 0),
    ("goal_pct", "goal %", ("goal_pct",), 1),
    ("catch_pct", "catch %", ("catch_pct",), 1),
    ("out_pct", "out %", ("out_pct",), 1),
    ("time_pct", "time cap %", ("time_pct",), 1),
    ("passes_per_episode", "passes per episode", ("passes_per_episode",), 3),
    ("coordination", "coordination (one to the ball, one open)", ("coordination",), 3),
    ("mean_length", "mean length (cycles)", ("mean_length",), 1),
    ("t1_success_pct", "task-1 success % (whole run)", ("t1", "success_pct"), 1),
    ("t1_success_last500_pct", "task-1 success % (last 500 task-1 episodes)",
     ("t1_success_last500_pct",), 1),
    ("t2_goal_pct", "task-2 goal %", ("t2", "goal_pct"), 1),
    ("t2_catch_pct", "task-2 catch %", ("t2", "catch_pct"), 1),
    ("episodes_per_minute", "episodes per minute (one run)", ("episodes_per_minute",), 0),
]
BASELINES = ("random", "oracle")


@dataclass
class Job:
    policy: str
    seed: int
    episodes: int
    out: Path
    argv: list[str]
    proc: subprocess.Popen | None = None
    status: int | None = None
    started: float = 0.0
    seconds: float = 0.0
    retried: bool = False


def figure_value(summary: dict, path: tuple[str, ...]) -> float | None:
    v: object = summary
    for k in path:
        if not isinstance(v, dict) or k not in v:
            return None
        v = v[k]
    return float(v) if isinstance(v, int | float) else None


def _child_argv(args: argparse.Namespace, learn: bool, policy: str, seed: int, episodes: int,
                out: Path, load: Path | None) -> list[str]:
    """The ``rolesoccer train|eval passing`` command line of one run of the study."""
    argv = [sys.executable, "-m", "coach.cli", "train" if learn else "eval", "passing",
            "--design", args.design, "--episodes", str(episodes), "--seed", str(seed),
            "--out", str(out), "--policy", policy, "--max-cycles", str(args.max_cycles),
            "--version", str(args.version), "--timeout", str(args.timeout),
            "--no-progress", "--json"]
    if args.server_cmd:
        argv += ["--server-cmd", args.server_cmd]
    if args.server_args:
        argv += ["--server-args", args.server_args]
    if args.strong_goalie:
        argv.append("--strong-goalie")
    if args.real_time:
        argv.append("--real-time")
    if learn and policy == "learned":
        argv += ["--alpha", str(args.alpha), "--gamma", str(args.gamma), "--lam", str(args.lam),
                 "--temperature", str(args.temperature)]
        if args.snapshot_every:
            argv += ["--snapshot-every", str(args.snapshot_every)]
    if load is not None and policy == "learned":
        argv += ["--load", str(load)]
    return argv


def _seed_load(load: Path | None, seed: int) -> Path | None:
    """A study's tables for ``seed`` (``learned/seed_<s>`` or ``seed_<s>``), else ``load``."""
    if load is None:
        return None
    for cand in (load / "learned" / f"seed_{seed}", load / f"seed_{seed}"):
        if cand.is_dir():
            return cand.resolve()
    return load.resolve()


def plan(args: argparse.Namespace, learn: bool, out: Path) -> list[Job]:
    """Every run of the study: the baselines first (short), then the chosen policy."""
    seeds = range(args.seed, args.seed + args.seeds)
    base = args.baseline_episodes
    if base is None:
        base = min(args.episodes, 1000)
    jobs: list[Job] = []
    if base > 0:
        for policy in BASELINES:
            if policy == args.policy:
                continue
            for s in seeds:
                d = out / policy / f"seed_{s}"
                jobs.append(Job(policy, s, base, d, _child_argv(args, learn, policy, s, base, d,
                                                               None)))
    for s in seeds:
        d = out / args.policy / f"seed_{s}"
        load = _seed_load(args.load, s)
        jobs.append(Job(args.policy, s, args.episodes, d,
                        _child_argv(args, learn, args.policy, s, args.episodes, d, load)))
    return jobs


def greedy_jobs(args: argparse.Namespace, job: Job) -> list[Job]:
    """The greedy evaluations of a finished learned run: its final tables (policy ``greedy``)
    and each snapshot ``q_at_<n>`` (policy ``greedy_at_<n>``), ``--eval-episodes`` each, with
    the run's seed (the evaluation's own server is seeded alike)."""
    n = getattr(args, "eval_episodes", 0) or 0
    if n <= 0 or job.policy != "learned" or job.status != 0:
        return []
    out = job.out.parent.parent
    tables = [("greedy", job.out)] + [
        (f"greedy_at_{d.name.split('_')[-1]}", d)
        for d in sorted(job.out.glob("q_at_*"), key=lambda d: int(d.name.split("_")[-1]))]
    jobs = []
    for policy, load in tables:
        d = out / policy / f"seed_{job.seed}"
        argv = _child_argv(args, False, "learned", job.seed, n, d, load.resolve())
        jobs.append(Job(policy, job.seed, n, d, argv))
    return jobs


def _episodes_done(job: Job) -> int:
    try:
        with open(job.out / "trainer_episodes.csv", "rb") as f:
            return max(0, f.read().count(b"\n") - 1)
    except OSError:
        return 0


def _read_summary(job: Job) -> dict | None:
    try:
        return json.loads((job.out / "summary.json").read_text())
    except (OSError, ValueError):
        return None


def aggregate(jobs: list[Job]) -> dict[str, dict[str, dict[str, object]]]:
    """Per policy, per figure: mean, 95 % half-width, n, per-seed values (complete runs' files)."""
    by_policy: dict[str, list[dict]] = {}
    for job in jobs:
        s = _read_summary(job)
        if s is not None and s.get("episodes"):
            by_policy.setdefault(job.policy, []).append(s)
    return figures_of(by_policy)


def figures_of(by_policy: dict[str, list[dict]]) -> dict[str, dict[str, dict[str, object]]]:
    """Every figure of ``FIGURES`` over each policy's run summaries."""
    out: dict[str, dict[str, dict[str, object]]] = {}
    for policy, summaries in by_policy.items():
        figs: dict[str, dict[str, object]] = {}
        for key, _label, path, digits in FIGURES:
            values = [figure_value(s, path) for s in summaries]
            m, h, n = mean_ci(values)
            if n == 0:
                continue
            figs[key] = {"mean": round(m, max(digits, 2) + 1) if m is not None else None,
                         "ci95": round(h, max(digits, 2) + 1) if h is not None else None,
                         "n": n, "values": values}
        out[policy] = figs
    return out


def study_table(figures: dict[str, dict[str, dict[str, object]]]) -> list[str]:
    """Markdown rows: each figure, one column per policy (learned and its greedy evaluations
    first), mean ± 95 %."""
    greedy = sorted((p for p in figures if p.startswith("greedy")),
                    key=lambda p: (p != "greedy", int(p.split("_")[-1]) if p[-1].isdigit()
                                   else 0))
    policies = [p for p in ("learned", *greedy, *BASELINES) if p in figures]
    lines = ["| figure | " + " | ".join(policies) + " |", "|---" * (len(policies) + 1) + "|"]
    for key, label, _path, digits in FIGURES:
        cells = []
        for p in policies:
            f = figures[p].get(key)
            cells.append(format_ci(f["mean"], f["ci95"], digits) if f else "-")  # type: ignore[arg-type]
        if any(c != "-" for c in cells):
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines


def _default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _launch(job: Job) -> None:
    job.out.mkdir(parents=True, exist_ok=True)
    log = open(job.out / "run.log", "w")  # noqa: SIM115
    job.proc = subprocess.Popen(job.argv, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)
    log.close()
    job.started = time.monotonic()


def _interrupt(running: list[Job]) -> None:
    """Pass a Ctrl-C on to every run (each stops its processes and saves), then wait."""
    for job in running:
        if job.proc is not None and job.proc.poll() is None:
            job.proc.send_signal(signal.SIGINT)
    deadline = time.monotonic() + 60.0
    for job in running:
        assert job.proc is not None
        try:
            job.proc.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(job.proc.pid, signal.SIGKILL)
            job.proc.wait()
        job.status = job.proc.returncode
        job.seconds = time.monotonic() - job.started


def run_jobs(jobs: list[Job], parallel: int, label: str, progress: bool,
             then: Callable[[Job], list[Job]] | None = None, expected: int = 0) -> int:
    """Run the jobs, ``parallel`` at a time; 0, or the exit status of the stop signal (Ctrl-C,
    SIGTERM or SIGHUP, passed on to the runs as a Ctrl-C) that ended it. ``then(job)`` gives
    the jobs a finished one makes possible (appended to ``jobs`` and run)."""
    from coach.progress import Progress
    from coach.runctl import StopSignals, exit_status

    queue = list(jobs)
    running: list[Job] = []
    total = sum(j.episodes for j in jobs) + expected
    bar = Progress(total, label, enabled=progress)
    stop = StopSignals()
    try:
        stop.__enter__()  # records SIGTERM/SIGHUP too (inside demo, the demo's own context)
        while queue or running:
            stop.check()
            while queue and len(running) < parallel:
                job = queue.pop(0)
                _launch(job)
                running.append(job)
            time.sleep(0.5)
            for job in list(running):
                assert job.proc is not None
                if job.proc.poll() is not None:
                    job.status = job.proc.returncode
                    job.seconds = time.monotonic() - job.started
                    running.remove(job)
                    if job.status not in (0, 130) and not job.retried and not _episodes_done(job):
                        # died before its first episode (e.g. a port taken between the free-port
                        # probe and the server's bind): start it once more
                        job.retried = True
                        queue.insert(0, job)
                        continue
                    if job.status != 0:
                        print(f"\n{label}: {job.policy} seed {job.seed} exited with status "
                              f"{job.status} (see {job.out / 'run.log'})", file=sys.stderr)
                    elif then is not None:
                        more = then(job)
                        jobs.extend(more)
                        queue.extend(more)
            done = sum(_episodes_done(j) for j in jobs)
            finished = sum(1 for j in jobs if j.status is not None)
            bar.update(done, f"{finished}/{len(jobs)} runs done")
    except KeyboardInterrupt as exc:
        _interrupt(running)
        return exit_status(exc)
    finally:
        stop.__exit__(None, None, None)
        bar.close()
    return 0


def run_study(args: argparse.Namespace, learn: bool) -> int:
    out: Path = args.out or Path("runs") / (f"passing-{args.design}-seeds{args.seed}-"
                                            f"{args.seed + args.seeds - 1}")
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    jobs = plan(args, learn, out)
    parallel = args.jobs or _default_jobs()
    # the plan first, so that `rolesoccer plot study` can summarise a study still running
    (out / "study.json").write_text(json.dumps({
        "design": args.design, "policy": args.policy, "learn": learn, "partial": True,
        "seeds": list(range(args.seed, args.seed + args.seeds)),
        "episodes_requested": args.episodes,
        "runs": [{"policy": j.policy, "seed": j.seed, "episodes_requested": j.episodes,
                  "dir": str(j.out.relative_to(out))} for j in jobs]}, indent=2) + "\n")
    t0 = time.perf_counter()
    evals = getattr(args, "eval_episodes", 0) or 0
    snaps = (args.episodes // args.snapshot_every
             if getattr(args, "snapshot_every", 0) else 0)
    interrupted = run_jobs(jobs, parallel, f"{'train' if learn else 'eval'} passing/"
                           f"{args.design} x{args.seeds} seeds", not args.no_progress,
                           then=lambda job: greedy_jobs(args, job) if learn else [],
                           expected=evals * (1 + snaps) * args.seeds if learn else 0)
    seconds = time.perf_counter() - t0
    figures = aggregate(jobs)
    episodes = sum(_episodes_done(j) for j in jobs)
    base_n = next((j.episodes for j in jobs if j.policy in BASELINES and j.policy != args.policy),
                  0)
    command = (f"rolesoccer {'train' if learn else 'eval'} passing --design {args.design} "
               f"--seeds {args.seeds} --seed {args.seed} --episodes {args.episodes} "
               f"--baseline-episodes {base_n}"
               + (f" --policy {args.policy}" if args.policy != "learned" else "")
               + (f" --snapshot-every {args.snapshot_every}"
                  if getattr(args, "snapshot_every", 0) else "")
               + (f" --eval-episodes {args.eval_episodes}" if evals else ""))
    study = {
        "design": args.design, "policy": args.policy, "learn": learn, "command": command,
        "seeds": list(range(args.seed, args.seed + args.seeds)),
        "episodes_requested": args.episodes,
        "baseline_episodes_requested": base_n,
        "parallel_runs": parallel, "wall_seconds": round(seconds, 1),
        "episodes_total": episodes,
        "episodes_per_minute": round(60.0 * episodes / seconds, 1) if seconds > 0 else None,
        "interrupted": bool(interrupted),
        "partial": any(_episodes_done(j) < j.episodes for j in jobs),
        "figures": figures,
        "runs": [{"policy": j.policy, "seed": j.seed, "episodes_requested": j.episodes,
                  "episodes": _episodes_done(j), "status": j.status,
                  "seconds": round(j.seconds, 1), "dir": str(j.out.relative_to(out))}
                 for j in jobs],
    }
    (out / "study.json").write_text(json.dumps(study, indent=2) + "\n")
    plots: list[Path] = []
    try:
        from coach.plots.curves import write_study_curves

        plots = write_study_curves(out)
    except (OSError, ValueError) as e:  # a study too short to draw says so, the rest stands
        print(f"no curves: {e}", file=sys.stderr)
    print("\n".join(study_table(figures)))
    print(f"{episodes} episodes in {seconds:.0f} s over {len(jobs)} runs, {parallel} at a time "
          f"({study['episodes_per_minute']} per minute)")
    print(f"wrote {out / 'study.json'}" + (f" and {len(plots)} plots" if plots else ""))
    if args.json:
        print(json.dumps(study))
    failed = any(j.status not in (0, None) for j in jobs)
    return interrupted or (1 if failed else 0)


def rebuild(out: Path, episodes: int | None = None) -> dict:
    """``study.json`` (and ``curves.png``) again from the runs on disk, each summarised from its
    CSVs: the figures of a study still running, or stopped hard, over the episodes each run
    has actually played (``partial`` says whether any run is short of its plan). The plan
    (design, seeds, episodes per run) comes from the study's own ``study.json`` when it has
    one; ``episodes`` gives the learned runs' planned length otherwise."""
    from coach.experiments.passing import summarize

    try:
        old = json.loads((out / "study.json").read_text())
    except (OSError, ValueError):
        old = {}
    planned = {(r["policy"], r["seed"]): r["episodes_requested"] for r in old.get("runs", [])}
    by_policy: dict[str, list[dict]] = {}
    runs = []
    design = old.get("design")
    for pdir in sorted(p for p in out.iterdir() if p.is_dir()):
        for d in sorted(pdir.glob("seed_*"), key=lambda d: int(d.name.split("_")[1])):
            if not (d / "trainer_episodes.csv").exists():
                continue
            with open(d / "trainer_episodes.csv") as f:
                kinds = {line.split(",")[1] for line in f.readlines()[1:] if "," in line}
            design = design or ("role" if kinds <= {"role"} else "task")
            s = summarize(d, design, 0.0, 0)
            if not s["episodes"]:
                continue
            seed = int(d.name.split("_")[1])
            by_policy.setdefault(pdir.name, []).append(s)
            runs.append({"policy": pdir.name, "seed": seed,
                         "episodes_requested": planned.get((pdir.name, seed)),
                         "episodes": s["episodes"], "dir": str(d.relative_to(out))})
    if not runs:
        raise ValueError(f"{out}: no run with episodes")
    learned = [r["episodes"] for r in runs if r["policy"] == "learned"]
    requested = old.get("episodes_requested") or episodes or max(learned or [0])
    for r in runs:
        if r["episodes_requested"] is None and r["policy"] == "learned":
            r["episodes_requested"] = requested
    study = dict(old)
    study.update({
        "design": design, "policy": old.get("policy", "learned"),
        "seeds": old.get("seeds") or sorted({r["seed"] for r in runs}),
        "episodes_requested": requested,
        "baseline_episodes_requested": old.get("baseline_episodes_requested") or max(
            [r["episodes"] for r in runs if r["policy"] in BASELINES] or [0]),
        "episodes_total": sum(r["episodes"] for r in runs),
        "partial": any(r["episodes_requested"] is not None
                       and r["episodes"] < r["episodes_requested"] for r in runs),
        "figures": figures_of(by_policy), "runs": runs,
    })
    for k in ("wall_seconds", "episodes_per_minute", "parallel_runs"):
        study.setdefault(k, None)
    (out / "study.json").write_text(json.dumps(study, indent=2) + "\n")
    from coach.plots.curves import write_study_curves

    write_study_curves(out)
    return study
