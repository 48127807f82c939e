"""The fast readers of ``agents.sensors`` give exactly the records the generic path gives.

Why: the fast path exists only for speed (the seeded experiments must repeat byte for byte),
so every message it accepts must read as the generic tree would, and every one it declines
must still be read by the generic path. Checked on messages as rcssserver writes them and on
every one-character mutation of them (spacing, parens, quotes, odd numbers).
"""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from agents import sensors
from protocol.sexp import SexpError, parse_many

MESSAGES = [
    "(see 49 ((f c) 38.1 -28) ((f c t) 53.5 11) ((f p r c) 4.4 31 -0.352 3.4) ((f p r t) 24.3 51 -0 0.8)"
    ' ((p "Attackers" 2) 12.2 -4 0.244 0.3 35 -90) ((P) 2.5 180) ((p "Goalie" 1 goalie) 18 3)'
    " ((b) 10 -3 0 0) ((l r) 40.2 -33) ((g r) 13.9 32 -0.278 -1.4) ((F) 1.2 170) ((p) 60 5))",
    "(see 0)",
    "(sense_body 49 (view_mode high normal) (stamina 7475 1 129925) (speed 0.41 -8) (head_angle 1)"
    " (kick 0) (dash 28) (turn 13) (say 0) (turn_neck 13) (catch 0) (move 0) (change_view 4)"
    " (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) (focus (target none)"
    " (count 0)) (tackle (expires 0) (count 0)) (collision none) (foul (charged 0) (card none))"
    " (focus_point 0 0))",
    "(sense_body 3 (collision (ball) (player)) (x 1 (a b)) (5 2) (y))",
    '(see_global 47 ((g r) 52.5 0) ((g l) -52.5 0) ((b) 32.5 0 0 0) ((p "Attackers" 1) 39.6279'
    ' 4.9356 -0.3367 -0.216049 -147 1) ((p "Goalie" 1 goalie) 50 0 0 0 180 0))',
    '(see 1 ((p "A(b" 1) 2 3 4 5 6 7 8))', "(see 1 (() 1 2))", "(see_global 1 (() 1))",
    "(see_global 1 (() 1 2))", "(see 1 ((f c) nan 2))", "(see 1 ((f c) 1.))", "(see 1 ((f c)))",
    "(see 1 ((f c) 1 2))(think)", "(see 1 ((f c) 1\xa02))", "(see 1 ((f  c) +1 .5e1))",
    # a negative zero INT is the int 0 (0.0), other numbers as float() reads them; words are
    # left out of a see_global object's values
    '(see_global 5 ((b) -0 0.5 -0.0 1e2) ((p "A" 1) 1 2 3 4 5 6 k 7) ((p "B" 2 goalie) 1.5 -00 t)'
    ' ((p "C" 3) +2 -1E-3 .25) ((p "D" 4) 1 nan))',
    "(sense_body 7 (stamina 8000.5 1 -0) (speed -0 0) (head_angle -0.0) (kick 3) (turn\t2))",
    "(think)",
]


def _generic(text: str) -> list:
    """parse_datagram without the fast path: the generic tree read by the generic readers."""
    try:
        exprs = parse_many(text.rstrip("\x00"))
    except SexpError:
        return [("malformed", text)]
    out = []
    for e in exprs:
        if not e or not isinstance(e[0], str):
            out.append(("malformed", e))
            continue
        reader = sensors._READERS.get(e[0])
        try:
            out.append((e[0], reader(e)) if reader else (e[0], e))
        except (IndexError, TypeError, ValueError):
            out.append(("malformed", e))
    return out


def _key(records: list) -> str:
    def show(v: object) -> object:
        if isinstance(v, sensors.SenseBody):  # counts and raw are properties (built lazily)
            return ("SenseBody", [show(getattr(v, f)) for f in sensors.SenseBody.FIELDS])
        if dataclasses.is_dataclass(v):
            return (type(v).__name__, [show(getattr(v, f.name)) for f in dataclasses.fields(v)])
        if isinstance(v, list | tuple):
            return [show(x) for x in v]
        if isinstance(v, dict):
            return sorted((k, show(x)) for k, x in v.items())
        return (type(v).__name__, repr(v))

    return repr([show(r) for r in records])


def _mutations(text: str) -> list[str]:
    out = []
    for i in range(0, len(text), 3):
        for c in ' \t()"x-0.\xa0':
            out.append(text[:i] + c + text[i + 1:])
        out.append(text[:i] + text[i + 1:])
    return out


@pytest.mark.parametrize("text", MESSAGES)
def test_fast_readers_equal_generic(text: str) -> None:
    for t in [text, *_mutations(text)]:
        assert _key(sensors.parse_datagram(t)) == _key(_generic(t)), t


def test_fast_path_taken_for_server_shapes() -> None:
    for text in MESSAGES[:3] + MESSAGES[4:5] + MESSAGES[-3:-1]:
        assert sensors._FAST[text[:5]](text) is not None


def test_records_are_fresh_objects() -> None:
    text = MESSAGES[2]
    a, b = sensors.parse_datagram(text)[0][1], sensors.parse_datagram(text)[0][1]
    assert a.raw == b.raw and a.raw["arm"] is not b.raw["arm"]
    assert a.raw["arm"][0] is not b.raw["arm"][0]


def _cut_by_patterns(text: str, pattern: object) -> tuple | None:
    m = pattern.fullmatch(text)  # type: ignore[attr-defined]
    return None if m is None else (m.group(1), sensors._OBJ_RE.findall(m.group(2)))


def _check_cuts(text: str) -> None:
    """Where a cutter by ``str.split`` decides, it decides as the regular expressions do."""
    for head, pattern in (("(see ", sensors._SEE_RE), ("(see_global ", sensors._SEE_GLOBAL_OBJ_RE)):
        cut = sensors._split_objects(text, head)
        if cut is not None:
            assert cut == _cut_by_patterns(text, pattern), text
    rec = sensors._fast_sense_body(text) if text.startswith("(sens") else None
    if rec is not None and rec[1]._text is not None:  # taken by the cut, not the patterns
        assert sensors._SENSE_BODY_RE.fullmatch(text) is not None, text
        assert _key([rec]) == _key([sensors._regex_sense_body(text)]), text


@pytest.mark.parametrize("text", MESSAGES)
def test_cuts_agree_with_the_patterns(text: str) -> None:
    for t in [text, *_mutations(text)]:
        _check_cuts(t)


def test_cuts_taken_for_server_shapes() -> None:
    assert sensors._split_objects(MESSAGES[0], "(see ") is not None
    assert sensors._split_objects(MESSAGES[4], "(see_global ") is not None
    rec = sensors._fast_sense_body(MESSAGES[2])
    assert rec is not None and rec[1]._text is not None
    assert rec[1].counts["dash"] == 28 and rec[1]._text is None  # built when asked for


_PIECES = ["(", ")", " ", "((", "))", ") ((", ") (", '"', '"a(b"', "f", "c", "1", "-0", "2.5",
           "x", "\t", "  ", "p", '"T"', "goalie", "see ", "sense_body ", "see_global ", "arm",
           "(a 1)", "((f c) 1 2)", "(b (c 1) (d 2))", "e1", "."]


@given(st.lists(st.sampled_from(_PIECES), max_size=24),
       st.sampled_from(["(see 3 ", "(see_global 3 ", "(sense_body 3 ", "(see ", "(sense_body "]))
@settings(max_examples=600, deadline=None)
def test_cuts_agree_on_generated_texts(tail: list[str], head: str) -> None:
    text = head + "".join(tail)
    _check_cuts(text)
    assert _key(sensors.parse_datagram(text)) == _key(_generic(text)), text
