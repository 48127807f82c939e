"""``make conform``: replay every stored rcssserver reference against ``rolesoccer-server``.

Prints one line per scenario with a mismatch (and its first differences), then the summary
``N scenarios, M values compared, K mismatched``; exits 1 on any mismatch, on a stale reference
(the scenario changed since its capture) or on a scenario without a reference.

    python -m tests.differential.conform [-v] [--server CMD] [name ...]
"""

from __future__ import annotations

import argparse
import os
import shlex
import signal
import sys
from concurrent.futures import ThreadPoolExecutor

from tests.differential import runner, store
from tests.differential.compare import Result, compare
from tests.differential.runner import (
    OtherSchedule,
    ScenarioError,
    our_server_command,
    play,
    schedule_signature,
)
from tests.differential.scenarios import ALL, BY_NAME

SEED = 1
# Runs until our server's lcm clock stands where rcssserver's stood (runner.schedule_signature).
# Each run lands on one of three phases: on a quiet machine the first almost always, on a loaded
# one any (seen: 2 runs in 8 on the reference's). A run on another phase stops after its first
# phases, so many attempts are cheap; (2/3)**40 leaves one failure in 10**7.
# The signature spans 40 phases: two lcm phases can agree for 12 and part later.
ATTEMPTS = 40
# On a quiet machine a run lands on the same phase nearly every time (see_timing_v18 with seed
# 1: 12 runs of 12 on the other one), so after a run on another phase the next waits a little
# before its first client, a different wait each time. The first run never waits: a wait lets
# the server idle through more pre-kick-off cycles, which can move its random draws
# (trainer_commands_v8's noise), and most scenarios need no second run.
DELAYS = (0.0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18, 0.21, 0.24, 0.27)


def check(name: str, command: list[str] | None = None) -> Result:
    """Play scenario ``name`` on our server (or ``command``) and compare it with its reference.

    When the only differences are random series whose presence rate fell outside the
    reference's (compare._series_check), the scenario is played once more with the next seed,
    and it passes only if that run is clean. Why: a seeded run is one fixed sample of each
    random series, and a conform run tests some two thousand of them, so now and then one sits
    far out by chance (trainer_commands_v8 on one of its lcm phases: a flag's velocity shown in
    14 of b1's 15 sees, where the draw is 0.47 on both servers and the reference shows it in 12
    of 30). A real difference in a rate shows again with another seed; a chance one does not.
    """
    sc = BY_NAME[name]
    ref = store.load(name)
    res = Result()
    if ref.get("fingerprint") != store.fingerprint(sc):
        res.mismatched = 1
        res.mismatches = ["stale reference: the scenario changed since capture; make capture"]
        return res
    first = _check_with_seed(sc, ref, command, SEED)
    if not first.mismatched or not _only_presence(first):
        return first
    again = _check_with_seed(sc, ref, command, SEED + 1)
    if not again.mismatched:
        return again
    first.mismatches = [*first.mismatches, *(f"(seed {SEED + 1}) {m}" for m in again.mismatches)]
    return first


def _only_presence(res: Result) -> bool:
    """Every difference of ``res`` is a random series' presence rate (and all are listed)."""
    return len(res.mismatches) == res.mismatched and all(
        m.startswith("random ") and ": present " in m for m in res.mismatches)


def _check_with_seed(sc: dict, ref: dict, command: list[str] | None, seed: int) -> Result:
    """One comparison of ``sc`` played with ``seed``, on the reference's lcm phase if a run
    lands there within ``ATTEMPTS``."""
    want = schedule_signature(ref["runs"][0])
    ours = None
    for attempt in range(ATTEMPTS):
        last = attempt == ATTEMPTS - 1  # the last run is played out and compared whatever it is
        try:
            ours = play(sc, command or our_server_command(), seed=seed,
                        signature=None if last else want,
                        start_delay=DELAYS[attempt % len(DELAYS)])
        except OtherSchedule:
            continue
        except ScenarioError as e:
            res = Result()
            res.mismatched = 1
            res.mismatches = [f"run failed: {e}"]
            return res
        if last or schedule_signature(ours) == want:  # a scenario shorter than the signature
            break
    return compare(ref["runs"], ours, period=sc.get("period"), chance_sees=sc.get("chance_sees"))

def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-v", "--verbose", action="store_true", help="list every scenario")
    ap.add_argument("--server", help="server command to check instead of ours")
    ap.add_argument("--show", type=int, default=8, help="differences shown per scenario")
    ap.add_argument("-j", "--jobs", type=int, default=min(2, os.cpu_count() or 1),
                    help="scenarios played at once (default: 2, or 1 on one core)")
    ap.add_argument("--list", action="store_true", help="print the scenarios as a Markdown table")
    ap.add_argument("names", nargs="*")
    args = ap.parse_args(argv)
    if args.list:
        print("| scenario | covers |\n|---|---|")
        for s in ALL:
            print(f"| `{s['name']}` | {s['covers']} |")
        return 0
    names = args.names or [s["name"] for s in ALL]
    command = shlex.split(args.server) if args.server else None

    def stop(signum: int, frame: object) -> None:
        # the scenarios run in threads that a signal does not stop: end their servers, then
        # the process, at once
        runner.stop_all_live()
        print(f"conform: stopped by signal {signum}", file=sys.stderr, flush=True)
        os._exit(128 + signum)

    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, stop)
    total = Result()
    missing = [n for n in names if n not in BY_NAME or not store.path_of(n).exists()]
    # scenarios are independent (each has its own server on its own ports): run a few at once
    pool = ThreadPoolExecutor(max_workers=max(1, args.jobs))
    futures = {n: pool.submit(check, n, command) for n in names if n not in missing}
    for name in names:
        if name in missing:
            print(f"{name}: no reference (make capture RCSSSERVER=...)")
            continue
        res = futures[name].result()
        total.compared += res.compared
        total.mismatched += res.mismatched
        if res.mismatched or args.verbose:
            print(f"{name}: {res.compared} compared, {res.mismatched} mismatched"
                  f" ({res.near} at the last digit, {res.random_series} random series)")
            for m in res.mismatches[: args.show]:
                print(f"    {m}")
    pool.shutdown()
    print(f"{len(names) - len(missing)} scenarios, {total.compared} values compared, "
          f"{total.mismatched} mismatched", flush=True)
    return 1 if total.mismatched or missing else 0


if __name__ == "__main__":
    sys.exit(main())
