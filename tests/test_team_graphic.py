"""Team graphic tiles: rcssserver's scanners (OnlineCoach::team_graphic's sscanf, XPMHolder) and
the trickle to monitors (Monitor::sendTeamGraphics). The differential scenario
``team_graphics`` compares all of it with rcssserver; these pin the rules it showed, and that no
command text can break the reader."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from server.coaches.team_graphic import TeamGraphics, parse_command, parse_xpm, tile_text

ROWS = " ".join(['"abababab"', '"babababa"'] * 4)
TILE = f'(team_graphic (3 1 "8 8 2 1" "a c #000000" "b c #ff00ff" {ROWS}))'


def test_a_tile_is_read_as_rcssserver_reads_it() -> None:
    assert parse_command(TILE) == (3, 1)
    rows, w, h, colours = parse_xpm(TILE)
    assert (w, h, colours) == (8, 8, 2)
    assert rows[:3] == ["8 8 2 1", "a c #000000", "b c #ff00ff"] and len(rows) == 11


def test_x_and_y_are_c_unsigned() -> None:
    assert parse_command("(team_graphic (-1 2 ") == (4294967295, 2)
    assert parse_command("(team_graphic (99999999999999999999999 0 ") == (4294967295, 0)
    assert parse_command("(team_graphic (x 1 ") is None
    assert parse_command("(team_graphic)") is None


def test_the_header_is_printed_again_and_extra_lines_are_ignored() -> None:
    rows, *_ = parse_xpm(TILE.replace('"8 8 2 1"', '" 8  8 2  1 "').replace("))", ' "x"))'))
    assert rows[0] == "8 8 2 1" and len(rows) == 11


def test_broken_xpm_is_refused() -> None:
    assert parse_xpm("(team_graphic (7 7))") is None
    assert parse_xpm(TILE.replace('"abababab"', '"abababa"', 1)) is None  # a short line
    assert parse_xpm('(team_graphic (1 2 "8 8 2 1" "" "b c #000000"))') is None  # empty line
    small = '(team_graphic (1 1 "4 4 2 1" "a c #000000" "b c #ff00ff" ' + '"abab" ' * 4 + "))"
    rows, w, h, _ = parse_xpm(small)
    assert (w, h) == (4, 4)  # valid XPM, the wrong size: the coach gets a warning


def test_the_tile_text_quotes_as_std_quoted() -> None:
    assert tile_text(1, 2, 3, ["8 8 1 1", "a\tc #00\\00"]) == \
        '(team_graphic_r (2 3 "8 8 1 1" "a c #00\\\\00")'


def test_monitors_get_32_tiles_before_kick_off_then_8_highest_first() -> None:
    g = TeamGraphics()
    for x in range(10):
        for y in range(4):
            g.add(0, x, y, ["8 8 1 1"])
    g.add(1, 0, 0, ["8 8 1 1"])
    sent: tuple[set, set] = (set(), set())
    first = g.due(sent, before_kick_off=True)
    assert len(first) == 32 and first[0] == (0, 9, 3) and first[-1] == (0, 2, 0)
    second = g.due(sent, before_kick_off=False)
    assert second == [(0, 1, 3), (0, 1, 2), (0, 1, 1), (0, 1, 0), (0, 0, 3), (0, 0, 2),
                      (0, 0, 1), (0, 0, 0)]
    assert g.due(sent, before_kick_off=False) == [(1, 0, 0)]
    g.add(0, 0, 0, ["8 8 2 1"])  # replaced: not sent again
    assert g.due(sent, before_kick_off=False) == []


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=' ()"0123456789-+abc#\t\n\\', max_size=300))
def test_no_text_breaks_the_readers(text: str) -> None:
    parse_command(text)
    out = parse_xpm(text)
    if out is not None:
        rows, w, h, colours = out
        assert rows[0] == f"{w} {h} {colours} {rows[0].split()[3]}"
