"""The RL environments pass PettingZoo's and Gymnasium's own checkers, over real sockets.

Every env starts its own ``rolesoccer-server`` on free 127.0.0.1 ports (a seeded reset starts a
fresh one), connects its players and trainer in synch mode and stops everything on close.
"""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

from agents.env import EnvError, halffield_env, passing_env
from agents.env.single import SoccerGymEnv
from agents.env.vector import EnvVector
from tests.agents_harness import needs_server

pytestmark = needs_server


def test_passing_parallel_api() -> None:
    env = passing_env(kind="role")
    try:
        parallel_api_test(env, num_cycles=400)
        assert env.episodes == 3
    finally:
        env.close()


def test_passing_parallel_seed_test() -> None:
    parallel_seed_test(lambda: passing_env(kind="role"), num_cycles=40)


def test_gymnasium_check_env_task2() -> None:
    env = SoccerGymEnv()  # task 2 of 2 vs 1 passing: one learner, meta-actions
    try:
        check_env(env, skip_render_check=True)
        assert env.action_space.n == 3 and env.observation_space.n == 256
    finally:
        env.close()


def _episode(env, seed: int, actions) -> list:
    obs, info = env.reset(seed=seed)
    trace = [(obs, {a: (i["time"], i["needs_action"]) for a, i in info.items()})]
    k = 0
    while env.agents:
        obs, rew, term, trunc, info = env.step({a: actions(a, k) for a in env.agents})
        trace.append((obs, rew, term, trunc, {a: (i["time"], i["outcome"]) for a, i in
                                              info.items()}))
        k += 1
    return trace


def test_halffield_api_and_same_seed_same_episode() -> None:
    """Half field, continuous observations, primitives, noise on: PettingZoo's checker, then
    one seed's episode twice, bit for bit."""
    env = halffield_env(attackers=2, defenders=1, observation="features", action="primitive",
                        max_cycles=30)
    rng = np.random.default_rng(0)
    script = [{"kind": int(rng.integers(4)), "dash": [rng.uniform(0, 100), rng.uniform(-90, 90)],
               "turn": [rng.uniform(-90, 90)], "kick": [100.0, 0.0]} for _ in range(30)]
    try:
        assert env.possible_agents == ["attacker_1", "attacker_2"]
        assert env.observation_space("attacker_1").shape == (8 + 5 + 2 + 5 * 1 + 5 * 2 + 1,)
        parallel_api_test(env, num_cycles=100)
        a = _episode(env, 7, lambda agent, k: script[k])
        b = _episode(env, 7, lambda agent, k: script[k])
    finally:
        env.close()
    assert len(a) > 5
    for x, y in zip(a, b, strict=True):
        for u, v in zip(x, y, strict=True):
            if isinstance(u, dict) and u and isinstance(next(iter(u.values())), np.ndarray):
                assert all(np.array_equal(u[k], v[k]) for k in u)
            else:
                assert u == v


def test_options_are_checked() -> None:
    for bad in ({"task": "keepaway"}, {"kind": "t3"}, {"observation": "pixels"},
                {"action": "joystick"}, {"reward": "dense"}, {"max_cycles": 3}):
        with pytest.raises(EnvError, match="bad env option"):
            passing_env(**bad)
    with pytest.raises(EnvError, match="unknown colour"):
        passing_env(colour="red")
    with pytest.raises(EnvError, match="1..4 attackers"):
        halffield_env(attackers=5)
    with pytest.raises(EnvError, match="1..4 attackers"):
        halffield_env(attackers=2, defenders=5)


def _t2_primitive():
    return passing_env(kind="t2", action="primitive")


def test_vector_of_two_envs_each_with_its_own_server() -> None:
    vec = EnvVector(_t2_primitive, 2)
    try:
        starts = vec.reset(seed=11)
        assert [list(o) for o, _ in starts] == [["attacker_1"], ["attacker_1"]]
        for _ in range(3):
            res = vec.step([{"attacker_1": {"kind": 0, "dash": [60.0, 0.0]}}] * 2)
            assert all(r[4]["attacker_1"]["cycles"] == 1 for r in res)
        stats = vec.stats()
        assert stats[0]["port"] != stats[1]["port"] and all(s["cycles"] >= 3 for s in stats)
    finally:
        vec.close()
