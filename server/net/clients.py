"""The server's view of each connected client: its socket, address, protocol version and flags.

rcssserver gives every accepted client a socket of its own on an ephemeral port; the client's
later datagrams go there, and only datagrams from the address that did the init are taken on it
(anything else on that socket is dropped and counted: a datagram only ever acts on the client
bound to its source address and port).
"""

from __future__ import annotations

import socket
from dataclasses import dataclass, field

from server.net.compression import OFF, deflate_datagram, inflate_datagram
from server.net.netio import Addr

__all__ = ["Client", "PlayerClient", "CoachClient", "MonitorClient"]


@dataclass(eq=False)
class Client:
    sock: socket.socket
    addr: Addr
    version: float
    enforce_dedicated: bool
    done: bool = False
    connected: bool = True
    foreign_datagrams: int = 0
    compression: int = OFF  # zlib level of (compression N); OFF: plain datagrams

    @property
    def int_version(self) -> int:
        return int(self.version)

    def set_compression(self, level: int) -> None:
        """``RemoteClient::setCompressionLevel``: 0-9 on, a negative level off."""
        self.compression = level if level >= 0 else OFF

    def wire(self, data: bytes) -> bytes:
        """A datagram to this client as it goes on the wire (zlib after (compression N))."""
        return data if self.compression < 0 else deflate_datagram(data, self.compression)

    def unwire(self, data: bytes) -> bytes:
        """A datagram from this client as rcssserver reads it (inflated while compression is
        on; empty when nothing could be inflated: then it is dropped without a reply)."""
        return data if self.compression < 0 else inflate_datagram(data)


@dataclass(eq=False)
class PlayerClient(Client):
    slot: int = -1
    # see scheduling (Player::M_visual_send_interval and its observer's send count)
    synch_see: bool = False
    gaussian_see: bool = False
    visual_send_interval: int = 4
    visual_count: int = 0
    clang_min: int = 0
    clang_max: int = 0
    # ear: which sides this player hears, partial/complete (Player::setEar)
    # AudioSenderPlayerv8: complete hearing on, partial hearing off, for both sides
    ear_partial: list[bool] = field(default_factory=lambda: [False, False])
    ear_complete: list[bool] = field(default_factory=lambda: [True, True])


@dataclass(eq=False)
class CoachClient(Client):
    """The trainer (``side`` None) or an online coach (``side`` 0 left / 1 right)."""

    side: int | None = None
    eye: bool = False
    ear: bool = False
    name: str = ""


@dataclass(eq=False)
class MonitorClient(Client):
    # Monitor::M_left_sent_graphics / M_right_sent_graphics: the (x, y) tiles already sent
    sent_graphics: tuple[set, set] = field(default_factory=lambda: (set(), set()))
