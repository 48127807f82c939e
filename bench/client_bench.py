"""The clients' own CPU per cycle: a traced passing run replayed through the same agents.

In a live run a client's CPU is its brain (parsing, world model, decision) plus its socket
waits, and on a shared 2-core machine both swing with whatever else runs. So this benchmark
records one seeded role-design run with ``ROLESOCCER_CLIENT_TRACE`` (every datagram each
client received and sent, after its command line), then feeds each client's received
datagrams to a fresh agent built from that command line, as ``agents.client._drive`` does,
without sockets. It checks that the agent sends exactly what it sent in the run (the replay
is the run) and reports the CPU per cycle (``time.process_time``, median of the rounds).
Runs alone: ``python bench/client_bench.py [EPISODES] [ROUNDS]``; ``--replay DIR`` replays
traces recorded before (for comparing two versions of the agents on the same traces).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

EPISODES = 60
ROUNDS = 5


def record(folder: Path, episodes: int = EPISODES) -> Path:
    """A seeded role-design run with every client traced; returns the trace folder."""
    from coach.cli import main

    traces = folder / "traces"
    traces.mkdir(parents=True, exist_ok=True)
    old = os.environ.get("ROLESOCCER_CLIENT_TRACE")
    os.environ["ROLESOCCER_CLIENT_TRACE"] = str(traces)
    try:
        status = main(["train", "passing", "--design", "role", "--episodes", str(episodes),
                       "--seed", "3", "--out", str(folder / "run"), "--no-progress"])
    finally:
        if old is None:
            os.environ.pop("ROLESOCCER_CLIENT_TRACE", None)
        else:
            os.environ["ROLESOCCER_CLIENT_TRACE"] = old
    if status != 0:
        raise RuntimeError(f"the traced passing run failed with status {status}")
    return traces


class Trace:
    """One client's trace: its command line, then what it received and sent, in order."""

    def __init__(self, path: Path) -> None:
        lines = path.read_text(encoding="latin-1").split("\n")
        if not lines or not lines[0].startswith("## "):
            raise ValueError(f"{path}: no command line (traced by an older client?)")
        self.argv: list[str] = json.loads(lines[0][3:])
        self.received: list[str] = []
        self.sent: list[str] = []
        for line in lines[1:]:
            if line.startswith(">> "):
                self.sent.append(line[3:])
            elif line:
                self.received.append(line)
        self.name = Path(self.argv[0]).stem
        # the attackers by the number the init reply gave them: "(init l 1 before_kick_off)"
        reply = self.received[0].split() if self.received else []
        number = reply[2] if len(reply) > 2 and reply[0] == "(init" else ""
        self.key = self.name + (number if self.name == "attacker" else "")

    def agent(self, scratch: Path) -> object:
        """A fresh agent as the traced process built it; its files go to ``scratch``."""
        if self.name == "attacker":
            from agents.passing import attacker as mod

            ns = _parsed(mod, self.argv[1:])
            ns.out = scratch
            mod.warm_up()
            return mod.PassingAttacker(mod.config_from_args(ns))
        if self.name == "goalie":
            from agents import goalie as mod

            ns = _parsed(mod, self.argv[1:])
            return mod.Goalie(ns.team, ns.version, track_shots=ns.track_shots)
        if self.name == "trainer":
            from coach import trainer as mod

            ns = _parsed(mod, self.argv[1:])
            return mod.PassingTrainer(mod.TrainerConfig(
                design=ns.design, episodes=ns.episodes, seed=ns.seed, max_cycles=ns.max_cycles,
                out_csv=scratch / "trainer.csv", state_out=None, resume=None))
        raise ValueError(f"no replay for {self.argv[0]}")


def _parsed(module: object, args: list[str]) -> argparse.Namespace:
    """``args`` read by the client module's own option parser (its ``add_arguments``)."""
    ap = argparse.ArgumentParser()
    module.add_arguments(ap)  # type: ignore[attr-defined]
    return ap.parse_args(args)


def replay(trace: Trace, agent: object) -> tuple[float, int, int]:
    """Drive ``agent`` with the trace's datagrams through the live loop's own steps
    (``agents.client.take_datagram`` and ``datagrams_to_send``); returns (CPU seconds, cycles,
    sends that differ from the run's)."""
    from agents.client import ClientStats, datagrams_to_send, take_datagram
    from agents.sensors import parse_datagram

    out: list[str] = []
    send = out.append
    received = trace.received
    t0 = time.process_time()
    send(agent.init_message())
    for head, rec in parse_datagram(received[0]):
        if head in ("init", "ok"):
            agent.on_init(rec)
        else:
            agent.on_message(head, rec)
    for cmd in agent.after_init():
        send(cmd)
    stats = ClientStats()
    for text in received[1:]:  # agents.client._drive's loop, without the socket
        if agent.finished:
            break
        act_now = take_datagram(agent, text, stats)
        if agent.finished:
            if agent.bye_on_finish:
                send("(bye)")
            break
        if act_now:
            out.extend(datagrams_to_send(agent))
    cpu = time.process_time() - t0
    cycles = stats.thinks
    n = min(len(out), len(trace.sent))
    differ = sum(1 for a, b in zip(out[:n], trace.sent[:n], strict=True) if a != b)
    return cpu, cycles, differ + abs(len(out) - len(trace.sent))


def _fresh_caches() -> None:
    """Empty the readers' caches, as a new client process starts (the rounds run in one)."""
    from agents import sensors
    from protocol import sexp

    for name in ("_SUBS", "_NAMES", "_NUMS", "_GLOBAL"):  # _GLOBAL: older checkouts' readers
        cache = getattr(sensors, name, None)
        if isinstance(cache, dict):
            cache.clear()
    sexp._CACHE.clear()


def measure(traces: Path, rounds: int = ROUNDS) -> dict:
    """Each traced client replayed ``rounds`` times, the clients in turn, after one round that
    is not counted (imports, first calls): µs of CPU per cycle (median)."""
    clients = [Trace(p) for p in sorted(traces.glob("client-*.trace"))]
    per_cycle: dict[str, list[float]] = {c.key: [] for c in clients}
    result: dict[str, dict] = {}
    for r in range(rounds + 1):
        for trace in clients:
            with tempfile.TemporaryDirectory() as tmp:
                agent = trace.agent(Path(tmp))
                _fresh_caches()
                cpu, cycles, differ = replay(trace, agent)
            if r:
                per_cycle[trace.key].append(cpu / max(1, cycles) * 1e6)
            result[trace.key] = {"cycles": cycles, "sends_differing": differ}
    for key, values in per_cycle.items():
        result[key]["cpu_us_per_cycle"] = round(statistics.median(values), 1)
    return dict(sorted(result.items()))


def run(episodes: int = EPISODES, rounds: int = ROUNDS) -> dict:
    """The ``make bench`` section: one line a client, and the replay's check."""
    with tempfile.TemporaryDirectory() as tmp:
        result = measure(record(Path(tmp), episodes), rounds)
    out: dict[str, object] = {f"{k}_cpu_us_per_cycle": r["cpu_us_per_cycle"]
                              for k, r in result.items()}
    out["replayed_cycles"] = max(r["cycles"] for r in result.values())
    out["sends_differing_from_the_run"] = sum(r["sends_differing"] for r in result.values())
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("episodes", nargs="?", type=int, default=EPISODES)
    ap.add_argument("rounds", nargs="?", type=int, default=ROUNDS)
    ap.add_argument("--replay", type=Path, default=None,
                    help="replay the traces in this folder instead of recording a run")
    ap.add_argument("--keep", type=Path, default=None,
                    help="record into this folder and keep its traces")
    a = ap.parse_args(argv)
    if a.replay is not None:
        result = measure(a.replay, a.rounds)
    elif a.keep is not None:
        result = measure(record(a.keep, a.episodes), a.rounds)
    else:
        result = run(a.episodes, a.rounds)
    print(json.dumps(result, indent=2))
    if "sends_differing_from_the_run" in result:  # run()'s flat summary
        return 1 if result["sends_differing_from_the_run"] else 0
    return 1 if any(r["sends_differing"] for r in result.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
