"""The trainer's (offline coach's) commands, as rcssserver's ``Coach::parse_command`` reads them.

Only the trainer port moves objects and changes play modes. Each datagram holds one command,
read with sscanf-like rules: the head word is ``%127[-0-9a-zA-Z.+*/?<>_]``, and the replies are
rcssserver's, including its quirks (``(ok recover)`` and ``(ok team_names ...)`` end with the
newline ``std::endl`` puts there; ``move`` answers ``(error illegal_object_form)`` for a bad
object and still ``(ok move)`` for a player that does not exist).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import TYPE_CHECKING

from server.net.compression import scanf_level
from server.net.init_parser import c_int, scan_double, scan_say_message
from server.physics.world import LEFT, RIGHT, TEAM_SIZE, slot_of
from server.sensors import coach_vision

if TYPE_CHECKING:  # pragma: no cover
    from server.stadium import Stadium

__all__ = ["TrainerCommands"]

_HEAD = re.compile(r"[ \t\n\r\v\f]*\([ \t\n\r\v\f]*([-0-9a-zA-Z.+*/?<>_]{1,127})")
_WORD = r"[-0-9a-zA-Z.+*/?<>_]{1,127}"


def _scan_args(text: str, start: int, n: int) -> tuple[list[float], int]:
    """Up to ``n`` ``%lf`` values from ``start``; stops at the first that does not scan."""
    vals: list[float] = []
    i = start
    for _ in range(n):
        got = scan_double(text, i)
        if got is None:
            break
        vals.append(got[0])
        i = got[1]
    return vals, i


class TrainerCommands:
    """Executes trainer datagrams against a stadium."""

    def __init__(self, stadium: Stadium) -> None:
        self.st = stadium

    def execute(self, text: str, reply: Callable[[str], None]) -> None:
        if text == "(done)":  # a synch trainer's every cycle: skip the head match and the names
            if self.st.trainer is not None:
                self.st.trainer.done = True
            return
        m = _HEAD.match(text)
        if not m:
            reply("(error illegal_command_form)")
            return
        com = m.group(1)
        st = self.st
        if com == "start":
            st.kick_off()
            reply("(ok start)")
        elif com == "change_mode":
            # sscanf " ( change_mode %127[...] ) ": the mode counts, the ")" need not be there
            mm = re.match(r"\s*\(\s*change_mode\s+(" + _WORD + r")", text)
            if not mm:
                reply("(error illegal_command_form)")
                return
            mode = mm.group(1)
            from server.physics.modes import PLAY_MODES

            if mode not in PLAY_MODES or mode == "":
                reply("(error illegal_mode)")
                return
            st.change_play_mode(mode)
            reply("(ok change_mode)")
        elif com == "move":
            self._move(text, reply)
        elif com == "look":
            if st.trainer is not None:
                reply(coach_vision.look_message(st.world, st.trainer.version,
                                                int(st.sp.point_to_duration)))
        elif com == "team_names":
            out = "(ok team_names"
            for side, ch in ((LEFT, "l"), (RIGHT, "r")):
                name = st.world.team_names[side]
                if name:
                    out += f" (team {ch} {name})"
            reply(out + ")\n")
        elif com == "recover":
            st.recover_players()
            reply("(ok recover)\n")
        elif com == "check_ball":
            reply(f"(ok check_ball {st.world.time} {st.ball_pos_info()})\0")
        elif com == "say":
            msg = scan_say_message(text, int(st.sp.say_coach_msg_size))  # freeformMsgSize()
            if msg is None:
                reply("(error illegal_command_form)")
                return
            st.coach_audio(None, msg)
            reply("(ok say)")
        elif com in ("ear", "eye"):
            mm = re.match(r"\s*\(\s*" + com + r"\s+([^ ()]{1,15})\s*\)", text)
            if not mm:
                reply("(error illegal_command_form)")
                return
            mode = mm.group(1)
            if mode not in ("on", "off"):
                reply("(error illegal_command_form)")
                return
            if st.trainer is not None:
                setattr(st.trainer, com, mode == "on")
            reply(f"(ok {com} {mode})")
        elif com == "change_player_type":
            mm = re.match(r"\s*\(\s*change_player_type\s+(\S{1,127})\s+([+-]?\d+)\s+([+-]?\d+)",
                          text)
            if not mm:
                reply("(error illegal_command_form)")
                return
            self._change_player_type(mm.group(1), c_int(mm.group(2)), c_int(mm.group(3)), reply)
        elif com == "done":
            if st.trainer is not None:
                st.trainer.done = True
        elif com == "compression":
            level = scanf_level(text)  # Coach::parse_command, Coach::compression
            if level is None or level > 9:
                reply("(error illegal_command_form)")
                return
            reply(f"(ok compression {level})")
            if st.trainer is not None:  # (without an init there is no client to switch)
                st.trainer.set_compression(level)
        else:
            reply("(error unknown_command)")

    def _move(self, text: str, reply: Callable[[str], None]) -> None:
        st = self.st
        mm = re.match(r"\s*\(\s*move\s*\(([^)]{1,127})\)", text)
        if not mm:
            reply("(error illegal_object_form)")
            return
        obj = "(" + mm.group(1) + ")"
        vals, _ = _scan_args(text, mm.end(), 5)
        n = 1 + len(vals)
        if n < 3 or any(math.isnan(v) for v in vals):
            reply("(error illegal_object_form)")
            return
        x, y = vals[0], vals[1]
        if obj == "(ball)":
            if n in (3, 4):
                st.move_ball(x, y, 0.0, 0.0)
            elif n == 6:
                st.move_ball(x, y, vals[3], vals[4])
            else:
                reply("(error illegal_command_form)")
                return
        else:
            pm = re.match(r"\(player (\S{1,127}) ([+-]?\d+)\)", obj)
            if not pm or not 1 <= c_int(pm.group(2)) <= TEAM_SIZE:
                reply("(error illegal_object_form)")
                return
            team, unum = pm.group(1), c_int(pm.group(2))
            side = st._side_of_team(team)
            if n == 5:
                reply("(error illegal_command_form)")
                return
            if side is not None:
                slot = slot_of(side, unum)
                if st.world.active[slot]:
                    ang = None
                    if n >= 4:
                        ang = min(max(vals[2], float(st.sp.minmoment)), float(st.sp.maxmoment))
                    vel = (vals[3], vals[4]) if n == 6 else None
                    st.move_player(slot, x, y, ang, vel)
        reply("(ok move)")

    def _change_player_type(self, team: str, unum: int, ptype: int,
                            reply: Callable[[str], None]) -> None:
        st = self.st
        side = st._side_of_team(team)
        if side is None:
            reply("(warning no_team_found)")
            return
        if not 0 <= ptype < int(st.pp.player_types):
            reply("(error out_of_range_player_type)")
            return
        if not 1 <= unum <= st.team_size[side]:
            reply("(warning no_such_player)")
            return
        slot = slot_of(side, unum)
        st.substitute(slot, ptype)
        reply(f"(ok change_player_type {team} {unum} {ptype})")
