"""Client integers are read as C reads them (``atoi`` / sscanf ``%d``), never with Python's
``int`` alone, which raises past 4,300 digits where rcssserver answers (issue 15)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from server.net.init_parser import c_int, parse_player_port_init
from server.net.player_parser import parse_player_commands


def _c(v: int) -> int:
    v = max(-(2**63), min(2**63 - 1, v)) & 0xFFFFFFFF
    return v - 2**32 if v >= 2**31 else v


@given(st.integers(min_value=-(10**40), max_value=10**40), st.sampled_from(["", "+", "0", "00"]))
def test_c_int_clamps_to_long_then_wraps_to_int(v: int, pad: str) -> None:
    text = (f"-{pad.lstrip('+')}{-v}" if v < 0 else f"{pad}{v}")
    assert c_int(text) == _c(v)


def test_c_int_takes_thousands_of_digits() -> None:
    assert c_int("9" * 4873) == -1  # LONG_MAX stored into an int
    assert c_int("-" + "9" * 4873) == 0  # LONG_MIN
    assert c_int("4294967297") == 1  # rcssserver reconnects player 1 for this one
    assert c_int("0" * 5000 + "7") == 7


def test_a_reconnect_with_a_4873_digit_unum_is_parsed_not_raised() -> None:
    assert parse_player_port_init(f"(reconnect Left {'9' * 4873})") == ("reconnect", "Left", -1)


def test_player_commands_with_huge_integers_parse() -> None:
    cmds, bad = parse_player_commands(f"(turn_neck {'9' * 5000})(dash -{'9' * 5000})")
    assert not bad and [c.name for c in cmds] == ["turn_neck", "dash"]
