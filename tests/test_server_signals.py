"""SIGINT, SIGTERM and SIGHUP all end the game as rcssserver's one handler does: logs closed and
renamed, "Server Killed. Exiting..." and the Game Results block on stdout. A second signal
during the shutdown never leaves a broken log."""

from __future__ import annotations

import re
import signal
import socket
import time
from pathlib import Path

import pytest

from tests.rcglog import read_rcg, read_rcl
from tests.serverproc import running_server


def _play_a_few_cycles(srv) -> None:
    """A v15 player and a trainer that starts play_on; answer think phases up to cycle 5."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    t = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        for sock in (s, t):
            sock.bind(("127.0.0.1", 0))
            sock.settimeout(5)
        s.sendto(b"(init Solo (version 15))\0", ("127.0.0.1", srv.port))
        _, addr = s.recvfrom(9000)
        t.sendto(b"(init (version 15))\0", ("127.0.0.1", srv.coach_port))
        _, taddr = t.recvfrom(9000)
        t.sendto(b"(change_mode play_on)\0", taddr)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            data, _ = s.recvfrom(9000)
            if data.startswith(b"(think)"):
                s.sendto(b"(dash 50)(done)\0", addr)
            if data.startswith(b"(sense_body 5 "):
                return
        raise AssertionError("no cycle 5 within 10 s")
    finally:
        s.close()
        t.close()


def _check_logs(tmp_path: Path) -> None:
    names = sorted(p.name for p in tmp_path.iterdir())
    assert len(names) == 2 and all(re.fullmatch(r"\d{14}-Solo_0-vs-null\.rc[gl]", n)
                                   for n in names), names
    log = read_rcg(tmp_path / names[0])
    assert log.shows and log.shows[-1].time >= 4
    # the closing lines: the result message, then the last team line
    assert log.teams[-1] == (log.shows[-1].time, "Solo", "null", 0, 0)
    assert log.msgs[-1][2].endswith("Solo_0-vs-null)")
    assert (tmp_path / names[0]).read_text().splitlines()[-1].startswith("(team ")
    assert read_rcl(tmp_path / names[1])


def _args(tmp_path: Path) -> list[str]:
    return [f"server::game_log_dir={tmp_path}", f"server::text_log_dir={tmp_path}",
            "server::game_logging=true", "server::text_logging=true"]


@pytest.mark.parametrize("sig", [signal.SIGHUP, signal.SIGINT, signal.SIGTERM],
                         ids=["SIGHUP", "SIGINT", "SIGTERM"])
def test_each_signal_finishes_the_logs_and_prints_the_results(tmp_path: Path, sig) -> None:
    with running_server(_args(tmp_path), seed=2) as srv:
        _play_a_few_cycles(srv)
        srv.proc.send_signal(sig)
        rc = srv.proc.wait(10)
        out = srv.stop()
    assert rc == 0, out
    # rcssserver's stdout: a blank line, the reason, then Stadium::saveResults
    assert "\nServer Killed. Exiting...\n" in out
    m = re.search(r"\nSaving Results:\n\tCSVSaver: saving...\n\tCSVSaver: ...disabled\n"
                  r"\tSTDOutSaver: saving...\n\nGame Results:\n"
                  r"\t\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\n\t'Solo' vs null\n\tScore: 0 - 0\n \n"
                  r"\tSTDOutSaver: ...saved\n\nSaving Results Complete\n", out)
    assert m, out
    _check_logs(tmp_path)


def test_a_second_signal_during_the_shutdown_still_leaves_complete_logs(tmp_path: Path) -> None:
    with running_server(_args(tmp_path), seed=2) as srv:
        _play_a_few_cycles(srv)
        srv.proc.send_signal(signal.SIGHUP)
        srv.proc.send_signal(signal.SIGTERM)
        srv.proc.send_signal(signal.SIGINT)
        rc = srv.proc.wait(10)
        out = srv.stop()
    assert rc == 0, out
    assert out.count("Server Killed. Exiting...") == 1
    _check_logs(tmp_path)
