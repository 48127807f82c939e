"""A soccer player client: the world-model plumbing every player process shares.

Why a base class: the goalie and the learning attackers differ only in how they choose a
command; connecting (``(init Team (version V) [(goalie)])``), reading the parameter messages,
keeping the world model current and keeping the ball in view with the neck are the same.
``rolesoccer player`` (see :func:`main` in ``agents.passing.attacker``) starts a learning
attacker by hand.
"""

from __future__ import annotations

from agents.client import Agent
from agents.sensors import Hear, See, SenseBody, param_dict
from agents.skills import neck_to_ball, neck_towards
from agents.world_model import WorldModel

__all__ = ["SoccerAgent", "SUPPORTED_VERSIONS"]

SUPPORTED_VERSIONS = (15, 18, 19)


class SoccerAgent(Agent):
    """A player with a world model. Subclasses implement :meth:`decide`."""

    track_ball_with_neck = True

    def __init__(self, team: str, version: int = 15, goalie: bool = False) -> None:
        if version not in SUPPORTED_VERSIONS:
            raise ValueError(f"protocol version {version} not supported {SUPPORTED_VERSIONS}")
        self.version = version
        self.wm = WorldModel(team=team, is_goalie=goalie)
        self.errors: list[str] = []
        self._view_step = 0
        self._view_held = False

    def init_message(self) -> str:
        goalie = " (goalie)" if self.wm.is_goalie else ""
        return f"(init {self.wm.team} (version {self.version}){goalie})"

    def on_init(self, reply: list) -> None:
        if len(reply) >= 4 and reply[0] == "init":
            self.wm.side = str(reply[1])
            self.wm.unum = int(reply[2])
            self.wm.play_mode = str(reply[3])

    def on_message(self, head: str, record: object) -> None:
        wm = self.wm
        if head == "sense_body":
            assert isinstance(record, SenseBody)
            wm.on_sense_body(record)
        elif head == "see":
            assert isinstance(record, See)
            wm.on_see(record)
        elif head == "hear":
            assert isinstance(record, Hear)
            wm.on_hear(record)
            self.on_heard(record)
        elif head == "server_param":
            wm.set_params(param_dict(record))  # type: ignore[arg-type]
        elif head == "player_type":
            vals = param_dict(record)  # type: ignore[arg-type]
            if vals.get("id") == 0:
                vals.pop("id")
                wm.set_params(vals)
        elif head == "error":
            self.errors.append(" ".join(map(str, record[1:])))  # type: ignore[index]
        elif head == "ok" and len(record) > 1 and record[1] == "synch_see":  # type: ignore[arg-type]
            self.wm.synch_see = True

    def on_heard(self, h: Hear) -> None:
        """Hook for subclasses: a heard message (referee, trainer, players)."""

    def decide(self) -> str | None:
        """The body command of this cycle, or None."""
        return None

    def look_at(self) -> tuple[float, float] | None:
        """Where the head should point this cycle; None: at the ball (the default)."""
        return None

    def realign_view(self) -> None:
        """Restart the see schedule now (protocol >= 18, synch_see).

        A synch_see player gets a normal-width ``see`` every 2nd cycle, counted from when it
        connected, so which cycles of an episode bring a ``see`` depends on connection timing.
        Switching to narrow (a see every cycle, which resets the server's count) and back to
        normal makes the schedule start at the same cycle of every episode. A player that held
        its view narrow while waiting (:meth:`hold_view`) has its count reset already and goes
        straight to normal: then the cycle it heard the start in brought a see in every run
        too, and runs repeat (without the hold, that see came or not with the connection's
        phase, and a seeded run once in a few parted from another there).
        """
        if self.wm.synch_see:
            self._view_step = 4 if self._view_held else 1
            self._view_held = False

    def hold_view(self) -> None:
        """Between episodes (and before the first): a narrow view, a see every cycle whatever
        the schedule's phase, so the episode's start finds the same see schedule in every run.
        The commands go out through :meth:`view_commands`, also while the agent is idle."""
        if self.wm.synch_see and not self._view_held:
            self._view_step = 3
            self._view_held = True

    def view_commands(self) -> list[str]:
        """The ``change_view`` this cycle's schedule handling asks for (at most one)."""
        step = self._view_step
        if step == 1 or step == 3:
            self._view_step = 2 if step == 1 else 0
            return ["(change_view narrow)"]
        if step == 2 or step == 4:
            self._view_step = 0
            return ["(change_view normal)"]
        return []

    def act(self) -> list[str]:
        cmds = []
        body = self.decide()
        if body:
            cmds.append(body)
        if self.track_ball_with_neck:
            point = self.look_at()
            neck = neck_to_ball(self.wm) if point is None else neck_towards(self.wm, point)
            if neck:
                cmds.append(neck)
        cmds += self.view_commands()
        return cmds
