"""Ctrl-C before a command has started: the process ends quietly, without a traceback.

The command line spends a second or so importing its modules (numpy, matplotlib, the nodes)
before ``uucv.guard.exit_status`` runs the command; a ``KeyboardInterrupt`` raised inside one
of those imports would print a traceback.  ``python -m uucv`` and the ``uucv`` script call
:func:`interrupt_exits_quietly` first thing, and ``exit_status`` calls
:func:`interrupt_raises` when it starts the command.  This module imports only the standard
library's ``os``, ``signal`` and ``contextlib``, so it can come before everything else.
"""

from __future__ import annotations

import contextlib
import os
import signal
from collections.abc import Iterator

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


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[list[int]]:
    """While active, SIGTERM raises KeyboardInterrupt (so the command stops as on Ctrl-C and
    writes what it has: SIGTERM is what ``timeout``, systemd, docker and CI runners send);
    yields a list that holds the signal number once one arrived."""
    caught: list[int] = []

    def handler(signum: int, frame: object) -> None:
        caught.append(signum)
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave signals alone
        yield caught
        return
    try:
        yield caught
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def interrupts_deferred(caught: list[int]) -> Iterator[None]:
    """While active, Ctrl-C and SIGTERM are noted in ``caught`` and raise nothing: for the
    stretch after a run, while its record is written (a signal that arrives then, e.g. the
    SIGTERM every child of a killed launcher gets at once, must not cost the files)."""
    def note(signum: int, frame: object) -> None:
        caught.append(signum)

    try:
        previous = {sig: signal.signal(sig, note) for sig in (signal.SIGINT, signal.SIGTERM)}
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def interrupted_status(caught: list[int]) -> int:
    """The exit status of a command stopped by a signal: 128 + the signal (130 for Ctrl-C,
    143 for SIGTERM); ``caught`` as :func:`sigterm_as_interrupt` yields it."""
    return 128 + (caught[0] if caught else signal.SIGINT)


def interrupted_by(caught: list[int]) -> str:
    """The name of the signal that stopped the command (``SIGINT``, ``SIGTERM``)."""
    return signal.Signals(caught[0] if caught else signal.SIGINT).name
