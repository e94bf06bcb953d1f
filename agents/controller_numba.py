"""The controller step compiled with numba: :func:`agents.controller.control_step`, row by row.

Same signature, same state columns, same arithmetic as the numpy reference in
:mod:`agents.controller` and :mod:`agents.estimator` (which stay the definition): the friction
estimator (state-variable filters, three-parameter least squares with directional forgetting,
prior, clipping, activity gating), the scheduled gains with the ANNFL deltas, feedforward and
friction compensation, the PID law with heading-priority saturation and conditional
integration, and the track allocation.

How it stays the same numbers:

* every expression is written in the reference's order of operations (``a * b * c`` is
  ``(a * b) * c``, sums left to right), no fastmath (no reassociation, no fused multiply-add);
* one loop over rows and nothing reduced across rows, so a row's result is the same bits alone,
  in any batch and in any order;
* the only differences come from the transcendental functions: numba calls the C library's
  ``sin``, ``cos``, ``tanh``, numpy may use its own vectorized versions (numpy 2.4 on x86-64:
  ``tanh`` differs from libm by up to 3 ulp, ``sin``/``cos`` agree).  Results therefore match
  the reference to a few ulps relative (tests/agents/test_controller_numba.py states the bound).

The configuration is turned once into a float vector (cached per config object); the ANNFL is
read from the 1001-knot table of :func:`agents.annfl.delta_gain_function` (its ``table``,
``lo``, ``hi``, ``scale`` attributes).  An ANNFL without a table (a callable that is not the
tabulated one) is evaluated with numpy on the step's estimate and its deltas passed in.  The
compiled row functions are in :mod:`agents.controller_rows`; this module is the wrapper.
"""

from __future__ import annotations

import weakref

import numpy as np

from agents.controller import ControllerConfig
from agents.controller_rows import (  # noqa: F401 (available, IMPORT_ERROR: re-exported)
    DELTA_GIVEN,
    DELTA_NONE,
    DELTA_TABLE,
    IMPORT_ERROR,
    MU_HAT,
    N_GAINS,
    N_PARAMS,
    P_CONFIDENCE,
    P_GAINS,
    P_LIMIT_U,
    P_TABLE_LO,
    P_TABLE_SCALE,
    STATE_WIDTH,
    WIDTH,
    _control_rows,
    _gated_rows,
    available,
)


def _split_compensation(cfg: ControllerConfig) -> tuple[float, float, float, float, float]:
    """``(confidence, yaw-rate softness, fixed heading compensation, split, absolute)`` of the
    confidence gate, the split turning-friction compensation of the adaptive controller and
    the meaning of its compensation gains (issue 12)."""
    fixed_ff = np.asarray(cfg.fixed_gains, float)[..., 6] * cfg.estimator.initial
    absolute = 1.0 if cfg.compensation_gains == "absolute" else 0.0
    return (cfg.estimator.confidence, cfg.compensation_softness_yaw_rate, float(fixed_ff), 1.0,
            absolute)


class Packed:
    """A config as the kernel's arguments: ``params`` float[N_PARAMS], the flags, the table."""

    def __init__(self, cfg: ControllerConfig):
        p, ec = cfg.plant, cfg.estimator
        v = np.zeros(N_PARAMS)
        v[:P_GAINS] = (
            p.weight, p.mass, p.inertia, p.track_gauge, p.track_force_limit, p.mu_x0, p.mu_phi0,
            p.turn_arm, p.surge_drag, p.yaw_drag, ec.initial, 1.0 - ec.forgetting, ec.min_speed,
            ec.min_yaw_rate, ec.surge_noise, ec.yaw_noise, ec.gauge_uncertainty, ec.filter_tau,
            *ec.bounds, *ec.drag_bounds, *ec.mass_bounds, cfg.integral_limit_heading,
            cfg.integral_limit_speed, cfg.accel_filter_tau, cfg.compensation_softness_moment,
            cfg.compensation_softness_speed, p.mu_phi0 * p.turn_arm, 0.0, 1.0, 1.0,
            *_split_compensation(cfg))
        v[P_GAINS:] = np.asarray(cfg.fixed_gains, dtype=np.float64).reshape(N_GAINS)
        self.table = np.zeros((2, N_GAINS))
        self.no_delta = np.zeros((1, N_GAINS))
        self.delta_mode = DELTA_NONE
        self.annfl = None
        if cfg.adaptive and cfg.annfl is not None:
            table = getattr(cfg.annfl, "table", None)
            if table is not None:
                self.table = np.ascontiguousarray(table, dtype=np.float64)
                v[P_TABLE_LO:P_TABLE_SCALE + 1] = cfg.annfl.lo, cfg.annfl.hi, cfg.annfl.scale
                self.delta_mode = DELTA_TABLE
            else:
                self.annfl, self.delta_mode = cfg.annfl, DELTA_GIVEN
        self.params = v
        self.adaptive = bool(cfg.adaptive)
        self.compensation = bool(cfg.friction_compensation)


_PACKED: dict[int, tuple[weakref.ref, Packed]] = {}


def packed(cfg: ControllerConfig) -> Packed:
    """The cached :class:`Packed` of ``cfg`` (one per config object, dropped with it)."""
    entry = _PACKED.get(id(cfg))
    if entry is not None and entry[0]() is cfg:
        return entry[1]
    key = id(cfg)
    pk = Packed(cfg)
    _PACKED[key] = (weakref.ref(cfg, lambda _dead, k=key: _PACKED.pop(k, None)), pk)
    return pk


def _commands(cmd, n: int) -> np.ndarray:
    """A scalar or per-row command as a contiguous float64[n]."""
    if isinstance(cmd, np.ndarray) and cmd.dtype == np.float64 and cmd.shape == (n,) \
            and cmd.flags.c_contiguous:
        return cmd
    if isinstance(cmd, float | int):
        return np.full(n, float(cmd))
    return np.ascontiguousarray(np.broadcast_to(np.asarray(cmd, dtype=np.float64), (n,)))


def control_step(
    cst: np.ndarray, state: np.ndarray, heading_cmd, speed_cmd, cfg: ControllerConfig,
    dt: float,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`agents.controller.control_step`, compiled (same arguments, same results to a few
    ulps; see the module docstring).

    Returns:
        ``(cst, track_forces)``: the new controller state float[N, WIDTH] and float[N, 2]
        (F_L, F_R), lb.
    """
    pk = packed(cfg)
    cst = np.ascontiguousarray(cst, dtype=np.float64)
    state = np.ascontiguousarray(state, dtype=np.float64)
    if cst.ndim != 2 or cst.shape[1] != WIDTH or state.ndim != 2 or state.shape[1] < STATE_WIDTH \
            or state.shape[0] != cst.shape[0]:
        raise ValueError(f"control_step: controller state {cst.shape} and world state "
                         f"{state.shape}: expected float[N, {WIDTH}] and float[N, {STATE_WIDTH}]")
    n = cst.shape[0]
    heading, speed = _commands(heading_cmd, n), _commands(speed_cmd, n)
    dt = float(dt)
    args = (cst, state, heading, speed, pk.params, pk.adaptive, pk.compensation)
    delta = pk.no_delta
    if pk.delta_mode == DELTA_GIVEN:
        # The estimate does not depend on the gains: one pass without deltas gives mu_hat.
        first, _ = _control_rows(*args, DELTA_NONE, pk.table, delta, dt)
        mu_hat = _gated_rows(first, pk.params[P_CONFIDENCE])
        delta = np.ascontiguousarray(pk.annfl(mu_hat), dtype=np.float64)
    return _control_rows(*args, pk.delta_mode, pk.table, delta, dt)
