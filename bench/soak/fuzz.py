"""fuzz: a flood of fuzzed datagrams on every port while a well-behaved player counts its cycles.

Targets, round-robin: the player/monitor port, the trainer port and the online-coach port from
sockets the server does not know (init parsers); the own ports of a connected v19 player, of a
player with ``(compression 1)`` on (inflate path), of the trainer, of an online coach and of a
v4 monitor, each from that client's socket (command parsers); and the well-behaved player's own
port from a foreign socket (the kernel drops those: that socket is connected to the player).

Pass: the server is alive and still accepts a new player afterwards; the well-behaved real-time
player lost no cycle (full run only; the same figures measured before the flood, "quiet_", show
what the machine's load alone does) (kernel arrival times of its sense_bodys, :func:`common.cycle_figures`);
no datagram met a bug in a handler ("error handling datagram" lines); resident memory is flat:
VmRSS at the end within ``RSS_LIMIT_KB`` of VmRSS before the flood.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from bench.soak import fuzzgen
from bench.soak.common import HOST, Result, SoakServer, Stamps, Udp, cycle_figures

RSS_LIMIT_KB = 10 * 1024  # "flat": less than +10 MB over the whole run
QUIET_S = {False: 20.0, True: 1.0}  # seconds of cycles measured before the flood
POOL = 4000


def _udp_drops(ports: set[int]) -> int:
    """Datagrams the kernel dropped on sockets bound to ``ports`` (full receive buffers)."""
    total = 0
    for line in Path("/proc/net/udp").read_text().splitlines()[1:]:
        f = line.split()
        if int(f[1].rsplit(":", 1)[1], 16) in ports:
            total += int(f[-1])
    return total


def _cpu_seconds(pid: int) -> float:
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run(short: bool = False, total: int | None = None, rate: float | None = None) -> Result:
    total = total or (20_000 if short else 1_000_000)
    params = ["server::synch_mode=false", "server::coach=true", "server::game_logging=false",
              "server::text_logging=false"]
    clients: list[Udp] = []
    with SoakServer(params, seed=11) as srv:
        try:
            return _flood(srv, total, clients, rate, short)
        finally:
            for c in clients:
                c.close()


def _flood(srv: SoakServer, total: int, clients: list[Udp], rate: float | None,
           short: bool) -> Result:
    def client(text: str, port: int, stamps: bool = False) -> Udp:
        c = Udp(timestamps=stamps)
        clients.append(c)
        c.hello(text, port)
        return c

    good = client("(init Good (version 19))", srv.port, stamps=True)
    watch = Stamps(good, b"(sense_body ")
    watch.start()
    trainer = client("(init (version 19))", srv.coach_port)
    trainer.send("(change_mode play_on)")
    olc = client("(init Good (version 19))", srv.olcoach_port)
    fplayer = client("(init Fz (version 19))", srv.port)
    zplayer = client("(init Fz (version 19))", srv.port)
    zplayer.send("(compression 1)")
    mon = client("(dispinit version 4)", srv.port)
    strangers = [Udp() for _ in range(4)]
    clients += strangers
    targets = [
        (fplayer.sock, fplayer.peer, fuzzgen.pool("player", POOL, 1)),
        (zplayer.sock, zplayer.peer, fuzzgen.zlib_pool(POOL, 2)),
        (trainer.sock, trainer.peer, fuzzgen.pool("trainer", POOL, 3)),
        (olc.sock, olc.peer, fuzzgen.pool("olcoach", POOL, 4)),
        (mon.sock, mon.peer, fuzzgen.pool("monitor", POOL, 5)),
        (strangers[0].sock, (HOST, srv.port), fuzzgen.pool("init", POOL, 6)),
        (strangers[1].sock, (HOST, srv.coach_port), fuzzgen.pool("trainer", POOL, 7)),
        (strangers[2].sock, (HOST, srv.olcoach_port), fuzzgen.pool("init", POOL, 8)),
        (strangers[3].sock, good.peer, fuzzgen.pool("player", POOL, 9)),
    ]
    server_ports = {srv.port, srv.coach_port, srv.olcoach_port,
                    *(c.peer[1] for c in (good, trainer, olc, fplayer, zplayer, mon) if c.peer)}
    # the same cycles with no flood: what this machine's load alone does to them
    quiet0 = time.time()
    time.sleep(QUIET_S[short])
    quiet = cycle_figures([t for t in watch.times if quiet0 <= t <= time.time()])
    rss0, _ = srv.memory_kb()
    drops0 = _udp_drops(server_ports)
    cpu0 = _cpu_seconds(srv.pid)
    sent = failed = 0
    t0 = time.perf_counter()
    wall0 = time.time()
    k = len(targets)
    for i in range(total):
        sock, addr, pool = targets[i % k]
        try:
            sock.sendto(pool[(i // k) % POOL], addr)
            sent += 1
        except OSError:
            failed += 1
        if i % 1000 == 999:
            if rate:
                ahead = (i + 1) / rate - (time.perf_counter() - t0)
                if ahead > 0:
                    time.sleep(ahead)
            if i % 50_000 == 49_999 and not srv.alive():
                break
    secs = time.perf_counter() - t0
    wall1 = time.time()
    cpu = _cpu_seconds(srv.pid) - cpu0
    time.sleep(1.0)  # what the server still had queued is read
    alive = srv.alive() and "Traceback" not in srv.output()
    rss1, hwm = srv.memory_kb() if alive else (0, 0)
    dropped = _udp_drops(server_ports) - drops0
    late = Udp()
    clients.append(late)
    reply = b"(no reply)"
    for _ in range(5):  # UDP: the init may meet a queue the flood left full; a client retries
        try:
            reply = late.hello("(init Good (version 19))", srv.port, 4)
            break
        except TimeoutError:
            pass
    accepts = reply.startswith(b"(init ")
    watch.stop()
    cyc = cycle_figures([t for t in watch.times if wall0 <= t <= wall1])
    out = srv.output()
    error_lines = [line[:160] for line in out.splitlines()
                   if line.startswith(("error handling datagram", "error in cycle phase"))]
    errors = len(error_lines)
    # The short version (make test, beside other work) counts lost cycles without failing on
    # them: a two-cycle gap there is as likely the machine's scheduling as the server's.
    ok = (alive and accepts and (short or cyc["lost"] == 0) and errors == 0
          and rss1 - rss0 < RSS_LIMIT_KB and sent + failed >= total and failed == 0)
    return Result("fuzz", ok, {
        "datagrams": sent, "send_errors": failed, "seconds": round(secs, 1),
        "datagrams_per_s": round(sent / secs),
        "server_cpu_share": round(cpu / secs, 2), "kernel_dropped": dropped,
        "server_read": sent - dropped, "alive": alive, "accepts_new_player": accepts if accepts else reply[:60],
        "handler_errors": errors if not errors else f"{errors} {error_lines}", "cycles": cyc["cycles"], "lost_cycles": cyc["lost"],
        "mean_cycle_ms": cyc.get("mean_gap_ms"), "max_late_ms": cyc["max_late_ms"],
        "quiet_lost_cycles": quiet["lost"], "quiet_max_late_ms": quiet["max_late_ms"],
        "rss_start_mb": round(rss0 / 1024, 1),
        "rss_end_mb": round(rss1 / 1024, 1), "rss_delta_mb": round((rss1 - rss0) / 1024, 1),
        "hwm_mb": round(hwm / 1024, 1)})
