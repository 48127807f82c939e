"""The JSON monitor protocol (``(dispinit version -1)``) and the JSON game log's documents, as
rcssserver 19's SerializerMonitorJSON, SerializerCommonJSON and DispSender*JSON write them.

A JSON monitor gets, instead of the S-expression messages, one JSON object per datagram:

* at init ``{"server_param":{...}}``, ``{"player_param":{...}}`` and one
  ``{"player_type":{"id":N,...}}`` per type: every parameter (client version 999), by name;
  ints as ints, bools as ``true``/``false``, doubles as a C++ ostream prints them (6
  significant digits, :func:`protocol.numfmt.fmt`), strings in ``std::quoted`` quotes;
* each cycle ``{"show":{"time":T[,"stime":S],"mode":"…","team":{"l":{…},"r":{…}},
  "ball":{…},"players":[…]}}`` with positions and velocities quantised to 0.0001 and angles to
  0.001 (as the v3-v5 shows), the player's state as a decimal int, the pointing arm
  (``px``/``py``) only while it points, the focus target (``fside``/``fnum``) only when set;
  the game log's shows have no mode and team but add the command counts;
* ``{"msg":{"time":T,"board":B,"message":"…"}}`` for each message board entry;
* ``{"team_graphic":{"side":"l","x":X,"y":Y,"xpm":[…]}}`` per tile of a team graphic.

``stime`` (the stoppage time) appears only when positive; a team's name is ``null`` until a
team has one; ``pen_score``/``pen_miss`` appear once it has taken a penalty kick.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from protocol.numfmt import fmt

if TYPE_CHECKING:  # pragma: no cover
    from server.stadium import Stadium

__all__ = ["quoted", "param_documents", "show_document", "msg_document", "team_graphic_document",
           "play_mode_document", "team_document", "time_members"]

_SIDE = ("l", "r")


def quoted(s: str) -> str:
    """``std::quoted``: the text in double quotes, with ``"`` and ``\\`` escaped by ``\\``."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(v: object) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"  # std::boolalpha
    if isinstance(v, str):
        return quoted(v)
    return fmt(v)  # type: ignore[arg-type]


def param_documents(sp: Any, pp: Any, player_types: list[Any]) -> list[str]:
    """InitSenderCommonJSON: server_param, player_param, then every player type.
    ``random_seed`` is rolesoccer's own parameter and left out."""
    spd = ",".join(f"{quoted(n)}:{_value(v)}" for n, v in sp.sent_items(999)
                   if n != "random_seed")
    ppd = ",".join(f"{quoted(n)}:{_value(v)}" for n, v in pp.sent_items(999))
    out = ['{"server_param":{' + spd + "}}", '{"player_param":{' + ppd + "}}"]
    for t in player_types:
        body = "".join(f",{quoted(n)}:{fmt(v)}" for n, v in t.message_fields(999))
        out.append(f'{{"player_type":{{"id":{t.id}{body}}}}}')
    return out


def time_members(time: int, stime: int) -> str:
    return f'"time":{time}' + (f',"stime":{stime}' if stime > 0 else "")


def _team(st: Stadium, side: int) -> str:
    name = st.world.team_names[side]
    out = (f'"{_SIDE[side]}":{{"name":{quoted(name) if name else "null"},'
           f'"score":{int(st.world.score[side])}')
    goals, taken = st.referee.penalty[side][0], st.referee.penalty[side][1]
    if taken > 0:
        out += f',"pen_score":{goals},"pen_miss":{taken - goals}'
    return out + "}"


def _teams(st: Stadium) -> str:
    return _team(st, 0) + "," + _team(st, 1)


def play_mode_document(st: Stadium) -> str:
    w = st.world
    return (f'{{"playmode":{{{time_members(w.time, w.stoppage_time)},'
            f'"mode":{quoted(w.play_mode)}}}}}')


def team_document(st: Stadium) -> str:
    w = st.world
    return f'{{"team":{{{time_members(w.time, w.stoppage_time)},{_teams(st)}}}}}'


def _qa(a: Any, prec: float) -> list[float]:
    """Quantize (numpy's rint is C's rint: halves to even)."""
    return (np.rint(np.asarray(a, dtype=np.float64) / prec) * prec).tolist()


def _players(st: Stadium, monitor: bool) -> str:
    w = st.world
    sp = st.sp
    px, py = _qa(w.pos[:, 0], 1e-4), _qa(w.pos[:, 1], 1e-4)
    vx, vy = _qa(w.vel[:, 0], 1e-4), _qa(w.vel[:, 1], 1e-4)
    body, neck = _qa(w.body, 0.001), _qa(w.neck, 0.001)
    ax, ay = _qa(w.arm_dest[:, 0], 1e-4), _qa(w.arm_dest[:, 1], 1e-4)
    fd, fa = _qa(w.focus_dist, 1e-4), _qa(w.focus_dir, 0.001)
    arm = (w.arm_timer < int(sp.point_to_duration)).tolist()
    base = float(sp.visible_angle)
    width, synch, high = w.view_width.tolist(), w.synch_see.tolist(), w.view_quality.tolist()
    va = _qa([base * (((2.0, 4.0, 6.0)[width[s]] / 3.0) if synch[s]
                      else (0.5, 1.0, 2.0)[width[s]]) for s in range(len(width))], 0.001)
    ptype, state = w.ptype.tolist(), w.shown_state.tolist()
    stamina, effort = w.stamina.tolist(), w.effort.tolist()
    recovery, capacity = w.recovery.tolist(), w.capacity.tolist()
    active, target = w.active.tolist(), w.focus_target.tolist()
    counts = None
    if not monitor:
        counts = np.stack([w.kick_count, w.dash_count, w.turn_count, w.catch_count,
                           w.move_count, w.turn_neck_count, w.change_view_count, w.say_count,
                           w.tackle_count, w.arm_count, w.focus_count, w.change_focus_count],
                          axis=1).tolist()
    recs = []
    for s in range(len(ptype)):
        r = (f'{{"side":"{_SIDE[s // 11]}","unum":{s % 11 + 1},"type":{ptype[s]},'
             f'"state":{state[s]},"x":{px[s]:g},"y":{py[s]:g},"vx":{vx[s]:g},"vy":{vy[s]:g},'
             f'"body":{body[s]:g},"neck":{neck[s]:g}')
        if arm[s]:
            r += f',"px":{ax[s]:g},"py":{ay[s]:g}'
        r += f',"vq":"{"h" if high[s] else "l"}","vw":{va[s]:g}'
        if monitor:
            r += f',"fdist":{fd[s]:g},"fdir":{fa[s]:g}'
        r += (f',"stamina":{fmt(stamina[s])},"effort":{fmt(effort[s])},'
              f'"recovery":{fmt(recovery[s])},"capacity":{fmt(capacity[s])}')
        ft = target[s]
        if active[s] and ft >= 0:
            r += f',"fside":"{_SIDE[ft // 11]}","fnum":{ft % 11 + 1}'
        if counts is not None:
            c = counts[s]
            r += (f',"kick":{c[0]},"dash":{c[1]},"turn":{c[2]},"catch":{c[3]},"move":{c[4]},'
                  f'"turn_neck":{c[5]},"change_view":{c[6]},"say":{c[7]},"tackle":{c[8]},'
                  f'"pointto":{c[9]},"attentionto":{c[10]},"change_focus":{c[11]}')
        recs.append(r + "}")
    return '"players":[' + ",".join(recs) + "]"


def _ball(st: Stadium) -> str:
    w = st.world
    bx, by, bvx, bvy = _qa([w.ball_pos[0], w.ball_pos[1], w.ball_vel[0], w.ball_vel[1]], 1e-4)
    return f'"ball":{{"x":{bx:g},"y":{by:g},"vx":{bvx:g},"vy":{bvy:g}}}'


def show_document(st: Stadium, monitor: bool = True) -> str:
    """DispSenderMonitorJSON::sendShow (``monitor``) or DispSenderLoggerJSON::sendShow."""
    w = st.world
    head = f'{{"show":{{{time_members(w.time, w.stoppage_time)},'
    if monitor:
        head += f'"mode":{quoted(w.play_mode)},"team":{{{_teams(st)}}},'
    return head + _ball(st) + "," + _players(st, monitor) + "}}"


def msg_document(time: int, stime: int, board: int, msg: str) -> str:
    return (f'{{"msg":{{{time_members(time, stime)},"board":{board},'
            f'"message":{quoted(msg)}}}}}')


def team_graphic_document(side: int, x: int, y: int, xpm: list[str]) -> str:
    rows = ",".join(quoted(r.replace("\t", " ")) for r in xpm)
    return (f'{{"team_graphic":{{"side":"{_SIDE[side]}","x":{x},"y":{y},'
            f'"xpm":[{rows}]}}}}')
