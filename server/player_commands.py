"""A player's commands: what each one of a player's datagram asks for.

Part of :class:`server.stadium.Stadium` (a mixin, so that the stadium module stays the match's
cycle): rcssserver's Player command handlers. A body command only fills the player's row of
the cycle's :class:`server.physics.commands.Commands` (the step executes it); the others act
at once. Every method works on the stadium's own state through ``self``, and only on the
sending player's own slot.
"""

from __future__ import annotations

from server.net.clients import PlayerClient
from server.net.player_parser import Command
from server.physics.world import (
    LEFT,
    RIGHT,
    SLOT_SIDE,
    TEAM_SIZE,
    VIEW_HIGH,
    VIEW_LOW,
    VIEW_NARROW,
    VIEW_NORMAL,
    VIEW_WIDE,
    slot_of,
)

_WIDTH_CODE = {"narrow": VIEW_NARROW, "normal": VIEW_NORMAL, "wide": VIEW_WIDE}


class PlayerCommands:
    """The handlers of a player's commands (see the module's docstring)."""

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
