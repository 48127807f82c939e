"""``rolesoccer plot``: figures and tables drawn from saved runs, without running anything.

* ``rolesoccer plot policy --load DIR``: the greedy-action maps of a passing run, a passing
  study or a carry-track run (``coach.plots.policy``);
* ``rolesoccer plot study --load DIR``: a study's ``study.json`` and ``curves.png`` again from
  the CSVs its runs have written so far (``coach.experiments.seeds.rebuild``);
* ``rolesoccer plot thesis --role DIR --task DIR --carrytrack FILE``: the "thesis vs ours"
  table (``coach.thesis``) in markdown, from two passing studies and a
  ``rolesoccer train carrytrack --seeds K --json`` summary; this is how the table of
  ``docs/passing.md`` is made. Each source is optional; its rows are left out without it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

__all__ = ["add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="figure", metavar="<figure>", required=True)
    q = sub.add_parser("policy", help="greedy-action maps from saved Q-tables",
                       description="Greedy-action maps from a passing run, a passing study or "
                                   "a carry-track run (its saved Q-tables).")
    q.add_argument("--load", type=Path, required=True,
                   help="a train run's or a study's output directory")
    q.add_argument("--out", type=Path, default=None, help="where to write (default: --load)")
    r = sub.add_parser("study", help="a study's study.json and curves again from its runs' CSVs",
                       description="Summarise a passing study from the CSVs its runs wrote so "
                                   "far (a study still running, or stopped hard): study.json, "
                                   "curves.png and the table, over the episodes played.")
    r.add_argument("--load", type=Path, required=True, help="the study's --out directory")
    r.add_argument("--episodes", type=int, default=None,
                   help="the learned runs' planned episodes (when the study has no study.json)")
    t = sub.add_parser("thesis", help="the thesis-vs-ours table (markdown) from saved studies",
                       description="The thesis-vs-ours table from passing studies (--seeds) "
                                   "and a carry-track --seeds --json summary.")
    t.add_argument("--role", type=Path, default=None, help="a role-design study directory")
    t.add_argument("--task", type=Path, default=None, help="a task-design study directory")
    t.add_argument("--carrytrack", type=Path, default=None,
                   help="a file holding the last line of `train carrytrack --seeds K --json`")


def _study(path: Path | None, name: str) -> Path | None:
    from coach.cli import UsageError

    if path is not None and not (path / "study.json").exists():
        raise UsageError(f"--{name} {path}: no study.json (made by train passing --seeds)")
    return path


def run(args: argparse.Namespace) -> int:
    from coach.cli import UsageError

    if args.figure == "policy":
        from coach.plots.policy import write_policy_maps

        if not args.load.is_dir():
            raise UsageError(f"--load {args.load}: no such directory")
        try:
            paths = write_policy_maps(args.load, args.out)
        except (OSError, ValueError, KeyError) as e:
            raise UsageError(str(e)) from e
        for p in paths:
            print(f"wrote {p}")
        return 0
    if args.figure == "study":
        from coach.experiments.seeds import rebuild, study_table

        if not args.load.is_dir():
            raise UsageError(f"--load {args.load}: no such directory")
        try:
            study = rebuild(args.load, args.episodes)
        except (OSError, ValueError, KeyError) as e:
            raise UsageError(str(e)) from e
        print("\n".join(study_table(study["figures"])))
        print(f"{study['episodes_total']} episodes"
              + (" (partial: some runs are short of their plan)" if study["partial"] else ""))
        print(f"wrote {args.load / 'study.json'} and {args.load / 'curves.png'}")
        return 0
    from coach.thesis import thesis_table

    ct = None
    if args.carrytrack is not None:
        try:
            ct = json.loads(args.carrytrack.read_text().strip().splitlines()[-1])
        except (OSError, ValueError, IndexError) as e:
            raise UsageError(f"--carrytrack {args.carrytrack}: not a JSON summary ({e})") from e
    print("\n".join(thesis_table(ct, _study(args.role, "role"), _study(args.task, "task"))))
    return 0
