"""Ctrl-C before a command has started: the process ends quietly, without a traceback.

The command line spends a second or so importing its modules (numpy, matplotlib, the nodes)
before ``uucv.guard.exit_status`` runs the command; a ``KeyboardInterrupt`` raised inside one
of those imports would print a traceback.  ``python -m uucv`` and the ``uucv`` script call
:func:`interrupt_exits_quietly` first thing, and ``exit_status`` calls
:func:`interrupt_raises` when it starts the command.  This module imports only the standard
library's ``os`` and ``signal``, so it can come before everything else.
"""

from __future__ import annotations

import os
import signal

#: The exit status of a process ended by Ctrl-C (128 + SIGINT).
EXIT_INTERRUPTED = 130


def _exit_interrupted(signum: int, frame: object) -> None:
    os.write(2, b"uucv: interrupted\n")
    os._exit(EXIT_INTERRUPTED)  # nothing was written yet: nothing to clean up


def interrupt_exits_quietly() -> None:
    """Until :func:`interrupt_raises`, Ctrl-C ends the process at once with ``uucv:
    interrupted`` on stderr and status 130.  Only Python's own handler is replaced: an
    ignored SIGINT (a background job) or a handler somebody else installed is left alone."""
    try:
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            signal.signal(signal.SIGINT, _exit_interrupted)
    except ValueError:  # not the main thread
        pass


def interrupt_raises() -> None:
    """Ctrl-C raises ``KeyboardInterrupt`` again (undoes :func:`interrupt_exits_quietly`)."""
    try:
        if signal.getsignal(signal.SIGINT) is _exit_interrupted:
            signal.signal(signal.SIGINT, signal.default_int_handler)
    except ValueError:  # not the main thread
        pass
