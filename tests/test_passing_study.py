"""``--seeds`` and ``--policy`` with real processes: each run its own server on free ports.

One small study (one seed of 4 task-design episodes beside baselines of 2 episodes: three runs
of five processes each, two at a time; intervals over several seeds are checked offline in
test_passing_figures) checks the layout, that each run has its own server, the aggregation,
the JSON last line and that policy maps are drawn from its tables; one oracle evaluation without tables checks
``eval --policy oracle`` and ``--json`` of a single run. Bad values are exit 2 without a
process started.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from coach.cli import main
from tests.agents_harness import RCSS, needs_server

pytestmark = needs_server


def _server() -> list[str]:
    return ["--server-cmd", RCSS] if RCSS else []


def test_study_runs_baselines_beside_the_learner(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "study"
    status = main(["train", "passing", "--design", "task", "--episodes", "4", "--seed", "3",
                   "--seeds", "1", "--baseline-episodes", "2", "--jobs", "2", "--out", str(out),
                   "--no-progress", "--json", *_server()])
    assert status == 0
    last = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert last == json.loads((out / "study.json").read_text())
    assert last["seeds"] == [3] and last["parallel_runs"] == 2
    runs = {(r["policy"], r["seed"]): r for r in last["runs"]}
    assert set(runs) == {("learned", 3), ("random", 3), ("oracle", 3)}
    assert all(r["status"] == 0 for r in runs.values())
    assert runs[("learned", 3)]["episodes"] == 4 and runs[("oracle", 3)]["episodes"] == 2
    assert last["episodes_total"] == 4 + 2 * 2
    figs = last["figures"]
    assert figs["learned"]["episodes"]["values"] == [4.0]
    assert figs["oracle"]["t1_success_pct"]["n"] == 1
    # every run its own server: the servers listened on different ports
    listening = set()
    for policy in ("learned", "random", "oracle"):
        summary = json.loads((out / policy / "seed_3" / "summary.json").read_text())
        assert summary["seed"] == 3 and summary["policy"] == policy
        log = (out / policy / "seed_3" / "logs" / "server.log").read_text()
        listening.add(next(line for line in log.splitlines() if "players" in line))
    assert len(listening) == 3
    assert (out / "curves.png").stat().st_size > 10_000
    assert not list((out / "oracle").rglob("*.npz"))  # baselines keep no tables
    assert main(["plot", "policy", "--load", str(out)]) == 0
    assert (out / "task1_map.png").exists() and (out / "task2_map.png").exists()


def test_eval_oracle_needs_no_tables(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "oracle"
    assert main(["eval", "passing", "--design", "role", "--policy", "oracle", "--episodes", "3",
                 "--seed", "2", "--out", str(out), "--no-progress", "--json", *_server()]) == 0
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert summary["episodes"] == 3 and summary["policy"] == "oracle"
    assert summary["learn"] is False


@pytest.mark.parametrize("argv, message", [
    (["train", "passing", "--seeds", "0"], "--seeds must be at least 1"),
    (["train", "passing", "--seeds", "2", "--jobs", "0"], "--jobs must be at least 1"),
    (["train", "passing", "--seeds", "2", "--baseline-episodes", "-1"],
     "--baseline-episodes must be at least 0"),
    (["eval", "passing"], "--load is needed"),
    (["train", "passing", "--policy", "clever"], "invalid choice"),
])
def test_bad_values_are_one_line_and_exit_2(argv: list[str], message: str,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    try:
        status = main(argv)
    except SystemExit as e:  # argparse's own errors
        status = int(e.code)
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and message in err[0]
