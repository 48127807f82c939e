"""Every way a run is stopped leaves complete files and no process behind (issue 16).

Real process trees: ``rolesoccer train passing`` starts a server and four clients over UDP on
127.0.0.1. Each signal a tool may send (SIGINT: a terminal; SIGTERM: timeout, systemd, Slurm,
Docker; SIGHUP: a closed terminal), to the runner's PID or to its process group, must stop all
six processes within seconds, with the Q-tables, the trainer's CSV, the summary
(``interrupted: true``) and the plots written and the exit status 128 + the signal. A SIGKILLed
runner's children must go too. The same for ``train carrytrack``, ``eval passing`` and ``demo``.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from agents.passing import states
from coach import runctl
from coach.cli import main
from tests.agents_harness import RCSS, needs_server
from tests.runproc import Runner, alive, needs_proc, rows

pytestmark = [needs_server, needs_proc,
              pytest.mark.skipif(bool(RCSS), reason="our runner and server, not rcssserver's")]

LONG = ["--episodes", "5000", "--no-progress"]


def _assert_complete(out: Path, design: str = "role") -> dict:
    """The files a stopped run must leave, each readable and consistent with the others."""
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True
    n = summary["episodes"]
    trainer = rows(out / "trainer_episodes.csv")
    assert 1 <= n == len(trainer) < 5000
    assert [int(r["episode"]) for r in trainer] == list(range(1, n + 1))
    names = ["q"] if design == "role" else ["q_t1", "q_t2"]
    for u in (1, 2):
        for name in names:
            with np.load(out / f"attacker{u}_{name}.npz") as q:
                assert all(np.isfinite(q[k]).all() for k in q.files if not k.startswith("meta"))
        att = rows(out / f"attacker{u}_episodes.csv")
        assert all(r["return"] not in (None, "") for r in att)
    for png in ("outcomes.png", "returns.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"
    return summary


@pytest.mark.parametrize("group", [False, True], ids=["pid", "group"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP],
                         ids=["INT", "TERM", "HUP"])
def test_a_signal_stops_every_process_and_leaves_complete_files(tmp_path: Path, sig: int,
                                                                group: bool, capsys) -> None:
    out = tmp_path / "run"
    r = Runner(["train", "passing", "--seed", "4", "--out", str(out), *LONG], tmp_path)
    try:
        r.wait_for_rows(out / "trainer_episodes.csv", 1)
        assert len(r.children) == 5  # server, two attackers, goalie, trainer
        if sig == signal.SIGTERM and not group:
            _second_run_refuses(out, r, capsys)
        sent = r.signal(sig, group)
        status = r.wait(30)
        stopped = time.monotonic() - sent
        left = r.wait_children_gone(5.0)
    finally:
        r.cleanup()
    assert status == 128 + sig, r.stderr()
    assert stopped < 20 and left == []
    _assert_complete(out)
    for name in ("attacker1", "attacker2", "goalie", "trainer"):
        assert "stopped by SIGTERM" in (out / "logs" / f"{name}.log").read_text()
    assert "--resume" in r.stderr()
    with runctl.lock_out(out):  # the lock went with the run
        pass


def test_a_sigkilled_runner_takes_its_children_with_it(tmp_path: Path) -> None:
    out = tmp_path / "run"
    r = Runner(["train", "passing", "--seed", "4", "--out", str(out), *LONG], tmp_path)
    try:
        r.wait_for_rows(out / "trainer_episodes.csv", 2)
        assert len(r.children) == 5
        r.signal(signal.SIGKILL)
        r.wait(10)
        left = r.wait_children_gone(5.0)
    finally:
        r.cleanup()
    assert left == []
    # the kernel sent each child SIGTERM (PR_SET_PDEATHSIG): the learners still wrote out
    for u in (1, 2):
        with np.load(out / f"attacker{u}_q.npz") as q:
            assert q["without_ball"].shape == (states.N_WITHOUT_BALL, 2)
        assert "stopped by SIGTERM" in (out / "logs" / f"attacker{u}.log").read_text(), \
            _logs(out / "logs")
    assert len(rows(out / "trainer_episodes.csv")) >= 2


def _logs(folder: Path) -> str:
    """Every process's log, its last lines: a rare failure here (an attacker's log empty, its
    tables written; seen once in a fresh clone) says then what each process saw."""
    return "\n".join(f"{p.name}: {p.read_text(errors='replace')[-600:]!r}"
                      for p in sorted(folder.glob("*.log")))


def test_eval_passing_stops_on_sigterm(tmp_path: Path) -> None:
    tables = tmp_path / "tables"
    tables.mkdir()
    for u in (1, 2):
        np.savez(tables / f"attacker{u}_q.npz", without_ball=np.zeros((states.N_WITHOUT_BALL, 2)),
                 with_ball=np.zeros((states.N_WITH_BALL, 3)))
    out = tmp_path / "eval"
    r = Runner(["eval", "passing", "--load", str(tables), "--out", str(out), *LONG], tmp_path)
    try:
        r.wait_for_rows(out / "trainer_episodes.csv", 1)
        r.signal(signal.SIGTERM)
        status = r.wait(30)
        left = r.wait_children_gone(5.0)
    finally:
        r.cleanup()
    assert status == 143 and left == []
    assert _assert_complete(out)["learn"] is False


def test_demo_stops_on_sigterm_and_still_writes_its_report(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    r = Runner(["demo", "--out", str(out), "--carrytrack-episodes", "200",
                "--carrytrack-seeds", "1", "--passing-seeds", "1", "--baseline-episodes", "0",
                "--role-episodes", "5000"], tmp_path)
    run = out / "passing-role" / "learned" / "seed_1"  # the demo's passing runs are studies
    try:
        r.wait_for_rows(run / "trainer_episodes.csv", 1)
        r.signal(signal.SIGTERM)
        status = r.wait(30)
        left = r.wait_children_gone(5.0)
    finally:
        r.cleanup()
    assert status == 143 and left == []
    assert json.loads((out / "carrytrack" / "summary.json").read_text())["episodes"] == 200
    _assert_complete(run)
    assert not (out / "passing-task").exists()  # the rest was skipped
    assert "role design" in (out / "report.md").read_text()


@pytest.mark.parametrize("sig,group", [(signal.SIGTERM, False), (signal.SIGHUP, True)],
                         ids=["TERM", "HUP-group"])  # SIGINT: test_carrytrack_cli
def test_carrytrack_stops_on_a_signal_with_its_files(tmp_path: Path, sig: int,
                                                     group: bool) -> None:
    out = tmp_path / "ct"
    proc = subprocess.Popen([sys.executable, "-m", "coach.cli", "train", "carrytrack",
                             "--episodes", "5000000", "--out", str(out), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        seen = b""
        while b"seed 0 [" not in seen:  # the progress bar: training has begun
            byte = proc.stderr.read(1)
            assert byte, "the run ended before training began"
            seen += byte
        time.sleep(0.2)
        if group:
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
        stdout, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 128 + sig
    summary = json.loads(stdout.decode().strip().splitlines()[-1])
    assert summary["interrupted"] is True and 0 < summary["episodes"] < 5_000_000
    assert len((out / "episodes.csv").read_text().splitlines()) == summary["episodes"] + 1
    with np.load(out / "q_tables.npz") as q:
        assert np.abs(q["agent0_without_object"]).sum() > 0


def _second_run_refuses(out: Path, r: Runner, capsys) -> None:
    """While a run writes to ``out``, a second one (fresh or ``--resume``) refuses to start
    and changes nothing; the first goes on."""
    before = (out / "trainer_episodes.csv").read_text()
    assert main(["train", "passing", "--episodes", "3", "--out", str(out), "--no-progress"]) == 2
    assert main(["train", "passing", "--resume", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all("another run" in line and str(r.pid) in line for line in err)
    assert (out / "trainer_episodes.csv").read_text().startswith(before)
    assert r.proc.poll() is None


def test_carrytrack_and_demo_refuse_a_locked_out(tmp_path: Path, capsys) -> None:
    out = tmp_path / "busy"
    out.mkdir()
    with runctl.lock_out(out):
        assert main(["train", "carrytrack", "--episodes", "10", "--out", str(out)]) == 2
        assert main(["demo", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(f"pid {os.getpid()}" in line for line in err)
    assert not (out / "carrytrack").exists()


# ---------------------------------------------------------------------------- the pieces
def test_the_guard_sends_sigterm_when_the_parent_dies(tmp_path: Path) -> None:
    """``coach.runctl``'s guard: a command whose parent is SIGKILLed gets SIGTERM at once."""
    ready, marker = tmp_path / "ready", tmp_path / "got-term"
    child = ("import signal, sys, time, pathlib\n"
             f"p = pathlib.Path({str(marker)!r})\n"
             "signal.signal(signal.SIGTERM, lambda *a: (p.write_text('TERM'), sys.exit(0)))\n"
             f"pathlib.Path({str(ready)!r}).write_text('')\n"
             "time.sleep(60)\n")
    parent = ("import subprocess, sys, time\n"
              "from coach import runctl\n"
              f"c = subprocess.Popen(runctl.guarded([sys.executable, '-c', {child!r}]))\n"
              "print(c.pid, flush=True)\n"
              "time.sleep(60)\n")
    proc = subprocess.Popen([sys.executable, "-c", parent], stdout=subprocess.PIPE, text=True)
    pid = 0
    try:
        pid = int(proc.stdout.readline())
        deadline = time.monotonic() + 30
        while not ready.exists():
            assert time.monotonic() < deadline and alive(pid)
            time.sleep(0.01)
        proc.kill()
        proc.wait()
        killed = time.monotonic()
        while alive(pid) and time.monotonic() < killed + 5:
            time.sleep(0.01)
        assert not alive(pid)
        assert marker.read_text() == "TERM"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if pid and alive(pid):
            os.kill(pid, signal.SIGKILL)


def test_a_client_exits_when_its_parent_is_gone(tmp_path: Path) -> None:
    """The clients' own watchdog (systems without prctl): ``--parent-pid`` names a process
    that is not the parent, so the client stops at its first look (status 128 + SIGHUP)."""
    t0 = time.monotonic()
    proc = subprocess.run([sys.executable, "-m", "agents.goalie", "--port", "9", "--connect-wait",
                           "60", "--parent-pid", "1"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 129, proc.stderr
    assert "gone" in proc.stderr and time.monotonic() - t0 < 30


def test_stop_signals_defer_a_signal_to_check_and_nest() -> None:
    with runctl.StopSignals() as outer:
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.05)  # the handler ran and only recorded it
        assert outer.requested
        with runctl.StopSignals() as inner:  # starts with the pending stop
            with pytest.raises(runctl.Stopped) as stopped:
                inner.check()
        assert stopped.value.status == 143
    with runctl.StopSignals() as outer:
        with runctl.StopSignals():
            os.kill(os.getpid(), signal.SIGHUP)
            time.sleep(0.05)
        assert outer.signum == signal.SIGHUP  # passed out on exit
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    assert runctl.exit_status(KeyboardInterrupt()) == 130
