"""The CLang parser and printer (protocol/clang.py) on rcssserver's own answers.

The expected texts are what rcssserver 19.0.0 printed back to players in the differential
captures (clang_messages, clang_malformed): they pin the quirks a reader would not guess.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol.clang import Message, parse, supported

HEARD = [
    ("(say (advice (20 (and (bpos (rec (pt -10 -10) (pt 10 10))) (playm play_on)) "
     "(dont opp {2 3} (mark {4}) (home (arc (pt 0 0) 1 2.5 -30 60))))))",
     "(advice (20 (and (bpos (rec (pt -10 -10) (pt 10 10))) (playm play_on)) "
     "(dont opp {3 2} (mark {4})(home (arc (pt 0 0) 1 2.5 -30 60)))))"),
    ('(say (define (definer "r1" (quad (pt 1 1) (pt 2 2) (pt 3 3) (pt 4 4)))))',
     '(define (definer "r1" (quad (pt 1 1) (pt 2 2) (pt 3 3))))'),
    ("(say (rule (on r1) (off (r2 r3)) (on (all))))", None),
    ("(say (rule (on r1) (off (r2 r3)) (on all) (off (r4))))",
     "(rule (on r1)(off (r2 r3))(on all)(off r4))"),
    ('(say (advice (clear) (6 "c1" (do our {X "S"} (pos "r1")))))',
     '(advice (clear) (6 ""c1"" (do our {S X} (pos "r1"))))'),
    ("(say (info (7 (bpos ((pt 1 2) + (pt 3 4) * (pt 1 1))) (do opp {1} (pos (pt 1.5 -2 "
     "(pt ball)))))))",
     "(info (7 (bpos ((pt 1 2) + ((pt 3 4) * (pt 1 1)))) (do opp {1} "
     "(pos (pt 1.5 -2 (pt ball))))))"),
    ("(say (info (9 (bpos (pt 123456789 0.000001)) (do our {1} (pos (pt +3 .5))))))",
     "(info (9 (bpos (pt 1.23457e+08 1e-06)) (do our {1} (pos (pt 3 0.5)))))"),
    ("(say (info (5 (3 <= our_goals) (do our {13 -1 0 12} (bto (pt 0 0) {sspd})))))",
     "(info (5 (our_goals >= 3) (do our {(null) 0 4294967295 13} (bto (pt 0 0) {pds}))))"),
    ("(say (meta (ver 1e400)))", "(meta (ver inf))"),
    ('  (  say   (  freeform "a (b) <c>"  )  )  ', '(freeform "a (b) <c>")'),
]


@pytest.mark.parametrize(("said", "heard"), HEARD)
def test_printed_as_rcssserver_prints(said: str, heard: str | None) -> None:
    msg = parse(said)
    assert (msg.text if msg else None) == heard


@pytest.mark.parametrize("said", [
    "(say (del r1))",  # the lexer reads "d" (a ball move) and "el"
    '(say (freeform ""))', '(say (freeform "bad,char"))',
    '(say (define (definec "abcdefghi" (true))))',  # names are at most 8 characters
    '(say (info (5 "abcdefg" "d1")))',  # a named condition counts its quotes
    "(say (info (10 (time = 5) (do our {1} (pos (pt 0 0))))))",
    "(say (meta (ver 8))) junk", "(say (meta (ver 8)))\r", "(say (meta))",
    "(say (hear 1 online_coach_left 1 (meta (ver 8))))",
])
def test_refused(said: str) -> None:
    assert parse(said) is None


def test_freeform_size_is_the_parameter() -> None:
    assert parse('(say (freeform "' + "y" * 128 + '"))') is not None
    assert parse('(say (freeform "' + "y" * 129 + '"))') is None
    assert parse('(say (freeform "' + "y" * 129 + '"))', freeform_size=200) is not None


def test_version_ranges_and_who_hears() -> None:
    """setVer as the builder calls it: info is 7, a v8 action widens it to 7-8 (heard only by
    a player covering both), define and freeform are 8 or 7 (either end)."""
    info = parse("(say (info (10 (true) (do our {1} (pos (pt 0 0))))))")
    wide = parse("(say (info (10 (true) (do our {1} (shoot)))))")
    define = parse('(say (define (definec "c" (true))))')
    assert (info.min_ver, info.max_ver) == (7, 7)
    assert (wide.min_ver, wide.max_ver) == (7, 8)
    assert (define.min_ver, define.max_ver) == (8, 7)
    assert supported(7, 7, 7, 8) and not supported(7, 7, 8, 8)
    assert supported(7, 8, 7, 8) and not supported(7, 8, 7, 7)
    assert supported(8, 7, 8, 8) and supported(8, 7, 7, 7) and not supported(8, 7, 1, 6)
    assert not supported(7, 7, 0, 0)  # a player that never sent (clang ...)


def test_kinds() -> None:
    kinds = {parse(s).kind for s in [
        "(say (meta (ver 8)))", '(say (freeform "x"))', "(say (info (clear)))",
        "(say (advice (clear)))", '(say (define (definea "a" (hold))))', "(say (rule (on all)))",
        "(say (delete all))", "(say (unsupported_clang))"]}
    assert kinds == {"meta", "freeform", "info", "advice", "define", "rule", "del",
                     "unsupported"}


_ATOMS = st.sampled_from(["(", ")", "{", "}", " ", "say", "info", "advice", "define", "meta",
                          "freeform", "rule", "delete", "true", "do", "our", "pt", "pos", "1",
                          "-2.5", "1e3", '"ab"', "X", "+", "<=", "all", "on", "clear", "\r",
                          ",", '"', "definec", "ver", "p", "bto"])


@settings(max_examples=400, deadline=None)
@given(st.lists(_ATOMS, max_size=40).map(" ".join) | st.text(max_size=80))
def test_any_text_gets_an_answer(text: str) -> None:
    """Whatever a coach sends, the parser answers (a message or None) and never raises; what
    it prints parses again, unless a quirk made it unreadable (quad's three points, a named
    condition's double quotes, an infinite number)."""
    msg = parse("(say " + text + ")")
    assert msg is None or isinstance(msg, Message)
    if msg is not None and not any(q in msg.text for q in ('""', "quad", "inf")):
        assert parse(f"(say {msg.text})") is not None


def test_deep_nesting_never_raises() -> None:
    """Nesting deeper than Python's recursion limit is refused (rcssserver's bison stack holds
    10000 states: such a message is not compared)."""
    assert parse("(say (info (1 " + "(not " * 3000 + "(true)" + ")" * 3000 + ' "d")))') is None


def test_a_5000_digit_number_is_read_as_atoi_reads_it() -> None:
    # found by make soak's fuzz: int() raises past 4,300 digits; strtol saturates instead
    huge = "9" * 5000
    msg = parse(f"(say (advice (6000 (true) (do our {{{huge}}} (home (pt 1 2))))))", 128)
    assert msg is not None and "{4294967295}" in msg.text
    for text in (f"(say (info ({huge} (true) (do our {{1}} (pos (pt 1 2))))))",
                 f"(say (meta (ver {huge})))", f"(say (delete (-{huge})))"):
        parse(text, 128)  # answered, never raised
