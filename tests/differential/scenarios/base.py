"""Builders for scenarios. A scenario is plain data (a dict that JSON keeps as it is):

``name``, ``covers`` (one line: what it shows), ``params`` (``server::…`` arguments on top of
``runner.BASE_ARGS``), ``cycles`` (think phases), ``clients`` (``name``, ``kind`` — player,
goalie, trainer, olcoach or monitor —, ``init`` line, ``connect`` phase), ``script``
(``[phase, client, text]`` sent in that think phase; ``@init:`` sends to the client's init port)
and optionally ``period`` (trials of that many phases: random fields are compared as
distributions across trials), ``runs`` and ``keep_files`` (see :func:`scenario`).
"""

from __future__ import annotations

from typing import Any

Scenario = dict[str, Any]


def player(name: str, team: str, version: int | None, goalie: bool = False,
           connect: int = 0) -> dict[str, Any]:
    init = f"(init {team}" + (f" (version {version})" if version is not None else "")
    init += " (goalie))" if goalie else ")"
    return {"name": name, "kind": "goalie" if goalie else "player", "init": init,
            "connect": connect}


def trainer(version: int = 15, connect: int = 0, name: str = "trainer") -> dict[str, Any]:
    return {"name": name, "kind": "trainer", "init": f"(init (version {version}))",
            "connect": connect}


def olcoach(name: str, team: str, version: int = 15, connect: int = 0) -> dict[str, Any]:
    return {"name": name, "kind": "olcoach", "init": f"(init {team} (version {version}))",
            "connect": connect}


def monitor(name: str, version: int = 4, connect: int = 0) -> dict[str, Any]:
    return {"name": name, "kind": "monitor", "init": f"(dispinit version {version})",
            "connect": connect}


class Script:
    """Commands by phase: ``s.at(3, "p1", "(dash 100)", "(turn 30)")``."""

    def __init__(self) -> None:
        self.items: list[list[Any]] = []

    def at(self, phase: int, client: str, *texts: str) -> Script:
        for t in texts:
            self.items.append([phase, client, t])
        return self


def scenario(name: str, covers: str, clients: list[dict[str, Any]], script: Script,
             cycles: int, params: list[str] | None = None, period: int | None = None,
             runs: int | None = None, keep_files: list[str] | None = None,
             chance_sees: list[list[Any]] | None = None) -> Scenario:
    """``period``: trials of that many phases (their draws compared as distributions);
    ``runs``: reference runs to capture when two may well repeat a coin toss; ``keep_files``:
    glob patterns of files the server writes in its working directory (a ``.kwy`` log), read
    when it has stopped and compared like messages (``runner.file_messages``); ``chance_sees``:
    ``[client, time]`` pairs whose ``see`` shows a field rcssserver set by a coin toss (the
    keepaway reset), taken as draws (``compare.compare``)."""
    out: Scenario = {"name": name, "covers": covers, "params": params or [], "cycles": cycles,
                     "clients": clients, "script": script.items}
    if period:
        out["period"] = period
    if runs:
        out["runs"] = runs
    if keep_files:
        out["keep_files"] = keep_files
    if chance_sees:
        out["chance_sees"] = chance_sees
    return out


# Malformed variants sent beside real commands: each gets rcssserver's answer.
BAD_PLAYER_INPUT = [
    "(dash)", "(dash abc)", "(dash 1e400)", "(turn nan)", "(kick 1 2 3 4)", "(foo)",
    "((", ")", "(dash 100", "(turn 30))", "(say)", "(change_view sideways)",
    "(move 1)", "(tackle)", "(catch)", "(turn_neck 999999999999999999999)",
]
BAD_TRAINER_INPUT = [
    "(move)", "(move (ball))", "(move (player) 1 2)", "(change_mode no_such_mode)",
    "(change_mode)", "(eye maybe)", "(ear)", "(look more)", "(foo)", "((", "(say)",
    "(change_player_type Nobody 1 2)", "(recover 1)", "(check_ball 1)",
]
