"""Online estimate of the friction multiplier from the vehicle's own force balance.

The vehicle knows what it applied (its track forces), what it measures of itself (surge speed
``u``, yaw rate ``r``, attitude, and the normal load ``N_f``) and its own nominal model (mass,
inertia, hull drag, nominal friction coefficients).  It never sees the world's friction field,
and it does not assume anything about how the world integrates: it fits the *continuous-time*
balances of the contact model (docs/paper.md#model-choices)::

    m  du/dt = F + G_x + m v r - s mu_x0 N_f sign(u) - k c_u u |u|        (surge, lb)
    Iz dr/dt = M             - s mu_phi0 l_phi N_f sign(r) - c_r r |r|    (yaw, lb ft)

with ``s`` the friction multiplier and ``k`` a scale on the hull's surge drag (the model's drag
coefficient is uncertain: ``k`` is estimated with ``s``; the yaw drag is two orders of magnitude
below the turning friction and is taken as known).  ``F = F_L + F_R`` and ``M = b (F_R - F_L)/2``
are what the controller commanded (it saturates its own output, so that is what was applied),
``G_x`` the weight along body x from the attitude and the *measured* load, ``W = N_f / (cos
roll cos pitch)``.

No derivative of a measured speed is taken.  Both sides of each balance go through the same
first-order low-pass filter ``1 / (tau p + 1)`` (state-variable filter); the filtered
acceleration is ``(u - u_f) / tau`` in continuous time, and in discrete time the backward-Euler
filter of the finite difference, which is the same thing written recursively.  While an axis
slides (its speed clearly away from zero and of one sign over the step) its filters run from
zero, started together, so the filtered balance holds exactly however the speed varies; while
it sticks, Coulomb friction is static and says nothing about ``s``: the filters are reset and the
estimate is *held*.  The filtered balances are linear regressions ``y = phi . theta`` in
``theta = (s, k)``, fed one after the other to a two-parameter recursive least-squares estimator
with directional forgetting (:func:`rls2_update`); ``s`` is clipped to its known bounds, ``k``
to a plausible range.

All functions are pure, elementwise and vectorized over a leading vehicle axis (no reductions,
so a row's result does not depend on the batch).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class EstimatorConfig:
    """Settings of the friction-multiplier estimator.

    Attributes:
        bounds: known bounds of the multiplier (dimensionless), the estimate is clipped to them.
        initial: estimate before any informative motion (dimensionless), the mid-bound.
        forgetting: RLS forgetting factor per informative measurement (0 < lambda <= 1).
        p0: prior variance of the multiplier (dimensionless^2): prior information 1 / p0.
        min_speed: |u| below which the surge balance is not used, ft/s.
        min_yaw_rate: |r| below which the yaw balance is not used, rad/s.
        surge_noise: assumed residual of the filtered surge balance, lb (weights the balances).
        yaw_noise: assumed residual of the filtered yaw balance, lb ft.
        gauge_uncertainty: relative uncertainty of the model's track gauge (adds to the yaw
            balance's assumed residual in proportion to the moment).
        filter_tau: time constant of the state-variable filter, s.
        drag_p0: prior variance of the surge-drag scale k (dimensionless^2).
        drag_bounds: plausible range of the drag scale k.
        mass_p0: prior variance of the mass scale q (mass and yaw inertia, dimensionless^2).
        mass_bounds: plausible range of the mass scale q.
        confidence: width of the confidence dead zone of :func:`gated_estimate`, in posterior
            standard deviations of ``s`` (0, the default: the estimate is used as it is; the
            posterior mean already weighs the data against the prior, and a dead zone hid
            friction errors of 45 % whenever the cruise had not separated friction from drag).
    """

    bounds: tuple[float, float] = (0.5, 1.5)
    initial: float = 1.0
    forgetting: float = 0.995
    p0: float = 1.0 / 12.0
    min_speed: float = 0.1
    min_yaw_rate: float = 0.05
    surge_noise: float = 1.0
    yaw_noise: float = 1.0
    gauge_uncertainty: float = 0.05
    mass_p0: float = 0.01
    mass_bounds: tuple[float, float] = (0.5, 2.0)
    filter_tau: float = 0.2
    drag_p0: float = 0.1
    drag_bounds: tuple[float, float] = (0.3, 3.0)
    confidence: float = 0.0


def lowpass(filtered: np.ndarray, value: np.ndarray, alpha: float) -> np.ndarray:
    """One backward-Euler step of ``tau dx_f/dt = x - x_f`` with ``alpha = dt / (tau + dt)``."""
    return filtered + alpha * (value - filtered)


def sliding(speed: np.ndarray, previous: np.ndarray, min_speed: float) -> np.ndarray:
    """bool[N]: the axis slid through the last step (clearly moving, no sign change)."""
    return (np.abs(speed) > min_speed) & (speed * previous > 0.0)


def filter_axis(filters: np.ndarray, values: np.ndarray, active: np.ndarray,
                alpha: float) -> np.ndarray:
    """Advance one axis's filters float[N, F] by the step's values float[N, F] where
    ``active``; reset them to zero elsewhere (the next sliding stretch starts afresh)."""
    return np.where(active[:, None], lowpass(filters, values, alpha), 0.0)


def _sym3(r):
    """The six entries (a, b, c, d, e, f) of a symmetric 3 x 3 ``[[a b c] [b d e] [c e f]]``."""
    return tuple(r[:, k] for k in range(6))


def _matvec3(r, x1, x2, x3):
    a, b, c, d, e, f = r
    return a * x1 + b * x2 + c * x3, b * x1 + d * x2 + e * x3, c * x1 + e * x2 + f * x3


def _solve3(r, y1, y2, y3):
    """``R^-1 y`` by the adjugate (elementwise over rows)."""
    a, b, c, d, e, f = r
    a11, a12, a13 = d * f - e * e, c * e - b * f, b * e - c * d
    a22, a23, a33 = a * f - c * c, b * c - a * e, a * d - b * b
    det = a * a11 + b * a12 + c * a13
    return ((a11 * y1 + a12 * y2 + a13 * y3) / det, (a12 * y1 + a22 * y2 + a23 * y3) / det,
            (a13 * y1 + a23 * y2 + a33 * y3) / det)


def rls3_update(theta, info, y, phi, active, *, forgetting: float):
    """One three-parameter least-squares step ``y ~ phi . theta`` with *directional*
    forgetting, where ``active``; elsewhere hold.

    Information form: ``R`` (float[N, 6], the entries of a symmetric 3 x 3) and ``b = R
    theta``.  Old information is forgotten only along the direction ``u = phi / |phi|`` that the
    new measurement excites (``R <- R - (1 - lambda) R u u^T R / (u^T R u)``, ``b`` alike, which
    keeps ``b = R theta`` for consistent data); then the measurement is added (``R += phi
    phi^T``, ``b += phi y``).  Information in directions the data does not excite (cruising at
    one speed cannot tell friction from drag) is kept, not forgotten, so the estimate does not
    drift along them.  Written out elementwise (no reductions: batch-independent bits).

    Args:
        theta: float[N, 3] estimate; info: float[N, 6] information matrix.
        y: float[N] measurement; phi: float[N, 3] regressor (already noise-normalized).
        active: bool[N], rows whose measurement is informative.
    Returns:
        ``(theta, info)`` after the update.
    """
    r = _sym3(info)
    f1, f2, f3 = phi[:, 0], phi[:, 1], phi[:, 2]
    norm = np.sqrt(f1 * f1 + f2 * f2 + f3 * f3)
    safe = np.where(norm > 0.0, norm, 1.0)
    u1, u2, u3 = f1 / safe, f2 / safe, f3 / safe
    ru1, ru2, ru3 = _matvec3(r, u1, u2, u3)
    uru = u1 * ru1 + u2 * ru2 + u3 * ru3
    b1, b2, b3 = _matvec3(r, theta[:, 0], theta[:, 1], theta[:, 2])
    ub = u1 * b1 + u2 * b2 + u3 * b3
    c = (1.0 - forgetting) / np.where(uru > 0.0, uru, 1.0)
    ru, ff = (ru1, ru2, ru3), (f1, f2, f3)
    pairs = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))
    new_r = tuple(r[k] - c * ru[i] * ru[j] + ff[i] * ff[j] for k, (i, j) in enumerate(pairs))
    nb = (b1 - c * ru1 * ub + f1 * y, b2 - c * ru2 * ub + f2 * y, b3 - c * ru3 * ub + f3 * y)
    new_theta = np.stack(_solve3(new_r, *nb), axis=-1)
    ok = (active & (norm > 0.0))[:, None]
    return np.where(ok, new_theta, theta), np.where(ok, np.stack(new_r, axis=-1), info)


def prior_information(cfg: EstimatorConfig, n: int) -> np.ndarray:
    """float[n, 6]: the prior information ``diag(1 / p0, 1 / drag_p0, 1 / mass_p0)``."""
    info = np.zeros((int(n), 6))
    info[:, 0], info[:, 3], info[:, 5] = 1.0 / cfg.p0, 1.0 / cfg.drag_p0, 1.0 / cfg.mass_p0
    return info


def axis_values(drive, speed, previous, normal_force, *, coefficient: float, drag: float,
                dt: float) -> np.ndarray:
    """One axis's step values float[N, 4] for :func:`filter_axis`.

    Args:
        drive: float[N] force (lb) or moment (lb ft) applied over the step, friction and drag
            excluded.
        speed, previous: float[N] speed at the end and at the start of the step.
        normal_force: float[N] N_f over the step, lb.
        coefficient: nominal friction coefficient times its arm (1 for surge), drag: the
            model's quadratic drag coefficient.
    """
    return np.stack([drive, (speed - previous) / dt,
                     coefficient * normal_force * np.sign(speed),
                     drag * speed * np.abs(previous)], axis=-1)


def surge_regression(filters, *, mass: float, noise: float):
    """``(y float[N], phi float[N, 3])`` of the filtered surge balance, noise-normalized:
    ``drive_f = s friction_f + k drag_f + q m a_f`` (q: the mass scale)."""
    y = filters[:, 0] / noise
    return y, np.stack([filters[:, 2], filters[:, 3], mass * filters[:, 1]], axis=-1) / noise


def yaw_regression(filters, *, inertia: float, noise: float, gauge_uncertainty: float = 0.0):
    """``(y, phi)`` of the filtered yaw balance (the yaw drag is known; the inertia scales
    with the mass): ``moment_f - drag_f = s friction_f + q Iz a_f``.

    The residual's assumed size is ``noise + gauge_uncertainty |moment_f|`` (lb ft): the
    commanded moment is only as good as the model's track gauge.
    """
    sigma = noise + gauge_uncertainty * np.abs(filters[:, 0])
    y = (filters[:, 0] - filters[:, 3]) / sigma
    phi = np.stack([filters[:, 2], np.zeros_like(y), inertia * filters[:, 1]], axis=-1)
    return y, phi / sigma[:, None]


def update_estimate(theta, info, measurements, cfg: EstimatorConfig):
    """Feed ``(y, phi, active)`` measurements to the three-parameter least squares, clip.

    Args:
        theta: float[N, 3] ``(s, k, q)``; info: float[N, 6] information matrix.
        measurements: iterable of ``(y float[N], phi float[N, 3], active bool[N])``.
    Returns:
        ``(theta, info)`` after the updates, ``s`` inside ``cfg.bounds``, ``k`` inside
        ``cfg.drag_bounds``, ``q`` inside ``cfg.mass_bounds``.
    """
    lo, hi = cfg.bounds
    for y, phi, active in measurements:
        theta, info = rls3_update(theta, info, y, phi, active, forgetting=cfg.forgetting)
        theta = np.stack([np.clip(theta[:, 0], lo, hi), np.clip(theta[:, 1], *cfg.drag_bounds),
                          np.clip(theta[:, 2], *cfg.mass_bounds)], axis=-1)
    return theta, info


def friction_variance(info: np.ndarray) -> np.ndarray:
    """Posterior variance float[N] of ``s``: the (0, 0) entry of the inverse of the information
    matrix float[N, 6] (the prior's, shrunk only along the directions the data excited)."""
    a, b, c, d, e, f = _sym3(info)
    a11, a12, a13 = d * f - e * e, c * e - b * f, b * e - c * d
    return a11 / (a * a11 + b * a12 + c * a13)


def gated_estimate(mu_hat: np.ndarray, info: np.ndarray, cfg: EstimatorConfig) -> np.ndarray:
    """The estimate as the controller uses it, float[N]: shrunk towards the nominal 1 by a
    smooth dead zone as wide as ``confidence`` posterior standard deviations of ``s``.

    ``1 + e - w tanh(e / w)`` with ``e = s_hat - 1``, ``w = confidence sqrt(P_ss)``: an
    estimate within a few standard deviations of nominal changes (almost) nothing, one far
    outside is used less ``w``.  Where the data cannot tell friction from hull drag (a cruise at
    one speed: the more drag at that speed, the less) or has not yet said much (the prior),
    ``P_ss`` is large and the controller stays the fixed design; once speed changes or turns
    have identified ``s``, ``w`` shrinks and the estimate is used in full.
    """
    e = mu_hat - 1.0
    w = cfg.confidence * np.sqrt(np.maximum(friction_variance(info), 0.0))
    safe = np.where(w > 0.0, w, 1.0)
    return np.where(w > 0.0, 1.0 + e - safe * np.tanh(e / safe), mu_hat)


def friction_confidence(info: np.ndarray, cfg: EstimatorConfig) -> np.ndarray:
    """float[N] in [0, 1]: how much of the prior uncertainty of ``s`` the data has removed,
    ``1 - P_ss / p0`` (0: nothing yet, or only the friction-drag sum of a cruise at one speed
    on level ground; towards 1 once speed changes, turns or a varying normal load have
    separated friction from drag)."""
    return np.clip(1.0 - friction_variance(info) / cfg.p0, 0.0, 1.0)


def lumped_resistance(theta: np.ndarray, info: np.ndarray, speed, normal_force, *,
                      mu_x0: float, surge_drag: float):
    """The surge resistance the estimate predicts at ``speed`` (ft/s) and load ``normal_force``
    (lb), and its posterior standard deviation, float[N] each, lb:
    ``R = s mu_x0 N_f + k c_u u |u|`` (rolling resistance plus hull drag; the slope is not
    part of it: the weight along the slope is measured).

    This is what the surge compensation needs and what the data identifies at all times: a
    cruise at one speed pins ``R`` at that speed (its standard deviation shrinks within the
    state-variable filter's time constant) even while the split between ``s`` and ``k`` is
    still the prior's.
    """
    speed = np.asarray(speed, float)
    f1 = mu_x0 * np.asarray(normal_force, float) * np.ones_like(speed)
    f2 = surge_drag * speed * np.abs(speed)
    resistance = theta[:, 0] * f1 + theta[:, 1] * f2
    p1, p2, p3 = _solve3(_sym3(info), f1, f2, np.zeros_like(f1))
    return resistance, np.sqrt(np.maximum(f1 * p1 + f2 * p2, 0.0))
