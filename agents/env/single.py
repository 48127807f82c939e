"""``SoccerGymEnv``: a one-learner soccer env as a ``gymnasium.Env``.

Why a wrapper and not a second env: the episodes, clients and server are the ParallelEnv's;
only the calling convention differs. The single learner is attacker 1: task 2 of 2 vs 1 passing
(its teammate stands still) or a half field with one attacker. Any other env may be wrapped
too: ``learner`` names the agent the caller controls, and every other learning agent follows
``others``, a function of (agent, observation, info) returning its action (by default the first
legal meta-action, or "do nothing" with primitives), so single-agent code can train one
attacker against scripted teammates.

In meta mode a step of this env lasts until the learner must decide again (the other agents'
decisions in between are taken by ``others``); the reward is the learner's sum over those
cycles, ``info["cycles"]`` how many there were.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from agents.env.soccer import EnvConfig, SoccerEnv

__all__ = ["SoccerGymEnv", "default_other"]


def default_other(env: SoccerEnv) -> Callable[[str, object, dict], object]:
    def act(agent: str, obs: object, info: dict) -> object:
        if env.cfg.action == "primitive":
            return {"kind": 3}
        mask = info.get("action_mask")
        return int(np.flatnonzero(mask)[0]) if mask is not None else 0
    return act


class SoccerGymEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, config: EnvConfig | None = None, learner: str = "attacker_1",
                 others: Callable[[str, object, dict], object] | None = None,
                 **options: object) -> None:
        if config is None and "task" not in options:
            options = {"task": "passing", "kind": "t2", **options}
        self.env = SoccerEnv(config, **options)
        if learner not in self.env.possible_agents:
            raise ValueError(f"learner {learner!r} is not one of {self.env.possible_agents}")
        self.learner = learner
        self.others = others or default_other(self.env)
        self.observation_space = self.env.observation_space(learner)
        self.action_space = self.env.action_space(learner)
        self._last: tuple[dict, dict] = ({}, {})

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        obs, infos = self.env.reset(seed=seed, options=options)
        obs, infos, _r, _c, _done = self._until_learner(obs, infos)
        self._last = (obs, infos)
        return obs[self.learner], dict(infos[self.learner])

    def _others(self, obs: dict, infos: dict) -> dict:
        return {a: self.others(a, obs[a], infos[a]) for a in self.env.agents
                if a != self.learner and infos[a].get("needs_action", True)}

    def _until_learner(self, obs: dict, infos: dict):
        """Let the others decide until the learner must (or the episode ends): the learner's
        reward and cycles meanwhile, and (terminated, truncated) if it ended."""
        me = self.learner
        reward, cycles = 0.0, 0
        while self.env.agents and not infos[me].get("needs_action", True):
            obs, rew, term, trunc, infos = self.env.step(self._others(obs, infos))
            reward += rew[me]
            cycles += infos[me]["cycles"]
            if term[me] or trunc[me]:
                return obs, infos, reward, cycles, (term[me], trunc[me])
        return obs, infos, reward, cycles, None

    def step(self, action: object):
        me = self.learner
        obs, infos = self._last
        actions = self._others(obs, infos)
        actions[me] = action
        obs, rew, term, trunc, infos = self.env.step(actions)
        reward, cycles, done = rew[me], infos[me]["cycles"], (term[me], trunc[me])
        if not any(done):
            obs, infos, more, more_cycles, end = self._until_learner(obs, infos)
            reward += more
            cycles += more_cycles
            done = end or done
        self._last = (obs, infos)
        info = dict(infos[me], cycles=cycles)
        return obs[me], float(reward), bool(done[0]), bool(done[1]), info

    def close(self) -> None:
        self.env.close()
