"""What the fuzz soak check (bench/soak/fuzz.py) found, each pinned by a test.

A trainer may move the ball to nan or inf (rcssserver's sscanf reads them), a client may flood,
send a 20 KB nesting inside a zlib stream, or ask for ``(dispinit version inf)``: the server
must go on as rcssserver does, never crash, hang or stop its cycle.
"""

from __future__ import annotations

import math
import socket
import time

import numpy as np

from server.logs.monitor import _i16, _i32
from server.net import netio
from server.net.netio import Poller
from server.net.player_parser import parse_player_commands
from server.physics.vecmath import INT_INDEFINITE, int_cast, rint_int
from server.sensors.see_numtext import write_g
from tests.serverproc import running_server


def test_write_g_prints_inf_instead_of_looping_for_ever() -> None:
    buf = np.zeros(32, dtype=np.uint8)
    for v, text in ((math.inf, b"inf"), (-math.inf, b"-inf"), (math.nan, b"nan"),
                    (1e308, b"1e+308"), (12.5, b"12.5")):
        assert bytes(buf[:write_g(v, buf, 0)]) == text


def test_c_casts_of_nan_and_inf_are_x86s_int_min() -> None:
    assert int_cast(math.inf) == rint_int(math.nan) == INT_INDEFINITE == _i32(math.inf)
    assert _i16(math.inf) == 0 and _i16(-3.0) == -3 and _i32(1e300) == INT_INDEFINITE
    assert rint_int(2.5) == 2 and int_cast(-2.7) == -2


def test_a_deep_nesting_is_refused_at_its_second_token() -> None:
    t0 = time.perf_counter()
    assert parse_player_commands("(" * 20_000 + "dash 1" + ")" * 20_000) == ((), True)
    assert time.perf_counter() - t0 < 0.5  # it took over half a second when lexed whole


def test_a_drain_stops_after_its_budget_and_goes_on_with_the_next_socket(monkeypatch) -> None:
    seen: list[str] = []
    monkeypatch.setattr(netio, "DRAIN_BUDGET", 10)

    def slow(name: str):
        def handle(data: bytes, addr) -> None:
            seen.append(name)
        return handle

    poller = Poller()
    a = poller.open_socket("127.0.0.1", 0, slow("a"))
    b = poller.open_socket("127.0.0.1", 0, slow("b"))
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        for _ in range(40):
            tx.sendto(b"x", a.getsockname())
            tx.sendto(b"x", b.getsockname())
        time.sleep(0.05)
        first = poller.drain()
        assert first == 10  # cut short by the budget
        poller.drain()
        assert "b" in seen  # the flood on a's socket does not starve b
        while poller.drain():
            pass
        assert len(seen) == 80
    finally:
        tx.close()
        poller.close()


def test_a_ball_at_inf_and_odd_versions_keep_the_server_running() -> None:
    with running_server(["server::synch_mode=false", "server::coach=true"], seed=3) as srv:
        socks = []
        try:
            def udp(text: str, port: int) -> tuple[socket.socket, bytes, tuple]:
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                socks.append(s)
                s.settimeout(5)
                s.bind(("127.0.0.1", 0))
                s.sendto(text.encode() + b"\0", ("127.0.0.1", port))
                data, addr = s.recvfrom(65536)
                return s, data, addr

            _, reply, _ = udp("(dispinit version inf)", srv.port)
            assert reply == b"(error illegal_client_version)\0"
            mon, _, _ = udp("(dispinit version 1)", srv.port)  # binary shows
            player, _, paddr = udp("(init Left (version 19))", srv.port)
            trainer, _, taddr = udp("(init (version 19))", srv.coach_port)
            trainer.sendto(b"(eye on)\0", taddr)
            trainer.sendto(b"(change_mode play_on)\0", taddr)
            trainer.sendto(b"(move (ball) inf -inf 1e308 nan)\0", taddr)
            player.sendto(b"(pointto 10 1e308)\0", paddr)
            deadline = time.monotonic() + 5
            bodies = 0
            while time.monotonic() < deadline and bodies < 5:
                data, _ = player.recvfrom(65536)
                bodies += data.startswith(b"(sense_body ")
            assert bodies == 5
            mon.settimeout(5)
            assert mon.recvfrom(65536)[0]  # shows still built
            out = "".join(srv.lines)
            assert "Traceback" not in out and "error in cycle phase" not in out, out
            assert srv.proc.poll() is None
        finally:
            for s in socks:
                s.close()


def test_a_gaussian_see_of_a_nan_world_prints_as_c_does() -> None:
    from server.cli import build_stadium
    from server.physics.world import enable_player
    from server.sensors import vision

    st = build_stadium(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                        "server::game_logging=false", "server::text_logging=false"],
                       use_conf=False)  # no log files in the checkout
    try:
        w = st.world
        for s in (0, 1):
            enable_player(w, s, st.sp, st.player_types, 0, False)
            w.pos[s] = (s - 5.0, 3.0)
        w.neck[0] = math.inf
        w.ball_pos[:] = math.nan
        text = vision.see_messages_world(w, [0], [19.0], st.sp, st.rng,
                                         visible_angles=[120.0], gaussian=[True])[0]
        assert text.startswith("(see 0 ") and "-2147483648" in text
    finally:
        st.close()
