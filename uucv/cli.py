"""The ``uucv`` command: one sub-command per feature, each defined in its own module.

The modules are imported explicitly below (no lookup by name).  A sub-command module
exposes ``add_parser(subparsers) -> None`` (which sets ``func`` on its parser via
``set_defaults``) and its function takes the parsed ``argparse.Namespace`` and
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

from agents import tune_cli  # noqa: E402 (after the handler above)
from fuzzylang import cli as fuzzy_cli  # noqa: E402
from uucv import runtime_cli, sim_cli, sweep_cli  # noqa: E402
from uucv.guard import exit_status  # noqa: E402
from uucv_common.errors import UucvError  # noqa: E402

#: Modules that contribute sub-commands, in the order of ``uucv --help``.
COMMAND_MODULES = (fuzzy_cli, tune_cli, sim_cli, sweep_cli, runtime_cli)


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad flags through UucvError (exit 2, one line)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        command = self.prog.removeprefix("uucv").strip()  # "uucv sim" -> "sim"
        raise UucvError(f"{command}: {message}" if command else message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="uucv",
        description="Formation control of swarms of unmanned underwater crawling vehicles.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for module in COMMAND_MODULES:
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    def command() -> int | None:
        args = build_parser().parse_args(argv)
        return args.func(args)

    return exit_status(command)


if __name__ == "__main__":
    sys.exit(main())
