"""The poller's read and send batching, on real UDP sockets on 127.0.0.1.

A read after a block stops at a client's ``(done)`` (what it sends after waits for the next
read), and the deferred sends leave grouped by socket, each socket's in the order made.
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


def test_deferred_sends_leave_grouped_by_socket_in_their_own_order() -> None:
    poller = Poller()
    a, b = _peer(), _peer()
    sa = poller.open_socket("127.0.0.1", 0, lambda d, x: None, peer=a.getsockname())
    sb = poller.open_socket("127.0.0.1", 0, lambda d, x: None, peer=b.getsockname())
    try:
        poller.defer = True
        # a cycle queues every sense_body, then every see, then every think
        for kind in ("sense_body", "see", "think"):
            poller.send(sa, f"({kind} a)".encode(), a.getsockname())
            poller.send(sb, f"({kind} b)".encode(), b.getsockname())
        time.sleep(0.05)
        a.setblocking(False)
        with pytest.raises(BlockingIOError):  # queued, not sent
            a.recv(100)
        a.settimeout(2.0)
        poller.flush()
        got_a = [a.recv(100) for _ in range(3)]
        got_b = [b.recv(100) for _ in range(3)]
        assert got_a == [b"(sense_body a)", b"(see a)", b"(think a)"]
        assert got_b == [b"(sense_body b)", b"(see b)", b"(think b)"]
        assert poller.stats.sent == 6
    finally:
        poller.close()
        a.close()
        b.close()


def test_grouping_sends_each_client_its_cycle_back_to_back() -> None:
    from server.net import netio

    s1, s2 = object(), object()
    queue = [(s1, b"1a", ("h", 1)), (s2, b"2a", ("h", 2)), (s1, b"1b", ("h", 1)),
             (s2, b"2b", ("h", 2)), (s1, b"1c", ("h", 1))]
    out = netio._by_socket(queue)  # type: ignore[arg-type]
    assert [d for _, d, _ in out] == [b"1a", b"1b", b"1c", b"2a", b"2b"]
    one = [(s1, b"x", ("h", 1)), (s1, b"y", ("h", 1)), (s1, b"z", ("h", 1))]
    assert netio._by_socket(one) == one  # type: ignore[arg-type]
