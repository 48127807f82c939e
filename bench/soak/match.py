"""match: a real-time match of 22 players, 2 online coaches and 4 monitors keeps its cycle.

rcssserver's defaults (real time, 100 ms cycles, two halves of 3,000 cycles, game and text logs
on), with auto_mode so the referee kicks off both halves and ends the match. The players are
two processes of scripted clients (bench/soak/rt_team.py: the simple policy of
tests/scripted_team.py, acting on each sense_body); both online coaches turn their eye on; four
v4 monitors here take every show, with the kernel's arrival time. Lateness of a cycle = the gap
between two consecutive shows beyond 100 ms. Pass: the match reaches time_over, no show is
missing (every time from 1 to the end), and (full run) no cycle is more than 50 ms late.

The short version (``--short``: one half of 100 cycles, shorter waits) only reports the
lateness: it runs beside other work in ``make test`` on two shared cores, where a 50 ms stall
says more about the machine than about the server.
"""

from __future__ import annotations

import re
import time

from bench.soak.common import Result, SoakServer, Stamps, Udp, cycle_figures, kill, spawn

_TIME = re.compile(rb"^\(show (\d+) ")
LATE_LIMIT_MS = 50.0


def run(short: bool = False) -> Result:
    # no extra time or penalties: scripted teams often draw, and a drawn match would go on
    # past its 6,000 cycles (a run on 2026-12-20 was at cycle 6,909 of extra time at the limit)
    params = ["server::synch_mode=false", "server::auto_mode=true",
              "server::nr_extra_halfs=0", "server::penalty_shoot_outs=false"]
    if short:
        params += ["server::half_time=10", "server::nr_normal_halfs=1", "server::kick_off_wait=5",
                   "server::game_over_wait=5", "server::connect_wait=100"]
    socks: list[Udp] = []
    teams = []
    with SoakServer(params, seed=None) as srv:
        try:
            mons = []
            for _ in range(4):
                m = Udp(timestamps=True)
                socks.append(m)
                m.hello("(dispinit version 4)", srv.port)
                w = Stamps(m, b"(show ")
                w.start()
                mons.append(w)
            teams = [spawn(["-m", "bench.soak.rt_team", str(srv.port), name, "11"])
                     for name in ("Lions", "Tigers")]
            joined = srv.wait_line("(Lions 11) connected", 120) and \
                srv.wait_line("(Tigers 11) connected", 120)
            coach_ok = 0
            for name in ("Lions", "Tigers"):
                c = Udp()
                socks.append(c)
                coach_ok += c.hello(f"(init {name} (version 19))", srv.olcoach_port).startswith(
                    b"(init ")
                c.send("(eye on)")
            limit = (400 if short else 7000) * 0.1 + 120
            deadline = time.monotonic() + limit
            rss = hwm = 0
            while srv.alive() and time.monotonic() < deadline:
                try:  # the last reading before the server exits by itself
                    now = srv.memory_kb()
                except OSError:
                    break
                if now[0]:  # an exited, unreaped server has no VmRSS
                    rss, hwm = now
                time.sleep(0.5)
            over = "Game Over. Exiting..." in srv.output()
            for w in mons:
                w.stop()
        finally:
            for t in teams:
                kill(t)
            for s in socks:
                s.close()
    figs: dict[str, object] = {"players_joined": joined, "olcoaches": coach_ok,
                               "time_over": over, "server_rss_mb_last": round(rss / 1024, 1),
                               "server_hwm_mb": round(hwm / 1024, 1)}
    worst: dict[str, float | int] = {}
    complete = True
    for w in mons:
        times = sorted({int(m.group(1)) for t in w.texts if (m := _TIME.match(t))})
        complete &= bool(times) and times == list(range(times[0], times[-1] + 1))
        cyc = cycle_figures(w.times)
        if not worst or cyc["max_late_ms"] > worst["max_late_ms"]:
            worst = cyc
        figs["last_show_time"] = times[-1] if times else None
    figs.update({"shows_complete": complete, "shows": worst.get("cycles"),
                 "mean_cycle_ms": worst.get("mean_gap_ms"), "p99_gap_ms": worst.get("p99_gap_ms"),
                 "max_late_ms": worst.get("max_late_ms"),
                 "late_gt_50ms": worst.get("late_gt_50ms"), "lost_cycles": worst.get("lost")})
    ok = joined and coach_ok == 2 and over and complete
    if not short:
        ok = ok and float(worst.get("max_late_ms", 1e9)) <= LATE_LIMIT_MS
    return Result("match", bool(ok), figs)
