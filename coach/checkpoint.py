"""Checkpoints of a ``train passing`` run, and ``--resume``: a long study survives being stopped.

Why segments: a run is five processes, and one of them, the server, holds random state no client
can read or set (its noise stream, its clock, each player's see phase). A resumed run cannot
put that state back, so instead every run is cut, at every ``--checkpoint-every`` episodes
(counted from 0: 500, 1000, ...), into segments that each start from nothing but files: a fresh
server seeded with :func:`server_seed`, attackers that load their Q-tables and random state,
a trainer that loads its random state and episode count. A run that never stops goes through
exactly the same restarts as one stopped and resumed, so both end with the same Q-tables bit
for bit and the same episodes (``tests/test_run_resume.py``). The price is one restart of the
processes per segment (see the closing note of the issue for the overhead).

Layout: ``OUT/checkpoints/ckpt-<episodes>/`` holds copies of the Q-tables, the state files
(``attacker<U>_state.json``, ``trainer_state.json``) and the CSVs as they were when that
segment ended, and ``checkpoint.json`` (format, rolesoccer version, the run's options, the
files' sizes and SHA-256, and the SHA-256 of the manifest itself). It is written as ``ckpt-<episodes>.tmp`` and renamed when complete,
then older checkpoints are removed: at every moment the newest complete checkpoint is whole.
``ckpt-0000000`` is written when a run starts (with copies of ``--load`` tables), so any run
of this version can be resumed.

``--resume DIR`` reads the newest checkpoint of DIR, checks it entirely before writing
anything (another design or option, another rolesoccer version, a missing or damaged file:
one line, exit status 2), takes the run's options from it (options given on the command line
must agree, but for ``--episodes``, which may raise the total, and the few that do not change
results), restores the CSVs to the checkpoint's episodes and goes on to the requested total.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

__all__ = ["FORMAT", "Plan", "Segment", "resume_arguments", "server_seed", "rolesoccer_version"]

FORMAT = 1
FOLDER = "checkpoints"
MANIFEST = "checkpoint.json"
TRAINER_STATE = "trainer_state.json"
#: options that may differ between a run and its resumption (they change no result, or, for
#: ``episodes``, only how far it goes)
FREE_OPTIONS = {"episodes", "no_progress", "timeout", "out", "resume", "checkpoint_every",
                "json", "jobs"}
PATH_OPTIONS = {"out", "load", "resume"}


def _usage_error(message: str) -> Exception:
    from coach.cli import UsageError

    return UsageError(message)


def rolesoccer_version() -> str:
    try:
        from importlib.metadata import version

        return version("rolesoccer")
    except Exception:  # noqa: BLE001 - not installed: a checkout run in place
        return "unknown"


def server_seed(seed: int, first_episode: int) -> int:
    """The server's ``random_seed`` for the segment starting after ``first_episode`` episodes:
    the run's seed for the first segment (a short run is what it always was), then one of its
    own for each later segment."""
    return seed if first_episode == 0 else (seed * 1_000_003 + first_episode) % 2**31


def csv_files() -> list[str]:
    return ["trainer_episodes.csv", *(f"attacker{u}_{k}.csv" for u in (1, 2)
                                      for k in ("episodes", "decisions"))]


def table_files(design: str) -> list[str]:
    if design == "role":
        return [f"attacker{u}_q.npz" for u in (1, 2)]
    return [f"attacker{u}_q_{t}.npz" for u in (1, 2) for t in ("t1", "t2")]


def state_files() -> list[str]:
    return [TRAINER_STATE, "attacker1_state.json", "attacker2_state.json"]


def _digest(manifest: dict) -> str:
    """SHA-256 of a manifest without its own ``checksum`` entry, in a canonical form."""
    rest = {k: v for k, v in manifest.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(rest, sort_keys=True).encode()).hexdigest()


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _jsonable(value: object) -> object:
    if isinstance(value, Path):
        return str(value)
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return repr(value)


def stored_options(args: argparse.Namespace) -> dict[str, object]:
    """The run's options as JSON (no internal ``_`` entries, paths as strings)."""
    return {k: _jsonable(v) for k, v in vars(args).items()
            if not k.startswith("_") and not callable(v)}


# ---------------------------------------------------------------------------- reading one
@dataclass
class Checkpoint:
    folder: Path
    manifest: dict

    @property
    def episodes(self) -> int:
        return int(self.manifest["episodes_done"])

    def has(self, name: str) -> bool:
        return name in self.manifest["files"]


def _number(p: Path) -> int | None:
    tail = p.name[len("ckpt-"):]
    return int(tail) if p.name.startswith("ckpt-") and tail.isdigit() else None


def latest(run: Path) -> Checkpoint:
    """The newest complete checkpoint of ``run``, checked file by file; a usage error naming
    what is wrong otherwise (nothing is written)."""
    where = f"--resume {run}"
    found = sorted((n, p) for p in (run / FOLDER).glob("ckpt-*")
                   if p.is_dir() and (n := _number(p)) is not None)
    if not found:
        raise _usage_error(f"{where}: no checkpoint there (not a folder of rolesoccer train "
                           f"passing, or made before checkpoints existed)")
    folder = found[-1][1]
    try:
        m = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        m = None
    if isinstance(m, dict):  # what it says it is first: the clearest message
        if m.get("experiment") != "passing":
            raise _usage_error(f"{where}: a checkpoint of {m.get('experiment')!r}, "
                               f"not of passing")
        version = rolesoccer_version()
        if m.get("format") != FORMAT or m.get("rolesoccer") != version:
            raise _usage_error(f"{where}: checkpoint written by rolesoccer "
                               f"{m.get('rolesoccer')} (format {m.get('format')}); this is "
                               f"rolesoccer {version} (format {FORMAT})")
    if not (isinstance(m, dict) and isinstance(m.get("files"), dict)
            and isinstance(m.get("args"), dict) and isinstance(m.get("episodes_done"), int)
            and m.get("checksum") == _digest(m)):
        raise _usage_error(f"{where}: checkpoint {folder.name} is corrupt (unreadable "
                           f"{MANIFEST})")
    for name, info in m["files"].items():
        p = folder / name
        if not isinstance(info, dict):
            raise _usage_error(f"{where}: checkpoint {folder.name} is corrupt ({MANIFEST})")
        if "/" in name or name.startswith(".") or not p.is_file():
            raise _usage_error(f"{where}: checkpoint {folder.name} is missing {name}")
        if p.stat().st_size != info.get("bytes") or _sha256(p) != info.get("sha256"):
            raise _usage_error(f"{where}: checkpoint {folder.name} is corrupt ({name} does "
                               f"not match its checksum)")
    return Checkpoint(folder, m)


def resume_arguments(args: argparse.Namespace,
                     add_arguments: Callable[[argparse.ArgumentParser], None]) -> Checkpoint:
    """Check ``args.resume`` and fill ``args`` with the run's options from its checkpoint.

    An option left at its default takes the checkpoint's value; one given with another value
    than the checkpoint's is a usage error (another design, seed, ...), but for
    ``FREE_OPTIONS``. ``--episodes`` below what the checkpoint has done is an error too.
    """
    run = Path(args.resume)
    if not run.is_dir():
        raise _usage_error(f"--resume {run}: no such directory")
    if args.out is not None and Path(args.out).resolve() != run.resolve():
        raise _usage_error(f"--resume {run} goes on in that folder; --out {args.out} differs")
    ck = latest(run)
    parser = argparse.ArgumentParser(add_help=False)
    add_arguments(parser)
    defaults = {k: _jsonable(v) for k, v in vars(parser.parse_args([])).items()}
    for key, value in ck.manifest["args"].items():
        if key not in vars(args) or key in ("out", "resume"):
            continue
        current = _jsonable(getattr(args, key))
        if current == value:
            continue
        if current == defaults.get(key):
            setattr(args, key, Path(value) if key in PATH_OPTIONS and value is not None
                    else value)
        elif key not in FREE_OPTIONS:
            flag = "--" + key.replace("_", "-")
            raise _usage_error(f"--resume {run}: that run has {flag} {value}, not {current}")
    if args.episodes < ck.episodes:
        raise _usage_error(f"--resume {run}: it has {ck.episodes} episodes done already, "
                           f"more than --episodes {args.episodes}")
    args.out = run
    return ck


# ---------------------------------------------------------------------------- a run's plan
@dataclass(frozen=True)
class Segment:
    """Episodes ``first + 1 .. last`` played by one set of processes."""

    first: int
    last: int
    source: Path | None  # the checkpoint it starts from (None: from nothing)
    server_seed: int


class Plan:
    """The segments of a run and its checkpoints. ``learn=False`` (eval): one segment, none."""

    def __init__(self, args: argparse.Namespace, out: Path, learn: bool,
                 resumed: Checkpoint | None = None) -> None:
        self.args = args
        self.out = Path(out).resolve()
        self.learn = learn
        self.design = args.design
        self.total = int(args.episodes)
        self.every = int(getattr(args, "checkpoint_every", 0) or 0) if learn else 0
        self.wall_before = 0.0
        self.cpu_before: dict[str, float] = {}
        self.source: Checkpoint | None = None
        self._done = 0
        if resumed is not None:
            self._restore(resumed)
        else:
            if learn:
                self._refuse_to_lose_a_stopped_run()
            self._clear()
            if learn:
                self._write(0, 0.0, {}, extra=self._loaded_tables())
        #: where this session started (0, or the checkpoint resumed)
        self.done_at_start = self._done

    @property
    def done(self) -> int:
        """Episodes played and kept (in the CSVs, and for training in a checkpoint)."""
        return self._done

    # ------------------------------------------------------------------ setting out
    def _refuse_to_lose_a_stopped_run(self) -> None:
        """A fresh run would delete the checkpoints of a stopped one: refuse instead (a run
        stopped before its first checkpoint, or complete, has nothing to lose)."""
        found = sorted((n, p) for p in (self.out / FOLDER).glob("ckpt-*")
                       if p.is_dir() and (n := _number(p)) is not None)
        if not found:
            return
        try:
            m = json.loads((found[-1][1] / MANIFEST).read_text())
            done, total = int(m["episodes_done"]), int(m["episodes_requested"])
        except (OSError, ValueError, KeyError, TypeError):
            return
        if 0 < done < total:
            raise _usage_error(f"{self.out} holds a run stopped at episode {done} of {total}: "
                               f"--resume {self.out} goes on; remove {self.out / FOLDER} to "
                               f"start it again")

    def _clear(self) -> None:
        for name in [*csv_files(), "summary.json", *state_files()]:
            (self.out / name).unlink(missing_ok=True)
        shutil.rmtree(self.out / FOLDER, ignore_errors=True)

    def _load_dir(self) -> Path | None:
        """``--load``'s folder, for the learned policy (a baseline policy has no tables)."""
        load = getattr(self.args, "load", None)
        if load is None or getattr(self.args, "policy", "learned") != "learned":
            return None
        return Path(load)

    def _loaded_tables(self) -> dict[str, Path]:
        load = self._load_dir()
        if load is None:
            return {}
        return {n: load / n for n in table_files(self.design) if (load / n).exists()}

    def _restore(self, ck: Checkpoint) -> None:
        """``out`` as it was at the checkpoint: its CSVs (later rows dropped), no others."""
        for name in csv_files():
            if ck.has(name):
                shutil.copyfile(ck.folder / name, self.out / name)
            else:
                (self.out / name).unlink(missing_ok=True)
        self.source = ck
        self._done = ck.episodes
        self.wall_before = float(ck.manifest.get("wall_seconds", 0.0))
        self.cpu_before = {k: float(v) for k, v in ck.manifest.get("cpu_seconds", {}).items()}

    # ------------------------------------------------------------------ segments
    def segments(self) -> Iterator[Segment]:
        """The segments still to play; each starts from the checkpoint the previous made."""
        while self.done < self.total:
            first = self.done
            last = self.total
            if self.every > 0:
                last = min(self.total, (first // self.every + 1) * self.every)
            yield Segment(first, last, self.source.folder if self.source else None,
                          server_seed(int(self.args.seed), first))

    def client_args(self, seg: Segment, name: str) -> list[str]:
        """The options that put a client where ``seg`` starts."""
        ck = self.source if seg.source is not None else None
        if name.startswith("attacker"):
            if ck is not None and ck.has(f"{name}_state.json"):
                return ["--resume", str(ck.folder)]
            if ck is not None and any(ck.has(t) for t in table_files(self.design)):
                return ["--load", str(ck.folder)]  # the --load tables, copied at the start
            load = self._load_dir()
            return ["--load", str(load.resolve())] if load is not None else []
        if name == "trainer":
            out = ["--episodes", str(seg.last)]
            if self.learn:
                out += ["--state", str(self.out / TRAINER_STATE)]
            if ck is not None and ck.has(TRAINER_STATE):
                out += ["--resume", str(ck.folder / TRAINER_STATE)]
            return out
        return []

    def commit(self, seg: Segment, wall_seconds: float, cpu: dict[str, float]) -> None:
        """After a segment that ended normally: check it, then write its checkpoint."""
        if not self.learn:
            self._done = seg.last
            return
        path = self.out / "trainer_episodes.csv"
        rows = max(0, len(path.read_text().splitlines()) - 1) if path.exists() else 0
        if rows != seg.last:
            raise RuntimeError(f"the segment ended with {rows} episodes in {path.name}, "
                               f"not {seg.last}")
        names = [*table_files(self.design), *state_files(), *csv_files()]
        missing = [n for n in [*table_files(self.design), *state_files()]
                   if not (self.out / n).exists()]
        if missing:
            raise RuntimeError(f"the segment ended without {missing[0]}")
        self._write(seg.last, wall_seconds, cpu,
                    extra={n: self.out / n for n in names if (self.out / n).exists()})

    def _write(self, episodes: int, wall_seconds: float, cpu: dict[str, float],
               extra: dict[str, Path]) -> None:
        """Copy ``extra`` into ``ckpt-<episodes>.tmp`` with a manifest, fsync, rename it into
        place, then drop older checkpoints."""
        root = self.out / FOLDER
        root.mkdir(exist_ok=True)
        final = root / f"ckpt-{episodes:07d}"
        tmp = root / (final.name + ".tmp")
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
        files = {}
        for name, src in extra.items():
            dst = tmp / name
            shutil.copyfile(src, dst)
            files[name] = {"bytes": dst.stat().st_size, "sha256": _sha256(dst)}
        manifest = {
            "format": FORMAT, "rolesoccer": rolesoccer_version(), "experiment": "passing",
            "design": self.design, "episodes_done": episodes, "episodes_requested": self.total,
            "checkpoint_every": self.every, "args": stored_options(self.args),
            "wall_seconds": round(self.wall_before + wall_seconds, 3),
            "cpu_seconds": {k: round(v, 3) for k, v in cpu.items()},
            "files": files,
        }
        manifest["checksum"] = _digest(manifest)
        (tmp / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n")
        for p in tmp.iterdir():
            _fsync(p)
        _fsync(tmp)
        if final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)
        _fsync(root)
        for p in root.iterdir():
            if p != final and p.name.startswith("ckpt-"):
                shutil.rmtree(p, ignore_errors=True)
        self.source = Checkpoint(final, manifest)
        self._done = episodes


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
