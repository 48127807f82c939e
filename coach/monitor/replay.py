"""``rolesoccer replay FILE``: a game log in the browser, the same page as the live monitor.

Reads the whole log first (RCG v4-v6 or JSON, gzip or not; see :mod:`coach.monitor.logfile`),
prints what it read and where the page is, then serves it until Ctrl-C or SIGTERM.  The page
plays it with play/pause, step, speed, a seek bar and a jump to the next goal; ``--start``
opens it at a cycle (the demo points at one episode this way).  A damaged log is served up to
the damage, and the page says where reading stopped.
"""

from __future__ import annotations

import argparse
import sys
import webbrowser
from pathlib import Path

import trio

from coach.monitor.logfile import GameLog, LogError, read_log
from coach.monitor.watch import _stop_on_sigterm, _url_host, run_trio
from coach.monitor.web import WebServer, parse_http_address, replay_session

__all__ = ["add_arguments", "run", "serve_replay", "GAME_LOG_ARGS", "episode_command"]


# Server arguments that make an experiment's server (ours or rcssserver) write its game log as
# logs/episodes.rcg.gz of the run (the server runs in the run's logs/ folder).
GAME_LOG_ARGS = ("server::game_logging=true server::game_log_fixed=true "
                 "server::game_log_fixed_name=episodes server::game_log_compression=6")


def episode_command(run_dir: Path) -> str | None:
    """The command replaying one episode of a passing run written with GAME_LOG_ARGS: the
    last goal (else the last episode), from its first cycle; None without a log."""
    import csv

    logs = sorted((run_dir / "logs").glob("episodes.rcg*"))
    if not logs:
        return None
    try:
        with open(run_dir / "trainer_episodes.csv", newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError:
        rows = []
    goals = [r for r in rows if r.get("outcome") == "goal"]
    pick = (goals or rows or [None])[-1]
    start = f" --start {int(pick['start_time'])}" if pick and pick.get("start_time") else ""
    what = f"  # episode {pick['episode']} ({pick['outcome']})" if pick else ""
    return f"rolesoccer replay {logs[-1]}{start}{what}"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", type=Path, help="an .rcg / .rcg.gz / JSON game log")
    p.add_argument("--http", default="127.0.0.1:8000", metavar="HOST:PORT",
                   help="where the page is served (default 127.0.0.1:8000; port 0: any free)")
    p.add_argument("--start", type=int, default=None, metavar="CYCLE",
                   help="open the page at this cycle (default: the first)")
    p.add_argument("--open", action="store_true", help="open the page in a browser")


async def serve_replay(log: GameLog, http: tuple[str, int], start: int = 0,
                       open_browser: bool = False) -> None:
    web = WebServer(replay_session(log, start))
    async with trio.open_nursery() as nursery:
        nursery.start_soon(_stop_on_sigterm, nursery.cancel_scope)
        bound = await nursery.start(web.serve, http[0], http[1])
        url = f"http://{_url_host(http[0])}:{bound}/"
        print(f"replay: {url}", flush=True)
        if open_browser:
            webbrowser.open(url)


def run(args: argparse.Namespace) -> int:
    try:
        http = parse_http_address(args.http)
    except ValueError as exc:
        print(f"rolesoccer replay: error: {exc}", file=sys.stderr)
        return 2
    try:
        log = read_log(args.file)
    except LogError as exc:
        print(f"rolesoccer replay: error: {exc}", file=sys.stderr)
        return 2
    s = log.summary()
    print(f"replay: {args.file}: {log.format}, {s['n']:,} frames, cycles {s['first']}-"
          f"{s['last']}, {len(log.goals)} goal(s), final score "
          f"{log.score[0]}-{log.score[1]}", flush=True)
    if log.stopped:
        print(f"replay: warning: {log.stopped}", file=sys.stderr, flush=True)
    start = log.index_of_time(args.start) if args.start is not None else 0
    return run_trio("replay", serve_replay, log, http, start, args.open)
