"""``rolesoccer demo`` (``make demo``): both thesis experiments over seeds, with a report.

Runs, under ``--out`` (default ``runs/demo``): the carry-track world for 10,000 episodes over
``--carrytrack-seeds`` seeds, then 2 vs 1 passing with the role design and with the task
design as studies of ``--passing-seeds`` seeds beside the random and oracle baselines (five
processes over UDP per run, see ``coach.experiments.passing`` and
``coach.experiments.seeds``), draws the policy maps, and writes ``report.md``: the "thesis vs
ours" table first (``coach.thesis``), then each experiment's figures as mean ± 95 % interval
per policy, its curves with bands and its maps. Prints where the report is.

The demo's runs are short (a few minutes on two cores); ``docs/passing.md`` holds the same
table made from 5 seeds x 5,000 episodes per design.

A stop signal ends the experiment under way as that experiment's own command would, skips the
rest and still writes the report (exit status 128 + the signal).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
from pathlib import Path

from coach import runctl
from coach.monitor.replay import GAME_LOG_ARGS, episode_command

__all__ = ["add_arguments", "run", "write_report"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, default=Path("runs/demo"))
    p.add_argument("--seed", type=int, default=1, help="first seed of every experiment")
    p.add_argument("--carrytrack-episodes", type=int, default=10_000)
    p.add_argument("--carrytrack-seeds", type=int, default=5)
    p.add_argument("--passing-seeds", type=int, default=3)
    p.add_argument("--role-episodes", type=int, default=300)
    p.add_argument("--task-episodes", type=int, default=1000,
                   help="task design episodes (1,000: the thesis's first observation point)")
    p.add_argument("--baseline-episodes", type=int, default=200)
    p.add_argument("--server-cmd", default=None, help="passing on another server (rcssserver)")


def _load(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}


def _carrytrack_section(out: Path, ct: dict) -> list[str]:
    lines = ["## Carry-track world (role-based Q(lambda), chapter IV.2)", ""]
    if not ct:
        return lines + ["(no carry-track run)", ""]
    lines += [f"{ct.get('seeds', 1)} seeds; means over seeds (the interval is in the table "
              "above)", "", "| figure | value |", "|---|---|"]
    for k in ("episodes", "wins", "wins_std", "wins_last_1000", "captures",
              "captures_per_100_first_500", "captures_per_100_last_1000", "mean_steps",
              "seconds"):
        if k in ct:
            lines.append(f"| {k} | {ct[k]} |")
    lines.append("")
    first = ct.get("first_seed_dir")
    if first:
        lines += [f"![success rate]({first}/success_rate.png)", f"![captures]({first}/captures.png)"]
        if (out / first / "carrytrack_map.png").exists():
            lines.append(f"![the carrier's choices]({first}/carrytrack_map.png)")
        lines.append("")
    return lines


def _passing_section(out: Path, name: str, title: str) -> list[str]:
    from coach.experiments.seeds import study_table

    study = _load(out / name / "study.json")
    lines = [f"### {title}", ""]
    if not study:
        return lines + ["(no run)", ""]
    lines += [f"Seeds {study['seeds'][0]}-{study['seeds'][-1]}: {study['episodes_requested']} "
              f"episodes per learned run, {study['baseline_episodes_requested']} per baseline "
              f"run; {study['episodes_total']} episodes in {study['wall_seconds']:.0f} s, "
              f"{study['parallel_runs']} runs at a time ({study['episodes_per_minute']} "
              "episodes per minute). Mean ± 95 % interval over seeds:", ""]
    lines += study_table(study["figures"])
    lines.append("")
    for png, alt in (("curves.png", "learning curves, bands over seeds, baselines beside"),
                     ("role_map.png", "with-ball role's greedy action"),
                     ("task1_map.png", "task 1's greedy action"),
                     ("task2_map.png", "task 2's greedy action")):
        if (out / name / png).exists():
            lines.append(f"![{alt}]({name}/{png})")
    lines.append("")
    return lines


def write_report(out: Path) -> Path:
    """``report.md`` from the runs under ``out`` (missing runs noted)."""
    from coach.thesis import thesis_table

    ct = _load(out / "carrytrack" / "seeds_summary.json")
    role, task = out / "passing-role", out / "passing-task"
    lines = ["# rolesoccer demo: the thesis's two experiments", "",
             "## Thesis vs ours", "",
             "Each claim of the thesis beside our figure: mean ± 95 % interval over the seeds "
             "of this demo's runs (Student's t), baselines where a policy is compared. Rows "
             "that need longer runs than the demo's (3,000 task-design episodes) appear in "
             "docs/passing.md, made from 5 seeds x 5,000 episodes.", ""]
    lines += thesis_table(ct or None, role if role.is_dir() else None,
                          task if task.is_dir() else None)
    lines.append("")
    lines += _carrytrack_section(out, ct)
    lines += ["## 2 vs 1 man passing on the soccer server (chapter IV.3)", ""]
    lines += _passing_section(out, "passing-role", "role design")
    lines += _passing_section(out, "passing-task", "task design")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def _carrytrack(args: argparse.Namespace, out: Path) -> int:
    from coach.cli import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        status = main(["train", "carrytrack", "--episodes", str(args.carrytrack_episodes),
                       "--seed", str(args.seed), "--seeds", str(args.carrytrack_seeds),
                       "--out", str(out), "--json", "--quiet"])
    text = buf.getvalue().strip().splitlines()
    if status == 0 and text:
        summary = json.loads(text[-1])
        first = (f"carrytrack/seed_{args.seed}" if args.carrytrack_seeds > 1 else "carrytrack")
        summary["first_seed_dir"] = first
        summary["first_seed"] = args.seed
        (out / "seeds_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        from coach.plots.policy import write_policy_maps

        write_policy_maps(out.parent / first)
    return status


@runctl.stoppable
def run(args: argparse.Namespace) -> int:
    from coach.cli import main
    from coach.plots.policy import write_policy_maps

    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    _lock = runctl.lock_out(out)  # held until run returns: one demo a folder
    status = _carrytrack(args, out / "carrytrack")
    server = ["--server-cmd", args.server_cmd] if args.server_cmd else []
    for design, episodes in (("role", args.role_episodes), ("task", args.task_episodes)):
        if status != 0:
            break
        study = out / f"passing-{design}"
        status = main(["train", "passing", "--design", design, "--episodes", str(episodes),
                       "--seed", str(args.seed), "--seeds", str(args.passing_seeds),
                       "--baseline-episodes", str(args.baseline_episodes),
                       "--out", str(study), *server, "--server-args", GAME_LOG_ARGS])
        if (study / "learned").is_dir():
            write_policy_maps(study)
    report = write_report(out)
    print(f"report: {report}")
    # a study keeps each run in its own folder (learned/seed_S, ...): the first learned one
    logs = sorted((out / "passing-role").rglob("logs/episodes.rcg*"))
    learned = [p for p in logs if "learned" in p.parts] or logs
    replay = episode_command(learned[0].parent.parent) if learned else None
    if replay:
        print(f"watch an episode: {replay}")
    return status
