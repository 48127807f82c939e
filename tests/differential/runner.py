"""Play a scenario against any soccer-server command and record every datagram each client gets.

The server runs in synch mode, so a run is a sequence of think phases the runner drives:

* phase 0 opens the trainer, turns its eye on (from then on the server waits for its
  ``(done)`` each cycle), then opens every other client that connects at the start, with its
  init line, in the scenario's order, and waits for the init replies: so the server takes
  them all in in one think phase;
* then, for every phase ``k``: wait until every player (and every coach that gets ``(think)``)
  has its ``(think)``; everything received since the last wait is recorded as phase ``k``; open
  the clients that connect at ``k``; send each client's commands of phase ``k``; answer
  ``(done)``.

Nothing waits on a clock: the server is ready when all three of its UDP ports are bound (read
from ``/proc/net/udp``), and each wait is for a datagram, with a generous limit that only a
broken server reaches. A single-threaded server sends a cycle's messages before the ``(think)``
that ends it, so what lands on each socket between two waits does not depend on timing.

The record of a client is a list of ``[phase, text]``; the texts have the run's own port numbers
replaced by ``PORT``/``COACH_PORT``/``OLCOACH_PORT`` and absolute paths by ``PATH``.
"""

from __future__ import annotations

import os
import re
import select
import shutil
import socket
import subprocess
import tempfile
import time
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
WAIT = 30.0  # seconds before a wait is declared broken: never reached by a working server
START_WAIT = 180.0  # a server loads its kernels before it binds: slow on a loaded machine
COACH_WAIT = 3.0  # a coach's (think) follows the players' at once, if it comes at all

# What every scenario runs with (the reference configuration of tests/data/rcss19/README.md);
# a scenario's own parameters come after these and win.
BASE_ARGS = [
    "server::synch_mode=true", "server::coach=true", "server::coach_w_referee=false",
    "server::auto_mode=false", "server::player_rand=0", "server::ball_rand=0",
    "server::kick_rand=0", "server::tackle_rand_factor=0", "server::wind_none=true",
    "server::wind_force=0", "server::wind_rand=0", "server::wind_random=false",
    "player::random_seed=42", "server::text_logging=false", "server::game_logging=false",
    "server::keepaway_logging=false", "server::profile=false", "CSVSaver::save=false",
]
PORT_KINDS = {"player": 0, "goalie": 0, "monitor": 0, "trainer": 1, "olcoach": 2}


class ScenarioError(RuntimeError):
    """The server did not behave like a soccer server at all (died, never answered)."""


class OtherSchedule(Exception):  # noqa: N818 (not an error: a run to play again)
    """The run's ``see`` schedule stands elsewhere than the reference's (``schedule_signature``).

    Raised as soon as the first phases show it, so that a run that cannot be compared costs a
    server start and a second of play, not the whole scenario.
    """


SIGNATURE_PHASES = 40  # two lcm phases can agree for 12 phases and part later (commands_v12)


def free_udp_ports(n: int) -> list[int]:
    socks = []
    try:
        for _ in range(n):
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("127.0.0.1", 0))
            socks.append(s)
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


def _bound_udp_ports() -> set[int]:
    ports = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            local = line.split()[1]
            ports.add(int(local.rsplit(":", 1)[1], 16))
    return ports


def our_server_command() -> list[str]:
    """``rolesoccer-server`` of this checkout (the conformance target)."""
    venv = ROOT / ".venv" / "bin" / "python"
    python = str(venv) if venv.exists() else "python3"
    return [python, "-m", "server", "--no-conf"]


LIVE: set[Server] = set()  # every Server not closed yet (conform's signal handler stops them)


def stop_all_live() -> None:
    """Kill every server still running and delete its scratch directory (a conform stopped by
    a signal must leave no server behind)."""
    for srv in list(LIVE):
        try:
            srv.proc.kill()
        except OSError:
            pass
        shutil.rmtree(srv.workdir, ignore_errors=True)
        LIVE.discard(srv)


class Server:
    """One server process on free ports, in a scratch directory, stopped and reaped on exit."""

    def __init__(self, command: Sequence[str], params: Sequence[str], seed: int | None) -> None:
        self.ports = free_udp_ports(3)
        self.port, self.coach_port, self.olcoach_port = self.ports
        args = [*command, f"server::port={self.port}", f"server::coach_port={self.coach_port}",
                f"server::olcoach_port={self.olcoach_port}", *BASE_ARGS, *params]
        if seed is not None:
            args.append(f"server::random_seed={seed}")
        self.workdir = tempfile.mkdtemp(prefix="rolesoccer-diff-")
        env = dict(os.environ, PYTHONUNBUFFERED="1",
                   PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
        self.log = open(Path(self.workdir) / "server.out", "w+b")  # noqa: SIM115
        self.proc = subprocess.Popen(args, cwd=self.workdir, stdout=self.log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env)
        LIVE.add(self)
        deadline = time.monotonic() + START_WAIT
        while not set(self.ports) <= _bound_udp_ports():
            if self.proc.poll() is not None:
                raise ScenarioError(f"server exited at start: {self.output()[-500:]}")
            if time.monotonic() > deadline:
                self.close()  # never leave a server behind
                raise ScenarioError("server never bound its ports")
            time.sleep(0.005)

    def output(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read().decode("latin-1")

    def close(self, keep: Sequence[str] = ()) -> dict[str, list[str]]:
        """Stop the server (SIGTERM: a soccer server closes and renames its logs), read the
        files of its working directory that match the ``keep`` patterns, delete the rest."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        LIVE.discard(self)
        self.log.close()
        files = {}
        for pattern in keep:
            for path in sorted(Path(self.workdir).glob(pattern)):
                files[f"file:{pattern}"] = file_messages(path, Path(self.workdir))
        shutil.rmtree(self.workdir, ignore_errors=True)
        return files


_DATE = re.compile(r"\d{8,14}")
_STAMP = re.compile(r'"timestamp":"[^"]*"')
_RESULT = re.compile(r"\(result \d+ ")


def file_messages(path: Path, root: Path) -> list[str]:
    """A file the server wrote (a keepaway ``.kwy`` log), as messages the comparison reads.

    ``(name "…")`` with the run's date replaced by ``DATE``; each comment line as
    ``(comment "…")``; a JSON document (a line of a JSON game log) as it is, with its
    timestamp and result date replaced; each other line's tab-separated fields as
    ``(row …)``, so that every field is a value of its own.
    """
    out = ['(name "' + _DATE.sub("DATE", str(path.relative_to(root))) + '")']
    for line in path.read_text(encoding="latin-1").splitlines():
        if line.startswith("{"):  # a JSON game log: one document a line, "," after each
            out.append(_STAMP.sub('"timestamp":"TIMESTAMP"', _RESULT.sub(
                r"(result DATE ", line.removesuffix(","))))
        elif line.startswith(("#", "[", "]")):
            out.append('(comment "' + line.replace('"', "'") + '")')
        elif line.strip():
            line = _RESULT.sub(r"(result DATE ", line)  # an RCG's result message
            out.append("(row " + " ".join(line.split("\t")) + ")")
    return out


class Client:
    def __init__(self, spec: dict[str, Any], server: Server) -> None:
        self.spec = spec
        self.name: str = spec["name"]
        self.kind: str = spec["kind"]
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.setblocking(False)
        self.init_port = server.ports[PORT_KINDS[self.kind]]
        self.addr: tuple[str, int] | None = None
        self.inbox: list[str] = []
        self.thinking = False
        self.ever = False  # has anything come yet
        self.card_name = ""  # a player's "l_2", as the referee names it in its cards
        # players always get (think) in synch mode; a coach once it has had one (eye on)
        self.expects_think = self.kind in ("player", "goalie")
        self.zlib = False  # sends zlib streams (after its (compression N))

    def send(self, text: str, to_init_port: bool = False) -> None:
        """Send ``text`` (NUL-terminated unless the spec says ``no_nul``).

        After this client sent ``(compression N)`` with N <= 9 (the levels every rcssserver
        client kind accepts; a negative one turns it off), what it sends is a zlib stream, as
        a librcsc client's is.  Script prefixes send on purpose what a broken client might:
        ``@plain:`` plain text while compressed, ``@cut:`` the first half of the zlib stream
        of the text, ``@hex:`` raw bytes.
        """
        kind, _, rest = text.partition(":") if text[:1] == "@" else ("", "", text)
        if kind == "@hex":
            data = bytes.fromhex(rest)
        else:
            data = rest.encode("latin-1")
            if not rest.endswith("\0") and not self.spec.get("no_nul"):
                data += b"\0"
            if kind == "@cut" or (self.zlib and kind != "@plain"):
                c = zlib.compressobj(6)
                data = c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH)
                if kind == "@cut":
                    data = data[: len(data) // 2]
        port = self.init_port if to_init_port or self.addr is None else self.addr[1]
        self.sock.sendto(data, ("127.0.0.1", port))
        m = re.match(r"\s*\(compression ([-+]?\d{1,3})\)", rest)
        if m and int(m.group(1)) <= 9 and not kind:
            self.zlib = int(m.group(1)) >= 0

    def drain(self) -> None:
        while True:
            try:
                data, addr = self.sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return
            except ConnectionRefusedError:  # an ICMP error for an earlier datagram
                continue
            if self.addr is None:
                self.addr = addr
            if data[:1] == b"x":  # a zlib stream (after (compression N)): record what it says
                try:  # one stream per datagram, ended by a sync flush (no Adler-32 trailer)
                    data = b"(zlib)" + zlib.decompressobj().decompress(data)
                except zlib.error:
                    pass
            text = data.decode("latin-1")
            if not self.inbox and not self.ever and text.startswith("(error"):
                self.expects_think = False  # refused: not a player of the game
            if not self.ever and (m := re.match(r"\(init ([lr]) (\d+) ", text)):
                self.card_name = f"{m.group(1)}_{m.group(2)}"
            if self.card_name and re.match(rf"\(hear \d+ referee red_card_{self.card_name}\b",
                                           text):
                self.expects_think = False  # sent off: rcssserver closes its connection
            self.ever = True
            if text.rstrip("\0").removeprefix("(zlib)") == "(think)":
                self.thinking = True
                self.expects_think = True
            self.inbox.append(text)


def _normalise(text: str, server: Server) -> str:
    text = text.rstrip("\0")
    for port, token in ((server.port, "PORT"), (server.coach_port, "COACH_PORT"),
                        (server.olcoach_port, "OLCOACH_PORT")):
        text = re.sub(rf"(?<![\d.]){port}(?![\d.])", token, text)
    return re.sub(r'"/[^"]*"', '"PATH"', text)


def _wait(clients: list[Client], cond, what: str, limit: float = WAIT) -> None:  # noqa: ANN001
    deadline = time.monotonic() + limit
    while True:
        for c in clients:
            c.drain()
        if cond():
            return
        left = deadline - time.monotonic()
        if left <= 0:
            raise ScenarioError(f"timed out waiting for {what}")
        select.select([c.sock for c in clients], [], [], min(left, 1.0))


def think_phase(clients: list[Client]) -> None:
    """Wait for every player's (think), then briefly for the coaches that should get one.

    A coach that should have had its (think) and did not stops being waited for; the missing
    (think) then shows in the record like any other difference. A player that heard its own
    red card is not waited for (rcssserver closes its connection).
    """
    players = [c for c in clients if c.kind in ("player", "goalie") and c.expects_think]
    if players:
        _wait(clients, lambda: all(c.thinking or not c.expects_think for c in players),
              "the players' (think)")
    coaches = [c for c in clients if c.expects_think and c.kind in ("trainer", "olcoach")]
    try:
        _wait(clients, lambda: all(c.thinking for c in coaches), "the coaches' (think)",
              limit=COACH_WAIT if players else WAIT)
    except ScenarioError:
        for c in coaches:
            c.expects_think = c.thinking


def play(scenario: dict[str, Any], command: Sequence[str], seed: int | None = None,
         signature: list[Any] | None = None, start_delay: float = 0.0
         ) -> dict[str, list[list[Any]]]:
    """Run ``scenario`` against the server started by ``command``; return each client's record.

    With ``signature`` (a reference's ``schedule_signature``) the run stops with
    ``OtherSchedule`` once its first phases show a different one. ``start_delay`` seconds pass
    between the server's ports being bound and the first client: another moment on its lcm
    clock (``conform`` varies it when runs keep landing on another phase).
    """
    server = Server(command, scenario.get("params", []), seed)
    clients: dict[str, Client] = {}
    record: dict[str, list[list[Any]]] = {c["name"]: [] for c in scenario["clients"]}
    script: dict[int, list[tuple[str, str]]] = {}
    for phase, name, text in scenario.get("script", []):
        script.setdefault(int(phase), []).append((name, text))
    try:
        def connect(phase: int) -> None:
            """Open the clients of ``phase``: inits back to back, then wait for the replies.

            At phase 0 a trainer comes first and turns its eye on: the server then waits for
            its (done) every cycle, so all the others join in the same think phase, whatever
            the speed of this process (before kick-off a server with nobody to wait for
            cycles every 50 ms, and would take in clients in whatever cycle they arrive).
            """
            specs = [s for s in scenario["clients"] if int(s.get("connect", 0)) == phase]
            lock = next((s for s in specs if s["kind"] == "trainer"), None) if phase == 0 \
                else None
            if lock is not None:
                t = clients[lock["name"]] = Client(lock, server)
                t.send(lock["init"], to_init_port=True)
                _wait([t], lambda: bool(t.inbox), "the trainer's init reply")
                t.send("(eye on)")
                t.expects_think = True
                _wait([t], lambda: t.thinking, "the trainer's first (think)")
                specs = [s for s in specs if s is not lock]
            opened = []
            for spec in specs:
                c = Client(spec, server)
                clients[c.name] = c
                c.send(spec["init"], to_init_port=True)
                opened.append(c)
            for c in opened:
                if c.spec.get("expect_reply", True):
                    _wait([c], lambda c=c: bool(c.inbox), f"{c.name}'s init reply")
            if lock is not None:
                t.thinking = False
                t.send("(done)")

        def collect(phase: int) -> None:
            for c in clients.values():
                c.drain()
                for text in c.inbox:
                    record[c.name].append([phase, _normalise(text, server)])
                c.inbox = []

        if start_delay > 0:
            time.sleep(start_delay)
        connect(0)
        for phase in range(int(scenario["cycles"])):
            if server.proc.poll() is not None:
                raise ScenarioError(f"server exited in phase {phase}")
            think_phase(list(clients.values()))
            collect(phase)
            if signature is not None and phase < SIGNATURE_PHASES:
                # the phases so far against the reference's: stop at the first that parts
                want = [e for e in signature if e[1] <= phase]
                if schedule_signature(record, phase + 1) != want:
                    raise OtherSchedule
            if phase:
                connect(phase)
            for name, text in script.get(phase, []):
                to_init = text.startswith("@init:")
                c = clients[name]
                c.send(text.removeprefix("@init:"), to_init_port=to_init)
                if c.kind in ("player", "goalie") and text.startswith("(bye"):
                    c.expects_think = False  # it has left: no more (think) for it
                if (c.kind in ("trainer", "olcoach") and c.addr is not None
                        and re.match(r"\(eye (on|off)\)", text)):
                    c.expects_think = text.startswith("(eye on")
            for c in clients.values():
                if c.thinking:
                    c.thinking = False
                    if not c.spec.get("no_done"):
                        c.send("(done)")
        # the messages of the last step (the server sends them before its next think)
        think_phase(list(clients.values()))
        collect(int(scenario["cycles"]))
    finally:
        for c in clients.values():
            c.sock.close()
        files = server.close(scenario.get("keep_files", []))
    end = int(scenario["cycles"]) + 1
    for name, texts in files.items():
        record[name] = [[end, text] for text in texts]
    return record


def schedule_signature(record: dict[str, list[list[Any]]],
                       phases: int = SIGNATURE_PHASES) -> list[Any]:
    """When each client's ``see`` came in the first phases, relative to its ``sense_body``.

    Before v18 the 150 ms ``see`` schedule runs on the server's 300 ms lcm clock from server
    start, so which cycles bring a ``see`` depends on the cycle (modulo 3) in which a player
    connected: a moment no client controls, in rcssserver as in ours. Two runs are comparable
    only when this signature is the same; ``conform`` plays until it is.
    """
    sig = []
    for name in sorted(record):
        for phase, text in record[name]:
            if phase < phases and text.startswith(("(see ", "(sense_body ")):
                sig.append((name, phase, text.split(" ", 2)[0], text.split(" ", 2)[1]))
    return sig
