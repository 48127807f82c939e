"""``rolesoccer monitor``: watch a soccer server live in a browser.

Connects to ``--host``/``--port`` as a monitor client (any server speaking rcssserver's monitor
protocol: rolesoccer-server or rcssserver itself) and serves the page on ``--http`` (127.0.0.1
by default).  It prints the page's address on stdout, then waits for the server as long as it
takes (``--connect-timeout`` to give up), follows it across restarts, and stops on Ctrl-C or
SIGTERM saying ``(dispbye)`` to the server.

It only watches: nothing it sends changes the game, so any number of pages can be open without
the server noticing more than one monitor.
"""

from __future__ import annotations

import argparse
import re
import signal
import subprocess
import sys
import time
import webbrowser
from pathlib import Path

import trio

from coach.monitor.live import LiveFeed, NoAnswer, watch_server
from coach.monitor.web import WebServer, live_session, parse_http_address

__all__ = ["add_arguments", "run", "serve_live", "run_trio", "start_watcher", "Watcher"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--host", default="127.0.0.1", help="the soccer server (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=6000, help="its player/monitor port (6000)")
    p.add_argument("--http", default="127.0.0.1:8000", metavar="HOST:PORT",
                   help="where the page is served (default 127.0.0.1:8000; port 0: any free "
                        "port; another host exposes it to other machines)")
    p.add_argument("--protocol", choices=("auto", "json", "5", "4", "3"), default="auto",
                   help="monitor protocol: auto asks for JSON and falls back to v5")
    p.add_argument("--connect-timeout", type=float, default=0.0, metavar="S",
                   help="give up (exit 1) after S seconds without an answer (default: never)")
    p.add_argument("--open", action="store_true", help="open the page in a browser")


async def _stop_on_sigterm(cancel: trio.CancelScope) -> None:
    with trio.open_signal_receiver(signal.SIGTERM) as signals:
        async for _ in signals:
            cancel.cancel()
            return


async def serve_live(host: str, port: int, http: tuple[str, int], protocol: str = "auto",
                     connect_timeout: float = 0.0, open_browser: bool = False) -> None:
    """The monitor client and the page server, until cancelled (SIGTERM cancels too)."""
    feed = LiveFeed(f"{host}:{port}")
    web = WebServer(live_session(feed))
    async with trio.open_nursery() as nursery:
        nursery.start_soon(_stop_on_sigterm, nursery.cancel_scope)
        bound = await nursery.start(web.serve, http[0], http[1])
        url = f"http://{_url_host(http[0])}:{bound}/"
        print(f"monitor: {url} (watching {host}:{port})", flush=True)
        if open_browser:
            webbrowser.open(url)
        await watch_server(feed, host, port, protocol, connect_timeout=connect_timeout)


def _url_host(host: str) -> str:
    if host in ("0.0.0.0", ""):
        return "127.0.0.1"
    return f"[{host}]" if ":" in host else host


def unwrap(exc: BaseException) -> BaseException:
    """The single exception inside nested exception groups (trio's nurseries wrap them)."""
    while isinstance(exc, BaseExceptionGroup) and len(exc.exceptions) == 1:
        exc = exc.exceptions[0]
    return exc


def run_trio(what: str, fn, *args) -> int:  # type: ignore[no-untyped-def]
    """``trio.run(fn, *args)`` with Ctrl-C, a bind error and a NoAnswer as one line each."""
    try:
        trio.run(fn, *args)
    except BaseException as group:  # noqa: BLE001 - sorted out below, the rest re-raised
        exc = unwrap(group)
        if isinstance(exc, KeyboardInterrupt):
            print(f"{what}: stopped", file=sys.stderr)
        elif isinstance(exc, NoAnswer):
            print(f"rolesoccer {what}: {exc}", file=sys.stderr)
            return 1
        elif isinstance(exc, OSError):  # the HTTP port is taken, or not ours to bind
            print(f"rolesoccer {what}: cannot serve the page: {exc.strerror or exc}",
                  file=sys.stderr)
            return 1
        else:
            raise
    return 0


def run(args: argparse.Namespace) -> int:
    try:
        http = parse_http_address(args.http)
    except ValueError as exc:
        print(f"rolesoccer monitor: error: {exc}", file=sys.stderr)
        return 2
    if not 0 < args.port < 65536:
        print(f"rolesoccer monitor: error: bad --port {args.port}", file=sys.stderr)
        return 2
    return run_trio("monitor", serve_live, args.host, args.port, http, args.protocol,
                    args.connect_timeout, args.open)


class Watcher:
    """A ``rolesoccer monitor`` child process (``train passing --watch``)."""

    def __init__(self, proc: subprocess.Popen, url: str | None) -> None:
        self.proc = proc
        self.url = url

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)  # it says (dispbye) and leaves
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def start_watcher(port: int, http: str, log: Path, host: str = "127.0.0.1") -> Watcher:
    """Start the monitor on a server's port, print the page's address (or why there is none)
    and return it; the experiment goes on either way."""
    out = open(log, "w")  # noqa: SIM115 - the child keeps writing to it
    proc = subprocess.Popen([sys.executable, "-m", "coach.cli", "monitor", "--host", host,
                             "--port", str(port), "--http", http], stdout=out,
                            stderr=subprocess.STDOUT, start_new_session=True)
    out.close()
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and proc.poll() is None:
        m = re.search(r"monitor: (http://\S+/)", log.read_text(errors="replace"))
        if m:
            print(f"watch the run at {m.group(1)}", file=sys.stderr, flush=True)
            return Watcher(proc, m.group(1))
        time.sleep(0.05)
    tail = log.read_text(errors="replace").strip().splitlines()[-1:] or ["no output"]
    print(f"--watch: the monitor did not start ({tail[0]}); see {log}", file=sys.stderr)
    return Watcher(proc, None)
