"""The ``uucv`` command: one sub-command per feature, each defined in its own module.

The modules are imported explicitly below (no lookup by name); the runtime's commands
(``uucv agent``, started once per vehicle) import only :mod:`uucv.runtime_cli`.  A
sub-command module exposes ``add_parser(subparsers) -> None`` (which sets ``func`` on its
parser via ``set_defaults``) and its function takes the parsed ``argparse.Namespace`` and
returns an exit code.  User errors raise :class:`uucv_common.errors.UucvError` or, from the rule
language, :class:`fuzzylang.errors.FuzzyError` (its own base class: fuzzylang imports nothing
of the project); :func:`uucv.guard.exit_status` prints them as ``uucv: <message>`` on stderr
and exits 2, never with a traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from uucv_common.interrupts import interrupt_exits_quietly

if os.path.basename(sys.argv[0]).removesuffix(".exe") == "uucv":
    # The ``uucv`` script imports this module first: Ctrl-C during the imports below exits
    # quietly, as under ``python -m uucv`` (uucv/__main__.py).  Other importers (tests, a
    # program using uucv as a library) keep their own Ctrl-C.
    interrupt_exits_quietly()

from uucv import runtime_cli  # noqa: E402 (after the handler above)
from uucv.guard import exit_status  # noqa: E402
from uucv_common.errors import UucvError  # noqa: E402

#: The sub-commands :mod:`uucv.runtime_cli` defines (checked in tests/uucv/test_cli.py):
#: ``uucv agent``, started once per vehicle, imports that module alone.
RUNTIME_COMMANDS = ("world", "board", "agent", "router", "run", "keys")


def command_modules(argv: Sequence[str] | None = None) -> tuple:
    """The modules that contribute sub-commands, in the order of ``uucv --help``; only
    :mod:`uucv.runtime_cli` when the command line ``argv`` starts with one of its commands
    (the other modules' imports are a process start's cost that an agent does not need).
    ``argv`` None: every module."""
    if argv and argv[0] in RUNTIME_COMMANDS:
        return (runtime_cli,)
    from agents import tune_cli
    from fuzzylang import cli as fuzzy_cli
    from uucv import sim_cli, sweep_cli

    return (fuzzy_cli, tune_cli, sim_cli, sweep_cli, runtime_cli)


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad flags through UucvError (exit 2, one line)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        command = self.prog.removeprefix("uucv").strip()  # "uucv sim" -> "sim"
        raise UucvError(f"{command}: {message}" if command else message)


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser of the command line ``argv`` (:func:`command_modules`; None: every
    sub-command)."""
    parser = _Parser(
        prog="uucv",
        description="Formation control of swarms of unmanned underwater crawling vehicles.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for module in command_modules(argv):
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    line = sys.argv[1:] if argv is None else list(argv)

    def command() -> int | None:
        args = build_parser(line).parse_args(line)
        return args.func(args)

    return exit_status(command)


if __name__ == "__main__":
    sys.exit(main())
