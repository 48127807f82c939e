"""``make soak``: the reliability checks, one line each (name, PASS/FAIL, measured figures).

``python -m bench.soak [--short] [--only NAME ...]``. Every check starts real
``rolesoccer-server`` processes on free 127.0.0.1 ports and stops them; the full run takes
about a quarter of an hour (the match alone is 6,000 real-time cycles: ten minutes). The exit
status is 1 when a check fails.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
import traceback

CHECKS = ["fuzz", "match", "kill", "signals", "monitors", "spoof"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench.soak", description=__doc__.splitlines()[0])
    ap.add_argument("--short", action="store_true", help="the quick versions (make test's)")
    ap.add_argument("--only", action="append", choices=CHECKS, metavar="NAME",
                    help=f"run only this check (repeatable): {', '.join(CHECKS)}")
    args = ap.parse_args(argv)
    failed = 0
    for name in args.only or CHECKS:
        t0 = time.perf_counter()
        try:
            result = importlib.import_module(f"bench.soak.{name}").run(short=args.short)
            line, ok = result.line(), result.ok
        except Exception:  # noqa: BLE001 - one broken check must not hide the others
            traceback.print_exc()
            line, ok = f"{name:9s} FAIL  (raised, see above)", False
        failed += not ok
        print(f"{line}  ({time.perf_counter() - t0:.0f} s)", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
