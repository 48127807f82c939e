"""kill: SIGKILL each kind of client in the middle of a game; the game goes on; reconnects.

In synch and in real-time mode: a server with the referee and auto_mode (two short halves), a
goalie and a player of Lions, a Tigers player, the trainer and the Lions online coach (both with
their eye on, so the synch server waits for their ``(done)``), a monitor, each a process of its
own (bench/soak/client.py), and an observer monitor here. One after another, player, goalie,
trainer, online coach and monitor are SIGKILLed; each time the server must print rcssserver's
line for it (the players by the numbers the server gave them: goalie and player connect
together, so either may be Lions 1) and the game must go on for 10 more cycles (5 in the short
version). Then the kinds come back: ``(reconnect Lions N)`` for both (answered ``(error
cannot_reconnect_while_playon)`` in play_on, else ``(reconnect SIDE MODE)``: with scripted
clients that never kick, play_on is set by the observer, and the half-time kick-off mode
stands when the reconnects come through), a new trainer (``(init ok)``), a new online coach (rcssserver closes a team's coach port for good: ``(error
connection_failed)``) and a new monitor (the parameter messages). Pass: all of that, and the
game reaches time_over ("Game Over. Exiting...").
"""

from __future__ import annotations

import re
import subprocess
import time

from bench.soak.common import Result, SoakServer, Udp, kill, spawn

_SHOW = re.compile(rb"^\(show (\d+) ")
LINES = {"player": "A player disconnected : (Lions 2)", "goalie": "A player disconnected : (Lions 1)",
         "trainer": "An offline coach disconnected", "olcoach": "An online coach disconnected",
         "monitor": "A monitor disconnected"}
KINDS = ["player", "goalie", "trainer", "olcoach", "monitor"]
PACE = 0.02


class _Observer:
    def __init__(self, port: int) -> None:
        self.udp = Udp()
        self.udp.hello("(dispinit version 4)", port, 60)
        self.time = 0

    def wait_cycle(self, cycle: int, timeout: float = 60.0) -> bool:
        """Read shows (all that are queued: the latest counts) until one is at ``cycle``."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            data = self.udp.recv(1.0)
            while data is not None:
                m = _SHOW.match(data)
                if m:
                    self.time = max(self.time, int(m.group(1)))
                data = self.udp.recv(0.0) if self.time < cycle else None
            if self.time >= cycle:
                return True
        return False


def _client(kind: str, port: int, team: str = "Lions", unum: str = "1",
            pace: float = 0.0) -> subprocess.Popen:
    return spawn(["-m", "bench.soak.client", kind, str(port), team or "-", unum or "0",
                  str(pace)], stdout=subprocess.PIPE, text=True)


def _first_line(p: subprocess.Popen) -> str:
    assert p.stdout is not None
    return p.stdout.readline().strip()


def one_mode(synch: bool, half_time: int, after: int = 10) -> tuple[bool, dict[str, object]]:
    params = [f"server::synch_mode={'true' if synch else 'false'}", "server::coach=true",
              "server::coach_w_referee=true", "server::auto_mode=true",
              "server::connect_wait=30", "server::kick_off_wait=10", "server::game_over_wait=5",
              f"server::half_time={half_time}", "server::nr_normal_halfs=2",
              "server::nr_extra_halfs=0", "server::penalty_shoot_outs=false",
              "server::game_logging=false", "server::text_logging=false"]
    procs: dict[str, subprocess.Popen] = {}
    fig: dict[str, object] = {}
    ok = True
    with SoakServer(params, seed=21) as srv:
        obs = _Observer(srv.port)
        try:
            # all at once (a process start is slow on a loaded machine), the online coach
            # once its team exists
            for kind, team, unum in (("goalie", "Lions", "1"), ("player", "Lions", "2"),
                                     ("tigers", "Tigers", "1"), ("trainer", "", ""),
                                     ("monitor", "", ""), ("olcoach", "Lions", "")):
                if kind == "olcoach":
                    first = {k: _first_line(p) for k, p in procs.items()}
                port = {"trainer": srv.coach_port, "olcoach": srv.olcoach_port}.get(kind, srv.port)
                # the Tigers player paces a synch game at 50 cycles/s: the kills must come
                # during play, not after a game that ran as fast as the clients answer
                pace = PACE if synch and kind == "tigers" else 0.0
                procs[kind] = _client("player" if kind == "tigers" else kind, port, team, unum,
                                      pace)
            _first_line(procs["olcoach"])
            # the server numbers a team's players in the order they connect: the goalie and
            # the player start together, so either may be Lions 1 (the goalie flag is no unum)
            unums = {}
            for kind in ("player", "goalie"):
                m = re.match(r"\(init [lr] (\d+) ", first[kind])
                unums[kind] = m.group(1) if m else "?"
            gone_lines = dict(LINES, player=f"A player disconnected : (Lions {unums['player']})",
                         goalie=f"A player disconnected : (Lions {unums['goalie']})")
            fig["unums"] = f"player={unums['player']},goalie={unums['goalie']}"
            ok &= obs.wait_cycle(5)
            obs.udp.send("(change_mode play_on)")  # a monitor may, in coach mode
            for kind in KINDS:
                at = obs.time
                kill(procs.pop(kind))
                seen = srv.wait_line(gone_lines[kind], timeout=20)
                goes_on = obs.wait_cycle(at + after)
                fig[f"{kind}_killed_at"] = at
                ok &= seen and goes_on
                if not (seen and goes_on):
                    fig[f"{kind}_problem"] = f"line={seen} goes_on={goes_on}"
            replies = {}
            for kind, port, text in (("trainer", srv.coach_port, "(init (version 19))"),
                                     ("olcoach", srv.olcoach_port, "(init Lions (version 19))"),
                                     ("monitor", srv.port, "(dispinit version 4)")):
                u = Udp()
                try:
                    replies[kind] = u.hello(text, port).split(b"\0")[0][:30].decode()
                except TimeoutError:
                    replies[kind] = "(no reply)"
                finally:
                    u.close()
            for kind in ("player", "goalie"):
                procs[f"re_{kind}"] = _client("reconnect", srv.port, "Lions", unums[kind])
            for kind in ("player", "goalie"):
                p = procs[f"re_{kind}"]
                lines = [_first_line(p)]
                while lines[-1].startswith("(error cannot_reconnect_while_playon") and \
                        p.poll() is None:
                    lines.append(_first_line(p))
                replies[kind] = " then ".join(dict.fromkeys(lines))
            fig["reconnect_replies"] = replies
            ok &= replies["trainer"] == "(init ok)"
            ok &= replies["olcoach"] == "(error connection_failed)"
            ok &= replies["monitor"].startswith("(server_param")
            ok &= all(re.fullmatch(r"(\(error cannot_reconnect_while_playon\) then )?"
                                   r"\(reconnect [lr] \w+\)", replies[k]) for k in ("player", "goalie"))
            end = time.monotonic() + (120 if synch else 60 + 20 * half_time)
            while srv.alive() and time.monotonic() < end:
                time.sleep(0.2)
            over = "Game Over. Exiting..." in srv.output()
            fig["time_over"] = over
            ok &= over
        finally:
            obs.udp.close()
            for p in procs.values():
                kill(p)
    return ok, fig


def run(short: bool = False) -> Result:
    figures: dict[str, object] = {}
    ok = True
    for synch in (True, False):
        # half_time in seconds of game (10 cycles each): long enough for the five kills
        half = (10 if short else 60) if synch else (5 if short else 20)
        m_ok, fig = one_mode(synch, half, 5 if short else 10)
        ok &= m_ok
        mode = "synch" if synch else "realtime"
        figures[mode] = "PASS" if m_ok else "FAIL"
        figures.update({f"{mode}_{k}": v for k, v in fig.items()})
    return Result("kill", ok, figures)
