"""The one progress line of ``uucv sim``, ``uucv run``, ``uucv world`` and ``uucv sweep``.

On a terminal the line is rewritten in place and log lines are printed above it; into a file
or a pipe it is written as a line of its own, once per tenth of the work (or at every update,
``every_update``).  :class:`ProgressLine` is thread-safe: the launcher logs from one thread
per child while its progress comes from the world's.
"""

from __future__ import annotations

import threading
import time
from typing import TextIO

#: Width of the bar, characters.
BAR_WIDTH = 30


class ProgressLine:
    """``label [#####.....] text`` on ``stream``; nothing at all when ``quiet``."""

    def __init__(self, stream: TextIO, label: str, *, quiet: bool = False,
                 every_update: bool = False) -> None:
        self.stream, self.label, self.quiet = stream, label, quiet
        self.every_update = every_update
        self.tty = stream.isatty()
        self.start = time.monotonic()
        self.last_tenth = -1
        self.lock = threading.Lock()

    @property
    def elapsed_s(self) -> float:
        return time.monotonic() - self.start

    def show(self, fraction: float, text: str) -> None:
        """The line at ``fraction`` (0..1) of the work, followed by ``text``."""
        if self.quiet:
            return
        bar = "#" * int(round(BAR_WIDTH * fraction))
        line = f"{self.label} [{bar:.<{BAR_WIDTH}}] {text}"
        with self.lock:
            if self.tty:
                self.stream.write("\r" + line + ("\n" if fraction >= 1.0 else ""))
            elif self.every_update or int(10 * fraction) > self.last_tenth:
                self.last_tenth = int(10 * fraction)
                self.stream.write(line + "\n")
            self.stream.flush()

    def log(self, line: str) -> None:
        """A line of its own, above the progress line."""
        with self.lock:
            self.stream.write(("\r\033[K" if self.tty else "") + line + "\n")
            self.stream.flush()


def fraction(done: int, total: int) -> float:
    """``done / total``, 1 when there is nothing to do."""
    return done / total if total else 1.0
