"""Who may come in: the three init ports, a player's (re)connection, and a client that leaves.

Part of :class:`server.stadium.Stadium` (a mixin, so that the stadium module stays the match's
cycle): rcssserver's Stadium::parsePlayerInit, parseCoachInit, parseOnlineCoachInit, and
removeDisconnectedClients. Every method works on the stadium's own state through ``self``.
"""

from __future__ import annotations

import math

from protocol.init_messages import player_init_messages
from server.net.clients import Client, CoachClient, MonitorClient, PlayerClient
from server.net.init_parser import parse_olcoach_init, parse_player_port_init, parse_trainer_init
from server.net.netio import Addr
from server.physics.world import (
    LEFT,
    NUM_SLOTS,
    RED_CARD,
    RIGHT,
    SLOT_SIDE,
    SLOT_UNUM,
    TEAM_SIZE,
    disable_player,
    enable_player,
    slot_of,
)

# Stadium::doRecvFromClients reads in this order: players, monitors, the player port, online
# coaches and their port, the trainer and its port.
(READ_PLAYER, READ_MONITOR, READ_PLAYER_PORT, READ_OLCOACH, READ_OLCOACH_PORT, READ_TRAINER,
 READ_TRAINER_PORT) = range(7)

_SIDE_CHAR = ("l", "r")


def _int_version(v: float) -> int:
    """``(int)version`` as rcssserver takes it on x86: NaN, infinity and out-of-range values
    give INT_MIN, which matches no serializer (not even JSON's -1)."""
    return int(v) if math.isfinite(v) and abs(v) < 2**31 else -(2**31)


def _decode(data: bytes) -> tuple[str, bool]:
    """Datagram bytes -> (C string text, NUL-terminated?). Text ends at the first NUL."""
    if data and data.find(b"\0") == len(data) - 1:  # the usual: one NUL, at the end
        return data[:-1].decode("latin-1"), True
    terminated = data.endswith(b"\0")
    text = data.split(b"\0", 1)[0].decode("latin-1")
    return text, terminated


class Admission:
    """The init ports and the clients' comings and goings (see the module's docstring)."""

    def _first_datagram(self, port: str, data: bytes, addr: Addr) -> str | None:
        """A datagram on an init port: a known client's goes to ``_undedicated`` (None is
        returned); a newcomer's comes back as its C-string text, trailing newline chopped."""
        known = self._addr_map[port].get(addr)
        if known is not None:
            self._undedicated(known, data)
            return None
        text, _ = _decode(data)
        return text[:-1] if text.endswith("\n") else text

    def _on_player_port(self, data: bytes, addr: Addr) -> None:
        text = self._first_datagram("player", data, addr)
        if text is None:
            return
        self._init_text = text
        reconnect = text.startswith("(reconnect ")
        if reconnect and self.world.play_mode == "play_on":
            # rcssserver refuses any reconnect in play_on before it parses it
            self.send_raw(self.player_sock, "(error cannot_reconnect_while_playon)", addr)
            return
        parsed = parse_player_port_init(text)
        kind = parsed[0]
        if kind == "error":
            self.poller.stats.malformed += 1
            self.send_raw(self.player_sock, parsed[1], addr)
            if reconnect:
                # ... and after a malformed one goes on with what sscanf left unset: no player
                self.send_raw(self.player_sock, "(error no_such_team_or_player)", addr)
        elif kind == "init":
            self._init_player(parsed[1], parsed[2], parsed[3], addr)
        elif kind == "reconnect":
            self._reconnect_player(parsed[1], parsed[2], addr)
        elif kind == "dispinit":
            self._init_monitor(parsed[1], addr)

    def _on_trainer_port(self, data: bytes, addr: Addr) -> None:
        if not (self.sp.coach or self.sp.coach_w_referee):
            self.send_raw(self.trainer_sock, "(error connected_offline_coach_without_coach_mode)",
                          addr)
            return
        if addr not in self._addr_map["trainer"] and self.trainer is not None:
            self.send_raw(self.trainer_sock, "(error already_have_offline_coach)", addr)
            return
        text = self._first_datagram("trainer", data, addr)
        if text is None:
            return
        parsed = parse_trainer_init(text)
        if parsed[0] == "error":
            self.send_raw(self.trainer_sock, parsed[1], addr)
        elif parsed[0] == "init":
            self._trainer_init_text = text
            self._init_trainer(parsed[1], addr)
        else:
            # rcssserver runs a command sent to the trainer port without init, after a kick-off.
            self.kick_off()
            self.trainer_commands.execute(text, lambda t: self.send_raw(self.trainer_sock, t, addr))
            self.logger.recv_trainer(text)

    def _on_olcoach_port(self, data: bytes, addr: Addr) -> None:
        text = self._first_datagram("olcoach", data, addr)
        if text is None:
            return
        parsed = parse_olcoach_init(text)
        init_text = text
        if parsed[0] == "error":
            self.send_raw(self.olcoach_sock, parsed[1], addr)
            return
        _, team, name, version = parsed
        side = self._side_of_team(team)
        if side is None:
            self.send_raw(self.olcoach_sock, "(error no_such_team)", addr)
            return
        if self.olcoaches[side] is not None:
            self.send_raw(self.olcoach_sock, "(error already_have_coach)", addr)
            return
        if self._olcoach_closed[side]:
            self.send_raw(self.olcoach_sock, "(error connection_failed)", addr)
            return
        if not 1 <= _int_version(version) <= 19:
            self.send_raw(self.olcoach_sock, "(error illegal_client_version)", addr)
            return
        coach = CoachClient(sock=None, addr=addr, version=version,  # type: ignore[arg-type]
                            enforce_dedicated=version >= 8.0, side=side, name=name)
        coach.sock = self.poller.open_socket(self.host, 0, self._client_handler(coach),
                                             group=READ_OLCOACH, peer=addr)
        self.olcoaches[side] = coach
        self._addr_map["olcoach"][addr] = coach
        # SerializerOnlineCoachStdv1 (before v6) sends no side
        self.send(coach, "(init ok)" if _int_version(version) < 6
                  else f"(init {_SIDE_CHAR[side]} ok)")
        for text in player_init_messages(version, self.sp, self.pp, self.player_types):
            self.send(coach, text)
        self.online_coaches.connected(coach)
        self.logger.recv_olcoach(team, init_text)
        self.log(f"A new (v{int(version)}) online coach ({team}) connected.")

    def _undedicated(self, client: Client, data: bytes) -> None:
        """A known client wrote to the init port instead of its own socket."""
        if client.enforce_dedicated:
            self.send(client, "(error only_init_allowed_on_init_port)")
        else:
            self._client_message(client, data)

    # ------------------------------------------------------------------ connecting
    def _side_of_team(self, team: str) -> int | None:
        for side in (LEFT, RIGHT):
            if self.world.team_names[side] == team:
                return side
        return None

    def _init_player(self, team: str, version: float, goalie: bool, addr: Addr) -> None:
        names = self.world.team_names
        if team in (self.sp.fixed_teamname_l, self.sp.fixed_teamname_r) and team:
            self.send_raw(self.player_sock, "(error conflict_with_fixed_teamname)", addr)
            return
        side = self._side_of_team(team)
        if side is None:
            if names[LEFT] is None:
                side = LEFT
            elif names[RIGHT] is None:
                side = RIGHT
            else:
                self.send_raw(self.player_sock, "(error no_more_team)", addr)
                return
            names[side] = team
        n = self.team_size[side]
        has_goalie = any(self.world.goalie[slot_of(side, u)] and self.world.active[slot_of(side, u)]
                         for u in range(1, n + 1))
        if n >= TEAM_SIZE or (goalie and has_goalie) or not 1 <= _int_version(version) <= 19:
            self.send_raw(self.player_sock,
                          "(error no_more_player_or_goalie_or_illegal_client_version)", addr)
            return
        unum = n + 1
        slot = slot_of(side, unum)
        self.team_size[side] = unum
        client = PlayerClient(sock=None, addr=addr, version=version,  # type: ignore[arg-type]
                              enforce_dedicated=version >= 8.0, slot=slot)
        client.sock = self.poller.open_socket(self.host, 0, self._client_handler(client),
                                              group=READ_PLAYER, peer=addr)
        enable_player(self.world, slot, self.sp, self.player_types, 0, goalie)
        self.world.version[slot] = version  # the tackle model differs before v12
        self.players[slot] = client
        self._by_slot = None
        self._addr_map["player"][addr] = client
        self.logger.recv_player(team, unum, self._init_text)
        self.send(client, f"(init {_SIDE_CHAR[side]} {unum} {self.world.play_mode})")
        for text in player_init_messages(version, self.sp, self.pp, self.player_types):
            self.send(client, text)
        self._send_changed_players(client, side)
        if version >= 18:
            self._synch_see(client)
        self.log(f"A new (v{int(version)}) player ({team} {unum}) connected.")

    def _reconnect_player(self, team: str, unum: int, addr: Addr) -> None:
        if self.world.play_mode == "play_on":
            self.send_raw(self.player_sock, "(error cannot_reconnect_while_playon)", addr)
            return
        side = self._side_of_team(team)
        if side is None or not 1 <= unum <= self.team_size[side]:
            self.send_raw(self.player_sock, "(error no_such_team_or_player)", addr)
            return
        slot = slot_of(side, unum)
        if self.world.state[slot] & RED_CARD:
            self.send_raw(self.player_sock, "(error red_carded_player)", addr)
            return
        old = self.players.get(slot)
        version = old.version if old else 3.0
        if old is not None:
            self._drop_client(old)
        client = PlayerClient(sock=None, addr=addr, version=version,  # type: ignore[arg-type]
                              enforce_dedicated=version >= 8.0, slot=slot)
        client.sock = self.poller.open_socket(self.host, 0, self._client_handler(client),
                                              group=READ_PLAYER, peer=addr)
        self.world.active[slot] = True
        self.world.version[slot] = version
        self.players[slot] = client
        self._by_slot = None
        self._addr_map["player"][addr] = client
        self.send(client, f"(reconnect {_SIDE_CHAR[side]} {self.world.play_mode})")
        for text in player_init_messages(version, self.sp, self.pp, self.player_types):
            self.send(client, text)
        self._send_changed_players(client, side)
        self.log(f"A player ({team} {unum}) reconnected.")

    def _send_changed_players(self, client: PlayerClient, side: int) -> None:
        """InitSenderPlayerV7::sendChangedPlayers: the end of a v7+ handshake names every
        player whose type is not the default, with the type for team-mates only, so a player
        that joins after substitutions knows them (slot order, as rcssserver's players)."""
        if client.version < 7.0:
            return
        for s in range(NUM_SLOTS):
            t = int(self.world.ptype[s])
            if t == 0:
                continue
            unum = int(SLOT_UNUM[s])
            self.send(client, f"(change_player_type {unum} {t})" if int(SLOT_SIDE[s]) == side
                      else f"(change_player_type {unum})")

    def _init_trainer(self, version: float, addr: Addr) -> None:
        if not 1 <= _int_version(version) <= 19:
            self.send_raw(self.trainer_sock, "(error illegal_client_version)", addr)
            return
        coach = CoachClient(sock=None, addr=addr, version=version,  # type: ignore[arg-type]
                            enforce_dedicated=version >= 8.0, side=None)
        coach.sock = self.poller.open_socket(self.host, 0, self._client_handler(coach),
                                             group=READ_TRAINER, peer=addr)
        self.trainer = coach
        self._addr_map["trainer"][addr] = coach
        self.send(coach, "(init ok)")
        for text in player_init_messages(version, self.sp, self.pp, self.player_types):
            self.send(coach, text)
        self.log(f"A new (v{int(version)}) offline coach connected")
        self.logger.recv_trainer(self._trainer_init_text)

    def _init_monitor(self, version: float, addr: Addr) -> None:
        v = _int_version(version)  # C's (int): -1.x is -1, inf and nan give INT_MIN
        if not (1 <= v <= 5 or v == -1):  # -1: JSON
            self.send_raw(self.player_sock, "(error illegal_client_version)", addr)
            return
        if self.sp.max_monitors > 0 and len(self.monitors) >= self.sp.max_monitors:
            self.send_raw(self.player_sock, "(error no_more_monitor)", addr)
            return
        mon = MonitorClient(sock=None, addr=addr, version=version,  # type: ignore[arg-type]
                            enforce_dedicated=version < 0 or version >= 2.0)
        mon.sock = self.poller.open_socket(self.host, 0, self._client_handler(mon),
                                           group=READ_MONITOR, peer=addr)
        self.monitors.append(mon)
        self._addr_map["player"][addr] = mon
        self.monitor_hub.send_init(mon)
        self.log("A new (json) monitor connected." if version < 0
                 else f"A new (v{version:g}) monitor connected.")

    def _drop_client(self, client: Client) -> None:
        client.connected = False
        for table in self._addr_map.values():
            if table.get(client.addr) is client:
                del table[client.addr]
        if client.sock is not None:
            self.poller.close_socket(client.sock)
        if isinstance(client, PlayerClient):
            if self.players.get(client.slot) is client:
                del self.players[client.slot]
                self._by_slot = None
            self.sensors.audio.forget(client.slot)
        elif isinstance(client, MonitorClient):
            if client in self.monitors:
                self.monitors.remove(client)
        elif isinstance(client, CoachClient):
            if client is self.trainer:
                self.trainer = None
            elif client.side is not None and self.olcoaches[client.side] is client:
                self.olcoaches[client.side] = None

    # ------------------------------------------------------------------ leaving
    def remove_disconnected_clients(self) -> None:
        """Stadium::removeDisconnectedClients: a client whose socket reported its peer gone
        (ICMP port unreachable after its process died) is taken off as if it had said bye."""
        refused = self.poller.take_refused()
        if not refused:
            return
        gone = {id(s) for s in refused}
        clients: list[Client] = [*self.players.values(), *self.monitors,
                                 *(c for c in self.olcoaches if c is not None)]
        if self.trainer is not None:
            clients.append(self.trainer)
        for c in clients:
            if id(c.sock) in gone:
                self.disconnect(c)

    def disconnect(self, client: Client) -> None:
        """A client leaves (bye, dispbye, or vanished): Player::disable (off the field, cards
        kept, no more waited for), OnlineCoach::disable, Coach::disable or the monitor's
        removal, each with the line rcssserver prints."""
        if not client.connected:
            return
        if isinstance(client, PlayerClient):
            slot = client.slot
            if self.world.active[slot]:
                team = self.world.team_names[int(SLOT_SIDE[slot])]
                self.log(f"A player disconnected : ({team} {slot % TEAM_SIZE + 1})")
            disable_player(self.world, slot)
        elif isinstance(client, MonitorClient):
            self.log("A monitor disconnected")
        elif isinstance(client, CoachClient) and client is self.trainer:
            self.log("An offline coach disconnected")
        elif isinstance(client, CoachClient) and client.side is not None:
            team = self.world.team_names[client.side]
            self.log(f"An online coach disconnected : ({team}"
                     f"{' ' + client.name if client.name else ''})")
            self._olcoach_closed[client.side] = True
        self._drop_client(client)
