"""The stadium: one match's world, its clients, and the phases of rcssserver's cycle.

The stadium owns the world arrays, the seeded generator and every client socket. It does no
timing of its own: :mod:`server.timer` calls its phases (``recv``, ``new_simulator_step``,
``send_sense_body``, ``send_visuals``, ``send_synch_visuals``, ``send_coach_messages``,
``send_think``) on rcssserver's schedule. Datagrams are handled as they are read in ``recv``:
player datagrams become entries of :class:`server.physics.commands.Commands` that the next step
executes; trainer datagrams act at once, as in rcssserver.
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable
from typing import Any

import numpy as np

from protocol.init_messages import player_init_messages
from protocol.numfmt import datagram
from protocol.player_types import generate as generate_player_types
from server.coaches.online_coach import OnlineCoaches
from server.coaches.team_graphic import TeamGraphics
from server.coaches.team_start import TeamStarter
from server.coaches.trainer import TrainerCommands
from server.logs.gamelog import GameLogger
from server.logs.keepaway_log import KeepawayLog
from server.logs.monitor import MSG_BOARD, MonitorHub, coach_board_text
from server.logs.results import results_text
from server.net.clients import Client, CoachClient, MonitorClient, PlayerClient
from server.net.init_parser import parse_olcoach_init, parse_player_port_init, parse_trainer_init
from server.net.netio import Addr, Poller
from server.net.player_parser import Command, parse_player_commands
from server.physics import step as physics
from server.physics.commands import Commands
from server.physics.modes import PLAY_MODES
from server.physics.params_view import ensure_params
from server.physics.world import (
    GOAL_DEPTH,
    GOAL_POST_RADIUS,
    LEFT,
    NUM_SLOTS,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RED_CARD,
    RIGHT,
    SLOT_SIDE,
    SLOT_UNUM,
    TEAM_SIZE,
    VIEW_HIGH,
    VIEW_LOW,
    VIEW_NARROW,
    VIEW_NORMAL,
    VIEW_WIDE,
    disable_player,
    enable_player,
    new_world,
    recover_player,
    slot_of,
)
from server.referee.geometry import extra_half_time_cycles, half_time_cycles
from server.referee.referee import Referee
from server.sensors import coach_vision
from server.sensors.hub import SensorHub

__all__ = ["Stadium", "PLAY_MODES"]

# Stadium::doRecvFromClients reads in this order: players, monitors, the player port, online
# coaches and their port, the trainer and its port.
(READ_PLAYER, READ_MONITOR, READ_PLAYER_PORT, READ_OLCOACH, READ_OLCOACH_PORT, READ_TRAINER,
 READ_TRAINER_PORT) = range(7)

_SIDE_CHAR = ("l", "r")
# Play modes in which time stands still until the referee changes the mode (Stadium::step).
_FROZEN_MODES = frozenset({
    "goal_l", "goal_r", "offside_l", "offside_r", "illegal_defense_l", "illegal_defense_r",
    "foul_charge_l", "foul_charge_r", "foul_push_l", "foul_push_r", "back_pass_l",
    "back_pass_r", "free_kick_fault_l", "free_kick_fault_r", "catch_fault_l", "catch_fault_r",
})
# Stadium::changePlayMode: modes that give the kick-off side (None: neutral, a drop ball).
_KICK_OFF_SIDE: dict[str, int | None] = {
    **{m + "_l": LEFT for m in ("kick_off", "kick_in", "free_kick", "indirect_free_kick",
                                "corner_kick", "goal_kick")},
    **{m + "_r": RIGHT for m in ("kick_off", "kick_in", "free_kick", "indirect_free_kick",
                                 "corner_kick", "goal_kick")},
    "illegal_defense_r": LEFT, "illegal_defense_l": RIGHT, "drop_ball": None,
}
_WIDTH_CODE = {"narrow": VIEW_NARROW, "normal": VIEW_NORMAL, "wide": VIEW_WIDE}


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


class Stadium:
    """A match in progress: see the module docstring."""

    def __init__(self, sp: Any, pp: Any, *, host: str = "127.0.0.1", seed: int | None = None,
                 log: Callable[[str], None] | None = None) -> None:
        self.sp = sp
        self.pp = pp
        self.log = log or (lambda s: None)
        if seed is None or seed < 0:
            seed = int(_time.time_ns() % (2**63))
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.player_types = generate_player_types(pp, sp)
        self.pparams = ensure_params(sp, self.player_types)
        self.world = new_world(sp, self.player_types)
        physics.init_weather(self.world, sp, self.rng)
        self.commands = Commands.blank()
        self._spare_commands: Commands | None = None
        self._by_slot: list[PlayerClient] | None = None  # players_by_slot(), until one comes or goes
        self._game_cycles = int(sp.nr_normal_halfs) * half_time_cycles(sp)  # sp stays
        self.poller = Poller(on_error=self._handler_error)
        self._commands_applied = False
        self.alive = True
        self.host = host
        self.players: dict[int, PlayerClient] = {}
        self.monitors: list[MonitorClient] = []
        self.trainer: CoachClient | None = None
        self.olcoaches: list[CoachClient | None] = [None, None]
        self.team_size = [0, 0]
        self.kick_off_side = LEFT
        self.last_playon_start = 0
        self._addr_map: dict[str, dict[Addr, Client]] = {"player": {}, "trainer": {}, "olcoach": {}}
        self.player_sock = self.poller.open_socket(host, int(sp.port), self._on_player_port,
                                                   group=READ_PLAYER_PORT)
        self.trainer_sock = self.poller.open_socket(host, int(sp.coach_port), self._on_trainer_port,
                                                    group=READ_TRAINER_PORT)
        self.olcoach_sock = self.poller.open_socket(host, int(sp.olcoach_port),
                                                    self._on_olcoach_port, group=READ_OLCOACH_PORT)
        self.sensors = SensorHub(self)
        self.trainer_commands = TrainerCommands(self)
        # rcssserver deletes its referees in coach mode without coach_w_referee (Stadium::init)
        self.referee = Referee(self, rules=not (sp.coach and not sp.coach_w_referee))
        self.finalize_hooks: list[Callable[[str], None]] = []
        self._finalized = False
        self._init_text = ""
        self._trainer_init_text = ""
        self.monitor_hub = MonitorHub(self)
        self.online_coaches = OnlineCoaches(self)
        self.team_starter = TeamStarter(self)
        self.team_graphics = TeamGraphics()
        self.logger = GameLogger(self)
        self.keepaway_log = KeepawayLog.open(self)
        self._errors_seen: set[str] = set()
        self._reseeded = False
        # an online coach that left closes its team's coach socket for good (initOnlineCoach
        # connects it without reopening it: "(error connection_failed)")
        self._olcoach_closed = [False, False]

    # ------------------------------------------------------------------ addresses
    @property
    def ports(self) -> tuple[int, int, int]:
        return (self.player_sock.getsockname()[1], self.trainer_sock.getsockname()[1],
                self.olcoach_sock.getsockname()[1])

    def close(self) -> None:
        self.poller.close()

    def _handler_error(self, exc: BaseException, data: bytes) -> None:
        """A bug met by some datagram: count it, say it once per kind, keep the game going."""
        key = f"{type(exc).__name__}: {exc}"
        if key not in self._errors_seen:
            self._errors_seen.add(key)
            self.log(f"error handling datagram {data[:80]!r}: {key} (dropped)")

    # ------------------------------------------------------------------ sending
    def send(self, client: Client, text: str) -> None:
        if client.connected:
            self.poller.send(client.sock, client.wire(datagram(text)), client.addr)

    def send_raw(self, sock: Any, text: str, addr: Addr) -> None:
        self.poller.send(sock, datagram(text), addr)

    def recv(self, ready: list[tuple[int, int]] | None = None) -> int:
        n = self.poller.drain(ready)
        if self.poller.refused:
            self.remove_disconnected_clients()
        return n

    # ------------------------------------------------------------------ init ports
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

    # ------------------------------------------------------------------ client datagrams
    def _client_handler(self, client: Client) -> Callable[[bytes, Addr], None]:
        def handle(data: bytes, addr: Addr) -> bool:
            if addr != client.addr:
                client.foreign_datagrams += 1
                return False
            was_done = client.done
            self._client_message(client, data)
            return client.done and not was_done  # its (done): see Poller.drain

        return handle

    def _client_message(self, client: Client, data: bytes) -> None:
        data = client.unwire(data)
        if not data:
            return
        text, terminated = _decode(data)
        if not terminated and isinstance(client, MonitorClient):
            if client.version < 0 or client.version >= 2.0:  # Monitor::parseMsg: on its board
                self.monitor_hub.send_msg(client, 1, "(warning message_not_null_terminated)")
        elif not terminated and client.version >= 8.0:
            self.send(client, "(warning message_not_null_terminated)")
        if isinstance(client, PlayerClient):
            if self.logger.logging:
                team = self.world.team_names[int(SLOT_SIDE[client.slot])]
                self.logger.recv_player(str(team), client.slot % TEAM_SIZE + 1, text)
            cmds, bad = parse_player_commands(text)
            for cmd in cmds:
                if not client.connected:
                    break
                self._player_command(client, cmd)
            if bad:
                self.poller.stats.malformed += 1
                self.send(client, "(error illegal_command_form)")
        elif isinstance(client, CoachClient):
            if client is self.trainer:
                self.logger.recv_trainer(text)
                self.trainer_commands.execute(text, lambda t: self.send(client, t))
            else:
                self.logger.recv_olcoach(str(self.world.team_names[client.side or 0]), text)
                self.online_coaches.execute(client, text)
        elif isinstance(client, MonitorClient):
            self.monitor_hub.execute(client, text)

    def _player_command(self, c: PlayerClient, cmd: Command) -> None:
        slot = c.slot
        name, args = cmd
        if name == "done":  # every player's last word of a synch cycle: first, and allowed off
            c.done = True   # the field too
            return
        w = self.world
        if not w.active[slot]:
            return
        if name == "dash":
            self.commands.dash(slot, args[0], args[1] if len(args) > 1 else 0.0)
        elif name == "dash_legs":
            self.commands.dash_legs(slot, args[0], args[1])
        elif name == "turn":
            self.commands.turn(slot, args[0])
        elif name == "kick":
            self.commands.kick(slot, args[0], args[1])
        elif name == "long_kick":
            pass  # rcssserver 19's Player::long_kick returns at once: parsed, then no effect
        elif name == "tackle":
            self.commands.tackle(slot, args[0], bool(args[1]) if len(args) > 1 else False)
        elif name == "catch":
            self.commands.catch(slot, args[0])
        elif name == "move":
            self._player_move(c, args[0], args[1])
        elif name == "turn_neck":
            self.commands.turn_neck(slot, args[0])
        elif name == "change_view":
            self._change_view(c, args[0], args[1] if len(args) > 1 else None)
        elif name == "change_focus":
            self.commands.change_focus(slot, args[0], args[1])
        elif name == "say":
            if len(args[0]) <= int(self.sp.say_msg_size):
                who = f"(player {w.team_names[int(SLOT_SIDE[slot])]} {slot % TEAM_SIZE + 1})"
                self.logger.player_say(who, args[0])
                if self.sp.send_comms:
                    self.monitor_hub.send_msg_all(1, f"({who} {args[0]})")
            self.sensors.player_say(c, args[0])
        elif name == "sense_body":
            self.sensors.send_sense_body(c)
        elif name == "score":
            side = int(SLOT_SIDE[slot])
            our = int(w.score[side])
            opp = int(w.score[1 - side]) if (side == RIGHT or w.team_names[RIGHT]) else 0
            self.send(c, f"(score {w.time} {our} {opp})")
        elif name == "compression":
            if args[0] <= 9:  # Player::compression: above 9, no reply
                self.send(c, f"(ok compression {args[0]})")
                c.set_compression(args[0])
        elif name == "bye":
            self.disconnect(c)
        elif name == "pointto":
            on, dist, direction = args
            self.commands.pointto(slot, dist if on else None, direction)
        elif name == "attentionto":
            self._attentionto(c, *args)
        elif name == "clang":
            c.clang_min, c.clang_max = args
            self.send(c, f"(ok clang (ver {args[0]} {args[1]}))")
            self.online_coaches.announce_clang(c)
        elif name == "ear":
            self._ear(c, *args)
        elif name == "synch_see":
            self._synch_see(c)
        elif name == "gaussian_see":
            c.gaussian_see = True
            self.send(c, "(ok gaussian_see)")

    def _player_move(self, c: PlayerClient, x: float, y: float) -> None:
        pm = self.world.play_mode
        slot = c.slot
        if pm in ("before_kick_off", "goal_l", "goal_r"):
            size = self.player_types[int(self.world.ptype[slot])].player_size
            if pm == "before_kick_off" and self.sp.forbid_kick_off_offside and x >= -size:
                self.send(c, "(warning moving_to_opponent_field)")
            self.commands.move(slot, x, y)
        elif pm in ("free_kick_l", "free_kick_r") and self.world.ball_catcher == slot:
            if (self.sp.goalie_max_moves < 0
                    or self.world.goalie_moves_since_catch[slot] < self.sp.goalie_max_moves):
                self.commands.move(slot, x, y)
            else:
                self.send(c, "(error too_many_moves)")

    def _change_view(self, c: PlayerClient, width: str, quality: str | None) -> None:
        """rcssserver's Player::change_view: immediate, it shapes the next see."""
        w = self.world
        if c.synch_see and quality == "low":
            return
        interval = {"narrow": 2, "normal": 4, "wide": 8}[width]
        if c.synch_see:
            interval = {"narrow": 1, "normal": 2, "wide": 3}[width]
        if quality == "low":
            interval //= 2
        c.visual_send_interval = interval
        w.view_width[c.slot] = _WIDTH_CODE[width]
        w.view_quality[c.slot] = VIEW_LOW if quality == "low" else VIEW_HIGH
        w.change_view_count[c.slot] += 1
        if quality is None:
            half = self.sensors.visible_angle(c) / 2.0
            w.focus_dir[c.slot] = min(max(w.focus_dir[c.slot], -half), half)

    def _synch_see(self, c: PlayerClient) -> None:
        c.synch_see = True
        self.world.synch_see[c.slot] = True
        c.visual_send_interval = {VIEW_NARROW: 1, VIEW_NORMAL: 2, VIEW_WIDE: 3}[
            int(self.world.view_width[c.slot])]
        self.world.view_quality[c.slot] = VIEW_HIGH
        self.send(c, "(ok synch_see)")

    def _attentionto(self, c: PlayerClient, on: bool, team: str, unum: int) -> None:
        if not on:
            self.commands.attentionto(c.slot, None)
            return
        my_side = int(SLOT_SIDE[c.slot])
        side: int | None
        if team == "our":
            side = my_side
        elif team == "opp":
            side = 1 - my_side
        elif team == "l":
            side = LEFT
        elif team == "r":
            side = RIGHT
        else:
            side = self._side_of_team(team[5:])
        if side is None or not 1 <= unum <= TEAM_SIZE:
            return
        target = slot_of(side, unum)
        if target == c.slot or not self.world.active[target]:
            return
        self.commands.attentionto(c.slot, target)

    def _ear(self, c: PlayerClient, on: bool, team: str, mode: str) -> None:
        my_side = int(SLOT_SIDE[c.slot])
        sides: list[int]
        if team == "our":
            sides = [my_side]
        elif team == "opp":
            sides = [1 - my_side]
        elif team == "l":
            sides = [LEFT]
        elif team == "r":
            sides = [RIGHT]
        elif team.startswith("name:"):
            s = self._side_of_team(team[5:])
            if s is None:
                self.send(c, f"(error no team with name {team[5:]})")
                return
            sides = [s]
        else:
            sides = [LEFT, RIGHT]
        for s in sides:
            if mode in ("", "partial"):
                c.ear_partial[s] = on
            if mode in ("", "complete"):
                c.ear_complete[s] = on

    # ------------------------------------------------------------------ the referee's voice
    def change_play_mode(self, mode: str) -> None:
        """Stadium::changePlayMode: set the mode, tell the referees, set the kick-off side and
        tell everyone (not for goals: the referee announced ``goal_l_N`` itself)."""
        if self.world.play_mode == "before_kick_off" and mode != "before_kick_off" \
                and not self._reseeded:
            # How many draws happen before the first kick-off depends on when each client
            # happened to connect (pre-kick-off cycles run on the wall clock). Restarting the
            # stream here makes a seeded game depend only on what the clients send from then on.
            self.rng = np.random.default_rng([self.seed, 1])
            self._reseeded = True
            # Each player's see count goes on from its connection, as in rcssserver (whose
            # schedule the differential suite compares): a client that wants the same see
            # cycles in every run realigns it itself (a narrow view resets the count).
        self.world.play_mode = mode
        self.referee.play_mode_change(mode)
        if mode in _KICK_OFF_SIDE:
            self.kick_off_side = _KICK_OFF_SIDE[mode]
        if mode == "play_on":
            self.last_playon_start = self.world.time
        if mode not in ("goal_l", "goal_r"):
            self.referee_say(mode)

    def coach_audio(self, coach: CoachClient | None, msg: str) -> None:
        """Stadium::sendCoachAudio: the trainer's ``say`` (as the referee) or an online coach's
        freeform message, to the listeners, the game log and, with send_comms, the monitors."""
        self.sensors.coach_audio(coach, msg)
        side = None if coach is None else coach.side
        who = "referee" if side is None else ("online_coach_left", "online_coach_right")[side]
        self.logger.coach_say(who, msg)
        self.coach_board(who, msg)

    def coach_board(self, who: str, msg: str) -> None:
        """With send_comms, a coach's message on the monitors' board (sendCoachAudio and
        sendCoachStdAudio's last part)."""
        if self.sp.send_comms:
            self.monitor_hub.send_msg_all(MSG_BOARD, coach_board_text(who, msg))

    def referee_say(self, msg: str) -> None:
        """Stadium::sendRefereeAudio: every listener, then the logs."""
        self.sensors.referee_audio(msg)
        self.logger.referee(msg)
        if self.sp.send_comms:
            self.monitor_hub.send_msg_all(1, f"(referee {msg})")

    def kick_off(self) -> None:
        """Stadium::kickOff as the trainer's ``start`` triggers it."""
        sp = self.sp
        if sp.keepaway:  # keepaway has no kick-off: straight to play_on
            self.change_play_mode("play_on")
            return
        t = self.world.time
        half = half_time_cycles(sp)
        normal = half * int(sp.nr_normal_halfs)
        extra = extra_half_time_cycles(sp)
        if not (half <= 0 or (t <= normal and t % half == 0)
                or (t > normal and extra > 0 and (t - normal) % extra == 0)):
            return
        cur, h = t, half
        if t > normal:
            cur, h = t - normal, extra
        left = h <= 0 or (cur // h) % 2 == 0
        if sp.nr_normal_halfs >= 0 and t < normal:
            self.recover_players()
        self.move_ball(0.0, 0.0, 0.0, 0.0)
        if t == 0 and left:
            self.online_coaches.subs.assign_player_types()
        self.change_play_mode("kick_off_l" if left else "kick_off_r")
        self.log("Kick_off_left" if left else "Kick_off_right")

    def recover_players(self) -> None:
        idx = np.flatnonzero(self.world.active)
        if len(idx):
            recover_player(self.world, idx, self.sp, self.player_types)

    def move_ball(self, x: float, y: float, vx: float, vy: float) -> None:
        self.world.ball_catcher = -1
        physics.move_ball(self.world, x, y, vx, vy)

    def move_player(self, slot: int, x: float, y: float, body: float | None,
                    vel: tuple[float, float] | None) -> None:
        physics.move_player(self.world, slot, x, y, body, vel, self.pparams, None, self.rng)

    def substitute(self, slot: int, ptype: int) -> None:
        """Stadium::substitute: a new player type, fully recovered, and everyone told."""
        self.online_coaches.subs.substitute(slot, ptype)

    def ball_pos_info(self) -> str:
        sp = self.sp
        x, y = float(self.world.ball_pos[0]), float(self.world.ball_pos[1])
        bs = float(sp.ball_size)
        gd, pl, pw = GOAL_DEPTH, PITCH_LENGTH, PITCH_WIDTH
        gw = float(sp.goal_width) + GOAL_POST_RADIUS

        def in_area(cx: float, cy: float, sx: float, sy: float) -> bool:
            return cx - sx / 2 <= x <= cx + sx / 2 and cy - sy / 2 <= y <= cy + sy / 2

        if in_area((-pl - gd) * 0.5 - bs, 0.0, gd, gw):
            return "goal_l"
        if in_area((pl + gd) * 0.5 + bs, 0.0, gd, gw):
            return "goal_r"
        if not in_area(0.0, 0.0, pl + bs * 2, pw + bs * 2):
            return "out_of_field"
        return "in_field"

    # ------------------------------------------------------------------ cycle phases
    def end_think_phase(self) -> None:
        """The think phase is over: run its commands now (rcssserver runs each on arrival),
        so what is sent before the next step (a v<18 ``see``) already shows their effects."""
        if not self._commands_applied:
            self.world.events = []
            physics.apply_commands(self.world, self.commands, self.rng, self.pparams,
                                   referee=self.referee)
            self._commands_applied = True

    def new_simulator_step(self) -> None:
        """Stadium::step: execute the think phase's commands and advance the world."""
        cmds = self.commands
        applied = self._commands_applied
        spare = self._spare_commands
        self.commands = Commands.blank() if spare is None else spare.reset()
        self._spare_commands = None
        self._commands_applied = False
        self.online_coaches.new_step()
        physics.step(self.world, cmds, self.rng, self.pparams, referee=self.referee,
                     commands_applied=applied)
        self._spare_commands = cmds  # blanked and reused at the next step (Commands.reset)
        w = self.world
        game = self._game_cycles
        if w.stoppage_time == 0 and w.time > 0 and game > 0 and w.time % game == 0:
            self.online_coaches.award_freeform()
        # Stadium::sendDisp, then checkAutoMode
        self.monitor_hub.send_shows()
        self.logger.write_cycle()
        self.team_starter.after_step()
        self.referee.check_auto_mode(len(self.players))

    def finalize(self, msg: str) -> None:
        """Stadium::finalize: once, say why, close the logs, stop the timer loop."""
        if self._finalized:
            return
        self._finalized = True
        self.team_starter.kill()
        self.log("\n" + msg)
        self.logger.close()
        if self.keepaway_log is not None:
            self.keepaway_log.close()
        self.log(results_text(self, self.logger.start_time))
        for hook in self.finalize_hooks:
            hook(msg)
        self.alive = False

    def send_sense_body(self) -> None:
        self.sensors.send_all_sense_body(self._shuffled_players())

    def send_visuals(self) -> None:
        self.sensors.send_visuals(self.players_by_slot(), synch=False)

    def send_synch_visuals(self) -> None:
        self.sensors.send_visuals(self.players_by_slot(), synch=True)

    def send_coach_messages(self) -> None:
        w = self.world
        ptd = int(self.sp.point_to_duration)
        if self.trainer is not None and self.trainer.eye:
            self.send(self.trainer, coach_vision.see_global_message(w, self.trainer.version, ptd))
        for coach in self.olcoaches:
            if coach is not None and coach.eye:
                self.send(coach, coach_vision.see_global_message(w, coach.version, ptd))

    def players_by_slot(self) -> list[PlayerClient]:
        """The connected players in slot order, kept until one comes or goes (three of a
        cycle's phases walk them). Not to be changed by the caller."""
        hit = self._by_slot
        if hit is None:
            hit = self._by_slot = [self.players[s] for s in sorted(self.players)]
        return hit

    def _shuffled_players(self) -> list[PlayerClient]:
        clients = self.players_by_slot()
        if len(clients) < 2:
            return clients  # a permutation of one draws nothing: the stream is the same
        return [clients[i] for i in self.rng.permutation(len(clients)).tolist()]

    def think_targets(self) -> list[Client]:
        """Who gets ``(think)`` and must answer ``(done)``: every enabled player, and eye-on
        online coaches and trainer."""
        active = self.world.active
        out: list[Client] = [c for c in self.players_by_slot() if active[c.slot]]
        out += [c for c in self.olcoaches if c is not None and c.eye]
        if self.trainer is not None and self.trainer.eye:
            out.append(self.trainer)
        return out
