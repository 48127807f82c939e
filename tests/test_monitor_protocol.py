"""Monitors: dispinit v1-v5, the show of each version, msg boards and monitor commands
(server/logs/monitor.py), in process with real sockets."""

from __future__ import annotations

import re
import struct

import pytest

from server.physics.world import slot_of
from tests.refharness import Match

PLAYER_V3 = re.compile(r"\(\(([lr]) (\d+)\) (\d+) (0x[0-9a-f]+|0) (\S+ ){6}\(v [hl] \S+\) "
                       r"\(s \S+ \S+ \S+\) \(c( \d+){11}\)\)")
PLAYER_V4 = re.compile(r"\(\(([lr]) (\d+)\) (\d+) (0x[0-9a-f]+|0) (\S+ ){6}\(v [hl] \S+\) "
                       r"\(s \S+ \S+ \S+ \S+\) \(c( \d+){11}\)\)")
PLAYER_V5 = re.compile(r"\(\(([lr]) (\d+)\) (\d+) (0x[0-9a-f]+|0) (\S+ ){6}\(v [hl] \S+\) "
                       r"\(fp \S+ \S+\) \(s \S+ \S+ \S+ \S+\)(?: \(f [lr] \d+\))? \(c( \d+){12}\)\)")




def monitor(m: Match, version: int | None):
    sock = m.endpoint()
    text = "(dispinit)" if version is None else f"(dispinit version {version})"
    m.st._on_player_port((text + "\0").encode(), sock.getsockname())
    return sock, m.st.monitors[-1]


def texts(m: Match, sock) -> list[str]:
    return [d.rstrip(b"\0").decode("latin-1") for d in m.drain(sock)]


@pytest.mark.parametrize("version,pattern", [(3, PLAYER_V3), (4, PLAYER_V4), (5, PLAYER_V5)])
def test_text_monitor_gets_parameters_then_a_show_each_cycle(match, version, pattern) -> None:
    m = match(2, 1)
    sock, _ = monitor(m, version)
    init = texts(m, sock)
    assert init[0].startswith("(server_param (audio_cut_dist 50)")
    assert "random_seed" not in init[0]
    assert init[1].startswith("(player_param ")
    assert len(init) == 2 + int(m.st.pp.player_types)
    m.mode("play_on")
    m.ball(1.23456, -7.5, 0.5, 0)
    m.step(2)
    shows = [t for t in texts(m, sock) if t.startswith("(show")]
    assert len(shows) == 2
    head = re.match(r"\(show (\d+) \(pm (\d+)\) \(tm A B 0 0\) \(\(b\) (\S+) (\S+) (\S+) (\S+)\)",
                    shows[-1])
    assert head and head.group(1) == "2" and head.group(2) == "3"  # play_on is mode 3
    assert float(head.group(3)) == pytest.approx(1.23456 + 0.5 + 0.47, abs=1e-4)
    players = pattern.findall(shows[-1])
    assert len(players) == 22


def test_binary_monitors_v1_and_v2(match) -> None:
    m = match(1, 1)
    s1, _ = monitor(m, None)
    s2, _ = monitor(m, 2)
    m.ball(10.0, -5.0)
    m.mode("play_on")
    m.step(1)
    d1 = [d for d in m.drain(s1) if d[:2] == b"\x00\x01"][-1]
    d2 = [d for d in m.drain(s2) if d[:2] == b"\x00\x01"][-1]
    assert len(d1) == 2052 and len(d2) == 2056
    assert d1[2] == 3 and d1[4:5] == b"A"  # pmode, left team name
    bx, by = struct.unpack("!hh", d1[2 + 38 + 8:2 + 38 + 12])  # ball pos_t x, y (x16)
    assert (bx, by) == (160, -80)
    time1 = struct.unpack("!h", d1[2 + 314:2 + 316])[0]
    assert time1 == 1
    bx2 = struct.unpack("!i", d2[4 + 40:4 + 44])[0]
    assert bx2 == 10 * 65536
    time2 = struct.unpack("!h", d2[4 + 1464:4 + 1466])[0]
    assert time2 == 1


def test_dispstart_dispfoul_dispdiscard_dispbye(match) -> None:
    m = match(2, 2)
    sock, mon = monitor(m, 5)
    m.drain(sock)
    m.st._client_message(mon, b"(dispstart)\0")
    assert m.w.play_mode == "kick_off_l"
    m.st._client_message(mon, b"(dispfoul 160 80 -1)\0")  # free kick right at (10, 5)
    assert m.w.play_mode == "free_kick_r" and tuple(m.w.ball_pos) == (10.0, 5.0)
    assert "foul_l" in m.messages()
    m.st._client_message(mon, b"(dispfoul 0 0 0)\0")  # drop ball
    assert m.messages()[-2:] == ["drop_ball", "play_on"]
    m.st._client_message(mon, b"(dispdiscard 1 2)\0")
    assert not m.w.active[slot_of(0, 2)]
    m.st._client_message(mon, b"(dispcard -1 2 yellow)\0")
    assert "yellow_card_r_2" in m.messages()
    m.st._client_message(mon, b"(dispfoul x)\0")
    assert texts(m, sock)[-1] == '(msg 0 1 "(error illegal_command_form)")'
    m.st._client_message(mon, b"(dispbye)\0")
    assert mon not in m.st.monitors


def test_coach_mode_commands_from_a_monitor(match) -> None:
    m = match(1, 1)
    sock, mon = monitor(m, 4)
    m.drain(sock)
    m.st._client_message(mon, b"(move (ball) 3 4)\0")
    m.st._client_message(mon, b"(change_mode play_on)\0")
    m.st._client_message(mon, b"(check_ball)\0")
    assert texts(m, sock) == ['(msg 0 1 "(ok move)")', '(msg 0 1 "(ok change_mode)")',
                              '(msg 0 1 "(ok check_ball 0 in_field)")']
    assert tuple(m.w.ball_pos) == (3.0, 4.0) and m.w.play_mode == "play_on"


def test_monitor_refused_versions_and_max_monitors(match) -> None:
    m = match(1, 1, max_monitors=1)
    bad = m.endpoint()
    m.st._on_player_port(b"(dispinit version 7)\0", bad.getsockname())
    assert texts(m, bad) == ["(error illegal_client_version)"]
    monitor(m, 3)
    extra = m.endpoint()
    m.st._on_player_port(b"(dispinit version 3)\0", extra.getsockname())
    assert texts(m, extra) == ["(error no_more_monitor)"]


def test_substitutions_reach_monitors_as_msg(match) -> None:
    m = match(3, 1)
    sock, _ = monitor(m, 5)
    m.drain(sock)
    m.trainer("(start)")
    msgs = [t for t in texts(m, sock) if t.startswith("(msg")]
    assert '(msg 0 1 "(change_player_type l 2 1)")' in msgs


def test_a_vanished_monitor_is_dropped(match) -> None:
    m = match(1, 1)
    sock, mon = monitor(m, 5)
    m.step(1)
    sock.close()  # the monitor goes away without dispbye
    for _ in range(5):
        m.step(1)
        if mon not in m.st.monitors:
            break
    assert mon not in m.st.monitors
    m.step(2)  # and the game goes on
    assert m.st.alive and m.st.monitors == []


def test_send_comms_copies_referee_and_player_messages_to_monitors(match) -> None:
    m = match(2, 1, send_comms=True)
    sock, _ = monitor(m, 5)
    m.drain(sock)
    m.mode("play_on")
    m.command("l", 2, "(say hi)")
    msgs = [t for t in texts(m, sock) if t.startswith("(msg")]
    assert msgs == ['(msg 0 1 "(referee play_on)")', '(msg 0 1 "((player A 2) hi)")']


def test_json_monitor_documents(match) -> None:
    """(dispinit version -1): one JSON document per datagram (server/logs/monitor_json.py);
    compared value by value with rcssserver in the differential scenario monitor_json."""
    import json

    m = match(2, 1)
    sock, mon = monitor(m, -1)
    init = texts(m, sock)
    docs = [json.loads(t) for t in init]
    assert list(docs[0]) == ["server_param"] and "random_seed" not in docs[0]["server_param"]
    assert docs[0]["server_param"]["keepaway"] is False
    assert docs[0]["server_param"]["ball_decay"] == 0.94
    assert list(docs[1]) == ["player_param"]
    assert [d["player_type"]["id"] for d in docs[2:]] == list(range(int(m.st.pp.player_types)))
    m.mode("play_on")
    m.ball(1.23456, -7.5, 0.5, 0)
    m.step(1)
    shows = [json.loads(t)["show"] for t in texts(m, sock) if t.startswith('{"show"')]
    show = shows[-1]
    assert show["mode"] == "play_on" and show["team"]["l"] == {"name": "A", "score": 0}
    assert show["ball"]["x"] == 1.7346  # moved one step, quantised to 0.0001
    assert len(show["players"]) == 22 and "kick" not in show["players"][0]
    m.st._client_message(mon, b"(foo)\0")
    msgs = [json.loads(t)["msg"] for t in texts(m, sock)]
    assert msgs[-1]["message"] == "(error illegal_command_form)" and msgs[-1]["board"] == 1


@pytest.mark.parametrize("version", ["-2", "0", "6", "-1e300"])
def test_json_neighbour_versions_refused(match, version) -> None:
    m = match(1, 0)
    sock = m.endpoint()
    m.st._on_player_port(f"(dispinit version {version})\0".encode(), sock.getsockname())
    assert texts(m, sock) == ["(error illegal_client_version)"]
