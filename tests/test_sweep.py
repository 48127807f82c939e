"""``rolesoccer sweep``: grids, the table over seeds, restarts, failures, and Ray.

The runs are short carry-track trainings (one process each, no server): what is under test is
the sweep, not the learner. Passing runs go through the same code (``run_one`` starts any
``rolesoccer train`` command line); their servers are their own.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from coach.cli import UsageError, main
from coach.sweep import expand_grid, mean_ci


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_grid_lists_and_ranges_make_the_product() -> None:
    runs = expand_grid(["passing", "--design", "role,task", "--seed", "0..2", "--episodes",
                        "50", "--strong-goalie"])
    assert len(runs) == 6
    assert runs[0].argv == ("passing", "--episodes", "50", "--strong-goalie", "--design",
                            "role", "--seed", "0")
    assert {r.config for r in runs} == {(("--design", "role"),), (("--design", "task"),)}
    assert [r.seed for r in runs[:3]] == ["0", "1", "2"]
    assert len({r.name for r in runs}) == 6
    for bad in (["--seed", "0..2"], ["nosuch"], ["passing", "--seed", "3..1"],
                ["passing", "--seed", "a..b"], ["passing", "--out", "x"],
                ["passing", "--alpha", "0.1,,0.2"], ["passing", "stray"]):
        with pytest.raises(UsageError):
            expand_grid(bad)


def test_mean_and_95_interval() -> None:
    m, lo, hi = mean_ci([1.0, 2.0, 3.0, 4.0])
    assert m == 2.5
    assert math.isclose(hi - m, 3.182 * math.sqrt(5 / 3) / 2, rel_tol=1e-9)
    assert mean_ci([5.0]) == (5.0, 5.0, 5.0)


def test_help_lists_sweep(capsys) -> None:
    for argv in (["--help"], ["sweep", "--help"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 0
    assert "--ray [ADDRESS]" in capsys.readouterr().out


def test_bad_sweep_options_exit_2(tmp_path: Path, capsys) -> None:
    assert main(["sweep", "--out", str(tmp_path), "--", "nosuch", "--seed", "0..1"]) == 2
    assert main(["sweep", "--out", str(tmp_path), "--workers", "0", "--", "carrytrack"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("rolesoccer sweep: error:") for e in err)


def test_local_pool_restart_skips_finished_runs_and_a_failure_stays_alone(tmp_path: Path,
                                                                          capsys) -> None:
    out = tmp_path / "sw"
    grid = ["--", "carrytrack", "--episodes", "300,0", "--seed", "0..1"]
    # episodes 0 is refused by train (exit 2): those two runs fail, the others finish
    assert main(["sweep", "--out", str(out), "--workers", "2", "--retries", "0", *grid]) == 1
    runs = _rows(out / "runs.csv")
    assert sorted(r["status"] for r in runs) == ["failed", "failed", "ok", "ok"]
    assert all("must be" in r["error"] or "episodes" in r["error"]
               for r in runs if r["status"] == "failed")
    table = _rows(out / "sweep.csv")
    ok = next(r for r in table if r["episodes"] == "300")
    assert ok["seeds"] == "2" and ok["failed"] == "0"
    assert float(ok["wins_ci95_low"]) <= float(ok["wins_mean"]) <= float(ok["wins_ci95_high"])
    bad = next(r for r in table if r["episodes"] == "0")
    assert bad["seeds"] == "0" and bad["failed"] == "2"
    assert "| episodes=300 | 2 | 0 |" in (out / "sweep.md").read_text()
    assert (out / "sweep.png").stat().st_size > 1000
    done = [p for p in (out / "runs").glob("*/status.json")
            if json.loads(p.read_text())["status"] == "ok"]
    stamps = {p: p.stat().st_mtime_ns for p in done}
    capsys.readouterr()
    assert main(["sweep", "--out", str(out), "--workers", "2", "--retries", "0", *grid]) == 1
    assert "4 runs, 2 already done" in capsys.readouterr().out
    assert all(p.stat().st_mtime_ns == t for p, t in stamps.items())  # not run again


def test_ray_sweep_on_a_local_instance(tmp_path: Path) -> None:
    pytest.importorskip("ray", reason="Ray is not installed (pip install 'rolesoccer[ray]')")
    out = tmp_path / "ray"
    assert main(["sweep", "--out", str(out), "--ray", "--workers", "2", "--", "carrytrack",
                 "--episodes", "300", "--seed", "0..1"]) == 0
    runs = _rows(out / "runs.csv")
    assert [r["status"] for r in runs] == ["ok", "ok"]
    (row,) = _rows(out / "sweep.csv")
    assert row["seeds"] == "2"
    # the run's files came back from the Ray task into the sweep's directory
    assert all((out / "runs" / r["run"] / "summary.json").exists() for r in runs)
