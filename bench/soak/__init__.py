"""``make soak``: reliability checks against real server processes (see docs/reliability.md).

One module per check (fuzz, match, kill, signals, monitors, spoof), each with
``run(short: bool) -> common.Result``; ``python -m bench.soak`` runs them.
"""
