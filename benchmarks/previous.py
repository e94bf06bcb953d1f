"""What the benchmarks that time the current code against its earlier version share.

The earlier versions themselves are the tests' oracles, in tests/oracles.py; the benchmarks
import them from there (put the repository root on ``sys.path`` first) and time both with
:func:`timed` in the same run.
"""

from __future__ import annotations

import time


def timed(fn, *args):
    """``(seconds, value)`` of one call ``fn(*args)`` (wall clock, ``time.perf_counter``)."""
    t0 = time.perf_counter()
    value = fn(*args)
    return time.perf_counter() - t0, value
