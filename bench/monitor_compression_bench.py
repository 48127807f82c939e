"""Bytes per cycle to a v4 monitor, plain and after ``(compression N)`` at levels 1, 6 and 9.

A synch-mode game with 22 v19 players that dash and turn, and a trainer with its eye on that
steps it; four v4 monitors connect at the start, three of them ask for compression.  Each
monitor's datagrams are counted on the wire (compressed bytes as they arrive) over
``CYCLES`` cycles of play_on.  Runs against any server command, so the figures of rcssserver
can be read beside ours:

    python -m bench.monitor_compression_bench [--server CMD]
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests.differential.runner import (  # noqa: E402
    Client,
    Server,
    _wait,
    our_server_command,
    think_phase,
)

CYCLES = 100
LEVELS = [None, 1, 6, 9]


class _CountingMonitor(Client):
    """A monitor that counts the bytes of each datagram as it came off the wire."""

    def __init__(self, spec: dict, server: Server) -> None:
        super().__init__(spec, server)
        self.bytes = 0
        self.datagrams = 0

    def drain(self) -> None:
        while True:
            try:
                data, addr = self.sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return
            except ConnectionRefusedError:
                continue
            if self.addr is None:
                self.addr = addr
            self.bytes += len(data)
            self.datagrams += 1
            self.inbox.append("x")


def measure(command: list[str], seed: int | None = 5) -> dict[str, float]:
    server = Server(command, [], seed)
    clients: list[Client] = []
    try:
        t = Client({"name": "trainer", "kind": "trainer", "init": ""}, server)
        clients.append(t)
        t.send("(init (version 19))", to_init_port=True)
        _wait([t], lambda: bool(t.inbox), "the trainer's init reply")
        t.send("(eye on)")
        t.expects_think = True
        _wait([t], lambda: t.thinking, "the trainer's first (think)")
        players = []
        for k in range(22):
            team = "Left" if k < 11 else "Right"
            p = Client({"name": f"p{k}", "kind": "player", "init": ""}, server)
            p.send(f"(init {team} (version 19))", to_init_port=True)
            players.append(p)
        mons = []
        for level in LEVELS:
            m = _CountingMonitor({"name": f"mon{level}", "kind": "monitor", "init": ""}, server)
            m.send("(dispinit version 4)", to_init_port=True)
            mons.append(m)
        for c in players + mons:
            _wait([c], lambda c=c: bool(c.inbox), "an init reply")
        clients += players + mons
        for m, level in zip(mons, LEVELS, strict=True):
            if level is not None:
                m.send(f"(compression {level})")
        t.thinking = False
        t.send("(done)")
        t.send("(change_mode play_on)")
        start: dict[str, int] = {}
        for cycle in range(CYCLES + 5):
            think_phase(clients)
            if cycle == 4:  # from here on every monitor has its level
                start = {m.name: m.bytes for m in mons}
            for c in clients:
                c.inbox = []
            for k, p in enumerate(players):
                p.send("(dash 60)" if (cycle + k) % 3 else f"(turn {20 + k})")
            for c in clients:
                if c.thinking:
                    c.thinking = False
                    c.send("(done)")
        return {f"monitor_bytes_per_cycle_{'plain' if lv is None else f'zlib{lv}'}":
                round((m.bytes - start[m.name]) / CYCLES, 1)
                for m, lv in zip(mons, LEVELS, strict=True)}
    finally:
        for c in clients:
            c.sock.close()
        server.close()


def run() -> dict[str, float]:
    return measure(our_server_command())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--server", help="server command (default: ours)")
    args = ap.parse_args(argv)
    # (rcssserver has no server::random_seed)
    figures = measure(shlex.split(args.server), None) if args.server else run()
    for key, val in figures.items():
        print(f"{key:40s} {val}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
