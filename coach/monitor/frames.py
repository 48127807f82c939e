"""One frame of the game as the page draws it, read from any monitor or game-log format.

The page never sees a server's wire format: every source (a live v3-v5 monitor, rcssserver's
JSON monitor, an RCG v4-v6 or JSON game log) is turned into the same small JSON object, so the
JavaScript has one reader and one drawing path.  A frame is::

    {"type": "frame", "t": time, "st": stoppage time, "pm": "play_on",
     "tm": [[left name or null, score, pen_score, pen_miss], [right ...]],
     "b": [x, y, vx, vy],
     "p": [[side 0|1, unum, type, state, x, y, vx, vy, body, neck, high 1|0, view angle,
            stamina, effort, recovery, capacity or null, arm x or null, arm y or null,
            focus dist or null, focus dir or null, focus side or null, focus unum or null], ...]}

Only enabled players (``state != 0``) are listed.  Numbers are rounded to what a screen can
show (centimetres, tenths of a degree) so 22 players fit in about 2 KB per cycle.

The formats are rcssserver 19's (``serializermonitor.cpp``: SerializerMonitorStdv3..v5 and
SerializerMonitorJSON): a text show is ``(show T (pm N) (tm L R SL SR [PL ML PR MR]) ((b) x y vx
vy) ((l 1) type state x y vx vy body neck [arm_x arm_y] (v h|l width) [(fp dist dir)] (s stamina
effort recovery [capacity]) [(f side unum)] (c counts...)) ...)``; a game log's show has no
``pm``/``tm`` (they come on their own ``(playmode T mode)`` / ``(team T L R SL SR)`` lines).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

__all__ = ["PLAY_MODES", "FrameError", "GameState", "parse_params", "parse_player_type"]

# rcssserver's PLAYMODE_STRINGS (types.h): the index is the ``(pm N)`` of a text show.
PLAY_MODES = (
    "", "before_kick_off", "time_over", "play_on", "kick_off_l", "kick_off_r", "kick_in_l",
    "kick_in_r", "free_kick_l", "free_kick_r", "corner_kick_l", "corner_kick_r", "goal_kick_l",
    "goal_kick_r", "goal_l", "goal_r", "drop_ball", "offside_l", "offside_r", "penalty_kick_l",
    "penalty_kick_r", "first_half_over", "pause", "human_judge", "foul_charge_l",
    "foul_charge_r", "foul_push_l", "foul_push_r", "foul_multiple_attack_l",
    "foul_multiple_attack_r", "foul_ballout_l", "foul_ballout_r", "back_pass_l", "back_pass_r",
    "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l", "catch_fault_r",
    "indirect_free_kick_l", "indirect_free_kick_r", "penalty_setup_l", "penalty_setup_r",
    "penalty_ready_l", "penalty_ready_r", "penalty_taken_l", "penalty_taken_r",
    "penalty_miss_l", "penalty_miss_r", "penalty_score_l", "penalty_score_r",
    "illegal_defense_l", "illegal_defense_r",
)

_NUM = r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|nan|inf)"
_SHOW_HEAD = re.compile(
    rf"\(show (\d+)(?: \(pm (\d+)\))?(?: \(tm (\S+) (\S+) (\d+) (\d+)((?: \d+){{4}})?\))?"
    rf" \(\(b\) ({_NUM}) ({_NUM}) ({_NUM}) ({_NUM})\)")
_PLAYER = re.compile(
    rf" \(\(([lr]) (\d+)\) (\d+) (0x[0-9a-fA-F]+|\d+) ({_NUM}) ({_NUM}) ({_NUM}) ({_NUM})"
    rf" ({_NUM}) ({_NUM})(?: ({_NUM}) ({_NUM}))? \(v ([hl]) ({_NUM})\)"
    rf"(?: \(fp ({_NUM}) ({_NUM})\))? \(s ({_NUM}) ({_NUM}) ({_NUM})(?: ({_NUM}))?\)"
    rf"(?: \(f ([lr]) (\d+)\))?(?: \(c[\d ]*\))?\)")
_MSG = re.compile(r'\(msg (\d+) (\d+) "(.*)"\)\s*$', re.S)
_TEAM = re.compile(r"\(team (\d+) (\S+) (\S+) (\d+) (\d+)((?: \d+){4})?\)\s*$")
_PLAYMODE = re.compile(r"\(playmode (\d+) (\w+)\)\s*$")
_PARAM = re.compile(r"\((\w+) ([^()]*)\)")
_SIDES = {"l": 0, "r": 1}


class FrameError(ValueError):
    """A line or datagram that is not any known monitor or log record."""


def _f(v: str | float | int | None, nd: int) -> float | None:
    """Round for the page; NaN and infinities (a C++ stream prints ``nan``) become null."""
    if v is None:
        return None
    x = float(v)
    if x != x or x in (float("inf"), float("-inf")):
        return None
    r = round(x, nd)
    return int(r) if r == int(r) else r


def _value(text: str) -> Any:
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text.strip('"')


def parse_params(text: str) -> tuple[str, dict[str, Any]] | None:
    """``(server_param (a 1)...)`` / ``(player_param ...)`` / JSON ``{"server_param":{...}}``
    to (kind, values); None for anything else."""
    text = text.strip()
    for kind in ("server_param", "player_param"):
        if text.startswith(f"({kind} "):
            return kind, {k: _value(v) for k, v in _PARAM.findall(text)}
        if text.startswith(f'{{"{kind}"'):
            obj = _loads(text)
            if isinstance(obj, dict) and isinstance(obj.get(kind), dict):
                return kind, obj[kind]
    return None


def parse_player_type(text: str) -> dict[str, Any] | None:
    """A ``(player_type (id N)...)`` line or its JSON form, as a dict (id included)."""
    text = text.strip()
    if text.startswith("(player_type "):
        return {k: _value(v) for k, v in _PARAM.findall(text)}
    if text.startswith('{"player_type"'):
        obj = _loads(text)
        if isinstance(obj, dict) and isinstance(obj.get("player_type"), dict):
            return obj["player_type"]
    return None


def _loads(text: str) -> Any:
    """rcssserver's JSON: messages may hold raw control characters; numbers may be ``nan``."""
    try:
        return json.loads(text, strict=False)
    except ValueError:
        fixed = re.sub(r"(?<=[:\[,])(-?)(nan|inf)(?=[,}\]])", r'"\1\2"', text)
        try:
            return json.loads(fixed, strict=False)
        except ValueError as exc:
            raise FrameError(f"bad JSON record: {exc}") from None


def _team_list(name: str, score: str | int, pens: str | None) -> list[Any]:
    pen = [int(x) for x in pens.split()] if pens else None
    return [None if name == "null" else name, int(score)] + ([pen[0], pen[1]] if pen else [0, 0])


@dataclass
class GameState:
    """What a reader knows at a point of a game: the last play mode, teams and score, the
    parameters; :meth:`frame` builds the page's frame from a show record and this context.

    One reader serves every source: monitor datagrams (shows carry pm and tm) and log lines
    (playmode and team records come separately and apply to the shows after them)."""

    play_mode: str = "before_kick_off"
    teams: list[list[Any]] = field(default_factory=lambda: [[None, 0, 0, 0], [None, 0, 0, 0]])
    server_param: dict[str, Any] = field(default_factory=dict)
    player_param: dict[str, Any] = field(default_factory=dict)
    player_types: dict[int, dict[str, Any]] = field(default_factory=dict)

    # ------------------------------------------------------------------ records
    def feed(self, text: str) -> tuple[str, Any]:
        """Read one record. Returns (kind, value): ("frame", dict), ("msg", [t, board, text]),
        ("playmode", mode), ("team", teams), ("param", kind), ("player_type", id),
        ("other", None) for headers a log may carry; raises FrameError for garbage."""
        text = text.rstrip("\0\r\n")
        if text.startswith("(show "):
            return "frame", self._sexp_show(text)
        if text.startswith("{"):
            return self._json_record(text)
        if text.startswith("(msg "):
            m = _MSG.match(text)
            if not m:
                raise FrameError(f"bad msg: {text[:60]!r}")
            return "msg", [int(m.group(1)), int(m.group(2)), m.group(3)]
        if text.startswith("(playmode "):
            m = _PLAYMODE.match(text)
            if not m:
                raise FrameError(f"bad playmode: {text[:60]!r}")
            self.play_mode = m.group(2)
            return "playmode", self.play_mode
        if text.startswith("(team "):
            m = _TEAM.match(text)
            if not m:
                raise FrameError(f"bad team: {text[:60]!r}")
            pens = m.group(6)
            half = pens.split() if pens else None
            self.teams = [_team_list(m.group(2), m.group(4), " ".join(half[:2]) if half else None),
                          _team_list(m.group(3), m.group(5), " ".join(half[2:]) if half else None)]
            return "team", self.teams
        params = parse_params(text)
        if params is not None:
            setattr(self, params[0], params[1])
            return "param", params[0]
        ptype = parse_player_type(text)
        if ptype is not None and "id" in ptype:
            self.player_types[int(ptype["id"])] = ptype
            return "player_type", int(ptype["id"])
        raise FrameError(f"unknown record: {text[:60]!r}")

    # ------------------------------------------------------------------ text shows
    def _sexp_show(self, text: str) -> dict[str, Any]:
        m = _SHOW_HEAD.match(text)
        if not m:
            raise FrameError(f"bad show: {text[:60]!r}")
        if m.group(2) is not None:
            pm = int(m.group(2))
            self.play_mode = PLAY_MODES[pm] if 0 <= pm < len(PLAY_MODES) else f"mode {pm}"
        if m.group(3) is not None:
            pens = m.group(7).split() if m.group(7) else None
            self.teams = [
                _team_list(m.group(3), m.group(5), " ".join(pens[:2]) if pens else None),
                _team_list(m.group(4), m.group(6), " ".join(pens[2:]) if pens else None)]
        players = []
        end = m.end()
        for p in _PLAYER.finditer(text, end):
            if p.start() != end:
                raise FrameError(f"bad player record in show {m.group(1)} at {end}")
            end = p.end()
            state = int(p.group(4), 16) if p.group(4).startswith("0x") else int(p.group(4))
            if state == 0:
                continue
            g = p.group
            players.append([
                _SIDES[g(1)], int(g(2)), int(g(3)), state, _f(g(5), 2), _f(g(6), 2),
                _f(g(7), 2), _f(g(8), 2), _f(g(9), 1), _f(g(10), 1), 1 if g(13) == "h" else 0,
                _f(g(14), 1), _f(g(17), 0), _f(g(18), 3), _f(g(19), 3), _f(g(20), 0),
                _f(g(11), 2), _f(g(12), 2), _f(g(15), 2), _f(g(16), 1),
                _SIDES[g(21)] if g(21) else None, int(g(22)) if g(22) else None])
        if text[end:].strip() != ")":
            raise FrameError(f"show {m.group(1)} is cut or malformed after {end} characters")
        ball = [_f(m.group(i), 2) for i in range(8, 12)]
        return self._frame(int(m.group(1)), 0, ball, players)

    def _frame(self, t: int, st: int, ball: list[Any], players: list[list[Any]]) -> dict[str, Any]:
        return {"type": "frame", "t": t, "st": st, "pm": self.play_mode,
                "tm": [list(self.teams[0]), list(self.teams[1])], "b": ball, "p": players}

    # ------------------------------------------------------------------ JSON
    def _json_record(self, text: str) -> tuple[str, Any]:
        obj = _loads(text)
        if not isinstance(obj, dict) or len(obj) != 1:
            if isinstance(obj, dict) and ("version" in obj or "timestamp" in obj):
                return "other", None
            raise FrameError(f"unknown JSON record: {text[:60]!r}")
        (kind, body), = obj.items()
        if kind in ("version", "timestamp"):
            return "other", None
        if not isinstance(body, dict):
            raise FrameError(f"bad JSON {kind} record")
        try:
            if kind == "show":
                return "frame", self._json_show(body)
            if kind == "msg":
                return "msg", [int(body["time"]), int(body["board"]), str(body["message"])]
            if kind == "playmode":
                self.play_mode = str(body["mode"])
                return "playmode", self.play_mode
            if kind == "team":
                self._json_teams(body)
                return "team", self.teams
            if kind in ("server_param", "player_param"):
                setattr(self, kind, body)
                return "param", kind
            if kind == "player_type":
                self.player_types[int(body["id"])] = body
                return "player_type", int(body["id"])
            if kind == "team_graphic":
                return "other", None
        except (KeyError, TypeError, ValueError) as exc:
            raise FrameError(f"bad JSON {kind} record: {exc!r}") from None
        raise FrameError(f"unknown JSON record {kind!r}")

    def _json_teams(self, body: dict[str, Any]) -> None:
        for i, side in enumerate(("l", "r")):
            t = body.get(side)
            if isinstance(t, dict):
                self.teams[i] = [t.get("name"), int(t.get("score", 0)),
                                 int(t.get("pen_score", 0)), int(t.get("pen_miss", 0))]

    def _json_show(self, body: dict[str, Any]) -> dict[str, Any]:
        if "mode" in body:
            self.play_mode = str(body["mode"])
        if isinstance(body.get("team"), dict):
            self._json_teams(body["team"])
        b = body["ball"]
        ball = [_f(b["x"], 2), _f(b["y"], 2), _f(b["vx"], 2), _f(b["vy"], 2)]
        players = []
        for p in body["players"]:
            state = int(p["state"])
            if state == 0:
                continue
            fs = p.get("fside")
            players.append([
                _SIDES[p["side"]], int(p["unum"]), int(p["type"]), state, _f(p["x"], 2),
                _f(p["y"], 2), _f(p["vx"], 2), _f(p["vy"], 2), _f(p["body"], 1),
                _f(p["neck"], 1), 1 if p.get("vq") == "h" else 0, _f(p.get("vw"), 1),
                _f(p.get("stamina"), 0), _f(p.get("effort"), 3), _f(p.get("recovery"), 3),
                _f(p.get("capacity"), 0), _f(p.get("px"), 2), _f(p.get("py"), 2),
                _f(p.get("fdist"), 2), _f(p.get("fdir"), 1),
                _SIDES.get(fs) if fs else None, int(p["fnum"]) if "fnum" in p else None])
        return self._frame(int(body["time"]), int(body.get("stime", 0)), ball, players)

    # ------------------------------------------------------------------ page
    def hello(self) -> dict[str, Any]:
        """What the page needs once: the field's sizes, stamina_max, the player types' sizes."""
        sp = self.server_param

        def num(name: str, default: float) -> float:
            v = sp.get(name, default)
            return float(v) if isinstance(v, int | float) else default

        types = {str(i): [float(t.get("player_size", 0.3)), float(t.get("kickable_margin", 0.7))]
                 for i, t in self.player_types.items()
                 if isinstance(t.get("player_size", 0.3), int | float)
                 and isinstance(t.get("kickable_margin", 0.7), int | float)}
        return {"goal_width": num("goal_width", 14.02), "stamina_max": num("stamina_max", 8000),
                "player_size": num("player_size", 0.3), "ball_size": num("ball_size", 0.085),
                "kickable_margin": num("kickable_margin", 0.7),
                "visible_distance": num("visible_distance", 3.0),
                "catchable_area_l": num("catchable_area_l", 1.2), "types": types}
