"""The synch timer's precomputed plan fires what the tick-by-tick schedule fires.

``server.timer.synch_plan`` replaces the per-tick counter walk of ``_Schedule`` by a list of
one period's ticks. Both are run here side by side over generated parameter sets, for several
periods, and must give the same phases, in the same order, at the same ticks, with the think
phase in the same places; where no plan is made, the timer keeps the tick-by-tick loop.
"""

from __future__ import annotations

import trio
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol import params as P
from server import timer as T


class _Stadium:
    """Counts what run_synch calls, and stops after a number of steps."""

    def __init__(self, sp) -> None:
        self.sp = sp
        self.alive = True
        self.players: dict = {}
        self.calls: list[str] = []
        self._errors_seen: set[str] = set()
        for name in (*T._PHASES, "end_think_phase"):
            setattr(self, name, self._note(name))

    def _note(self, name: str):
        def phase() -> None:
            self.calls.append(name)

        phase.__name__ = name
        return phase


async def _think(stadium, state) -> bool:
    stadium.calls.append("think")
    return False


def _both(sp, steps: int) -> tuple[list[str], list[str]]:
    """The phases run_synch calls over ``steps`` steps, with its plan and tick by tick."""
    real_plan, real_think = T.synch_plan, T.think_phase
    T.think_phase = _think
    try:
        planned = _Stadium(sp)
        trio.run(T.run_synch, planned, steps)
        T.synch_plan = lambda sp: None
        walked = _Stadium(sp)
        trio.run(T.run_synch, walked, steps)
    finally:
        T.synch_plan, T.think_phase = real_plan, real_think
    return planned.calls, walked.calls


def test_run_synch_on_the_plan_calls_what_the_tick_by_tick_loop_calls() -> None:
    planned, walked = _both(P.server_params({"synch_mode": True}), 10)
    assert planned == walked
    assert planned.count("new_simulator_step") == 10
    assert planned.count("think") == 10


steps = st.sampled_from([10, 20, 30, 40, 50, 60, 100, 150, 200])


@settings(max_examples=300, deadline=None)
@given(sim=steps, sb=steps, send=steps, cv=steps,
       synch_offset=st.integers(0, 99), synch_see_offset=st.integers(0, 99))
def test_plan_fires_what_the_schedule_fires(sim, sb, send, cv, synch_offset,
                                             synch_see_offset) -> None:
    sp = P.server_params({"synch_mode": True, "simulator_step": sim, "sense_body_step": sb,
                          "send_step": send, "send_vi_step": cv, "synch_offset": synch_offset,
                          "synch_see_offset": synch_see_offset})
    if T.synch_plan(sp) is None:  # the timer then walks tick by tick: nothing to compare
        return
    # four lcm periods: the first, its repeat, and two more that must repeat it too
    planned, walked = _both(sp, 4 * int(sp.lcm_step) // sim)
    assert planned == walked


def test_the_default_parameters_have_a_plan() -> None:
    first, repeat = T.synch_plan(P.server_params({"synch_mode": True}))
    # rcssserver's defaults: 100 ms cycles, visual ticks every 37.5 ms, the think phase at
    # 60 ms; the first period also fires the v18 synch see at offset 0 at its first tick
    assert first[0] == (("send_synch_visuals",), False)
    assert sum(think for _, think in repeat) == 3
    assert sum("new_simulator_step" in fired for fired, _ in repeat) == 3
