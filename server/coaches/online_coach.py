"""The online coaches' commands and the substitution rules (rcssserver's OnlineCoach, Team and
Stadium::substitute / assignPlayerTypes / broadcastSubstitution).

``OnlineCoaches.execute(coach, text)`` runs one datagram of an online coach: look, eye,
team_names, check_ball, say, change_player_type(s), team_graphic, compression, bye, done.
``(change_player_type U goalie)`` makes a field player the goalie of a team that has none.
``say`` from a v7+ coach is a CLang message, parsed by rcssserver's grammar
(:mod:`protocol.clang`; anything it refuses gets ``(error could_not_parse_say)``). freeform is
held to the freeform windows (freeform_wait_period and freeform_send_period in play_on,
say_coach_cnt_max messages, more each full game); info, advice, define, meta, rule and del, in
play_on only, to their clang_*_win counts per clang_win_size cycles. Accepted messages wait in
a queue and go out to the coach's own players after clang_mess_delay cycles in play_on (at once
otherwise), every due one in the same cycle (rcssserver's loop over clang_mess_per_cycle counts
up), as ``(hear T online_coach_left MSG)`` with MSG as rcssserver prints the parsed message
(that is what players get there, not the coach's text); a player whose ``(clang (ver MIN
MAX))`` range does not cover the message's version range hears ``(unsupported_clang)``.

Substitutions keep rcssserver's per-team counts: at most pt_max players of a type (type 0 free
with allow_mult_default_type), subs_max substitutions after the first kick-off, none in play_on;
at the first kick-off the unsubstituted players are given types so that no type is used more
than pt_max times (Team::assignPlayerTypes), and everyone hears ``(change_player_type U T)``
(team-mates) or ``(change_player_type U)`` (opponents).
"""

from __future__ import annotations

import re
from collections import deque
from typing import TYPE_CHECKING, Any

from protocol import clang
from server.coaches.team_graphic import parse_command, parse_xpm
from server.net.compression import scanf_level
from server.net.init_parser import c_int, scan_say_message
from server.physics.world import DISCARD, GOALIE, LEFT, RIGHT, SLOT_SIDE, STAND, TEAM_SIZE, slot_of
from server.referee.geometry import extra_half_time_cycles, half_time_cycles
from server.sensors import coach_vision

if TYPE_CHECKING:  # pragma: no cover
    from server.net.clients import CoachClient, PlayerClient
    from server.stadium import Stadium

__all__ = ["OnlineCoaches", "Substitutions"]

_HEAD = re.compile(r"\s*\(\s*([-0-9a-zA-Z.+*/?<>_]{1,127})")
_CLANG_TYPES = ("freeform", "info", "advice", "define", "meta", "rule", "del")
_SIDE_NAME = ("online_coach_left", "online_coach_right")


def _game_length(sp: Any) -> int:
    return (half_time_cycles(sp) * int(sp.nr_normal_halfs)
            + extra_half_time_cycles(sp) * int(sp.nr_extra_halfs))


class Substitutions:
    """Per-team player-type bookkeeping (Team::M_ptype_count, M_ptype_used_count,
    M_subs_count) and Stadium::substitute with its announcements."""

    def __init__(self, stadium: Stadium) -> None:
        self.st = stadium
        self.substituted = [False] * (2 * TEAM_SIZE)
        self.used: list[dict[int, int]] = [{}, {}]
        self.subs_count = [0, 0]

    def _slots(self, side: int) -> list[int]:
        return [slot_of(side, u) for u in range(1, self.st.team_size[side] + 1)]

    def count(self, side: int, ptype: int) -> int:
        """Players of ``side`` on the field with substituted type ``ptype`` (-1: not substituted)."""
        w = self.st.world
        return sum(1 for s in self._slots(side)
                   if (int(w.ptype[s]) if self.substituted[s] else -1) == ptype)

    def used_count(self, side: int, ptype: int) -> int:
        return self.used[side].get(ptype, 0)

    def substitute(self, slot: int, ptype: int) -> None:
        """Team::substitute + Player::substitute + Stadium::broadcastSubstitution."""
        st = self.st
        w = st.world
        side = int(SLOT_SIDE[slot])
        w.ptype[slot] = ptype
        from server.physics.world import recover_player

        recover_player(w, slot, st.sp, st.player_types)
        w.state[slot] &= STAND | GOALIE | DISCARD
        w.card[slot] = 0
        self.substituted[slot] = True
        if w.time > 0:
            self.subs_count[side] += 1
            self.used[side][ptype] = self.used[side].get(ptype, 0) + 1
        self.broadcast(side, slot % TEAM_SIZE + 1, ptype)

    def broadcast(self, side: int, unum: int, ptype: int) -> None:
        st = self.st
        allies = f"(change_player_type {unum} {ptype})"
        enemies = f"(change_player_type {unum})"
        for s in sorted(st.players):
            c = st.players[s]
            if not st.world.active[s] or c.version < 7.0:
                continue
            st.send(c, allies if int(SLOT_SIDE[s]) == side else enemies)
        for cs in (RIGHT, LEFT):
            coach = st.olcoaches[cs]
            if coach is not None and coach.version >= 7.0:
                st.send(coach, allies if cs == side else enemies)
        text = f"(change_player_type {'l' if side == LEFT else 'r'} {unum} {ptype})"
        st.monitor_hub.send_msg_all(1, text)
        st.logger.substitution(text)

    def assign_player_types(self) -> None:
        """Team::assignPlayerTypes at the first kick-off, for both teams (goalie first)."""
        st = self.st
        pp = st.pp
        if pp.allow_mult_default_type or (int(st.sp.nr_normal_halfs) == 0
                                          and int(st.sp.nr_extra_halfs) == 0):
            return
        w = st.world
        for side in (LEFT, RIGHT):
            if st.world.team_names[side] is None:
                continue
            slots = self._slots(side)
            used: dict[int, int] = {}
            for s in slots:
                t = int(w.ptype[s]) if self.substituted[s] else -1
                used[t] = used.get(t, 0) + 1
            order = [s for s in slots if w.goalie[s]] + [s for s in slots if not w.goalie[s]]
            for s in order:
                old = int(w.ptype[s]) if self.substituted[s] else -1
                if old >= 0 and used.get(old, 0) <= int(pp.pt_max):
                    continue
                for t in range(int(pp.player_types)):
                    if used.get(t, 0) >= int(pp.pt_max):
                        continue
                    used[t] = used.get(t, 0) + 1
                    used[old] = used.get(old, 0) - 1
                    if int(w.ptype[s]) != t:
                        st.log(f"rcssserver changes (player {w.team_names[side]} "
                               f"{s % TEAM_SIZE + 1}) to type {t}")
                        self.substitute(s, t)
                    break
            self.used[side] = {t: n for t, n in used.items() if t >= 0}


class _Windows:
    """One coach's message allowances (OnlineCoach's M_*_messages_left and freeform counts)."""

    def __init__(self, sp: Any) -> None:
        self.freeform_said = 0
        self.freeform_allowed = int(sp.say_coach_cnt_max)
        self.left = {k: -1 for k in _CLANG_TYPES[1:]}
        self.update_time = -1
        self.queue: deque[tuple[int, clang.Message]] = deque()


class OnlineCoaches:
    """Both online coaches' commands, message windows and queues; see the module docstring."""

    def __init__(self, stadium: Stadium) -> None:
        self.st = stadium
        self.windows = [_Windows(stadium.sp), _Windows(stadium.sp)]
        self.subs = Substitutions(stadium)

    # -------------------------------------------------------------- connection
    def connected(self, coach: CoachClient) -> None:
        """After the init messages: changed players (v7+) and players' clang versions (v8+)."""
        st = self.st
        side = int(coach.side or 0)
        self.windows[side] = _Windows(st.sp)
        if coach.version >= 7.0:
            for s in range(2 * TEAM_SIZE):
                t = int(st.world.ptype[s])
                if t == 0 or not st.world.active[s]:
                    continue
                unum = s % TEAM_SIZE + 1
                st.send(coach, f"(change_player_type {unum} {t})" if int(SLOT_SIDE[s]) == side
                        else f"(change_player_type {unum})")
        if coach.version >= 8.0:
            for s in sorted(st.players):
                c = st.players[s]
                if int(SLOT_SIDE[s]) == side and (c.clang_min or c.clang_max):
                    self.announce_clang(c)

    def announce_clang(self, player: PlayerClient) -> None:
        """Player::clang: tell the player's online coach (v8+) ``(clang (ver (p "T" U) MIN MAX))``."""
        st = self.st
        s = player.slot
        side = int(SLOT_SIDE[s])
        coach = st.olcoaches[side]
        if coach is None or coach.version < 8.0:
            return
        goalie = " goalie" if st.world.goalie[s] else ""
        name = f'(p "{st.world.team_names[side]}" {s % TEAM_SIZE + 1}{goalie})'
        st.send(coach, f"(clang (ver {name} {player.clang_min} {player.clang_max}))")

    # -------------------------------------------------------------- per cycle
    def new_step(self) -> None:
        """Stadium::step: message queues, clang windows, and the freeform award per game."""
        st = self.st
        w = st.world
        for side in (LEFT, RIGHT):
            win = self.windows[side]
            if win.queue:
                self._flush_queue(side)
            if win.update_time < 0 or w.time - win.update_time >= int(st.sp.clang_win_size):
                sp = st.sp
                win.left = {"define": int(sp.clang_define_win), "meta": int(sp.clang_meta_win),
                            "advice": int(sp.clang_advice_win), "info": int(sp.clang_info_win),
                            "del": int(sp.clang_del_win), "rule": int(sp.clang_rule_win)}
                win.update_time = w.time

    def award_freeform(self) -> None:
        """OnlineCoach::awardFreeformMessageCount, every full game's cycles."""
        for win in self.windows:
            if win.freeform_allowed > 0:
                win.freeform_allowed += int(self.st.sp.say_coach_cnt_max)

    def _flush_queue(self, side: int) -> None:
        st = self.st
        w = st.world
        win = self.windows[side]
        n = int(st.sp.clang_mess_per_cycle)
        while n > 0 and win.queue:
            t_recv, msg = win.queue[0]
            if w.play_mode != "play_on" or w.time - t_recv >= int(st.sp.clang_mess_delay):
                win.queue.popleft()
                self._deliver(side, msg, t_recv)
                n += 1  # rcssserver's loop counts up: every due message goes out
            else:
                break

    def _deliver(self, side: int, msg: clang.Message, t_recv: int) -> None:
        """Stadium::sendCoachStdAudio to the coach's own players (the message as rcssserver
        prints it, or ``(unsupported_clang)`` by the player's clang range), and the game log
        (with the time the coach said it)."""
        st = self.st
        t = st.world.time
        name = _SIDE_NAME[side]
        for s in sorted(st.players):
            c = st.players[s]
            if int(SLOT_SIDE[s]) != side or not st.world.active[s]:
                continue
            heard = (msg.text if clang.supported(msg.min_ver, msg.max_ver, c.clang_min,
                                                  c.clang_max) else "(unsupported_clang)")
            st.send(c, f"(hear {t} {name} {heard})")
        st.logger.coach_say(name, f"{t_recv} {msg.text}")
        st.coach_board(name, f"{t_recv} {msg.text}")

    # -------------------------------------------------------------- commands
    def execute(self, coach: CoachClient, text: str) -> None:
        """OnlineCoach::parse_command."""
        st = self.st
        m = _HEAD.match(text)
        if not m:
            st.send(coach, "(error illegal_command_form)")
            return
        com = m.group(1)
        side = int(coach.side or 0)
        w = st.world
        if com == "check_ball":
            st.send(coach, f"(ok check_ball {w.time} {st.ball_pos_info()})")
        elif com == "look":
            st.send(coach, coach_vision.look_message(w, coach.version,
                                                     int(st.sp.point_to_duration)))
        elif com == "team_names":
            out = "(ok team_names"
            for s, ch in ((LEFT, "l"), (RIGHT, "r")):
                if w.team_names[s]:
                    out += f" (team {ch} {w.team_names[s]})"
            st.send(coach, out + ")\n")  # std::endl, as for the trainer
        elif com == "say":
            self._say(coach, side, text)
        elif com == "bye":
            st.disconnect(coach)
        elif com == "eye":
            mm = re.match(r"\s*\(\s*eye\s+([^ ()]{1,15})\s*\)", text)
            if not mm:
                st.send(coach, "(error illegal_command_form)")
            elif mm.group(1) in ("on", "off"):
                coach.eye = mm.group(1) == "on"
                st.send(coach, f"(ok eye {mm.group(1)})")
            else:
                st.send(coach, "(error illegal_mode)")
        elif com == "change_player_type":
            mm = re.match(r"\s*\(\s*change_player_type\s+([-+]?\d+)\s+([-+]?\d+)\s*\)", text)
            mg = re.match(r"\s*\(\s*change_player_type\s+([-+]?\d+)\s+(goalie[^ ()]*)\s*\)", text)
            if mm:
                self.change_player_type(coach, c_int(mm.group(1)), c_int(mm.group(2)))
            elif mg:
                self.change_player_type_goalie(coach, c_int(mg.group(1)))
            else:
                st.send(coach, "(error illegal_command_form)")
        # rcssserver 19 has OnlineCoach::change_player_types but its parser never calls it:
        # ``(change_player_types ...)`` is an unknown command there, and so it is here.
        elif com == "done":
            coach.done = True
        elif com == "compression":
            level = scanf_level(text)  # OnlineCoach::parseMsg, Coach::compression
            if level is None or level > 9:
                st.send(coach, "(error illegal_command_form)")
            else:
                st.send(coach, f"(ok compression {level})")
                coach.set_compression(level)
        elif com == "team_graphic":
            self.team_graphic(coach, side, text)
        elif com == "ear":
            mm = re.match(r"\s*\(\s*ear\s+(on|off)\s*\)", text)
            if mm:
                coach.ear = mm.group(1) == "on"
                st.send(coach, f"(ok ear {mm.group(1)})")
            else:
                st.send(coach, "(error illegal_command_form)")
        else:
            st.send(coach, "(error unknown_command)")

    # -------------------------------------------------------------- say
    def can_send_freeform(self) -> bool:
        st = self.st
        if st.world.play_mode != "play_on":
            return True
        period = st.world.time - st.last_playon_start
        wait = int(st.sp.freeform_wait_period)
        if period > wait:
            return period % wait < int(st.sp.freeform_send_period)
        return False

    def _say(self, coach: CoachClient, side: int, text: str) -> None:
        st = self.st
        win = self.windows[side]
        if coach.version < 7.0:
            if st.world.play_mode == "play_on":
                st.send(coach, "(warning cannot_say_while_playon)")
            elif win.freeform_said < win.freeform_allowed or win.freeform_allowed < 0:
                msg = scan_say_message(text, int(st.sp.say_coach_msg_size))
                if msg is None:
                    st.send(coach, "(error illegal_command_form)")
                    return
                st.coach_audio(coach, msg)
                st.send(coach, "(ok say)")
            else:
                st.send(coach, "(error said_too_many_messages)")
            return
        msg = clang.parse(text, int(st.sp.say_coach_msg_size))
        if msg is None:
            st.send(coach, "(error could_not_parse_say)")
            return
        kind = msg.kind
        queue = False
        if kind == "unsupported":
            return  # rcssserver's switch has no case for it: no answer, nothing queued
        if kind == "freeform":
            if not self.can_send_freeform():
                st.send(coach, "(error cannot_say_freeform_while_playon)")
            elif win.freeform_said < win.freeform_allowed or win.freeform_allowed < 0:
                queue = True
                win.freeform_said += 1
            else:
                st.send(coach, "(error said_too_many_freeform_messages)")
        elif st.world.play_mode != "play_on":
            queue = True
        elif win.left[kind] > 0:
            win.left[kind] -= 1
            queue = True
        else:
            st.send(coach, f"(error said_too_many_{kind}_messages)")
        if queue:
            win.queue.append((st.world.time, msg))
            st.send(coach, "(ok say)")

    # -------------------------------------------------------------- substitutions
    def _time_left(self) -> bool:
        sp = self.st.sp
        return int(sp.half_time) < 0 or self.st.world.time < _game_length(sp)

    def change_player_type(self, coach: CoachClient, unum: int, ptype: int) -> None:
        st = self.st
        pp = st.pp
        side = int(coach.side or 0)
        subs = self.subs
        if st.world.play_mode == "play_on":
            st.send(coach, "(warning cannot_sub_while_playon)")
            return
        if not self._time_left():
            st.send(coach, "(warning cannot_sub_while_penalty_shootouts)")
            return
        if subs.subs_count[side] >= int(pp.subs_max):
            st.send(coach, "(warning no_subs_left)")
            return
        if not 0 <= ptype < int(pp.player_types):
            st.send(coach, "(error out_of_range_player_type)")
            return
        free_default = ptype == 0 and bool(pp.allow_mult_default_type)
        if subs.used_count(side, ptype) > 0 and not free_default \
                and subs.used_count(side, ptype) >= int(pp.pt_max):
            st.send(coach, "(warning no_left_of_that_type)")
            return
        if not 1 <= unum <= st.team_size[side]:
            st.send(coach, "(warning no_such_player)")
            return
        slot = slot_of(side, unum)
        if not free_default and subs.count(side, ptype) >= int(pp.pt_max):
            if not (subs.substituted[slot] and int(st.world.ptype[slot]) == ptype):
                st.send(coach, "(warning max_of_that_type_on_field)")
                return
        subs.substitute(slot, ptype)
        st.send(coach, f"(ok change_player_type {unum} {ptype})")

    def change_player_type_goalie(self, coach: CoachClient, unum: int) -> None:
        """``(change_player_type U goalie)``: a field player becomes the team's goalie when the
        team has none (OnlineCoach::change_player_type_goalie)."""
        st = self.st
        w = st.world
        side = int(coach.side or 0)
        pm = w.play_mode
        if pm == "play_on":
            st.send(coach, "(warning cannot_change_goalie_while_playon)")
            return
        if pm.startswith(("penalty_ready", "penalty_taken")):
            st.send(coach, "(warning cannot_change_goalie_while_penalty_taken)")
            return
        target = None
        for u in range(1, st.team_size[side] + 1):
            s = slot_of(side, u)
            if not w.active[s]:
                continue
            if w.goalie[s]:
                st.send(coach, "(error goalie_already_exists)")
                return
            if u == unum:
                target = s
        if target is None:
            st.send(coach, "(warning no_such_player)")
            return
        w.goalie[target] = True
        w.state[target] |= GOALIE
        msg = f"(change_player_type {'l' if side == LEFT else 'r'} {unum} goalie)"
        for s in sorted(st.players):
            if w.active[s] and st.players[s].version >= 16.0:
                st.send(st.players[s], msg)
        for c in st.olcoaches:
            if c is not None and c.version >= 16.0:
                st.send(c, msg)
        st.monitor_hub.send_msg_all(1, msg)
        st.logger.substitution(msg)
        st.send(coach, f"(ok change_player_type {unum} goalie)")

    def team_graphic(self, coach: CoachClient, side: int, text: str) -> None:
        """OnlineCoach::team_graphic: one 8x8 tile, stored, logged and trickled to monitors."""
        st = self.st
        if st.world.play_mode != "before_kick_off":
            st.send(coach, "(warning only_before_kick_off)")
            return
        at = parse_command(text)
        if at is None:
            st.send(coach, "(error illegal_command_form)")
            return
        x, y = at
        if x >= 32 or y >= 8:
            st.send(coach, "(warning invalid_tile_location)")
        xpm = parse_xpm(text)
        if xpm is None:
            st.send(coach, "(error invalid_xpm_data)")
            return
        rows, width, height, _ = xpm
        if width != 8 or height != 8:
            st.send(coach, "(warning invalid_tile_size)")
            return
        st.team_graphics.add(side, x, y, rows)
        st.logger.team_graphic(side, x, y, rows)
        st.send(coach, f"(ok team_graphic {x} {y})")
