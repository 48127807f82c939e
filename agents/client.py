"""The trio UDP client runtime shared by players, the goalie and the trainer.

Why one runtime: every client of the soccer server does the same things around its brain. It
sends an ``init`` to the server's well-known port and from then on talks to the port the reply
came from; it reads datagrams and parses them; in synch mode it answers every ``(think)`` with
its commands and ``(done)``, in real time it acts when ``sense_body`` arrives; and it has to
survive what real servers send: unknown heads, ``(error ...)`` replies, a server that is not
there yet (retry the ``init``, then fail with a clear message) or one that stops answering
(exit cleanly after a timeout). The brain is an :class:`Agent`; it never sees a socket.

A client process also has to stop well however it is stopped: SIGINT, SIGTERM and SIGHUP (what a
terminal, ``timeout``, systemd or an experiment runner send) and the death of the runner that
started it all end the run the same way, through ``Agent.on_close``, so a learner writes its
Q-tables and the trainer its CSV before the process exits (:class:`ClientStopped`).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import math
import os
import select
import signal
import socket as _stdsocket
import sys
import threading
import time
from dataclasses import dataclass

import trio

from agents.sensors import parse_datagram

__all__ = ["Agent", "ClientError", "ClientStopped", "Connection", "run_agent",
           "take_datagram", "datagrams_to_send", "add_connection_arguments",
           "connection_options"]

log = logging.getLogger("rolesoccer.client")

#: Largest datagram rcssserver sends or accepts (its ``MaxMesg``).
MAX_DATAGRAM = 8192


class ClientError(RuntimeError):
    """A failure a user should read in one line (no server, server went silent...)."""


class ClientStopped(Exception):
    """The run was stopped from outside (SIGTERM, SIGHUP, or the parent process died) after
    ``Agent.on_close`` ran; ``status`` is the exit status to return (128 + the signal)."""

    def __init__(self, reason: str, status: int) -> None:
        super().__init__(reason)
        self.status = status


class Connection:
    """A UDP socket bound to an ephemeral local port, talking to one server endpoint."""

    #: own_thread: block in the OS for at most BLOCK_S at a time, yield to trio every YIELD_S.
    #: Short slices: a signal waits in trio's queue until the next yield, and one still queued
    #: when the run ends is re-raised with the default action (no tables written).
    BLOCK_S = 0.01
    YIELD_S = 0.01

    def __init__(self, host: str, port: int, own_thread: bool = False) -> None:
        self.host = host
        self.port = port
        self.own_thread = own_thread
        self._yielded = time.monotonic()
        self.peer: tuple[str, int] | None = None
        # One non-blocking OS socket seen two ways: trio's wrapper for the init handshake, and
        # the socket itself for the per-cycle traffic (see :meth:`recv`).
        self._raw = _stdsocket.socket(_stdsocket.AF_INET, _stdsocket.SOCK_DGRAM)
        self._raw.setblocking(False)
        self.sock = trio.socket.from_stdlib_socket(self._raw)
        self._poll = select.poll()
        self._poll.register(self._raw.fileno(), select.POLLIN)
        self.sent = 0
        self.received = 0
        # ROLESOCCER_CLIENT_TRACE=DIR writes every datagram this client receives and sends to
        # DIR/client-<pid>.trace: the way to see where two runs of a seeded experiment part.
        trace_dir = os.environ.get("ROLESOCCER_CLIENT_TRACE")
        # Its first line is the process's command line ("## " and JSON), so that the run can be
        # replayed (bench/client_bench.py); then the init, its reply and every datagram.
        self.trace = (open(os.path.join(trace_dir, f"client-{os.getpid()}.trace"), "w")  # noqa: SIM115
                      if trace_dir else None)
        if self.trace is not None:
            self.trace.write("## " + json.dumps(sys.argv) + "\n")

    async def open(self, init: str, *, attempts: int = 10, wait: float = 0.5) -> str:
        """Send ``init`` until a reply arrives; the reply's source becomes the peer."""
        await self.sock.bind(("0.0.0.0", 0))
        infos = await trio.socket.getaddrinfo(self.host, self.port, _stdsocket.AF_INET,
                                              _stdsocket.SOCK_DGRAM)
        if not infos:
            raise ClientError(f"cannot resolve host {self.host!r}")
        addr = infos[0][4]
        for _ in range(max(1, attempts)):
            await self.sock.sendto(init.encode() + b"\x00", addr)
            with trio.move_on_after(wait):
                while True:
                    try:
                        data, src = await self.sock.recvfrom(MAX_DATAGRAM + 64)
                    except ConnectionRefusedError:  # ICMP port unreachable: nobody there yet
                        break
                    self.peer = (src[0], src[1])
                    self.received += 1
                    reply = data.decode("latin-1").rstrip("\x00")
                    if self.trace is not None:
                        self.trace.write(">> " + init + "\n" + reply + "\n")
                    return reply
        raise ClientError(
            f"no reply from a soccer server at {self.host}:{self.port} "
            f"after {attempts} attempts ({attempts * wait:.1f} s)"
        )

    async def send(self, text: str) -> None:
        """Send one datagram to the peer, straight from the OS socket (see :meth:`recv`)."""
        if self.peer is None:
            raise ClientError("send before init")
        self.sent += 1
        if self.trace is not None:
            self.trace.write(">> " + text + "\n")
        data = text.encode() + b"\x00"
        while True:
            try:
                self._raw.sendto(data, self.peer)
                return
            except BlockingIOError:  # the send buffer is full: wait until it drains
                await trio.lowlevel.wait_writable(self._raw)

    async def recv(self, timeout: float) -> str:
        """Next datagram as text; :class:`ClientError` if the server is silent ``timeout`` s.

        Why not ``trio.socket``'s ``recvfrom`` under a ``move_on_after``: that costs a cancel
        scope, an address tuple and a trip through trio's scheduler (an ``epoll_wait``) for
        every datagram, and a synch-mode cycle brings three (sense_body, see, think) that are
        mostly queued already. Reading the socket first and waiting (under the timeout) only
        when it is empty cut the clients' CPU per cycle; the bytes read are the same.
        """
        raw = self._raw
        while True:
            try:
                data = raw.recv(MAX_DATAGRAM + 64)
            except BlockingIOError:
                if self.own_thread:
                    if await self._block(timeout):
                        continue
                    raise ClientError(
                        f"the soccer server at {self.host}:{self.port} sent nothing for "
                        f"{timeout:.1f} s") from None
                with trio.move_on_after(timeout):
                    await trio.lowlevel.wait_readable(raw)
                    continue
                raise ClientError(
                    f"the soccer server at {self.host}:{self.port} sent nothing for {timeout:.1f} s"
                ) from None
            except ConnectionRefusedError:
                raise ClientError(
                    f"the soccer server at {self.host}:{self.port} went away"
                ) from None
            self.received += 1
            text = data.decode("latin-1").rstrip("\x00")
            if self.trace is not None:
                self.trace.write(text + "\n")
            return text

    async def _block(self, timeout: float) -> bool:
        """Wait for a datagram blocking in the OS, not in trio; False after ``timeout`` s.

        Why: in a client process the connection is all there is to wait for (the stop
        watcher needs trio only now and then), and a trio wait per cycle (cancel scope,
        epoll registration, a scheduler pass) was a quarter of an attacker's CPU. Trio gets
        the thread every ``YIELD_S`` and after each ``BLOCK_S`` of silence, so a stop request
        is seen within 10 ms. Only for a connection that has its thread to itself
        (``own_thread``): several agents driven from one trio run must wait through trio.
        """
        end = time.monotonic() + timeout
        while True:
            left = end - time.monotonic()
            if left <= 0:
                return False
            ready = self._poll.poll(max(1, int(min(left, self.BLOCK_S) * 1000)))
            if not ready or time.monotonic() - self._yielded >= self.YIELD_S:
                await trio.lowlevel.checkpoint()
                self._yielded = time.monotonic()
            if ready:
                return True

    def close(self) -> None:
        self.sock.close()
        if self.trace is not None:
            self.trace.close()


@dataclass
class ClientStats:
    """Counts a run reports: what arrived, what was odd about it."""

    messages: int = 0
    thinks: int = 0
    errors: int = 0
    unknown: int = 0
    malformed: int = 0
    last_error: str = ""


class Agent:
    """The brain interface the runtime drives. Subclasses override the hooks.

    ``init_message`` is sent (and retried) until the server answers. Every parsed expression
    goes to ``on_message``. ``act`` returns the commands of this cycle; the runtime sends them
    (with ``(done)`` appended in synch mode) when the server asks by ``(think)``, or after each
    ``sense_body`` in real-time mode. Set ``finished`` to end the run cleanly.
    """

    finished: bool = False
    synch: bool | None = None  # None: decide from server_param synch_mode
    #: Coaches must send one command per datagram (rcssserver parses only the first).
    one_command_per_datagram: bool = False
    #: In real-time mode (no ``think``) act after this message (the trainer: ``see_global``).
    act_after: str = "sense_body"
    #: Send ``(bye)`` when finishing, so a synch-mode server stops waiting for our ``(done)``.
    bye_on_finish: bool = True
    KNOWN_HEADS = frozenset(
        {"see", "sense_body", "hear", "see_global", "think", "init", "server_param",
         "player_param", "player_type", "ok", "error", "warning", "change_player_type",
         "score", "fullstate", "clang", "reconnect", "team_names"}
    )

    def init_message(self) -> str:
        raise NotImplementedError

    def on_init(self, reply: list) -> None:
        """The parsed first reply, e.g. ``['init', 'l', 1, 'before_kick_off']``."""

    def on_message(self, head: str, record: object) -> None:
        """One parsed expression (record type depends on ``head``, see agents.sensors)."""

    def after_init(self) -> list[str]:
        """Commands sent once right after the init reply (e.g. a trainer's ``(eye on)``)."""
        return []

    def act(self) -> list[str]:
        """Commands for this cycle (without ``(done)``)."""
        return []

    def on_close(self, reason: str) -> None:
        """Called once when the run ends (also on errors), e.g. to save files."""


async def run_agent(agent: Agent, host: str, port: int, *, timeout: float = 10.0,
                    init_attempts: int = 10, init_wait: float = 0.5,
                    ready_file: str | None = None, after_file: str | None = None,
                    parent_pid: int | None = None, stop_signals: bool = False,
                    own_thread: bool = False) -> ClientStats:
    """Connect ``agent`` to the server and drive it until it finishes.

    Raises :class:`ClientError` (after ``agent.on_close``) if the server cannot be reached or
    stops sending for ``timeout`` seconds. ``ready_file``, if given, is written with the init
    reply once connected; ``after_file`` makes the client wait for another client's ready file
    before it connects: the experiment runner starts its clients at once but has them connect
    in order (the first team to connect plays on the left).

    ``stop_signals`` (a client process, from the main thread): SIGTERM and SIGHUP stop the run
    as SIGINT does. ``parent_pid``: stop when that process is no longer this one's parent (the
    runner died). Either way ``agent.on_close`` runs, then :class:`ClientStopped` is raised.
    ``own_thread``: this run drives one agent and nothing else (a client process), so the
    connection may wait blocking in the OS (see :meth:`Connection._block`).
    """
    drive = (agent, host, port, timeout, init_attempts, init_wait, ready_file, after_file,
             own_thread)
    if not (stop_signals or parent_pid):
        return await _drive(*drive)
    stopped: list[ClientStopped] = []
    signals = stop_signals and threading.current_thread() is threading.main_thread()
    previous = {n: signal.getsignal(n) for n in _STOP_SIGNALS} if signals else {}
    try:
        async with trio.open_nursery() as nursery:
            nursery.start_soon(_watch_stop, nursery.cancel_scope, stopped, signals, parent_pid)
            try:
                stats = await _drive(*drive)
            finally:
                nursery.cancel_scope.cancel()
    except BaseExceptionGroup as group:  # the nursery wraps what the run raised: unwrap it
        if len(group.exceptions) == 1:
            raise group.exceptions[0] from None
        raise
    finally:
        for n, h in previous.items():
            signal.signal(n, h)
    if stopped:
        raise stopped[0]
    return stats


_STOP_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


async def _watch_stop(scope: trio.CancelScope, stopped: list[ClientStopped], signals: bool,
                      parent_pid: int | None) -> None:
    """Cancel the run on SIGTERM/SIGHUP or when the parent is gone (checked every 0.25 s)."""

    def stop(why: str, status: int) -> None:
        stopped.append(ClientStopped(why, status))
        scope.cancel()

    if signals:
        # Trio re-raises, with the handlers it found, any signal still unread when its
        # receiver closes. Found here: the runner SIGKILLed, its children get SIGTERM and see
        # their parent gone in the same instant; the parent check won, the receiver closed,
        # and the re-raised SIGTERM killed the process before it wrote its tables. So the
        # handlers the receiver finds (and puts back) ignore these signals, and the switch is
        # made with them blocked, so none is lost in between; run_agent restores the old ones.
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        for n in _STOP_SIGNALS:
            signal.signal(n, signal.SIG_IGN)
    with (trio.open_signal_receiver(*_STOP_SIGNALS) if signals
          else contextlib.nullcontext()) as received:
        if signals:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        it = received.__aiter__() if received is not None else None
        while True:
            with trio.move_on_after(0.25 if parent_pid else math.inf):
                if it is None:
                    await trio.sleep_forever()
                signum = await it.__anext__()
                return stop(f"stopped by {signal.Signals(signum).name}", 128 + int(signum))
            if parent_pid and os.getppid() != parent_pid:
                if it is not None:
                    # a runner that died sends its children SIGTERM as it goes
                    # (PR_SET_PDEATHSIG): the signal may be on its way; it says more
                    with trio.move_on_after(0.1):
                        signum = await it.__anext__()
                        return stop(f"stopped by {signal.Signals(signum).name}",
                                    128 + int(signum))
                return stop("the process that started this one is gone", 128 + signal.SIGHUP)


AFTER_WAIT_S = 240.0


async def _drive(agent: Agent, host: str, port: int, timeout: float, init_attempts: int,
                 init_wait: float, ready_file: str | None,
                 after_file: str | None, own_thread: bool = False) -> ClientStats:
    conn = Connection(host, port, own_thread)
    stats = ClientStats()
    reason = "finished"
    try:
        if after_file:
            # longer than a runner waits for its server to load its kernels (180 s): the
            # first client of a run waits for the server's ready file
            with trio.move_on_after(AFTER_WAIT_S) as waited:
                while not os.path.exists(after_file):
                    await trio.sleep(0.01)
            if waited.cancelled_caught:
                raise ClientError(f"{after_file} did not appear within {AFTER_WAIT_S:.0f} s")
        reply = await conn.open(agent.init_message(), attempts=init_attempts, wait=init_wait)
        for head, rec in parse_datagram(reply):
            if head == "error":
                raise ClientError(f"server refused init: {' '.join(map(str, rec[1:]))}")
            if head in ("init", "ok"):
                agent.on_init(rec)  # type: ignore[arg-type]
            else:
                agent.on_message(head, rec)
        if ready_file:
            with open(ready_file + ".tmp", "w") as f:
                f.write(reply + "\n")
            os.replace(ready_file + ".tmp", ready_file)
        for cmd in agent.after_init():
            await conn.send(cmd)
        while not agent.finished:
            text = await conn.recv(timeout)
            act_now = take_datagram(agent, text, stats)
            if agent.finished:
                if agent.bye_on_finish:
                    await conn.send("(bye)")
                break
            if act_now:
                for datagram in datagrams_to_send(agent):
                    await conn.send(datagram)
    except ClientError as e:
        reason = str(e)
        raise
    except BaseException as e:  # Ctrl-C / cancellation: still let the agent save
        reason = type(e).__name__
        raise
    finally:
        try:
            agent.on_close(reason)
        finally:
            conn.close()
    return stats


def take_datagram(agent: Agent, text: str, stats: ClientStats) -> bool:
    """One datagram from the server into ``agent`` (and ``stats``); True when it must act now.

    The one place that decides what a client does with what it receives: the live loop and
    the offline replay of a traced run (``bench/client_bench.py``) both go through it."""
    stats.messages += 1
    act_now = False
    for head, rec in parse_datagram(text):
        if head == "think":
            stats.thinks += 1
            act_now = True
            continue
        if head == "error":
            stats.errors += 1
            stats.last_error = " ".join(map(str, rec[1:]))  # type: ignore[index]
            log.debug("server error reply: %s", stats.last_error)
        elif head == "malformed":
            stats.malformed += 1
        elif head not in agent.KNOWN_HEADS:
            stats.unknown += 1
        if head == "server_param" and agent.synch is None:
            vals = dict(x for x in rec[1:] if isinstance(x, list) and len(x) == 2)  # type: ignore[index]
            agent.synch = bool(vals.get("synch_mode", 0))
        agent.on_message(head, rec)
        if head == agent.act_after and agent.synch is False:
            act_now = True
    return act_now


def datagrams_to_send(agent: Agent) -> list[str]:
    """This cycle's commands as the datagrams to send: ``(done)`` appended in synch mode, one
    datagram for all or (coaches) one per command."""
    cmds = agent.act()
    if agent.synch is not False:
        cmds = [*cmds, "(done)"]
    if not cmds:
        return []
    return list(cmds) if agent.one_command_per_datagram else ["".join(cmds)]


def add_connection_arguments(ap: argparse.ArgumentParser) -> None:
    """The options every client command shares: timeouts and the runner's ready file."""
    ap.add_argument("--timeout", type=float, default=10.0,
                    help="seconds of server silence before giving up (default 10)")
    ap.add_argument("--connect-wait", type=float, default=5.0,
                    help="seconds to keep retrying init while no server answers (default 5)")
    ap.add_argument("--ready-file", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--after", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--parent-pid", type=int, default=None, help=argparse.SUPPRESS)


def connection_options(args: argparse.Namespace) -> dict:
    """run_agent's keywords for a client process: SIGTERM/SIGHUP stop it as Ctrl-C does."""
    wait = 0.25
    return {"init_attempts": max(1, int(args.connect_wait / wait)), "init_wait": wait,
            "ready_file": args.ready_file, "after_file": args.after,
            "parent_pid": args.parent_pid, "stop_signals": True, "own_thread": True}
