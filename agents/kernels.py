"""Which implementation of the per-step functions a run uses: the one place that decides.

A *kernel* is a pair ``(control_step, dynamics_step)`` with the signatures of
``agents.controller.control_step`` and ``world.dynamics.step``:

* ``numpy`` (the default and the reference): the vectorized numpy functions;
* ``numba``: compiled loops over the rows (``world.dynamics_numba``; the optional ``fast``
  extra).  Their results match the reference to rounding of the trigonometric functions,
  not to the bit, so a run records its kernel (``summary.json``, the run's description on
  the wire) and runs of different kernels are never mixed.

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


def warm_up(mission) -> None:
    """Compile the mission's kernel now (or load it from numba's cache): one vehicle, one step
    on a flat field, with the argument types of a run.  ``uucv run`` does this once before it
    forks its processes, so they inherit the compiled code instead of each compiling it."""
    if mission.kernel == DEFAULT:
        return
    import numpy as np

    from agents.controller import init_controller
    from agents.setup import controller_config
    from world import state as S
    from world.fields import Fields, build_field, flat_spec

    control_step, dynamics_step = step_functions(mission.kernel)
    fields = Fields(build_field(flat_spec()), build_field(flat_spec(value=1.0, clip=(0.5, 1.5))))
    cfg = controller_config(mission)
    state = S.make_state(x=[1.0], y=[1.0], yaw=[0.0], fields=fields)
    cst, forces = control_step(init_controller(1, cfg), state, np.zeros(1), np.ones(1), cfg,
                               mission.dt_s)
    dynamics_step(state, forces, fields, mission.vehicle, mission.dt_s)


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
