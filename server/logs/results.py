"""The closing block rcssserver prints on stdout (Stadium::saveResults with its STDOutSaver).

Tournament scripts read the score from it, so it is copied character for character, including
the space that starts the line after ``Score:``. rcssserver also lists its CSVSaver; ours writes
no CSV, which is what rcssserver says of a CSVSaver whose ``save`` is off.
"""

from __future__ import annotations

import time as _time
from typing import Any

__all__ = ["results_text"]


def results_text(st: Any, start_time: float) -> str:
    """``Saving Results:`` ... ``Saving Results Complete`` for stadium ``st``."""
    w = st.world
    pen = st.referee.penalty
    names = [w.team_names[s] for s in (0, 1)]
    out = ["", "Saving Results:", "\tCSVSaver: saving...", "\tCSVSaver: ...disabled",
           "\tSTDOutSaver: saving...", "", "Game Results:",
           "\t" + _time.strftime("%Y-%m-%d %H:%M:%S", _time.localtime(start_time))]
    left = f"'{names[0]}'" if names[0] else "null"
    right = f"'{names[1]}'" if names[1] else "null"
    out.append(f"\t{left} vs {right}")
    for side, label in ((0, "Left"), (1, "Right")):
        coach = st.olcoaches[side]
        if names[side] and coach is not None and coach.name:
            out.append(f"\t{label} Coach: '{coach.name}'")
    score = f"\tScore: {int(w.score[0])} - {int(w.score[1])}\n "
    taken = (pen[0][1] if names[0] else 0, pen[1][1] if names[1] else 0)
    if taken[0] or taken[1]:
        score += f"\tPenalties: {pen[0][0]} ({taken[0]}) - {pen[1][0]} ({taken[1]})\n"
    if names[0] and pen[0][2]:
        score += "\tCoin Toss Winner: Left Team\n"
    elif names[1] and pen[1][2]:
        score += "\tCoin Toss Winner: Right Team\n"
    out.append(score)
    out += ["\tSTDOutSaver: ...saved", "", "Saving Results Complete"]
    return "\n".join(out)
