"""A monitor client of a soccer server (ours or rcssserver) and the live state it feeds.

:func:`watch_server` speaks the monitor protocol over UDP: ``(dispinit version -1)`` (the JSON
protocol) first when ``protocol`` is ``auto``, and ``(dispinit version 5)`` when the server
refuses it; the server answers from a port of its own, sends the parameters, then a show every
cycle and ``(msg ...)`` boards.  A server that does not answer is asked again every second (the
page says so, and one line on stderr every ten seconds); one that falls silent for
``silent_after`` seconds is asked again from the start, so the monitor outlives a server
restart.  Leaving sends ``(dispbye)``.

:class:`LiveFeed` holds only the latest show, unparsed: a server in synch mode can run
thousands of cycles a second, and a page draws at most one frame per screen refresh, so a show
is parsed once, when the first page asks for it after it arrived, and skipped otherwise.  The
monitor's work is then bounded by the pages' frame rate, never by the number of cycles, and it
never buffers: a slow page just gets a later frame.
"""

from __future__ import annotations

import json
import math
import re
import socket
import sys
import time
from collections import deque
from collections.abc import Callable
from typing import Any

import trio

from coach.monitor.frames import PLAY_MODES, FrameError, GameState

__all__ = ["LiveFeed", "watch_server", "NoAnswer"]

MAX_DATAGRAM = 65536
KEEP_MSGS = 200
_SHOW_MODE = re.compile(r'\(show (\d+) \(pm (\d+)\)|\{"show":\{"time":(\d+),(?:"stime":\d+,)?"mode":"(\w+)"')


class NoAnswer(Exception):
    """The server never answered within the connect timeout."""


def _dumps(obj: Any) -> str:
    return json.dumps(obj, separators=(",", ":"))


class LiveFeed:
    """The latest state of a watched game, for any number of pages."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.state = GameState()
        self.shows = 0  # shows received
        self._raw: str | None = None
        self._frame: str | None = None
        self._frame_of = -1  # shows count when _frame was built
        self.bad = 0  # datagrams that were not any monitor record
        self.msgs: deque[tuple[int, str]] = deque(maxlen=KEEP_MSGS)  # (number, JSON [t, b, text])
        self.msg_count = 0
        self.status = f"connecting to {source}"
        self.status_count = 0
        self.params_count = 0
        self.protocol: str | None = None
        self.rate = 0.0  # shows per second, over the last second or so
        self._rate_t0 = time.monotonic()
        self._rate_n0 = 0
        self._changed = trio.Event()
        self._mode: str | None = None
        self._referee_heard = False

    # ------------------------------------------------------------------ producer side
    def _wake(self) -> None:
        self._changed.set()
        self._changed = trio.Event()

    def set_status(self, text: str) -> None:
        if text != self.status:
            self.status = text
            self.status_count += 1
            self._wake()

    def reset(self) -> None:
        """A new connection: forget the old game's parameters (the next server may differ)."""
        self.state = GameState()
        self._raw = None
        self._frame = None
        self._mode = None
        self._referee_heard = False
        self.params_count += 1

    def _add_msg(self, value: list[Any]) -> None:
        self.msg_count += 1
        self.msgs.append((self.msg_count, _dumps(value)))
        self._wake()

    def _note_mode(self, text: str) -> None:
        """A play mode change, as a referee line, for servers that send monitors no referee
        messages (rolesoccer-server and rcssserver without send_comms): read from the show's
        head only, so an unparsed show costs a short regex."""
        m = _SHOW_MODE.match(text)
        if not m:
            return
        if m.group(2) is not None:
            pm = int(m.group(2))
            mode = PLAY_MODES[pm] if 0 <= pm < len(PLAY_MODES) else str(pm)
            t = int(m.group(1))
        else:
            mode, t = m.group(4), int(m.group(3))
        if mode != self._mode:
            if self._mode is not None and not self._referee_heard:
                self._add_msg([t, 0, f"play mode {mode}"])
            self._mode = mode

    def push(self, text: str) -> None:
        """One datagram from the server (NUL already stripped)."""
        if text.startswith(("(show ", '{"show"')):
            self._note_mode(text)
            self._raw = text
            self.shows += 1
            now = time.monotonic()
            if now - self._rate_t0 >= 1.0:
                self.rate = (self.shows - self._rate_n0) / (now - self._rate_t0)
                self._rate_t0, self._rate_n0 = now, self.shows
            self._wake()
            return
        try:
            kind, value = self.state.feed(text)
        except FrameError:
            self.bad += 1
            return
        if kind == "msg":
            self._referee_heard |= value[2].startswith("(referee ")
            self._add_msg(value)
        elif kind in ("param", "player_type"):
            self.params_count += 1
            self._wake()

    # ------------------------------------------------------------------ page side
    def frame_json(self) -> str | None:
        """The latest show as a page frame (parsed now if it is new); None before any show."""
        if self._frame_of != self.shows and self._raw is not None:
            try:
                frame = self.state.feed(self._raw)[1]
            except FrameError:
                self.bad += 1
                self._raw = None
            else:
                frame["rate"] = round(self.rate, 1)
                self._frame = _dumps(frame)
            self._frame_of = self.shows
        return self._frame

    def hello_json(self) -> str:
        return _dumps({"type": "hello", "mode": "live", "source": self.source,
                       "protocol": self.protocol, "field": self.state.hello()})

    def status_json(self) -> str:
        return _dumps({"type": "status", "text": self.status})

    def msgs_after(self, count: int) -> str | None:
        new = [m for n, m in self.msgs if n > count]
        return '{"type":"msgs","items":[' + ",".join(new) + "]}" if new else None

    async def wait_change(self) -> None:
        await self._changed.wait()


def _say(text: str) -> None:
    print(f"monitor: {text}", file=sys.stderr, flush=True)


async def _resolve(host: str, port: int) -> tuple[str, int]:
    infos = await trio.socket.getaddrinfo(host, port, family=socket.AF_INET,
                                          type=socket.SOCK_DGRAM)
    return infos[0][4][0], port


async def _handshake(sock: trio.socket.SocketType, addr: tuple[str, int], version: int,
                     wait: float) -> tuple[str, tuple[str, int]] | None:
    """Send ``(dispinit version N)``; return the first reply and the server's monitor address,
    or None when nothing came within ``wait`` seconds."""
    deadline = trio.current_time() + wait
    await sock.sendto(f"(dispinit version {version})\0".encode(), addr)
    with trio.move_on_at(deadline):
        try:
            data, reply_addr = await sock.recvfrom(MAX_DATAGRAM)
        except OSError:  # ICMP port unreachable: nobody is there yet
            await trio.sleep_until(deadline)
            return None
        return data.rstrip(b"\0").decode("latin-1"), reply_addr
    return None


def _new_socket() -> trio.socket.SocketType:
    sock = trio.socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:  # a burst of shows must not overflow while a page is being served
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
    except OSError:
        pass
    return sock


async def watch_server(feed: LiveFeed, host: str, port: int, protocol: str = "auto",
                       retry: float = 1.0, silent_after: float = 5.0,
                       connect_timeout: float = 0.0,
                       say: Callable[[str], None] = _say) -> None:
    """Run the monitor client forever (until cancelled), feeding ``feed``.  Raises NoAnswer
    when ``connect_timeout`` > 0 seconds pass without any answer from the server."""
    versions = {"auto": [-1, 5], "json": [-1], "5": [5], "4": [4], "3": [3]}[protocol]
    where = f"{host}:{port}"
    started = time.monotonic()
    last_said = -math.inf
    while True:
        try:
            addr = await _resolve(host, port)
        except OSError as exc:
            addr = None
            reason = f"cannot resolve {host!r} ({exc.strerror or exc})"
        reply = None
        if addr is not None:
            reason = "no answer"
            for version in versions:
                sock = _new_socket()
                await sock.bind(("0.0.0.0" if addr[0] != "127.0.0.1" else "127.0.0.1", 0))
                got = await _handshake(sock, addr, version, retry)
                if got is None:
                    sock.close()
                    break  # nobody there: the next round starts again with the first version
                if got[0].startswith("(error"):
                    sock.close()
                    reason = f"the server refused version {version}: {got[0]}"
                    continue
                reply = (sock, version, got)
                break
        if reply is None:
            waited = time.monotonic() - started
            if connect_timeout > 0 and waited >= connect_timeout:
                raise NoAnswer(f"no monitor answer from {where} in {connect_timeout:g} s "
                               f"({reason})")
            feed.set_status(f"waiting for the server at {where}: {reason} after {waited:.0f} s;"
                            f" retrying every {retry:g} s")
            if time.monotonic() - last_said >= 10.0:
                say(f"{reason} from {where} after {waited:.0f} s; retrying every {retry:g} s "
                    "(is a soccer server running there?)")
                last_said = time.monotonic()
            await trio.sleep(retry if addr is None else 0)
            continue
        sock, version, (first, server_addr) = reply
        feed.reset()
        feed.protocol = "JSON" if version < 0 else f"v{version}"
        say(f"connected to {where} (monitor protocol {feed.protocol})")
        feed.set_status(f"connected to {where} (monitor protocol {feed.protocol})")
        feed.push(first)
        try:
            await _receive(feed, sock, silent_after)
        finally:
            with trio.CancelScope(shield=True):
                try:
                    await sock.sendto(b"(dispbye)\0", server_addr)
                except OSError:
                    pass
            sock.close()
        say(f"the server at {where} fell silent for {silent_after:g} s; asking again")
        feed.set_status(f"the server at {where} fell silent; asking again")
        started = time.monotonic()
        last_said = time.monotonic()


async def _receive(feed: LiveFeed, sock: trio.socket.SocketType, silent_after: float) -> None:
    """Datagrams into the feed until the server has been silent for ``silent_after`` s."""
    last = time.monotonic()
    while True:
        with trio.move_on_after(max(0.0, last + silent_after - time.monotonic())) as scope:
            try:
                data, _ = await sock.recvfrom(MAX_DATAGRAM)
            except OSError:  # an ICMP error from a vanished server
                await trio.sleep(0.05)
                continue
        if scope.cancelled_caught:
            return
        last = time.monotonic()
        feed.push(data.rstrip(b"\0").decode("latin-1"))
