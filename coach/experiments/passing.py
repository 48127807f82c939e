"""``rolesoccer train passing`` / ``eval passing``: the thesis's 2 vs 1 man passing, for real.

The experiment is five processes talking UDP on 127.0.0.1, as in the thesis: a soccer server
(``rolesoccer-server`` in synch mode with ``server::random_seed``, or any binary given by
``--server-cmd``, e.g. the real rcssserver), two learning attackers (``rolesoccer player``), the
goalie (``rolesoccer goalie``) and the trainer (``rolesoccer trainer``) on the trainer port.
Ports are free ones asked from the OS. The attackers connect first (the first team plays on the
left, attacking the goal at x = +52.5), then the goalie, then the trainer, which runs the
episodes and ends the run.

Output (``--out``): ``trainer_episodes.csv`` (outcome and length per episode),
``attacker<U>_episodes.csv``, ``attacker<U>_decisions.csv``, the Q-tables
``attacker<U>_q*.npz``, ``summary.json`` and the learning-curve PNGs; the processes' stderr
goes to ``logs/``.

Stopping: SIGINT (Ctrl-C), SIGTERM or SIGHUP, to the runner or its process group, stops every
process; each writes out what it has, the summary (``interrupted: true``) is made from the
complete episodes, and the exit status is 128 + the signal. A SIGKILLed runner's children get
SIGTERM from the kernel and do the same (``coach.runctl``). One run at a time writes to a
folder. Training checkpoints every ``--checkpoint-every`` episodes and ``--resume DIR`` goes on
from the last checkpoint to the same result as an unbroken run (``coach.checkpoint``).

Reproducibility: with a seeded server, the same seed repeats a run when the players use
protocol 18 or later (the default 19): their synch_see schedule is restarted at every episode
start (``SoccerAgent.realign_view``). With protocol 15 the ``see`` schedule's phase is fixed by
the moment each player connected, which no client controls.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from coach import checkpoint, runctl

HELP = "2 vs 1 man passing on the soccer server: role-based or task-based Q(lambda) attackers"

BALL_ACTIONS = {"captureBall", "pass", "shoot", "dribble"}
SERVER_ARGS = [
    "server::synch_mode=true", "server::coach=true", "server::coach_w_referee=false",
    "server::auto_mode=false", "server::text_logging=false", "server::game_logging=false",
    "server::keepaway_logging=false", "server::profile=false", "CSVSaver::save=false",
]


class UsageError(Exception):
    """Raised for bad option values (coach.cli turns it into one line and exit 2)."""


def _usage_error_class() -> type[Exception]:
    try:
        from coach.cli import UsageError as CliUsageError

        return CliUsageError
    except ImportError:  # pragma: no cover - the CLI is always there in the package
        return UsageError


def udp_port_taken(port: int, host: str = "127.0.0.1") -> bool:
    """Whether some process holds UDP ``port`` (a bind without SO_REUSEADDR fails)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind((host, port))
    except OSError:
        return True
    finally:
        s.close()
    return False


class _PortsTaken(RuntimeError):
    """The server could not bind a port chosen for it (another process took it)."""


def free_udp_ports(n: int) -> list[int]:
    """``n`` distinct UDP ports the OS says are free now (bound to port 0, then released)."""
    socks, ports = [], []
    try:
        while len(ports) < n:
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            s.bind(("127.0.0.1", 0))
            socks.append(s)
            p = s.getsockname()[1]
            if p not in ports and p not in (6000, 6001, 6002):
                ports.append(p)
    finally:
        for s in socks:
            s.close()
    return ports


def default_server_cmd() -> list[str]:
    """``rolesoccer-server`` of this environment, reading no config file (reproducible)."""
    exe = Path(sys.executable).with_name("rolesoccer-server")
    if exe.exists():
        return [str(exe), "--no-conf"]
    return [sys.executable, "-m", "server", "--no-conf"]


def _add_common(p: argparse.ArgumentParser, episodes: int) -> None:
    p.add_argument("--design", choices=("role", "task"), default="role")
    p.add_argument("--episodes", type=int, default=episodes)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--server-cmd", default=None,
                   help="server command line (default: rolesoccer-server); e.g. a path to "
                        "rcssserver. No server::random_seed is passed to another server")
    p.add_argument("--max-cycles", type=int, default=200, help="time cap of an episode")
    p.add_argument("--version", type=int, choices=(15, 18, 19), default=19,
                   help="protocol version of the players (default 19: with synch_see every "
                        "episode sees on the same cycles, so a seeded run repeats; 15 has the "
                        "thesis's 90-degree cone but a see phase set by connection timing)")
    p.add_argument("--server-args", default="",
                   help="extra server:: arguments, e.g. 'server::player_rand=0 server::kick_rand=0'")
    p.add_argument("--timeout", type=float, default=30.0,
                   help="seconds a client waits for a silent server before giving up")
    p.add_argument("--strong-goalie", action="store_true",
                   help="the goalie also moves onto the path of a ball rolling at its goal")
    p.add_argument("--real-time", action="store_true",
                   help="run the server in real time (100 ms cycles) instead of synch mode")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--policy", choices=("learned", "random", "oracle"), default="learned",
                   help="who chooses the meta-actions: learned (Q-tables), random (uniform over "
                        "the same actions) or oracle (nearer captures, other opens; shoot past "
                        "a goalie off the line, else pass); the baselines never learn")
    p.add_argument("--json", action="store_true", help="print the summary as JSON, last line")
    p.add_argument("--seeds", type=int, default=None, metavar="K",
                   help="run seeds S..S+K-1 (S = --seed), in parallel processes, each with its "
                        "own server, plus the random and oracle baselines; mean and 95%% "
                        "interval over seeds, plots with bands (coach.experiments.seeds)")
    p.add_argument("--jobs", type=int, default=None,
                   help="with --seeds: runs at once (default: the usable cores)")
    p.add_argument("--eval-episodes", type=int, default=0, metavar="N",
                   help="with train --seeds: play each learned seed's final tables, and each "
                        "--snapshot-every copy, greedily for N episodes (policies greedy, "
                        "greedy_at_<episodes>)")
    p.add_argument("--baseline-episodes", type=int, default=None, metavar="N",
                   help="with --seeds: episodes of each baseline run per seed "
                        "(default min(--episodes, 1000); 0: none)")
    p.add_argument("--watch", nargs="?", const="127.0.0.1:8000", default=None, metavar="HOST:PORT",
                   help="watch the run in a browser: rolesoccer monitor on the experiment's "
                        "server, page at HOST:PORT (default 127.0.0.1:8000)")


def add_train_arguments(p: argparse.ArgumentParser) -> None:
    _add_common(p, 300)
    p.add_argument("--alpha", type=float, default=0.2)
    p.add_argument("--gamma", type=float, default=0.95)
    p.add_argument("--lam", type=float, default=0.9)
    p.add_argument("--temperature", type=float, default=1.0)
    p.add_argument("--load", type=Path, default=None, help="continue from these Q-tables")
    p.add_argument("--checkpoint-every", type=int, default=500, metavar="N",
                   help="write a checkpoint every N episodes (default 500; 0: only at the end); "
                        "the processes restart at each one, so a resumed run repeats exactly")
    p.add_argument("--resume", type=Path, default=None, metavar="DIR",
                   help="go on with the run in DIR from its last checkpoint to its --episodes")
    p.add_argument("--snapshot-every", type=int, default=0, metavar="N",
                   help="every N episodes, copy the Q-tables to OUT/q_at_<episodes>/ "
                        "(loadable by eval --load)")


def add_eval_arguments(p: argparse.ArgumentParser) -> None:
    _add_common(p, 100)
    p.add_argument("--load", type=Path, default=None,
                   help="a train run's output directory (needed by --policy learned)")


def learn_from_scratch(args: argparse.Namespace) -> bool:
    """True when a run needs no saved tables: training, or a baseline policy."""
    return hasattr(args, "alpha") or args.policy != "learned"


def _check(args: argparse.Namespace) -> None:
    err = _usage_error_class()
    if args.episodes < 1:
        raise err("--episodes must be at least 1")
    if getattr(args, "checkpoint_every", 0) < 0:
        raise err("--checkpoint-every must be at least 0")
    if args.max_cycles < 10:
        raise err("--max-cycles must be at least 10")
    if getattr(args, "temperature", 1.0) <= 0:
        raise err("--temperature must be positive")
    if not 0 <= getattr(args, "lam", 0.0) <= 1:
        raise err("--lam must be in [0, 1]")
    if not 0 < getattr(args, "alpha", 0.2) <= 1:
        raise err("--alpha must be in (0, 1]")
    if getattr(args, "seeds", None) is not None and args.seeds < 1:
        raise err("--seeds must be at least 1")
    if args.eval_episodes < 0:
        raise err("--eval-episodes must be at least 0")
    if getattr(args, "snapshot_every", 0) < 0:
        raise err("--snapshot-every must be at least 0")
    if getattr(args, "jobs", None) is not None and args.jobs < 1:
        raise err("--jobs must be at least 1")
    if getattr(args, "baseline_episodes", None) is not None and args.baseline_episodes < 0:
        raise err("--baseline-episodes must be at least 0")
    if args.load is None and not learn_from_scratch(args):
        raise err("--load is needed to evaluate the learned policy (or give --policy "
                  "random|oracle)")
    if args.load is not None and not args.load.is_dir():
        raise err(f"--load {args.load}: no such directory")
    if args.load is not None and getattr(args, "seeds", None) is None:
        names = (["attacker1_q.npz"] if args.design == "role"
                 else ["attacker1_q_t1.npz", "attacker1_q_t2.npz"])
        missing = [n for n in names if not (args.load / n).exists()]
        if missing:
            raise err(f"--load {args.load}: no {missing[0]} (a {args.design}-design run?)")
    if args.server_cmd is not None:
        cmd = shlex.split(args.server_cmd)
        if not cmd or shutil.which(cmd[0]) is None:
            raise err(f"--server-cmd: cannot run {args.server_cmd!r}")


class Run:
    """The five processes of one segment of an experiment, started at once, connected in order
    and always stopped."""

    def __init__(self, args: argparse.Namespace, out: Path, learn: bool,
                 plan: checkpoint.Plan | None = None, segment: checkpoint.Segment | None = None,
                 stop: runctl.StopSignals | None = None) -> None:
        self.args = args
        # absolute: the clients run with their log folder as working directory
        out = Path(out).resolve()
        self.out = out
        self.learn = learn
        self.plan = plan
        self.segment = segment or checkpoint.Segment(0, args.episodes, None, args.seed)
        self.stop_signals = stop
        self.procs: list[tuple[str, subprocess.Popen]] = []
        self.logs = out / "logs"
        self.logs.mkdir(parents=True, exist_ok=True)
        self.port, self.coach_port, self.olcoach_port = free_udp_ports(3)
        self.cpu: dict[str, float] = {}

    def sample_cpu(self) -> None:
        """CPU seconds (user + system) of every live process, from /proc (Linux only)."""
        tick = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
        for name, p in self.procs:
            try:
                fields = Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()
            except (OSError, IndexError):
                continue
            if fields and fields[0] != "Z":
                self.cpu[name] = (int(fields[11]) + int(fields[12])) / tick

    def _spawn(self, name: str, cmd: list[str], env: dict | None = None) -> subprocess.Popen:
        """A child in a session of its own (a signal to our group is ours to pass on, in
        order), that gets SIGTERM if this runner dies (``runctl.guarded``)."""
        log = open(self.logs / f"{name}.log", "a" if self.segment.first else "w")  # noqa: SIM115
        p = subprocess.Popen(runctl.guarded(cmd), stdout=log, stderr=subprocess.STDOUT,
                             cwd=self.logs, env=env, start_new_session=True)
        log.close()
        self.procs.append((name, p))
        return p

    def _client(self, module: str, name: str, extra: list[str], port: int,
                after: str | None = None) -> None:
        """Start a client now; it connects once ``after``'s ready file exists (the order of
        connection decides sides and numbers), so the imports of all run side by side."""
        ready = self.logs / f"{name}.ready"
        ready.unlink(missing_ok=True)
        cmd = [sys.executable, "-m", module, "--host", "127.0.0.1", "--port", str(port),
               "--timeout", str(self.args.timeout), "--connect-wait", "20",
               "--ready-file", str(ready), "--parent-pid", str(os.getpid()),
               *(["--after", str(self.logs / f"{after}.ready")] if after else []), *extra,
               *(self.plan.client_args(self.segment, name) if self.plan else [])]
        self._spawn(name, cmd)

    def _wait_connected(self) -> None:
        deadline = time.monotonic() + 60.0
        while not (self.logs / "trainer.ready").exists():
            if self.stop_signals is not None:
                self.stop_signals.check()
            for name, p in self.procs:
                if p.poll() is not None:
                    raise RuntimeError(f"{name} exited with status {p.returncode} before "
                                       f"connecting (see {self.logs / (name + '.log')})")
            if time.monotonic() > deadline:
                raise RuntimeError("the clients did not connect within 60 s")
            time.sleep(0.02)

    def _wait_server_bound(self, timeout: float = 180.0) -> None:
        """Until the server holds its three ports: the clients give up after 20 s of unanswered
        inits, and on a loaded machine a server loading its kernels can take longer than that
        (a study lost two seeds at a segment's restart so)."""
        server = dict(self.procs)["server"]
        deadline = time.monotonic() + timeout
        ports = [self.port, self.coach_port, self.olcoach_port]
        while not all(udp_port_taken(p) for p in ports):
            if self.stop_signals is not None:
                self.stop_signals.check()
            if server.poll() is not None:
                log = self.logs / "server.log"
                try:
                    taken = "already in use" in log.read_text(errors="replace")[-4000:]
                except OSError:
                    taken = False
                cls = _PortsTaken if taken else RuntimeError
                raise cls(f"the server exited with status {server.returncode} at start "
                          f"(see {log})")
            if time.monotonic() > deadline:
                raise RuntimeError(f"the server did not bind its ports within {timeout:.0f} s")
            time.sleep(0.02)

    def start(self) -> None:
        a = self.args
        if a.server_cmd:
            cmd = shlex.split(a.server_cmd)
            seed_args: list[str] = []
        else:
            cmd = default_server_cmd()
            seed_args = [f"server::random_seed={self.segment.server_seed}"]
        env = dict(os.environ)
        exe = shutil.which(cmd[0])
        if exe:
            libdir = str(Path(exe).resolve().parent)
            env["LD_LIBRARY_PATH"] = libdir + (":" + env["LD_LIBRARY_PATH"]
                                               if env.get("LD_LIBRARY_PATH") else "")
        # The clients start with the server: their imports and compiled kernels load while
        # the server loads its own, and the first one connects once the server holds its
        # ports (the runner writes server.ready then), so none races a server still starting.
        # The ports were free when chosen, but another process may bind one of them in the
        # second the server takes to start (an ephemeral port of anything on the machine):
        # then the server says so and exits, and server and clients start again on three fresh
        # ports (the clients have not connected: they were waiting for server.ready).
        server_ready = self.logs / "server.ready"
        for attempt in range(3):
            server_ready.unlink(missing_ok=True)
            self._spawn("server", [*cmd, f"server::port={self.port}",
                                   f"server::coach_port={self.coach_port}",
                                   f"server::olcoach_port={self.olcoach_port}",
                                   *SERVER_ARGS, *seed_args, *shlex.split(a.server_args),
                                   *(["server::synch_mode=false"] if a.real_time else [])],
                        env=env)
            self._clients()
            try:
                self._wait_server_bound()
                break
            except _PortsTaken:
                if attempt == 2:
                    raise
                for _name, p in self.procs:
                    p.kill()
                    p.wait()
                self.procs = []
                self.port, self.coach_port, self.olcoach_port = free_udp_ports(3)
        server_ready.write_text(f"{self.port} {self.coach_port} {self.olcoach_port}\n")
        self._wait_connected()

    def _clients(self) -> None:
        """Start the four clients; each connects after the one before it (sides and numbers
        follow the order), the first after the server is ready."""
        a = self.args
        for unum in (1, 2):
            extra = ["--design", a.design, "--seed", str(a.seed * 1000 + unum),
                     "--out", str(self.out), "--version", str(a.version),
                     "--policy", a.policy]
            if not self.learn:
                extra.append("--eval")
            else:
                extra += ["--alpha", str(a.alpha), "--gamma", str(a.gamma), "--lam", str(a.lam),
                          "--temperature", str(a.temperature)]
                if getattr(a, "snapshot_every", 0):
                    extra += ["--snapshot-every", str(a.snapshot_every)]
            self._client("agents.passing.attacker", f"attacker{unum}", extra, self.port,
                         after=f"attacker{unum - 1}" if unum > 1 else "server")
        self._client("agents.goalie", "goalie",
                     ["--version", str(a.version), *(["--track-shots"] if a.strong_goalie else [])],
                     self.port, after="attacker2")
        self._client("coach.trainer", "trainer",
                     ["--design", a.design, "--seed", str(a.seed),
                      "--max-cycles", str(a.max_cycles),
                      "--csv", str(self.out / "trainer_episodes.csv")], self.coach_port,
                     after="goalie")

    def trainer(self) -> subprocess.Popen:
        return dict(self.procs)["trainer"]

    def stop(self, interrupt: bool = False) -> None:
        """Players and trainer first (on SIGTERM they write their files and exit), the server
        last; whatever has not gone 5 s after its signal is killed."""
        clients = [(n, p) for n, p in self.procs if n != "server"]
        if interrupt:
            for _n, p in clients:
                if p.poll() is None:
                    p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + (5.0 if interrupt else 15.0)
        for _n, p in clients:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.send_signal(signal.SIGTERM)
        for _n, p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT if _n == "server" else signal.SIGTERM)
        for _n, p in self.procs:
            try:
                p.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def _read_csv(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def coordination(decisions: dict[int, list[dict[str, str]]]) -> tuple[float | None, int]:
    """Share of decisions at which exactly one attacker goes for the ball (captureBall, or an
    action with it) while the other runs to open, over decisions where both have acted in the
    episode. Task 2 (a still teammate) is left out."""
    events = []
    for unum, rows in decisions.items():
        for r in rows:
            if r["kind"] == "t2":
                continue
            events.append((int(r["episode"]), int(r["time"]), unum, r["action"]))
    events.sort()
    current: dict[int, str] = {}
    episode = None
    good = total = 0
    for ep, _t, unum, action in events:
        if ep != episode:
            current, episode = {}, ep
        current[unum] = action
        if len(current) == 2:
            total += 1
            a, b = current.values()
            if (a in BALL_ACTIONS) != (b in BALL_ACTIONS):
                good += 1
    return (good / total if total else None), total


def summarize(out: Path, design: str, seconds: float, requested: int) -> dict[str, object]:
    trainer = _read_csv(out / "trainer_episodes.csv")
    att = {u: _read_csv(out / f"attacker{u}_episodes.csv") for u in (1, 2)}
    dec = {u: _read_csv(out / f"attacker{u}_decisions.csv") for u in (1, 2)}
    n = len(trainer)
    outcomes: dict[str, int] = {}
    for r in trainer:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
    passes = sum(int(r["passes"]) for rows in att.values() for r in rows)
    coord, coord_n = coordination(dec)

    def pct(k: str, rows: list[dict[str, str]] = trainer) -> float:
        return 100.0 * sum(1 for r in rows if r["outcome"] == k) / len(rows) if rows else 0.0

    summary: dict[str, object] = {
        "design": design, "episodes_requested": requested, "episodes": n,
        "wall_seconds": round(seconds, 2),
        "episodes_per_minute": round(60.0 * n / seconds, 1) if seconds > 0 else None,
        "outcomes": outcomes,
        "goal_pct": round(pct("goal"), 2), "catch_pct": round(pct("catch"), 2),
        "out_pct": round(pct("out"), 2), "time_pct": round(pct("time"), 2),
        "mean_length": round(sum(int(r["length"]) for r in trainer) / n, 2) if n else None,
        "cycles": sum(int(r["length"]) for r in trainer),
        "passes_per_episode": round(passes / n, 3) if n else None,
        "coordination": round(coord, 4) if coord is not None else None,
        "coordination_decisions": coord_n,
        "mean_return": {f"attacker{u}": round(sum(float(r["return"]) for r in rows) / len(rows), 4)
                        if rows else None for u, rows in att.items()},
    }
    if design == "task":
        for kind in ("t1", "t2"):
            rows = [r for r in trainer if r["kind"] == kind]
            summary[kind] = {"episodes": len(rows),
                             **{f"{k}_pct": round(pct(k, rows), 2)
                                for k in ("goal", "catch", "out", "time", "capture")}}
        t1 = [r for u in (1, 2) for r in att[u] if r["kind"] == "t1"]
        summary["t1"]["success_pct"] = round(  # type: ignore[index]
            100.0 * sum(1 for r in t1 if float(r["return"]) >= 10.0) / len(t1), 2) if t1 else 0.0
        last = {r["episode"] for r in trainer if r["kind"] == "t1"}
        last = set(sorted(last, key=int)[-500:])
        t1_last = [r for r in t1 if r["episode"] in last]
        summary["t1_success_last500_pct"] = round(
            100.0 * sum(1 for r in t1_last if float(r["return"]) >= 10.0) / len(t1_last), 2
        ) if t1_last else None
        summary["t1_success_last500_episodes"] = len(last)
    return summary


def _moving(values: list[float], window: int) -> list[float]:
    out, acc = [], 0.0
    for i, v in enumerate(values):
        acc += v
        if i >= window:
            acc -= values[i - window]
        out.append(acc / min(i + 1, window))
    return out


def _import_plotting() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401


def write_plots(out: Path, design: str) -> list[Path]:
    """Learning curves: outcome rates, returns and episode length over episodes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trainer = _read_csv(out / "trainer_episodes.csv")
    if not trainer:
        return []
    window = max(5, min(200, len(trainer) // 20 or 5))
    paths = []
    fig, ax = plt.subplots(figsize=(7, 4))
    eps = [int(r["episode"]) for r in trainer]
    for k in ("goal", "catch", "out", "time", "capture"):
        ys = [1.0 if r["outcome"] == k else 0.0 for r in trainer]
        if any(ys):
            ax.plot(eps, [100 * v for v in _moving(ys, window)], label=k)
    ax.set_xlabel("episode")
    ax.set_ylabel(f"% of episodes (moving window {window})")
    ax.set_title(f"2 vs 1 passing, {design} design: outcomes")
    ax.legend()
    fig.tight_layout()
    p = out / "outcomes.png"
    fig.savefig(p, dpi=100)
    plt.close(fig)
    paths.append(p)
    fig, ax = plt.subplots(figsize=(7, 4))
    for u in (1, 2):
        rows = _read_csv(out / f"attacker{u}_episodes.csv")
        if rows:
            ax.plot([int(r["episode"]) for r in rows],
                    _moving([float(r["return"]) for r in rows], window), label=f"attacker {u}")
    ax2 = ax.twinx()
    ax2.plot(eps, _moving([float(r["length"]) for r in trainer], window), "k:", label="length")
    ax2.set_ylabel("episode length (cycles)")
    ax.set_xlabel("episode")
    ax.set_ylabel(f"return (moving window {window})")
    ax.set_title(f"2 vs 1 passing, {design} design: returns and length")
    ax.legend(loc="upper left")
    fig.tight_layout()
    p = out / "returns.png"
    fig.savefig(p, dpi=100)
    plt.close(fig)
    paths.append(p)
    return paths


def _experiment(args: argparse.Namespace, learn: bool) -> int:
    _check(args)
    if args.seeds is not None:
        from coach.experiments.seeds import run_study

        return run_study(args, learn)
    resumed = None
    if learn and args.resume is not None:
        resumed = checkpoint.resume_arguments(args, add_train_arguments)  # writes nothing
    tag = "" if args.policy == "learned" else f"-{args.policy}"
    out: Path = args.out or Path("runs") / f"passing-{args.design}{tag}-seed{args.seed}"
    if not learn and args.out is None and args.load is not None:
        out = args.load / f"eval{tag}"
    out.mkdir(parents=True, exist_ok=True)
    with runctl.lock_out(out), runctl.StopSignals() as stop:
        # a baseline never updates tables: nothing to checkpoint, one segment (as an eval)
        plan = checkpoint.Plan(args, out, learn and args.policy == "learned", resumed)
        if plan.done >= plan.total:
            print(f"{out}: all {plan.total} episodes are done already (--episodes N to go on)")
            return 0
        return _play(args, out, learn, plan, stop)


def _follow(run: Run, seg: checkpoint.Segment, bar: object, stop: runctl.StopSignals) -> None:
    """Wait for the segment's trainer to finish, drawing progress; a dead client is an error."""
    trainer = run.trainer()
    csv_path = run.out / "trainer_episodes.csv"
    while trainer.poll() is None:
        stop.check()
        time.sleep(0.2)
        run.sample_cpu()
        rows = _read_csv(csv_path)
        goals = sum(1 for r in rows[-50:] if r["outcome"] == "goal")
        bar.update(len(rows), f"goal {100.0 * goals / max(1, len(rows[-50:])):.0f}% (last 50)")
        dead = [n for n, p in run.procs if n != "trainer" and p.poll() is not None
                and (p.returncode != 0 or len(rows) < seg.last)]
        if dead:
            raise RuntimeError(f"{', '.join(dead)} stopped early (see {run.logs})")
    if trainer.returncode != 0:
        raise RuntimeError(f"trainer exited with status {trainer.returncode} "
                           f"(see {run.logs / 'trainer.log'})")
    bar.update(len(_read_csv(csv_path)), force=True)


def _play(args: argparse.Namespace, out: Path, learn: bool, plan: checkpoint.Plan,
          stop: runctl.StopSignals) -> int:
    """The segments of the run (one unless it checkpoints), then its summary and plots."""
    from coach.progress import Progress

    t0 = time.perf_counter()
    interrupted = False
    status = 0
    cpu = dict(plan.cpu_before)
    bar = Progress(plan.total, f"{'train' if learn else 'eval'} passing/{args.design}",
                   enabled=not args.no_progress)
    watcher = None
    try:
        for seg in plan.segments():
            stop.check()
            run = Run(args, out, learn, plan, seg, stop)
            try:
                run.start()
                if args.watch:
                    from coach.monitor.watch import start_watcher

                    watcher = start_watcher(run.port, args.watch, run.logs / "monitor.log")
                _import_plotting()  # now, while the clients play: a stop then only draws
                _follow(run, seg, bar, stop)
            except BaseException:
                run.stop(interrupt=True)
                raise
            else:
                run.stop()
            finally:
                if watcher is not None:
                    watcher.stop()
                    watcher = None
                for k, v in run.cpu.items():
                    cpu[k] = cpu.get(k, 0.0) + v
            plan.commit(seg, time.perf_counter() - t0, cpu)
    except KeyboardInterrupt as e:  # runctl.Stopped for SIGTERM and SIGHUP too
        interrupted = True
        status = runctl.exit_status(e)
    except RuntimeError as e:
        print(f"\nrolesoccer passing: {e}", file=sys.stderr)
        status = 1
    finally:
        bar.close()
        if watcher is not None:
            watcher.stop()
    seconds = time.perf_counter() - t0
    summary = summarize(out, args.design, plan.wall_before + seconds, plan.total)
    summary.update({"seed": args.seed, "learn": learn and args.policy == "learned",
                    "policy": args.policy, "server_cmd": args.server_cmd
                    or "rolesoccer-server", "interrupted": interrupted,
                    "cpu_seconds": {k: round(v, 2) for k, v in cpu.items()}})
    if learn:
        summary.update({"checkpoint_every": plan.every, "checkpoint_episodes": plan.done,
                        "resumed_from": plan.done_at_start})
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plots = write_plots(out, args.design)
    print(f"{summary['episodes']} episodes in {seconds:.1f} s "
          f"({summary['episodes_per_minute']} per minute): goal {summary['goal_pct']}%, "
          f"catch {summary['catch_pct']}%, out {summary['out_pct']}%, "
          f"time {summary['time_pct']}%, passes/episode {summary['passes_per_episode']}, "
          f"coordination {summary['coordination']}"
          + (f", task-1 success {summary['t1']['success_pct']}% (last 500 task-1 episodes "
             f"{summary['t1_success_last500_pct']}%)" if "t1" in summary else ""))
    print(f"wrote {out / 'summary.json'}" + (f" and {len(plots)} plots" if plots else ""))
    if interrupted and learn:
        print(f"stopped; rolesoccer train passing --resume {out} goes on from episode "
              f"{plan.done}", file=sys.stderr)
    if args.json:
        print(json.dumps(summary))
    return status


def train(args: argparse.Namespace) -> int:
    return _experiment(args, learn=True)


def evaluate(args: argparse.Namespace) -> int:
    return _experiment(args, learn=False)
