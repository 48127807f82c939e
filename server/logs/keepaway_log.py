"""The keepaway episode log (``.kwy``) as rcssserver 19's Logger writes it.

Opened at start when ``server::keepaway`` and ``server::keepaway_logging`` are both on, in
``keepaway_log_dir`` (created if missing; a log that cannot be opened stops the server from
starting, as in rcssserver) as ``incomplete.kwy``, or ``<keepaway_log_fixed_name>.kwy`` with
``keepaway_log_fixed``.  When the keepaway referee first sees play_on it writes the header
(keepers, takers, the region, the description of the fields); every episode then adds one
tab-separated line, flushed at once so that a learner can follow the file live::

    episode  start  end  duration  o|t

On closing, a log without a fixed name is renamed as the game log is:
``[date]LEFT_SL-vs-RIGHT_SR.kwy`` (``log_date_format`` with ``keepaway_log_dated``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import IO, TYPE_CHECKING

from server.logs.gamelog import log_file_name

if TYPE_CHECKING:  # pragma: no cover
    from server.stadium import Stadium

__all__ = ["KeepawayLog"]

SUFFIX = ".kwy"


def _num(v: float) -> str:
    """A double through a default std::ostream (6 significant digits, like %g)."""
    return f"{float(v):g}"


class KeepawayLog:
    """One ``.kwy`` file; see the module docstring."""

    def __init__(self, stadium: Stadium, path: Path, f: IO[str]) -> None:
        self.st = stadium
        self.path = path
        self.f: IO[str] | None = f

    @classmethod
    def open(cls, stadium: Stadium) -> KeepawayLog | None:
        """Logger::openKawayLog, or None when keepaway logging is off."""
        sp = stadium.sp
        if not (sp.keepaway and sp.keepaway_logging):
            return None
        name = (str(sp.keepaway_log_fixed_name) if sp.keepaway_log_fixed
                else "incomplete") + SUFFIX
        path = Path(str(sp.keepaway_log_dir)) / name
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            f = open(path, "w", encoding="latin-1", newline="")  # noqa: SIM115
        except OSError as exc:
            raise ValueError(f"can't open keepaway_log_file {path}: {exc.strerror}") from exc
        return cls(stadium, path, f)

    def header(self, keepers: int, takers: int) -> None:
        """Logger::writeKeepawayHeader."""
        if self.f is None:
            return
        sp = self.st.sp
        self.f.write(
            f"# Keepers: {keepers}\n"
            f"# Takers:  {takers}\n"
            f"# Region:  {_num(sp.keepaway_length)} x {_num(sp.keepaway_width)}\n"
            "#\n"
            "# Description of Fields:\n"
            "# 1) Episode number\n"
            "# 2) Start time in simulator steps (100ms)\n"
            "# 3) End time in simulator steps (100ms)\n"
            "# 4) Duration in simulator steps (100ms)\n"
            "# 5) (o)ut of bounds / (t)aken away\n"
            "#\n")
        self.f.flush()

    def episode(self, number: int, start: int, end: int, cond: str) -> None:
        """Logger::writeKeepawayLog: one line per episode, flushed (std::endl)."""
        if self.f is None:
            return
        self.f.write(f"{number}\t{start}\t{end}\t{end - start}\t{cond}\n")
        self.f.flush()

    def close(self) -> None:
        """Logger::renameLogs and closeKawayLog."""
        if self.f is None:
            return
        self.f.close()
        self.f = None
        sp = self.st.sp
        if sp.keepaway_log_fixed:
            return
        new = self.path.parent / log_file_name(self.st, SUFFIX, bool(sp.keepaway_log_dated), 0,
                                               self.st.logger.start_time)
        try:
            os.replace(self.path, new)
        except OSError:
            return  # rcssserver prints "error renaming" and goes on
        self.path = new
