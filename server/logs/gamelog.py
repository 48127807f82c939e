"""The game log (RCG) and text log (RCL) as rcssserver 19's Logger writes them.

RCG versions 4, 5 and 6 are text (``ULG4``/``ULG5``/``ULG6``): the header line, then
``server_param``, ``player_param`` and every ``player_type`` on a line each; then for every cycle
that is neither before_kick_off nor (after its first cycle) time_over: ``(playmode T mode)`` when
the mode changed, ``(team T L R SL SR)`` when names or score changed, and
``(show T ((b) ...) ((l 1) ...) ...)`` (the monitor serializer of version RCG-1).  Referee and
player messages become ``(msg T 1 "...")`` lines only with ``record_messages``.  On closing it
writes ``(msg T 1 "(result YYYYMMDDhhmm L_SL-vs-R_SR)")`` and a last team line.

The RCL has one line per received client datagram (``T,S\\tRecv TEAM_UNUM: text``,
``Recv Coach:``, ``Recv TEAM_Coach:``) and per referee message (``T,S\\t(referee msg)``).

``game_log_version=-1`` writes the JSON game log instead: one JSON array per file, ``[`` then
``{"version":"19.0.0"}``, ``{"timestamp":"<start, %FT%T%z>"}``, the parameter documents and then
the playmode, team, show and msg documents of :mod:`server.logs.monitor_json` (shows without
mode and team, with the command counts), each after ``,\n``; closing adds the last team
document and ``\n]``.

Both files are written as ``incomplete.rcg`` / ``incomplete.rcl`` (or the fixed names with
``*_log_fixed``) in ``game_log_dir`` / ``text_log_dir`` and renamed at the end to
``[date]LEFT_SL-vs-RIGHT_SR.rcg`` (``log_date_format`` of the stadium's start time when
``*_log_dated``; ``null`` for a missing team; the online coach's name after the team's when it
has one).  ``*_log_compression`` 1-9 writes gzip with that level and adds ``.gz``.  Files are
flushed every cycle and closed by :meth:`GameLogger.close` (game over, SIGINT, SIGTERM).
"""

from __future__ import annotations

import gzip
import os
import time as _time
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from protocol.param_table import RCSS_VERSION
from server.coaches.team_graphic import tile_text
from server.logs.monitor import MSG_BOARD, coach_board_text, param_messages, show_body, team_text
from server.logs.monitor_json import (
    msg_document,
    param_documents,
    play_mode_document,
    show_document,
    team_document,
    team_graphic_document,
)

if TYPE_CHECKING:  # pragma: no cover
    from server.stadium import Stadium

__all__ = ["GameLogger", "log_file_name"]

MAX_DISPLAY = 2048  # max_message_length_for_display


def _open(path: Path, level: int) -> IO[str]:
    """Create the directory and open the file; like rcssserver, a log that cannot be opened
    stops the server from starting (ValueError with the reason)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if level > 0:
            return gzip.open(path, "wt", compresslevel=min(level, 9), encoding="latin-1",
                             newline="")  # type: ignore[return-value]
        return open(path, "w", encoding="latin-1", newline="")
    except OSError as exc:
        raise ValueError(f"can't open the log file {path}: {exc.strerror}") from exc


def log_file_name(st: Stadium, suffix: str, dated: bool, compression: int,
                  start_time: float) -> str:
    """Logger::renameLogs: ``[date]LEFT_SL-vs-RIGHT_SR`` + suffix (+ ``.gz``)."""
    sp = st.sp
    pen = st.referee.penalty
    with_pen = st.world.score[0] == st.world.score[1] and pen[0][1] > 0 and pen[1][1] > 0
    parts = []
    for side in (0, 1):
        name = st.world.team_names[side]
        if name is None:
            parts.append("null")
            continue
        coach = st.olcoaches[side]
        coach_name = getattr(coach, "name", "") if coach is not None else ""
        part = f"{name}_{coach_name + '_' if coach_name else ''}{int(st.world.score[side])}"
        if with_pen:
            part += f"_{pen[side][0]}{'w' if pen[side][2] else ''}"
        parts.append(part)
    prefix = _time.strftime(str(sp.log_date_format), _time.localtime(start_time)) if dated else ""
    return prefix + "-vs-".join(parts) + suffix + (".gz" if compression > 0 else "")


class GameLogger:
    """Opens the logs the parameters ask for at construction; see the module docstring."""

    def __init__(self, stadium: Stadium, start_time: float | None = None) -> None:
        self.st = stadium
        sp = stadium.sp
        self.json = int(sp.game_log_version) == -1
        self.start_time = _time.time() if start_time is None else start_time
        self.game: IO[str] | None = None
        self.text: IO[str] | None = None
        self.game_path: Path | None = None
        self.text_path: Path | None = None
        self.version = int(sp.game_log_version)
        self._pm: str | None = None
        self._teams: tuple[Any, ...] = ((None, None), (0, 0))
        self._wrote_final = False
        if sp.game_logging:
            if self.version not in (4, 5, 6, -1):
                raise ValueError(f"game_log_version {self.version} is not supported "
                                 "(4, 5, 6, -1)")
            name = (str(sp.game_log_fixed_name) if sp.game_log_fixed else "incomplete") + ".rcg"
            level = int(sp.game_log_compression)
            self.game_path = Path(str(sp.game_log_dir)) / (name + (".gz" if level > 0 else ""))
            self.game = _open(self.game_path, level)
            if self.json:
                stamp = _time.strftime("%Y-%m-%dT%H:%M:%S%z", _time.localtime(self.start_time))
                self.game.write(f'[\n{{"version":"{RCSS_VERSION}"}},\n{{"timestamp":"{stamp}"}}')
                for text in param_documents(sp, stadium.pp, stadium.player_types):
                    self.game.write(",\n" + text)
            else:
                self.game.write(f"ULG{self.version}\n")
                for text in param_messages(sp, stadium.pp, stadium.player_types):
                    self.game.write(text + "\n")
            self.game.flush()
        if sp.text_logging:
            name = (str(sp.text_log_fixed_name) if sp.text_log_fixed else "incomplete") + ".rcl"
            level = int(sp.text_log_compression)
            self.text_path = Path(str(sp.text_log_dir)) / (name + (".gz" if level > 0 else ""))
            self.text = _open(self.text_path, level)

    # -------------------------------------------------------------- text log
    def _stamp(self) -> str:
        w = self.st.world
        return f"{w.time},{w.stoppage_time}\t"

    @property
    def logging(self) -> bool:
        """Whether a text or game log is open (a learning run has neither)."""
        return self.text is not None or self.game is not None

    def recv_player(self, team: str, unum: int, text: str) -> None:
        if self.text is not None or self.game is not None:  # a learning run logs nothing
            self._recv(f"Recv {team}_{unum}: {text}")

    def recv_trainer(self, text: str) -> None:
        if self.text is not None or self.game is not None:
            self._recv(f"Recv Coach: {text}")

    def recv_olcoach(self, team: str, text: str) -> None:
        if self.text is not None or self.game is not None:
            self._recv(f"Recv {team}_Coach: {text}")

    def _recv(self, line: str) -> None:
        if self.text is not None:
            self.text.write(f"{self._stamp()}{line}\n")
        self._record_recv(line)

    def _record_recv(self, line: str) -> None:
        """writeTextLog(RECV): with record_messages also a log-board msg in the game log."""
        if (self.game is not None and self.st.sp.record_messages
                and self.st.world.play_mode != "time_over"):
            self.msg(2, line[:MAX_DISPLAY])

    def substitution(self, line: str) -> None:
        """writeTextLog(SUBS): only the game log, only with record_messages."""
        if (self.game is not None and self.st.sp.record_messages
                and self.st.world.play_mode != "time_over"):
            self.msg(2, line[:MAX_DISPLAY])

    def referee(self, msg: str) -> None:
        """Logger::writeRefereeAudio."""
        text = f"(referee {msg})"
        if self.text is not None:
            self.text.write(f"{self._stamp()}{text}\n")
        if self.game is not None and self.st.world.play_mode not in ("before_kick_off",
                                                                     "time_over"):
            self.msg(MSG_BOARD, text)

    def player_say(self, name: str, msg: str) -> None:
        """Logger::writePlayerAudio: ``(TEAM_UNUM msg)`` with record_messages."""
        if (self.game is not None and self.st.sp.record_messages
                and self.st.world.play_mode not in ("before_kick_off", "time_over")):
            self.msg(MSG_BOARD, f"({name} {msg})")

    def coach_say(self, who: str, msg: str) -> None:
        if (self.game is not None and self.st.sp.record_messages
                and self.st.world.play_mode not in ("before_kick_off", "time_over")):
            self.msg(MSG_BOARD, coach_board_text(who, msg))

    # -------------------------------------------------------------- game log
    def msg(self, board: int, text: str, force: bool = False) -> None:
        """Logger::writeMsgToGameLog: ``(msg T board "text")`` (forced, or record_messages)."""
        if self.game is None or not (force or self.st.sp.record_messages):
            return
        w = self.st.world
        if self.json:
            self.game.write(",\n" + msg_document(w.time, w.stoppage_time, board, text))
            return
        self.game.write(f'(msg {w.time} {board} "{text.replace(chr(10), " ")}")\n')

    def team_graphic(self, side: int, x: int, y: int, xpm: list[str]) -> None:
        """Logger::writeTeamGraphic: one tile of a team's graphic, as SerializerMonitorStdv1
        writes it (its outer parenthesis is never closed)."""
        if self.game is None:
            return
        if self.json:
            self.game.write(",\n" + team_graphic_document(side, x, y, xpm))
            return
        self.msg(MSG_BOARD, tile_text(side, x, y, xpm), force=True)

    def write_cycle(self) -> None:
        """Logger::writeGameLog then flush (Stadium::sendDisp)."""
        w = self.st.world
        if self.game is not None:
            if w.play_mode not in ("before_kick_off", "time_over"):
                self._write_show()
            elif w.play_mode == "time_over" and not self._wrote_final:
                self._write_show()
                self._wrote_final = True
        self.flush()

    def _write_show(self) -> None:
        st = self.st
        w = st.world
        assert self.game is not None
        if self._pm != w.play_mode:
            self._pm = w.play_mode
            self.game.write(",\n" + play_mode_document(st) if self.json
                            else f"(playmode {w.time} {w.play_mode})\n")
        pen = st.referee.penalty
        teams = (tuple(w.team_names), (int(w.score[0]), int(w.score[1])),
                 (pen[0][0], pen[0][1], pen[1][0], pen[1][1]))
        if teams != self._teams:
            self._teams = teams
            self.game.write(",\n" + team_document(st) if self.json
                            else f"(team {w.time} {team_text(st)})\n")
        if self.json:
            self.game.write(",\n" + show_document(st, monitor=False))
            return
        self.game.write(f"(show {w.time}{show_body(st, self.version - 1)})\n")

    def flush(self) -> None:
        for f in (self.game, self.text):
            if f is not None:
                f.flush()

    # -------------------------------------------------------------- closing
    def close(self) -> None:
        """Logger::close: the result line and last team line, then the dated names."""
        st = self.st
        sp = st.sp
        if self.game is None and self.text is None:
            return
        if self.game is not None:
            stamp = _time.strftime("%Y%m%d%H%M", _time.localtime(self.start_time))
            result = log_file_name(st, "", False, 0, self.start_time)
            self.msg(MSG_BOARD, f"(result {stamp} {result})", force=True)
        if self.text is not None:
            self.text.close()
            self.text = None
            if not sp.text_log_fixed and self.text_path is not None:
                new = self.text_path.parent / log_file_name(
                    st, ".rcl", bool(sp.text_log_dated), int(sp.text_log_compression),
                    self.start_time)
                os.replace(self.text_path, new)
                self.text_path = new
        if self.game is not None:
            self.game.write(",\n" + team_document(st) + "\n]\n" if self.json
                            else f"(team {st.world.time} {team_text(st)})\n")
            self.game.close()
            self.game = None
            if not sp.game_log_fixed and self.game_path is not None:
                new = self.game_path.parent / log_file_name(
                    st, ".rcg", bool(sp.game_log_dated), int(sp.game_log_compression),
                    self.start_time)
                os.replace(self.game_path, new)
                self.game_path = new
