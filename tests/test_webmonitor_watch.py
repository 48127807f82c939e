"""The experiments' hooks: ``train passing --watch`` runs ``rolesoccer monitor`` on the
experiment's server, and with ``GAME_LOG_ARGS`` (what ``make demo`` passes) the server writes
the game log whose episode ``episode_command`` replays."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from coach.monitor.logfile import read_log
from coach.monitor.replay import GAME_LOG_ARGS, episode_command
from tests.serverproc import ROOT


def test_train_passing_watch_and_the_replay_command(tmp_path: Path) -> None:
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "coach.cli", "train", "passing", "--episodes", "3",
                        "--out", str(out), "--no-progress", "--server-args", GAME_LOG_ARGS,
                        "--watch", "127.0.0.1:0"], cwd=ROOT, capture_output=True, text=True,
                       timeout=240)
    assert r.returncode == 0, r.stderr
    assert re.search(r"watch the run at http://127\.0\.0\.1:\d+/", r.stderr)
    monitor = (out / "logs" / "monitor.log").read_text()
    assert "connected to 127.0.0.1:" in monitor and "Traceback" not in monitor
    log = read_log(out / "logs" / "episodes.rcg.gz")
    assert log.stopped is None and len(log.frames) > 10
    command = episode_command(out)
    assert command is not None
    m = re.fullmatch(r"rolesoccer replay (\S+) --start (\d+)  # episode (\d+) \((\w+)\)", command)
    assert m and Path(m.group(1)) == out / "logs" / "episodes.rcg.gz"
    assert log.times[0] <= int(m.group(2)) <= log.times[-1]
    assert episode_command(tmp_path) is None  # no log, no command
