"""A whole 6,000-cycle synch-mode match between two scripted teams (separate processes).

The server runs with auto_mode: it kicks off by itself, calls half time at 3000, time_over at
6000, and exits game_over_wait cycles later.  The RCG and RCL it wrote must parse and agree
with what the clients heard (every referee message, the score).  Teams have a goalie and three
field players each to keep the test quick (the full 11 v 11 match is bench/match_bench.py).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

from tests.rcglog import read_rcg, read_rcl
from tests.serverproc import ROOT, running_server

PLAYERS = 4


def test_full_match_through_both_halves_and_time_over(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    args = ["server::synch_mode=true", "server::auto_mode=true", "server::connect_wait=20",
            "server::kick_off_wait=10", "server::game_over_wait=10", "server::nr_extra_halfs=0",
            "server::penalty_shoot_outs=false", f"server::game_log_dir={logs}",
            f"server::text_log_dir={logs}", "server::keepaway_logging=false"]
    with running_server(args, seed=11, reference=False) as srv:
        teams = [subprocess.Popen([sys.executable, str(ROOT / "tests" / "scripted_team.py"),
                                   str(srv.port), name, str(PLAYERS), str(tmp_path / f"{name}.json"),
                                   "--idle", "2"], cwd=ROOT)
                 for name in ("Lions", "Tigers")]
        try:
            rc = srv.proc.wait(timeout=300)
        finally:
            for t in teams:
                try:
                    t.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    t.kill()
                    t.wait()
        output = srv.stop()
    assert rc == 0, output
    assert "Game Over. Exiting..." in output
    seen = {n: json.loads((tmp_path / f"{n}.json").read_text()) for n in ("Lions", "Tigers")}
    # the team whose first player connected first is the left one
    left, right = sorted(seen, key=lambda n: seen[n]["side"])
    assert (seen[left]["side"], seen[right]["side"]) == ("l", "r")
    assert seen[left]["heard"] == seen[right]["heard"]
    score = seen[left]["score"]
    assert seen[right]["score"] == score
    assert min(s["thinks"] for s in seen.values()) >= 6000

    # rcssserver's names: <date>-Lions_SL-vs-Tigers_SR.rcg / .rcl
    rcg_files = list(logs.glob("*.rcg"))
    rcl_files = list(logs.glob("*.rcl"))
    assert len(rcg_files) == len(rcl_files) == 1
    name = rcg_files[0].name
    m = re.fullmatch(rf"\d{{14}}-{left}_(\d+)-vs-{right}_(\d+)\.rcg", name)
    assert m, name
    assert [int(m.group(1)), int(m.group(2))] == score
    assert rcl_files[0].name == name[:-4] + ".rcl"

    rcg = read_rcg(rcg_files[0])
    assert rcg.version == 6
    assert rcg.playmodes[0] == (1, "kick_off_l")
    # second half, kick-off by the right team: a new play mode at 3001, unless a left goal just
    # before half time had already put the game in kick_off_r (seen: goal_l at 2963, then
    # kick_off_r from 2964 to 3043)
    at_half = [mode for t, mode in rcg.playmodes if t <= 3001][-1]
    assert at_half == "kick_off_r", [pm for pm in rcg.playmodes if 2900 <= pm[0] <= 3100]
    assert rcg.playmodes[-1] == (6000, "time_over")
    times = [s.time for s in rcg.shows]
    assert times == sorted(times) and times[0] == 1 and times[-1] == 6000
    assert 3000 not in times  # half time: before_kick_off cycles are not logged
    assert rcg.teams[-1] == (6000, left, right, score[0], score[1])
    assert rcg.msgs[-1][2] == f"(result {name[:12]} {left}_{score[0]}-vs-{right}_{score[1]})"
    # the log's play modes are those the players heard, less the ones no logged cycle showed
    # (a mode that changed again within its own step, before_kick_off)
    heard_modes = iter(re.sub(r"^goal_([lr])_\d+$", r"goal_\1", msg)
                       for _, msg in seen[left]["heard"])
    assert all(any(h == mode for h in heard_modes) for _, mode in rcg.playmodes)
    goals_logged = sum(1 for _, mode in rcg.playmodes if mode in ("goal_l", "goal_r"))
    assert goals_logged == sum(score)

    rcl = read_rcl(rcl_files[0])
    referee = [[t, text[9:-1]] for t, _, text in rcl if text.startswith("(referee ")]
    assert referee == seen[left]["heard"]
    recv = [text for _, _, text in rcl if text.startswith(f"Recv {left}_1: ")]
    assert recv[0] == f"Recv {left}_1: (init {left} (version 19) (goalie))"
    assert len(recv) >= 6000
