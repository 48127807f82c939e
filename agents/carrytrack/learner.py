"""Role-based Watkins Q(lambda) agents for the carry-track world.

Each of the two identical agents owns two tables, one per role: "without object" (3,456 states x
N, S, E, W) and "with object" (12 states x N, S, E, W, leave), stored as one ``QLambda`` so that
the TD target of a step into the other role bootstraps from that role's table and the traces span
both. Policies: ``roles`` (the thesis), ``flat`` (the carrier senses everything: a single flat
table without roles), ``random`` (uniform actions, no learning, the floor).

Two loops run the same episodes: ``play_episode`` is the readable one (``CarryTrack`` plus
``QLambda``, plain Python), ``run_episodes`` the compiled one used for training. Both call the
same compiled rules, selection and update kernels and draw random numbers in the same order
(reset, then per step: the world's step, then agent 0 and agent 1 each choose and learn), so for
one seed they produce identical episodes and Q-tables; a test checks it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numba import njit

from agents.carrytrack import rules
from agents.carrytrack.world import CarryTrack, Options
from agents.learning.kernels import boltzmann, greedy, is_greedy, uniform, watkins_step
from agents.learning.q_lambda import QLambda

POLICIES = ("roles", "flat", "random")
TRACES = ("replacing", "accumulating")
LEARN, GREEDY, RANDOM = 0, 1, 2  # how actions are chosen in the compiled loop

# Columns of the per-episode record.
REC_OUTCOME, REC_STEPS, REC_RETURN0, REC_RETURN1, REC_LEAVES, REC_GRASPS = range(6)
RECORD_COLUMNS = ("outcome", "steps", "return_0", "return_1", "leaves", "grasps")


@dataclass(frozen=True)
class LearnerSettings:
    """The thesis's learning parameters (alpha, gamma, lambda, T) and our named choices."""

    policy: str = "roles"
    traces: str = "replacing"
    alpha: float = 0.2
    gamma: float = 0.95
    lam: float = 0.9
    temperature: float = 1.0

    def __post_init__(self) -> None:
        if self.policy not in POLICIES:
            raise ValueError(f"policy must be one of {', '.join(POLICIES)}, not {self.policy!r}")
        if self.traces not in TRACES:
            raise ValueError(f"traces must be one of {', '.join(TRACES)}, not {self.traces!r}")
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], not {self.alpha}")
        if not 0.0 <= self.gamma <= 1.0 or not 0.0 <= self.lam <= 1.0:
            raise ValueError("gamma and lambda must be in [0, 1]")
        if not self.temperature > 0.0:
            raise ValueError(f"temperature must be positive, not {self.temperature}")

    @property
    def flat(self) -> bool:
        return self.policy == "flat"

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def table_shapes(flat: bool) -> list[tuple[int, int]]:
    """(n_states, n_actions) of the "without object" and "with object" tables."""
    carrier_states = rules.FULL_STATES if flat else rules.CARRIER_STATES
    return [(rules.FULL_STATES, rules.ROLE_ACTIONS[0]), (carrier_states, rules.ROLE_ACTIONS[1])]


def new_agents(settings: LearnerSettings, step_cap: int) -> list[QLambda]:
    """Two identical, zero-initialised learners."""
    return [
        QLambda(
            table_shapes(settings.flat),
            settings.alpha,
            settings.gamma,
            settings.lam,
            replacing=settings.traces == "replacing",
            max_traces=step_cap + 1,
        )
        for _ in range(2)
    ]


def mode_of(settings: LearnerSettings, greedy_eval: bool = False) -> int:
    if greedy_eval:
        return GREEDY
    return RANDOM if settings.policy == "random" else LEARN


# --------------------------------------------------------------------------------------------
# The readable loop.


def choose_action(row: np.ndarray, mode: int, temperature: float, rng: np.random.Generator) -> int:
    """Boltzmann while learning, argmax when evaluating, uniform for the random policy."""
    if mode == LEARN:
        return int(boltzmann(row, temperature, rng))
    if mode == GREEDY:
        return int(greedy(row))
    return int(uniform(row.shape[0], rng))


def play_episode(
    world: CarryTrack,
    agents: list[QLambda],
    settings: LearnerSettings,
    mode: int = LEARN,
    frames: list[str] | None = None,
) -> np.ndarray:
    """Play (and, with ``mode=LEARN``, learn from) one episode; return its record row.

    ``frames``, if given, receives the ASCII rendering of the start and of every step.
    """
    rng = world.rng
    obs = list(world.reset())
    for agent in agents:
        agent.begin_episode()
    acts = [
        choose_action(agents[i].row(*obs[i]), mode, settings.temperature, rng) for i in range(2)
    ]
    if frames is not None:
        frames.append(world.render())
    record = np.zeros(len(RECORD_COLUMNS), dtype=np.int64)
    while True:
        carrier = world.carrier
        if carrier >= 0 and acts[carrier] == rules.LEAVE:
            record[REC_LEAVES] += 1
        new_obs, rewards, done, _ = world.step((acts[0], acts[1]))
        if world.carrier >= 0 and world.carrier != carrier:
            record[REC_GRASPS] += 1
        if frames is not None:
            frames.append(world.render((acts[0], acts[1])))
        terminal = done and world.outcome != "step_cap"
        for i in range(2):
            record[REC_RETURN0 + i] += int(rewards[i])
            nxt = (
                -1
                if done
                else choose_action(agents[i].row(*new_obs[i]), mode, settings.temperature, rng)
            )
            if mode == LEARN:
                agents[i].update(
                    obs[i][0],
                    obs[i][1],
                    acts[i],
                    float(rewards[i]),
                    new_obs[i][0],
                    new_obs[i][1],
                    nxt,
                    terminal,
                )
            obs[i], acts[i] = new_obs[i], nxt
        if done:
            record[REC_OUTCOME] = int(world.state[rules.OUTCOME])
            record[REC_STEPS] = world.steps
            return record


# --------------------------------------------------------------------------------------------
# The compiled loop.


@njit(cache=True)
def _row(q: np.ndarray, role: int, s: int, carrier_offset: int) -> np.ndarray:
    if role == rules.WITHOUT_OBJECT:
        return q[s * 4 : s * 4 + 4]
    return q[carrier_offset + s * 5 : carrier_offset + s * 5 + 5]


@njit(cache=True)
def _choose(row: np.ndarray, mode: int, temperature: float, rng: np.random.Generator) -> int:
    if mode == LEARN:
        return boltzmann(row, temperature, rng)
    if mode == GREEDY:
        return greedy(row)
    return uniform(row.shape[0], rng)


@njit(cache=True)
def run_episodes(
    q: np.ndarray,
    options: np.ndarray,
    flat: bool,
    mode: int,
    alpha: float,
    gamma: float,
    lam: float,
    temperature: float,
    replacing: bool,
    rng: np.random.Generator,
    records: np.ndarray,
) -> None:
    """Run ``records.shape[0]`` episodes, learning in ``q`` (2 x flat table) when mode is LEARN.

    Mirrors ``play_episode`` step for step; ``q[i]`` is agent i's ``QLambda.q``.
    """
    far_from = options[rules.OPT_FAR_FROM]
    carrier_offset = rules.FULL_STATES * 4
    cap = options[rules.OPT_STEP_CAP]
    state = np.zeros(rules.STATE_SIZE, dtype=np.int64)
    rewards = np.zeros(2)
    t_index = np.zeros((2, cap + 1), dtype=np.int64)
    t_value = np.zeros((2, cap + 1))
    n_traces = np.zeros(2, dtype=np.int64)
    role = np.zeros(2, dtype=np.int64)
    s = np.zeros(2, dtype=np.int64)
    act = np.zeros(2, dtype=np.int64)
    gamma_lambda = gamma * lam
    for ep in range(records.shape[0]):
        rules.reset(state, options, rng)
        n_traces[:] = 0
        for i in range(2):
            role[i], s[i] = rules.observe(state, i, far_from, flat)
            act[i] = _choose(_row(q[i], role[i], s[i], carrier_offset), mode, temperature, rng)
        rec = records[ep]
        rec[:] = 0
        while True:
            carrier = state[rules.CARRIER]
            if carrier >= 0 and act[carrier] == rules.LEAVE:
                rec[REC_LEAVES] += 1
            done = rules.step(state, act[0], act[1], options, rng, rewards)
            if state[rules.CARRIER] >= 0 and state[rules.CARRIER] != carrier:
                rec[REC_GRASPS] += 1
            terminal = done and state[rules.OUTCOME] != rules.CAP
            for i in range(2):
                rec[REC_RETURN0 + i] += int(rewards[i])
                nrole, ns = rules.observe(state, i, far_from, flat)
                nrow = _row(q[i], nrole, ns, carrier_offset)
                nxt = -1
                if not done:
                    nxt = _choose(nrow, mode, temperature, rng)
                if mode == LEARN:
                    if terminal:
                        target = rewards[i]
                        keep = False
                    else:
                        target = rewards[i] + gamma * np.max(nrow)
                        keep = nxt >= 0 and is_greedy(nrow, nxt)
                    if role[i] == rules.WITHOUT_OBJECT:
                        k = s[i] * 4 + act[i]
                    else:
                        k = carrier_offset + s[i] * 5 + act[i]
                    n_traces[i] = watkins_step(
                        q[i],
                        t_index[i],
                        t_value[i],
                        n_traces[i],
                        k,
                        target,
                        alpha,
                        gamma_lambda,
                        replacing,
                        keep,
                    )
                role[i], s[i], act[i] = nrole, ns, nxt
            if done:
                rec[REC_OUTCOME] = state[rules.OUTCOME]
                rec[REC_STEPS] = state[rules.STEP]
                break


class FastTrainer:
    """Chunked driver of ``run_episodes``: the caller can show progress and stop between chunks.

    ``agents`` are ``QLambda`` objects whose flat vectors the compiled loop updates in place
    (through a stacked copy kept in sync), so the learned tables are always readable as
    ``agents[i].tables[role]``.
    """

    def __init__(
        self,
        options: Options,
        settings: LearnerSettings,
        rng: np.random.Generator,
        greedy_eval: bool = False,
        agents: list[QLambda] | None = None,
    ) -> None:
        self.options, self.settings, self.rng = options, settings, rng
        self.agents = agents if agents is not None else new_agents(settings, options.step_cap)
        self.q = np.stack([a.q for a in self.agents])
        self.mode = mode_of(settings, greedy_eval)
        self._opts = options.to_array()

    def run(self, n_episodes: int) -> np.ndarray:
        """Run ``n_episodes`` more episodes; return their records (n x 6 int64)."""
        records = np.zeros((n_episodes, len(RECORD_COLUMNS)), dtype=np.int64)
        st = self.settings
        run_episodes(
            self.q,
            self._opts,
            st.flat,
            self.mode,
            st.alpha,
            st.gamma,
            st.lam,
            st.temperature,
            st.traces == "replacing",
            self.rng,
            records,
        )
        for i, agent in enumerate(self.agents):
            agent.q[:] = self.q[i]
        return records
