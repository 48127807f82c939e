"""monitors: thousands of monitor connections, each from a source port of its own.

``server::max_monitors=M``: the first M ``(dispinit version 4)`` get the parameter messages from
a port of their own; every later one gets rcssserver's ``(error no_more_monitor)`` from the
player port (Stadium::parseMonitorInit). Then every socket closes: the server learns from the
ICMP errors of its next shows that the M monitors are gone and takes them off, so a new monitor
is accepted again. All the while a real-time player's sense_bodys measure the cycle (no lost
cycle is a pass condition of the full run; the short one only counts them, see fuzz.py).
"""

from __future__ import annotations

import select
import time

from bench.soak.common import Result, SoakServer, Stamps, Udp, cycle_figures

BATCH = 200


def run(short: bool = False, total: int | None = None, limit: int | None = None) -> Result:
    total = total or (1000 if short else 10_000)
    limit = limit or (20 if short else 50)
    params = ["server::synch_mode=false", f"server::max_monitors={limit}",
              "server::game_logging=false", "server::text_logging=false"]
    socks: list[Udp] = []
    with SoakServer(params, seed=9) as srv:
        try:
            good = Udp(timestamps=True)
            socks.append(good)
            good.hello("(init Good (version 19))", srv.port)
            watch = Stamps(good, b"(sense_body ")
            watch.start()
            wall0 = time.time()
            accepted = refused = other = silent = 0
            ports = set()
            for start in range(0, total, BATCH):
                batch = [Udp() for _ in range(min(BATCH, total - start))]
                socks += batch
                for m in batch:
                    m.sock.setblocking(False)
                    m.sock.sendto(b"(dispinit version 4)\0", ("127.0.0.1", srv.port))
                    ports.add(m.sock.getsockname()[1])
                waiting = {m.sock.fileno(): m.sock for m in batch}
                poll = select.poll()  # select() stops at descriptor 1024
                for fd in waiting:
                    poll.register(fd, select.POLLIN)
                deadline = time.monotonic() + 10
                while waiting and time.monotonic() < deadline:
                    for fd, _ in poll.poll(500):
                        s = waiting.pop(fd)
                        poll.unregister(fd)
                        data, addr = s.recvfrom(65536)
                        if data.startswith(b"(server_param ") and addr[1] != srv.port:
                            accepted += 1
                        elif data == b"(error no_more_monitor)\0" and addr[1] == srv.port:
                            refused += 1
                        else:
                            other += 1
                silent += len(waiting)
            wall1 = time.time()
            for m in socks[1:]:
                m.close()
            del socks[1:]
            gone = srv.wait_line("A monitor disconnected", timeout=10)
            deadline = time.monotonic() + 10
            while srv.output().count("A monitor disconnected") < accepted and \
                    time.monotonic() < deadline:
                time.sleep(0.1)
            left = srv.output().count("A monitor disconnected")
            again = Udp()
            socks.append(again)
            back = again.hello("(dispinit version 4)", srv.port).startswith(b"(server_param ")
            watch.stop()
            alive = srv.alive()
        finally:
            for s in socks:
                s.close()
    cyc = cycle_figures([t for t in watch.times if wall0 <= t <= wall1])
    ok = (accepted == limit and refused == total - limit and other == silent == 0 and gone
          and left == accepted and back and alive and len(ports) == total and (short or cyc["lost"] == 0))
    return Result("monitors", ok, {
        "connections": total, "distinct_ports": len(ports), "max_monitors": limit,
        "accepted": accepted, "no_more_monitor": refused, "other_reply": other,
        "no_reply": silent, "seconds": round(wall1 - wall0, 1), "taken_off_after_close": left,
        "accepted_again": back, "cycles": cyc["cycles"], "lost_cycles": cyc["lost"],
        "mean_cycle_ms": cyc.get("mean_gap_ms"), "max_late_ms": cyc["max_late_ms"]})
