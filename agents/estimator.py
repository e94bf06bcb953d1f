"""Online estimate of the friction multiplier from the vehicle's own force balance.

The vehicle knows what it applied (its track forces), what it measures of itself (surge speed
``u``, yaw rate ``r``, attitude, and the normal load ``N_f``) and its own nominal model (mass,
inertia, hull drag, nominal friction coefficients).  It never sees the world's friction field,
and it does not assume anything about how the world integrates: it fits the *continuous-time*
balances of the contact model (NOTES.md)::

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
with exponential forgetting; ``s`` is clipped to its known bounds, ``k`` to a plausible range.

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
        p0: initial variance of the multiplier estimate (dimensionless^2).
        p_max: upper bound on the variances, so forgetting cannot blow them up.
        min_speed: |u| below which the surge balance is not used, ft/s.
        min_yaw_rate: |r| below which the yaw balance is not used, rad/s.
        surge_noise: assumed residual of the filtered surge balance, lb (weights the balances).
        yaw_noise: assumed residual of the filtered yaw balance, lb ft.
        filter_tau: time constant of the state-variable filter, s.
        drag_p0: initial variance of the surge-drag scale k (dimensionless^2).
        drag_bounds: plausible range of the drag scale k.
    """

    bounds: tuple[float, float] = (0.5, 1.5)
    initial: float = 1.0
    forgetting: float = 0.998
    p0: float = 1.0
    p_max: float = 10.0
    min_speed: float = 0.05
    min_yaw_rate: float = 0.02
    surge_noise: float = 1.0
    yaw_noise: float = 20.0
    filter_tau: float = 0.2
    drag_p0: float = 0.1
    drag_bounds: tuple[float, float] = (0.3, 3.0)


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


def rls2_update(theta, p, y, phi, active, *, forgetting: float, p_max: float):
    """One two-parameter RLS step ``y ~ phi . theta`` where ``active``; elsewhere hold.

    Args:
        theta: float[N, 2] estimate; p: float[N, 3] covariance ``(P11, P12, P22)``.
        y: float[N] measurement; phi: float[N, 2] regressor (already noise-normalized).
        active: bool[N], rows whose measurement is informative.
    Returns:
        ``(theta, p)`` after the update (written out elementwise: no reductions).
    """
    p11, p12, p22 = p[:, 0], p[:, 1], p[:, 2]
    f1, f2 = phi[:, 0], phi[:, 1]
    g1 = p11 * f1 + p12 * f2
    g2 = p12 * f1 + p22 * f2
    denom = forgetting + f1 * g1 + f2 * g2
    k1, k2 = g1 / denom, g2 / denom
    err = y - (f1 * theta[:, 0] + f2 * theta[:, 1])
    new_theta = np.stack([theta[:, 0] + k1 * err, theta[:, 1] + k2 * err], axis=-1)
    n11 = np.minimum((p11 - k1 * g1) / forgetting, p_max)
    n22 = np.minimum((p22 - k2 * g2) / forgetting, p_max)
    bound = np.sqrt(np.maximum(n11 * n22, 0.0))
    n12 = np.clip((p12 - k1 * g2) / forgetting, -bound, bound)
    new_p = np.stack([n11, n12, n22], axis=-1)
    return np.where(active[:, None], new_theta, theta), np.where(active[:, None], new_p, p)


def rls_update(theta, p, y, phi, active, *, forgetting: float, p_max: float):
    """One scalar RLS step ``y ~ phi * theta`` where ``active``; elsewhere hold theta and p.

    Args:
        theta, p: float[N] current estimate and covariance.
        y, phi: float[N] measurement and regressor (same units, already noise-normalized).
        active: bool[N], rows whose measurement is informative.
    """
    denom = forgetting + phi * phi * p
    gain = p * phi / denom
    theta_new = theta + gain * (y - phi * theta)
    p_new = np.minimum((p - gain * phi * p) / forgetting, p_max)
    return np.where(active, theta_new, theta), np.where(active, p_new, p)


#: Columns of a surge-filter block: filtered drive (lb), filtered acceleration (ft/s^2),
#: filtered nominal friction mu_x0 N_f sign(u) (lb), filtered nominal drag c_u u |u| (lb).
SURGE_FILTERS = 4
#: Columns of a yaw-filter block: moment (lb ft), yaw acceleration (rad/s^2), nominal turning
#: friction mu_phi0 l_phi N_f sign(r) (lb ft), yaw drag c_r r |r| (lb ft).
YAW_FILTERS = 4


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
    """``(y float[N], phi float[N, 2])`` of the filtered surge balance, noise-normalized:
    ``drive_f - m a_f = s friction_f + k drag_f``."""
    y = (filters[:, 0] - mass * filters[:, 1]) / noise
    return y, np.stack([filters[:, 2], filters[:, 3]], axis=-1) / noise


def yaw_regression(filters, *, inertia: float, noise: float):
    """``(y, phi)`` of the filtered yaw balance (the yaw drag is known):
    ``moment_f - Iz a_f - drag_f = s friction_f``."""
    y = (filters[:, 0] - inertia * filters[:, 1] - filters[:, 3]) / noise
    return y, np.stack([filters[:, 2] / noise, np.zeros_like(y)], axis=-1)


def update_estimate(theta, p, measurements, cfg: EstimatorConfig):
    """Feed ``(y, phi, active)`` measurements to the two-parameter RLS, clip to the bounds.

    Args:
        theta: float[N, 2] ``(s, k)``; p: float[N, 3] covariance.
        measurements: iterable of ``(y float[N], phi float[N, 2], active bool[N])``.
    Returns:
        ``(theta, p)`` after the updates, ``s`` inside ``cfg.bounds``, ``k`` inside
        ``cfg.drag_bounds``.
    """
    lo, hi = cfg.bounds
    k_lo, k_hi = cfg.drag_bounds
    for y, phi, active in measurements:
        theta, p = rls2_update(theta, p, y, phi, active, forgetting=cfg.forgetting,
                               p_max=cfg.p_max)
        theta = np.stack([np.clip(theta[:, 0], lo, hi), np.clip(theta[:, 1], k_lo, k_hi)],
                         axis=-1)
    return theta, p
