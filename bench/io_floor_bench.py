"""What a CPython process pays for a synch cycle's I/O alone, beside our server and rcssserver.

``bench/io_floor_server.py`` does only the system calls and the loop of a cycle (a sense_body,
two sees in three cycles and a ``(think)`` per player, one ``epoll`` wait and the reads of the
``(done)``s); rolesoccer-server does the whole cycle. Both are measured as
``bench/cycle_cost_bench.py`` measures (the same dummy v15 clients, the server's CPU from
/proc over the cycles player 1 saw), at 1 and 6 players, one after the other; with
``RCSSSERVER=/path/to/rcssserver`` rcssserver's whole cycle is measured in the same run.

Printed: the server CPU microseconds per cycle of each, and, with rcssserver, what is left of
rcssserver's cycle once the floor is paid: the budget a Python server would have for
everything else (commands, physics, referees, sensors) to be as cheap as rcssserver.
``BENCH_REPEAT=N`` takes the medians of N rounds.
"""

from __future__ import annotations

import os
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.cycle_cost_bench import measure, ours  # noqa: E402

PLAYERS = (1, 6)


def floor() -> list[str]:
    return [sys.executable, str(ROOT / "bench" / "io_floor_server.py")]


def run(players_list: tuple[int, ...] = PLAYERS) -> dict:
    rcss = os.environ.get("RCSSSERVER")
    repeat = max(1, int(os.environ.get("BENCH_REPEAT", "1")))
    out: dict[str, object] = {}
    for players in players_list:
        runs: dict[str, list[float]] = {"floor": [], "ours": [], "rcss": []}
        for _ in range(repeat):
            runs["floor"].append(1e6 / measure(floor(), players, 0))
            runs["ours"].append(1e6 / measure(ours(), players, 0))
            if rcss:
                runs["rcss"].append(1e6 / measure([rcss], players, 0))
        f, o = statistics.median(runs["floor"]), statistics.median(runs["ours"])
        line = f"Python I/O floor {f:6.1f}   ours {o:6.1f}"
        if rcss:
            r = statistics.median(runs["rcss"])
            line += f"   rcssserver {r:6.1f}   rcssserver minus the floor {r - f:6.1f}"
        out[f"{players:2d} players: server CPU µs per cycle"] = line
    return out


if __name__ == "__main__":
    # python -m bench.io_floor_bench [PLAYERS,...]
    pl = tuple(int(x) for x in sys.argv[1].split(",")) if len(sys.argv) > 1 else PLAYERS
    for k, v in run(pl).items():
        print(f"{k:44s} {v}")
