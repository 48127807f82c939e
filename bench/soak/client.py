"""One well-behaved client in a process of its own, for the kill check to SIGKILL.

``python -m bench.soak.client KIND PORT [TEAM [UNUM [PACE]]]`` with KIND one of player,
goalie, trainer, olcoach, monitor or reconnect; PACE seconds are waited before each ``(done)``
(a synch-mode game then runs at that pace instead of as fast as the clients answer). It prints the server's first reply (for reconnect: every
distinct reply, retrying every 0.3 s until ``(reconnect ...)`` comes), then plays: it answers
every ``(think)`` with a command and ``(done)`` and every real-time sense_body with a command,
until it is killed or the server is silent for 10 s.
"""

from __future__ import annotations

import socket
import sys
import time

INIT = {"player": "(init {team} (version 19))", "goalie": "(init {team} (version 19) (goalie))",
        "trainer": "(init (version 19))", "olcoach": "(init {team} (version 19))",
        "monitor": "(dispinit version 4)", "reconnect": "(reconnect {team} {unum})"}


def main(argv: list[str]) -> int:
    kind, port = argv[0], int(argv[1])
    team = argv[2] if len(argv) > 2 else "Lions"
    unum = argv[3] if len(argv) > 3 else "1"
    pace = float(argv[4]) if len(argv) > 4 else 0.0
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(10)
    init = INIT[kind].format(team=team, unum=unum).encode() + b"\0"
    seen: set[bytes] = set()
    while True:
        s.sendto(init, ("127.0.0.1", port))
        try:
            data, addr = s.recvfrom(65536)
        except TimeoutError:
            return 1
        first = data.split(b"\0")[0][:60]
        if first not in seen:
            seen.add(first)
            print(first.decode("latin-1"), flush=True)
        if kind != "reconnect" or data.startswith(b"(reconnect "):
            break
        time.sleep(0.3)
    if kind in ("trainer", "olcoach"):
        s.sendto(b"(eye on)\0", addr)  # in synch mode the server now waits for its (done)
    n = 0
    while True:
        try:
            data, _ = s.recvfrom(65536)
        except TimeoutError:
            return 0
        n += 1
        if data.startswith(b"(think)"):
            if pace:
                time.sleep(pace)
            s.sendto(b"(turn 20)(done)\0" if kind in ("player", "goalie", "reconnect")
                     else b"(done)\0", addr)
        elif data.startswith(b"(sense_body ") and kind in ("player", "goalie", "reconnect"):
            s.sendto(b"(dash 40)\0" if n % 3 else b"(turn 30)\0", addr)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
