"""How a command's errors reach the user: one line on stderr and an exit status, never a
traceback.  ``uucv.cli.main`` runs every sub-command through :func:`exit_status`, and so does
every process the launcher forks (``uucv.runtime.launch``), which runs a node's ``main``
directly rather than through the command line.

Ctrl-C while the command line is still importing its modules (a second or so: numpy,
matplotlib, the nodes) is no traceback either: ``python -m uucv`` and the ``uucv`` script
call :func:`uucv_common.interrupts.interrupt_exits_quietly` before those imports (it
imports nothing else, so it comes first), and :func:`exit_status` gives
Ctrl-C back to Python (a ``KeyboardInterrupt`` the command handles) when it starts it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from fuzzylang.errors import FuzzyError
from uucv_common.errors import UucvError
from uucv_common.interrupts import EXIT_INTERRUPTED, interrupt_raises

#: Bad input (a flag, a mission, a rule file, ...).
EXIT_BAD_INPUT = 2


def exit_status(command: Callable[[], int | None]) -> int:
    """Run ``command`` and return its exit status; a user error (:class:`UucvError`, a rule
    file's :class:`fuzzylang.FuzzyError`) is printed as ``uucv: <message>`` (exit 2), Ctrl-C
    as ``uucv: interrupted`` (130); an OSError or MemoryError that the command did not turn
    into a user error is printed in one line too (exit 1)."""
    try:
        interrupt_raises()
        return int(command() or 0)
    except (UucvError, FuzzyError) as exc:
        print(f"uucv: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("uucv: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return 0
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"uucv: {where}{exc.strerror or exc}", file=sys.stderr)
        return 1
    except MemoryError:
        print("uucv: out of memory; try a smaller input", file=sys.stderr)
        return 1
