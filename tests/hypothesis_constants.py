"""Hypothesis without the literals of the project's own modules.

Hypothesis (6.13x on) also draws constants it finds in the loaded *local* modules (the
repository's), so even a derandomized run's examples change with whatever the session has
imported and with any edit of any literal anywhere in the repository: a new constant in
agents/ once changed which 100 systems ``tests/fuzzylang/test_differential.py`` drew, and its
parse of those modules is cut off after 100 ms, which makes the draw depend on the machine's
load too.  Without them the examples depend on the test and the locked Hypothesis version
alone.  This reaches into Hypothesis' private API (pinned by the lock); if that API is not
there, nothing is changed and the examples are only less reproducible.
"""

from __future__ import annotations

from contextlib import contextmanager


def _providers():
    """Hypothesis' providers module and an empty constants pool, or None."""
    try:
        from hypothesis.internal.conjecture import providers
        from hypothesis.internal.constants_ast import Constants
    except ImportError:  # pragma: no cover - another Hypothesis
        return None
    if not hasattr(providers, "_get_local_constants") or not hasattr(
            getattr(providers, "CONSTANTS_CACHE", None), "cache"):  # pragma: no cover
        return None
    return providers, Constants()


_FOUND = _providers()
#: Hypothesis' own getter of the project's constants, kept before any patching.
_ORIGINAL = None if _FOUND is None else _FOUND[0]._get_local_constants


def disable_project_constants() -> bool:
    """For the rest of the process: draw from Hypothesis' own constants only.  True if done."""
    found = _providers()
    if found is None:  # pragma: no cover
        return False
    providers, empty = found
    providers.CONSTANTS_CACHE.cache.clear()
    providers._get_local_constants = lambda: empty
    return True


@contextmanager
def without_project_constants():
    """:func:`disable_project_constants` for the ``with`` block only."""
    found = _providers()
    if found is None:  # pragma: no cover
        yield
        return
    providers, empty = found
    current = providers._get_local_constants
    providers.CONSTANTS_CACHE.cache.clear()
    providers._get_local_constants = lambda: empty
    try:
        yield
    finally:
        providers._get_local_constants = current
        providers.CONSTANTS_CACHE.cache.clear()


def project_floats() -> frozenset[float]:
    """The float literals Hypothesis itself would now collect from the loaded local modules."""
    return frozenset() if _ORIGINAL is None else frozenset(_ORIGINAL().floats)
