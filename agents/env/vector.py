"""``EnvVector``: K soccer envs stepped at once, each in its own process with its own server.

Why processes: one env is one Python process driving its clients in lockstep with its server,
so two envs in one process would take turns. Each worker process here builds its env (hence
its server, on free ports of its own) and answers ``reset`` and ``step`` over a pipe; the
caller sends every worker its actions before it waits for any answer, so the K servers and the
K workers run side by side.

An env whose episode ended is reset by its worker at once (unseeded: the next episode on the
same server), and the step's result carries that new episode's first observations and infos
in ``infos[i]["next"]``, so the caller always has the observations to act on.
"""

from __future__ import annotations

import multiprocessing as mp
import sys
import traceback
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection

from agents.env.server import EnvError

__all__ = ["EnvVector"]


def _worker(conn: Connection, make_env: Callable[[], object]) -> None:
    env = None
    try:
        env = make_env()
        conn.send(("ok", (env.possible_agents, {a: (env.observation_space(a),  # type: ignore[attr-defined]
                                                    env.action_space(a))  # type: ignore[attr-defined]
                                                for a in env.possible_agents})))  # type: ignore[attr-defined]
        while True:
            cmd, arg = conn.recv()
            if cmd == "reset":
                conn.send(("ok", env.reset(seed=arg)))  # type: ignore[attr-defined]
            elif cmd == "step":
                obs, rew, term, trunc, infos = env.step(arg)  # type: ignore[attr-defined]
                if not env.agents:  # type: ignore[attr-defined]
                    nxt = env.reset()  # type: ignore[attr-defined]
                    infos = {**infos, "next": nxt}
                conn.send(("ok", (obs, rew, term, trunc, infos)))
            elif cmd == "stats":
                server = env.server  # type: ignore[attr-defined]
                conn.send(("ok", {"cycles": env.cycles, "episodes": env.episodes,  # type: ignore[attr-defined]
                                  "port": server.address.port if server else None}))
            elif cmd == "close":
                break
    except (EOFError, KeyboardInterrupt):
        pass
    except Exception as e:  # noqa: BLE001 - reported to the caller, who raises it
        conn.send(("error", f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}"))
    finally:
        if env is not None:
            env.close()  # type: ignore[attr-defined]
        conn.close()


class EnvVector:
    """K envs made by ``make_env`` (a picklable callable under the ``spawn`` start method)."""

    def __init__(self, make_env: Callable[[], object] | Sequence[Callable[[], object]],
                 k: int | None = None) -> None:
        makers = list(make_env) if isinstance(make_env, Sequence) else [make_env] * (k or 1)
        ctx = mp.get_context("fork" if sys.platform == "linux" else "spawn")
        self.pipes: list[Connection] = []
        self.procs = []
        for mk in makers:
            parent, child = ctx.Pipe()
            p = ctx.Process(target=_worker, args=(child, mk), daemon=True)
            p.start()
            child.close()
            self.pipes.append(parent)
            self.procs.append(p)
        first = [self._answer(i) for i in range(len(self.pipes))]
        self.possible_agents, self._spaces = first[0]

    def __len__(self) -> int:
        return len(self.pipes)

    def observation_space(self, agent: str):
        return self._spaces[agent][0]

    def action_space(self, agent: str):
        return self._spaces[agent][1]

    def _answer(self, i: int):
        try:
            status, value = self.pipes[i].recv()
        except EOFError:
            raise EnvError(f"env worker {i} (pid {self.procs[i].pid}) died") from None
        if status != "ok":
            raise EnvError(f"env worker {i}: {value}")
        return value

    def _all(self, cmd: str, args: Sequence[object]) -> list:
        for pipe, arg in zip(self.pipes, args, strict=True):
            pipe.send((cmd, arg))
        return [self._answer(i) for i in range(len(self.pipes))]

    def reset(self, seed: int | None = None) -> list[tuple[dict, dict]]:
        """Every env's (observations, infos); env i gets ``seed + i`` when a seed is given."""
        return self._all("reset", [None if seed is None else seed + i
                                   for i in range(len(self.pipes))])

    def step(self, actions: Sequence[dict]) -> list[tuple]:
        """Every env's (obs, rewards, terminated, truncated, infos) for its action dict."""
        return self._all("step", list(actions))

    def stats(self) -> list[dict]:
        return self._all("stats", [None] * len(self.pipes))

    def close(self) -> None:
        for pipe in self.pipes:
            try:
                pipe.send(("close", None))
            except (BrokenPipeError, OSError):
                pass
        for p in self.procs:
            p.join(15)
            if p.is_alive():
                p.terminate()
                p.join(5)
        self.pipes, self.procs = [], []
