"""Which implementation of the per-step functions a run uses: the one place that decides.

A *kernel* is a pair ``(control_step, dynamics_step)`` with the signatures of
``agents.controller.control_step`` and ``world.dynamics.step``:

* ``numpy`` (the default and the reference): the vectorized numpy functions;
* ``numba``: compiled loops over the rows (``world.dynamics_numba``; the optional ``fast``
  extra).  Their results match the reference to rounding of the trigonometric functions,
  not to the bit, so a run records its kernel (``summary.json``, the run's description on
  the wire) and runs of different kernels are never mixed.

With ``numba`` the whole control period between two guidance instants is one compiled call
(:func:`compiled_period`, ``agents.period_numba``), the same bits as its steps one by one.

The mission chooses with a top-level ``kernel: numpy | numba``; ``--kernel`` on ``uucv
sim``, ``run``, ``world``, ``board``, ``agent`` and ``sweep`` replaces it.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

from uucv_common.errors import UucvError

#: The kernels a mission may name; the first is the default.
KERNELS: tuple[str, ...] = ("numpy", "numba")
DEFAULT = KERNELS[0]

ControlStep = Callable  # (cst, state, heading_cmd, speed_cmd, cfg, dt) -> (cst, forces)
DynamicsStep = Callable  # (state, track_forces, fields, params, dt) -> state


class KernelError(UucvError):
    """A kernel that cannot be used here (unknown name, numba not importable)."""


def check_kernel(name: str, where: str = "--kernel") -> str:
    """``name`` if it is a kernel this machine can run; else a one-line :class:`KernelError`
    naming ``where`` (the flag, or ``file: kernel``)."""
    if name not in KERNELS:
        raise KernelError(f"{where}: expected one of {', '.join(KERNELS)}, got {name!r}")
    if name == "numba":
        from uucv_common import numba_support

        if not numba_support.available():
            raise KernelError(f"{where}: numba: numba is not importable "
                              f"({numba_support.IMPORT_ERROR}); install the fast extra "
                              "(pip install -e '.[fast]') or use kernel numpy")
    return name


@cache
def step_functions(name: str = DEFAULT) -> tuple[ControlStep, DynamicsStep]:
    """``(control_step, dynamics_step)`` of kernel ``name`` (checked: :func:`check_kernel`)."""
    check_kernel(name)
    if name == "numba":
        from agents.controller_numba import control_step
        from world.dynamics_numba import step as dynamics_step

        return control_step, dynamics_step
    from agents.controller import control_step
    from world.dynamics import step as dynamics_step

    return control_step, dynamics_step


def compiled_period(name: str, controller) -> Callable | None:
    """``agents.period_numba.run_period`` when kernel ``name`` steps a whole control period
    of rows with the controller config ``controller`` in one compiled call (numba, unless its
    ANNFL is a callable other than the tabulated one); else None (the step loop of
    ``agents.vehicle_step.control_period``)."""
    if name != "numba":
        return None
    check_kernel(name)
    from agents import period_numba

    return period_numba.run_period if period_numba.compiles(controller) else None
