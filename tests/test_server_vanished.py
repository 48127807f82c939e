"""A client process that dies never stops the game (rcssserver's removeDisconnectedClients).

rcssserver learns that a client has gone from the ICMP "port unreachable" its next datagram to
the dead process causes: the client's connected socket then fails with ECONNREFUSED, the server
prints "A player disconnected : (TEAM UNUM)", takes the player off the field and no longer waits
for it in synch mode. These tests SIGKILL real client processes in the middle of a short
synch-mode match and check that the match still reaches time_over.
"""

from __future__ import annotations

import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from tests.rcglog import read_rcg
from tests.serverproc import ROOT, running_server

_SHOW = re.compile(rb"^\(show (\d+) ")


def _team(port: int, name: str, n: int, out: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(ROOT / "tests" / "scripted_team.py"), str(port),
                             name, str(n), str(out), "--idle", "2"], cwd=ROOT)


def _wait_for_cycle(mon: socket.socket, cycle: int, timeout: float = 60.0) -> int:
    """Read a monitor's shows until one is at ``cycle`` or later; return its time."""
    deadline = time.monotonic() + timeout
    mon.settimeout(1.0)
    while time.monotonic() < deadline:
        try:
            data, _ = mon.recvfrom(65536)
        except TimeoutError:
            continue
        m = _SHOW.match(data)
        if m and int(m.group(1)) >= cycle:
            return int(m.group(1))
    raise AssertionError(f"the game never reached cycle {cycle}")


def _wait_line(srv, text: str, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while not any(text in line for line in srv.lines):
        assert time.monotonic() < deadline and srv.proc.poll() is None, "".join(srv.lines)
        time.sleep(0.05)


def _reap(procs: list[subprocess.Popen]) -> None:
    for p in procs:
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def test_killed_player_in_synch_mode_leaves_the_field_and_the_match_reaches_time_over(
        tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    # the trainer port kicks off once both teams are in (connect_wait would otherwise run out
    # before the players' processes have started); auto_mode ends the match
    args = ["server::synch_mode=true", "server::auto_mode=true", "server::connect_wait=6000",
            "server::coach=true", "server::coach_w_referee=true",
            "server::kick_off_wait=5", "server::game_over_wait=5", "server::half_time=10",
            "server::nr_normal_halfs=1", "server::nr_extra_halfs=0",
            "server::penalty_shoot_outs=false", f"server::game_log_dir={logs}",
            f"server::text_log_dir={logs}", "server::keepaway_logging=false"]
    with running_server(args, seed=3, reference=False) as srv:
        mon = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        mon.bind(("127.0.0.1", 0))
        mon.sendto(b"(dispinit version 4)\0", ("127.0.0.1", srv.port))
        lions = _team(srv.port, "Lions", 2, tmp_path / "Lions.json")
        _wait_line(srv, "(Lions 2) connected")
        tigers = _team(srv.port, "Tigers", 2, tmp_path / "Tigers.json")
        try:
            _wait_line(srv, "(Tigers 2) connected")
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as trainer:
                trainer.sendto(b"(start)\0", ("127.0.0.1", srv.coach_port))
            killed_at = _wait_for_cycle(mon, 30)
            tigers.send_signal(signal.SIGKILL)
            rc = srv.proc.wait(timeout=120)
        finally:
            print("".join(srv.lines))
            mon.close()
            if tigers.poll() is None:
                tigers.kill()
            _reap([lions, tigers])
        output = srv.stop()
    assert rc == 0, output
    assert "A player disconnected : (Tigers 1)" in output, output
    assert "A player disconnected : (Tigers 2)" in output
    assert "Waiting too long for clients" not in output
    assert output.count("Someone missed a cycle") <= 2, output
    assert "Game Over. Exiting..." in output

    rcg = read_rcg(next(logs.glob("*.rcg")))
    assert rcg.playmodes[-1] == (100, "time_over")
    last = rcg.shows[-1]
    assert last.time == 100
    for unum in (1, 2):
        gone = last.players[("r", unum)]
        # Player::disable: state DISABLE (0), parked beside the pitch at (3 unum, -37)
        assert gone["state"] == 0
        assert gone["pos"] == (3.0 * unum, -37.0)
        assert any(s.players[("r", unum)]["state"] != 0 for s in rcg.shows if s.time <= killed_at)
    assert all(last.players[("l", u)]["state"] != 0 for u in (1, 2))


def _udp(timeout: float = 5.0) -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(timeout)
    return s


def _handshake(s: socket.socket, text: str, port: int) -> tuple[bytes, tuple[str, int]]:
    s.sendto(text.encode() + b"\0", ("127.0.0.1", port))
    return s.recvfrom(65536)


def test_every_client_kind_that_vanishes_in_real_time_is_taken_off_and_can_come_back() -> None:
    """A closed socket is what the kernel leaves of a killed process: the server's next
    datagram to it draws the ICMP error. Each kind gets rcssserver's line; the player can
    reconnect afterwards and a new trainer can connect."""
    with running_server(["server::synch_mode=false", "server::coach=true"], seed=4) as srv:
        player, coach, trainer, mon = _udp(), _udp(), _udp(), _udp()
        first, _ = _handshake(player, "(init Left (version 15))", srv.port)
        assert first.startswith(b"(init l 1 ")
        first, coach_addr = _handshake(coach, "(init Left (version 15))", srv.olcoach_port)
        assert first.startswith(b"(init l ok)")
        coach.sendto(b"(eye on)\0", coach_addr)
        first, trainer_addr = _handshake(trainer, "(init (version 15))", srv.coach_port)
        assert first.startswith(b"(init ok)")
        trainer.sendto(b"(eye on)\0", trainer_addr)
        _handshake(mon, "(dispinit version 4)", srv.port)
        time.sleep(0.3)
        for s in (player, coach, trainer, mon):
            s.close()
        _wait_line(srv, "A player disconnected : (Left 1)", timeout=10)
        _wait_line(srv, "An online coach disconnected : (Left)", timeout=10)
        _wait_line(srv, "An offline coach disconnected", timeout=10)
        _wait_line(srv, "A monitor disconnected", timeout=10)
        again = _udp()  # the trainer's place is free again
        first, _ = _handshake(again, "(init (version 15))", srv.coach_port)
        assert first.startswith(b"(init ok)")
        back = _udp()
        first, _ = _handshake(back, "(reconnect Left 1)", srv.port)
        assert first == b"(reconnect l before_kick_off)\0"
        _wait_line(srv, "A player (Left 1) reconnected.", timeout=10)
        later = _udp()
        first, _ = _handshake(later, "(init Left (version 15))", srv.olcoach_port)
        assert first == b"(error connection_failed)\0"
        assert srv.proc.poll() is None
        for s in (again, back, later):
            s.close()
