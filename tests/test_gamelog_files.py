"""Game logs and text logs: versions, names, directories, compression, messages, closing on
SIGTERM (server/logs/gamelog.py)."""

from __future__ import annotations

import gzip
import re
import signal
import socket
import time
from pathlib import Path

import pytest

from tests.rcglog import read_rcg, read_rcl
from tests.refharness import Match
from tests.serverproc import running_server


def logged_match(tmp_path: Path, **sp) -> Match:
    args = {"game_logging": True, "text_logging": True, "game_log_dir": str(tmp_path / "g"),
            "text_log_dir": str(tmp_path / "t"), **sp}
    return Match(2, 2, **args)


def play_a_goal(m: Match) -> None:
    m.trainer("(start)")
    m.step(1)
    m.mode("play_on")
    m.command("l", 2, "(say hello)")
    m.ball(50, 0, 2.5, 0)
    m.step(5)
    m.st.finalize("Game Over. Exiting...")
    m.close()


@pytest.mark.parametrize("version", [4, 5, 6])
def test_versions_and_dated_names(tmp_path: Path, version: int) -> None:
    m = logged_match(tmp_path, game_log_version=version)
    assert (tmp_path / "g" / "incomplete.rcg").exists()
    assert (tmp_path / "t" / "incomplete.rcl").exists()
    play_a_goal(m)
    rcg_files = list((tmp_path / "g").iterdir())
    rcl_files = list((tmp_path / "t").iterdir())
    assert len(rcg_files) == len(rcl_files) == 1
    assert re.fullmatch(r"\d{14}-A_1-vs-B_0\.rcg", rcg_files[0].name)
    assert rcl_files[0].name == rcg_files[0].name[:-4] + ".rcl"
    log = read_rcg(rcg_files[0])
    assert log.version == version
    assert log.server_param["game_log_version"] == str(version)
    assert len(log.player_types) == 18
    assert [p for _, p in log.playmodes] == ["kick_off_l", "play_on", "goal_l"]
    assert log.teams[-1][3:] == (1, 0)
    player = log.shows[-1].players[("l", 2)]
    assert player["focus_point"] is (version >= 6)  # (fp ..) from monitor v5 = RCG v6
    assert (player["capacity"] is not None) is (version >= 5)
    assert len(player["counts"]) == (12 if version >= 6 else 11)
    assert log.msgs[-1][2].startswith("(result ")
    rcl = read_rcl(rcl_files[0])
    assert (0, 0, "(referee kick_off_l)") in rcl
    assert any(t == "(referee goal_l_1)" for _, _, t in rcl)
    assert any(t == "Recv A_2: (say hello)" for _, _, t in rcl)
    assert rcl[0][2] == "Recv A_1: (init A (version 15) (goalie))"


def test_fixed_names_undated_and_compressed(tmp_path: Path) -> None:
    m = logged_match(tmp_path, game_log_fixed=True, game_log_fixed_name="final",
                     text_log_dated=False, game_log_compression=6, text_log_compression=1)
    play_a_goal(m)
    assert [p.name for p in (tmp_path / "g").iterdir()] == ["final.rcg.gz"]
    assert [p.name for p in (tmp_path / "t").iterdir()] == ["A_1-vs-B_0.rcl.gz"]
    raw = (tmp_path / "g" / "final.rcg.gz").read_bytes()
    assert gzip.decompress(raw).startswith(b"ULG6\n(server_param ")
    assert read_rcg(tmp_path / "g" / "final.rcg.gz").teams[-1][3:] == (1, 0)
    assert read_rcl(tmp_path / "t" / "A_1-vs-B_0.rcl.gz")


def test_record_messages_puts_referee_and_say_in_the_game_log(tmp_path: Path) -> None:
    m = logged_match(tmp_path, record_messages=True)
    play_a_goal(m)
    log = read_rcg(next((tmp_path / "g").iterdir()))
    texts = [t for _, _, t in log.msgs]
    assert "(referee goal_l_1)" in texts
    assert "((player A 2) hello)" in texts
    assert "Recv A_2: (say hello)" in texts  # log board (2) copies of received commands
    assert any(board == 2 for _, board, _ in log.msgs)


def test_without_logging_no_files(tmp_path: Path) -> None:
    m = Match(1, 1, game_log_dir=str(tmp_path), text_log_dir=str(tmp_path))
    m.step(3)
    m.st.finalize("Game Over. Exiting...")
    m.close()
    assert list(tmp_path.iterdir()) == []


def test_unsupported_game_log_version_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="game_log_version"):
        Match(1, 1, game_logging=True, game_log_version=3, game_log_dir=str(tmp_path))


def test_sigterm_closes_and_renames_the_logs(tmp_path: Path) -> None:
    args = [f"server::game_log_dir={tmp_path}", f"server::text_log_dir={tmp_path}",
            "server::game_logging=true", "server::text_logging=true"]
    with running_server(args, seed=2) as srv:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind(("127.0.0.1", 0))
        s.settimeout(5)
        s.sendto(b"(init Solo (version 15))\0", ("127.0.0.1", srv.port))
        _, addr = s.recvfrom(9000)
        t = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        t.bind(("127.0.0.1", 0))
        t.settimeout(5)
        t.sendto(b"(init (version 15))\0", ("127.0.0.1", srv.coach_port))
        _, taddr = t.recvfrom(9000)
        t.sendto(b"(change_mode play_on)\0", taddr)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:  # answer think phases until a few cycles are logged
            data, _ = s.recvfrom(9000)
            if data.startswith(b"(think)"):
                s.sendto(b"(dash 50)(done)\0", addr)
            if data.startswith(b"(sense_body 5 "):
                break
        srv.proc.send_signal(signal.SIGTERM)
        srv.proc.wait(10)
        out = srv.stop()
        s.close()
        t.close()
    assert "Server Killed. Exiting..." in out
    names = sorted(p.name for p in tmp_path.iterdir())
    assert len(names) == 2 and all(re.fullmatch(r"\d{14}-Solo_0-vs-null\.rc[gl]", n)
                                   for n in names), names
    log = read_rcg(tmp_path / names[0])
    assert log.shows and log.shows[-1].time >= 4
    assert log.teams[-1] == (log.shows[-1].time, "Solo", "null", 0, 0)
    assert log.msgs[-1][2].endswith("Solo_0-vs-null)")
    rcl = read_rcl(tmp_path / names[1])
    assert any(text == "Recv Solo_1: (dash 50)(done)" for _, _, text in rcl)
    assert any(text == "Recv Coach: (change_mode play_on)" for _, _, text in rcl)


def test_team_graphic_tiles_are_logged(tmp_path: Path) -> None:
    m = logged_match(tmp_path)
    sock, coach = m.connect_coach("l")
    rows = ['"8 8 1 1"', '". c None"'] + ['"........"'] * 8
    m.coach(coach, f"(team_graphic (3 1 {' '.join(rows)}))")
    m.st.finalize("Game Over. Exiting...")
    m.close()
    log = read_rcg(next((tmp_path / "g").iterdir()))
    tile = " ".join(rows)
    assert (0, 1, f"(team_graphic_l (3 1 {tile})") in log.msgs


def test_a_log_that_cannot_be_opened_stops_the_server(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(ValueError, match="can't open the log file"):
        Match(1, 1, game_logging=True, game_log_dir=str(blocker / "logs"))


def test_coach_inits_and_commands_are_in_the_text_log(tmp_path: Path) -> None:
    m = logged_match(tmp_path)
    trainer = m.endpoint()
    m.st._on_trainer_port(b"(init (version 15))\0", trainer.getsockname())
    m.st._client_message(m.st.trainer, b"(eye on)\0")
    sock, coach = m.connect_coach("r")
    m.coach(coach, "(team_names)")
    m.st.finalize("Game Over. Exiting...")
    m.close()
    rcl = [t for _, _, t in read_rcl(next((tmp_path / "t").iterdir()))]
    assert "Recv Coach: (init (version 15))" in rcl
    assert "Recv Coach: (eye on)" in rcl
    assert "Recv B_Coach: (init B (version 19))" in rcl
    assert "Recv B_Coach: (team_names)" in rcl
