"""Shared helpers for the agents/passing integration tests: a server on free ports and a
scripted trainer.

Tests run ``rolesoccer-server`` (``python -m server``). Set ``ROLESOCCER_TEST_RCSSSERVER`` to
the path of a real rcssserver binary to run the same tests against it instead (local checks;
CI never needs it).
"""

from __future__ import annotations

import os
import subprocess
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from agents.client import Agent
from agents.sensors import SeeGlobal
from tests.serverproc import REFERENCE_ARGS, free_udp_ports, running_server

ROOT = Path(__file__).resolve().parent.parent
HAVE_SERVER = (ROOT / "server" / "__main__.py").exists()
RCSS = os.environ.get("ROLESOCCER_TEST_RCSSSERVER")

needs_server = pytest.mark.skipif(
    not HAVE_SERVER and not RCSS,
    reason="rolesoccer-server (server/__main__.py) does not exist yet",
)


@contextmanager
def soccer_server(seed: int = 1, extra: list[str] | None = None) -> Iterator[tuple[int, int]]:
    """Yield (player port, trainer port) of a fresh noise-free synch-mode server."""
    if RCSS:
        ports = free_udp_ports(3)
        env = dict(os.environ, LD_LIBRARY_PATH=str(Path(RCSS).resolve().parent))
        proc = subprocess.Popen(
            [RCSS, f"server::port={ports[0]}", f"server::coach_port={ports[1]}",
             f"server::olcoach_port={ports[2]}", *REFERENCE_ARGS, *(extra or [])],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd="/tmp")
        try:
            time.sleep(0.5)
            yield ports[0], ports[1]
        finally:
            proc.terminate()
            proc.wait(5)
        return
    with running_server(extra_args=extra, seed=seed) as srv:
        yield srv.port, srv.coach_port


class ScriptTrainer(Agent):
    """Places objects at time 0 (``setup`` commands), starts play, records ``see_global``.

    ``finished`` becomes true after ``cycles`` cycles of play or when ``stop(see)`` says so.
    """

    one_command_per_datagram = True
    act_after = "see_global"

    def __init__(self, setup: list[str], cycles: int, stop=None) -> None:
        self.setup = setup
        self.cycles = cycles
        self.stop = stop
        self.seen: list[SeeGlobal] = []
        self.heard: list[str] = []
        self.heard_times: list[int] = []
        self.started_at: int | None = None
        self.thinks = 0

    def init_message(self) -> str:
        return "(init (version 15))"

    def after_init(self) -> list[str]:
        return ["(eye on)", "(ear on)"]

    def on_message(self, head: str, record: object) -> None:
        if head == "see_global":
            self.seen.append(record)  # type: ignore[arg-type]
        elif head == "hear":
            self.heard.append(record.message)  # type: ignore[attr-defined]
            self.heard_times.append(record.time)  # type: ignore[attr-defined]

    def act(self) -> list[str]:
        self.thinks += 1
        if self.started_at is None:
            if self.thinks < 3:  # let every client's handshake settle
                return []
            if self.thinks < 5:
                # The scene is placed twice: once for the players to see it (what each did
                # before it depended on how many pre-kick-off cycles its connection happened to
                # take: a goalie still turning to where it stood missed the ball in one run of
                # four), and again, exactly as set, as play starts.
                return [*self.setup] if self.thinks == 3 else []
            self.started_at = self.seen[-1].time if self.seen else 0
            return [*self.setup, "(change_mode play_on)"]
        if self.seen and (self.seen[-1].time - self.started_at >= self.cycles
                          or (self.stop is not None and self.stop(self.seen[-1]))):
            self.finished = True
        return []
