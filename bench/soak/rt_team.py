"""A real-time team of scripted players in one process, for the match check.

``python -m bench.soak.rt_team PORT TEAM N`` connects N v19 players (number 1 the goalie) and
plays tests/scripted_team.py's simple policy, acting once per sense_body (real time has no
think phase). It leaves when the server has been silent for 5 s.
"""

from __future__ import annotations

import re
import select
import sys
import time

from tests.scripted_team import Player

_HEAR_REF = re.compile(rb"^\(hear \d+ referee ([^)]*)\)")


def main(argv: list[str]) -> int:
    port, team, n = int(argv[0]), argv[1], int(argv[2])
    players = []
    for u in range(1, n + 1):
        players.append(Player(port, team, u, n))
        time.sleep(0.01)
    by_sock = {p.sock: p for p in players}
    mode = "before_kick_off"
    last = time.monotonic()
    while time.monotonic() - last < 5.0:
        ready, _, _ = select.select(list(by_sock), [], [], 0.5)
        for s in ready:
            p = by_sock[s]
            while True:
                try:
                    data, addr = s.recvfrom(16384)
                except BlockingIOError:
                    break
                last = time.monotonic()
                if p.addr is None:
                    p.addr = addr
                    m = re.match(rb"\(init ([lr]) ", data)
                    p.side = m.group(1).decode() if m else ""
                elif data.startswith(b"(see "):
                    p.see(data)
                elif data.startswith(b"(sense_body "):
                    cmd = p.act(mode)
                    if cmd:
                        p.send(cmd)
                elif data.startswith(b"(hear "):
                    m = _HEAR_REF.match(data)
                    if m:
                        msg = m.group(1).decode()
                        if msg.startswith("goal_"):
                            msg = msg[:6]
                        if msg in ("before_kick_off", "goal_l", "goal_r", "half_time"):
                            for q in players:
                                q.moved = False
                        if not msg.startswith(("yellow", "red", "goalie_catch", "foul_")):
                            mode = msg
    for p in players:
        p.sock.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
