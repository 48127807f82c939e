"""The synch think phase reads everything before it calls a cycle missed.

When the server has the thread to itself it blocks in its poller and reads only the sockets the
block reported. A server frozen by an RL env (SIGSTOP) can come back past its 1.25 s deadline
with the (done)s already in its sockets: it must read them then, not count the cycle missed.
A fake poller and stadium stand for the real ones; trio's MockClock moves the clock.
"""

from __future__ import annotations

import trio
import trio.testing

from server import timer as T


class _Client:
    connected = True

    def __init__(self) -> None:
        self.done = False


class _Poller:
    def __init__(self, clock: trio.testing.MockClock) -> None:
        self.clock = clock
        self.blocks = 0

    def block(self, timeout: float) -> list:
        # frozen for 2 s (past the deadline), and woken with nothing reported
        self.blocks += 1
        self.clock.jump(2.0)
        return []


class _World:
    time = 5


class _Stadium:
    def __init__(self, clock: trio.testing.MockClock) -> None:
        self.world = _World()
        self.poller = _Poller(clock)
        self.client = _Client()
        self.logged: list[str] = []
        self.full_reads = 0

    def think_targets(self) -> list[_Client]:
        return [self.client]

    def send(self, client: _Client, text: str) -> None:
        pass

    def recv(self, ready=None) -> int:
        if ready is None:  # a full read finds the (done) that came in meanwhile
            self.full_reads += 1
            self.client.done = True
        return 0

    def log(self, msg: str) -> None:
        self.logged.append(msg)


def test_a_thawed_server_reads_its_dones_before_calling_the_cycle_missed() -> None:
    clock = trio.testing.MockClock()
    st = _Stadium(clock)
    state = {"missed": 0, "yielded": 0.0, "own_thread": True}

    async def main() -> bool:
        return await T.think_phase(st, state)

    assert trio.run(main, clock=clock) is False
    assert st.poller.blocks == 1 and st.full_reads == 1
    assert state["missed"] == 0
    assert not [m for m in st.logged if "missed" in m]


def test_a_cycle_whose_done_never_comes_is_missed() -> None:
    clock = trio.testing.MockClock()
    st = _Stadium(clock)
    st.recv = lambda ready=None: 0  # nothing ever arrives
    state = {"missed": 0, "yielded": 0.0, "own_thread": True}

    async def main() -> bool:
        return await T.think_phase(st, state)

    assert trio.run(main, clock=clock) is False
    assert state["missed"] == 1
    assert st.logged == ["Someone missed a cycle at 5"]
