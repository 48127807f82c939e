"""Bad input to the RL environments: actions outside their spaces, a server that dies."""

from __future__ import annotations

import os
import signal
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from agents.env import EnvError, ServerDied, passing_env
from agents.env.spaces import action_space, check_action
from tests.agents_harness import needs_server
from tests.serverproc import running_server

META = action_space("meta", "passing", "role")
PRIM = action_space("primitive", "passing", "role")

anything = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True)
    | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(
        st.sampled_from(["kind", "dash", "turn", "kick", "x"]), inner, max_size=4),
    max_leaves=8)


@settings(max_examples=80, deadline=None)
@given(anything)
def test_any_action_is_accepted_inside_its_space_or_refused_clearly(action) -> None:
    for space in (META, PRIM):
        try:
            out = check_action("attacker_1", space, action)
        except EnvError as e:
            assert str(e).startswith("attacker_1: action ") and "outside its space" in str(e)
            continue
        if space is META:
            assert 0 <= out < 5  # type: ignore[operator]
        else:
            assert 0 <= out["kind"] < 4  # type: ignore[index]


def test_sampled_actions_are_accepted() -> None:
    for space in (META, PRIM):
        space.seed(1)
        for _ in range(50):
            check_action("a", space, space.sample())


@needs_server
def test_bad_actions_are_one_clear_error_and_leave_the_env_working() -> None:
    env = passing_env(kind="role")
    try:
        obs, info = env.reset(seed=3)
        ok = {a: int(np.flatnonzero(info[a]["action_mask"])[0]) for a in env.agents}
        for bad, match in (({**ok, "attacker_1": 7}, r"attacker_1: action 7 is outside"),
                           ({**ok, "attacker_2": -1}, r"attacker_2: action -1 is outside"),
                           ({**ok, "attacker_1": "pass"}, r"attacker_1: action 'pass'"),
                           ({**ok, "attacker_1": 1.5}, r"attacker_1: action 1.5"),
                           ({**ok, "attacker_1": True}, r"attacker_1: action True"),
                           ({**ok, "keeper": 0}, r"unknown agents \['keeper'\]"),
                           ({"attacker_2": 0}, r"attacker_1 has no action"),
                           ([0, 1], r"dict of actions")):
            with pytest.raises(EnvError, match=match):
                env.step(bad)  # type: ignore[arg-type]
        obs, rew, term, trunc, info = env.step(ok)  # nothing was sent for the bad ones
        assert set(rew) == {"attacker_1", "attacker_2"}
    finally:
        env.close()
    with pytest.raises(EnvError, match="call reset"):
        env.step(ok)


@needs_server
def test_server_dying_mid_episode_is_named_and_reset_starts_another() -> None:
    env = passing_env(kind="t2", action="primitive", timeout=3.0)
    try:
        env.reset(seed=5)
        env.step({"attacker_1": {"kind": 3}})
        pid = env.server.proc.pid
        os.kill(pid, signal.SIGKILL)
        with pytest.raises(ServerDied, match=rf"rolesoccer-server \(pid {pid}, 127\.0\.0\.1:"
                                             r"\d+, trainer port \d+\) exited with status -9"):
            env.step({"attacker_1": {"kind": 3}})
        with pytest.raises(ServerDied, match="exited"):
            env.step({"attacker_1": {"kind": 3}})
        env.reset()  # a new server, a new episode
        assert env.server.proc.pid != pid
        _obs, _r, _te, _tr, info = env.step({"attacker_1": {"kind": 0, "dash": [50.0, 0.0]}})
        assert info["attacker_1"]["cycles"] == 1
    finally:
        env.close()


@needs_server
def test_a_server_given_by_address_or_by_command() -> None:
    with running_server(seed=4) as srv:  # synch mode, noise off (the reference setting)
        env = passing_env(kind="t2", address=("127.0.0.1", srv.port, srv.coach_port))
        try:
            env.reset(seed=1)
            env.reset(seed=2)  # a given server is never restarted, only its layouts reseeded
            assert env.server.proc is None and env.episodes == 2
            while env.agents:
                env.step({"attacker_1": 1})  # shoot until the episode ends
        finally:
            env.close()
        assert srv.proc.poll() is None  # and not stopped either
    env = passing_env(kind="t2", server_cmd=f"{sys.executable} -m server --no-conf")
    try:
        env.reset(seed=1)
        assert env.server.name.startswith(f"{sys.executable} (pid ")
        env.step({"attacker_1": 0})
    finally:
        env.close()
    with pytest.raises(EnvError, match="cannot run"):
        passing_env(server_cmd="/no/such/server").reset()
