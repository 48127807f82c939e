"""Bad input to the browser monitor: a monitor port that never answers, hostile HTTP requests
and websockets, many pages that never read or vanish, garbage datagrams and log lines.

None of these needs a browser: HTTP and websocket clients here are raw sockets and
trio-websocket, so they can misbehave on purpose."""

from __future__ import annotations

import json
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import trio
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from trio_websocket import open_websocket_url

from coach.monitor.frames import FrameError, GameState
from coach.monitor.live import LiveFeed
from coach.monitor.logfile import LogError, read_log
from coach.monitor.web import WebServer, load_static, parse_http_address
from tests.serverproc import ROOT, free_udp_ports, running_server
from tests.webmonitor_harness import DATA, ShowRecorder, web_process


# ---------------------------------------------------------------------------- no answer
def test_a_monitor_port_that_never_answers_is_retried_without_a_traceback() -> None:
    hole = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # takes datagrams, never answers
    hole.bind(("127.0.0.1", 0))
    port = hole.getsockname()[1]
    try:
        with web_process(["monitor", "--port", str(port), "--http", "127.0.0.1:0"]) as mon:
            url = mon.wait_url()
            line = mon.wait_stderr("no answer")
            assert re.fullmatch(rf"monitor: no answer from 127\.0\.0\.1:{port} after \d+ s; "
                                r"retrying every 1 s \(is a soccer server running there\?\)\n",
                                line)
            status = trio.run(_first_status, url)
            assert status.startswith(f"waiting for the server at 127.0.0.1:{port}: no answer")
            hole.settimeout(5)
            asked = {hole.recvfrom(100)[0] for _ in range(3)}  # it keeps asking
            assert asked <= {b"(dispinit version -1)\0", b"(dispinit version 5)\0"}
            assert mon.stop() == 0
            assert "Traceback" not in mon.stderr
    finally:
        hole.close()


async def _first_status(url: str) -> str:
    async with open_websocket_url(url.replace("http://", "ws://") + "ws") as ws:
        while True:
            msg = json.loads(await ws.get_message())
            if msg["type"] == "status":
                return msg["text"]


def test_connect_timeout_gives_up_with_one_line() -> None:
    (port,) = free_udp_ports(1)  # nobody there: ICMP port unreachable
    r = subprocess.run([sys.executable, "-m", "coach.cli", "monitor", "--port", str(port),
                        "--http", "127.0.0.1:0", "--connect-timeout", "2"], cwd=ROOT,
                       capture_output=True, text=True, timeout=90)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    assert r.stderr.splitlines()[-1] == (f"rolesoccer monitor: no monitor answer from "
                                         f"127.0.0.1:{port} in 2 s (no answer)")


@pytest.mark.parametrize("args,message", [
    (["--http", "127.0.0.1:http"], "bad --http"),
    (["--http", "1.2.3.4:70000"], "bad --http"),
    (["--port", "0"], "bad --port"),
    (["--protocol", "7"], "invalid choice"),
])
def test_monitor_usage_errors_are_one_line_exit_2(args: list[str], message: str) -> None:
    r = subprocess.run([sys.executable, "-m", "coach.cli", "monitor", *args], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and message in r.stderr and r.stderr.count("\n") == 1


def test_http_binds_loopback_by_default() -> None:
    from coach.cli import build_parser

    for command in (["monitor"], ["replay", "x.rcg"]):
        args = build_parser().parse_args(command)
        assert parse_http_address(args.http) == ("127.0.0.1", 8000)
    assert parse_http_address(":0") == ("127.0.0.1", 0)
    assert parse_http_address("0") == ("127.0.0.1", 0)


# ---------------------------------------------------------------------------- HTTP
async def _request(port: int, raw: bytes) -> tuple[int, dict[str, str], bytes]:
    stream = await trio.open_tcp_stream("127.0.0.1", port)
    async with stream:
        await stream.send_all(raw)
        data = b""
        with trio.move_on_after(10):
            while chunk := await stream.receive_some(65536):
                data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    headers = dict(line.split(": ", 1) for line in lines[1:])
    return int(lines[0].split()[1]), headers, body


async def _nothing(ws) -> None:
    await trio.sleep_forever()


async def test_http_serves_only_its_own_files() -> None:
    web = WebServer(_nothing)
    static = load_static()
    async with trio.open_nursery() as nursery:
        port = await nursery.start(web.serve, "127.0.0.1", 0)
        host = f"Host: 127.0.0.1:{port}\r\n"

        async def get(path: str, extra: str = "", method: str = "GET"):
            return await _request(port, f"{method} {path} HTTP/1.1\r\n{host}{extra}\r\n"
                                  .encode("latin-1"))

        status, headers, body = await get("/")
        assert status == 200 and body == static["/"][0]
        assert headers["Content-Type"].startswith("text/html")
        assert "default-src 'none'" in headers["Content-Security-Policy"]
        assert headers["X-Content-Type-Options"] == "nosniff"
        for path in ("/monitor.js", "/monitor.css", "/index.html", "/monitor.js?v=2"):
            assert (await get(path))[0] == 200
        status, headers, body = await get("/", method="HEAD")
        assert status == 200 and body == b"" and int(headers["Content-Length"]) > 0
        for path in ("/../coach/cli.py", "/static/index.html", "/%2e%2e/%2e%2e/etc/passwd",
                     "/etc/passwd", "//etc/passwd", "/index.html/../../pyproject.toml",
                     "/monitor.js/", "/MONITOR.JS", "/C:\\windows\\win.ini", "/frames.py",
                     "/__init__.py", "/ws"):
            status, _, body = await get(path)
            assert (status, body) == (404, b"not found\n"), path
        assert (await get("/", method="POST"))[0] == 405
        assert (await get("/", method="DELETE"))[0] == 405
        assert (await _request(port, b"hello\r\n\r\n"))[0] == 400
        assert (await _request(port, b"GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n"))[0] == 421
        assert (await _request(port, b"GET / HTTP/1.1\r\n\r\n"))[0] == 421
        huge = b"GET / HTTP/1.1\r\n" + b"X: " + b"a" * 9000 + b"\r\n\r\n"
        assert (await _request(port, huge))[0] == 431
        ws = ("GET /ws HTTP/1.1\r\n" + host + "Upgrade: websocket\r\nConnection: Upgrade\r\n"
              "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n")
        status, _, _ = await _request(port, (ws + "Origin: http://evil.example\r\n\r\n").encode())
        assert status == 403
        nursery.cancel_scope.cancel()


async def test_a_silent_client_is_closed_after_the_head_timeout(monkeypatch) -> None:
    import coach.monitor.web as web_module

    monkeypatch.setattr(web_module, "HEAD_TIMEOUT", 0.5)
    web = WebServer(_nothing)
    async with trio.open_nursery() as nursery:
        port = await nursery.start(web.serve, "127.0.0.1", 0)
        status, _, _ = await _request(port, b"GET / HTTP/1.1\r\n")  # never ends its head
        assert status == 408
        nursery.cancel_scope.cancel()


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(max_size=300), st.text(max_size=60))
def test_no_request_reaches_anything_but_the_page(junk: bytes, path: str) -> None:
    web = WebServer(_nothing, static=load_static())
    web.port = 8000
    allowed = {"/", "/index.html", "/monitor.js", "/monitor.css"}
    for head in (junk, f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n".encode()):
        answer = web.route(head)
        if answer is None:
            pytest.fail(f"websocket accepted for {head!r}")
        if answer[0] == 200:
            target = head.split(b"\r\n", 1)[0].split(b" ")[1].decode("latin-1")
            assert target.split("?", 1)[0].split("#", 1)[0] in allowed, head
            assert answer[1] in {v[0] for v in web.static.values()}


# ---------------------------------------------------------------------------- many pages
async def _hostile_pages(url: str, seconds: float, recorder: ShowRecorder) -> list[tuple[int, int]]:
    """40 bad pages (never read, vanish mid-handshake, spam junk) and one good one, for
    ``seconds``; returns, for each frame the good page got, its cycle and the server's cycle
    (as the test's own monitor saw it) when it arrived."""
    ws_url = url.replace("http://", "ws://") + "ws"
    port = int(url.rsplit(":", 1)[1].strip("/"))
    good: list[tuple[int, int]] = []

    async def never_reads() -> None:
        async with open_websocket_url(ws_url):
            await trio.sleep_forever()

    async def vanishes() -> None:
        for _ in range(3):
            s = socket.socket()
            s.connect(("127.0.0.1", port))
            s.sendall((f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                       "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                       "Sec-WebSocket-Version: 13\r\n\r\n").encode())
            await trio.sleep(0.3)
            s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, b"\1\0\0\0\0\0\0\0")  # RST
            s.close()

    async def spams() -> None:
        async with open_websocket_url(ws_url) as ws:
            for i in range(400):  # paced: the good page shares this process's event loop
                await ws.send_message("frame 99999999999" if i % 2 else "x" * 200)
                await trio.sleep(0.01)

    async def good_page() -> None:
        async with open_websocket_url(ws_url) as ws:
            while True:
                msg = json.loads(await ws.get_message())
                if msg["type"] == "frame":
                    good.append((msg["t"], recorder.last_time))
                    await ws.send_message("next")

    async with trio.open_nursery() as nursery:
        for _ in range(20):
            nursery.start_soon(never_reads)
        for _ in range(10):
            nursery.start_soon(vanishes)
        for _ in range(10):
            nursery.start_soon(spams)
        nursery.start_soon(good_page)
        await trio.sleep(seconds)
        nursery.cancel_scope.cancel()
    return good


def test_many_pages_and_vanished_pages_never_hold_the_game_back() -> None:
    args = ["server::synch_mode=false", "server::coach=true", "server::game_logging=false",
            "server::text_logging=false"]
    with running_server(args, seed=4, reference=False) as srv:
        trainer = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        trainer.bind(("127.0.0.1", 0))
        trainer.settimeout(5)
        trainer.sendto(b"(init (version 15))\0", ("127.0.0.1", srv.coach_port))
        _, taddr = trainer.recvfrom(65536)
        trainer.sendto(b"(change_mode play_on)\0", taddr)  # the clock runs, 10 cycles a second
        recorder = ShowRecorder(srv.port)
        try:
            with web_process(["monitor", "--port", str(srv.port), "--http", "127.0.0.1:0"]) as mon:
                url = mon.wait_url()
                mon.wait_stderr("connected to")
                t0, s0 = time.monotonic(), recorder.last_time
                good = trio.run(_hostile_pages, url, 5.0, recorder)
                t1, s1 = time.monotonic(), recorder.last_time
                assert mon.stop() == 0 and "Traceback" not in mon.stderr
        finally:
            recorder.close()
            trainer.close()
        out = srv.stop()
    # the good page kept getting the current cycle, one frame per cycle of a 10 Hz server
    cycles = [t for t, _ in good]
    assert len(good) >= 10 and cycles == sorted(cycles), good
    lags = sorted(now - t for t, now in good)
    assert lags[len(lags) // 2] <= 2, good  # median: what a page sees is the server's now
    # the server's clock ran at its own pace meanwhile (a loose bound: the machine is shared)
    assert s1 - s0 >= 0.5 * 10 * (t1 - t0)
    assert out.count("monitor connected") == 2  # the test's recorder and rolesoccer monitor


# ---------------------------------------------------------------------------- garbage
@settings(max_examples=400, deadline=None)
@given(st.one_of(st.text(max_size=200), st.binary(max_size=200).map(lambda b: b.decode("latin-1")),
                 st.sampled_from(["(show 1", "(show 1 ((b) 0 0 0 0) ((l 1) 0 0x1 1 2 3 4 5 6",
                                  '{"show":{"time":1}}', '{"show":[]}', '{"msg":{"time":"x"}}',
                                  "(show 1 (pm 99) (tm a b 0 0) ((b) nan inf 0 0))",
                                  '{"team":{"l":5}}', "(team 1 a b x y)", "(msg 1 1 nope)"])))
def test_garbage_records_raise_only_frame_error(text: str) -> None:
    g = GameState()
    try:
        kind, value = g.feed(text)
    except FrameError:
        return
    json.dumps(value)  # whatever was read can go to the page


def test_garbage_datagrams_never_break_the_live_feed() -> None:
    feed = LiveFeed("test")
    for text in ["(show 3 garbage", "hello", "", "{", '{"show":{"time":1}}', "(msg 1 x)"]:
        feed.push(text)
    assert feed.frame_json() is None and feed.bad >= 3
    good = json.loads((DATA / "rcss19_monitor_captures.json").read_text())["5"]
    for d in good:
        feed.push(d)
    frame = json.loads(feed.frame_json() or "null")
    assert frame["t"] == 319 and len(frame["p"]) == 22


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.integers(min_value=0, max_value=30_000), st.binary(max_size=40))
def test_damaged_logs_read_up_to_the_damage(tmp_path: Path, cut: int, noise: bytes) -> None:
    import gzip

    text = gzip.decompress((DATA / "rcss19_v6_goal.rcg.gz").read_bytes())[:150_000]
    path = tmp_path / "damaged.rcg"
    path.write_bytes(text[:len(text) - cut] + noise)
    try:
        log = read_log(path)
    except LogError:
        return
    assert log.frames and all(json.loads(log.frame(i))["i"] == i for i in (0, len(log.frames) - 1))
