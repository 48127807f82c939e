"""signals: SIGINT, SIGTERM or SIGHUP at a random cycle of a logged game; logs parse back.

Each run: a synch-mode server with game and text logging on, a v15 player that dashes and
answers every think, a trainer that starts play_on; at a random cycle (1-80) the server gets
the signal (and in the "double" runs a second one 0-30 ms later, during the shutdown). Pass: exit
status 0, the closing "Game Results" block with its Score line on stdout, and the .rcg and .rcl
read back by the project's readers (tests/rcglog.py), the .rcg ending with its team line.
"""

from __future__ import annotations

import random
import re
import shutil
import signal
import tempfile
import time
from pathlib import Path

from bench.soak.common import Result, SoakServer, Udp
from tests.rcglog import read_rcg, read_rcl

SIGNALS = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP]
_RESULTS = re.compile(r"\nGame Results:\n.*\n\t'Solo' vs null\n\tScore: 0 - 0\n", re.S)


def _play(srv: SoakServer, cycles: int) -> bool:
    player, trainer = Udp(), Udp()
    try:
        player.hello("(init Solo (version 15))", srv.port)
        trainer.hello("(init (version 15))", srv.coach_port)
        trainer.send("(change_mode play_on)")
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            data = player.recv(5)
            if data is None:
                break
            if data.startswith(b"(think)"):
                player.send("(dash 50)(done)")
            if data.startswith(f"(sense_body {cycles} ".encode()):
                return True
        return False
    finally:
        player.close()
        trainer.close()


def one(sig: signal.Signals, cycles: int, second: signal.Signals | None, rng: random.Random
        ) -> tuple[bool, str]:
    logs = Path(tempfile.mkdtemp(prefix="rolesoccer-soak-logs-"))
    params = ["server::synch_mode=true", "server::coach=true", "server::game_logging=true",
              "server::text_logging=true", f"server::game_log_dir={logs}",
              f"server::text_log_dir={logs}", "server::keepaway_logging=false"]
    try:
        with SoakServer(params, seed=rng.randrange(1 << 30)) as srv:
            if not _play(srv, cycles):
                return False, "the game never reached the cycle"
            srv.proc.send_signal(sig)
            if second is not None:
                time.sleep(rng.uniform(0.0, 0.03))
                if srv.alive():
                    srv.proc.send_signal(second)
            rc = srv.proc.wait(20)
            out = srv.output()
        rcg = [p for p in logs.iterdir() if p.suffix == ".rcg"]
        rcl = [p for p in logs.iterdir() if p.suffix == ".rcl"]
        if rc != 0 or not _RESULTS.search(out) or len(rcg) != 1 or len(rcl) != 1:
            tail = " | ".join(out.strip().splitlines()[-3:])
            return False, f"rc={rc} logs={sorted(p.name for p in logs.iterdir())} out: {tail}"
        game = read_rcg(rcg[0])
        read_rcl(rcl[0])
        last_line = rcg[0].read_text().splitlines()[-1]
        ok = bool(game.shows) and last_line.startswith("(team ") and \
            game.shows[-1].time >= cycles - 1
        return ok, f"shows={len(game.shows)}"
    except Exception as exc:  # noqa: BLE001 - a broken log is this check's finding
        return False, repr(exc)
    finally:
        shutil.rmtree(logs, ignore_errors=True)


def run(short: bool = False) -> Result:
    rng = random.Random(15)
    # short: one run of a random signal and one double (a server start costs seconds)
    plan = [(rng.choice(SIGNALS), None)] if short else [(s, None) for s in SIGNALS] * 4
    plan += [(rng.choice(SIGNALS), rng.choice(SIGNALS)) for _ in range(1 if short else 3)]
    passed, failures, at = 0, [], []
    for sig, second in plan:
        cycles = rng.randint(1, 80)
        at.append(cycles)
        ok, why = one(sig, cycles, second, rng)
        passed += ok
        if not ok:
            failures.append(f"{sig.name}{'+' + second.name if second else ''}@{cycles}:{why}")
    return Result("signals", passed == len(plan), {
        "runs": len(plan), "parsed_ok": passed,
        "double_signal_runs": sum(1 for _, s in plan if s is not None),
        "cycles": f"{min(at)}-{max(at)}", "failures": failures or "none"})
