"""``rolesoccer sweep``: a grid of ``train`` runs, on a local process pool or on a Ray cluster.

The grid is any ``rolesoccer train`` command line in which an option's value may be a list
(``--design role,task``) or an inclusive integer range (``--seed 0..3``); the runs are the
product of every list::

    rolesoccer sweep --out runs/sweep --workers 2 -- passing --design role,task --seed 0..3 \\
        --alpha 0.1,0.2 --episodes 300
    rolesoccer sweep --out runs/sweep --ray -- carrytrack --seed 0..3 --episodes 5000

Every run is its own ``rolesoccer train`` process, so it starts its own server on its own free
ports (passing), and a run that crashes, or whose process is killed, fails alone: its status
says why and the other runs go on. ``--workers N`` runs N at once on this machine (a pool of
N run processes, not of long-lived workers that a crash would take down with their queue);
``--ray [ADDRESS]`` sends each run to Ray as a task (``pip install 'rolesoccer[ray]'``; no
address starts a local Ray instance), which runs it in a scratch directory and sends back its
small files (``summary.json`` and the CSVs), so the nodes need no shared disk, only rolesoccer.

Results, in ``--out``: ``runs/<run>/`` (the run's files and ``status.json``), ``runs.csv`` (one
line per run: its options, status and metrics), ``sweep.csv`` and ``sweep.md`` (one line per
configuration, the options but the seed: the number of finished seeds and, per metric, the
mean and the 95 % interval of the mean, Student's t over seeds) and ``sweep.png`` (the first
metric per configuration with its interval). A sweep started again with the same ``--out``
skips the runs whose ``status.json`` says ``ok``; failed and unfinished runs are run again.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import hashlib
import itertools
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Run", "expand_grid", "run_one", "aggregate", "add_arguments", "main", "T975"]

QUIET = {"passing": "--no-progress", "carrytrack": "--quiet"}
DEFAULT_METRICS = {"passing": ["goal_pct", "catch_pct", "mean_length"],
                   "carrytrack": ["wins", "captures_per_100_last_1000"]}
#: Student's t, 97.5 % quantile, by degrees of freedom (1..30); above 30, 1.96.
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]
KEEP_FILES = (".json", ".csv")
MAX_RETURNED_BYTES = 8 * 2**20


def _usage_error(msg: str) -> Exception:
    from coach.cli import UsageError

    return UsageError(msg)


@dataclass(frozen=True)
class Run:
    """One point of the grid: the ``train`` arguments and the options that vary."""

    argv: tuple[str, ...]
    varying: tuple[tuple[str, str], ...]

    @property
    def experiment(self) -> str:
        return self.argv[0]

    @property
    def name(self) -> str:
        slug = "_".join(f"{k.lstrip('-')}={v}" for k, v in self.varying) or "run"
        slug = "".join(c if c.isalnum() or c in "=_.-" else "-" for c in slug)[:80]
        return f"{slug}-{hashlib.sha1(' '.join(self.argv).encode()).hexdigest()[:8]}"

    @property
    def config(self) -> tuple[tuple[str, str], ...]:
        """What the seeds of one configuration share: the varying options but ``--seed``."""
        return tuple((k, v) for k, v in self.varying if k != "--seed")

    @property
    def seed(self) -> str:
        args = list(self.argv)
        return args[args.index("--seed") + 1] if "--seed" in args[:-1] else "0"


def _values(text: str) -> list[str]:
    out: list[str] = []
    for part in text.split(","):
        if ".." in part:
            lo, _, hi = part.partition("..")
            try:
                a, b = int(lo), int(hi)
            except ValueError:
                raise _usage_error(f"range {part!r}: need integers, like 0..3") from None
            if b < a or b - a > 10_000:
                raise _usage_error(f"range {part!r}: need a <= b and at most 10,000 values")
            out += [str(v) for v in range(a, b + 1)]
        elif part == "":
            raise _usage_error(f"empty value in {text!r}")
        else:
            out.append(part)
    return out


def expand_grid(argv: list[str]) -> list[Run]:
    """``[experiment, --opt, value-or-list, ...]`` -> the runs of the product, in order."""
    from coach.cli import EXPERIMENTS

    if not argv or argv[0].startswith("-"):
        raise _usage_error("give the train command line after --, e.g. -- passing --seed 0..3")
    if argv[0] not in EXPERIMENTS:
        raise _usage_error(f"unknown experiment {argv[0]!r} (one of {', '.join(EXPERIMENTS)})")
    if "--out" in argv:
        raise _usage_error("no --out in the train command line: the sweep gives each run its own")
    fixed: list[list[str]] = [[argv[0]]]
    axes: list[tuple[str, list[str]]] = []
    i = 1
    while i < len(argv):
        tok = argv[i]
        if not tok.startswith("--"):
            raise _usage_error(f"unexpected {tok!r}: options are --name value")
        if i + 1 < len(argv) and not argv[i + 1].startswith("--"):
            vals = _values(argv[i + 1])
            if len(vals) > 1:
                axes.append((tok, vals))
            else:
                fixed.append([tok, vals[0]])
            i += 2
        else:
            fixed.append([tok])
            i += 1
    base = [t for group in fixed for t in group]
    runs = []
    for combo in itertools.product(*[vals for _k, vals in axes]):
        varying = tuple((k, v) for (k, _vals), v in zip(axes, combo, strict=True))
        runs.append(Run(tuple(base + [t for kv in varying for t in kv]), varying))
    return runs


def run_one(argv: list[str] | tuple[str, ...], out: str, timeout: float | None = None) -> dict:
    """Run ``rolesoccer train ARGV --out OUT`` as its own process; its status record."""
    cmd = [sys.executable, "-m", "coach.cli", "train", *argv, "--out", out,
           QUIET.get(argv[0], "--quiet")]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        output, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)
        output, _ = proc.communicate()
        output += f"\n(stopped after {timeout:.0f} s)"
    except BaseException:  # Ctrl-C: the run stops its own processes on SIGINT
        try:
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(30)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            proc.kill()
        raise
    seconds = time.perf_counter() - t0
    summary = None
    try:
        summary = json.loads((Path(out) / "summary.json").read_text())
    except (OSError, ValueError):
        pass
    ok = proc.returncode == 0 and summary is not None and not summary.get("interrupted")
    tail = " | ".join(ln for ln in output.strip().splitlines()[-4:])
    return {"status": "ok" if ok else "failed", "returncode": proc.returncode,
            "seconds": round(seconds, 2), "error": "" if ok else tail, "summary": summary}


def _run_returning_files(argv: tuple[str, ...], timeout: float | None) -> dict:
    """A run in a scratch directory; its small files come back in the record (Ray tasks)."""
    tmp = tempfile.mkdtemp(prefix="rolesoccer-sweep-")
    try:
        rec = run_one(argv, tmp, timeout)
        files: dict[str, bytes] = {}
        total = 0
        for p in sorted(Path(tmp).rglob("*")):
            if p.is_file() and p.suffix in KEEP_FILES and total + p.stat().st_size \
                    <= MAX_RETURNED_BYTES:
                files[str(p.relative_to(tmp))] = p.read_bytes()
                total += p.stat().st_size
        rec["files"] = files
        return rec
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _status(rundir: Path) -> dict | None:
    try:
        return json.loads((rundir / "status.json").read_text())
    except (OSError, ValueError):
        return None


def _record(rundir: Path, run: Run, rec: dict) -> dict:
    rundir.mkdir(parents=True, exist_ok=True)
    for rel, data in rec.pop("files", {}).items():
        dest = rundir / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_bytes(data)
    rec = {"run": run.name, "argv": list(run.argv), **rec}
    (rundir / "status.json").write_text(json.dumps(rec, indent=2) + "\n")
    return rec


# ------------------------------------------------------------------------------- executors
def _local(todo: list[Run], out: Path, workers: int, timeout: float | None, report) -> None:
    with cf.ThreadPoolExecutor(max_workers=workers) as pool:
        futs = {pool.submit(run_one, r.argv, str(out / "runs" / r.name), timeout): r
                for r in todo}
        try:
            for fut in cf.as_completed(futs):
                r = futs[fut]
                try:
                    rec = fut.result()
                except Exception as e:  # noqa: BLE001 - the run fails, the sweep goes on
                    rec = {"status": "failed", "returncode": None, "seconds": 0.0,
                           "error": f"{type(e).__name__}: {e}", "summary": None}
                report(r, _record(out / "runs" / r.name, r, rec))
        except KeyboardInterrupt:
            for f in futs:
                f.cancel()
            raise


def _ray(todo: list[Run], out: Path, address: str | None, workers: int,
         timeout: float | None, report) -> None:
    import ray

    if not ray.is_initialized():
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    task = ray.remote(num_cpus=1, max_retries=0)(_run_returning_files)
    refs = {task.remote(r.argv, timeout): r for r in todo}
    pending = list(refs)
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            r = refs[done[0]]
            try:
                rec = ray.get(done[0])
            except Exception as e:  # noqa: BLE001 - a crashed worker: its run fails alone
                rec = {"status": "failed", "returncode": None, "seconds": 0.0,
                       "error": f"{type(e).__name__}: {str(e).splitlines()[0][:300]}",
                       "summary": None}
            report(r, _record(out / "runs" / r.name, r, rec))
    except KeyboardInterrupt:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    finally:
        if not address:
            ray.shutdown()


# ------------------------------------------------------------------------------- results
def _metric(summary: dict | None, key: str) -> float | None:
    v: object = summary
    for part in key.split("."):
        if not isinstance(v, dict) or part not in v:
            return None
        v = v[part]
    return float(v) if isinstance(v, int | float) and not isinstance(v, bool) else None


def mean_ci(values: list[float]) -> tuple[float, float, float]:
    """Mean and its 95 % interval (Student's t; a single value has no interval)."""
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, m, m
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    h = (T975[n - 2] if n - 1 <= len(T975) else 1.96) * sd / math.sqrt(n)
    return m, m - h, m + h


def aggregate(runs: list[Run], records: dict[str, dict], metrics: list[str]) -> list[dict]:
    """One row per configuration: finished seeds, failures, mean and interval per metric."""
    rows: dict[tuple, dict] = {}
    for r in runs:
        row = rows.setdefault(r.config, {"config": r.config, "seeds": 0, "failed": 0,
                                         "values": {m: [] for m in metrics}})
        rec = records.get(r.name)
        if rec is None:
            continue
        if rec["status"] != "ok":
            row["failed"] += 1
            continue
        row["seeds"] += 1
        for m in metrics:
            v = _metric(rec.get("summary"), m)
            if v is not None:
                row["values"][m].append(v)
    out = []
    for row in rows.values():
        stats = {m: mean_ci(vs) if vs else None for m, vs in row["values"].items()}
        out.append({"config": row["config"], "seeds": row["seeds"], "failed": row["failed"],
                    "stats": stats})
    return out


def _num(x: float) -> str:
    return f"{x:.0f}" if abs(x) >= 1000 else f"{x:.3g}"


def _config_label(config: tuple[tuple[str, str], ...]) -> str:
    return " ".join(f"{k.lstrip('-')}={v}" for k, v in config) or "(one configuration)"


def write_results(out: Path, runs: list[Run], records: dict[str, dict],
                  metrics: list[str]) -> list[Path]:
    keys = sorted({k for r in runs for k, _ in r.varying})
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", *[k.lstrip("-") for k in keys], "status", "seconds", *metrics,
                    "error"])
        for r in runs:
            rec = records.get(r.name, {"status": "not run", "seconds": "", "summary": None,
                                       "error": ""})
            vary = dict(r.varying)
            w.writerow([r.name, *[vary.get(k, "") for k in keys], rec["status"], rec["seconds"],
                        *["" if (v := _metric(rec.get("summary"), m)) is None else v
                          for m in metrics], rec.get("error", "")])
    rows = aggregate(runs, records, metrics)
    ckeys = [k for k in keys if k != "--seed"]
    with open(out / "sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([*[k.lstrip("-") for k in ckeys], "seeds", "failed",
                    *[f"{m}_{s}" for m in metrics for s in ("mean", "ci95_low", "ci95_high")]])
        for row in rows:
            c = dict(row["config"])
            vals = []
            for m in metrics:
                st = row["stats"][m]
                vals += ["", "", ""] if st is None else [f"{x:.4g}" for x in st]
            w.writerow([*[c.get(k, "") for k in ckeys], row["seeds"], row["failed"], *vals])
    lines = ["| configuration | seeds | failed | " + " | ".join(
        f"{m} (mean, 95 % interval)" for m in metrics) + " |",
        "|---|---|---|" + "---|" * len(metrics)]
    for row in rows:
        cells = []
        for m in metrics:
            st = row["stats"][m]
            cells.append("" if st is None else f"{_num(st[0])} [{_num(st[1])}, {_num(st[2])}]")
        lines.append(f"| {_config_label(row['config'])} | {row['seeds']} | {row['failed']} | "
                     + " | ".join(cells) + " |")
    (out / "sweep.md").write_text("\n".join(lines) + "\n")
    paths = [out / "runs.csv", out / "sweep.csv", out / "sweep.md"]
    plot = _plot(out / "sweep.png", rows, metrics[0])
    return paths + ([plot] if plot else [])


def _plot(path: Path, rows: list[dict], metric: str) -> Path | None:
    shown = [r for r in rows if r["stats"][metric] is not None]
    if not shown:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    means = [r["stats"][metric][0] for r in shown]
    lo = [m - r["stats"][metric][1] for m, r in zip(means, shown, strict=True)]
    hi = [r["stats"][metric][2] - m for m, r in zip(means, shown, strict=True)]
    fig, ax = plt.subplots(figsize=(max(5.0, 1.2 * len(shown) + 2), 4))
    ax.bar(range(len(shown)), means, yerr=[lo, hi], capsize=4, color="tab:blue")
    ax.set_xticks(range(len(shown)))
    ax.set_xticklabels([_config_label(r["config"]) + f"\n(n={r['seeds']})" for r in shown],
                       rotation=20, ha="right", fontsize=8)
    ax.set_ylabel(f"{metric} (mean, 95 % interval over seeds)")
    ax.set_title("rolesoccer sweep")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


# ------------------------------------------------------------------------------- command
def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, required=True, help="directory of the sweep's results")
    p.add_argument("--workers", type=int, default=None,
                   help="runs at once (default: the number of CPUs)")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run on Ray (a local instance when no address is given)")
    p.add_argument("--metric", action="append", default=None,
                   help="summary.json key to tabulate (repeatable; dotted for nested keys, "
                        "e.g. t2.goal_pct); default: the experiment's main figures")
    p.add_argument("--run-timeout", type=float, default=None,
                   help="seconds after which a run is stopped and marked failed")
    p.add_argument("--retries", type=int, default=1,
                   help="times a failed run is tried again within the sweep (default 1)")
    p.add_argument("train", nargs=argparse.REMAINDER,
                   help="-- then a rolesoccer train command line with lists or ranges")


def run(args: argparse.Namespace) -> int:
    argv = list(args.train)
    if argv and argv[0] == "--":
        argv = argv[1:]
    if argv and argv[0] == "train":
        argv = argv[1:]
    if (args.workers is not None and args.workers < 1) or args.retries < 0:
        raise _usage_error("--workers must be at least 1 and --retries at least 0")
    runs = expand_grid(argv)
    workers = args.workers or os.cpu_count() or 1
    if args.ray is not None:
        try:
            import ray  # noqa: F401
        except ImportError:
            raise _usage_error("--ray needs Ray: pip install 'rolesoccer[ray]'") from None
    metrics = args.metric or DEFAULT_METRICS.get(runs[0].experiment, ["episodes"])
    out: Path = args.out
    (out / "runs").mkdir(parents=True, exist_ok=True)
    (out / "sweep.json").write_text(json.dumps({"train": argv, "runs": len(runs)}, indent=2)
                                    + "\n")
    records: dict[str, dict] = {}
    for r in runs:
        st = _status(out / "runs" / r.name)
        if st is not None and st.get("status") == "ok":
            records[r.name] = st
    skipped = len(records)
    print(f"rolesoccer sweep: {len(runs)} runs, {skipped} already done, "
          f"{'on Ray' if args.ray is not None else f'{workers} at once'}", flush=True)
    t0 = time.perf_counter()
    done = [skipped]

    def report(r: Run, rec: dict) -> None:
        records[r.name] = rec
        done[0] += 1
        note = "" if rec["status"] == "ok" else f": {rec['error'][:200]}"
        print(f"  [{done[0]}/{len(runs)}] {r.name} {rec['status']} in {rec['seconds']} s{note}",
              flush=True)

    status = 0
    try:
        for attempt in range(1 + args.retries):
            todo = [r for r in runs if records.get(r.name, {}).get("status") != "ok"]
            if not todo:
                break
            if attempt:
                print(f"rolesoccer sweep: trying {len(todo)} failed runs again", flush=True)
                done[0] -= len(todo)
            if args.ray is not None:
                _ray(todo, out, args.ray or None, workers, args.run_timeout, report)
            else:
                _local(todo, out, workers, args.run_timeout, report)
    except KeyboardInterrupt:
        status = 130
        print("\nrolesoccer sweep: interrupted; started again it skips the finished runs",
              file=sys.stderr)
    seconds = time.perf_counter() - t0
    paths = write_results(out, runs, records, metrics)
    failed = sum(1 for r in runs if records.get(r.name, {}).get("status") == "failed")
    ok = sum(1 for r in runs if records.get(r.name, {}).get("status") == "ok")
    print(f"rolesoccer sweep: {ok} ok, {failed} failed of {len(runs)} in {seconds:.1f} s; "
          f"wrote {', '.join(str(p) for p in paths)}")
    print((out / "sweep.md").read_text(), end="")
    if status:
        return status
    return 0 if failed == 0 else 1


def main(argv: list[str] | None = None) -> int:
    from coach.cli import main as cli_main

    return cli_main(["sweep", *(argv if argv is not None else sys.argv[1:])])


if __name__ == "__main__":
    sys.exit(main())
