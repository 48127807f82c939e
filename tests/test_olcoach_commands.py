"""The online coach's commands and their limits, in process (server/coaches/online_coach.py)."""

from __future__ import annotations

from server.physics.world import slot_of
from tests.refharness import Match


def texts(m: Match, sock) -> list[str]:
    """The coach's replies (referee messages it hears left out)."""
    got = [d.rstrip(b"\0").decode("latin-1") for d in m.drain(sock)]
    return [t for t in got if not t.startswith("(hear ")]


def test_init_reply_and_clang_version_announcement(match) -> None:
    m = match(3, 2, version=19)
    sock, coach = m.connect_coach("l")
    got = texts(m, sock)
    assert got[0] == "(init l ok)"
    assert got[1].startswith("(server_param ")
    m.command("l", 2, "(clang (ver 7 8))")
    assert "(ok clang (ver 7 8))" in m.inbox("l", 2)
    assert texts(m, sock) == ['(clang (ver (p "A" 2) 7 8))']
    # a coach that connects later is told of the versions already announced
    sock2, _ = m.connect_coach("r")
    m.command("r", 1, "(clang (ver 8 8))")
    assert texts(m, sock2)[-1] == '(clang (ver (p "B" 1 goalie) 8 8))'


def test_change_player_type_limits_and_announcements(match) -> None:
    m = match(4, 2, version=19)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    for u in (1, 2, 3, 4):
        m.inbox("l", u)
    m.inbox("r", 1)
    m.coach(coach, "(change_player_type 2 3)")
    # Stadium::substitute tells the coach first, then the coach gets its ok
    assert texts(m, sock) == ["(change_player_type 2 3)", "(ok change_player_type 2 3)"]
    assert m.w.ptype[slot_of(0, 2)] == 3
    assert "(change_player_type 2 3)" in m.inbox("l", 3)
    assert "(change_player_type 2)" in m.inbox("r", 1)  # opponents learn only the unum
    m.coach(coach, "(change_player_type 3 3)")  # pt_max = 1
    m.coach(coach, "(change_player_type 3 99)")
    m.coach(coach, "(change_player_type 9 4)")
    m.coach(coach, "(change_player_type 2 goalie)")
    assert texts(m, sock) == ["(warning max_of_that_type_on_field)",
                              "(error out_of_range_player_type)", "(warning no_such_player)",
                              "(error goalie_already_exists)"]
    m.mode("play_on")
    m.coach(coach, "(change_player_type 3 4)")
    assert texts(m, sock) == ["(warning cannot_sub_while_playon)"]


def test_subs_max_counts_only_after_the_first_kick_off(match) -> None:
    m = match(5, 1, version=19, pp={"subs_max": 2})
    sock, coach = m.connect_coach("l")
    m.step(1)
    m.mode("free_kick_l")
    m.step(1)  # time 1: substitutions now count
    for u, t in ((2, 5), (3, 6), (4, 7)):
        m.coach(coach, f"(change_player_type {u} {t})")
    got = [t for t in texts(m, sock) if t.startswith(("(ok ", "(warning"))]
    assert got[-3:] == ["(ok change_player_type 2 5)", "(ok change_player_type 3 6)",
                        "(warning no_subs_left)"]


def test_change_player_types_is_unknown(match) -> None:
    """rcssserver 19 has the method but never dispatches it (differential suite,
    olcoach_commands_*): an unknown command, and no type changes."""
    m = match(3, 1, version=19)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    m.coach(coach, "(change_player_types (2 4) (3 5))")
    assert texts(m, sock) == ["(error unknown_command)"]


def test_kick_off_assigns_distinct_player_types(match) -> None:
    m = match(4, 2, version=19)
    assert m.trainer("(start)") == "(ok start)"
    assert [int(m.w.ptype[slot_of(0, u)]) for u in (1, 2, 3, 4)] == [0, 1, 2, 3]
    assert [int(m.w.ptype[slot_of(1, u)]) for u in (1, 2)] == [0, 1]
    assert "(change_player_type 2 1)" in m.inbox("l", 3)


def test_freeform_say_is_queued_and_heard_by_the_team(match) -> None:
    m = match(3, 2, version=19, say_coach_cnt_max=2)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    m.command("l", 3, "(clang (ver 7 8))")
    for u in (2, 3):
        m.inbox("l", u)
    m.inbox("r", 2)
    assert texts(m, sock) == ['(clang (ver (p "A" 3) 7 8))']
    m.coach(coach, '(say (freeform "pass to 3"))')
    assert texts(m, sock) == ["(ok say)"]
    m.step(1)  # not play_on: the queue goes out at the next step
    # freeform is CLANG (8, 7): a player that announced clang 7..8 hears it, one that announced
    # nothing (0 0) hears (unsupported_clang), as rcssserver 19 does
    assert any(t.endswith('online_coach_left (freeform "pass to 3"))') for t in m.inbox("l", 3))
    assert any(t.endswith("online_coach_left (unsupported_clang))") for t in m.inbox("l", 2))
    assert not any("online_coach" in t for t in m.inbox("r", 2))
    m.coach(coach, '(say (freeform "again"))')
    m.coach(coach, '(say (freeform "too many"))')
    m.coach(coach, '(say (freeform "' + "x" * 200 + '"))')
    m.coach(coach, "(say (nonsense))")
    assert texts(m, sock) == ["(ok say)", "(error said_too_many_freeform_messages)",
                              "(error could_not_parse_say)", "(error could_not_parse_say)"]


def test_freeform_window_and_clang_windows_in_play_on(match) -> None:
    m = match(2, 2, version=19, clang_mess_delay=3)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    m.mode("play_on")
    m.step(1)
    m.coach(coach, '(say (freeform "now"))')
    info = "(say (info (10 (true) (do our {2} (pos (pt 0 0))))))"
    m.coach(coach, info)
    m.coach(coach, info)
    assert texts(m, sock) == ["(error cannot_say_freeform_while_playon)", "(ok say)",
                              "(error said_too_many_info_messages)"]
    m.inbox("l", 2)
    m.step(3)
    assert not any("online_coach_left" in t for t in m.inbox("l", 2))
    m.step(1)  # the step that starts clang_mess_delay cycles after it was received
    assert "(hear 4 online_coach_left (unsupported_clang))" in m.inbox("l", 2)


def test_team_graphic_only_before_kick_off(match) -> None:
    m = match(1, 1, version=19)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    rows = ['"8 8 1 1"', '". c None"'] + ['"........"'] * 8
    m.coach(coach, f"(team_graphic (0 0 {' '.join(rows)}))")
    m.coach(coach, '(team_graphic (0 0 "8 8 1 1" ". c None" "...."))')
    assert texts(m, sock) == ["(ok team_graphic 0 0)", "(error invalid_xpm_data)"]
    m.mode("play_on")
    m.coach(coach, f"(team_graphic (1 0 {' '.join(rows)}))")
    assert texts(m, sock) == ["(warning only_before_kick_off)"]


def test_other_commands_and_errors(match) -> None:
    m = match(1, 1, version=19)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    m.coach(coach, "(team_names)")
    m.coach(coach, "(eye on)")
    m.coach(coach, "(ear off)")
    m.coach(coach, "(check_ball)")
    m.coach(coach, "(fly)")
    m.coach(coach, "no parenthesis")
    got = texts(m, sock)
    assert got[:3] == ["(ok team_names (team l A) (team r B))\n", "(ok eye on)", "(ok ear off)"]
    assert got[3] == "(ok check_ball 0 in_field)"
    assert got[4:] == ["(error unknown_command)", "(error illegal_command_form)"]
    assert coach.eye
    m.coach(coach, "(done)")
    assert coach.done
    m.coach(coach, "(bye)")
    assert m.st.olcoaches[0] is None


def test_clang_versions_decide_what_players_hear(match) -> None:
    m = match(3, 1, version=19)
    sock, coach = m.connect_coach("l")
    m.command("l", 2, "(clang (ver 7 8))")
    m.command("l", 3, "(clang (ver 8 8))")
    for u in (2, 3):
        m.inbox("l", u)
    m.coach(coach, "(say (meta (ver 8)))")  # meta is CLANG 7
    m.coach(coach, "(say (delete (r1 r2)))")  # delete is CLANG 8
    m.coach(coach, "(say (del {1 2}))")  # no such message (clang_malformed)
    assert texts(m, sock)[-3:] == ["(ok say)", "(ok say)", "(error could_not_parse_say)"]
    m.step(1)  # outside play_on every queued message goes out at once
    heard2, heard3 = m.inbox("l", 2), m.inbox("l", 3)
    assert "(hear 0 online_coach_left (meta (ver 8)))" in heard2
    assert "(hear 0 online_coach_left (unsupported_clang))" in heard3
    assert "(hear 0 online_coach_left (delete (r1 r2)))" in heard2
    assert "(hear 0 online_coach_left (delete (r1 r2)))" in heard3


def test_change_player_type_goalie_only_when_the_team_has_none(match) -> None:
    m = match(3, 1, version=19, goalies=False)
    sock, coach = m.connect_coach("l")
    m.drain(sock)
    m.inbox("r", 1)
    m.coach(coach, "(change_player_type 3 goalie)")
    assert texts(m, sock) == ["(change_player_type l 3 goalie)", "(ok change_player_type 3 goalie)"]
    assert m.w.goalie[slot_of(0, 3)]
    assert "(change_player_type l 3 goalie)" in m.inbox("r", 1)
    m.coach(coach, "(change_player_type 2 goalie)")
    assert texts(m, sock) == ["(error goalie_already_exists)"]
