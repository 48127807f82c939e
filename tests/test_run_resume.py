"""Checkpoints and ``--resume`` of ``train passing`` (issue 16).

The claim: a seeded run stopped (here by SIGTERM, in the middle of its second segment) and
resumed ends with bit-identical Q-tables and the same episodes as a run that never stopped.
And bad input for ``--resume`` (no folder, no checkpoint, another design or option, another
rolesoccer version, a missing, damaged or corrupt checkpoint) is one line, exit status 2, with
nothing in the folder changed.
"""

from __future__ import annotations

import argparse
import json
import shutil
import signal
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coach import checkpoint
from coach.cli import main
from coach.experiments import passing
from tests.agents_harness import RCSS, needs_server
from tests.runproc import Runner, needs_proc

# Resumed from episode 3, the run plays two more segments: the case that once parted from the
# unbroken run (the see at an episode's first cycle came or not with the connection's phase;
# SoccerAgent.hold_view now makes it come in every run).
SEED, TOTAL, EVERY = 5, 9, 3


def _train(out: Path, *extra: str) -> int:
    return main(["train", "passing", "--episodes", str(TOTAL), "--checkpoint-every", str(EVERY),
                 "--seed", str(SEED), "--out", str(out), "--no-progress", *extra])


def _tables(out: Path) -> dict[str, bytes]:
    got = {}
    for u in (1, 2):
        with np.load(out / f"attacker{u}_q.npz") as q:
            for k in ("without_ball", "with_ball"):
                assert q[k].dtype == np.float64
                got[f"attacker{u}/{k}"] = q[k].tobytes()
    return got


@needs_server
@needs_proc
@pytest.mark.skipif(bool(RCSS), reason="rcssserver cannot be seeded")
def test_a_stopped_and_resumed_run_ends_as_an_unbroken_one(tmp_path: Path) -> None:
    unbroken = tmp_path / "unbroken"
    assert _train(unbroken) == 0
    broken = tmp_path / "broken"
    r = Runner(["train", "passing", "--episodes", str(TOTAL), "--checkpoint-every", str(EVERY),
                "--seed", str(SEED), "--out", str(broken), "--no-progress"], tmp_path / "r")
    try:
        # stop it inside the second segment: as soon as the checkpoint of episode 3 is there
        # (waiting for episode 4 as well left too little room: with the faster clients a quiet
        # machine once played on to 6 before the SIGTERM took effect)
        ckpt = broken / "checkpoints" / f"ckpt-{EVERY:07d}"
        deadline = time.monotonic() + 120
        while not ckpt.exists():
            assert r.proc.poll() is None and time.monotonic() < deadline, r.stderr()
            time.sleep(0.005)
        r.signal(signal.SIGTERM)
        assert r.wait(60) == 143
    finally:
        r.cleanup()
    stopped = json.loads((broken / "summary.json").read_text())
    assert stopped["interrupted"] is True and EVERY <= stopped["episodes"] < TOTAL
    assert _tables(broken) != _tables(unbroken)  # it did stop half-way
    assert main(["train", "passing", "--resume", str(broken), "--no-progress"]) == 0
    assert _tables(broken) == _tables(unbroken)
    for name in ["trainer_episodes.csv", "attacker1_episodes.csv", "attacker2_episodes.csv",
                 "attacker1_decisions.csv", "attacker2_decisions.csv"]:
        assert (broken / name).read_text() == (unbroken / name).read_text(), name
    a = json.loads((unbroken / "summary.json").read_text())
    b = json.loads((broken / "summary.json").read_text())
    for key in ("episodes", "outcomes", "cycles", "passes_per_episode", "mean_return"):
        assert a[key] == b[key], key
    assert b["interrupted"] is False and b["resumed_from"] == EVERY
    assert sorted(p.name for p in (broken / "checkpoints").iterdir()) == [f"ckpt-{TOTAL:07d}"]


# ---------------------------------------------------------------------------- bad input
def _fake_run(out: Path, design: str = "role", done: int = 3) -> None:
    """A run folder with a real checkpoint of ``done`` episodes, made without processes."""
    parser = argparse.ArgumentParser()
    passing.add_train_arguments(parser)
    args = parser.parse_args(["--design", design, "--episodes", "10", "--checkpoint-every",
                              "3", "--seed", "2", "--out", str(out)])
    out.mkdir(parents=True)
    plan = checkpoint.Plan(args, out, learn=True)
    for name in checkpoint.table_files(design):
        np.savez(out / name, **({"without_ball": np.ones((4096, 2)), "with_ball": np.ones((16, 3))}
                                if design == "role" else {"task1": np.ones((64, 2))}))
    for name in checkpoint.state_files():
        (out / name).write_text(json.dumps({"design": design, "episode": done}) + "\n")
    (out / "trainer_episodes.csv").write_text(
        "episode,kind,outcome,length\n" + "".join(f"{e},role,goal,9\n" for e in range(1, done + 1)))
    plan.commit(checkpoint.Segment(0, done, None, 2), 1.0, {})


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file's bytes, but the (empty) lock file a run may leave behind."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != ".lock"}


def _resume_fails(out: Path, capsys, *extra: str) -> str:
    before = _snapshot(out) if out.exists() else None
    assert main(["train", "passing", "--resume", str(out), "--no-progress", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("rolesoccer train: error: --resume"), err
    if before is not None:
        assert _snapshot(out) == before  # nothing overwritten
    return err[0]


def test_resume_refuses_bad_folders_in_one_line(tmp_path: Path, capsys) -> None:
    assert "no such directory" in _resume_fails(tmp_path / "nothere", capsys)
    plain = tmp_path / "plain"
    plain.mkdir()
    (plain / "q_tables.npz").write_bytes(b"not a passing run")
    assert "no checkpoint" in _resume_fails(plain, capsys)
    run = tmp_path / "run"
    _fake_run(run)
    assert "--design role, not task" in _resume_fails(run, capsys, "--design", "task")
    assert "--seed 2, not 7" in _resume_fails(run, capsys, "--seed", "7")
    assert "3 episodes done" in _resume_fails(run, capsys, "--episodes", "2")
    assert "differs" in _resume_fails(run, capsys, "--out", str(tmp_path / "elsewhere"))


@pytest.mark.parametrize("damage", ["version", "format", "manifest", "missing", "truncated",
                                    "experiment", "edited"])
def test_resume_refuses_a_checkpoint_of_another_version_or_damaged(tmp_path: Path, capsys,
                                                                  damage: str) -> None:
    run = tmp_path / "run"
    _fake_run(run)
    ck = run / "checkpoints" / "ckpt-0000003"
    manifest = json.loads((ck / "checkpoint.json").read_text())
    if damage == "version":
        manifest["rolesoccer"] = "0.0.1"
    elif damage == "format":
        manifest["format"] = checkpoint.FORMAT + 1
    elif damage == "experiment":
        manifest["experiment"] = "carrytrack"
    elif damage == "edited":  # valid JSON, but not what was written
        manifest["episodes_done"] = 9
    if damage in ("version", "format", "experiment", "edited"):
        (ck / "checkpoint.json").write_text(json.dumps(manifest))
    elif damage == "manifest":
        (ck / "checkpoint.json").write_text('{"format": 1, "files": ')
    elif damage == "missing":
        (ck / "attacker2_state.json").unlink()
    elif damage == "truncated":
        data = (ck / "attacker1_q.npz").read_bytes()
        (ck / "attacker1_q.npz").write_bytes(data[: len(data) // 2])
    msg = _resume_fails(run, capsys)
    assert {"version": "rolesoccer 0.0.1", "format": "format 2", "manifest": "corrupt",
            "missing": "missing attacker2_state.json", "truncated": "corrupt",
            "experiment": "not of passing", "edited": "corrupt"}[damage] in msg


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(which=st.integers(0, 50), offset=st.integers(0, 10**6), flip=st.integers(1, 255))
def test_any_flipped_byte_in_a_checkpoint_is_refused(tmp_path_factory, capsys, which: int,
                                                     offset: int, flip: int) -> None:
    """Any change to a file the manifest lists is refused (the manifest's own check is
    ``edited`` above: a flip there may leave equal JSON, e.g. ``1.0`` -> ``1e0``)."""
    run = tmp_path_factory.mktemp("flip") / "run"
    _fake_run(run)
    files = sorted(p for p in (run / "checkpoints" / "ckpt-0000003").iterdir()
                   if p.name != "checkpoint.json")
    target = files[which % len(files)]
    data = bytearray(target.read_bytes())
    data[offset % len(data)] ^= flip
    target.write_bytes(bytes(data))
    assert "does not match its checksum" in _resume_fails(run, capsys)


def test_resume_skips_a_half_written_checkpoint(tmp_path: Path) -> None:
    """A ``.tmp`` folder (a run killed while writing a checkpoint) is never taken."""
    run = tmp_path / "run"
    _fake_run(run)
    half = run / "checkpoints" / "ckpt-0000006.tmp"
    half.mkdir()
    (half / "checkpoint.json").write_text("{")
    assert checkpoint.latest(run).episodes == 3


def test_resume_of_a_finished_run_changes_nothing(tmp_path: Path, capsys) -> None:
    run = tmp_path / "run"
    _fake_run(run, done=3)
    shutil.copy(run / "trainer_episodes.csv", tmp_path / "before.csv")
    before = _snapshot(run)
    assert main(["train", "passing", "--resume", str(run), "--episodes", "3",
                 "--no-progress"]) == 0
    assert "done already" in capsys.readouterr().out
    assert _snapshot(run) == before


def test_a_fresh_run_does_not_delete_a_stopped_runs_checkpoints(tmp_path: Path, capsys) -> None:
    run = tmp_path / "run"
    _fake_run(run, done=3)  # 3 of 10 episodes
    before = _snapshot(run)
    assert main(["train", "passing", "--episodes", "4", "--out", str(run), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "stopped at episode 3 of 10" in err[0] and "--resume" in err[0]
    assert _snapshot(run) == before
