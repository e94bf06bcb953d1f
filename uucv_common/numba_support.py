"""What the compiled (numba) kernels share: the optional import, the compile options and the
layout guard.  The kernels are :mod:`agents.controller_numba` and :mod:`world.dynamics_numba`;
numba is the optional ``fast`` extra, and without it this module still imports
(:func:`available` is False, :data:`IMPORT_ERROR` says why, the decorators return the plain
Python function).

numba's disk cache (``cache=True``) is keyed on the file that defines a compiled function: a
cached kernel is compiled again when its own file changes (the index is stamped with that
file's modification time and size), never when something it reads from another file does.
Hence:

* every constant the compiled code reads (a state column, an index into a parameter vector)
  is written in the kernel's file and checked at import against the module that defines it
  (:func:`check_layout`), so a stale cached kernel fails at import instead of reading the
  wrong column;
* the compile options are here (:data:`JIT_OPTIONS`, not part of numba's cache key), and each
  kernel lists the options it was written for among its layout constants: changing them here
  fails at import until the kernel files are edited, which recompiles them;
* the small jitted helpers (numpy's ``clip`` of one value and the like) stay in each kernel's
  file: a helper defined here and inlined into a kernel would leave the kernel's cached code
  unchanged when the helper changed.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType, ModuleType

try:
    import numba
except ImportError as exc:  # the optional ``fast`` extra is not installed
    numba = None
    IMPORT_ERROR: str | None = str(exc)
else:
    IMPORT_ERROR = None

#: Compiled without the GIL, cached on disk, IEEE semantics: no fastmath (no reassociation,
#: no fused multiply-add), numpy's error model (a zero divisor gives inf or NaN, never
#: ZeroDivisionError).
JIT_OPTIONS: Mapping[str, object] = MappingProxyType(
    {"nogil": True, "cache": True, "fastmath": False, "error_model": "numpy"})


def available() -> bool:
    """True when numba imports (the compiled kernels can be used)."""
    return numba is not None


def _compiled(fn, inline: str):
    if numba is None:
        return fn
    return numba.njit(**JIT_OPTIONS, inline=inline)(fn)


def jit(fn):
    """``fn`` compiled with :data:`JIT_OPTIONS`, called as a function (from Python or from
    compiled code); ``fn`` itself without numba."""
    return _compiled(fn, "never")


def jit_inline(fn):
    """``fn`` compiled with :data:`JIT_OPTIONS` and inlined into the compiled code that calls
    it, at numba's level (no call, no reference counting of its arrays)."""
    return _compiled(fn, "always")


def check_layout(kernel_file: str, expected: Mapping[ModuleType, Mapping[str, object]]) -> None:
    """Raise ImportError unless every ``module.name`` in ``expected`` equals the value the
    kernel in ``kernel_file`` was written for (``expected[module][name]``)."""
    for module, names in expected.items():
        for name, value in names.items():
            if not hasattr(module, name):
                found = "is not defined"
            elif getattr(module, name) != value:
                found = f"is {getattr(module, name)!r}"
            else:
                continue
            raise ImportError(f"{kernel_file}: {module.__name__}.{name} {found}, the kernel "
                              f"was written for {value!r}: update the layout there")
