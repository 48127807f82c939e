"""Hearing: who hears a player's or a coach's say, when, and in which words.

rcssserver's AudioSender* classes, flattened:

* v<8 players hear at once: another player's say if it was within ``audio_cut_dist`` and the
  listener's hear capacity for that team is at least ``hear_decay`` (which hearing then
  consumes); their own say as ``self``; v<7 without quotes, v7 with quotes and a rounded
  direction.
* v>=8 players get everything cached and delivered right after the next sense_body
  (:meth:`AudioModel.new_cycle`): coach messages, then their own, then the players' messages
  one at a time (the attentionto target's first, otherwise at random): in full
  ``(hear T DIR our UNUM "msg")`` / ``(hear T DIR opp "msg")`` while capacity lasts and the ear
  for that side is on "complete", else ``(hear T our UNUM)`` / ``(hear T opp)`` when it is on
  "partial".
* the trainer hears every say when its ear is on (coach mode only), online coaches always;
  both see the sender's name, opponents under their fixed team name.

Capacities recover in the physics step (``updateCapacity``), not here. Referee messages are sent
at once to every listener by the stadium (server.sensors.hub.SensorHub.referee_audio).
"""

from __future__ import annotations

import math
from typing import Any

from protocol.sensor_formats import hear_format, player_names
from server.physics.vecmath import int_cast, rint_int
from server.sensors.see_kernel import deg_to_rad

__all__ = ["AudioModel", "player_hear_text", "coach_hear_name"]

RAD2DEG = 180.0 / math.pi
DEG2RAD = math.pi / 180.0


def _normalize(a: float) -> float:
    if abs(a) > 2 * math.pi:
        a = math.fmod(a, 2 * math.pi)
    if a < -math.pi:
        a += 2 * math.pi
    if a > math.pi:
        a -= 2 * math.pi
    return a


def hear_direction(world: Any, listener: int, sender: int, rounded: bool) -> int:
    """``Rad2IDeg[Round](listener.angleFromBody(sender))``: relative to the body, not the head."""
    dx = float(world.pos[sender, 0] - world.pos[listener, 0])
    dy = float(world.pos[sender, 1] - world.pos[listener, 1])
    th = 0.0 if (dx == 0.0 and dy == 0.0) else math.atan2(dy, dx)
    deg = _normalize(th - deg_to_rad(float(world.body[listener]))) * RAD2DEG
    return rint_int(deg) if rounded else int_cast(deg)


def player_hear_text(time: int, version: float, direction: int, msg: str, sender_unum: int | None,
                     teammate: bool) -> str:
    """A player's say as a player of ``version`` hears it in full."""
    f = hear_format(version)
    if not f.quoted:
        return f"(hear {time} {direction} {msg})"
    if not f.our_opp:
        return f'(hear {time} {direction} "{msg}")'
    if teammate:
        return f'(hear {time} {direction} our {sender_unum} "{msg}")'
    return f'(hear {time} {direction} opp "{msg}")'


def coach_hear_name(coach_side: int | None, version: float) -> str:
    """Name a player hears a coach under: the trainer is ``referee`` before v7, ``coach`` after."""
    if coach_side is None:
        return hear_format(version).trainer_name
    return "online_coach_left" if coach_side == 0 else "online_coach_right"


class AudioModel:
    """Per-listener hearing state of one match; the stadium calls it from its cycle."""

    def __init__(self, sp: Any) -> None:
        self.sp = sp
        # v>=8 listeners: messages waiting for the next new_cycle
        self._coach: dict[int, list[tuple[int | None, str]]] = {}
        self._self: dict[int, list[str]] = {}
        self._players: dict[int, list[tuple[int, str]]] = {}

    # ------------------------------------------------------------------ helpers
    def _listeners(self, st: Any) -> list[Any]:
        ls: list[Any] = [st.players[s] for s in sorted(st.players)]
        if getattr(st, "trainer", None) is not None:
            ls.append(st.trainer)
        ls += [c for c in getattr(st, "olcoaches", []) if c is not None]
        order = st.rng.permutation(len(ls)) if len(ls) > 1 else range(len(ls))
        return [ls[int(i)] for i in order]

    @staticmethod
    def _is_player(c: Any) -> bool:
        return hasattr(c, "slot")

    @staticmethod
    def _ear(c: Any) -> tuple[list[bool], list[bool]]:
        """(complete, partial) per absolute side; rcssserver starts complete on, partial off."""
        return (list(getattr(c, "ear_complete", [True, True])), list(getattr(c, "ear_partial", [False, False])))

    def _can_hear_full(self, w: Any, listener: int, sender: int) -> bool:
        decay = int(self.sp.hear_decay)
        if listener // 11 == sender // 11:
            return int(w.hear_capacity_teammate[listener]) >= decay
        return int(w.hear_capacity_opponent[listener]) >= decay

    def _consume(self, w: Any, listener: int, sender: int) -> None:
        decay = int(self.sp.hear_decay)
        if listener // 11 == sender // 11:
            w.hear_capacity_teammate[listener] -= decay
        else:
            w.hear_capacity_opponent[listener] -= decay

    def _in_range(self, w: Any, listener: int, sender: int) -> bool:
        dx = float(w.pos[sender, 0] - w.pos[listener, 0])
        dy = float(w.pos[sender, 1] - w.pos[listener, 1])
        return dx * dx + dy * dy <= float(self.sp.audio_cut_dist) ** 2

    def _sender_name(self, st: Any, sender: int, version: float, listener_side: int | None) -> str:
        """The sender as coaches hear it: long name before v7, short (with goalie) after."""
        w = st.world
        names = [n or "" for n in w.team_names]
        side = sender // 11
        team = names[side]
        if listener_side is not None and listener_side != side:
            fixed = getattr(self.sp, f"fixed_teamname_{'lr'[side]}", "") or ""
            team = fixed or team
        full, _ = player_names(team, sender % 11 + 1, bool(w.goalie[sender]), version >= 7)
        return full

    # ------------------------------------------------------------------ says
    def player_say(self, st: Any, c: Any, msg: str) -> None:
        """Stadium::sendPlayerAudio: every listener's reaction to player ``c`` saying ``msg``."""
        w = st.world
        s = int(c.slot)
        t = int(w.time)
        for lis in self._listeners(st):
            if self._is_player(lis):
                ls = int(lis.slot)
                if not w.active[ls] or not getattr(lis, "connected", True):
                    continue
                v = float(lis.version)
                fmt = hear_format(v)
                if ls == s:
                    if fmt.our_opp:  # v>=8: cached until the next sense_body
                        self._self.setdefault(ls, []).append(msg)
                    else:
                        q = f'"{msg}"' if fmt.quoted else msg
                        st.send(lis, f"(hear {t} self {q})")
                    continue
                if not self._in_range(w, ls, s):
                    continue
                if fmt.our_opp:
                    complete, partial = self._ear(lis)
                    side = s // 11
                    if not complete[side] and not partial[side]:
                        continue
                    self._players.setdefault(ls, []).append((s, msg))
                elif self._can_hear_full(w, ls, s):
                    d = hear_direction(w, ls, s, rounded=fmt.round_dir)
                    st.send(lis, player_hear_text(t, v, d, msg, None, True))
                    self._consume(w, ls, s)
            elif lis is getattr(st, "trainer", None):
                if getattr(lis, "ear", False) and (self.sp.coach or self.sp.coach_w_referee):
                    v = float(lis.version)
                    name = self._sender_name(st, s, v, None)
                    if v >= 7:
                        st.send(lis, f'(hear {t} {name} "{msg}")')
                    else:
                        st.send(lis, f"(hear {name} {t} {msg})")
            else:  # online coach: hears every player, opponents under their fixed name
                v = float(lis.version)
                name = self._sender_name(st, s, v, lis.side)
                q = f'"{msg}"' if v >= 7 else msg
                st.send(lis, f"(hear {t} {name} {q})")

    def coach_say(self, st: Any, coach: Any, msg: str) -> None:
        """Stadium::sendCoachAudio: the trainer's ``(say msg)`` (``coach`` None or side None)
        or an online coach's freeform message."""
        side = None if coach is None else getattr(coach, "side", None)
        w = st.world
        t = int(w.time)
        for lis in self._listeners(st):
            if self._is_player(lis):
                ls = int(lis.slot)
                if not w.active[ls] or not getattr(lis, "connected", True):
                    continue
                v = float(lis.version)
                if v >= 8:
                    self._coach.setdefault(ls, []).append((side, msg))
                else:
                    name = coach_hear_name(side, v)
                    st.send(lis, f'(hear {t} {name} "{msg}")' if v >= 7 else f"(hear {t} {name} {msg})")
            elif lis is getattr(st, "trainer", None):
                if getattr(lis, "ear", False) and (self.sp.coach or self.sp.coach_w_referee):
                    name = "referee" if side is None else coach_hear_name(side, 7)
                    if float(lis.version) >= 7:
                        st.send(lis, f'(hear {t} {name} "{msg}")')
                    else:
                        st.send(lis, f"(hear {name} {t} {msg})")
            elif side is None:  # online coaches hear the trainer as the referee
                st.send(lis, f"(hear {t} referee {msg})")

    # ------------------------------------------------------------------ delivery
    def new_cycle(self, st: Any) -> None:
        """AudioSenderPlayerv8::newCycle for every v>=8 player, right after sense_body."""
        if not (self._coach or self._self or self._players):
            return  # nobody said anything: the usual cycle
        w = st.world
        t = int(w.time)
        slots = sorted(set(self._coach) | set(self._self) | set(self._players))
        for ls in slots:
            lis = st.players.get(ls)
            coach_msgs = self._coach.pop(ls, [])
            self_msgs = self._self.pop(ls, [])
            player_msgs = self._players.pop(ls, [])
            if lis is None or not w.active[ls] or not getattr(lis, "connected", True):
                continue
            v = float(lis.version)
            for side, msg in coach_msgs:
                st.send(lis, f'(hear {t} {coach_hear_name(side, v)} "{msg}")')
            for msg in self_msgs:
                st.send(lis, f'(hear {t} self "{msg}")')
            complete, partial = self._ear(lis)
            focus = int(w.focus_target[ls]) if hasattr(w, "focus_target") else -1
            while player_msgs:
                idx = [i for i, (s, _) in enumerate(player_msgs) if s == focus]
                pool = idx if idx else list(range(len(player_msgs)))
                pick = pool[0] if len(pool) == 1 else pool[int(st.rng.integers(len(pool)))]
                s, msg = player_msgs.pop(pick)
                side = s // 11
                mate = side == ls // 11
                if self._can_hear_full(w, ls, s):
                    if complete[side]:
                        d = hear_direction(w, ls, s, rounded=False)
                        st.send(lis, player_hear_text(t, v, d, msg, s % 11 + 1, mate))
                        self._consume(w, ls, s)
                elif partial[side]:
                    st.send(lis, f"(hear {t} our {s % 11 + 1})" if mate else f"(hear {t} opp)")

    def forget(self, slot: int) -> None:
        """Drop what a disconnecting player had not heard yet."""
        for d in (self._coach, self._self, self._players):
            d.pop(slot, None)
