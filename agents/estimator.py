"""Online estimate of the friction multiplier from the vehicle's own force balance.

The vehicle knows what it applied (its track forces), what it measures of itself (surge speed
``u``, yaw rate ``r``, attitude, and the normal load ``N_f`` that its IMU's specific force along
e3 gives) and its own nominal model (mass, inertia, weight, hull drag, nominal friction
coefficients).  It never sees the world's friction field.

At each control step the controller *predicts* the speeds the step would end with if there were
no friction and no drag (the "free" speeds of the semi-implicit contact model, NOTES.md)::

    u_free = u + dt (v r + (F + G_x) / m),        r_free = r + dt M / Iz

with ``F = F_L + F_R`` (lb), ``M = b (F_R - F_L) / 2`` (lb ft) and ``G_x`` the weight's
component along the body x axis (lb).  When the step has ended, the friction impulse it took is
what separates the prediction from the measured speed once the hull drag (linearly implicit,
``c |u_prev| u``) is put back::

    m  (u_free - u (1 + dt c_u |u_prev| / m))  / dt = s mu_x0        N_f sign(u_free)
    Iz (r_free - r (1 + dt c_r |r_prev| / Iz)) / dt = s mu_phi0 l_phi N_f sign(r_free)

Each balance is a scalar regression ``y = phi * s`` (lb and lb ft); the two are fed, one after
the other, to a scalar recursive least-squares estimator with exponential forgetting.  A balance
is used only while the vehicle slides along that axis (the speed stays clearly away from zero
with the sign of the prediction): at low speed Coulomb friction is static and says nothing about
``s``, so the estimate is *held*.  The estimate is clipped to the known bounds after each update.

All functions are pure and vectorized over a leading vehicle axis.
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
        p0: initial covariance of the estimate (dimensionless^2).
        p_max: upper bound on the covariance, so forgetting cannot blow it up.
        min_speed: |u| below which the surge balance is not used, ft/s.
        min_yaw_rate: |r| below which the yaw balance is not used, rad/s.
        surge_noise: assumed residual of the surge balance, lb (weights the two balances).
        yaw_noise: assumed residual of the yaw balance, lb ft.
    """

    bounds: tuple[float, float] = (0.5, 1.5)
    initial: float = 1.0
    forgetting: float = 0.995
    p0: float = 1.0
    p_max: float = 10.0
    min_speed: float = 0.05
    min_yaw_rate: float = 0.02
    surge_noise: float = 1.0
    yaw_noise: float = 1.0


def rls_update(
    theta: np.ndarray, p: np.ndarray, y: np.ndarray, phi: np.ndarray, active: np.ndarray,
    *, forgetting: float, p_max: float,
) -> tuple[np.ndarray, np.ndarray]:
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


def friction_regression(
    free: np.ndarray, measured: np.ndarray, previous: np.ndarray, normal_force: np.ndarray,
    *, inertia: float, drag: float, coefficient: float, dt: float, min_speed: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One axis's friction balance over the last step as ``(y, phi, active)``, ``y = phi s``.

    Args:
        free: float[N] predicted friction-free, drag-free speed at the end of the step
            (ft/s or rad/s).
        measured: float[N] measured speed at the end of the step (same units).
        previous: float[N] speed at the start of the step (same units).
        normal_force: float[N] N_f over the step, lb.
        inertia: m (slug) or Iz (slug ft^2).
        drag: quadratic drag coefficient of this axis (lb s^2/ft^2 or lb ft s^2).
        coefficient: nominal friction coefficient times its moment arm (1 for surge).
        min_speed: |speed| below which the balance is not used.
    Returns:
        ``y`` the friction force (lb) or moment (lb ft) the step took, ``phi`` its nominal
        value at ``s = 1`` with sign, ``active`` the rows that slid through the step.
    """
    projected = measured * (1.0 + (dt * drag / inertia) * np.abs(previous))
    y = inertia * (free - projected) / dt
    phi = coefficient * normal_force * np.sign(free)
    active = (np.abs(measured) > min_speed) & (measured * free > 0.0)
    return y, phi, active


def update_estimate(
    theta: np.ndarray, p: np.ndarray, surge: tuple, yaw: tuple, cfg: EstimatorConfig,
) -> tuple[np.ndarray, np.ndarray]:
    """Feed the surge and the yaw regressions to the RLS; clip to the known bounds.

    Args:
        theta, p: float[N] estimate (dimensionless) and covariance.
        surge, yaw: ``(y, phi, active)`` from :func:`surge_regression` / :func:`yaw_regression`.
    Returns:
        ``(theta, p)`` after the update, theta inside ``cfg.bounds``.
    """
    lo, hi = cfg.bounds
    for (y, phi, active), noise in ((surge, cfg.surge_noise), (yaw, cfg.yaw_noise)):
        theta, p = rls_update(
            theta, p, y / noise, phi / noise, active, forgetting=cfg.forgetting, p_max=cfg.p_max
        )
        theta = np.clip(theta, lo, hi)
    return theta, p
