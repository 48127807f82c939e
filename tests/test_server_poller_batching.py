"""The poller's read batching and its sends, on real UDP sockets on 127.0.0.1.

A read after a block stops at a client's ``(done)`` (what it sends after waits for the next
read); a send goes out at once, in the order made.
"""

from __future__ import annotations

import socket
import time

import pytest

from server.net.netio import Poller


def _peer() -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(2.0)
    return s


def _wait_readable(poller: Poller, n: int) -> list[tuple[int, int]]:
    """Block until ``n`` sockets are reported (the datagrams are on loopback at once, but a
    loaded machine may deliver them a moment later)."""
    deadline = time.monotonic() + 5.0
    ready: list[tuple[int, int]] = []
    while len(ready) < n and time.monotonic() < deadline:
        ready = poller.block(0.2)
    return ready


@pytest.fixture
def one_client():
    """A poller and a peer socket of its own, as a client has: (poller, peer)."""
    poller = Poller()
    peer = _peer()
    yield poller, peer
    poller.close()
    peer.close()


def test_a_read_after_a_block_stops_at_the_done_and_the_rest_comes_next(one_client) -> None:
    poller, peer = one_client
    seen: list[bytes] = []

    def handler(data: bytes, addr: tuple[str, int]) -> bool:
        seen.append(data)
        return data == b"(done)\0"

    sock = poller.open_socket("127.0.0.1", 0, handler, peer=peer.getsockname())
    for text in (b"(turn 10)\0", b"(done)\0", b"(say hello)\0"):
        peer.sendto(text, sock.getsockname())
    ready = _wait_readable(poller, 1)
    assert poller.drain(ready) == 2
    assert seen == [b"(turn 10)\0", b"(done)\0"]
    assert poller.drain() == 1  # a full read takes what came after the (done)
    assert seen[-1] == b"(say hello)\0"
    assert poller.drain() == 0


def test_a_full_read_does_not_stop_at_a_done(one_client) -> None:
    poller, peer = one_client
    sock = poller.open_socket("127.0.0.1", 0, lambda d, a: True, peer=peer.getsockname())
    for i in range(3):
        peer.sendto(b"(done)%d\0" % i, sock.getsockname())
    _wait_readable(poller, 1)
    assert poller.drain() == 3


def test_sends_go_out_at_once_in_the_order_made() -> None:
    poller = Poller()
    a, b = _peer(), _peer()
    sa = poller.open_socket("127.0.0.1", 0, lambda d, x: None, peer=a.getsockname())
    sb = poller.open_socket("127.0.0.1", 0, lambda d, x: None, peer=b.getsockname())
    try:
        poller.send(sa, b"(sense_body a)", a.getsockname())
        assert a.recv(100) == b"(sense_body a)"  # no read or wait in between: sent at once
        for kind in ("see", "think"):
            poller.send(sa, f"({kind} a)".encode(), a.getsockname())
            poller.send(sb, f"({kind} b)".encode(), b.getsockname())
        assert [a.recv(100) for _ in range(2)] == [b"(see a)", b"(think a)"]
        assert [b.recv(100) for _ in range(2)] == [b"(see b)", b"(think b)"]
        assert poller.stats.sent == 5
        b.close()
        poller.close_socket(sb)
        poller.send(sb, b"(think b)", ("127.0.0.1", 9))  # a closed socket: dropped, counted
        assert poller.stats.send_failed == 1 and poller.stats.sent == 5
    finally:
        poller.close()
        a.close()
