"""The player parser's fast path gives exactly what the full lexer and grammar give.

The fast path (``server.net.player_parser._fast``) reads the common commands in their plain
spelling with one regular expression; everything else must fall back to the full parser. Here
generated datagrams, mostly plain but with near-misses mixed in (other spacing, exponents,
``5.``, letters glued to numbers, huge integers, unknown words), are parsed both ways and
compared by ``repr``, so ``-0.0`` against ``0.0`` and ``100`` against ``100.0`` count.
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from server.net import player_parser as P

_INT = st.integers(-10**12, 10**12).map(str) | st.sampled_from(["-0", "+0", "+5", "007", "-007"])
_REAL = st.builds(lambda a, b, sign: f"{sign}{a}.{b}", st.sampled_from(["", "0", "5", "123"]),
                  st.sampled_from(["0", "5", "25", "000", "999999"]),
                  st.sampled_from(["", "-", "+"]))
_ODD = st.sampled_from(["5.", "1e3", "1.5e-2", "nan", "inf", "5abc", "1.5.3", "-", ".", "--5",
                        "1,5", "0x10", ""])
_NUMBER = st.one_of(_INT, _REAL, _REAL, _ODD)
_SPACE = st.sampled_from([" ", " ", " ", "  ", "\t", "\n"])


@st.composite
def _command(draw) -> str:
    name = draw(st.sampled_from(["dash", "dash", "turn", "turn_neck", "kick", "catch", "move",
                                 "change_focus", "long_kick", "done", "sense_body", "score",
                                 "bye", "synch_see", "gaussian_see", "change_view", "say",
                                 "tackle", "pointto", "unknown", "Dash"]))
    if name == "change_view":
        words = [draw(st.sampled_from(["narrow", "normal", "wide", "medium"]))]
        if draw(st.booleans()):
            words.append(draw(st.sampled_from(["low", "high", "best"])))
    elif name in ("done", "sense_body", "score", "bye", "synch_see", "gaussian_see"):
        words = []
    elif name == "say":
        words = [draw(st.sampled_from(['"hi"', "hi", '"a b"']))]
    else:
        words = [draw(_NUMBER) for _ in range(draw(st.integers(0, 3)))]
    sep = draw(_SPACE)
    body = sep.join([name, *words])
    if draw(st.integers(0, 9)) == 0:
        body = draw(_SPACE) + body + draw(_SPACE)
    close = draw(st.sampled_from([")", ")", ")", ")", "", "))"]))
    return "(" + body + close


@settings(max_examples=3000, deadline=None)
@given(st.lists(_command(), min_size=0, max_size=5), st.sampled_from(["", "", " ", "\n"]))
def test_fast_path_equals_the_full_parser(cmds: list[str], tail: str) -> None:
    text = "".join(cmds) + tail
    slow = P._parse(text)
    fast = P._fast(text)
    if fast is not None:
        assert repr(fast) == repr(slow), text
    assert repr(P.parse_player_commands(text)) == repr(slow), text


def test_the_fast_path_takes_what_clients_send() -> None:
    for text in ["(dash 100)(done)", "(turn -90.87)(turn_neck 29.00)(done)", "(kick 50 -30)",
                 "(change_view narrow)(done)", "(turn_neck 1.07)(change_view normal)(done)",
                 "(dash 80 -45)(turn_neck -12.5)(done)", "(done)"]:
        assert P._fast(text) is not None, text
        assert repr(P._fast(text)) == repr(P._parse(text)), text
    for text in ["(dash 5.)", "(dash 1e3)", "(turn 5abc)", "(say hi)", "( dash 100)",
                 "(dash 1234567890)", "", "(done)(bye"]:
        assert P._fast(text) is None, text


_PLAIN_NUMBER = st.one_of(st.integers(-10**9 + 1, 10**9 - 1).map(str), _REAL,
                          st.sampled_from(["-0", "+0", "+5", "007", "-007", "999999999",
                                           "-999999999", "1000000000", ".0", "-.0"]))


@st.composite
def _plain(draw) -> str:
    name = draw(st.sampled_from(["dash1", "dash2", "turn", "turn_neck", "kick", "catch", "move",
                                 "change_focus", "long_kick", "done", "bye", "change_view"]))
    if name == "change_view":
        q = draw(st.sampled_from(["", " low", " high"]))
        return f"(change_view {draw(st.sampled_from(['narrow', 'normal', 'wide']))}{q})"
    if name in ("done", "bye"):
        return f"({name})"
    k = 1 if name in ("dash1", "turn", "turn_neck", "catch") else 2
    nums = " ".join(draw(_PLAIN_NUMBER) for _ in range(k))
    return f"({name.rstrip('12')} {nums})"


@settings(max_examples=2000, deadline=None)
@given(st.lists(_plain(), min_size=1, max_size=4))
def test_fast_path_on_plain_datagrams(cmds: list[str]) -> None:
    text = "".join(cmds)
    assert repr(P.parse_player_commands(text)) == repr(P._parse(text)), text
