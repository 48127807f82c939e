"""What the browser monitor costs: the server's CPU per cycle with no monitor, with
``rolesoccer monitor`` and 0, 1 or 4 browser pages open, and the pages' frame rate and
websocket bytes per frame, with 22 players on the field.

The game is rolesoccer-server with two scripted teams of 11 (tests/scripted_team.py), in synch
mode (as fast as the players answer: 22 players moving, the server's own cost per cycle
counted in its CPU seconds) or, with ``--real-time``, at 10 cycles a second (the scripted
players then stand still; one frame per cycle reaches each page).  The cycle count comes from a
trainer's ``(look)``, so no extra monitor is counted.  The conditions run in turns, ``rounds``
times, and each figure is the median over rounds: the machine is shared, compare side by side.

``python bench/monitor_bench.py [--rounds 3] [--window 8] [--real-time]`` (needs chromium and
playwright: ``make install``, ``apt-get install chromium``).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import socket
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests.serverproc import running_server  # noqa: E402
from tests.webmonitor_harness import WebProcess, chromium_path, start_team, stop_all  # noqa: E402

TICK = os.sysconf("SC_CLK_TCK")


def _cpu(pid: int) -> float:
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / TICK


def _descendants(root: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            children.setdefault(ppid, []).append(int(d))
    out, todo = set(), [root]
    while todo:
        for c in children.get(todo.pop(), []):
            out.add(c)
            todo.append(c)
    return out


class Trainer:
    """The server's clock through ``(look)`` on the trainer port."""

    def __init__(self, port: int) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(5)
        self.sock.sendto(b"(init (version 15))\0", ("127.0.0.1", port))
        _, self.addr = self.sock.recvfrom(65536)

    def send(self, text: str) -> None:
        self.sock.sendto(text.encode() + b"\0", self.addr)

    def time(self) -> int:
        self.send("(look)")
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            data = self.sock.recvfrom(65536)[0]
            m = re.match(rb"\(ok look (\d+)", data)
            if m:
                return int(m.group(1))
        raise RuntimeError("no (ok look) from the server")


def _window(srv_pid: int, trainer: Trainer, seconds: float, others: dict[str, set[int]]) -> dict:
    t0, c0 = time.monotonic(), trainer.time()
    s0 = _cpu(srv_pid)
    o0 = {k: sum(_cpu(p) for p in pids) for k, pids in others.items()}
    time.sleep(seconds)
    t1, c1 = time.monotonic(), trainer.time()
    s1 = _cpu(srv_pid)
    o1 = {k: sum(_cpu(p) for p in pids) for k, pids in others.items()}
    cycles = max(1, c1 - c0)
    out = {"cycles/s": (c1 - c0) / (t1 - t0), "server CPU ms/cycle": 1000 * (s1 - s0) / cycles}
    for k in others:
        out[f"{k} CPU %"] = 100 * (o1[k] - o0[k]) / (t1 - t0)
    return out


def run(rounds: int = 3, window: float = 8.0, real_time: bool = False) -> dict:
    exe = chromium_path()
    if exe is None:
        raise RuntimeError("no chromium (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    args = ["server::coach=true", "server::auto_mode=false", "server::half_time=100000",
            "server::game_logging=false", "server::text_logging=false",
            f"server::synch_mode={'false' if real_time else 'true'}"]
    results: dict[str, list[dict]] = {}
    pages_stats: dict[int, list[dict]] = {}
    with tempfile.TemporaryDirectory() as tmp, running_server(args, seed=7,
                                                              reference=False) as srv:
        teams = [start_team(srv.port, n, 11, Path(tmp) / f"{n}.json") for n in ("Lions", "Tigers")]
        trainer = Trainer(srv.coach_port)
        time.sleep(5)  # 22 players connect and move to their places
        trainer.send("(change_mode play_on)")
        _window(srv.proc.pid, trainer, window, {})  # warm-up, not counted
        mon = None
        try:
            with sync_playwright() as pw:
                # each page in a context (window) of its own, none in the background: a hidden
                # tab draws nothing, so it would take no frames and cost nothing
                browser = pw.chromium.launch(executable_path=exe, headless=True, args=[
                    "--no-sandbox", "--disable-gpu", "--disable-background-timer-throttling",
                    "--disable-renderer-backgrounding",
                    "--disable-backgrounding-occluded-windows"])
                for _ in range(rounds):
                    for n in ("no monitor", 0, 1, 4):
                        if n == "no monitor":
                            if mon is not None:
                                mon.stop()
                                mon = None
                            time.sleep(1)
                            results.setdefault("no monitor", []).append(
                                _window(srv.proc.pid, trainer, window, {}))
                            continue
                        if mon is None:
                            mon = WebProcess(["monitor", "--port", str(srv.port), "--http",
                                              "127.0.0.1:0"])
                            url = mon.wait_url()
                            mon.wait_stderr("connected to")
                        pages = [browser.new_context(viewport={"width": 1280, "height": 760})
                                 .new_page() for _ in range(n)]
                        for p in pages:
                            p.goto(url)
                        time.sleep(2)
                        chrome = _descendants(os.getpid()) - {srv.proc.pid, mon.proc.pid,
                                                              *(t.pid for t in teams)}
                        for p in pages:
                            p.evaluate("() => { const s = window.monitor.stats; "
                                       "s.framesReceived = 0; s.frameBytes = 0; s.drawn = 0; }")
                        t0 = time.monotonic()
                        w = _window(srv.proc.pid, trainer, window,
                                    {"monitor": {mon.proc.pid}, "browser": chrome})
                        span = time.monotonic() - t0
                        results.setdefault(f"monitor + {n} page(s)", []).append(w)
                        for p in pages:
                            s = p.evaluate("() => window.monitor.stats")
                            pages_stats.setdefault(n, []).append(
                                {"frames/s": s["framesReceived"] / span,
                                 "drawn/s": s["drawn"] / span, "bytes/frame": s["frameBytes"]
                                 / max(1, s["framesReceived"]), "draw ms": s["lastDrawMs"],
                                 "players": len(p.evaluate("() => window.monitor.frame.p"))})
                            p.context.close()
                browser.close()
        finally:
            if mon is not None:
                mon.stop()
            stop_all(teams)
    figures: dict[str, object] = {"mode": "real time (10 cycles/s)" if real_time else
                                  "synch mode (as fast as 22 scripted players answer)",
                                  "rounds": rounds, "window s": window}
    for cond, ws in results.items():
        figures[cond] = {k: round(statistics.median(w[k] for w in ws), 3) for k in ws[0]}
    for n, ss in pages_stats.items():
        figures[f"pages ({n} open)"] = {k: round(statistics.median(s[k] for s in ss), 1)
                                        for k in ss[0]}
        figures[f"pages ({n} open)"]["frames/s of each page"] = [round(s["frames/s"], 1)
                                                                 for s in ss]
    return figures


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--window", type=float, default=8.0)
    ap.add_argument("--real-time", action="store_true")
    a = ap.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # stop every process it started
    print(json.dumps(run(a.rounds, a.window, a.real_time), indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
