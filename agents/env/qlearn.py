"""A tabular Q-learner written against the Gymnasium env, on task 2 of 2 vs 1 passing.

Why here: docs/rl.md shows that a learner written only against ``gymnasium.Env`` reaches the
built-in task-2 learner's figure. It is the thesis's task-2 learner (Q-learning, alpha 0.2,
gamma 0.95, Boltzmann T = 1 over {pass, shoot, dribble}), in the env's terms; the baselines
are ``--policy random`` and ``--policy shoot`` (a hand-written rule: always shoot).

``python -m agents.env.qlearn --episodes 600 --seed 0`` prints the goal rate by window of 150
episodes and one JSON line (``--json``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from agents.env.single import SoccerGymEnv


def train(episodes: int = 600, seed: int = 0, policy: str = "q", alpha: float = 0.2,
          gamma: float = 0.95, temperature: float = 1.0) -> dict:
    env = SoccerGymEnv()  # task 2: attacker 1 with the ball, actions pass, shoot, dribble
    q = np.zeros((env.observation_space.n, env.action_space.n))
    rng = np.random.default_rng(seed)
    outcomes, t0 = [], time.perf_counter()
    obs, info = env.reset(seed=seed)
    for _ in range(episodes):
        done = False
        while not done:
            if policy == "q":  # Boltzmann over the row (the thesis's equation IV.6)
                p = np.exp((q[obs] - q[obs].max()) / temperature)
                a = int(rng.choice(len(p), p=p / p.sum()))
            else:
                a = int(rng.integers(3)) if policy == "random" else 1  # 1: shoot
            nxt, r, term, trunc, info = env.step(a)
            target = r if term else r + gamma * q[nxt].max()  # the time cap bootstraps
            q[obs, a] += alpha * (target - q[obs, a])
            obs, done = nxt, term or trunc
        outcomes.append(info["outcome"])
        obs, info = env.reset()
    cycles = env.env.cycles
    env.close()
    goals = np.array([o == "goal" for o in outcomes], dtype=float)
    return {"policy": policy, "seed": seed, "episodes": episodes,
            "goal_pct": round(float(100 * goals.mean()), 2),
            "goal_pct_by_150": [round(float(100 * goals[i:i + 150].mean()), 1)
                                for i in range(0, episodes, 150)],
            "seconds": round(time.perf_counter() - t0, 1), "cycles": cycles}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m agents.env.qlearn", description=__doc__)
    ap.add_argument("--episodes", type=int, default=600)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--policy", choices=("q", "random", "shoot"), default="q")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    res = train(args.episodes, args.seed, args.policy)
    print(f"{res['policy']} seed {res['seed']}: goals {res['goal_pct']}% of {res['episodes']}"
          f" task-2 episodes; by 150: {res['goal_pct_by_150']} ({res['seconds']} s)")
    if args.json:
        print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
