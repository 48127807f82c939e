"""Read a whole game log for ``rolesoccer replay``: RCG v4, v5, v6 (text) or rcssserver's JSON
log, gzip-compressed or not, written by rolesoccer-server or rcssserver.

A log that is cut short (a server killed mid-game, a partial copy) or has a damaged line is read
up to the damage: :class:`GameLog` keeps every frame before it and ``stopped`` says where and
why reading stopped, so the page can show what there is and say the rest is missing.

Frames are stored as their JSON text (about 2 KB each; a 6,000-cycle match is ~12 MB), so a
page's seek costs a list lookup and no encoding.
"""

from __future__ import annotations

import bisect
import json
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from coach.monitor.frames import FrameError, GameState

__all__ = ["GameLog", "LogError", "read_log", "decompress"]

MAX_MSGS = 12  # messages sent with a replayed frame: the latest up to its cycle


class LogError(ValueError):
    """Not a game log this reader knows (nothing could be shown)."""


@dataclass
class GameLog:
    path: str
    format: str  # "RCG v5", "JSON", ...
    state: GameState = field(default_factory=GameState)
    frames: list[str] = field(default_factory=list)  # JSON text of each frame
    times: list[int] = field(default_factory=list)  # cycle of each frame
    goals: list[int] = field(default_factory=list)  # frame indices where a score went up
    # (frame index, [t, board, text]): the referee's and coaches' board (1) and the others
    msgs: list[tuple[int, list[Any]]] = field(default_factory=list)
    log_msgs: list[tuple[int, list[Any]]] = field(default_factory=list)
    modes: list[tuple[int, str]] = field(default_factory=list)  # (frame index, new play mode)
    score: tuple[int, int] = (0, 0)  # goals (and penalty goals) at the last frame read
    stopped: str | None = None  # where and why reading stopped early; None: read to the end

    def frame(self, index: int) -> str:
        """Frame ``index`` (clamped) with its index and the latest messages up to it."""
        i = min(max(index, 0), len(self.frames) - 1)
        recent = []
        for msgs in (self.msgs, self.log_msgs):
            k = (len(msgs) if i == len(self.frames) - 1
                 else bisect.bisect_right(msgs, i, key=lambda m: m[0]))
            recent += msgs[max(0, k - MAX_MSGS):k]
        recent = [m[1] for m in sorted(recent, key=lambda m: m[0])]
        return (self.frames[i][:-1] + f',"i":{i},"m":'
                + json.dumps(recent, separators=(",", ":")) + "}")

    def summary(self) -> dict[str, Any]:
        """What the page gets once: frame count, cycles, goals, the stop reason, the score at
        the end."""
        return {"type": "log", "file": Path(self.path).name, "format": self.format,
                "n": len(self.frames),
                "first": self.times[0] if self.times else None,
                "last": self.times[-1] if self.times else None, "goals": self.goals,
                "stopped": self.stopped, "field": self.state.hello()}

    def index_of_time(self, cycle: int) -> int:
        """The first frame at or after ``cycle`` (the last frame if the log ends before)."""
        return min(bisect.bisect_left(self.times, cycle), max(0, len(self.frames) - 1))


def decompress(data: bytes) -> tuple[bytes, str | None]:
    """gunzip what can be read; the second value says where a damaged or cut stream ended."""
    out = []
    rest = data
    while rest[:2] == b"\x1f\x8b":
        d = zlib.decompressobj(wbits=31)
        try:
            out.append(d.decompress(rest))
        except zlib.error as exc:
            done = b"".join(out)
            return done, (f"the gzip stream is damaged after {len(done):,} bytes of text "
                          f"({exc})")
        if not d.eof:
            out.append(d.flush())
            done = b"".join(out)
            return done, f"the gzip stream ends early, after {len(done):,} bytes of text"
        rest = d.unused_data
    return b"".join(out), None


def read_log(path: str | Path) -> GameLog:
    """The game log at ``path``; raises LogError (one line) when no frame can be read at all."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise LogError(f"{path}: {exc.strerror or exc}") from None
    gz_note = None
    if raw[:2] == b"\x1f\x8b":
        raw, gz_note = decompress(raw)
        if not raw:
            raise LogError(f"{path}: nothing could be read: {gz_note}")
    text = raw.decode("latin-1")
    head = text[:8]
    if head.startswith("ULG") and head[3:4] in "456" and head[4:5] in ("\n", "\r"):
        log = GameLog(str(path), f"RCG v{head[3]}")
        _read_lines(log, text.split("\n")[1:], first_line=2)
    elif head.startswith("ULG"):
        raise LogError(f"{path}: RCG version {head[3:4]!r} is not supported (only v4, v5, v6; "
                       "v1-v3 are binary)")
    elif text.lstrip()[:1] == "[":
        log = GameLog(str(path), "JSON")
        _read_json(log, text)
    else:
        raise LogError(f"{path}: not a game log (no ULG4-6 header, no JSON array)")
    if gz_note and log.stopped is None:
        log.stopped = gz_note
    elif gz_note:
        log.stopped = f"{log.stopped}; {gz_note}"
    if not any(m[1][2].startswith("(referee ") for m in log.msgs):
        # no record_messages: the play mode changes stand in for the referee's messages
        times = log.times
        log.msgs = sorted(log.msgs + [
            (i, [times[min(i, len(times) - 1)] if times else 0, 0, f"play mode {mode}"])
            for i, mode in log.modes], key=lambda m: m[0])
    if not log.frames:
        raise LogError(f"{path}: no show could be read" + (f" ({log.stopped})" if log.stopped
                                                             else ""))
    return log


def _add(log: GameLog, kind: str, value: Any) -> None:
    if kind == "frame":
        prev = log.times[-1] if log.times else None
        if log.frames and prev is not None and value["t"] < prev:
            raise FrameError(f"time goes back from {prev} to {value['t']}")
        score = (value["tm"][0][1] + value["tm"][0][2], value["tm"][1][1] + value["tm"][1][2])
        if log.frames and (score[0] > log.score[0] or score[1] > log.score[1]):
            log.goals.append(len(log.frames))
        log.score = score
        log.frames.append(json.dumps(value, separators=(",", ":")))
        log.times.append(value["t"])
    elif kind == "playmode":
        log.modes.append((len(log.frames), log.state.play_mode))
    elif kind == "msg":
        # shown from the next show on (the one of its cycle); the last frame shows the rest
        (log.msgs if value[1] == 1 else log.log_msgs).append((len(log.frames), value))


def _read_lines(log: GameLog, lines: list[str], first_line: int) -> None:
    last = len(lines) - 1
    while last >= 0 and lines[last].strip() == "":
        last -= 1
    for n, line in enumerate(lines[:last + 1]):
        if not line.strip():
            continue
        try:
            kind, value = log.state.feed(line)
            _add(log, kind, value)
        except FrameError as exc:
            where = "the last line" if n == last else f"line {n + first_line:,}"
            cut = " (the file ends inside it)" if n == last else ""
            log.stopped = f"stopped at {where}{cut}: {exc}"
            return


def _read_json(log: GameLog, text: str) -> None:
    """rcssserver's JSON log: ``[`` then one record per line, ``,`` between them, ``]``.  Read
    line by line (a message holding a raw newline spans lines), so a log cut anywhere keeps
    every whole record before the cut; a compact one-line array is read whole."""
    try:
        whole = json.loads(text, strict=False)
    except ValueError:
        whole = None
    if isinstance(whole, list):
        for n, obj in enumerate(whole):
            try:
                kind, value = log.state.feed(json.dumps(obj))
                _add(log, kind, value)
            except FrameError as exc:
                log.stopped = f"stopped at record {n + 1:,}: {exc}"
                return
        return
    lines = text.split("\n")
    last = len(lines) - 1
    while last > 0 and lines[last].strip() in ("", "]"):
        last -= 1
    pending = ""
    start = 0
    for n, line in enumerate(lines):
        s = line.strip()
        if not pending:
            start = n
            if s in ("[", "]", ""):
                continue
        pending = f"{pending}\n{s}" if pending else s
        try:
            kind, value = log.state.feed(pending.rstrip(","))
        except FrameError as exc:
            if n - start < 20 and n < last:
                continue  # maybe a record spanning lines: read on
            end = " the file ends inside a record;" if n >= last else ""
            log.stopped = f"stopped at line {start + 1:,}:{end} {exc}"
            return
        pending = ""
        try:
            _add(log, kind, value)
        except FrameError as exc:
            log.stopped = f"stopped at line {start + 1:,}: {exc}"
            return
    if pending:
        log.stopped = f"stopped at line {start + 1:,}: the file ends inside a record"
