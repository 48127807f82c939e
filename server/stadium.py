"""The stadium: one match's world, its clients, and the phases of rcssserver's cycle.

The stadium owns the world arrays, the seeded generator and every client socket. It does no
timing of its own: :mod:`server.timer` calls its phases (``recv``, ``new_simulator_step``,
``send_sense_body``, ``send_visuals``, ``send_synch_visuals``, ``send_coach_messages``,
``send_think``) on rcssserver's schedule. Datagrams are handled as they are read in ``recv``:
player datagrams become entries of :class:`server.physics.commands.Commands` that the next step
executes; trainer datagrams act at once, as in rcssserver.

Two parts of the class live in modules of their own, as mixins that work on the stadium's
state through ``self``: who may come in and go (:mod:`server.admission`: the init ports, a
player's reconnection, a client that leaves) and what a player's commands do
(:mod:`server.player_commands`). This module keeps the match's cycle.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable
from typing import Any

import numpy as np

from protocol.numfmt import datagram
from protocol.player_types import generate as generate_player_types
from server import intake
from server.admission import (
    READ_OLCOACH_PORT,
    READ_PLAYER_PORT,
    READ_TRAINER_PORT,
    Admission,
    _decode,
)
from server.coaches.online_coach import OnlineCoaches
from server.coaches.team_graphic import TeamGraphics
from server.coaches.team_start import TeamStarter
from server.coaches.trainer import TrainerCommands
from server.logs.gamelog import GameLogger
from server.logs.keepaway_log import KeepawayLog
from server.logs.monitor import MSG_BOARD, MonitorHub, coach_board_text
from server.logs.results import results_text
from server.net.clients import Client, CoachClient, MonitorClient, PlayerClient
from server.net.netio import Addr, Poller
from server.net.player_parser import parse_player_commands
from server.physics import step as physics
from server.physics.commands import Commands
from server.physics.draws import permuted
from server.physics.modes import PLAY_MODES
from server.physics.params_view import ensure_params
from server.physics.world import (
    GOAL_DEPTH,
    GOAL_POST_RADIUS,
    LEFT,
    PITCH_LENGTH,
    PITCH_WIDTH,
    RIGHT,
    SLOT_SIDE,
    TEAM_SIZE,
    new_world,
    recover_player,
)
from server.player_commands import PlayerCommands
from server.referee.geometry import extra_half_time_cycles, half_time_cycles
from server.referee.referee import Referee
from server.sensors import coach_vision
from server.sensors.hub import SensorHub

__all__ = ["Stadium", "PLAY_MODES"]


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






class Stadium(Admission, PlayerCommands):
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
            c = self.commands  # the plain datagrams in one compiled call (server.intake)
            done = intake.take(np.frombuffer(data, dtype=np.uint8), len(text), self.world.active,
                               client.slot, c.kind, c.arg1, c.arg2, c.foul, c.leg_kind,
                               c.leg_power, c.leg_dir, c.turn_neck_moment) \
                if client.connected else -1
            if done >= 0:
                if done:
                    client.done = True
                return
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
        return [clients[i] for i in permuted(self.rng, len(clients))]

    def think_targets(self) -> list[Client]:
        """Who gets ``(think)`` and must answer ``(done)``: every enabled player, and eye-on
        online coaches and trainer."""
        active = self.world.active
        out: list[Client] = [c for c in self.players_by_slot() if active[c.slot]]
        out += [c for c in self.olcoaches if c is not None and c.eye]
        if self.trainer is not None and self.trainer.eye:
            out.append(self.trainer)
        return out
