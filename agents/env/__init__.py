"""Reinforcement-learning environments over real sockets: PettingZoo and Gymnasium.

``SoccerEnv`` (PettingZoo ``ParallelEnv``) puts each learning agent on the soccer server as a
player of its own; ``passing_env`` and ``halffield_env`` build the two tasks, ``SoccerGymEnv``
wraps a one-learner env as a ``gymnasium.Env`` and ``EnvVector`` steps K envs, each with its
own server, in parallel processes. Keepaway waits for the server's keepaway mode. See
docs/rl.md.
"""

from agents.env.server import EnvError, ServerDied
from agents.env.soccer import EnvConfig, SoccerEnv, halffield_env, passing_env

__all__ = ["EnvConfig", "EnvError", "ServerDied", "SoccerEnv", "halffield_env", "passing_env"]
