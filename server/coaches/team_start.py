"""``team_l_start`` / ``team_r_start``: the server starts the teams itself (Stadium::startTeams,
Stadium::killTeams).

Outside play_on, after each step, the left command is run with ``/bin/sh -c`` once; the right
one once the left team has connected (so the left team gets side ``l``).  When the match ends
(finalize) each started process gets SIGINT, as rcssserver sends it.
"""

from __future__ import annotations

import os
import signal
import subprocess
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from server.stadium import Stadium

__all__ = ["TeamStarter"]


class TeamStarter:
    def __init__(self, stadium: Stadium) -> None:
        self.st = stadium
        self.children: list[subprocess.Popen | None] = [None, None]

    def _start(self, command: str) -> subprocess.Popen | None:
        self.st.log(f'Starting "/bin/sh -c {command}"')
        try:
            return subprocess.Popen(["/bin/sh", "-c", command], start_new_session=False)
        except OSError as exc:
            self.st.log(f"Error: Could not execute \"/bin/sh -c {command}\": {exc}")
            return None

    def after_step(self) -> None:
        """Stadium::startTeams."""
        st = self.st
        if st.world.play_mode == "play_on":
            return
        left, right = str(st.sp.team_l_start), str(st.sp.team_r_start)
        if self.children[0] is None and left:
            self.children[0] = self._start(left)
        if self.children[1] is None and right and st.world.team_names[0] is not None:
            self.children[1] = self._start(right)

    def kill(self, wait: bool = True) -> None:
        """Stadium::killTeams: SIGINT to every started team, then (``wait``) up to a second for
        each to exit. Once: a second call, e.g. after a second signal cut the waiting short,
        returns at once."""
        if getattr(self, "_killed", False):
            return
        self._killed = True
        for child in self.children:
            if child is not None and child.poll() is None:
                self.st.log(f"Killing {child.pid}")
                try:
                    os.kill(child.pid, signal.SIGINT)
                except OSError:
                    pass
        for child in self.children:
            if child is not None and wait:
                try:
                    child.wait(timeout=1.0)
                except subprocess.TimeoutExpired:
                    pass
