"""spoof: datagrams to a client's own port from any other address never act on that client.

rcssserver's RemoteClient takes on a client's socket only what comes from the address that did
the init (ours also connects that socket to it, so the kernel drops the rest). A v19 player moves
itself to (-10, 10) before kick-off (the control: its own commands act); then other sockets send
it ``(move -30 -20)``, ``(dash 100)`` and ``(turn 90)``: one on 127.0.0.1 with another port, one
on 127.0.0.2 with the player's own port number, and the trainer's own port gets
``(move (player Left 1) 40 30)`` from a stranger. Pass: the trainer's ``(look)`` still shows the
player at (-10, 10) and its sense_body counts one move, no dash, no turn.
"""

from __future__ import annotations

import re
import time

from bench.soak.common import Result, SoakServer, Udp

_LOOK_POS = re.compile(rb'\(\(p "Left" 1\) ([-\d.e]+) ([-\d.e]+)')
_COUNTS = {k: re.compile(rb"\(" + k + rb" (\d+)\)") for k in (b"dash", b"turn", b"move")}


def _last(udp: Udp, prefix: bytes, seconds: float) -> bytes:
    """The last datagram starting with ``prefix`` read within ``seconds``."""
    found = b""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        data = udp.recv(0.2)
        if data and data.startswith(prefix):
            found = data
    return found


def run(short: bool = False) -> Result:
    rounds = 20 if short else 500
    params = ["server::synch_mode=false", "server::coach=true", "server::game_logging=false",
              "server::text_logging=false"]
    socks: list[Udp] = []
    with SoakServer(params, seed=5) as srv:
        try:
            player = Udp()
            trainer = Udp()
            socks += [player, trainer]
            player.hello("(init Left (version 19))", srv.port)
            trainer.hello("(init (version 19))", srv.coach_port)
            player.send("(move -10 10)")
            time.sleep(0.3)
            other = Udp()
            socks.append(other)
            spoofers = [other]
            try:  # same port number, another loopback address
                twin = Udp(host="127.0.0.2", port=player.sock.getsockname()[1])
                socks.append(twin)
                spoofers.append(twin)
            except OSError:
                twin = None
            assert player.peer and trainer.peer
            for _ in range(rounds):
                for s in spoofers:
                    for cmd in (b"(move -30 -20)\0", b"(dash 100)\0", b"(turn 90)\0"):
                        s.sock.sendto(cmd, player.peer)
                other.sock.sendto(b"(move (player Left 1) 40 30)\0", trainer.peer)
                time.sleep(0.002)
            time.sleep(0.3)
            body = _last(player, b"(sense_body ", 0.5)
            trainer.send("(look)")
            look = _last(trainer, b"(ok look ", 1.0)
        except TimeoutError as exc:
            return Result("spoof", False, {"error": repr(exc)})
        finally:
            for s in socks:
                s.close()
    pos = _LOOK_POS.search(look)
    found = [_COUNTS[k].search(body) for k in (b"dash", b"turn", b"move")]
    xy = (float(pos.group(1)), float(pos.group(2))) if pos else None
    dash, turn, move = (int(m.group(1)) if m else -1 for m in found)
    ok = xy == (-10.0, 10.0) and (dash, turn, move) == (0, 0, 1) and srv.proc.returncode is not None
    return Result("spoof", ok, {
        "spoofed_datagrams": rounds * (3 * len(spoofers) + 1),
        "sources": "127.0.0.1:other" + (",127.0.0.2:same_port" if twin else ""),
        "player_at": xy, "dash_turn_move_counts": (dash, turn, move)})
