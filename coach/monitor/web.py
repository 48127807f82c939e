"""The page's HTTP server and its websocket, on one port (trio, trio-websocket).

HTTP serves the page's three files from memory: a request's path is a key of a fixed table,
never a file name, so nothing outside the table can be read whatever the path says.  Only GET
and HEAD are answered; a ``Host`` that is not this server's (a DNS-rebinding page) and a
websocket from another origin are refused.  It binds 127.0.0.1 unless told otherwise.

``/ws`` is the websocket (trio-websocket over the same TCP stream: the request bytes already
read are handed back to it).  What a page sends on it is never evaluated: in a live session any
message means "drawn, send the next frame"; in a replay only ``frame N`` (digits) is understood,
anything else is ignored.  At most two frames are in flight per live page (one per replay
request), so a slow page receives fewer, later frames and nothing queues up, and a page that
stops answering costs nothing.
"""

from __future__ import annotations

import json
import re
from collections.abc import Awaitable, Callable
from importlib import resources
from pathlib import Path
from typing import Any

import trio
from trio_websocket import ConnectionClosed, WebSocketConnection, wrap_server_stream

from coach.monitor.live import LiveFeed
from coach.monitor.logfile import GameLog

__all__ = ["WebServer", "load_static", "live_session", "replay_session", "parse_http_address"]

MAX_HEAD = 8192
HEAD_TIMEOUT = 10.0
SEND_TIMEOUT = 10.0
MAX_CONNECTIONS = 64
IN_FLIGHT = 2  # frames a live page may hold undrawn: hides one round trip, queues nothing
_FILES = {"/": ("index.html", "text/html; charset=utf-8"),
          "/index.html": ("index.html", "text/html; charset=utf-8"),
          "/monitor.js": ("monitor.js", "text/javascript; charset=utf-8"),
          "/monitor.css": ("monitor.css", "text/css; charset=utf-8")}
_REQUEST = re.compile(rb"^([A-Z]{1,10}) (\S{1,2048}) HTTP/1\.[01]\r?$")
_FRAME_REQUEST = re.compile(r"^frame (\d{1,9})$")

Session = Callable[[WebSocketConnection], Awaitable[None]]


def load_static() -> dict[str, tuple[bytes, str]]:
    """The page's files, read once from the package (path -> (body, content type))."""
    base = resources.files("coach.monitor") / "static"
    return {path: ((base / name).read_bytes(), ctype) for path, (name, ctype) in _FILES.items()}


def parse_http_address(text: str) -> tuple[str, int]:
    """``HOST:PORT``, ``:PORT`` or ``PORT`` (host 127.0.0.1); ValueError with the reason."""
    host, sep, port = text.rpartition(":")
    if not sep:
        host, port = "", text
    host = host.strip("[]") or "127.0.0.1"
    if not port.isdigit() or not 0 <= int(port) <= 65535:
        raise ValueError(f"bad --http {text!r}: expected HOST:PORT, e.g. 127.0.0.1:8000")
    return host, int(port)


class _PageGone(Exception):
    """A page that took nothing for SEND_TIMEOUT seconds: its connection is closed."""


class _Replayed(trio.abc.Stream):
    """A TCP stream whose first bytes (the request head, already read) are read again."""

    def __init__(self, stream: trio.abc.Stream, head: bytes) -> None:
        self._stream = stream
        self._head = head

    async def send_all(self, data: bytes | bytearray | memoryview) -> None:
        await self._stream.send_all(data)

    async def wait_send_all_might_not_block(self) -> None:
        await self._stream.wait_send_all_might_not_block()

    async def receive_some(self, max_bytes: int | None = None) -> bytes | bytearray:
        if self._head:
            n = len(self._head) if max_bytes is None else max_bytes
            out, self._head = self._head[:n], self._head[n:]
            return out
        return await self._stream.receive_some(max_bytes)

    async def aclose(self) -> None:
        await self._stream.aclose()


class WebServer:
    """Serves the page and hands each websocket to ``session``."""

    def __init__(self, session: Session, static: dict[str, tuple[bytes, str]] | None = None,
                 max_connections: int = MAX_CONNECTIONS) -> None:
        self.session = session
        self.static = static if static is not None else load_static()
        self.max_connections = max_connections
        self.connections = 0
        self.host = "127.0.0.1"
        self.port = 0
        self.pages = 0  # websockets open now
        self.failures = 0  # connections that ended in an error (a vanished page, mostly)

    def _allowed_host(self, host: str) -> bool:
        if self.host in ("0.0.0.0", "::", ""):
            return True
        names = {self.host, "127.0.0.1", "localhost", "[::1]"}
        return host in {f"{n}:{self.port}" for n in names} or (self.port == 80 and host in names)

    async def serve(self, host: str, port: int,
                    task_status: trio.TaskStatus[int] = trio.TASK_STATUS_IGNORED) -> None:
        listeners = await trio.open_tcp_listeners(port, host=host)
        self.host = host
        self.port = listeners[0].socket.getsockname()[1]
        task_status.started(self.port)
        await trio.serve_listeners(self._handle, listeners)

    async def _handle(self, stream: trio.SocketStream) -> None:
        self.connections += 1
        try:
            if self.connections > self.max_connections:
                await _respond(stream, 503, b"too many connections\n", "text/plain")
            else:
                await self._handle_request(stream)
        except Exception:  # noqa: BLE001 - a page that vanishes mid-handshake, a reset, ...
            self.failures += 1  # one connection's failure never takes the server down
        finally:
            self.connections -= 1
            await trio.aclose_forcefully(stream)

    async def _handle_request(self, stream: trio.SocketStream) -> None:
        head = b""
        with trio.move_on_after(HEAD_TIMEOUT):
            while b"\r\n\r\n" not in head and len(head) <= MAX_HEAD:
                chunk = await stream.receive_some(4096)
                if not chunk:
                    return
                head += chunk
        end = head.find(b"\r\n\r\n")
        if end < 0 or end > MAX_HEAD:
            await _respond(stream, 431 if len(head) > MAX_HEAD else 408, b"", "text/plain")
            return
        answer = self.route(head)
        if answer is None:
            await self._websocket(_Replayed(stream, head))
        else:
            await _respond(stream, *answer)

    def route(self, head: bytes) -> tuple[int, bytes, str, list[tuple[str, str]], bool] | None:
        """The answer to a request head: (status, body, content type, extra headers, head
        only), or None for a websocket upgrade to accept.  Pure, so it is fuzzed alone."""
        text = "text/plain; charset=utf-8"
        lines = head.split(b"\r\n\r\n", 1)[0].split(b"\r\n")
        m = _REQUEST.match(lines[0])
        if not m:
            return 400, b"bad request\n", text, [], False
        method, target = m.group(1).decode(), m.group(2).decode("latin-1")
        headers: dict[str, str] = {}
        for line in lines[1:]:
            name, sep, value = line.partition(b":")
            if sep:
                headers[name.strip().lower().decode("latin-1")] = value.strip().decode("latin-1")
        host = headers.get("host", "")
        if not self._allowed_host(host):
            return 421, b"wrong host\n", text, [], False
        path = target.split("?", 1)[0].split("#", 1)[0]
        if path == "/ws" and headers.get("upgrade", "").lower() == "websocket":
            origin = headers.get("origin")
            if origin is not None and origin not in (f"http://{host}", f"https://{host}"):
                return 403, b"cross-origin websocket refused\n", text, [], False
            return None
        if method not in ("GET", "HEAD"):
            return 405, b"method not allowed\n", text, [("Allow", "GET, HEAD")], False
        entry = self.static.get(path)
        if entry is None:
            return 404, b"not found\n", text, [], method == "HEAD"
        body, ctype = entry
        csp = (f"default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
               f"connect-src 'self' ws://{host}; frame-ancestors 'none'; base-uri 'none'")
        return 200, body, ctype, [("Content-Security-Policy", csp)], method == "HEAD"

    async def _websocket(self, stream: trio.abc.Stream) -> None:
        async with trio.open_nursery() as nursery:
            request = await wrap_server_stream(nursery, stream, message_queue_size=4,
                                               max_message_size=256)
            ws = await request.accept()
            self.pages += 1
            try:
                await self.session(ws)
            except* (ConnectionClosed, _PageGone):
                pass  # the page left, or stopped taking messages
            finally:
                self.pages -= 1
                with trio.move_on_after(1) as cleanup:
                    cleanup.shield = True
                    await ws.aclose()
                nursery.cancel_scope.cancel()


_REASONS = {200: "OK", 400: "Bad Request", 403: "Forbidden", 404: "Not Found",
            405: "Method Not Allowed", 408: "Request Timeout", 421: "Misdirected Request",
            431: "Request Header Fields Too Large", 503: "Service Unavailable"}


async def _respond(stream: trio.abc.Stream, status: int, body: bytes, ctype: str,
                   extra: list[tuple[str, str]] | None = None, head_only: bool = False) -> None:
    headers = [("Content-Type", ctype), ("Content-Length", str(len(body))),
               ("Cache-Control", "no-store"), ("X-Content-Type-Options", "nosniff"),
               ("Referrer-Policy", "no-referrer"), ("Connection", "close"), *(extra or [])]
    text = f"HTTP/1.1 {status} {_REASONS.get(status, 'Error')}\r\n" + "".join(
        f"{k}: {v}\r\n" for k, v in headers) + "\r\n"
    with trio.move_on_after(SEND_TIMEOUT):
        await stream.send_all(text.encode("latin-1") + (b"" if head_only else body))


async def _send(ws: WebSocketConnection, text: str) -> None:
    """Send, or close a page that has not taken a message for SEND_TIMEOUT seconds."""
    with trio.move_on_after(SEND_TIMEOUT) as scope:
        await ws.send_message(text)
    if scope.cancelled_caught:
        raise _PageGone()


def live_session(feed: LiveFeed) -> Session:
    """A page watching a live game: hello, the last messages, then frames, at most IN_FLIGHT
    of them not yet acknowledged (the page acknowledges each when it draws); status,
    parameter and message changes go out as they come."""

    async def run(ws: WebSocketConnection) -> None:
        credit = IN_FLIGHT
        acked = trio.Event()

        async def read_acks(cancel: trio.CancelScope) -> None:
            nonlocal credit
            try:
                while True:
                    await ws.get_message()  # whatever it says: "drawn"
                    credit = min(IN_FLIGHT, credit + 1)
                    acked.set()
            except ConnectionClosed:
                cancel.cancel()

        params = feed.params_count
        await _send(ws, feed.hello_json())
        await _send(ws, feed.status_json())
        status = feed.status_count
        msgs = max(0, feed.msg_count - 30)
        shows = -1
        async with trio.open_nursery() as nursery:
            nursery.start_soon(read_acks, nursery.cancel_scope)
            while True:
                sent = False
                if feed.params_count != params:
                    params = feed.params_count
                    await _send(ws, feed.hello_json())
                    sent = True
                if feed.status_count != status:
                    status = feed.status_count
                    await _send(ws, feed.status_json())
                    sent = True
                if feed.msg_count != msgs:
                    batch = feed.msgs_after(msgs)
                    msgs = feed.msg_count
                    if batch:
                        await _send(ws, batch)
                        sent = True
                if feed.shows != shows:
                    if credit == 0:  # the page has not drawn what it has: wait for it
                        acked = trio.Event()
                        await acked.wait()
                        continue
                    shows = feed.shows
                    frame = feed.frame_json()
                    if frame is not None:
                        credit -= 1
                        await _send(ws, frame)
                    continue
                if not sent:
                    await feed.wait_change()

    return run


def replay_session(log: GameLog, start: int = 0, extra: dict[str, Any] | None = None) -> Session:
    """A page replaying a log: the log's summary, then the frame each ``frame N`` asks for."""
    summary = json.dumps({**log.summary(), "start": start, **(extra or {})},
                         separators=(",", ":"))
    hello = json.dumps({"type": "hello", "mode": "replay", "source": Path(log.path).name,
                        "protocol": log.format, "field": log.state.hello()},
                       separators=(",", ":"))

    async def run(ws: WebSocketConnection) -> None:
        await _send(ws, hello)
        await _send(ws, summary)
        while True:
            m = _FRAME_REQUEST.match(str(await ws.get_message()))
            if m:
                await _send(ws, log.frame(int(m.group(1))))

    return run
