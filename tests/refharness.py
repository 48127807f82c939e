"""An in-process match for referee tests: a real Stadium on ephemeral ports, players connected
through its init port, positions set with trainer commands, steps run one by one.

Nothing here sleeps: each ``step()`` is one ``Stadium::step`` (think-phase commands first).
"""

from __future__ import annotations

import socket
from typing import Any

from protocol import params as P
from server.physics.world import slot_of
from server.stadium import Stadium

BASE = {"port": 0, "coach_port": 0, "olcoach_port": 0, "coach": True, "coach_w_referee": True,
        "player_rand": 0.0, "ball_rand": 0.0, "kick_rand": 0.0, "wind_none": True,
        "wind_force": 0.0, "wind_rand": 0.0, "tackle_rand_factor": 0.0,
        "game_logging": False, "text_logging": False}


class Match:
    """``Match(n_left, n_right, **server_params)``; team ``A`` is left, ``B`` right."""

    def __init__(self, n_left: int = 2, n_right: int = 2, goalies: bool = True,
                 pp: dict[str, Any] | None = None, seed: int = 1, version: int = 15,
                 **sp: Any) -> None:
        self.st = Stadium(P.server_params({**BASE, **sp}), P.player_params(pp or {}), seed=seed)
        self.said: list[tuple[int, str]] = []
        inner = self.st.referee_say

        def say(msg: str) -> None:
            self.said.append((self.st.world.time, msg))
            inner(msg)

        self.st.referee_say = say  # type: ignore[method-assign]
        self._socks: list[socket.socket] = []
        self.clients: dict[int, Any] = {}
        self.player_socks: dict[int, socket.socket] = {}
        for team, n in (("A", n_left), ("B", n_right)):
            for u in range(1, n + 1):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                s.bind(("127.0.0.1", 0))
                s.setblocking(False)
                self._socks.append(s)
                self.player_socks[slot_of(0 if team == "A" else 1, u)] = s
                goalie = " (goalie)" if goalies and u == 1 else ""
                self.st._on_player_port(f"(init {team} (version {version}){goalie})\0".encode(),
                                        s.getsockname())
        self.clients = dict(self.st.players)

    @property
    def w(self) -> Any:
        return self.st.world

    def trainer(self, text: str) -> str:
        out: list[str] = []
        self.st.trainer_commands.execute(text, out.append)
        return out[0] if out else ""

    def move(self, side: str, unum: int, x: float, y: float, body: float = 0.0) -> None:
        team = "A" if side == "l" else "B"
        assert self.trainer(f"(move (player {team} {unum}) {x} {y} {body} 0 0)") == "(ok move)"

    def ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        assert self.trainer(f"(move (ball) {x} {y} 0 {vx} {vy})") == "(ok move)"

    def mode(self, mode: str) -> None:
        assert self.trainer(f"(change_mode {mode})") == "(ok change_mode)"

    def command(self, side: str, unum: int, text: str) -> None:
        slot = slot_of(0 if side == "l" else 1, unum)
        self.st._client_message(self.clients[slot], (text + "\0").encode())

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.st.new_simulator_step()

    def endpoint(self) -> socket.socket:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind(("127.0.0.1", 0))
        s.setblocking(False)
        self._socks.append(s)
        return s

    @staticmethod
    def drain(sock: socket.socket) -> list[bytes]:
        """Everything the server has sent to ``sock`` so far (its sends are immediate)."""
        out = []
        while True:
            try:
                out.append(sock.recvfrom(65536)[0])
            except BlockingIOError:
                return out

    def inbox(self, side: str, unum: int) -> list[str]:
        data = self.drain(self.player_socks[slot_of(0 if side == "l" else 1, unum)])
        return [d.rstrip(b"\0").decode("latin-1") for d in data]

    def connect_coach(self, side: str, version: int = 19) -> tuple[socket.socket, Any]:
        s = self.endpoint()
        team = "A" if side == "l" else "B"
        self.st._on_olcoach_port(f"(init {team} (version {version}))\0".encode(),
                                 s.getsockname())
        return s, self.st.olcoaches[0 if side == "l" else 1]

    def coach(self, coach: Any, text: str) -> None:
        self.st._client_message(coach, (text + "\0").encode())

    def messages(self) -> list[str]:
        return [m for _, m in self.said]

    def close(self) -> None:
        self.st.close()
        for s in self._socks:
            s.close()
