"""End to end over UDP: the capture of rcss_messages_by_version.json replayed against a real
rolesoccer-server process, for every captured protocol version.

As in the capture: a fresh server; the probe player (the version under test), a v15 teammate
and a v15 opponent, a v15 trainer that places ball and players and changes to play_on; every
client answers (think) with (done). The first see and sense_body messages after play_on must
equal rcssserver's (see up to its random fields, as in test_sensors_see, and up to the phase
of the see schedule).
"""

from __future__ import annotations

import select
import socket
import time

import pytest
from physics_refdata import load_json
from serverproc import running_server
from test_sensors_see import compatible

MESSAGES = load_json("rcss_messages_by_version.json")["versions"]
VERSIONS = sorted(MESSAGES, key=lambda k: MESSAGES[k]["version"])


class Client:
    def __init__(self, port: int) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.addr = ("127.0.0.1", port)
        self.got: list[str] = []

    def send(self, text: str) -> None:
        self.sock.sendto(text.encode() + b"\0", self.addr)

    def close(self) -> None:
        self.sock.close()


def pump(clients: list[Client], seconds: float, until=None) -> None:
    """Receive for ``seconds`` (or until ``until()``), answering every (think) with (done)."""
    end = time.monotonic() + seconds
    while time.monotonic() < end and not (until and until()):
        ready, _, _ = select.select([c.sock for c in clients], [], [], 0.02)
        for c in clients:
            if c.sock in ready:
                data, addr = c.sock.recvfrom(8192)
                text = data.split(b"\0", 1)[0].decode("latin-1")
                c.addr = addr
                c.got.append(text)
                if text == "(think)":
                    c.send("(done)")


@pytest.mark.parametrize("key", VERSIONS)
def test_see_and_sense_body_over_udp(key: str) -> None:
    ref = MESSAGES[key]
    version = float(ref["version"])
    with running_server() as srv:
        probe, mate, opp, trainer = (Client(srv.port), Client(srv.port), Client(srv.port),
                                     Client(srv.coach_port))
        clients = [probe, mate, opp, trainer]
        try:
            probe.send(f"(init ProbeTeam (version {version:g}))")
            pump(clients, 5.0, lambda: any(m.startswith("(init") for m in probe.got))
            mate.send("(init ProbeTeam (version 15))")
            pump(clients, 5.0, lambda: any(m.startswith("(init") for m in mate.got))
            opp.send("(init OtherTeam (version 15))")
            pump(clients, 5.0, lambda: any(m.startswith("(init") for m in opp.got))
            trainer.send("(init (version 15))")
            pump(clients, 5.0, lambda: "(init ok)" in trainer.got)
            for cmd in ("(move (ball) 5 1 0 0 0)", "(move (player ProbeTeam 1) 0 0 0 0 0)",
                        "(move (player ProbeTeam 2) 8 -4 180 0 0)",
                        "(move (player OtherTeam 1) 12 6 180 0 0)", "(change_mode play_on)"):
                trainer.send(cmd)
                pump(clients, 0.05)

            def played() -> list[str]:
                return [m for m in probe.got if m.startswith(("(see", "(sense_body"))
                        and int(m.split()[1]) >= 1]

            pump(clients, 20.0, lambda: sum(m.startswith("(see") for m in played()) >= 3
                 and sum(m.startswith("(sense_body") for m in played()) >= 3)
        finally:
            for c in clients:
                c.close()
    sees = [m for m in played() if m.startswith("(see")][:3]
    bodies = [m for m in played() if m.startswith("(sense_body")][:3]
    assert "(hear 0 referee play_on)" in probe.got
    assert bodies == ref["sense_body_samples_play_on"]
    # the see schedule: its phase depends on how many cycles ran before play_on (in rcssserver
    # too), its rhythm does not: synch_see normal every 2nd cycle, else 2 sees per 3 cycles
    times = [int(s.split()[1]) for s in sees]
    gaps = [b - a for a, b in zip(times, times[1:], strict=False)]
    assert gaps == [2, 2] if version >= 18 else sorted(gaps) == [1, 2], times
    # the scene does not move: each see equals rcssserver's up to the time and random fields
    for ours, theirs in zip(sees, ref["see_samples_play_on"], strict=True):
        ours = "(see " + theirs.split()[1] + ours[ours.index(" ", 5):]
        assert compatible(ours, theirs, version) == [], (ours, theirs)


def test_say_and_hear_over_udp() -> None:
    """A v15 player's say reaches a v15 teammate, a v7 opponent and the ear-on trainer."""
    with running_server() as srv:
        a, b, c, trainer = (Client(srv.port), Client(srv.port), Client(srv.port),
                            Client(srv.coach_port))
        clients = [a, b, c, trainer]
        try:
            for cl, init in ((a, "(init Talk (version 15))"), (b, "(init Talk (version 15))"),
                             (c, "(init Other (version 7))")):
                cl.send(init)
                pump(clients, 5.0, lambda cl=cl: any(m.startswith("(init") for m in cl.got))
            trainer.send("(init (version 15))")
            pump(clients, 5.0, lambda: "(init ok)" in trainer.got)
            trainer.send("(ear on)")
            for cmd in ("(move (ball) 30 30 0 0 0)", "(move (player Talk 1) 0 0 0 0 0)",
                        "(move (player Talk 2) 10 0 90 0 0)", "(move (player Other 1) 0 10 0 0 0)"):
                trainer.send(cmd)
                pump(clients, 0.05)
            pump(clients, 0.3)
            a.send("(say hello)")
            # a's own copy too: it can sit behind other datagrams on a's socket (the pump reads
            # one per socket per pass) when the others already have theirs
            pump(clients, 5.0, lambda: any('"hello"' in m for m in b.got)
                 and any("hello" in m for m in c.got) and any("hello" in m for m in trainer.got)
                 and any("hello" in m for m in a.got))
        finally:
            for cl in clients:
                cl.close()
    heard_b = [m for m in b.got if "hello" in m]
    heard_c = [m for m in c.got if "hello" in m]
    heard_a = [m for m in a.got if "hello" in m]
    assert len(heard_b) == 1 and heard_b[0].endswith(' 90 our 1 "hello")'), heard_b
    assert len(heard_c) == 1 and heard_c[0].endswith(' -90 "hello")'), heard_c  # v7: no our/opp
    assert heard_a and heard_a[0].endswith(' self "hello")'), heard_a
    assert any(m.endswith('(p "Talk" 1) "hello")') for m in trainer.got), trainer.got[-5:]
