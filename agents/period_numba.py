"""The whole control period compiled with numba: the step loop of
:func:`agents.vehicle_step.control_period` for the ``numba`` kernel as one call over rows and
steps.

Between two guidance instants a vehicle's commands are fixed but for the group leader's
heading (its plan's polynomial, evaluated in numpy for all the period's steps before the
call), so the loop needs no Python: at each step the commands in force, the trace's output
row and the sampled yaw, the controller (:func:`agents.controller_numba._control_rows`), the
dynamics (:func:`world.dynamics_numba._rows`) and the boundary arrivals.  It calls those two
compiled functions, it does not repeat their arithmetic, so a period gives the bits of the
step-by-step loop over the same kernel (tests/agents/test_period_numba.py); without the GIL,
so threads stepping disjoint blocks of rows overlap.

numba's disk cache of a function is keyed on its own file (:mod:`uucv_common.numba_support`),
and the cached period holds the machine code of the two functions it calls, from two other
files.  So the period is compiled as a closure over :data:`KERNEL_DIGEST`, the sha256 of those
files' text: numba's cache index keys an entry on the closure's contents too, and an edit of
either kernel file compiles the period again instead of loading a stale one.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from agents import controller_numba as _controller
from uucv_common import numba_support
from uucv_common.numba_support import check_layout, jit
from world import dynamics_numba as _dynamics
from world import state as _world
from world.dynamics import check_step_inputs

# The world.state columns the loop reads (see the module docstring of numba_support).
YAW, EDGE = 5, 10
check_layout(__file__, {
    _world: dict(YAW=YAW, EDGE=EDGE),
    numba_support: dict(JIT_OPTIONS=dict(nogil=True, cache=True, fastmath=False,
                                         error_model="numpy")),
})


def _digest(*modules) -> str:
    """sha256 of the source files of ``modules``, in order."""
    h = hashlib.sha256()
    for module in modules:
        h.update(Path(module.__file__).read_bytes())
    return h.hexdigest()


#: What the compiled period's cache entry depends on besides this file (module docstring).
KERNEL_DIGEST = _digest(_controller, _dynamics)


#: The compiled functions the period calls (module globals, not closure cells: a closure
#: cell's contents are pickled into the cache key, a dispatcher's differently in each process).
control_rows, dynamics_rows = _controller._control_rows, _dynamics._rows


def _make_period(kernel_digest: str):
    """The compiled period, a closure over ``kernel_digest`` (part of numba's cache key)."""

    @jit
    def period(dyn, cst, heading, speed, root_rows, root_heading, yaw_rows, output_at, states,
               output_heading, root_yaw, arrivals, params, adaptive, compensation, delta_mode,
               table, delta, dt, t_coef, t_off, t_grid, t_cells, f_coef, f_off, f_grid,
               f_cells, f_low, f_high, c):
        """Step the rows ``root_heading.shape[0]`` steps; fill the trace arrays.  Returns
        ``(dyn, cst, forces, failed)``: ``failed`` is the period's step whose track forces
        were not finite (the rows as they were before it), else -1."""
        if len(kernel_digest) == 0:  # never: the digest is read so that it is a closure cell
            return dyn, cst, np.empty((0, 2)), -2
        n = dyn.shape[0]
        h = heading.copy()
        forces = np.empty((n, 2))
        row = 0
        for step in range(root_heading.shape[0]):
            for j in range(root_rows.shape[0]):
                h[root_rows[j]] = root_heading[step, j]
            for j in range(yaw_rows.shape[0]):
                root_yaw[step, j] = dyn[yaw_rows[j], YAW]
            if row < output_at.shape[0] and output_at[row] == step:
                states[row] = dyn
                output_heading[row] = h
                row += 1
            new_cst, forces = control_rows(cst, dyn, h, speed, params, adaptive, compensation,
                                           delta_mode, table, delta, dt)
            for i in range(n):
                if not (np.isfinite(forces[i, 0]) and np.isfinite(forces[i, 1])):
                    return dyn, cst, forces, step
            new = np.empty_like(dyn)
            dynamics_rows(dyn, forces, new, t_coef, t_off, t_grid, t_cells, f_coef, f_off,
                          f_grid, f_cells, f_low, f_high, c, 0, n)
            for i in range(n):
                arrivals[step, i] = new[i, EDGE] != 0.0 and not dyn[i, EDGE] != 0.0
            dyn, cst = new, new_cst
        return dyn, cst, forces, -1

    return period


_period = _make_period(KERNEL_DIGEST)


def compiles(config) -> bool:
    """True when the compiled period can step rows of the controller ``config``: its ANNFL
    deltas come from the tabulated function or there are none (an ANNFL given as another
    callable runs in numpy at each step: the step-by-step loop)."""
    return _controller.packed(config).delta_mode != _controller.DELTA_GIVEN


def run_period(dynamics: np.ndarray, controller: np.ndarray, heading: np.ndarray,
               speed: np.ndarray, *, root_rows: np.ndarray, root_heading: np.ndarray,
               yaw_rows: np.ndarray, output_at: np.ndarray, config, fields, vehicle,
               dt: float) -> tuple[np.ndarray, ...]:
    """``root_heading.shape[0]`` control steps of ``N`` rows with the numba kernel.

    Args:
        dynamics, controller: float[N, world.state.WIDTH] and float[N, controller WIDTH].
        heading, speed: float[N], the commands in force, rad and ft/s.
        root_rows: int[J], the rows following a plan; ``root_heading`` float[P, J], their
            heading command at each of the P steps, rad.
        yaw_rows: int[K], the rows whose yaw is sampled before each step.
        output_at: int[R], the steps of the period (0 to P-1, increasing) whose rows and
            headings are recorded.
        config, fields, vehicle: the ``ControllerConfig``, ``world.fields.Fields`` and
            ``world.vehicle.VehicleParams``; ``dt`` s.

    Returns:
        ``(dynamics, controller, states float[R, N, W], headings float[R, N], yaw float[P, K],
        arrivals bool[P, N])``: the rows after the period, the recorded rows and headings,
        the sampled yaws and the rows that reached the field boundary at each step.
        Non-finite track forces raise :class:`world.errors.WorldError` as the stepped loop.
    """
    pk = _controller.packed(config)
    dyn = np.ascontiguousarray(dynamics, dtype=np.float64)
    cst = np.ascontiguousarray(controller, dtype=np.float64)
    n, p, r = dyn.shape[0], root_heading.shape[0], output_at.shape[0]
    if cst.ndim != 2 or cst.shape != (n, _controller.WIDTH) or dyn.shape[1:] != (_world.WIDTH,):
        raise ValueError(f"control period: controller state {cst.shape} and world state "
                         f"{dyn.shape}: expected float[N, {_controller.WIDTH}] and "
                         f"float[N, {_world.WIDTH}]")
    check_step_inputs(dyn, np.zeros((n, 2)), dt)
    states, headings = np.empty((r, n, _world.WIDTH)), np.empty((r, n))
    yaw, arrivals = np.empty((p, yaw_rows.size)), np.zeros((p, n), dtype=np.bool_)
    dyn, cst, forces, failed = _period(
        dyn, cst, np.ascontiguousarray(heading, dtype=np.float64),
        np.ascontiguousarray(speed, dtype=np.float64),
        np.ascontiguousarray(root_rows, dtype=np.int64),
        np.ascontiguousarray(root_heading, dtype=np.float64),
        np.ascontiguousarray(yaw_rows, dtype=np.int64),
        np.ascontiguousarray(output_at, dtype=np.int64), states, headings, yaw, arrivals,
        pk.params, pk.adaptive, pk.compensation, pk.delta_mode, pk.table, pk.no_delta,
        float(dt), *_dynamics._step_arguments(fields, vehicle, float(dt), n))
    if failed >= 0:
        check_step_inputs(dyn, forces, dt)  # raises the stepped loop's error
    return dyn, cst, states, headings, yaw, arrivals
