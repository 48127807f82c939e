"""``make capture RCSSSERVER=/path/to/rcssserver``: record references from a real rcssserver.

Each scenario is played twice on the given server (or as many times as its ``runs`` field asks);
the runs are stored with the scenario's fingerprint and the server's version line in
``tests/data/rcss19/differential/<name>.json``. Fields that differ between the runs are the
random ones (``compare.py``).

    python -m tests.differential.capture --server /path/to/rcssserver [--runs 2] [name ...]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

from tests.differential import store
from tests.differential.runner import ScenarioError, play, schedule_signature
from tests.differential.scenarios import ALL, BY_NAME


def server_version(server: str) -> str:
    try:
        out = subprocess.run([server, "--version"], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"unknown ({e})"
    lines = (out.stdout + out.stderr).strip().splitlines()
    return lines[0] if lines else "unknown"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--server", required=True, help="the rcssserver binary")
    ap.add_argument("--runs", type=int, default=2)
    ap.add_argument("names", nargs="*", help="scenarios (default: all)")
    args = ap.parse_args(argv)
    unknown = [n for n in args.names if n not in BY_NAME]
    if unknown:
        print(f"capture: unknown scenario {unknown[0]}", file=sys.stderr)
        return 2
    version = server_version(args.server)
    failed = 0
    for sc in [BY_NAME[n] for n in args.names] or ALL:
        t0 = time.monotonic()
        try:
            want = max(args.runs, sc.get("runs", 0))
            runs = [play(sc, [args.server])]
            tries = 0
            while len(runs) < want and tries < 5 * want:
                # every run with the lcm clock where the first had it (runner.schedule_signature)
                tries += 1
                run = play(sc, [args.server])
                if schedule_signature(run) == schedule_signature(runs[0]):
                    runs.append(run)
            if len(runs) < want:
                raise ScenarioError("not enough runs with the first one's see schedule")
        except ScenarioError as e:
            print(f"{sc['name']}: FAILED {e}")
            failed += 1
            continue
        store.save(sc["name"], {"scenario": sc, "fingerprint": store.fingerprint(sc),
                                "server": version, "runs": runs})
        n = sum(len(v) for v in runs[0].values())
        print(f"{sc['name']}: {n} datagrams per run, {time.monotonic() - t0:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
