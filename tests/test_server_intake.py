"""A player's plain datagrams read in one compiled call (server.intake) do exactly what the
player grammar and the command handlers do.

Why: the compiled reader exists only for speed; every datagram it takes must leave the
cycle's commands and the client's ``done`` as the Python path leaves them, and every one it
declines must be left untouched for that path. Checked on generated sequences of datagrams
(the fast parser test's commands, plain and near-miss), for an enabled and a disabled player,
byte for byte (so -0.0 against 0.0 and NaN count).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import server.stadium as stadium_module
from server import intake
from tests.refharness import Match
from tests.test_server_player_parser_fast import _command, _plain

_FIELDS = ("kind", "arg1", "arg2", "foul", "leg_kind", "leg_power", "leg_dir",
           "turn_neck_moment")


@pytest.fixture(scope="module")
def match():
    m = Match(1, 1, version=19)
    m.mode("play_on")
    yield m
    m.close()


def _run(m: Match, texts: list[str], active: bool, compiled: bool) -> tuple:
    st = m.st
    c = m.clients[0]
    st.commands = st.commands.reset()
    st.world.active[0] = active
    c.done = False
    saved = stadium_module.intake.take
    if not compiled:
        stadium_module.intake.take = lambda *args: -1
    try:
        for text in texts:
            st._client_message(c, (text + "\0").encode("latin-1"))
    finally:
        stadium_module.intake.take = saved
        st.world.active[0] = True
    cmds = st.commands
    return (c.done, *(np.ascontiguousarray(getattr(cmds, f)[..., 0]).tobytes() for f in _FIELDS))


_NUM = st.one_of(
    st.integers(-10**9 + 1, 10**9 - 1).map(str),
    st.floats(-1e6, 1e6, allow_nan=False).map(lambda v: f"{v:.{abs(int(v * 7)) % 17}f}"),
    st.sampled_from(["-0", "+0", "+5", "007", "-007", ".5", "-.0", "+.25", "0.1", "-0.0",
                     "999999999", "1000000000", "123456789012345.6", "0.123456789012345",
                     "1.0000000000000002", "5.", "1e3", ""]))


@st.composite
def _taken(draw) -> str:
    """Mostly what the compiled reader takes: its commands with plain numbers."""
    name, arity = draw(st.sampled_from([("dash", 1), ("dash", 2), ("turn", 1), ("turn_neck", 1),
                                        ("kick", 2), ("catch", 1), ("done", 0), ("kick", 1)]))
    return "(" + " ".join([name, *(draw(_NUM) for _ in range(arity))]) + ")"


_DATAGRAM = st.lists(st.one_of(_command(), _plain(), _taken(), _taken(), _taken()),
                     min_size=0, max_size=4).map("".join)


@settings(max_examples=1500, deadline=None)
@given(st.lists(_DATAGRAM, min_size=1, max_size=3), st.booleans())
def test_compiled_intake_equals_the_python_path(match: Match, texts: list[str],
                                                active: bool) -> None:
    assume("bye" not in "".join(texts))  # a (bye) ends the client for the examples after it
    assert match.clients[0].connected
    assert _run(match, texts, active, True) == _run(match, texts, active, False), texts


def test_what_clients_send_is_taken_and_the_rest_declined() -> None:
    from server.physics.commands import Commands

    def take(text: str) -> int:
        c = Commands.blank()
        data = text.encode()
        return intake.take(np.frombuffer(data, dtype=np.uint8), len(data),
                           np.ones(22, dtype=np.bool_), 3, c.kind, c.arg1, c.arg2, c.foul,
                           c.leg_kind, c.leg_power, c.leg_dir, c.turn_neck_moment)

    for text in ["(dash 100)(done)", "(turn -90.87)(turn_neck 29.00)(done)", "(kick 50 -30)",
                 "(dash 80 -45)(turn_neck -12.5)(done)", "(catch 45)", "(done)"]:
        assert take(text) == (1 if "(done)" in text else 0), text
    for text in ["(dash 5.)", "(dash 1e3)", "(turn 5abc)", "(say hi)", "( dash 100)",
                 "(dash 1234567890)", "", "(done)(bye)", "(change_view narrow)(done)",
                 "(turn 0.1234567890123456)", "(kick 50)", "(done)x", "(move 1 2)"]:
        assert take(text) == -1, text
