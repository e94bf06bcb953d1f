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
tabulated one) is evaluated with numpy on the step's estimate and its deltas passed in.

Everything the compiled code reads as a constant is written in this file (the state layouts,
the indices of the parameter vector): numba's disk cache is keyed on the file that defines a
function, so constants imported from elsewhere could go stale in a cached kernel.  The
layouts are checked against :mod:`agents.controller` and :mod:`world.state` at import
(:func:`uucv_common.numba_support.check_layout`).
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from agents import controller as _ref
from agents.controller import ControllerConfig
from uucv_common import numba_support
from uucv_common.numba_support import check_layout, jit, jit_inline
from world import state as _world

# The column layouts the kernel is compiled for (see the module docstring).
I_HEADING, I_SPEED, MU_HAT, _TH, _INFO = 0, 1, 2, 2, 5
U_PREV, R_PREV, ACCEL, DRIVE_U, DRIVE_R, _SF, _YF, PRIMED, INFORMED, WIDTH = (
    11, 12, 13, 14, 15, 16, 20, 24, 25, 26)
N_GAINS = 8
ROLL, PITCH, YAW, U, V, R, NORMAL_FORCE, STATE_WIDTH = 3, 4, 5, 6, 7, 8, 9, 11
_LAYOUT = {
    _ref: dict(I_HEADING=I_HEADING, I_SPEED=I_SPEED, MU_HAT=MU_HAT, U_PREV=U_PREV,
               R_PREV=R_PREV, ACCEL=ACCEL, DRIVE_U=DRIVE_U, DRIVE_R=DRIVE_R, PRIMED=PRIMED,
               INFORMED=INFORMED, WIDTH=WIDTH, N_GAINS=N_GAINS, THETA=slice(_TH, _TH + 3),
               INFO=slice(_INFO, _INFO + 6), SURGE_F=slice(_SF, _SF + 4),
               YAW_F=slice(_YF, _YF + 4)),
    _world: dict(ROLL=ROLL, PITCH=PITCH, YAW=YAW, U=U, V=V, R=R, NORMAL_FORCE=NORMAL_FORCE,
                 WIDTH=STATE_WIDTH),
    numba_support: dict(JIT_OPTIONS=dict(nogil=True, cache=True, fastmath=False,
                                         error_model="numpy")),
}
check_layout(__file__, _LAYOUT)

# --- the configuration as one float vector ---------------------------------------------------

(P_WEIGHT, P_MASS, P_INERTIA, P_GAUGE, P_FMAX, P_MU_X0, P_MU_PHI0, P_TURN_ARM, P_SURGE_DRAG,
 P_YAW_DRAG, P_INITIAL, P_FORGET, P_MIN_SPEED, P_MIN_YAW_RATE, P_SURGE_NOISE, P_YAW_NOISE,
 P_GAUGE_UNC, P_FILTER_TAU, P_S_LO, P_S_HI, P_K_LO, P_K_HI, P_Q_LO, P_Q_HI, P_LIMIT_H, P_LIMIT_U,
 P_ACCEL_TAU, P_SOFT_M, P_SOFT_U, P_YAW_COEF, P_TABLE_LO, P_TABLE_HI, P_TABLE_SCALE,
 P_CONFIDENCE, P_SOFT_R, P_FIXED_FF, P_SPLIT, P_ABSOLUTE, P_BAND_H, P_BAND_U, P_APPROACH,
 P_GAINS) = range(42)
N_PARAMS = P_GAINS + N_GAINS
#: How the ANNFL deltas are found: none (fixed mode or no ANNFL), from the table, passed in.
DELTA_NONE, DELTA_TABLE, DELTA_GIVEN = 0, 1, 2


def _split_compensation(cfg: ControllerConfig) -> tuple[float, float, float, float, float]:
    """``(confidence, yaw-rate softness, fixed heading compensation, split, absolute)`` of the
    confidence gate, the split turning-friction compensation of the adaptive controller and
    the meaning of its compensation gains."""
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
            *_split_compensation(cfg), cfg.integral_band_heading, cfg.integral_band_speed,
            cfg.integral_approach_rate)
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


# ---- the compiled row functions ----------------------------------------------------------
# The helpers are inlined into the loops (``jit_inline``); they are defined in this file, not
# shared, so that numba's cache of the loops sees every edit of them.

# --- numpy's elementwise semantics, one value at a time ---------------------------------------

@jit_inline
def _maximum(a, b):
    """``np.maximum`` (NaN propagates)."""
    if a != a:
        return a
    return a if a >= b else b


@jit_inline
def _clip(x, lo, hi):
    """``np.clip``: ``min(max(x, lo), hi)``, NaN propagates."""
    if x != x:
        return x
    m = x if x > lo else lo
    return m if m < hi else hi


@jit_inline
def _sign(x):
    """``np.sign``: -1, 0, 1, NaN for NaN."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return x if x != x else 0.0


@jit_inline
def _wrap(angle):
    """``world.geometry.wrap_angle``: ``pi - mod(pi - angle, 2 pi)`` (Python's mod, as numpy)."""
    return math.pi - (math.pi - angle) % (2.0 * math.pi)


# --- the estimator (agents.estimator), one row ------------------------------------------------

@jit_inline
def _solve3(a, b, c, d, e, f, y1, y2, y3):
    a11, a12, a13 = d * f - e * e, c * e - b * f, b * e - c * d
    a22, a23, a33 = a * f - c * c, b * c - a * e, a * d - b * b
    det = a * a11 + b * a12 + c * a13
    return ((a11 * y1 + a12 * y2 + a13 * y3) / det, (a12 * y1 + a22 * y2 + a23 * y3) / det,
            (a13 * y1 + a23 * y2 + a33 * y3) / det)


@jit_inline
def _rls3(m, i, y, f1, f2, f3, active, forget):
    """``estimator.rls3_update`` on row ``i`` of ``m`` (its theta and info columns, in place).

    ``forget`` is ``1 - lambda``."""
    norm = math.sqrt(f1 * f1 + f2 * f2 + f3 * f3)
    if not (active and norm > 0.0):
        return
    u1, u2, u3 = f1 / norm, f2 / norm, f3 / norm
    a, b, c = m[i, _INFO], m[i, _INFO + 1], m[i, _INFO + 2]
    d, e, f = m[i, _INFO + 3], m[i, _INFO + 4], m[i, _INFO + 5]
    ru1, ru2, ru3 = a * u1 + b * u2 + c * u3, b * u1 + d * u2 + e * u3, c * u1 + e * u2 + f * u3
    uru = u1 * ru1 + u2 * ru2 + u3 * ru3
    t1, t2, t3 = m[i, _TH], m[i, _TH + 1], m[i, _TH + 2]
    b1, b2, b3 = a * t1 + b * t2 + c * t3, b * t1 + d * t2 + e * t3, c * t1 + e * t2 + f * t3
    ub = u1 * b1 + u2 * b2 + u3 * b3
    k = forget / (uru if uru > 0.0 else 1.0)
    na = a - k * ru1 * ru1 + f1 * f1
    nb = b - k * ru1 * ru2 + f1 * f2
    nc = c - k * ru1 * ru3 + f1 * f3
    nd = d - k * ru2 * ru2 + f2 * f2
    ne = e - k * ru2 * ru3 + f2 * f3
    nf = f - k * ru3 * ru3 + f3 * f3
    y1 = b1 - k * ru1 * ub + f1 * y
    y2 = b2 - k * ru2 * ub + f2 * y
    y3 = b3 - k * ru3 * ub + f3 * y
    m[i, _TH], m[i, _TH + 1], m[i, _TH + 2] = _solve3(na, nb, nc, nd, ne, nf, y1, y2, y3)
    m[i, _INFO], m[i, _INFO + 1], m[i, _INFO + 2] = na, nb, nc
    m[i, _INFO + 3], m[i, _INFO + 4], m[i, _INFO + 5] = nd, ne, nf


@jit_inline
def _clip_theta(m, i, p):
    """``update_estimate``'s clipping of (s, k, q) on row ``i`` of ``m``."""
    m[i, _TH] = _clip(m[i, _TH], p[P_S_LO], p[P_S_HI])
    m[i, _TH + 1] = _clip(m[i, _TH + 1], p[P_K_LO], p[P_K_HI])
    m[i, _TH + 2] = _clip(m[i, _TH + 2], p[P_Q_LO], p[P_Q_HI])


@jit_inline
def _filters(cst, new, i, col, drive, speed, previous, n_f, coef, drag, dt, active, alpha):
    """``filter_axis(old, axis_values(...), active, alpha)``: the four filters from column
    ``col`` of row ``i``, ``cst`` to ``new``."""
    if not active:
        for k in range(4):
            new[i, col + k] = 0.0
        return
    values = (drive, (speed - previous) / dt, coef * n_f * _sign(speed),
              drag * speed * abs(previous))
    for k in range(4):
        old = cst[i, col + k]
        new[i, col + k] = old + alpha * (values[k] - old)


@jit_inline
def _estimate_row(cst, new, i, u, r, n_f, p, dt):
    """``controller._estimate`` on row ``i``: writes its theta, info and both filter blocks
    of ``new`` from ``cst``; returns ``informed``."""
    primed = cst[i, PRIMED] > 0.5
    alpha = dt / (p[P_FILTER_TAU] + dt)
    u_prev, r_prev = cst[i, U_PREV], cst[i, R_PREV]
    slide_u = (abs(u) > p[P_MIN_SPEED]) and (u * u_prev > 0.0) and primed
    slide_r = (abs(r) > p[P_MIN_YAW_RATE]) and (r * r_prev > 0.0) and primed
    _filters(cst, new, i, _SF, cst[i, DRIVE_U], u, u_prev, n_f, p[P_MU_X0], p[P_SURGE_DRAG],
             dt, slide_u, alpha)
    _filters(cst, new, i, _YF, cst[i, DRIVE_R], r, r_prev, n_f, p[P_YAW_COEF],
             p[P_YAW_DRAG], dt, slide_r, alpha)
    for k in range(_TH, _INFO + 6):
        new[i, k] = cst[i, k]
    noise = p[P_SURGE_NOISE]
    s0, s1, s2, s3 = new[i, _SF], new[i, _SF + 1], new[i, _SF + 2], new[i, _SF + 3]
    _rls3(new, i, s0 / noise, s2 / noise, s3 / noise, p[P_MASS] * s1 / noise, slide_u,
          p[P_FORGET])
    _clip_theta(new, i, p)
    y0, y1, y2, y3 = new[i, _YF], new[i, _YF + 1], new[i, _YF + 2], new[i, _YF + 3]
    sigma = p[P_YAW_NOISE] + p[P_GAUGE_UNC] * abs(y0)
    _rls3(new, i, (y0 - y3) / sigma, y2 / sigma, 0.0 / sigma, p[P_INERTIA] * y1 / sigma,
          slide_r, p[P_FORGET])
    _clip_theta(new, i, p)
    return (cst[i, INFORMED] > 0.5) or slide_u or slide_r


@jit_inline
def _gated(mu, m, i, confidence):
    """``estimator.gated_estimate`` on row ``i`` of ``m`` (its new information matrix)."""
    a, b, c = m[i, _INFO], m[i, _INFO + 1], m[i, _INFO + 2]
    d, e, f = m[i, _INFO + 3], m[i, _INFO + 4], m[i, _INFO + 5]
    a11, a12, a13 = d * f - e * e, c * e - b * f, b * e - c * d
    w = confidence * math.sqrt(_maximum(a11 / (a * a11 + b * a12 + c * a13), 0.0))
    if not w > 0.0:
        return mu
    err = mu - 1.0
    return 1.0 + err - w * math.tanh(err / w)


# --- gains, feedforward, control law (agents.controller), one row -----------------------------

@jit_inline
def _gains(p, mode, table, delta, i, mu_hat, informed, g):
    """``scheduled_gains`` into ``g`` float[8]."""
    inf = 1.0 if informed else 0.0
    if mode == DELTA_TABLE:
        pos = (_clip(mu_hat, p[P_TABLE_LO], p[P_TABLE_HI]) - p[P_TABLE_LO]) * p[P_TABLE_SCALE]
        if pos != pos:  # a NaN estimate: numpy's table read raises IndexError, here NaN gains
            for k in range(8):
                g[k] = math.nan
            return
        cell = min(int(pos), table.shape[0] - 2)
        w = pos - cell
        for k in range(8):
            d = table[cell, k] * (1.0 - w) + table[cell + 1, k] * w
            g[k] = _maximum(p[P_GAINS + k] + d * inf, 0.0)
    elif mode == DELTA_GIVEN:
        for k in range(8):
            g[k] = _maximum(p[P_GAINS + k] + delta[i, k] * inf, 0.0)
    else:
        for k in range(8):
            g[k] = _maximum(p[P_GAINS + k], 0.0)


@jit_inline
def _integrate(integral, rate, unsat, sat, limit, dt, error, band, error_rate, approach):
    """``controller._integrate``: frozen while saturated in the direction of the error, while
    the error is outside the band, and while it shrinks faster than ``approach |error|``."""
    winding = (unsat != sat) and (_sign(rate) == _sign(unsat - sat))
    hold = winding or abs(error) > band
    if approach > 0.0 and error * error_rate < 0.0 and abs(error_rate) > approach * abs(error):
        hold = True
    return _clip(integral if hold else integral + rate * dt, -limit, limit)


@jit
def _control_rows(cst, state, heading_cmd, speed_cmd, p, adaptive, compensation, mode, table,
                  delta, dt):
    n = cst.shape[0]
    new = np.empty((n, cst.shape[1]))
    forces = np.empty((n, 2))
    g = np.empty(8)
    gauge, f_max = p[P_GAUGE], p[P_FMAX]
    for i in range(n):
        roll, pitch, yaw = state[i, ROLL], state[i, PITCH], state[i, YAW]
        u, v, r, n_f = state[i, U], state[i, V], state[i, R], state[i, NORMAL_FORCE]
        # measured_weight, gravity_in_body (G_x only)
        s1, c1, s2, c2 = math.sin(roll), math.cos(roll), math.sin(pitch), math.cos(pitch)
        s3, c3 = math.sin(yaw), math.cos(yaw)
        nominal = p[P_WEIGHT]
        tilt = c1 * c2
        weight = n_f / _maximum(tilt, 0.1) if n_f > 0.1 * nominal * tilt else nominal
        g_x = -weight * (-c1 * s2 * c3 + s3 * s1)

        informed = _estimate_row(cst, new, i, u, r, n_f, p, dt)
        mu_hat = new[i, MU_HAT]
        if adaptive:
            mu_hat = _gated(mu_hat, new, i, p[P_CONFIDENCE])
        primed = cst[i, PRIMED] > 0.5
        raw_accel = (u - cst[i, U_PREV]) / dt if primed else 0.0
        accel = cst[i, ACCEL] + dt / (p[P_ACCEL_TAU] + dt) * (raw_accel - cst[i, ACCEL])
        heading_error = _wrap(heading_cmd[i] - yaw)
        speed_error = speed_cmd[i] - u
        _gains(p, mode, table, delta, i, mu_hat, informed, g)

        moment = g[0] * heading_error + cst[i, I_HEADING] - g[2] * r
        surge = g[3] * speed_error + cst[i, I_SPEED] - g[5] * accel
        if compensation:
            estimated = adaptive and p[P_ABSOLUTE] < 0.5
            mu = (mu_hat if informed else p[P_INITIAL]) if estimated else p[P_INITIAL]
            split = adaptive and p[P_SPLIT] > 0.5
            heading_mu = p[P_FIXED_FF] if split else mu * g[6]
            friction_moment = heading_mu * p[P_MU_PHI0] * p[P_TURN_ARM] * n_f
            rolling = mu * g[7] * p[P_MU_X0] * n_f
            cmd = speed_cmd[i]
            k_hat = new[i, MU_HAT + 1] if adaptive and informed else 1.0
            drag = k_hat * p[P_SURGE_DRAG] * cmd * abs(cmd)
            bias = rolling * math.tanh(cmd / p[P_SOFT_U]) - g_x + drag
            pid_direction = math.tanh(moment / p[P_SOFT_M])
            moment = moment + friction_moment * pid_direction
            if split:  # the adaptive part along controller.friction_direction
                extra = (mu * g[6] - heading_mu) * p[P_MU_PHI0] * p[P_TURN_ARM] * n_f
                x = r / p[P_SOFT_R]
                w = math.tanh(x * x)
                moment = moment + extra * (w * math.tanh(x) + (1.0 - w) * pid_direction)
            surge = surge + bias
        moment_sat = _clip(moment, -gauge * f_max, gauge * f_max)
        room = 2.0 * (f_max - abs(moment_sat) / gauge)
        surge_sat = _clip(surge, -room, room)
        new[i, I_HEADING] = _integrate(cst[i, I_HEADING], g[1] * heading_error, moment, moment_sat,
                                    p[P_LIMIT_H], dt, heading_error, p[P_BAND_H], -r,
                                    p[P_APPROACH])
        new[i, I_SPEED] = _integrate(cst[i, I_SPEED], g[4] * speed_error, surge, surge_sat,
                                  p[P_LIMIT_U], dt, speed_error, p[P_BAND_U], -accel,
                                  p[P_APPROACH])
        new[i, U_PREV], new[i, R_PREV], new[i, ACCEL] = u, r, accel
        new[i, DRIVE_U] = surge_sat + g_x + p[P_MASS] * v * r
        new[i, DRIVE_R] = moment_sat
        new[i, PRIMED] = 1.0
        new[i, INFORMED] = 1.0 if informed else 0.0
        forces[i, 0] = 0.5 * surge_sat - moment_sat / gauge
        forces[i, 1] = 0.5 * surge_sat + moment_sat / gauge
    return new, forces


@jit
def _gated_rows(new, confidence):
    """The estimate the gains are scheduled on, float[N], from a step's new state rows."""
    out = np.empty(new.shape[0])
    for i in range(new.shape[0]):
        out[i] = _gated(new[i, MU_HAT], new, i, confidence)
    return out
