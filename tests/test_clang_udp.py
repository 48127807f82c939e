"""CLang over UDP: a real rolesoccer-server on free ports, a player and an online coach.

The coach's say is parsed and answered, and the player hears rcssserver's printed form of it
(its unum set reversed), or ``(unsupported_clang)`` before it declares its clang versions.
"""

from __future__ import annotations

import socket
import time

from tests.serverproc import running_server


def _recv_until(sock: socket.socket, want: str, seconds: float = 10.0) -> list[str]:
    got: list[str] = []
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        sock.settimeout(max(0.01, deadline - time.monotonic()))
        try:
            data, _ = sock.recvfrom(8192)
        except TimeoutError:
            break
        got.append(data.rstrip(b"\0").decode("latin-1"))
        if want in got[-1]:
            return got
    raise AssertionError(f"no {want!r} in {got}")


def test_coach_say_reaches_the_player_as_printed() -> None:
    with running_server(["server::synch_mode=false"], reference=False) as srv:
        player = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        coach = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            player.sendto(b"(init Left (version 15))\0", ("127.0.0.1", srv.port))
            _recv_until(player, "(init l 1")
            addr = player.recvfrom(8192)[1]
            coach.sendto(b"(init Left (version 15))\0", ("127.0.0.1", srv.olcoach_port))
            _recv_until(coach, "(init l ok)")
            caddr = coach.recvfrom(8192)[1]
            say = b"(say (info (10 (true) (do our {1 2} (pos (pt 0 0))))))\0"
            coach.sendto(say, caddr)
            _recv_until(coach, "(ok say)")
            _recv_until(player, "(hear 0 online_coach_left (unsupported_clang))")
            player.sendto(b"(clang (ver 7 8))\0", addr)
            _recv_until(player, "(ok clang (ver 7 8))")
            _recv_until(coach, '(clang (ver (p "Left" 1) 7 8))')
            coach.sendto(say, caddr)
            got = _recv_until(player, "online_coach_left (info")
            assert got[-1] == ("(hear 0 online_coach_left "
                               "(info (10 (true) (do our {2 1} (pos (pt 0 0))))))")
            coach.sendto(b"(say (info (10 (maybe))))\0", caddr)
            _recv_until(coach, "(error could_not_parse_say)")
        finally:
            player.close()
            coach.close()
