"""zlib on a client's datagrams after ``(compression N)``, as rcssserver 19 built with zlib does.

``RemoteClient::setCompressionLevel``: a level 0-9 routes everything later sent to the client
through a ``gzstreambuf`` at that level; a negative level routes it back to the plain socket.
The reply ``(ok compression N)`` itself still goes out plain (it is sent before the switch).

Out: each datagram is one zlib stream of its own (``gzstreambuf::writeData``: ``deflate`` with
``Z_SYNC_FLUSH``, then ``deflateReset``), so it has the zlib header of its level and ends with
the sync-flush marker, without the Adler-32 trailer.  Level 0 still sends that stream (stored
blocks): only a negative level turns compression off.

In: while compression is on, every datagram from the client is inflated first
(``RemoteClient::processMsg`` with ``Decompressor::decompress``, a fresh stream per datagram,
``Z_SYNC_FLUSH``): whatever zlib produced before it stopped (the end of the stream, missing
input, or an error) is the message; nothing produced, nothing happens.  So a truncated stream
gives the text it had so far, plain text or garbage gives nothing, and no reply either.
"""

from __future__ import annotations

import re
import zlib

from server.net.init_parser import c_int

__all__ = ["deflate_datagram", "inflate_datagram", "scanf_level", "OFF"]

OFF = -1  # RemoteClient::M_comp_level before any (compression N)


def deflate_datagram(data: bytes, level: int) -> bytes:
    """One datagram as rcssserver's ``gzstreambuf`` sends it at ``level`` (0-9)."""
    c = zlib.compressobj(level)
    return c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH)


def inflate_datagram(data: bytes) -> bytes:
    """What rcssserver's ``Decompressor`` makes of one datagram: the output zlib produced before
    it stopped (at the end of the stream, at the end of the input, or at an error)."""
    d = zlib.decompressobj()
    try:
        return d.decompress(data)
    except zlib.error:
        pass
    # Python drops the partial output on an error; zlib's inflate keeps it.  Feed the bytes one
    # by one (a datagram is at most 8 KiB, and only a broken one takes this path) to get it.
    d = zlib.decompressobj()
    out = []
    for i in range(len(data)):
        try:
            out.append(d.decompress(data[i:i + 1]))
        except zlib.error:
            break
        if d.eof:
            break
    return b"".join(out)


_SCANF_LEVEL = re.compile(r"\s*\(\s*compression\s*([+-]?\d+)")


def scanf_level(text: str) -> int | None:
    """``sscanf(command, " ( compression %d ) ", &level)`` of the coaches and the monitor: the
    level as a C ``int`` (huge numbers wrap as glibc's does), None when no number was read."""
    m = _SCANF_LEVEL.match(text)
    if not m:
        return None
    return c_int(m.group(1))
