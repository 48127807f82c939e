"""Helpers of the browser-monitor tests: the ``rolesoccer monitor`` / ``replay`` processes, a
headless Chromium driven by Playwright, and a raw UDP monitor that records what the server says.

The browser is the Debian ``chromium`` package (or ``$ROLESOCCER_CHROMIUM``), launched by
Playwright from PyPI with ``executable_path``: nothing is downloaded.  Without either, the
browser tests are skipped with the reason (pytest prints it: ``-rs``).
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from tests.rcglog import _PLAYER
from tests.serverproc import ROOT

DATA = ROOT / "tests" / "data" / "webmonitor"
_URL = re.compile(r"(?:monitor|replay): (http://\S+/)")


def chromium_path() -> str | None:
    for name in (os.environ.get("ROLESOCCER_CHROMIUM"), "chromium", "chromium-browser"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def require_browser() -> str:
    """The Chromium executable, or skip the test saying what is missing."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        pytest.skip("browser test: the playwright package is not installed (make install)")
    path = chromium_path()
    if path is None:
        pytest.skip("browser test: no chromium executable (apt-get install chromium, or set "
                    "ROLESOCCER_CHROMIUM)")
    return path


@pytest.fixture(scope="session")
def chromium():
    """One headless Chromium for the whole session (pages get a context each); skips the
    test, saying why, when there is no browser."""
    exe = require_browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=exe, headless=True,
                                     args=["--no-sandbox", "--disable-gpu"])
        try:
            yield browser
        finally:
            browser.close()


@contextmanager
def browser_page(browser, width: int = 1280, height: int = 760):
    """A fresh page in a context of its own; page errors are collected in ``page.errors``."""
    context = browser.new_context(viewport={"width": width, "height": height})
    try:
        page = context.new_page()
        page.errors = []  # type: ignore[attr-defined]
        page.on("pageerror", lambda e: page.errors.append(str(e)))  # type: ignore[attr-defined]
        yield page
    finally:
        context.close()


class WebProcess:
    """A ``rolesoccer monitor`` or ``replay`` process; ``url`` once it serves the page."""

    def __init__(self, args: list[str], cwd: Path | None = None) -> None:
        self.proc = subprocess.Popen([sys.executable, "-m", "coach.cli", *args], cwd=cwd or ROOT,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     env=dict(os.environ, PYTHONUNBUFFERED="1"))
        self.out: list[str] = []
        self.err: list[str] = []
        self.url: str | None = None
        self._ready = threading.Event()
        self._threads = [threading.Thread(target=self._read, args=(self.proc.stdout, self.out),
                                          daemon=True),
                         threading.Thread(target=self._read, args=(self.proc.stderr, self.err),
                                          daemon=True)]
        for t in self._threads:
            t.start()

    def _read(self, stream, lines: list[str]) -> None:
        for line in stream:
            lines.append(line)
            m = _URL.search(line)
            if m and self.url is None:
                self.url = m.group(1)
                self._ready.set()

    def wait_url(self, timeout: float = 90.0) -> str:
        deadline = time.monotonic() + timeout
        while not self._ready.wait(0.1):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(f"no page address; exit {self.proc.poll()}; "
                                     f"stdout {''.join(self.out)!r} stderr {''.join(self.err)!r}")
        assert self.url is not None
        return self.url

    def wait_stderr(self, pattern: str, timeout: float = 30.0) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for line in list(self.err):
                if re.search(pattern, line):
                    return line
            time.sleep(0.05)
        raise AssertionError(f"{pattern!r} not on stderr: {''.join(self.err)!r}")

    def stop(self) -> int:
        """SIGTERM (the way --watch and the tests stop it); returns the exit status."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        for t in self._threads:
            t.join(5)
        return self.proc.returncode

    @property
    def stderr(self) -> str:
        return "".join(self.err)


@contextmanager
def web_process(args: list[str], cwd: Path | None = None):
    p = WebProcess(args, cwd)
    try:
        yield p
    finally:
        p.stop()


class ShowRecorder:
    """A raw v5 monitor of its own (no code of coach.monitor): every show's player positions
    by cycle, parsed with the game-log test reader's regex."""

    def __init__(self, port: int) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        self.sock.settimeout(0.2)
        self.sock.sendto(b"(dispinit version 5)\0", ("127.0.0.1", port))
        self.shows: dict[int, list[dict[tuple[str, int], tuple[float, float]]]] = {}
        self.last_time = -1
        self.addr = None
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop:
            try:
                data, self.addr = self.sock.recvfrom(65536)
            except (TimeoutError, OSError):
                continue
            text = data.rstrip(b"\0").decode("latin-1")
            m = re.match(r"\(show (\d+) ", text)
            if not m:
                continue
            t = int(m.group(1))
            players = {(p.group(1), int(p.group(2))): (float(p.group(5)), float(p.group(6)))
                       for p in _PLAYER.finditer(text) if int(p.group(4), 16 if
                                                             p.group(4).startswith("0x") else 10)}
            self.shows.setdefault(t, []).append(players)
            self.last_time = t

    def close(self) -> None:
        self._stop = True
        self._thread.join(2)
        if self.addr is not None:
            self.sock.sendto(b"(dispbye)\0", self.addr)
        self.sock.close()


def start_team(port: int, name: str, n: int, out: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(ROOT / "tests" / "scripted_team.py"), str(port),
                             name, str(n), str(out), "--idle", "2"], cwd=ROOT)


def stop_all(procs: list[subprocess.Popen]) -> None:
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(5)


def hex_rgb(color: str) -> tuple[int, int, int]:
    c = color.lstrip("#")
    return int(c[0:2], 16), int(c[2:4], 16), int(c[4:6], 16)
