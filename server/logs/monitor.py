"""Monitors on ``server::port``: ``(dispinit)`` / ``(dispinit version N)``, a ``show`` each cycle,
``msg`` boards, and the monitor's commands (rcssserver's Monitor, DispSenderMonitorV1..V3 and
SerializerMonitorStdv1..v5).

Versions 3, 4 and 5 are text: the parameter messages (every parameter, as for a client of
version 999) then each cycle ``(show T (pm N) (tm L R SL SR) ((b) x y vx vy) ((l 1) ...) ...)``;
v4 adds the stamina capacity, v5 the focus point ``(fp d a)`` and the change_focus count.  The
game log writes the same player records without ``pm``/``tm`` (:func:`show_body`).  Versions 1
and 2 are rcssserver's binary ``dispinfo_t`` / ``dispinfo_t2`` (show and msg only; the binary
parameter blocks of v2 are not sent).

rcssserver caches one show text per cycle in a static shared by every text version, so all its
v3-v5 monitors receive whichever format was built first; we build each version's own format.
"""

from __future__ import annotations

import math
import random
import re
import struct
from typing import TYPE_CHECKING, Any

import numpy as np

from protocol.init_messages import player_param_message, player_type_message, server_param_message
from protocol.numfmt import datagram, fmt
from server.coaches.team_graphic import tile_text
from server.logs.monitor_json import (
    msg_document,
    param_documents,
    show_document,
    team_graphic_document,
)
from server.logs.show_table import (
    ACTIVE,
    ARM,
    ARM_ON,
    BODY,
    CAPACITY,
    COUNTS,
    EFFORT,
    FA,
    FD,
    HIGH,
    NECK,
    POS,
    PTYPE,
    RECOVERY,
    STAMINA,
    STATE,
    SYNCH,
    TARGET,
    VEL,
    WIDTH,
    show_table,
)
from server.net.compression import scanf_level
from server.net.init_parser import c_int
from server.physics.world import LEFT, NUM_SLOTS, SLOT_SIDE, SLOT_UNUM, slot_of

if TYPE_CHECKING:  # pragma: no cover
    from server.net.clients import MonitorClient
    from server.stadium import Stadium

__all__ = ["MonitorHub", "show_body", "param_messages", "PLAY_MODE_ID", "MSG_BOARD", "LOG_BOARD"]

MSG_BOARD = 1
MAX_DISPLAY = 2048  # max_message_length_for_display
_COACH_MSG = MAX_DISPLAY - 38  # "(%s %.Ns)" with N = max_message_length_for_display - (MaxMesg - MaxCoachMesg)


def coach_board_text(who: str, msg: str) -> str:
    """Stadium::sendCoachAudio / sendCoachStdAudio's line for the board and the game log:
    ``(WHO MSG)``, the message cut at 2,010 characters and the whole at 2,047 (snprintf)."""
    return f"({who} {msg[:_COACH_MSG]})"[:MAX_DISPLAY - 1]
LOG_BOARD = 2
SHOWINFO_SCALE = 16.0
SHOWINFO_SCALE2 = 65536.0
_SIDE = ("l", "r")


def _play_mode_ids() -> dict[str, int]:
    from server.physics.modes import PLAY_MODES

    return {m: i for i, m in enumerate(PLAY_MODES)}


PLAY_MODE_ID: dict[str, int] = {}


def _q(v: float, prec: float = 0.0001) -> str:
    """rcssserver's Quantize(v, prec) printed by an ostream (6 significant digits)."""
    return fmt(float(round(v / prec) * prec)) if v == v else fmt(v)


def _hex_state(s: int) -> str:
    """``std::hex << std::showbase``: 0x9, but 0 for zero."""
    return f"{s:#x}" if s else "0"


def _visible_angle(sp: Any, width: int, synch: bool) -> float:
    base = float(sp.visible_angle)
    if synch:
        return base * ((2.0, 4.0, 6.0)[width] / 3.0)
    return base * (0.5, 1.0, 2.0)[width]


def param_messages(sp: Any, pp: Any, player_types: list[Any]) -> list[str]:
    """server_param, player_param and every player_type as monitors and game logs get them
    (every parameter: client version 999).  ``random_seed`` is rolesoccer's own parameter, left
    out so the texts are rcssserver's."""
    sp_text = re.sub(r"\(random_seed [^()]*\)", "", server_param_message(999, sp) or "")
    out = [sp_text, player_param_message(999, pp) or ""]
    out += [player_type_message(999, t) or "" for t in player_types]
    return out


def _qa(a: Any, prec: float = 0.0001) -> list[float]:
    """Quantize a whole array (numpy's rint is C's rint: halves to even)."""
    return (np.rint(np.asarray(a, dtype=np.float64) / prec) * prec).tolist()


# An inactive player's show record by everything it prints (as bytes: -0.0 and 0.0 print
# differently). Inactive slots never move, and most of the 22 are inactive in an RL game, so
# their records repeat; an active player's record is printed afresh every time.
_RECORDS: dict[tuple[int, float, int, bytes], str] = {}


# the columns of show_body's table (server.logs.show_table), one row per slot
_POS, _VEL, _BODY, _NECK, _ARM, _FD, _FA = POS, VEL, BODY, NECK, ARM, FD, FA
_PTYPE, _STATE, _ARM_ON, _WIDTH, _SYNCH, _HIGH = PTYPE, STATE, ARM_ON, WIDTH, SYNCH, HIGH
_STAMINA, _EFFORT, _RECOVERY, _CAPACITY, _TARGET, _ACTIVE, _COUNTS = (
    STAMINA, EFFORT, RECOVERY, CAPACITY, TARGET, ACTIVE, COUNTS)


def show_body(st: Stadium, version: int) -> str:
    """The ball and the 22 player records of a show (serializer v3, v4 or v5).

    Every field of every slot is read in one compiled pass (``server.logs.show_table``). An
    idle slot's record is found by the bytes of its row; while no idle row changed (the
    usual cycle), the idle records of the cycle before are taken whole."""
    w = st.world
    sp = st.sp
    bx, by, bvx, bvy = _qa([w.ball_pos[0], w.ball_pos[1], w.ball_vel[0], w.ball_vel[1]])
    parts = [f" ((b) {bx:g} {by:g} {bvx:g} {bvy:g})"]
    table = show_table(w, version, int(sp.point_to_duration))
    base = float(sp.visible_angle)
    active = w.active.tolist()
    idle = [s for s in range(NUM_SLOTS) if not active[s]]
    raw = table[idle].tobytes() if idle else b""
    key = (version, base, tuple(idle), raw)
    records: list[str | None]
    if _IDLE[0] == key:
        records = list(_IDLE[1])
    else:
        records = [None] * NUM_SLOTS
        row = table.shape[1] * 8
        keys: dict[int, tuple[int, float, int, bytes]] = {}
        for k, s in enumerate(idle):
            keys[s] = (version, base, s, raw[k * row:(k + 1) * row])
            records[s] = _RECORDS.get(keys[s])
        missing = [s for s in idle if records[s] is None]
        if missing:
            if len(_RECORDS) > 20_000:
                _RECORDS.clear()
            for s, rec in zip(missing, _records(table, version, base, missing), strict=True):
                records[s] = _RECORDS[keys[s]] = rec
        _IDLE[:] = [key, tuple(records)]
    playing = [s for s in range(NUM_SLOTS) if active[s]]
    if playing:
        for s, rec in zip(playing, _records(table, version, base, playing), strict=True):
            records[s] = rec
    parts.extend(records)  # type: ignore[arg-type]
    return "".join(parts)


# the idle records of the last show: (its key, the 22 records with None at playing slots)
_IDLE: list = [None, ()]


def _records(table: np.ndarray, version: int, base: float, slots: list[int]) -> list[str]:
    """The show records of ``slots``, printed (SerializerMonitorStdv3/v4/v5) from their rows
    of show_body's table (quantised there)."""
    rows = table[np.asarray(slots, dtype=np.int64)]
    out = []
    # the integer columns, read as ints (ptype, state, width, target, then the counts)
    ints = rows[:, [_PTYPE, _STATE, _WIDTH, _TARGET, *range(_COUNTS, rows.shape[1])]]
    for s, r, n in zip(slots, rows.tolist(), ints.astype(np.int64).tolist(), strict=True):
        st_ = n[1]
        rec = (f" (({_SIDE[s // 11]} {s % 11 + 1}) {n[0]} {f'{st_:#x}' if st_ else '0'}"
               f" {r[_POS]:g} {r[_POS + 1]:g} {r[_VEL]:g} {r[_VEL + 1]:g} {r[_BODY]:g}"
               f" {r[_NECK]:g}")
        if r[_ARM_ON]:
            rec += f" {r[_ARM]:g} {r[_ARM + 1]:g}"
        width = n[2]
        va = base * (((2.0, 4.0, 6.0)[width] / 3.0) if r[_SYNCH] else (0.5, 1.0, 2.0)[width])
        rec += f" (v {'h' if r[_HIGH] else 'l'} {_q(va, 0.001)})"
        if version >= 5:
            rec += f" (fp {r[_FD]:g} {r[_FA]:g})"
        if version >= 4:
            rec += (f" (s {r[_STAMINA]:g} {r[_EFFORT]:g} {r[_RECOVERY]:g}"
                    f" {r[_CAPACITY]:g})")
        else:
            rec += f" (s {r[_STAMINA]:g} {r[_EFFORT]:g} {r[_RECOVERY]:g})"
        ft = n[3]
        if r[_ACTIVE] and ft >= 0:
            rec += f" (f {_SIDE[ft // 11]} {ft % 11 + 1})"
        out.append(rec + " (c " + " ".join(map(str, n[4:])) + "))")
    return out


def team_text(st: Stadium) -> str:
    """``L R SL SR`` (names or null) as serializeTeam / serializeScore write them, then the
    penalty scores and misses once a shoot-out has begun."""
    names = st.world.team_names
    sc = st.world.score
    out = f"{names[0] or 'null'} {names[1] or 'null'} {int(sc[0])} {int(sc[1])}"
    pen = st.referee.penalty
    if pen[0][1] > 0 or pen[1][1] > 0:
        out += f" {pen[0][0]} {pen[0][1] - pen[0][0]} {pen[1][0]} {pen[1][1] - pen[1][0]}"
    return out


class MonitorHub:
    """The stadium's monitors: init, shows, msg boards, commands."""

    def __init__(self, stadium: Stadium) -> None:
        self.st = stadium
        self._cache: dict[int, tuple[tuple[int, int], bytes]] = {}
        self._order_rng = random.Random(f"monitor order {stadium.seed}")
        if not PLAY_MODE_ID:
            PLAY_MODE_ID.update(_play_mode_ids())

    # -------------------------------------------------------------- init
    def send_init(self, mon: MonitorClient) -> None:
        """Monitor::sendInit: the parameter messages to a v3+ or JSON monitor."""
        st = self.st
        if mon.version < 0:
            for text in param_documents(st.sp, st.pp, st.player_types):
                st.send(mon, text)
            return
        if mon.version < 3:
            return
        for text in param_messages(st.sp, st.pp, st.player_types):
            st.send(mon, text)

    # -------------------------------------------------------------- shows
    def show_datagram(self, version: int) -> bytes:
        """This cycle's show for a monitor of ``version``.

        rcssserver's DispSenderMonitorV3::sendShow keeps one cached text for every v3, v4 and
        v5 monitor, made by whichever of them is sent first after the time or the stoppage
        time changed; and Stadium::udp_recv_message shuffles the monitors before every read.
        So each cycle all text monitors get the same show, in the version of one of them
        taken at random (a v3 monitor beside a v5 one sees focus points in some cycles): a
        random stream of its own here, so that no other draw moves.
        """
        st = self.st
        w = st.world
        key = (w.time, w.stoppage_time)
        v = -1 if version < 0 else min(max(int(version), 1), 5)
        slot = 3 if v >= 3 else v
        hit = self._cache.get(slot)
        if hit is not None and hit[0] == key:
            return hit[1]
        if v >= 3:
            texts = sorted({min(int(m.version), 5) for m in st.monitors
                            if m.connected and m.version >= 3})
            if len(texts) > 1:
                counts = [sum(1 for m in st.monitors if m.connected and m.version >= 3
                              and min(int(m.version), 5) == t) for t in texts]
                v = self._order_rng.choices(texts, weights=counts)[0]
        if v < 0:
            data = datagram(show_document(st))
        elif v >= 3:
            text = (f"(show {w.time} (pm {PLAY_MODE_ID[w.play_mode]}) (tm {team_text(st)})"
                    f"{show_body(st, v)})")
            data = datagram(text)
        elif v == 2:
            data = self._binary_v2()
        else:
            data = self._binary_v1()
        self._cache[slot] = (key, data)
        return data

    def send_shows(self) -> None:
        """Every monitor's show for this cycle (Stadium::sendDisp); a monitor whose socket
        reports an error (ICMP port unreachable: it has gone) is dropped."""
        st = self.st
        for mon in list(st.monitors):
            if not mon.connected:
                continue
            try:
                mon.sock.send(mon.wire(self.show_datagram(int(mon.version))))
            except OSError:
                # Stadium::removeDisconnectedClients: the monitor is gone
                st.disconnect(mon)
                continue
            if st.team_graphics.tiles[0] or st.team_graphics.tiles[1]:
                self._send_team_graphics(mon)

    def _send_team_graphics(self, mon: MonitorClient) -> None:
        """Monitor::sendShow's second half: the tiles this monitor has not had yet."""
        st = self.st
        graphics = st.team_graphics
        for side, x, y in graphics.due(mon.sent_graphics,
                                       st.world.play_mode == "before_kick_off"):
            xpm = graphics.tiles[side][(x, y)]
            if mon.version < 0:
                st.send(mon, team_graphic_document(side, x, y, xpm))
            else:
                self.send_msg(mon, MSG_BOARD, tile_text(side, x, y, xpm))

    def send_msg(self, mon: MonitorClient, board: int, msg: str) -> None:
        st = self.st
        if mon.version < 0:
            st.send(mon, msg_document(st.world.time, st.world.stoppage_time, board, msg))
        elif mon.version >= 3:
            st.send(mon, f'(msg {st.world.time} {board} "{msg}")')
        else:
            size = 2048 if mon.version < 2 else 2052
            body = struct.pack("!h", board) + msg.encode("latin-1")[:2047]
            head = struct.pack("!h", 2) + (b"" if mon.version < 2 else b"\0\0")
            st.poller.send(mon.sock, mon.wire((head + body).ljust(
                2 + (0 if mon.version < 2 else 2) + size, b"\0")), mon.addr)

    def send_msg_all(self, board: int, msg: str) -> None:
        for mon in list(self.st.monitors):
            self.send_msg(mon, board, msg)

    def _teams_binary(self) -> bytes:
        w = self.st.world
        out = b""
        for side in (0, 1):
            name = (w.team_names[side] or "").encode("latin-1")[:16]
            out += name.ljust(16, b"\0") + struct.pack("!h", int(w.score[side]) if
                                                       w.team_names[side] else 0)
        return out

    def _binary_v1(self) -> bytes:
        """dispinfo_t: mode, showinfo_t (pmode, teams, 23 pos_t, time), padded to 2052."""
        w = self.st.world
        sc = SHOWINFO_SCALE
        body = struct.pack("!b", PLAY_MODE_ID[w.play_mode]) + b"\0" + self._teams_binary()
        body += struct.pack("!6h", 0, 0, 0, 0, _i16(w.ball_pos[0] * sc), _i16(w.ball_pos[1] * sc))
        for s in range(NUM_SLOTS):
            body += struct.pack("!6h", _i16(int(w.shown_state[s])),
                                1 if SLOT_SIDE[s] == LEFT else -1, int(SLOT_UNUM[s]),
                                _i16(round(float(w.body[s]))), _i16(w.pos[s][0] * sc),
                                _i16(w.pos[s][1] * sc))
        body += struct.pack("!h", _i16(w.time))
        return (struct.pack("!h", 1) + body).ljust(2052, b"\0")

    def _binary_v2(self) -> bytes:
        """dispinfo_t2: mode, pad, showinfo_t2 (teams, ball_t, 22 player_t, time), 2056 bytes."""
        st = self.st
        w = st.world
        sc = SHOWINFO_SCALE2
        rad = math.pi / 180.0
        body = struct.pack("!b", PLAY_MODE_ID[w.play_mode]) + b"\0" + self._teams_binary()
        body += b"\0\0"  # ball_t is 4-aligned
        body += struct.pack("!4i", *(_i32(v * sc) for v in (*w.ball_pos, *w.ball_vel)))
        for s in range(NUM_SLOTS):
            va = _visible_angle(st.sp, int(w.view_width[s]), bool(w.synch_see[s])) * rad
            body += struct.pack(
                "!hh7ih2x3i8h", _i16(int(w.shown_state[s])), int(w.ptype[s]),
                _i32(w.pos[s][0] * sc), _i32(w.pos[s][1] * sc), _i32(w.vel[s][0] * sc),
                _i32(w.vel[s][1] * sc), _i32(w.body[s] * rad * sc), _i32(w.neck[s] * rad * sc),
                _i32(va * sc), int(w.view_quality[s]), _i32(w.stamina[s] * sc),
                _i32(w.effort[s] * sc), _i32(w.recovery[s] * sc), *(
                    _i16(int(c)) for c in (w.kick_count[s], w.dash_count[s], w.turn_count[s],
                                           w.say_count[s], w.turn_neck_count[s],
                                           w.catch_count[s], w.move_count[s],
                                           w.change_view_count[s])))
        body += struct.pack("!h", _i16(w.time))
        return (struct.pack("!h", 1) + b"\0\0" + body).ljust(2056, b"\0")

    # -------------------------------------------------------------- commands
    def execute(self, mon: MonitorClient, text: str) -> None:
        """Monitor::parseCommand."""
        st = self.st
        msg = text.rstrip("\0")
        sp = st.sp

        def err() -> None:
            self.send_msg(mon, MSG_BOARD, "(error illegal_command_form)")

        if msg == "(dispbye)":
            st.disconnect(mon)
        elif msg == "(dispstart)":
            st.kick_off()
        elif msg.startswith("(dispplayer"):
            m = re.fullmatch(r"\s*\(\s*dispplayer\s+([-+]?\d+)\s+([-+]?\d+)\s+([-+]?\d+)\s+"
                             r"([-+]?\d+)\s+([-+]?\d+)\s*\)\s*", msg)
            if not m:
                err()
                return
            side, unum, x, y, a = (c_int(g) for g in m.groups())
            if side in (1, -1) and 1 <= unum <= 11:
                st.move_player(slot_of(0 if side == 1 else 1, unum), x / SHOWINFO_SCALE,
                               y / SHOWINFO_SCALE, float(a), (0.0, 0.0))
        elif msg.startswith("(dispdiscard"):
            m = re.fullmatch(r"\s*\(\s*dispdiscard\s+([-+]?\d+)\s+([-+]?\d+)\s*\)\s*", msg)
            if not m:
                err()
                return
            side, unum = c_int(m.group(1)), c_int(m.group(2))
            if side in (1, -1) and 1 <= unum <= 11:
                st.referee.discard_player(slot_of(0 if side == 1 else 1, unum))
        elif msg.startswith("(compression"):
            level = scanf_level(msg)  # Monitor::compression
            if level is None or level > 9:
                err()
                return
            self.send_msg(mon, MSG_BOARD, f"(ok compression {level})")
            mon.set_compression(level)
        elif msg.startswith("(dispfoul"):
            m = re.fullmatch(r"\s*\(\s*dispfoul\s+([-+]?\d+)\s+([-+]?\d+)\s+([-+]?\d+)\s*\)\s*",
                             msg)
            if not m:
                err()
                return
            x, y, side = (c_int(g) for g in m.groups())
            pos = (x / SHOWINFO_SCALE, y / SHOWINFO_SCALE)
            if side == 0:
                st.referee.drop_ball(pos)
            else:
                st.referee.call_foul(LEFT if side == 1 else 1, pos)
        elif msg.startswith("(dispcard"):
            m = re.fullmatch(r"\s*\(\s*dispcard\s+([-+]?\d+)\s+([-+]?\d+)\s+([^)]{1,7})\s*\)\s*",
                             msg)
            if not m or m.group(3) not in ("yellow", "red") or c_int(m.group(1)) not in (1, -1):
                err()
                return
            slot = slot_of(0 if c_int(m.group(1)) == 1 else 1, c_int(m.group(2))) \
                if 1 <= c_int(m.group(2)) <= 11 else None
            if slot is not None:
                st.referee.card(slot, m.group(3))
        elif sp.coach or sp.coach_w_referee:
            self._coach_command(mon, msg)
        else:
            err()

    def _coach_command(self, mon: MonitorClient, msg: str) -> None:
        """The trainer-like commands rcssserver takes from a monitor in coach mode; replies go
        to the monitor's message board."""
        st = self.st
        replies: list[str] = []
        if msg.startswith("(start)"):
            st.kick_off()
            replies.append("(ok start)")
        elif msg.startswith(("(change_mode", "(move", "(recover", "(check_ball")):
            st.trainer_commands.execute(msg, replies.append)
            replies = [r.rstrip("\n\0") for r in replies]
        else:
            replies.append("(error illegal_command_form)")
        for r in replies:
            self.send_msg(mon, MSG_BOARD, r)


# What rcssserver's (Int16)/(Int32) casts give on x86 for NaN, infinity and doubles outside the
# int range (cvttsd2si's "integer indefinite"): a trainer may move the ball to inf, and a binary
# monitor's show must still be built.
_INDEFINITE = -0x80000000


def _c_int(v: float) -> int:
    f = float(v)
    if not math.isfinite(f):
        return _INDEFINITE
    n = round(f)
    return n if -0x80000000 <= n < 0x80000000 else _INDEFINITE


def _i16(v: float) -> int:
    n = _c_int(v) & 0xFFFF
    return n - 0x10000 if n >= 0x8000 else n


def _i32(v: float) -> int:
    return _c_int(v)
