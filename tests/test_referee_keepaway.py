"""rcssserver 19's KeepawayRef in process (server/referee/keepaway_ref.py) and its .kwy log.

The differential scenarios ``keepaway_*`` compare the same behaviour with captures of
rcssserver; these tests pin the rules read from its referee.cpp and logger.cpp, and what a
capture cannot show: the wall-clock ``keepaway_start`` and bad parameters.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from server.physics.world import slot_of
from server.referee import keepaway_ref
from tests.refharness import Match

KEEP = {"keepaway": True, "keepaway_logging": False}


def _keepaway(m: Match) -> keepaway_ref.KeepawayRef:
    return next(r for r in m.st.referee.rules if isinstance(r, keepaway_ref.KeepawayRef))


def test_start_resets_the_field_as_rcssserver_places_it(match) -> None:
    m = match(3, 2, goalies=False, **KEEP)
    m.trainer("(start)")  # no kick-off in keepaway mode: straight to play_on
    assert m.w.play_mode == "play_on"
    ref = _keepaway(m)
    assert (ref.keepers, ref.takers, ref.episode) == (3, 2, 1)
    assert tuple(m.w.ball_pos) == (-6.0, -6.0)
    corners = set()
    for u in (1, 2, 3):
        x, y = m.w.pos[slot_of(0, u)]
        assert 7.0 <= abs(x) <= 10.0 and 7.0 <= abs(y) <= 10.0
        corners.add((x > 0, y > 0))
        assert tuple(m.w.vel[slot_of(0, u)]) == (0.0, 0.0)
    assert (False, True) not in corners and len(corners) == 3  # the takers' corner is free
    for u in (1, 2):
        x, y = m.w.pos[slot_of(1, u)]
        assert -10.0 <= x <= -7.0 and 7.0 <= y <= 10.0


def test_taken_after_four_cycles_unless_a_keeper_touches_it(match) -> None:
    m = match(2, 1, goalies=False, **KEEP)
    m.mode("play_on")
    for _ in range(3):
        m.move("r", 1, -6.5, -6)
        m.step()
    m.move("r", 1, -22, 0)
    m.move("l", 1, -6, -5.5)  # a keeper's possession: the count starts again
    m.step()
    assert _keepaway(m).take_time == 0
    m.move("l", 1, 22, 0)
    for _ in range(4):
        m.move("r", 1, -6.5, -6)
        m.step()
    assert _keepaway(m).take_time == 4 and _keepaway(m).episode == 1
    m.step()
    assert _keepaway(m).episode == 2
    assert "training Keepaway 1" in m.messages()


def test_a_taker_beside_a_keeper_counts_for_the_takers(match) -> None:
    m = match(1, 1, goalies=False, **KEEP)
    m.mode("play_on")
    m.move("l", 1, -6, -5.4)
    m.move("r", 1, -6, -6.6)
    m.step()
    assert _keepaway(m).take_time == 1


def test_out_of_the_region_and_the_log(match, tmp_path) -> None:
    m = match(2, 1, goalies=False, keepaway=True, keepaway_logging=True,
              keepaway_log_dir=str(tmp_path / "kwy"), keepaway_log_dated=False,
              keepaway_length=16.0, keepaway_width=12.5)
    m.mode("play_on")
    m.step(3)
    m.ball(8.0, 0.0)  # |x| < length/2 is inside; on the line is out
    m.step()
    assert _keepaway(m).episode == 2
    m.st.finalize("done")  # closes and renames the logs
    text = (tmp_path / "kwy" / "A_0-vs-B_0.kwy").read_text()
    assert text.startswith("# Keepers: 2\n# Takers:  1\n# Region:  16 x 12.5\n#\n")
    assert text.endswith("#\n1\t0\t4\t4\to\n")


def test_missing_takers_and_keepers_go_on(match) -> None:
    m = match(3, 0, goalies=False, **KEEP)
    m.mode("play_on")
    m.step(5)
    assert m.w.play_mode == "play_on" and _keepaway(m).takers == 0
    m2 = match(0, 0, **KEEP)
    m2.mode("play_on")
    m2.ball(30, 0)
    m2.step(3)
    assert _keepaway(m2).episode == 2 and m2.w.play_mode == "play_on"  # out once, then reset


def test_keepaway_start_counts_whole_seconds_of_wall_clock(match, monkeypatch) -> None:
    now = [1000.9]
    monkeypatch.setattr(keepaway_ref.time, "time", lambda: now[0])
    m = match(1, 1, goalies=False, keepaway_start=2, **KEEP)
    m.step()  # the first analyse starts the clock (a static in rcssserver)
    now[0] = 1003.0  # difftime 3 > 2 (whole seconds)
    assert m.w.play_mode == "before_kick_off"
    now[0] = 1002.95
    m.step()
    assert m.w.play_mode == "before_kick_off"
    now[0] = 1003.0
    m.step()
    assert m.w.play_mode == "play_on" and _keepaway(m).episode == 1


def test_off_by_default(match) -> None:
    m = match(1, 1, goalies=False)
    m.mode("play_on")
    m.ball(40, 0)
    m.step(3)
    assert _keepaway(m).episode == 0 and "training Keepaway 1" not in m.messages()


def test_log_dir_that_cannot_be_made_stops_the_start(tmp_path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ValueError, match="keepaway_log_file"):
        Match(1, 1, keepaway=True, keepaway_logging=True, keepaway_log_dir=str(blocker / "x"))


@settings(max_examples=25, deadline=None)
@given(length=st.floats(0.0, 200.0), width=st.floats(0.0, 200.0),
       keepers=st.integers(0, 6), takers=st.integers(0, 4))
def test_any_region_and_teams_keep_the_game_going(length: float, width: float, keepers: int,
                                                  takers: int) -> None:
    m = Match(keepers, takers, goalies=False, keepaway_length=length, keepaway_width=width,
              **KEEP)
    try:
        m.mode("play_on")
        m.step(6)
        # a region wider than the pitch puts the ball outside it: the other referees then
        # call what they call (rcssserver's too); nothing breaks and the clock goes on
        assert m.w.time >= 1
        for s in range(22):
            if m.w.active[s]:
                assert all(math.isfinite(v) for v in m.w.pos[s])
    finally:
        m.close()
