"""bench/client_bench.py replays a traced passing run through fresh agents: the replay must be
the run (every command the agents send equal to what they sent over the sockets), or its CPU
figure would measure something else."""

from __future__ import annotations

from pathlib import Path

from bench import client_bench
from tests.agents_harness import RCSS, needs_server

pytestmark = needs_server


def test_a_traced_run_replays_exactly(tmp_path: Path) -> None:
    if RCSS:
        import pytest

        pytest.skip("the traced run starts rolesoccer-server")
    traces = client_bench.record(tmp_path, episodes=2)
    files = sorted(traces.glob("client-*.trace"))
    assert len(files) == 4
    first = client_bench.Trace(files[0])
    assert first.argv and first.sent and first.received
    result = client_bench.measure(traces, rounds=1)
    assert sorted(result) == ["attacker1", "attacker2", "goalie", "trainer"]
    for name, r in result.items():
        assert r["sends_differing"] == 0, name
        assert r["cycles"] > 20 and r["cpu_us_per_cycle"] > 0, name


def test_a_changed_send_is_counted(tmp_path: Path) -> None:
    """The check is real: an agent that sends one command differently is caught."""
    if RCSS:
        import pytest

        pytest.skip("the traced run starts rolesoccer-server")
    traces = client_bench.record(tmp_path, episodes=1)
    trace = next(t for t in map(client_bench.Trace, traces.glob("client-*.trace"))
                 if t.name == "goalie")
    agent = trace.agent(tmp_path)
    act = agent.act
    calls = []

    def act_once_wrong() -> list[str]:
        cmds = act()
        calls.append(1)
        return ["(turn 1)", *cmds] if len(calls) == 10 else cmds

    agent.act = act_once_wrong
    _cpu, cycles, differ = client_bench.replay(trace, agent)
    assert cycles > 10 and differ == 1
