"""``rolesoccer-server``: start the simulator where rcssserver would start.

Arguments are rcssserver's: ``server::name=value``, ``player::name=value``,
``CSVSaver::name=value`` (also ``server::name value``), plus ``server::random_seed=N`` (ours:
rcssserver cannot seed its simulation). Config files ``server.conf`` and ``player.conf`` are read
from ``$RCSS_CONF_DIR`` or ``~/.rcssserver`` when they exist; the command line wins over them. A
bad name or value is one line on stderr naming it, exit status 2.
"""

from __future__ import annotations

import gc
import os
import signal
import sys
from pathlib import Path

import trio

from protocol import params as P

__all__ = ["main", "build_stadium"]

VERSION = "rolesoccer-server 0.1.0 (rcssserver 19.0.0 protocol)"

HELP = """usage: rolesoccer-server [--host HOST] [server::NAME=VALUE ...] [player::NAME=VALUE ...]
                         [CSVSaver::NAME=VALUE ...]

A RoboCup Soccer Server 2D compatible with rcssserver 19.0.0.

Options:
  --host HOST       interface to bind (default 127.0.0.1; 0.0.0.0 exposes all)
  --help            this text
  --version         print the version
  --list-params     print every parameter with its default and exit
  --no-conf         do not read server.conf / player.conf
  --warm-up         compile the kernels into numba's cache, build them ahead of time, and exit
                    (make install does)

Parameters use rcssserver's names, e.g.:
  server::port=6000 server::coach_port=6001 server::olcoach_port=6002
  server::synch_mode=true server::coach=true server::auto_mode=false
  server::random_seed=42   (rolesoccer only: reproducible runs)
"""


def _conf_overrides(use_conf: bool) -> tuple[dict, dict]:
    if not use_conf:
        return {}, {}
    conf_dir = os.environ.get("RCSS_CONF_DIR") or str(Path.home() / ".rcssserver")
    sv: dict = {}
    pl: dict = {}
    for name in ("server.conf", "player.conf"):
        path = Path(conf_dir) / name
        if path.is_file():
            s, p, _ = P.read_conf(path)
            sv.update(s)
            pl.update(p)
    return sv, pl


def build_stadium(argv: list[str], host: str = "127.0.0.1", use_conf: bool = True,
                  log=None):
    """Parse rcssserver arguments and open the stadium's sockets (used by tests too)."""
    from server.stadium import Stadium

    sv_conf, pl_conf = _conf_overrides(use_conf)
    sv, pl, _csv = P.parse_cli(argv)
    sp = P.server_params({**sv_conf, **sv})
    pp = P.player_params({**pl_conf, **pl})
    seed = int(getattr(sp, "random_seed", -1))
    warm_up()
    return Stadium(sp, pp, host=host, seed=seed, log=log)


def warm_up() -> None:
    """Compile, or load, the sensor kernels before any socket opens: a first ``see`` must not
    stall the game (the physics kernels load in ``init_weather``)."""
    from server.kernel_build import warm_up_sensors

    warm_up_sensors()


async def _serve(stadium) -> None:
    from server.timer import run_realtime, run_synch

    with trio.open_signal_receiver(*_SIGNALS) as signals:
        # From here to the end of trio.run a signal outside the receiver (trio re-delivers what
        # it had not read when the receiver closes) is counted, never raised into the loop.
        _Signals.armed = False
        async with trio.open_nursery() as nursery:

            async def watch() -> None:
                async for _ in signals:
                    _Signals.seen += 1
                    stadium.alive = False
                    nursery.cancel_scope.cancel()
                    return

            nursery.start_soon(watch)
            if stadium.sp.synch_mode:
                await run_synch(stadium, own_thread=True)
            else:
                await run_realtime(stadium)
            nursery.cancel_scope.cancel()


# rcssserver's main installs one handler for all three: each finishes the game (logs closed)
_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class _SecondSignal(Exception):
    """A signal arrived outside the trio loop, while a wait (start-up, the teams' exit) could
    be cut short by it."""


class _Signals:
    """Signals seen outside trio's receiver, and whether one may interrupt what runs now.

    A Python signal handler runs between any two bytecodes, so a handler that always raises
    can land in trio's scheduler (a TrioInternalError) or between the end of one shutdown step
    and the next (logs left unfinished): both were seen with a second signal 0-4 ms after the
    first under load. So the handler raises only while ``armed``, at most once per arming, and
    only around waits that are safe to cut short; otherwise it counts the signal.
    """

    armed = False
    seen = 0


def _on_signal(signum: int, frame: object) -> None:
    _Signals.seen += 1
    if _Signals.armed:
        _Signals.armed = False
        raise _SecondSignal(signum)


def _shutdown(stadium, msg: str) -> None:
    """Stadium::finalize, hurried by a second signal but never leaving broken logs.

    The only slow part is waiting for the teams ``server::team_l_start`` started; a second
    signal (or one that already came) cuts that short. Closing the logs and printing the
    results run with the handler disarmed, so any signal then is only counted: rcssserver,
    too, finalizes once and ignores what follows.
    """
    _Signals.armed = False
    for sig in _SIGNALS:
        signal.signal(sig, _on_signal)
    if _Signals.seen < 2:
        try:
            _Signals.armed = True
            stadium.team_starter.kill()
            _Signals.armed = False
        except _SecondSignal:
            pass
    _Signals.armed = False
    stadium.team_starter.kill(wait=False)
    stadium.finalize(msg)
    stadium.close()
    # Python's exit puts its handlers back to the default (death by the signal, status -N):
    # what comes after the results are out is ignored instead
    for sig in _SIGNALS:
        signal.signal(sig, signal.SIG_IGN)


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    host = "127.0.0.1"
    use_conf = True
    rest: list[str] = []
    i = 0
    while i < len(args):
        a = args[i]
        if a in ("-h", "--help", "help"):
            print(HELP)
            return 0
        if a in ("--version", "-v"):
            print(VERSION)
            return 0
        if a == "--list-params":
            for row in P.SERVER_PARAMS:
                print(f"server::{row[0]} = {row[2]}")
            return 0
        if a == "--warm-up":  # fill numba's cache and build the kernels (make install), exit
            os.environ["ROLESOCCER_KERNELS"] = "jit"  # numba's cache is what this warms
            from server import kernel_cache

            why = kernel_cache.ensure_writable()
            watch = kernel_cache.CompileWatch(lambda m: print(f"rolesoccer-server: {m}"), why)
            from server import kernel_build

            pending = kernel_build.start_build()  # on the other core, while this one warms
            kernel_build.warm_up_all()
            watch.stop()
            said = watch.report(why)
            if said:
                print(f"rolesoccer-server: {said}")
            built = pending if isinstance(pending, str) else pending.result()
            print(f"rolesoccer-server: {built}", flush=True)
            return 0
        if a == "--no-conf":
            use_conf = False
        elif a == "--host":
            if i + 1 >= len(args):
                print("rolesoccer-server: --host needs a value", file=sys.stderr)
                return 2
            host = args[i + 1]
            i += 1
        elif a.startswith("--host="):
            host = a.split("=", 1)[1]
        else:
            rest.append(a)
        i += 1

    def log(msg: str) -> None:
        print(msg, flush=True)

    from server import kernel_cache

    why = kernel_cache.ensure_writable()  # before numba is imported (build_stadium does)
    watch = kernel_cache.CompileWatch(lambda m: print(f"rolesoccer-server: {m}", flush=True), why)
    try:
        stadium = build_stadium(rest, host=host, use_conf=use_conf, log=log)
    except (P.ParamError, ValueError) as exc:
        print(f"rolesoccer-server: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"rolesoccer-server: cannot open sockets: {exc}", file=sys.stderr)
        return 2
    # Everything loaded so far (numpy, numba and LLVM's objects, the parameter tables: most of
    # the heap) lives as long as the server: kept out of the collector's full passes, which
    # would otherwise scan it all and stall a real-time cycle (the fuzz soak check saw 180 ms).
    watch.stop()
    gc.freeze()
    said = watch.report(why)
    if said:
        print(f"rolesoccer-server: {said}", flush=True)
    # From here a signal, even before trio's receiver is in place (or after it is gone),
    # shuts the game down with its logs finished.
    _Signals.armed = True
    for sig in _SIGNALS:
        signal.signal(sig, _on_signal)
    try:
        p, c, o = stadium.ports
        print(VERSION, flush=True)
        print(f"Listening on {host}: players/monitors {p}, trainer {c}, online coach {o}; "
              f"{'synch' if stadium.sp.synch_mode else 'real-time'} mode, seed {stadium.seed}",
              flush=True)
        trio.run(_serve, stadium)
    except (KeyboardInterrupt, _SecondSignal):
        pass
    finally:
        # Stadium::finalize (a no-op after game over): the logs are completed and renamed
        _Signals.armed = False
        _shutdown(stadium, "Server Killed. Exiting...")
    return 0
