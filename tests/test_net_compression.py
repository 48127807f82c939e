"""``(compression N)``: rcssserver's zlib transport (server/net/compression.py), unit by unit and
over real sockets with a client that inflates what it receives.

The exact replies of every client kind are compared with rcssserver 19.0.0 in the differential
suite (scenarios ``compression_v15``, ``compression_v19``, ``compression_coaches``).
"""

from __future__ import annotations

import socket
import time
import zlib

from hypothesis import given, settings
from hypothesis import strategies as st

from server.net.compression import deflate_datagram, inflate_datagram, scanf_level
from tests.serverproc import running_server


def _sync_stream(data: bytes, level: int = 6) -> bytes:
    c = zlib.compressobj(level)
    return c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH)


def test_each_datagram_is_its_own_sync_flushed_stream() -> None:
    msg = b"(sense_body 0 (view_mode high normal))\0"
    for level in range(10):
        out = deflate_datagram(msg, level)
        assert out[:1] == b"x" and out.endswith(b"\0\0\xff\xff"), level
        assert zlib.decompressobj().decompress(out) == msg
    # level 0 still sends a zlib stream (stored blocks): only a negative level is off
    assert msg in deflate_datagram(msg, 0)


def test_inflate_keeps_what_zlib_produced() -> None:
    text = b"(turn 45)(dash 70)(turn_neck 20)\0"
    assert inflate_datagram(zlib.compress(text)) == text  # a finished stream
    assert inflate_datagram(_sync_stream(text)) == text  # a sync-flushed one
    assert inflate_datagram(zlib.compress(text) + b"trailing") == text
    cut = inflate_datagram(_sync_stream(text)[:12])
    assert cut and text.startswith(cut) and cut != text  # truncated: the text so far
    assert inflate_datagram(b"(dash 100)\0") == b""  # plain text is not a zlib stream
    assert inflate_datagram(b"\x78\x9c") == b""
    assert inflate_datagram(b"") == b""
    # valid deflate data followed by garbage: the part before the error
    broken = _sync_stream(text, 0)[:-4] + b"\xff" * 8
    assert inflate_datagram(broken).startswith(b"(turn 45)")


@given(st.binary(max_size=400))
@settings(max_examples=300, deadline=None)
def test_inflate_never_raises(data: bytes) -> None:
    assert isinstance(inflate_datagram(data), bytes)
    assert isinstance(inflate_datagram(b"x\x9c" + data), bytes)


def test_scanf_level_reads_a_c_int() -> None:
    assert scanf_level("(compression 6)") == 6
    assert scanf_level(" ( compression   -3 )") == -3
    assert scanf_level("(compression +9") == 9  # sscanf does not need the ")"
    assert scanf_level("(compression)") is None
    assert scanf_level("(compression x)") is None
    assert scanf_level("(compression 99999999999)") == 1215752191  # long, then cast to int
    # 5,000 digits: strtol clamps to LONG_MAX (Python's int() would raise past 4,300 digits)
    assert scanf_level("(compression " + "9" * 5000 + ")") == -1
    assert scanf_level("(compression -" + "9" * 5000 + ")") == 0


def _recv_all(sock: socket.socket, until, timeout: float = 10.0) -> list[bytes]:  # noqa: ANN001
    """Datagrams (inflated when they are zlib streams) until ``until(text)`` holds for one."""
    got: list[bytes] = []
    deadline = time.monotonic() + timeout
    while True:
        left = deadline - time.monotonic()
        assert left > 0, f"no matching datagram; got {got[-5:]}"
        sock.settimeout(left)
        data, addr = sock.recvfrom(65536)
        if data[:1] == b"x":
            data = b"(zlib)" + zlib.decompressobj().decompress(data)
        got.append(data)
        if until(data):
            return got


def test_a_player_talks_zlib_and_survives_garbage() -> None:
    with running_server(["server::synch_mode=false"], reference=False, seed=3) as srv:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind(("127.0.0.1", 0))
            sock.sendto(b"(init ZipTeam (version 19))\0", ("127.0.0.1", srv.port))
            sock.settimeout(10)
            data, own = sock.recvfrom(65536)
            assert data.startswith(b"(init l 1 ")
            sock.sendto(b"(compression 6)\0", own)
            _recv_all(sock, lambda d: d == b"(ok compression 6)\0")  # the reply is still plain
            later = _recv_all(sock, lambda d: d.startswith(b"(zlib)(sense_body "))
            assert later[-1].endswith(b"\0")
            for bad in (b"(score)\0", b"\x00\x11\x22", b"x\x9c", b"x\x9c\xff\xff\xff\xff",
                        _sync_stream(b"(score)(turn 10)\0")[:9], b"x" * 8192):
                sock.sendto(bad, own)
            sock.sendto(_sync_stream(b"(score)\0"), own)
            _recv_all(sock, lambda d: d.startswith(b"(zlib)(score "))
            sock.sendto(zlib.compress(b"(compression -1)\0"), own)
            _recv_all(sock, lambda d: d == b"(zlib)(ok compression -1)\0")
            _recv_all(sock, lambda d: d.startswith(b"(sense_body "))  # plain again
            sock.sendto(b"(score)\0", own)
            _recv_all(sock, lambda d: d.startswith(b"(score "))
        finally:
            sock.close()
        assert srv.proc.poll() is None, "the server is still up"
