"""The input and output of a synch-mode cycle in CPython, and nothing else: a floor, not a server.

``bench/io_floor_bench.py`` runs this beside rolesoccer-server (and rcssserver) under the same
dummy clients (``bench/throughput_client.py``), to measure what a Python process pays for the
system calls and the interpreter's own loop of a cycle before it simulates anything: per player
a sense_body, a see on two cycles of three (a 150 ms view in 100 ms steps), a ``(think)``;
then one ``epoll`` wait and reads until every ``(done)`` is in. No physics, no referee, no
parsing beyond finding ``(done)``; the texts are fixed ones of rcssserver's sizes.

Why it exists: it says how much of rcssserver's whole cycle is left for the simulation once a
CPython process has done only the I/O (see docs/speed.md). It binds what rolesoccer-server
binds (``server::port``, ``server::coach_port``, ``server::olcoach_port`` on 127.0.0.1) and
answers a player's and a trainer's ``init`` just enough for the dummy clients.
"""

from __future__ import annotations

import select
import socket
import sys

_SENSE_BODY = (
    b"(sense_body %d (view_mode high normal) (stamina 8000 1 130600) (speed 0 0) "
    b"(head_angle 0) (kick 0) (dash 0) (turn 0) (say 0) (turn_neck 0) (catch 0) (move 0) "
    b"(change_view 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none)"
    b" (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul  (charged 0) "
    b"(card none)))\0")
_SEE = (
    b"(see %d ((f c) 10.5 -3 0 0) ((f c t) 35.2 -70) ((f r t) 62.2 -31) ((f g r b) 55.1 20) "
    b"((g r) 53.5 12) ((f g r t) 52.9 6) ((f p r c) 38.1 4) ((f p r t) 40.4 -20) "
    b"((f t r 10) 41.3 -60) ((f t r 20) 45.6 -53) ((f t r 30) 51.4 -47) ((b) 10.5 -3 0 0) "
    b"((l r) 52.5 -89))\0")


def _udp(port: int) -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", port))
    s.setblocking(False)
    return s


def main(argv: list[str]) -> int:
    opts = dict(a.split("=", 1) for a in argv if "=" in a)
    player_port = _udp(int(opts.get("server::port", "6000")))
    coach_port = _udp(int(opts.get("server::coach_port", "6001")))
    olcoach_port = _udp(int(opts.get("server::olcoach_port", "6002")))
    ep = select.epoll()
    for s in (player_port, coach_port):
        ep.register(s.fileno(), select.EPOLLIN)
    players: dict[int, socket.socket] = {}  # fd -> the player's own (connected) socket

    def take_inits(s: socket.socket) -> bool:
        """Answer what came on an init port; False once a client says bye."""
        while True:
            try:
                data, addr = s.recvfrom(8192)
            except BlockingIOError:
                return True
            if data.startswith(b"(bye"):
                return False
            if not data.startswith(b"(init"):
                continue
            if s is coach_port:
                s.sendto(b"(init ok)\0", addr)
                continue
            own = _udp(0)
            own.connect(addr)
            players[own.fileno()] = own
            ep.register(own.fileno(), select.EPOLLIN)
            own.send(b"(init l %d before_kick_off)\0" % len(players))

    t = 0
    try:
        while True:
            for fd, _ in ep.poll(0 if players else 1.0):
                if fd not in players and not take_inits(
                        player_port if fd == player_port.fileno() else coach_port):
                    return 0
            if not players:
                continue
            t += 1
            for own in players.values():
                own.send(_SENSE_BODY % t)
                if t % 3:
                    own.send(_SEE % t)
                own.send(b"(think)\0")
            waiting = set(players)
            while waiting:
                for fd, _ in ep.poll(1.0):
                    own = players.get(fd)
                    if own is None:
                        if not take_inits(player_port if fd == player_port.fileno()
                                          else coach_port):
                            return 0
                        continue
                    while True:
                        try:
                            data = own.recv(8192)
                        except BlockingIOError:
                            break
                        except ConnectionRefusedError:
                            return 0
                        if data.startswith(b"(bye"):
                            return 0
                        if b"(done)" in data:
                            waiting.discard(fd)
    finally:
        for s in (player_port, coach_port, olcoach_port, *players.values()):
            s.close()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
