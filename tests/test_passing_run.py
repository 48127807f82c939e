"""End to end: ``rolesoccer train/eval passing`` with real processes over 127.0.0.1.

Server, trainer, goalie and two attackers run as separate processes on free ports. Checks: a
20-episode role-design run and a task-design run finish and write every file; the same seed
gives the same episode outcomes (rolesoccer-server is seeded; rcssserver is not, so that test
needs our server); ``eval`` plays greedily from saved tables without changing them.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from coach.cli import main
from tests.agents_harness import RCSS, needs_server

pytestmark = needs_server


def _server_args() -> list[str]:
    return ["--server-cmd", RCSS] if RCSS else []


def _train(out: Path, design: str, episodes: int, seed: int = 3, *extra: str) -> int:
    return main(["train", "passing", "--design", design, "--episodes", str(episodes),
                 "--seed", str(seed), "--out", str(out), "--no-progress", *_server_args(),
                 *extra])


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_role_design_run_writes_every_file(tmp_path: Path) -> None:
    out = tmp_path / "role"
    assert _train(out, "role", 20) == 0
    trainer = _rows(out / "trainer_episodes.csv")
    assert [int(r["episode"]) for r in trainer] == list(range(1, 21))
    assert {r["outcome"] for r in trainer} <= {"goal", "catch", "out", "time"}
    for u in (1, 2):
        eps = _rows(out / f"attacker{u}_episodes.csv")
        assert len(eps) == 20 and all(int(r["decisions"]) >= 1 for r in eps)
        with np.load(out / f"attacker{u}_q.npz") as q:
            assert q["without_ball"].shape == (4096, 2) and q["with_ball"].shape == (16, 3)
            assert np.abs(q["without_ball"]).sum() > 0  # it learned something
        dec = _rows(out / f"attacker{u}_decisions.csv")
        assert {r["action"] for r in dec} <= {"captureBall", "runToOpen", "pass", "shoot",
                                               "dribble"}
    summary = json.loads((out / "summary.json").read_text())
    assert summary["episodes"] == 20
    assert sum(summary["outcomes"].values()) == 20
    assert abs(summary["goal_pct"] + summary["catch_pct"] + summary["out_pct"]
               + summary["time_pct"] - 100.0) < 1e-6
    assert summary["coordination"] is None or 0.0 <= summary["coordination"] <= 1.0
    assert (out / "outcomes.png").stat().st_size > 1000
    assert (out / "returns.png").stat().st_size > 1000


def test_task_design_run_alternates_tasks(tmp_path: Path) -> None:
    out = tmp_path / "task"
    assert _train(out, "task", 12) == 0
    trainer = _rows(out / "trainer_episodes.csv")
    assert [r["kind"] for r in trainer] == ["t1", "t2"] * 6
    assert all(r["outcome"] in {"capture", "time", "goal", "catch", "out"} for r in trainer)
    for u in (1, 2):
        with np.load(out / f"attacker{u}_q_t1.npz") as q:
            assert q["task1"].shape == (64, 2)
        with np.load(out / f"attacker{u}_q_t2.npz") as q:
            assert q["task2"].shape == (256, 3)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["t1"]["episodes"] == 6 and summary["t2"]["episodes"] == 6


@pytest.mark.skipif(bool(RCSS), reason="rcssserver cannot be seeded")
def test_same_seed_same_outcomes(tmp_path: Path) -> None:
    """Noise on: the server restarts its stream and the players' see counts at the first
    kick-off, and draws nothing at visual ticks that send nothing, so two seeded runs repeat
    whatever the processes' start-up timing."""
    runs = []
    for k in range(2):
        out = tmp_path / f"r{k}"
        assert _train(out, "role", 10, 11) == 0
        runs.append([(r["outcome"], r["length"]) for r in _rows(out / "trainer_episodes.csv")])
    assert runs[0] == runs[1]


def test_eval_plays_greedily_from_saved_tables(tmp_path: Path) -> None:
    out = tmp_path / "train"
    assert _train(out, "role", 6) == 0
    with np.load(out / "attacker1_q.npz") as q:
        before = q["without_ball"].copy()
    ev = tmp_path / "eval"
    assert main(["eval", "passing", "--design", "role", "--episodes", "5", "--load", str(out),
                 "--out", str(ev), "--no-progress", *_server_args()]) == 0
    assert len(_rows(ev / "trainer_episodes.csv")) == 5
    with np.load(ev / "attacker1_q.npz") as q:
        assert np.array_equal(q["without_ball"], before)
    assert json.loads((ev / "summary.json").read_text())["learn"] is False


def test_bad_options_are_one_line_exit_2(tmp_path: Path, capsys) -> None:
    assert main(["train", "passing", "--episodes", "0", "--out", str(tmp_path)]) == 2
    assert main(["train", "passing", "--server-cmd", "/no/such/server", "--out",
                 str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("rolesoccer train") for line in err)


def test_ctrl_c_leaves_complete_files(tmp_path: Path) -> None:
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "int"
    proc = subprocess.Popen([sys.executable, "-m", "coach.cli", "train", "passing", "--episodes",
                             "5000", "--seed", "2", "--out", str(out), "--no-progress",
                             *_server_args()], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            p = out / "trainer_episodes.csv"
            if p.exists() and len(p.read_text().splitlines()) > 4:
                break
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True and 4 <= summary["episodes"] < 5000
    for u in (1, 2):
        with np.load(out / f"attacker{u}_q.npz") as q:
            assert q["with_ball"].shape == (16, 3)
        rows = _rows(out / f"attacker{u}_episodes.csv")
        assert all(r["return"] not in (None, "") for r in rows)


def test_a_relative_out_directory_works(tmp_path: Path, monkeypatch) -> None:
    """``--out runs/x`` as a user types it (the clients run in their log folder)."""
    monkeypatch.chdir(tmp_path)
    assert _train(Path("runs") / "rel", "role", 3) == 0
    assert len(_rows(tmp_path / "runs" / "rel" / "trainer_episodes.csv")) == 3


def test_a_port_taken_while_the_server_starts_gives_three_fresh_ones(tmp_path: Path,
                                                                     monkeypatch) -> None:
    """Another process binds the player port chosen for the server before the server does
    (what an ephemeral port of anything on the machine can do): the server exits with
    'Address already in use', and the run starts it again on fresh ports and finishes."""
    import socket

    from coach.experiments import passing

    if RCSS:
        pytest.skip("the retry reads rolesoccer-server's own message")
    held = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    held.bind(("127.0.0.1", 0))
    real = passing.free_udp_ports
    calls: list[list[int]] = []

    def first_taken(n: int) -> list[int]:
        ports = real(n)
        if not calls:
            ports[0] = held.getsockname()[1]
        calls.append(ports)
        return ports

    monkeypatch.setattr(passing, "free_udp_ports", first_taken)
    try:
        assert _train(tmp_path / "run", "role", 2) == 0
    finally:
        held.close()
    assert len(calls) == 2 and calls[1][0] != calls[0][0]
    assert len(_rows(tmp_path / "run" / "trainer_episodes.csv")) == 2


def test_the_clients_start_beside_the_server_and_connect_once_it_is_ready(tmp_path: Path) -> None:
    """The clients load their imports and kernels while the server loads its own: a server
    command that starts only once the first attacker's process exists (its log file, which
    the runner opens when it starts it) would wait for ever if the runner still waited for
    the server before starting the clients. They connect only after the runner's
    ``server.ready``, written once the server holds its three ports."""
    import sys
    import textwrap

    if RCSS:
        pytest.skip("the wrapper starts rolesoccer-server")
    wrapper = tmp_path / "late-server"
    wrapper.write_text(textwrap.dedent(f"""\
        #!{sys.executable}
        import os, sys, time
        # the runner starts the server in its log folder, the clients' logs beside it
        end = time.monotonic() + 30
        while not os.path.exists("attacker1.log"):
            if time.monotonic() > end:
                sys.exit("late-server: no attacker was started beside the server")
            time.sleep(0.02)
        os.execv(sys.executable, [sys.executable, "-m", "server", *sys.argv[1:]])
        """))
    wrapper.chmod(0o755)
    out = tmp_path / "run"
    assert _train(out, "role", 2, 3, "--server-cmd", str(wrapper)) == 0
    assert len(_rows(out / "trainer_episodes.csv")) == 2
    ports = (out / "logs" / "server.ready").read_text().split()
    assert len(ports) == 3 and all(p.isdigit() for p in ports)
    ready = (out / "logs" / "server.ready").stat().st_mtime
    assert ready <= (out / "logs" / "attacker1.ready").stat().st_mtime
