"""Figures over seeds, offline: the 95 % intervals, a study's aggregation, the thesis table, the
curves with bands, the policy maps and the demo report, from runs written as the processes
write them (same CSV columns, same table names) with outcomes chosen so every figure is known.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from agents.passing.attacker import DECISION_FIELDS
from agents.passing.attacker import EPISODE_FIELDS as ATTACKER_FIELDS
from coach.cli import main
from coach.demo import write_report
from coach.experiments.passing import summarize
from coach.experiments.seeds import Job, aggregate, study_table
from coach.plots.curves import write_study_curves
from coach.plots.policy import carrytrack_choices, pooled_greedy, write_policy_maps
from coach.stats import format_ci, mean_ci, t975
from coach.thesis import passing_claims, thesis_table, window_figure
from coach.trainer import EPISODE_FIELDS as TRAINER_FIELDS

# ------------------------------------------------------------------ intervals


def test_t_quantiles_and_interval() -> None:
    assert t975(1) == 12.706 and t975(4) == 2.776 and t975(27) == 2.060 and t975(500) == 1.96
    m, h, n = mean_ci([1, 2, 3, 4, 5])
    assert (m, n) == (3.0, 5)
    assert h == pytest.approx(2.776 * math.sqrt(2.5) / math.sqrt(5))
    assert mean_ci([7.0]) == (7.0, None, 1)
    assert mean_ci([None, None]) == (None, None, 0)
    assert format_ci(55.83, 2.14) == "55.8 ± 2.1" and format_ci(None, None) == "-"
    with pytest.raises(ValueError):
        t975(0)


@given(st.lists(st.floats(-1e6, 1e6), min_size=2, max_size=30), st.floats(-1e3, 1e3))
def test_interval_moves_with_the_data(xs: list[float], shift: float) -> None:
    m, h, n = mean_ci(xs)
    assert n == len(xs) and h is not None and h >= 0
    assert min(xs) - 1e-6 <= m <= max(xs) + 1e-6
    m2, h2, _ = mean_ci([x + shift for x in xs])
    assert m2 == pytest.approx(m + shift, abs=1e-6)
    assert h2 == pytest.approx(h, rel=1e-6, abs=1e-3)


# ------------------------------------------------------------------ synthetic runs


def _write(path: Path, fields: list[str], rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, 0) for k in fields})


def make_run(d: Path, design: str, episodes: int, success: callable, goal: callable,
             tables: bool) -> None:
    """A run whose task-1 episodes succeed when ``success(episode)`` and whose other episodes
    end in a goal when ``goal(episode)`` (else a catch)."""
    d.mkdir(parents=True)
    trainer, att, dec = [], {1: [], 2: []}, {1: [], 2: []}
    for e in range(1, episodes + 1):
        kind = "role" if design == "role" else ("t1" if e % 2 else "t2")
        if kind == "t1":
            outcome = "capture"
        else:
            outcome = "goal" if goal(e) else "catch"
        trainer.append({"episode": e, "kind": kind, "outcome": outcome, "length": 20})
        for u in (1, 2):
            ret = (10.0 if success(e) else 0.0) if kind == "t1" else (10.0 if goal(e) else -1.0)
            if kind == "t2" and u != 1 + (e // 2) % 2:
                continue
            att[u].append({"episode": e, "kind": kind, "outcome": outcome, "return": ret,
                           "decisions": 2, "passes": 1 if u == 1 else 0})
            # one to the ball, one opening (coordinated) in even episodes, both to the ball else
            first = "captureBall" if u == 1 or e % 4 else "runToOpen"
            if kind == "t2":
                dec[u].append({"episode": e, "time": e * 10, "kind": "t2", "role": 0,
                               "state": (5 * 8 + 6) * 4 + 1, "action": "dribble"})
                continue
            role = 0
            state = 3 * 8 + 1 if kind == "t1" else 0
            dec[u].append({"episode": e, "time": e * 10 + u, "kind": kind, "role": role,
                           "state": state, "action": first})
    _write(d / "trainer_episodes.csv", TRAINER_FIELDS, trainer)
    for u in (1, 2):
        _write(d / f"attacker{u}_episodes.csv", ATTACKER_FIELDS, att[u])
        _write(d / f"attacker{u}_decisions.csv", DECISION_FIELDS, dec[u])
        if tables and design == "task":
            t1 = np.zeros((64, 2))
            t1[3 * 8 + 1] = (0.0, 5.0)  # far, mate near: run to open
            t1[1 * 8 + 3] = (5.0, 0.0)  # near, mate far: capture
            t2 = np.zeros((256, 3))
            t2[(5 * 8 + 6) * 4 + 1] = (1.0, 2.0, 3.0)  # goalie far: dribble
            np.savez(d / f"attacker{u}_q_t1.npz", task1=t1)
            np.savez(d / f"attacker{u}_q_t2.npz", task2=t2)
        elif tables:
            np.savez(d / f"attacker{u}_q.npz", without_ball=np.ones((4096, 2)),
                     with_ball=np.eye(16, 3))
    (d / "summary.json").write_text(json.dumps(summarize(d, design, 60.0, episodes)))


def make_study(root: Path, design: str, episodes: int, seeds: int = 3) -> Path:
    jobs = []
    for s in range(1, seeds + 1):
        # learned: task 1 succeeds from episode 2,001 on in seeds 1 and 2, from 2,501 in seed 3
        start = 2000 if s < 3 else 2500
        make_run(root / "learned" / f"seed_{s}", design, episodes, lambda e, a=start: e > a,
                 lambda e: e % 2 == 0, tables=True)
        make_run(root / "oracle" / f"seed_{s}", design, 1000, lambda e: e % 10 != 1,
                 lambda e: True, tables=False)
        make_run(root / "random" / f"seed_{s}", design, 1000, lambda e: e % 10 < 3,
                 lambda e: e % 3 == 0, tables=False)
        for p in ("learned", "oracle", "random"):
            jobs.append(Job(p, s, episodes if p == "learned" else 1000, root / p / f"seed_{s}",
                            []))
    study = {"design": design, "policy": "learned", "seeds": list(range(1, seeds + 1)),
             "episodes_requested": episodes, "baseline_episodes_requested": 1000,
             "parallel_runs": 2, "wall_seconds": 60.0, "episodes_total": 0,
             "episodes_per_minute": 0, "figures": aggregate(jobs)}
    (root / "study.json").write_text(json.dumps(study))
    return root


@pytest.fixture(scope="module")
def task_study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return make_study(tmp_path_factory.mktemp("study") / "task", "task", 3000)


def test_aggregate_and_table(task_study: Path) -> None:
    study = task_study
    figs = json.loads((study / "study.json").read_text())["figures"]
    # the oracle's task-1 episodes are 1, 3, 5, ...: those with e % 10 == 1 fail: 80 %
    assert figs["oracle"]["t1_success_pct"]["mean"] == pytest.approx(80.0)
    assert figs["oracle"]["t1_success_pct"]["ci95"] == pytest.approx(0.0)
    assert figs["learned"]["t1_success_last500_pct"]["values"] == [100.0, 100.0, 50.0]
    lines = study_table(figs)
    assert lines[0] == "| figure | learned | random | oracle |"
    assert any(line.startswith("| task-1 success % (whole run) | ") for line in lines)


def test_window_figures_and_thesis_rows(task_study: Path) -> None:
    study = task_study
    # the last 500 task-1 episodes of 3,000 are episodes 2,001-3,000: seeds 1, 2 all succeed,
    # seed 3 from 2,501 on: half
    assert window_figure(study, "learned", "t1_success_pct", last_t1=(500, 3000)) == [
        100.0, 100.0, 50.0]
    assert window_figure(study, "learned", "t1_success_pct", lo=500, hi=1000) == [0.0] * 3
    assert window_figure(study, "learned", "t1_success_pct", last_t1=(500, 4000)) == [None] * 3
    rows = {r[0]: r for r in passing_claims(None, study)}
    target = rows["tasks: task 1 learned to >= 90 % of the oracle (issue's target)"][2]
    m, h, _ = mean_ci([100.0, 100.0, 50.0])
    assert f"learned {format_ci(m, h)} % (n = 3)" in target
    assert "oracle 80.0 ± 0.0 % (n = 3)" in target
    assert f"learned / oracle mean {format_ci(m / 0.8, h / 0.8)} %" in target
    t2 = rows["task 2: dribble when the goalie is far; shoot or pass when it is to a side"][2]
    assert "dribble in 100.0 ± 0.0 % (n = 3)" in t2
    assert "--design task --seeds 3 --seed 1 --episodes 3000 --baseline-episodes 1000" in rows[
        "tasks: task 1 learned to >= 90 % of the oracle (issue's target)"][3]


def test_role_rows_coordination(tmp_path: Path) -> None:
    study = make_study(tmp_path / "role", "role", 1200)
    rows = {r[0]: r for r in passing_claims(study, None)}
    coord = rows["roles: no passing coordination"][2]
    # episodes with e % 4 == 0 have attacker 2 opening: a quarter of the paired decisions
    assert "learned 0.250 ± 0.000 (n = 3)" in coord
    goal = rows["roles: the with-ball role learns the right action"][2]
    assert "learned 50.0 ± 0.0 % (n = 3) over its last 1000 of 1200 episodes" in goal
    assert "oracle 100.0 ± 0.0 % (n = 3)" in goal


def test_curves_maps_and_report(tmp_path: Path) -> None:
    demo = tmp_path / "demo"
    task = make_study(demo / "passing-task", "task", 1000)
    role = make_study(demo / "passing-role", "role", 300)
    assert write_study_curves(task)[0].stat().st_size > 10_000
    assert write_study_curves(role)[0].stat().st_size > 10_000
    maps = write_policy_maps(task)
    assert [p.name for p in maps] == ["task1_map.png", "task2_map.png"]
    assert write_policy_maps(role)[0].name == "role_map.png"
    ct = {"seeds": 2, "first_seed": 1, "per_seed": [
        {"episodes": 10000, "wins": 9700, "captures_per_100_first_500": [20, 3, 1, 1, 1],
         "captures_per_100_last_1000": 1.0},
        {"episodes": 10000, "wins": 9800, "captures_per_100_first_500": [16, 1, 1, 1, 1],
         "captures_per_100_last_1000": 2.0}]}
    (demo / "carrytrack").mkdir()
    (demo / "carrytrack" / "seeds_summary.json").write_text(json.dumps(ct))
    text = write_report(demo).read_text()
    head = text.split("## Carry-track")[0]
    assert "## Thesis vs ours" in head
    assert "| carry-track: wins | 8,998 of 10,000 episodes | 9750 ± 635 (n = 2) of 10000 |" in head
    assert "rolesoccer train carrytrack --episodes 10000 --seeds 2 --seed 1 --json" in head
    assert "tasks: after 1,000 episodes the nearer captures, the other opens" in head
    assert "![learning curves, bands over seeds, baselines beside](passing-task/curves.png)" \
        in text
    assert "(passing-task/task1_map.png)" in text and "(passing-role/role_map.png)" in text
    assert thesis_table(None, None, None)[0].startswith("| claim | thesis |")


def test_report_notes_missing_runs(tmp_path: Path) -> None:
    text = write_report(tmp_path).read_text()
    assert "(no carry-track run)" in text and text.count("(no run)") == 2


def test_pooled_greedy_majority_and_agreement() -> None:
    a = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 2.0]])
    b = np.array([[1.0, 0.0], [0.0, 0.0], [3.0, 0.0]])
    c = np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 1.0]])
    action, share = pooled_greedy([a, b, c])
    assert list(action) == [0, -1, 1]
    assert share[0] == pytest.approx(2 / 3) and share[2] == pytest.approx(2 / 3)


def test_carrytrack_map_reads_the_carrier_table(tmp_path: Path) -> None:
    from agents.carrytrack import rules

    d = tmp_path / "ct"
    d.mkdir()
    (d / "config.json").write_text(json.dumps({"options": {"far_from": 3}}))
    carrier = np.zeros((12, 5))
    for s in range(12):
        carrier[s, rules.N] = 1.0
    carrier[rules.sense(0, -1, 3), rules.LEAVE] = 5.0  # enemy right north of it: leave
    np.savez(d / "q_tables.npz", agent0_with_object=carrier, agent1_with_object=carrier,
             agent0_without_object=np.zeros((3456, 4)), agent1_without_object=np.zeros((3456, 4)))
    grid, agree, names = carrytrack_choices(d, reach=2)
    assert names[grid[1, 2]] == "leave"  # row 1 = one north, column 2 = same column
    assert names[grid[4, 4]] == "N" and agree[4, 4] == 1.0 and grid[2, 2] == -1
    assert write_policy_maps(d)[0].name == "carrytrack_map.png"


def test_plot_policy_cli_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plot", "policy", "--load", str(tmp_path / "missing")]) == 2
    assert main(["plot", "policy", "--load", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("rolesoccer plot: error:") for e in err)


def test_plot_thesis_prints_the_table(task_study: Path, tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    ct = tmp_path / "ct.json"
    ct.write_text("progress text\n" + json.dumps({"episodes": 10000, "wins": 9769}) + "\n")
    assert main(["plot", "thesis", "--task", str(task_study), "--carrytrack", str(ct)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("| claim | thesis | ours")
    assert "| carry-track: wins | 8,998 of 10,000 episodes | 9769 (n = 1) of 10000 |" in out
    assert "task 1 learned to >= 90 % of the oracle" in out
    assert main(["plot", "thesis", "--role", str(tmp_path)]) == 2


def test_plot_study_rebuilds_a_study_from_its_csvs(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """A study stopped hard (no study.json, one run short): figures over what was played."""
    root = tmp_path / "study"
    make_run(root / "learned" / "seed_1", "role", 120, lambda e: False, lambda e: e % 2 == 0,
             tables=True)
    make_run(root / "learned" / "seed_2", "role", 80, lambda e: False, lambda e: e % 4 == 0,
             tables=True)
    make_run(root / "random" / "seed_1", "role", 40, lambda e: False, lambda e: False,
             tables=False)
    assert main(["plot", "study", "--load", str(root), "--episodes", "120"]) == 0
    assert "(partial: some runs are short of their plan)" in capsys.readouterr().out
    study = json.loads((root / "study.json").read_text())
    assert study["design"] == "role" and study["partial"] is True
    assert study["figures"]["learned"]["goal_pct"]["values"] == [50.0, 25.0]
    assert study["figures"]["learned"]["episodes"]["values"] == [120.0, 80.0]
    assert study["episodes_total"] == 240
    assert (root / "curves.png").exists()
    assert main(["plot", "study", "--load", str(tmp_path / "nothing")]) == 2
