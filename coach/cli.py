"""The ``rolesoccer`` command: ``rolesoccer train <experiment>``, ``rolesoccer eval <experiment>``.

Commands and experiments are registries, so adding one is adding an entry:

* ``EXPERIMENTS`` maps an experiment name to the module implementing it. The module provides
  ``HELP`` (one line), ``add_train_arguments(parser)``, ``train(args) -> int`` and, if it can be
  evaluated, ``add_eval_arguments(parser)`` and ``evaluate(args) -> int``.
* ``COMMANDS`` maps a subcommand (``train``, ``eval``, later ``demo``) to a ``Command``: its help,
  a function adding its arguments to its parser, and the function run with the parsed args.

Bad input is one line on stderr and exit status 2, both for argparse's own errors and for value
checks an experiment makes (it raises ``UsageError``).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import ModuleType

EXPERIMENTS: dict[str, str] = {
    "carrytrack": "coach.experiments.carrytrack",
    "passing": "coach.experiments.passing",
}


class UsageError(Exception):
    """A command-line value out of range: reported as one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but an error is a single line (``prog: error: message``) and exit 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


@dataclass(frozen=True)
class Command:
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


def experiment_module(name: str) -> ModuleType:
    return importlib.import_module(EXPERIMENTS[name])


def _add_experiment_subparsers(
    parser: argparse.ArgumentParser, adder: str, runner: str, verb: str
) -> None:
    sub = parser.add_subparsers(
        dest="experiment", metavar="<experiment>", required=True, parser_class=OneLineParser
    )
    for name in EXPERIMENTS:
        module = experiment_module(name)
        if not hasattr(module, runner):
            continue
        p = sub.add_parser(name, help=module.HELP, description=f"{verb} {module.HELP}")
        getattr(module, adder)(p)
        p.set_defaults(_run=getattr(module, runner))


def _run_experiment(args: argparse.Namespace) -> int:
    return int(args._run(args))


def _client_command(module: str, help_text: str) -> Command:
    """A one-client subcommand (player, goalie, trainer) from a module's add_arguments/run."""

    def add(p: argparse.ArgumentParser) -> None:
        importlib.import_module(module).add_arguments(p)

    def run(args: argparse.Namespace) -> int:
        return int(importlib.import_module(module).run(args))

    return Command(help_text, add, run)


COMMANDS: dict[str, Command] = {
    "train": Command(
        "train an experiment's learners and write its results",
        lambda p: _add_experiment_subparsers(p, "add_train_arguments", "train", "Train:"),
        _run_experiment,
    ),
    "eval": Command(
        "run an experiment's learned policy greedily",
        lambda p: _add_experiment_subparsers(p, "add_eval_arguments", "evaluate", "Evaluate:"),
        _run_experiment,
    ),
    "player": _client_command("agents.passing.attacker", "start one learning 2 vs 1 attacker"),
    "goalie": _client_command("agents.goalie", "start the 2 vs 1 goalie"),
    "trainer": _client_command("coach.trainer", "start the 2 vs 1 passing trainer"),
    "demo": _client_command("coach.demo", "train both thesis experiments briefly, write a report"),
    "plot": _client_command("coach.plots.command", "figures from saved runs: policy maps, the "
                            "thesis-vs-ours table"),
    "sweep": _client_command("coach.sweep", "run a grid of train runs (process pool or Ray), "
                                            "tabulate the mean and 95 percent interval over seeds"),
    "monitor": _client_command("coach.monitor.watch", "watch a soccer server live in a browser"),
    "replay": _client_command("coach.monitor.replay", "replay a game log (.rcg, JSON) in a browser"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="rolesoccer",
        description="Role-based multi-agent Q(lambda) experiments (Cilden 2001) on rolesoccer.",
    )
    sub = parser.add_subparsers(
        dest="command", metavar="<command>", required=True, parser_class=OneLineParser
    )
    for name, command in COMMANDS.items():
        p = sub.add_parser(name, help=command.help, description=command.help)
        command.add_arguments(p)
        p.set_defaults(_command=command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``rolesoccer``; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return int(args._command.run(args))
    except UsageError as exc:
        sys.stderr.write(f"rolesoccer {args.command}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:  # outside an experiment's own handling (e.g. while compiling)
        sys.stderr.write(f"rolesoccer {args.command}: interrupted\n")
        return 130


if __name__ == "__main__":
    # Run through the imported module, so that experiments raising ``coach.cli.UsageError``
    # raise the class this ``main`` catches (not a second copy living in ``__main__``).
    from coach.cli import main as _main

    raise SystemExit(_main())
