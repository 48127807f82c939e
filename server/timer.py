"""rcssserver's two timers: the schedule on which the stadium's phases run.

Both walk a virtual clock in 10 ms ticks (``TIMEDELTA``) over one ``lcm_step`` and fire each
phase when its period comes round, exactly as rcssserver's SynchTimer and StandardTimer do, so
the order of datagrams a client sees is the same: a simulation step every ``sim_step``,
sense_body every ``sense_body_step``, a visual check every ``send_step / 4`` (each player sends
a ``see`` every ``visual_send_interval`` checks), v18 synch visuals at ``synch_see_offset``
after each step, coach visuals every ``coach_visual_step``, and in synch mode the think phase at
``synch_offset``.

In synch mode no tick sleeps, and ticks where nothing can come due are skipped in one step
(``_Schedule.next_tick``): the clock only waits inside the think phase for every ``(done)``
(at most 1.25 s; after more than 20 missed cycles in a row the server stops), and before
kick-off each think phase first sleeps 50 ms, as rcssserver does. In real time each tick sleeps
to its deadline and datagrams are read every ``recv_step``.
"""

from __future__ import annotations

import math
from typing import Any

import trio

from server.stadium import Stadium

__all__ = ["run_synch", "run_realtime", "think_phase", "TIMEDELTA"]

TIMEDELTA = 10.0  # ms
MAX_MSEC_WAITED = 25 * 50
MAX_CYCLES_MISSED = 20
# synch mode: the think phase waits for (done) by blocking in the poller for at most BLOCK_S at
# a time, and yields to trio (signals) when YIELD_S have passed since it last did
BLOCK_S = 0.05
YIELD_S = 0.02


def _run(stadium: Stadium, phase: Any) -> None:
    """Run one phase of one cycle. A bug that some input drove the world into (a ball the
    trainer moved to nan, say) must not end the match: as for a datagram handler's bug, the
    exception is said once per kind and the game goes on (the fuzz soak check counts these
    lines as failures, so they are found, not hidden)."""
    try:
        phase()
    except Exception as exc:  # noqa: BLE001 - one broken phase never stops the server
        key = f"{type(exc).__name__}: {exc}"
        if key not in stadium._errors_seen:
            stadium._errors_seen.add(key)
            stadium.log(f"error in cycle phase {phase.__name__} at {stadium.world.time}: "
                        f"{key} (the game goes on)")


class _Schedule:
    """The counters both timers keep (c_simt, c_sbt, c_sent, c_svt, c_synch, c_synch_see)."""

    def __init__(self, sp: Any) -> None:
        self.sp = sp
        self.lcm = float(sp.lcm_step)
        self.sim = float(sp.simulator_step)
        self.sb = float(sp.sense_body_step)
        self.send = float(sp.send_step)
        self.cv = float(sp.send_vi_step)  # coachVisualStep()
        self.q_simt = int(self.lcm / self.sim)
        self.q_sent = int(self.lcm / self.send * 4)
        self.q_sbt = int(self.lcm / self.sb)
        self.q_svt = int(self.lcm / self.cv)
        self.c_simt = self.c_sbt = self.c_sent = self.c_svt = 1
        self.c_synch = self.c_synch_see = 1
        self.sent_synch_see = False
        self.steps = 0

    def next_tick(self, lcmt: float, think_at: float) -> float:
        """The first tick after ``lcmt`` at which a phase, the think phase (``think_at``) or the
        end of the ``lcm_step`` can come due (synch mode).

        Why: with a 100 ms step the virtual clock walks ten 10 ms ticks a cycle and most fire
        nothing; rcssserver's SynchTimer spends nothing on them, ours spent a Python loop pass
        and five comparisons on each. Jumping straight to the tick the unchanged comparisons
        will next pass leaves every phase at the tick (and in the order) it fired at before:
        clock values are whole multiples of ``TIMEDELTA``, exact in floating point, and a
        threshold that cannot be placed (not finite) falls back to the next tick.
        """
        thr = min(self.sim * self.c_simt, self.sb * self.c_sbt, self.send * 0.25 * self.c_sent,
                  self.cv * self.c_svt, think_at, self.lcm)
        if not self.sent_synch_see:
            thr = min(thr, self.sim * (self.c_synch_see - 1) + float(self.sp.synch_see_offset))
        step = lcmt + TIMEDELTA
        if not (thr < math.inf) or thr <= step:  # NaN, inf, or due at the very next tick
            return step
        k = math.ceil(thr / TIMEDELTA)
        while (k - 1) * TIMEDELTA >= thr:  # guard the division's rounding both ways
            k -= 1
        while k * TIMEDELTA < thr:
            k += 1
        return max(step, k * TIMEDELTA)

    def phases(self, stadium: Stadium, lcmt: float) -> None:
        """The phases both timers share, in rcssserver's order: step, sense_body, visuals,
        synch visuals, coach visuals (each when its period has come round)."""
        if lcmt >= self.sim * self.c_simt:
            _run(stadium, stadium.new_simulator_step)
            self.steps += 1
            self.c_simt = 1 if self.q_simt <= self.c_simt else self.c_simt + 1
            self.sent_synch_see = False
        if lcmt >= self.sb * self.c_sbt:
            _run(stadium, stadium.send_sense_body)
            self.c_sbt = int(math.floor(lcmt / self.sb))
            self.c_sbt = 1 if self.q_sbt <= self.c_sbt else self.c_sbt + 1
        if lcmt >= self.send * 0.25 * self.c_sent:
            _run(stadium, stadium.send_visuals)
            self.c_sent = int(math.floor(lcmt / (self.send * 0.25)))
            self.c_sent = 1 if self.q_sent <= self.c_sent else self.c_sent + 1
        if not self.sent_synch_see and lcmt >= (self.sim * (self.c_synch_see - 1)
                                                + float(self.sp.synch_see_offset)):
            _run(stadium, stadium.send_synch_visuals)
            self.c_synch_see += 1
            self.sent_synch_see = True
        if lcmt >= self.cv * self.c_svt:
            _run(stadium, stadium.send_coach_messages)
            self.c_svt = int(math.floor(lcmt / self.cv))
            self.c_svt = 1 if self.q_svt <= self.c_svt else self.c_svt + 1

    def advance(self, stadium: Any, lcmt: float) -> tuple[float, bool]:
        """One pass of SynchTimer::run's loop: the next tick, the phases due at it, and
        whether the think phase follows (its counter then moves on)."""
        lcmt = self.next_tick(lcmt, self.sim * (self.c_synch - 1) + float(self.sp.synch_offset))
        self.phases(stadium, lcmt)
        think = lcmt >= self.sim * (self.c_synch - 1) + float(self.sp.synch_offset)
        if think:
            self.c_synch += 1
        return lcmt, think

    def restart(self, lcmt: float) -> float:
        """The end of an ``lcm_step``: the clock and the think and synch-see counters start
        again (the others wrap by themselves); ``lcmt`` unchanged before it."""
        if lcmt < self.lcm:
            return lcmt
        self.c_synch = 1
        self.c_synch_see = 1
        return 0.0

    def state(self) -> tuple:
        return (self.c_simt, self.c_sbt, self.c_sent, self.c_svt, self.c_synch,
                self.c_synch_see, self.sent_synch_see)


_PHASES = ("new_simulator_step", "send_sense_body", "send_visuals", "send_synch_visuals",
           "send_coach_messages")
_MAX_PLAN_TICKS = 100_000


class _Recorder:
    """Stands in for the stadium while :func:`synch_plan` runs the schedule dry: each phase
    only notes its name."""

    def __init__(self) -> None:
        self.fired: list[str] = []
        for name in _PHASES:
            setattr(self, name, self._note(name))

    def _note(self, name: str) -> Any:
        def phase() -> None:
            self.fired.append(name)

        phase.__name__ = name
        return phase


Plan = tuple[tuple[tuple[str, ...], bool], ...]


def synch_plan(sp: Any) -> tuple[Plan, Plan] | None:
    """The synch timer's ticks worked out once: the first ``lcm_step`` and the one every later
    period repeats, each a list of (the phases that fire at a tick, in order; whether the think
    phase follows).

    Why: the counters (``_Schedule``) depend on nothing but the parameters and the clock, so
    once a period ends with the counters where the one before ended, every period after fires
    the same sequence; walking it from a list saves the comparisons and counter updates of
    every tick (most of the timer's own cost per cycle). The first period is its own (the
    v18 synch see at offset 0 fires at its first tick only). The dry run is checked: if the
    second period does not end where the first did, or a period does not end, there is no
    plan and the timer works tick by tick as before.
    """
    s = _Schedule(sp)
    rec = _Recorder()
    periods: list[tuple[Plan, tuple]] = []
    lcmt = 0.0
    for _period in range(2):
        ticks: list[tuple[tuple[str, ...], bool]] = []
        for _ in range(_MAX_PLAN_TICKS):
            rec.fired.clear()
            lcmt, think = s.advance(rec, lcmt)
            ticks.append((tuple(rec.fired), think))
            if lcmt >= s.lcm:
                lcmt = s.restart(lcmt)
                break
        else:
            return None
        periods.append((tuple(ticks), s.state()))
    (first, end1), (repeat, end2) = periods
    return (first, repeat) if end1 == end2 else None


async def think_phase(stadium: Stadium, state: dict[str, float]) -> bool:
    """Stadium::doSendThink: send ``(think)``, read datagrams until every ``(done)`` is in.

    Returns True when the server must shut down (too many missed cycles).

    When the server has the thread to itself (``state["own_thread"]``, the real server), the
    wait blocks in the poller, not in trio (see ``Poller.block``). Trio still gets the thread
    every ``YIELD_S`` of wall time, and at the latest after each ``BLOCK_S`` of waiting, so a
    SIGTERM is seen within about 50 ms, and with no client at all the loop still yields.
    Otherwise (a test that runs clients as tasks of the same trio run, or under a mock clock)
    it waits through trio, which lets those tasks run and the clock jump.

    The phase reads the run's clock through its bound ``current_time`` (one Python call, the
    same times as ``trio.current_time``, which is three and was made three to six times a
    cycle; a test's MockClock is that clock too).
    """
    w = stadium.world
    poller = stadium.poller
    own = bool(state.get("own_thread"))
    clock = trio.lowlevel.current_clock().current_time
    waited = w.time <= 0
    if waited:
        await trio.sleep(0.05)
        state["yielded"] = clock()
    targets = stadium.think_targets()
    for c in targets:
        c.done = False
        stadium.send(c, "(think)")
    start = clock()
    deadline = start + MAX_MSEC_WAITED / 1000.0
    # Blocking in the poller, the first read waits for what the block reports (the (think)s
    # have only just gone out: an answer already there is reported at once), and each later
    # read takes the sockets the block found ready (see Poller.drain). With nobody to wait for,
    # the one read is a full drain: it is what takes in a newcomer's init.
    waiting = any(c.connected for c in targets)
    ready: list[tuple[int, int]] | None = [] if own and waiting else None
    while True:
        if ready is None or ready:
            stadium.recv(ready)
        for c in targets:  # all(c.done or not c.connected ...), without a generator a pass
            if not c.done and c.connected:
                break
        else:
            state["missed"] = 0
            # Yield to trio now and then even when nobody is waited for (no clients: the
            # loop would otherwise never give the signal watcher a chance).
            if own and clock() - state.get("yielded", 0.0) >= YIELD_S:
                await trio.lowlevel.checkpoint()
                state["yielded"] = clock()
            elif not own and not waited:
                await trio.lowlevel.checkpoint()
            return False
        now = clock()
        if now >= deadline:
            if ready is not None:
                # The last read took only what a block reported (or nothing, right after the
                # thinks): read everything before calling the cycle missed. A server frozen
                # by an env (SIGSTOP) while its clients' (done)s came in finds them here, as
                # it did when every pass began with a full read.
                ready = None
                continue
            if w.time > 0:
                state["missed"] += 1
                stadium.log(f"Someone missed a cycle at {w.time}")
            if state["missed"] > MAX_CYCLES_MISSED:
                stadium.log("Waiting too long for clients! Exiting")
                return True
            return False
        waited = True
        if not own:
            await poller.wait(deadline - now)  # other tasks of this trio run may be the clients
            continue
        ready = poller.block(min(deadline - now, BLOCK_S))
        if not ready or now - state.get("yielded", 0.0) >= YIELD_S:
            await trio.lowlevel.checkpoint()
            state["yielded"] = clock()


async def run_synch(stadium: Stadium, max_cycles: int | None = None, *,
                    own_thread: bool = False) -> None:
    """SynchTimer::run. ``max_cycles`` stops after that many simulation steps (for tests).
    ``own_thread``: nothing else runs in this trio run but the signal watcher (see
    :func:`think_phase`)."""
    s = _Schedule(stadium.sp)
    sp = stadium.sp
    lcmt = 0.0
    state: dict[str, float] = {"missed": 0, "yielded": trio.current_time(),
                               "own_thread": own_thread}
    plan = synch_plan(sp)
    if plan is not None:
        await _run_plan(stadium, plan, state, max_cycles)
        return
    while stadium.alive:
        lcmt, think = s.advance(stadium, lcmt)
        if max_cycles is not None and s.steps >= max_cycles:
            return
        if think:
            await _think(stadium, state)
        lcmt = s.restart(lcmt)


async def _run_plan(stadium: Stadium, plan: tuple[Plan, Plan], state: dict[str, float],
                    max_cycles: int | None) -> None:
    """run_synch's loop over a :func:`synch_plan`: the same phases at the same ticks, in the
    same order, with the same checks between them.

    Each tick's phases are looked up once, as bound methods, with whether one of them is the
    step; a tick where nothing fires and nobody thinks is passed over. Why: the timer's own
    calls (a name lookup per phase on every tick) were a good part of the
    Python calls of a training cycle.
    """
    steps = 0
    first, repeat = ([(tuple(getattr(stadium, n) for n in fired), "new_simulator_step" in fired,
                       think) for fired, think in period] for period in plan)
    period = first
    while True:
        for phases, stepping, think in period:
            if not stadium.alive:
                return
            if not phases and not think:
                continue
            for phase in phases:
                _run(stadium, phase)
            if stepping:
                steps += 1
                if max_cycles is not None and steps >= max_cycles:
                    return
            if think:
                await _think(stadium, state)
        period = repeat


async def _think(stadium: Stadium, state: dict[str, float]) -> None:
    if await think_phase(stadium, state):
        stadium.alive = False
    _run(stadium, stadium.end_think_phase)


async def run_realtime(stadium: Stadium, max_cycles: int | None = None) -> None:
    """StandardTimer::run: real 10 ms ticks; reads datagrams every recv_step."""
    s = _Schedule(stadium.sp)
    sp = stadium.sp
    recv_step = float(sp.recv_step)
    q_rect = int(s.lcm / recv_step)
    c_rect = 1
    lcmt = 0.0
    tick = TIMEDELTA / 1000.0
    last = trio.current_time()
    next_tick = last + tick
    while stadium.alive:
        await trio.sleep_until(next_tick)
        now = trio.current_time()
        # Like rcssserver, a late tick advances the virtual clock by the time really elapsed:
        # since the last tick, not since its deadline, which counted every tick's wake-up delay
        # twice and, on a loaded machine, ran the game 10-20% fast (cycles of 85 ms).
        elapsed_ms = round((now - last) * 1000.0, 6)  # no 9.999999 ms ticks from float noise
        last = now
        next_tick = max(next_tick + tick, now)
        lcmt += elapsed_ms
        if lcmt >= s.sim * s.c_simt:
            s.c_simt = int(math.floor(lcmt / s.sim))
            lcmt = s.sim * s.c_simt
        if lcmt >= recv_step * c_rect:
            stadium.recv()
            c_rect = int(math.floor(lcmt / recv_step))
            c_rect = 1 if q_rect <= c_rect else c_rect + 1
        s.phases(stadium, lcmt)
        if max_cycles is not None and s.steps >= max_cycles:
            return
        if lcmt >= s.lcm:
            lcmt = 0.0
            s.c_synch_see = 1
