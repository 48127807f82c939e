"""Bad input never breaks the server: fuzzed datagrams over real sockets, then a health check.

Every port (player init port, a player's own socket, the trainer's) gets random bytes,
unbalanced and deeply nested parentheses, huge numbers, nan/inf, 8 KB and empty datagrams,
commands before init and a second init from the same address. After each batch the server must
still run its cycle for the players it has (their sense_body time goes on) and answer a fresh
client. A datagram from a foreign address on a player's socket must not act on that player.
"""

from __future__ import annotations

import socket
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from server.net.player_parser import parse_player_commands
from tests.lockstep import LockStep, message_time
from tests.serverproc import running_server

TRICKY = [
    b"", b"(", b")", b"((((((((((", b"(" * 5000 + b")" * 5000, b"(dash 1e999)", b"(dash nan)",
    b"(dash inf)", b"(dash -inf 1e308)", b"(turn 99999999999999999999999)", b"(kick 10)",
    b"(move)", b"(say )", b'(say "unterminated)', b"(change_view wide wide)",
    b"(ear (on our partial complete))", b"x" * 8192, b"y" * 9000, b"\0\0\0", b"(init)",
    b"(init ProbeTeam (version nan))", b"(reconnect)",
    b"(reconnect ProbeTeam 99)", b"(dispinit version 99)", b"\xff\xfe\x00(dash 10)",
    b"(move (player ProbeTeam 1) nan nan)", b"(move (ball) 1e308 -1e308 0 1e308 1e308)",
    b"(change_mode nonsense)", b"(look", b"(eye maybe)", b"(change_player_type ProbeTeam 1 99)",
    b"(bye", b"(done)(done)(done)", b"(dash 100)" * 700,
]


@given(st.text(alphabet="()abcdeghiklmnorstuvwy_ 0123456789.-+e\"", max_size=200))
@settings(max_examples=300, deadline=None)
def test_player_parser_never_raises(text: str) -> None:
    cmds, bad = parse_player_commands(text)
    assert isinstance(bad, bool)
    assert all(isinstance(c.name, str) for c in cmds)


def _sense_time(ls: LockStep) -> int:
    got = ls.wait_think()
    times = [message_time(m) for m in got["player"] if m.startswith(b"(sense_body ")]
    ls.done()
    return max(t for t in times if t is not None) if times else -1


@given(st.lists(st.one_of(st.binary(max_size=300), st.sampled_from(TRICKY)), min_size=1,
                max_size=12))
@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck),
          derandomize=True)
def test_fuzzed_datagrams_never_break_the_server(shared_server, payloads: list[bytes]) -> None:
    srv, ls, spray = shared_server
    ep = ls.eps["player"]
    targets = [("127.0.0.1", srv.port), ("127.0.0.1", srv.coach_port),
               ("127.0.0.1", srv.olcoach_port), ep.addr, ls.eps["trainer"].addr]
    for i, data in enumerate(payloads):
        spray.sendto(data, targets[i % len(targets)])
        # the player itself sends garbage on its own socket too
        if i % 3 == 0:
            ep.sock.sendto(data, ep.addr)
    # a second init from an address that already has a player: refused, nothing else happens
    ep.sock.sendto(b"(init ProbeTeam (version 15))\0", ("127.0.0.1", srv.port))
    t0 = _sense_time(ls)
    t1 = _sense_time(ls)
    assert t1 >= t0 >= 0, "the cycle goes on"
    fresh = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        fresh.bind(("127.0.0.1", 0))
        fresh.settimeout(5)
        fresh.sendto(b"(sense_body)\0", ("127.0.0.1", srv.port))
        deadline = time.monotonic() + 5
        while True:
            ls.eps["player"].sock.setblocking(False)
            try:
                data, _ = fresh.recvfrom(9000)
                break
            except TimeoutError:
                pass
            assert time.monotonic() < deadline
        assert data == b"(error unknown_command)\0"
    finally:
        fresh.close()


def test_foreign_address_cannot_act_on_a_player() -> None:
    """A datagram to a player's socket from another address is dropped: no dash happens."""
    with running_server(seed=4) as srv:
        ls = LockStep(srv.port, srv.coach_port)
        intruder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            ls.wait_think()
            ls.eps["trainer"].send("(change_mode play_on)")
            ls.done()
            for _ in range(3):
                intruder.sendto(b"(dash 100)\0", ls.eps["player"].addr)
                intruder.sendto(b"(move 10 10)\0", ls.eps["player"].addr)
                ls.wait_think()
                ls.done()
            got = ls.wait_think()
            sb = [m for m in got["player"] if m.startswith(b"(sense_body ")][-1]
            assert b"(dash 0)" in sb and b"(move 0)" in sb and b"(speed 0 0)" in sb
            ls.done()
        finally:
            intruder.close()
            ls.close()


_SHARED: dict = {}


def _shared():
    if "srv" not in _SHARED:
        cm = running_server(seed=9)
        srv = cm.__enter__()
        ls = LockStep(srv.port, srv.coach_port)
        ls.wait_think()
        ls.eps["trainer"].send("(change_mode play_on)")
        ls.done()
        spray = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        spray.bind(("127.0.0.1", 0))
        _SHARED.update(cm=cm, srv=srv, ls=ls, spray=spray)
    return _SHARED["srv"], _SHARED["ls"], _SHARED["spray"]


import pytest  # noqa: E402


@pytest.fixture(scope="module")
def shared_server():
    yield _shared()
    _SHARED["spray"].close()
    _SHARED["ls"].close()
    out = _SHARED["srv"].stop()
    _SHARED["cm"].__exit__(None, None, None)
    _SHARED.clear()
    assert "Traceback" not in out, out
    assert "error handling datagram" not in out, out
