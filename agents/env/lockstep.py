"""Every client of an env, one UDP socket each, stepped together one server cycle at a time.

Why not ``agents.client.run_agent``: that runtime lets each client run freely on its own trio
loop, which is right for a process per client. An env's ``step`` must instead return to the
caller between two cycles, with every client of the env (learners, scripted opponents, the
trainer) stopped at the same ``(think)``. In synch mode the server waits for each client's
``(done)`` before the next cycle, so the env drives the same :class:`agents.client.Agent`
objects (their ``init_message``, ``on_init``, ``on_message``, ``after_init``, ``act`` hooks)
from plain blocking sockets: send every client's commands and ``(done)``, then read every
socket up to its next ``(think)``.

Staying in step: while clients connect one by one, a socket may hold a ``(think)`` of a phase
the others never saw, and a server that waited longer than its limit (1.25 s without a
``(done)``) goes on without us. Before kick-off the clock stands at 0 and nothing tells one
phase from the next; from the kick-off on every phase is one cycle, so after each cycle every
link must have read the ``(think)`` of the next time (``sense_body``/``see_global`` time) and
reads on until it has.
"""

from __future__ import annotations

import socket
import time

from agents.client import MAX_DATAGRAM, Agent
from agents.env.server import ServerDied, SoccerServer
from agents.sensors import parse_datagram

__all__ = ["Link", "Lockstep"]


class Link:
    """One client socket of the env and the :class:`Agent` whose hooks it drives."""

    def __init__(self, name: str, agent: Agent, host: str, port: int) -> None:
        self.name = name
        self.agent = agent
        self.addr = (host, port)
        self.peer: tuple[str, int] | None = None
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1" if host in ("127.0.0.1", "localhost") else "0.0.0.0", 0))
        self.thinks = 0
        self.time = -1  # newest sense_body / see_global time read
        self.think_time = -1  # the time of the last (think) read
        self.errors: list[str] = []

    def open(self, attempts: int = 40, wait: float = 0.25) -> None:
        """Send the agent's init until the server answers; its reply's port becomes the peer."""
        init = self.agent.init_message().encode() + b"\x00"
        self.sock.settimeout(wait)
        for _ in range(attempts):
            self.sock.sendto(init, self.addr)
            try:
                data, src = self.sock.recvfrom(MAX_DATAGRAM + 64)
            except (TimeoutError, ConnectionRefusedError):
                continue
            self.peer = src
            self._feed(data, init_reply=True)
            for cmd in self.agent.after_init():
                self._send(cmd)
            return
        raise ConnectionError(f"{self.name}: no reply to init from {self.addr[0]}:{self.addr[1]}")

    def _send(self, text: str) -> None:
        assert self.peer is not None
        self.sock.sendto(text.encode() + b"\x00", self.peer)

    def send_cycle(self) -> None:
        """The agent's commands of this cycle and ``(done)``."""
        cmds = [*self.agent.act(), "(done)"]
        if self.agent.one_command_per_datagram:
            for c in cmds:
                self._send(c)
        else:
            self._send("".join(cmds))

    def _feed(self, data: bytes, init_reply: bool = False) -> bool:
        """Parse one datagram into the agent; True if it held a ``(think)``."""
        think = False
        for head, rec in parse_datagram(data.decode("latin-1")):
            if head == "think":
                think = True
                self.thinks += 1
                self.think_time = self.time
                continue
            if head in ("sense_body", "see_global"):
                self.time = max(self.time, rec.time)  # type: ignore[attr-defined]
            if init_reply and head in ("init", "ok"):
                self.agent.on_init(rec)  # type: ignore[arg-type]
            elif head == "error" and init_reply:
                raise ConnectionError(f"{self.name}: server refused init: "
                                      f"{' '.join(map(str, rec[1:]))}")  # type: ignore[index]
            else:
                if head == "error":
                    self.errors.append(" ".join(map(str, rec[1:])))  # type: ignore[index]
                if head == "server_param" and self.agent.synch is None:
                    vals = dict(x for x in rec[1:] if isinstance(x, list) and len(x) == 2)  # type: ignore[index]
                    self.agent.synch = bool(vals.get("synch_mode", 0))
                self.agent.on_message(head, rec)
        return think

    def read_cycle(self, timeout: float) -> None:
        """Read up to the next ``(think)``, then whatever else is already queued."""
        self.sock.settimeout(timeout)
        while True:
            data, _src = self.sock.recvfrom(MAX_DATAGRAM + 64)  # raises on timeout/ICMP
            if self._feed(data):
                break
        self.sock.settimeout(0.0)
        try:
            while True:
                data, _src = self.sock.recvfrom(MAX_DATAGRAM + 64)
                if self._feed(data):
                    continue
        except (BlockingIOError, InterruptedError):
            pass

    def close(self) -> None:
        self.sock.close()


class Lockstep:
    """The env's links, stepped together; socket failures become :class:`ServerDied`."""

    def __init__(self, server: SoccerServer, timeout: float = 10.0) -> None:
        self.server = server
        self.timeout = timeout
        self.links: list[Link] = []
        #: the server's time once the game is on (set to 0 with the kick-off's cycle)
        self.now: int | None = None

    def connect(self, name: str, agent: Agent, trainer: bool = False) -> Link:
        a = self.server.address
        link = Link(name, agent, a.host, a.coach_port if trainer else a.port)
        self.links.append(link)
        try:
            link.open()
        except (ConnectionError, OSError) as e:
            if not self.server.alive():
                raise self.server.death(f"connecting {name}") from None
            raise ServerDied(f"{self.server.name}: {e}") from None
        return link

    def handshake(self) -> None:
        """Cycle until every link has had a ``(think)``: from then on all are in each phase."""
        for _ in range(200):
            if all(link.thinks > 0 for link in self.links):
                return
            self.cycle("the handshake")
        raise self._failure("the handshake")

    def cycle(self, during: str = "step") -> None:
        """Send every link's commands of this cycle, then read each up to the next think.

        Once the game is on (``now`` set), every cycle moves the server's clock by one, so
        each link reads on until its ``(think)`` is of time ``now + 1`` or later: a
        ``(think)`` left over from the handshake (when the clock stood at 0 and nothing told
        one phase from the next) is read past, whatever the timing.
        """
        try:
            for link in self.links:
                link.send_cycle()
            self.server.resume()
            want = -1 if self.now is None else self.now + 1
            for link in self.links:
                link.read_cycle(self.timeout)
                while link.think_time < want:
                    link.read_cycle(self.timeout)
            if self.now is not None:
                self.now = max(link.think_time for link in self.links)
                for link in self.links:  # the server went on without us (a slow caller)
                    while link.think_time < self.now:
                        link.read_cycle(self.timeout)
        except OSError:  # socket.timeout, ConnectionRefusedError (ICMP: nobody listens)
            raise self._failure(during) from None
        # Every link has its (think): frozen until the next cycle's (done)s are in. Without
        # it, a server on a loaded machine could end a think phase at its 1.25 s limit
        # while this process was still working (before kick-off it does so silently), and
        # the late (done) then counted for the next phase: a command of one cycle acted in
        # another, and two envs reset with the same seed parted (PettingZoo's seed test,
        # 3 runs in 8 with two CPU hogs beside it).
        self.server.pause()

    def _failure(self, during: str) -> ServerDied:
        deadline = time.monotonic() + 2.0
        while self.server.alive() and self.server.proc is not None \
                and time.monotonic() < deadline:
            time.sleep(0.05)  # a dying process may take a moment to be reaped
        return self.server.death(during)

    def close(self) -> None:
        for link in self.links:
            link.close()
        self.links = []
