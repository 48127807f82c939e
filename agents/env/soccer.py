"""``SoccerEnv``: a PettingZoo ``ParallelEnv`` whose agents are real players on a soccer server.

Every learning agent is a player client with its own UDP socket; the env process holds those
sockets, the scripted players' (goalie, defenders, task 2's still teammate) and the trainer's,
and steps them all in synch mode (``agents.env.lockstep``). One server process per env,
started by the env (``rolesoccer-server`` unless ``server_cmd`` names another) or given by
``address``. Tasks:

* ``passing``: the thesis's 2 vs 1 man passing, episodes of the role design (``kind="role"``,
  both attackers learn), of task 1 (``"t1"``, both) or of task 2 (``"t2"``: attacker 1 acts with
  the ball, attacker 2 stands still), placed by the built-in experiment's trainer;
* ``halffield``: N attackers (1..4, all learning) against M defenders (0..4) and a goalie.

Stepping. With ``action="primitive"`` a step is one server cycle. With ``action="meta"`` a step
runs the chosen meta-actions cycle by cycle until some agent must decide again, as the thesis's
attackers do: when its meta-action ends, or its role changes (role design, half field); in task
2 the learner decides only with the ball and captures it again by itself. ``info[agent]
["needs_action"]`` says who decides this step; the others' actions may be left out and are
ignored (their meta-action goes on), and ``info[agent]["cycles"]`` says how many cycles the
step took. Rewards of a step are what the agent earned in it, so a learner sums them between
its decisions (an SMDP step). ``time`` (the cap) truncates an episode; every other outcome
terminates it; ``info[agent]["outcome"]`` names it.

Rewards (``reward=``): ``thesis`` is each design's reward from ``agents.passing.rewards`` (role
design and half field: +10 goal, -1 catch or captured, +0.1 at a decision with the ball while
the agent believes its teammate more than 10 m from the ball; task 1: the capture reward; task
2: +10 goal, -1 catch, +1 for every other decision or ending, 0 at the time cap). In primitive
mode every step is a decision. ``goal`` is sparse: 1 for a goal, else 0.

Between two calls the env freezes a server it started (``SoccerServer.pause``), so a caller
may take as long as it likes between steps; a server given by address waits at most 1.25 s per
cycle and then plays on without the env's players.

Reproducibility: ``reset(seed=s)`` starts a fresh server with ``server::random_seed=s`` and
seeds the layouts from ``s``: the server restarts its random stream at the first kick-off,
which the first episode's layout brings, and from there on everything the server draws follows
from what the lockstepped clients send, so the same seed gives the same episodes, step for step
(about 3 s for the new server; a seeded reset of a server that has not kicked off yet keeps it). ``reset()`` without a seed plays the next
episode on the running server. A server given by address or another server command cannot be
seeded: only the layouts repeat there.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from agents.env import spaces as S
from agents.env.lockstep import Lockstep
from agents.env.players import Defender, Learner, StillPlayer, make_skill, start_side
from agents.env.server import EnvError, ServerAddress, ServerDied, SoccerServer
from agents.env.trainer import PASSING_KINDS, EnvTrainer
from agents.goalie import Goalie
from agents.passing.attacker import AttackerConfig
from agents.passing.rewards import Rewards, task1_reward, teammate_far_from_ball
from coach.trainer import TrainerConfig

__all__ = ["EnvConfig", "SoccerEnv", "passing_env", "halffield_env"]

WITHOUT_BALL, WITH_BALL = 0, 1
RELEASE_CYCLES = AttackerConfig().release_cycles
ATTACKERS, GOALIE_TEAM, DEFENDERS = "Attackers", "Goalie", "Defenders"


@dataclass(frozen=True)
class EnvConfig:
    """Every option of the env; ``passing_env``/``halffield_env`` fill in the task's."""

    task: str = "passing"  # passing | halffield
    kind: str = "role"  # passing: role | t1 | t2
    attackers: int = 2  # halffield: 1..4
    defenders: int = 1  # halffield: 0..4 (plus the goalie)
    observation: str = "thesis"  # thesis | features
    action: str = "meta"  # meta | primitive
    reward: str = "thesis"  # thesis | goal
    max_cycles: int | None = None  # episode time cap (default 200 passing, 300 half field)
    server_cmd: str | None = None  # None: rolesoccer-server of this environment
    server_args: str = ""  # extra server::name=value arguments
    address: tuple[str, int, int] | None = None  # (host, player port, trainer port)
    version: int = 19
    timeout: float = 10.0  # seconds of server silence before step raises
    strong_goalie: bool = False
    rewards: Rewards = field(default_factory=Rewards)

    def check(self) -> EnvConfig:
        def bad(msg: str) -> EnvError:
            return EnvError(f"bad env option: {msg}")

        if self.task not in ("passing", "halffield"):
            raise bad(f"task {self.task!r} (passing or halffield; keepaway is not there yet)")
        if self.task == "passing" and self.kind not in PASSING_KINDS:
            raise bad(f"kind {self.kind!r} (role, t1 or t2)")
        if self.task == "halffield" and not (1 <= self.attackers <= 4
                                             and 0 <= self.defenders <= 4):
            raise bad("the half field takes 1..4 attackers and 0..4 defenders")
        for name, val, ok in (("observation", self.observation, ("thesis", "features")),
                              ("action", self.action, ("meta", "primitive")),
                              ("reward", self.reward, ("thesis", "goal"))):
            if val not in ok:
                raise bad(f"{name} {val!r} (one of {', '.join(ok)})")
        if self.max_cycles is not None and self.max_cycles < 10:
            raise bad("max_cycles must be at least 10")
        if self.version not in (15, 18, 19):
            raise bad("version must be 15, 18 or 19")
        cap = self.max_cycles or (200 if self.task == "passing" else 300)
        if self.task == "passing":
            return replace(self, attackers=2, defenders=0, max_cycles=cap)
        return replace(self, kind="role", max_cycles=cap)


class SoccerEnv(ParallelEnv):
    metadata = {"name": "rolesoccer_v0", "render_modes": [], "is_parallelizable": True}
    render_mode = None

    def __init__(self, config: EnvConfig | None = None, **options: object) -> None:
        cfg = (config or EnvConfig())
        unknown = sorted(set(options) - set(EnvConfig.__dataclass_fields__))
        if unknown:
            raise EnvError(f"bad env option: unknown {', '.join(unknown)} (see EnvConfig)")
        self.cfg = replace(cfg, **options).check()  # type: ignore[arg-type]
        c = self.cfg
        n_learn = 1 if (c.task == "passing" and c.kind == "t2") else c.attackers
        self.possible_agents = [f"attacker_{u}" for u in range(1, n_learn + 1)]
        self.agents: list[str] = []
        self.mates = c.attackers - 1
        self.opponents = c.defenders + 1
        self._obs_space = {a: S.observation_space(c.observation, c.task, c.kind, self.mates,
                                                  self.opponents) for a in self.possible_agents}
        self._act_space = {a: S.action_space(c.action, c.task, c.kind)
                           for a in self.possible_agents}
        self.action_names = S.meta_names(c.task, c.kind) if c.action == "meta" else \
            S.PRIMITIVE_KINDS
        self.server: SoccerServer | None = None
        self.lockstep: Lockstep | None = None
        self.trainer: EnvTrainer | None = None
        self.learners: dict[str, Learner] = {}
        self.scripted: list = []
        self._layout_rng = np.random.default_rng()
        self._need: dict[str, bool] = {}
        self._broken = False
        self._first_step = False
        self._episode_cycles = 0
        self.episodes = 0
        self.cycles = 0

    # ---------------------------------------------------------------- spaces (one object per
    # agent, made once: PettingZoo seeds them and checks they are the same each call)
    def observation_space(self, agent: str) -> spaces.Space:
        return self._obs_space[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._act_space[agent]

    # ---------------------------------------------------------------- server and clients
    def _open(self, seed: int) -> None:
        """A fresh server (or the given one) and every client connected, in side order."""
        self._close_clients(wait=False)
        c = self.cfg
        address = ServerAddress(*c.address) if c.address is not None else None
        self.server = SoccerServer(c.server_cmd, seed, c.server_args, address)
        self.server.start()
        ls = self.lockstep = Lockstep(self.server, c.timeout)
        tcfg = TrainerConfig(episodes=10**9, seed=seed, max_cycles=c.max_cycles or 200,
                             version=c.version, attackers=ATTACKERS,
                             goalie_team=GOALIE_TEAM if c.task == "passing" else DEFENDERS)
        self.trainer = EnvTrainer(tcfg, c.task, c.kind, c.attackers, c.defenders)
        self.trainer.rng = self._layout_rng
        ls.connect("trainer", self.trainer, trainer=True)
        self.learners = {}
        self.scripted = []
        for u in range(1, c.attackers + 1):
            name = f"attacker_{u}"
            if name in self.possible_agents:
                self.learners[name] = Learner(ATTACKERS, c.version)
                ls.connect(name, self.learners[name])
            else:
                still = StillPlayer(ATTACKERS, c.version)
                self.scripted.append(still)
                ls.connect(f"still_{u}", still)
        goalie = Goalie(tcfg.goalie_team, c.version, track_shots=c.strong_goalie)
        self.scripted.append(goalie)
        ls.connect("goalie", goalie)
        for k in range(c.defenders):
            d = Defender(DEFENDERS, c.version, rank=k + 1)
            self.scripted.append(d)
            ls.connect(f"defender_{k + 2}", d)
        ls.handshake()
        if self.trainer.synch is False or any(L.synch is False for L in self.learners.values()):
            raise EnvError(f"{self.server.name} is not in synch mode "
                           "(start it with server::synch_mode=true)")

    def _close_clients(self, wait: bool = True) -> None:
        if self.lockstep is not None:
            self.lockstep.close()
            self.lockstep = None
        if self.server is not None:
            self.server.stop(wait=wait)
            self.server = None

    def close(self) -> None:
        self._close_clients()
        self.agents = []

    def __del__(self) -> None:  # a forgotten env must not leave its server running
        try:
            self._close_clients()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass

    # ---------------------------------------------------------------- reset
    def reset(self, seed: int | None = None, options: dict | None = None):
        try:
            return self._reset(seed)
        except ServerDied:
            self._broken = True  # the next reset connects again (a new server if ours)
            raise

    def _reset(self, seed: int | None):
        c = self.cfg
        fresh = (self.server is None or self.lockstep is None or self._broken
                 or not self.server.alive())
        if seed is not None:
            self._layout_rng = np.random.default_rng(seed)
            if c.address is None and (self.trainer is None or self.trainer.kicked_off
                                      or self.server is None or self.server.seed != seed):
                fresh = True
        if fresh:
            if seed is None:
                seed = int(np.random.SeedSequence().entropy % (2**31))
                self._layout_rng = np.random.default_rng(seed)
            self._open(seed)
            self._broken = False
        assert self.trainer is not None and self.lockstep is not None
        self.trainer.rng = self._layout_rng
        self._pause_scripted()
        if not self.trainer.kicked_off:
            # The kick-off, in a cycle of its own: the server restarts its random stream and
            # every see schedule, and from the next cycle on its clock runs (lockstep.now).
            self.trainer.kick_off()
            self.lockstep.now = 0
            self.lockstep.cycle("the kick-off")
        self.trainer.place()
        for L in self.learners.values():
            L.begin(self.lockstep.now or 0)
        for _ in range(30):  # the learners' first look at the new layout
            self.lockstep.cycle("reset")
            if all(L.sees > 0 for L in self.learners.values()):
                break
        else:
            raise ServerDied(f"{self.server.name if self.server else 'server'}: no see of the "
                             "new layout within 30 cycles")
        self.agents = list(self.possible_agents)
        self._first_step = True
        self._episode_cycles = 0
        self.episodes += 1
        rewards = {a: 0.0 for a in self.agents}
        self._need = self._plan(rewards) if c.action == "meta" \
            else dict.fromkeys(self.agents, True)
        self.server.pause()  # nothing runs on the server until the next step
        return self._observe(), self._infos("", 0)

    def _pause_scripted(self) -> None:
        for p in self.scripted:
            if isinstance(p, Goalie):
                p.paused = True
            else:
                p.active = False
        for L in self.learners.values():
            L.active = False

    # ---------------------------------------------------------------- step
    def step(self, actions: dict):
        try:
            return self._step(actions)
        except ServerDied:
            self._broken = True
            raise

    def _step(self, actions: dict):
        if not self.agents:
            raise EnvError("step() after the episode ended: call reset() first")
        if self.server is None or self.lockstep is None or not self.server.alive():
            raise (self.server.death("step") if self.server else EnvError("no server: reset()"))
        if not isinstance(actions, dict):
            raise EnvError(f"step() takes a dict of actions by agent, not {type(actions).__name__}")
        unknown = set(actions) - set(self.agents)
        if unknown:
            raise EnvError(f"actions for unknown agents {sorted(unknown)} (agents: {self.agents})")
        checked = {}
        for a in self.agents:
            if a in actions:
                checked[a] = S.check_action(a, self._act_space[a], actions[a])
            elif self._need.get(a, True):
                raise EnvError(f"{a} has no action, and it must decide this step")
        assert self.trainer is not None
        if self._first_step:
            self.trainer.go()
            self._first_step = False
        rewards = {a: 0.0 for a in self.agents}
        outcome, captor, cycles = "", 0, 0
        if self.cfg.action == "primitive":
            for a, L in self.learners.items():
                L.body = S.primitive_command(checked[a])  # type: ignore[arg-type]
                L.decisions += 1
            res = self._advance()
            cycles = 1
            if res:
                outcome, captor = res
            else:
                self._shaping(rewards, self.agents)
        else:
            for a in self.agents:
                if self._need[a]:
                    self._install(a, int(checked[a]))  # type: ignore[arg-type]
            while True:
                res = self._advance()
                cycles += 1
                if res:
                    outcome, captor = res
                    break
                self._need = self._plan(rewards)
                if any(self._need.values()):
                    break
        if outcome:
            self._finish(outcome, captor, rewards)
        obs = self._observe()
        infos = self._infos(outcome, cycles)
        terminated = {a: bool(outcome) and outcome != "time" for a in self.agents}
        truncated = {a: outcome == "time" for a in self.agents}
        if outcome:
            self.agents = []
        self.server.pause()
        return obs, rewards, terminated, truncated, infos

    def _advance(self) -> tuple[str, int] | None:
        assert self.lockstep is not None and self.trainer is not None
        self.lockstep.cycle("step")
        self.cycles += 1
        self._episode_cycles += 1
        res = self.trainer.outcome()
        return res if res[0] else None

    def _finish(self, outcome: str, captor: int, rewards: dict[str, float]) -> None:
        assert self.trainer is not None
        self.trainer.end(outcome)
        self._pause_scripted()
        rw, c = self.cfg.rewards, self.cfg
        for a, L in self.learners.items():
            if c.reward == "goal":
                rewards[a] += 1.0 if outcome == "goal" else 0.0
            elif c.task == "passing" and c.kind == "t1":
                if outcome == "capture":
                    rewards[a] += task1_reward(L.wm, captor, self.trainer.nearest, rw)
            elif c.task == "passing" and c.kind == "t2":
                rewards[a] += {"goal": rw.goal, "catch": rw.catch, "time": 0.0}.get(
                    outcome, rw.task2_other)
            else:
                rewards[a] += {"goal": rw.goal, "catch": rw.catch,
                               "captured": rw.catch}.get(outcome, 0.0)

    def _shaping(self, rewards: dict[str, float], deciding) -> None:
        """The thesis's rewards at a decision (role design: +0.1 with the ball while the
        teammate is far; task 2: +1 for each decision after the first)."""
        c, rw = self.cfg, self.cfg.rewards
        if c.reward != "thesis":
            return
        for a in deciding:
            L = self.learners[a]
            if c.task == "passing" and c.kind == "t2":
                if L.decisions > 1:
                    rewards[a] += rw.task2_other
            elif c.task == "passing" and c.kind == "t1":
                continue
            elif L.wm.ball_kickable() and teammate_far_from_ball(L.wm, rw.mate_far_distance):
                rewards[a] += rw.at_ball_mate_far

    # ---------------------------------------------------------------- meta-actions
    def _role(self, L: Learner) -> int:
        return WITH_BALL if L.wm.ball_kickable() else WITHOUT_BALL

    def _must_decide(self, L: Learner) -> bool:
        """The attacker's decision rule (``PassingAttacker.decide``); task 2's automatic
        capture without the ball is set up here."""
        wm, c = L.wm, self.cfg
        if L.kicked_at >= 0:
            if wm.ball_kickable() and wm.time - L.kicked_at < RELEASE_CYCLES:
                return False
            L.kicked_at = -1
        if not L.side_sign:
            L.side_sign = start_side(wm)
        role = self._role(L)
        need = L.skill is None or L.skill.done
        if c.task == "passing" and c.kind == "t1":
            return need
        if c.task == "passing" and c.kind == "t2":
            if role == WITH_BALL and (need or L.skill_role != WITH_BALL):
                return True
            if role == WITHOUT_BALL and (need or L.skill_role == WITH_BALL):
                L.skill, L.skill_role = make_skill("captureBall", 0), WITHOUT_BALL
            return False
        return need or role != L.skill_role

    def _run_skill(self, L: Learner) -> bool:
        """This cycle's body command from the running meta-action; False if it just ended."""
        L.body = None
        if L.kicked_at >= 0 or L.skill is None or L.skill.done:
            return L.kicked_at >= 0
        cmd = L.skill.step(L.wm)
        if cmd is None:
            return False
        if cmd.startswith("(kick"):
            L.kicked_at = L.wm.time
        L.body = cmd
        return True

    def _plan(self, rewards: dict[str, float]) -> dict[str, bool]:
        """Each learner's command for this cycle, or that it must decide first."""
        need = {}
        for a, L in self.learners.items():
            must = self._must_decide(L)
            if not must and not self._run_skill(L):
                must = self._must_decide(L)
                if not must:
                    self._run_skill(L)
            need[a] = must
        deciding = [a for a, m in need.items() if m]
        for a in deciding:
            self.learners[a].decisions += 1
        self._shaping(rewards, deciding)
        return need

    def _install(self, a: str, action: int) -> None:
        L = self.learners[a]
        name = self.action_names[action]
        L.skill = make_skill(name, L.side_sign)
        L.skill_role = WITH_BALL if name in ("pass", "shoot", "dribble") else WITHOUT_BALL
        if self.cfg.task == "passing" and self.cfg.kind == "t1":
            L.skill_role = WITHOUT_BALL
        self._run_skill(L)  # ends at once (a masked action): the agent idles this cycle

    # ---------------------------------------------------------------- observations
    def _observe(self) -> dict[str, object]:
        c = self.cfg
        out: dict[str, object] = {}
        progress = min(1.0, self._episode_cycles / float(c.max_cycles or 200))
        for a in self.possible_agents:
            if a not in self.agents:
                continue
            wm = self.learners[a].wm
            if c.observation == "features":
                out[a] = S.features(wm, self.mates, self.opponents, progress)
            else:
                out[a] = S.thesis_state(wm, c.task, c.kind)
        return out

    def _infos(self, outcome: str, cycles: int) -> dict[str, dict]:
        out = {}
        n = len(self.action_names)
        for a in self.agents:
            L = self.learners[a]
            kickable = L.wm.ball_kickable()
            info = {"needs_action": bool(self._need.get(a, True)), "outcome": outcome,
                    "cycles": cycles, "time": int(L.wm.time),
                    "role": "with_ball" if kickable else "without_ball"}
            if self.cfg.action == "meta":
                info["action_mask"] = S.role_mask(kickable, n)
            out[a] = info
        return out


def passing_env(**options: object) -> SoccerEnv:
    """2 vs 1 passing (``kind`` role, t1 or t2), the other options as :class:`EnvConfig`."""
    return SoccerEnv(EnvConfig(task="passing"), **options)


def halffield_env(attackers: int = 2, defenders: int = 1, **options: object) -> SoccerEnv:
    """N attackers against M defenders and a goalie on the half field."""
    return SoccerEnv(EnvConfig(task="halffield", attackers=attackers, defenders=defenders),
                     **options)
