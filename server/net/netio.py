"""UDP sockets for the server, and one trio-friendly poller over all of them.

rcssserver reads its sockets only at fixed points of its cycle (during the think wait in synch
mode, every recv_step in real time). We keep that: datagrams wait in the kernel until the cycle
calls :meth:`Poller.drain`, which reads every ready socket without blocking. Waiting for input is
one ``trio.lowlevel.wait_readable`` on an epoll descriptor that covers all client sockets, so a
cycle costs one wake-up however many clients there are, not one task per socket.

A drain reads at most ``DRAIN_BUDGET`` datagrams. A client that floods faster than the server
can parse would otherwise keep the drain going for ever, and the timer, which calls it every
``recv_step``, would run no cycle at all (the fuzz soak check found a flood stopping the game).
What is not read waits in the kernel (or is dropped there when the buffer is full, as UDP
does), and the next drain starts with the socket after the one it stopped at, so a flood on one
socket cannot starve the others. Below the budget, reading is as before: every datagram waiting.
The budget is a count, not a time: which datagrams a cycle takes in must not depend on how fast
the machine is (a 5 ms budget on a loaded machine took a coach's init before the init of its
team's first player that had arrived earlier, and the coach was refused).

Sends are plain non-blocking ``send``/``sendto`` calls, made as the cycle makes each datagram,
as rcssserver makes them: a full socket buffer or a vanished peer never blocks the cycle; the
datagram is dropped and counted, as a UDP server must. Why not queue a cycle's sends and send
them together: clients that think, as the thesis's do, then wait until the server has built
the whole cycle; sent as made they start on the other core meanwhile, and a queue saved no
server CPU either (measured side by side: docs/speed.md, issue 11's tenth session).

A client's own socket is connected to the client's address, as rcssserver's RemoteClient is, so
the kernel reports the ICMP "port unreachable" its vanished process causes: the next send or
receive on that socket fails with ECONNREFUSED. That socket is then *refused*: it is read no
more, and :meth:`Poller.take_refused` hands it to the stadium, which takes the client off
(rcssserver's RemoteClient::close, then Stadium::removeDisconnectedClients).
"""

from __future__ import annotations

import errno
import select
import socket
from collections.abc import Callable
from dataclasses import dataclass, field

import trio

Addr = tuple[str, int]
Handler = Callable[[bytes, Addr], bool | None]  # True: the client's (done) (see Poller.drain)

MAX_DATAGRAM = 8192
DRAIN_BUDGET = 500  # datagrams read per drain: see the module docstring


@dataclass
class NetStats:
    """Counters a user can read in the server log: what was dropped, and why."""

    received: int = 0
    sent: int = 0
    send_failed: int = 0
    oversized: int = 0
    empty: int = 0
    malformed: int = 0
    handler_errors: int = 0


@dataclass
class Poller:
    """All server sockets in one epoll set, each with the handler for its datagrams."""

    stats: NetStats = field(default_factory=NetStats)
    on_error: Callable[[BaseException, bytes], None] | None = None

    def __post_init__(self) -> None:
        self._ep = select.epoll()
        self._handlers: dict[int, tuple[socket.socket, Handler]] = {}
        self._order: dict[int, tuple[int, int]] = {}
        self._seq = 0
        self.refused: list[socket.socket] = []  # peers gone, not yet taken (take_refused)
        self._connected: set[int] = set()
        self._resume: tuple[int, int] | None = None  # where a drain cut short stopped

    def open_socket(self, host: str, port: int, handler: Handler, group: int = 0,
                    peer: Addr | None = None) -> socket.socket:
        """Bind a UDP socket (port 0 = an ephemeral one) and read it with ``handler``.

        ``group`` orders the reading when several sockets have datagrams: lower groups first,
        then the order the sockets were opened in (rcssserver reads its players, monitors, the
        player port, the online coaches, then the trainer, in connection order: which of two
        datagrams acts first is visible, e.g. an online coach's init before its team's).
        ``peer`` connects the socket to one client's address (see the module docstring).
        """
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            if port:
                sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 1 << 20)
            sock.bind((host, port))
            sock.setblocking(False)
            if peer is not None:
                sock.connect(peer)
                self._connected.add(sock.fileno())
        except OSError:
            sock.close()
            raise
        self._handlers[sock.fileno()] = (sock, handler)
        self._seq += 1
        self._order[sock.fileno()] = (group, self._seq)
        self._ep.register(sock.fileno(), select.EPOLLIN)
        return sock

    def close_socket(self, sock: socket.socket) -> None:
        fd = sock.fileno()
        self._connected.discard(fd)
        self.refused = [s for s in self.refused if s is not sock]
        if fd in self._handlers:
            del self._handlers[fd]
            self._order.pop(fd, None)
            try:
                self._ep.unregister(fd)
            except OSError:
                pass
        sock.close()

    def send(self, sock: socket.socket, data: bytes, addr: Addr) -> None:
        """Send one datagram now. A client's own socket is connected to its address: ``send``
        spares the kernel a route lookup per datagram and Python the parsing of the address."""
        fd = sock.fileno()
        if fd < 0:  # closed: the client has gone
            self.stats.send_failed += 1
            return
        try:
            if fd in self._connected:
                sock.send(data)
            else:
                sock.sendto(data, addr)
        except OSError as exc:
            self._send_failed(sock, exc)
            return
        self.stats.sent += 1

    def _send_failed(self, sock: socket.socket, exc: OSError) -> None:
        self.stats.send_failed += 1
        # Linux reports an ICMP error on an *unconnected* socket too (udp(7)): an init port
        # that answered a client since killed must not be taken for a vanished client, or
        # it is read no more and nobody can connect (seen in the soak's real-time kill).
        if exc.errno == errno.ECONNREFUSED and sock.fileno() in self._connected:
            self._refuse(sock)

    def _refuse(self, sock: socket.socket) -> None:
        """The peer of a connected socket has gone: stop reading it, report it once."""
        fd = sock.fileno()
        if fd < 0 or fd not in self._handlers or any(s is sock for s in self.refused):
            return
        self.refused.append(sock)
        try:
            self._ep.unregister(fd)
        except OSError:
            pass

    def take_refused(self) -> list[socket.socket]:
        """The sockets whose peer has gone since the last call, in the order they failed."""
        if not self.refused:
            return []
        out, self.refused = self.refused, []
        return out

    def drain(self, ready: list[tuple[int, int]] | None = None) -> int:
        """Read every datagram waiting on any socket now; return how many were handled.

        ``ready``: the events a :meth:`block` just returned. Then those sockets are read (each
        until it is empty, or until its client's ``(done)``) and the drain ends without asking
        epoll again: the synch think phase blocks again right after, which returns at once if
        more has come. That saves two ``epoll_wait`` calls a cycle that found what was already
        known, and, once a client has said ``(done)``, the read that would only have found its
        socket empty (a datagram it sent after its ``(done)`` is read at the next read, as it
        is whenever it comes a moment later).
        """
        handled = 0
        order = self._order
        budget = DRAIN_BUDGET
        repoll = ready is None
        while True:
            events = self._ep.poll(0) if ready is None else ready
            ready = None
            if not events:
                return handled
            if len(events) > 1:
                events.sort(key=lambda e: order.get(e[0], (99, 0)))
            if self._resume is not None:
                after = self._resume
                self._resume = None
                i = next((k for k, (fd, _) in enumerate(events)
                          if order.get(fd, (99, 0)) > after), 0)
                events = events[i:] + events[:i]
            for fd, _ in events:
                entry = self._handlers.get(fd)
                if entry is None:
                    continue
                sock, handler = entry
                # Read a bounded batch per socket per pass, so one flooding client cannot
                # starve the others: epoll reports it again on the next pass.
                for _ in range(64):
                    try:
                        data, addr = sock.recvfrom(MAX_DATAGRAM + 1)
                    except BlockingIOError:
                        break
                    except OSError as exc:
                        # ICMP port unreachable from a vanished peer shows up here on Linux;
                        # on a connected socket it means the client has gone.
                        if exc.errno in (errno.ECONNREFUSED, errno.EHOSTUNREACH):
                            if fd in self._connected:
                                self._refuse(sock)
                                break
                            continue
                        break
                    self.stats.received += 1
                    done = False
                    if not data:
                        self.stats.empty += 1
                    elif len(data) > MAX_DATAGRAM:
                        self.stats.oversized += 1
                    else:
                        try:
                            done = handler(data, addr)
                        except Exception as exc:  # noqa: BLE001 - one bad datagram never stops the game
                            self.stats.handler_errors += 1
                            if self.on_error is not None:
                                self.on_error(exc, data)
                        handled += 1
                        if fd not in self._handlers:
                            break
                    budget -= 1
                    if budget <= 0:
                        self._resume = order.get(fd, (99, 0))
                        return handled
                    if done is True and not repoll:
                        break
            if not repoll:
                return handled

    def block(self, timeout: float) -> list[tuple[int, int]]:
        """Block the thread (not just this task) until some socket is readable or ``timeout``
        seconds pass; return the ready events (empty if none), for :meth:`drain`. For the
        synch timer's think phase, where nothing else in the server has work to do: a trio
        wait costs a cancel scope, an epoll registration and a pass of trio's scheduler each
        time, which with few clients was a good part of a cycle. The caller still yields to
        trio often enough for signals to be seen."""
        return self._ep.poll(max(timeout, 0.0))

    async def wait(self, timeout: float) -> None:
        """Sleep until some socket is readable or ``timeout`` seconds pass."""
        if timeout <= 0:
            await trio.lowlevel.checkpoint()
            return
        with trio.move_on_after(timeout):
            await trio.lowlevel.wait_readable(self._ep.fileno())

    def close(self) -> None:
        for sock, _ in list(self._handlers.values()):
            self.close_socket(sock)
        self._ep.close()

