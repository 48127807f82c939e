"""A player that leaves mid-match: the game goes on, and it may come back with ``(reconnect)``
outside play_on, as rcssserver allows (not after a red card)."""

from __future__ import annotations

from server.physics.world import RED_CARD, slot_of
from tests.refharness import Match


def test_bye_then_reconnect_outside_play_on() -> None:
    m = Match(2, 2, version=15)
    try:
        m.mode("play_on")
        m.step(3)
        m.command("l", 2, "(bye)")
        slot = slot_of(0, 2)
        assert not m.w.active[slot] and slot not in m.st.players
        m.step(5)
        assert m.w.time == 8 and m.w.play_mode == "play_on"  # the match goes on
        sock = m.endpoint()
        m.st._on_player_port(b"(reconnect A 2)\0", sock.getsockname())
        assert [d.rstrip(b"\0") for d in m.drain(sock)] == [b"(error cannot_reconnect_while_playon)"]
        m.mode("free_kick_r")
        m.st._on_player_port(b"(reconnect A 2)\0", sock.getsockname())
        got = [d.rstrip(b"\0").decode() for d in m.drain(sock)]
        assert got[0] == "(reconnect l free_kick_r)"
        assert m.w.active[slot] and m.st.players[slot].addr == sock.getsockname()
        other = m.endpoint()
        m.st._on_player_port(b"(reconnect C 1)\0", other.getsockname())
        assert [d.rstrip(b"\0") for d in m.drain(other)] == [b"(error no_such_team_or_player)"]
    finally:
        m.close()


def test_red_carded_player_cannot_reconnect() -> None:
    m = Match(2, 2)
    try:
        slot = slot_of(1, 2)
        m.st.referee.red_card(slot)
        assert m.w.state[slot] & RED_CARD and not m.w.active[slot]
        m.mode("free_kick_l")
        sock = m.endpoint()
        m.st._on_player_port(b"(reconnect B 2)\0", sock.getsockname())
        assert [d.rstrip(b"\0") for d in m.drain(sock)] == [b"(error red_carded_player)"]
    finally:
        m.close()
