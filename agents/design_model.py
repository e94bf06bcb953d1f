"""The smooth design model the SQP tuner simulates, and its step-plus-disturbance tests.

Inside the optimizer the gains must map smoothly to the objectives, so the design model keeps
the contact model's structure (NOTES.md) but makes Coulomb friction smooth and integrates it
linearly-implicitly (stable at dt = 0.01 s even with a steep smoothing)::

    m  du/dt = F - s mu_x0 N_f tanh(u / eps_u) - c_u u |u| + G_x + D_F(t)     (surge, lb)
    Iz dr/dt = M - s mu_phi0 l_phi N_f tanh(r / eps_r) - c_r r |r| + D_M(t)  (yaw, lb ft)
    dpsi/dt  = r

with ``s`` the friction multiplier, ``N_f = W cos(slope)`` and ``G_x = -W sin(slope)`` for
driving straight up an inclined plane.  Sway is not modelled (the sideways friction holds it
on the slopes the tests use).  The closed loop uses the controller's own law
(:func:`agents.controller.control_law`), so saturation, heading priority and anti-windup are
exactly those of the vehicle.

Two tests, run side by side on the vehicle axis:

* ``heading``: cruising at ``cruise_speed``, heading command steps by ``heading_step`` at t = 0;
  a yaw disturbance moment ``disturbance_moment`` steps in at ``t_disturbance``;
* ``speed``: from rest with empty integrators (where friction matters: the integrator has to
  build up the rolling resistance), speed command steps to ``speed_target`` at t = 0; a surge
  disturbance force ``disturbance_force`` steps in at ``t_disturbance``.

Objectives per test (both tests give three): integrated absolute error (rad s or ft), overshoot
(fraction of the step, a smooth maximum so the optimizer sees a gradient) and control-rate
effort (total variation of the loop's output, lb ft or lb, smoothed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from agents.controller import ControllerConfig, control_law, friction_feedforward

#: Objective names, in the order of :func:`objectives`' columns.
OBJECTIVE_NAMES: tuple[str, ...] = (
    "iae_heading", "overshoot_heading", "effort_heading",
    "iae_speed", "overshoot_speed", "effort_speed",
)


@dataclass(frozen=True)
class StepTest:
    """The step-plus-disturbance test (units: s, rad, ft/s, lb ft, lb).

    Attributes:
        duration: simulated time, s.
        dt: integration and control step, s.
        t_disturbance: time the disturbance steps in, s.
        cruise_speed: speed during the heading test, ft/s (the speed test starts at rest).
        heading_step: heading command step, rad.
        speed_target: speed command after the step, ft/s.
        disturbance_moment: yaw disturbance, lb ft.
        disturbance_force: surge disturbance, lb.
        slope: inclination of the plane driven straight up, rad.
        eps_speed: friction smoothing speed, ft/s.
        eps_yaw_rate: friction smoothing yaw rate, rad/s.
        overshoot_softness: temperature of the smooth maximum, fraction of the step.
    """

    duration: float = 6.0
    dt: float = 0.01
    t_disturbance: float = 3.0
    cruise_speed: float = 1.0
    heading_step: float = np.deg2rad(30.0)
    speed_target: float = 1.5
    disturbance_moment: float = 10.0
    disturbance_force: float = -10.0
    slope: float = 0.0
    eps_speed: float = 0.02
    eps_yaw_rate: float = 0.02
    overshoot_softness: float = 0.002


def _implicit_friction(vel, drive, coulomb, drag, inertia, eps, dt):
    """One linearly-implicit Euler step of ``I dv/dt = drive - coulomb tanh(v/eps) - c v|v|``.

    Both resistances are linearized about the current velocity and taken at the new one.
    """
    t = np.tanh(vel / eps)
    slope = coulomb * (1.0 - t * t) / eps + 2.0 * drag * np.abs(vel)
    force = drive - coulomb * t - drag * vel * np.abs(vel)
    return vel + dt * force / (inertia + dt * slope)


def simulate(gains: np.ndarray, friction: np.ndarray, test: StepTest, cfg: ControllerConfig,
             compensated: np.ndarray | None = None):
    """Run both tests for each row of ``gains``.

    Args:
        gains: float[N, 8] gains (controller order) per row.
        friction: float[N] friction multiplier per row.
        compensated: float[N] multiplier the controller's friction compensation assumes
            (None: the true one, i.e. a converged estimate).
    Returns:
        dict of float[N, T] traces: ``t``, ``heading`` (rad, heading test), ``moment`` (lb ft),
        ``speed`` (ft/s, speed test), ``surge`` (lb).
    """
    p = cfg.plant
    n, steps = gains.shape[0], int(round(test.duration / test.dt))
    dt = test.dt
    n_f = p.weight * np.cos(test.slope)
    g_x = -p.weight * np.sin(test.slope)
    f_rolling = friction * p.mu_x0 * n_f
    m_turning = friction * p.mu_phi0 * p.turn_arm * n_f
    # two copies of every row: [:n] heading test, [n:] speed test
    k = np.concatenate([gains, gains])
    f_c = np.concatenate([f_rolling, f_rolling])
    m_c = np.concatenate([m_turning, m_turning])
    psi = np.zeros(2 * n)
    r = np.zeros(2 * n)
    u = np.full(2 * n, test.cruise_speed)
    accel = np.zeros(2 * n)
    integrals = np.zeros((2 * n, 2))
    u[n:] = 0.0  # the speed test starts at rest, integrators empty
    psi_cmd = np.concatenate([np.full(n, test.heading_step), np.zeros(n)])
    u_cmd = np.concatenate([np.full(n, test.cruise_speed), np.full(n, test.speed_target)])
    mu_c = np.tile(friction if compensated is None else compensated, 2)
    ff = None
    if cfg.friction_compensation:
        ff = friction_feedforward(mu_c * k[:, 6], mu_c * k[:, 7], n_f, g_x, u_cmd, cfg)
    # the heading test cruises in steady state: the speed integrator holds what the
    # feedforward misses
    miss = f_rolling * np.tanh(test.cruise_speed / test.eps_speed) - g_x + (
        p.surge_drag * test.cruise_speed ** 2)
    integrals[:n, 1] = miss - (0.0 if ff is None else ff.surge_bias[:n])
    d_m = np.concatenate([np.full(n, test.disturbance_moment), np.zeros(n)])
    d_f = np.concatenate([np.zeros(n), np.full(n, test.disturbance_force)])
    out = {key: np.empty((2 * n, steps)) for key in ("psi", "u", "moment", "surge")}
    alpha = dt / (cfg.accel_filter_tau + dt)
    for i in range(steps):
        on = float(i * dt >= test.t_disturbance)
        integrals, surge, moment = control_law(
            integrals, psi_cmd - psi, r, u_cmd - u, accel, k, cfg, dt, ff
        )
        r = _implicit_friction(r, moment + on * d_m, m_c, p.yaw_drag, p.inertia,
                               test.eps_yaw_rate, dt)
        psi = psi + dt * r
        u_new = _implicit_friction(u, surge + g_x + on * d_f, f_c, p.surge_drag, p.mass,
                                   test.eps_speed, dt)
        accel = accel + alpha * ((u_new - u) / dt - accel)
        u = u_new
        out["psi"][:, i], out["u"][:, i] = psi, u
        out["moment"][:, i], out["surge"][:, i] = moment, surge
    return {
        "t": (np.arange(steps) + 1) * dt,
        "heading": out["psi"][:n], "moment": out["moment"][:n],
        "speed": out["u"][n:], "surge": out["surge"][n:],
    }


def smooth_max(x: np.ndarray, softness: float) -> np.ndarray:
    """Smooth upper bound of ``max(x, 0)`` along the last axis (log-sum-exp, softplus)."""
    z = np.concatenate([x, np.zeros(x.shape[:-1] + (1,))], axis=-1) / softness
    top = z.max(axis=-1, keepdims=True)
    return softness * (top[..., 0] + np.log(np.exp(z - top).sum(axis=-1)))


def _total_variation(signal: np.ndarray, scale: float) -> np.ndarray:
    """Smoothed total variation along the last axis (same units as ``signal``)."""
    d = np.diff(signal, axis=-1)
    return np.sqrt(d * d + (1e-3 * scale) ** 2).sum(axis=-1)


def objectives(traces: dict, test: StepTest, *, smooth: bool = True) -> np.ndarray:
    """The six design objectives float[N, 6] (:data:`OBJECTIVE_NAMES`) of simulated traces.

    ``smooth=False`` gives the exact overshoot (plain maximum) for reporting.
    """
    dt, t = test.dt, traces["t"]
    before = t < test.t_disturbance
    e_psi = traces["heading"] - test.heading_step
    e_u = traces["speed"] - test.speed_target
    du = test.speed_target
    rel_psi = e_psi[:, before] / test.heading_step
    rel_u = e_u[:, before] / du
    if smooth:
        os_psi = smooth_max(rel_psi, test.overshoot_softness)
        os_u = smooth_max(rel_u, test.overshoot_softness)
    else:
        os_psi = np.maximum(rel_psi.max(axis=-1), 0.0)
        os_u = np.maximum(rel_u.max(axis=-1), 0.0)
    return np.stack([
        np.abs(e_psi).sum(axis=-1) * dt, os_psi, _total_variation(traces["moment"], 100.0),
        np.abs(e_u).sum(axis=-1) * dt, os_u, _total_variation(traces["surge"], 100.0),
    ], axis=-1)


def evaluate(gains: np.ndarray, friction: np.ndarray, test: StepTest, cfg: ControllerConfig,
             *, smooth: bool = True, compensated: float | None = None) -> np.ndarray:
    """Objectives float[N, 6] of gain rows float[N, 8] at multipliers float[N].

    ``compensated``: the multiplier the friction compensation assumes (None: the true one,
    the adaptive controller with a converged estimate; 1.0: the fixed controller).
    """
    gains = np.atleast_2d(np.asarray(gains, float))
    friction = np.broadcast_to(np.asarray(friction, float), (gains.shape[0],))
    comp = None if compensated is None else np.full(gains.shape[0], float(compensated))
    return objectives(simulate(gains, friction, test, cfg, comp), test, smooth=smooth)


# --- the same tests on the real dynamics (world.dynamics.step) -----------------------------

#: Columns of :func:`real_step_metrics` rows.
METRIC_NAMES: tuple[str, ...] = (
    "iae_heading", "overshoot_heading", "iae_speed", "overshoot_speed",
)


def plane_fields(friction: float, slope: float):
    """World fields: a plane rising along +X at ``slope`` rad, uniform friction multiplier."""
    from world.fields import Fields, build_field, flat_spec, plane_spec

    return Fields(terrain=build_field(plane_spec(slope_x=float(np.tan(slope)))),
                  friction=build_field(flat_spec(value=float(friction))))


def run_closed_loop(groups, fields, vehicle, heading_cmd, speed_cmd, *, duration, dt,
                    x0=100.0, y0=150.0, noise=None, u0=0.0):
    """Drive vehicles on the real dynamics, each group under its own controller config.

    Args:
        groups: sequence of ``(ControllerConfig, n_vehicles)``; all start at rest at
            (x0, y0) heading +X, with fresh controller states.
        fields: world fields; vehicle: world.vehicle.VehicleParams.
        heading_cmd, speed_cmd: functions of time (s) giving rad and ft/s (scalars, or
            float[n] per vehicle).
        noise: None, or ``(sigma_u ft/s, sigma_r rad/s, seed)``: white noise added to the
            surge speed and yaw rate the controllers measure (one realization shared by every
            vehicle, so controllers are compared on the same noise).
        u0: initial surge speed, ft/s.
    Returns:
        ``(t float[T], states float[T, n, W], controller states float[T, n, K])``.
    """
    from agents.controller import control_step, init_controller
    from world import state as S
    from world.dynamics import step

    sizes = [int(k) for _, k in groups]
    n = sum(sizes)
    bounds = np.cumsum([0] + sizes)
    state = S.make_state(x=np.full(n, x0), y=np.full(n, y0), yaw=0.0, fields=fields,
                         weight_lb=vehicle.weight_lb, u=u0)
    csts = [init_controller(k, c) for c, k in groups]
    steps = int(round(duration / dt))
    states, ctrl = np.empty((steps, n, state.shape[1])), np.empty((steps, n, csts[0].shape[1]))
    draws = None
    if noise is not None:
        draws = np.random.default_rng(noise[2]).standard_normal((steps, 2)) * noise[:2]
    for i in range(steps):
        t = i * dt
        forces = np.empty((n, 2))
        seen = state
        if draws is not None:
            seen = state.copy()
            seen[:, S.U] += draws[i, 0]
            seen[:, S.R] += draws[i, 1]
        h_cmd = np.broadcast_to(heading_cmd(t), (n,))
        u_cmd = np.broadcast_to(speed_cmd(t), (n,))
        for g, (c, _) in enumerate(groups):
            lo, hi = bounds[g], bounds[g + 1]
            csts[g], forces[lo:hi] = control_step(csts[g], seen[lo:hi], h_cmd[lo:hi],
                                                  u_cmd[lo:hi], c, dt)
        state = step(state, forces, fields, vehicle, dt)
        states[i], ctrl[i] = state, np.vstack(csts)
    return (np.arange(steps) + 1) * dt, states, ctrl


def real_step_metrics(groups, vehicle, friction: float, slope: float, test: StepTest,
                      *, warmup: float = 3.0, duration: float = 6.0) -> np.ndarray:
    """Heading and speed step responses on the real dynamics, float[n, 4].

    Heading: cruise at ``test.cruise_speed`` up the plane for ``warmup`` s, then the heading
    command steps by ``test.heading_step``; IAE (rad s) and overshoot (fraction of the step)
    over the ``duration`` s after the step.  Speed: from rest, fresh controller, the speed
    command steps to ``test.speed_target``; IAE (ft) and overshoot over ``duration`` s.
    ``groups`` as in :func:`run_closed_loop`.  Columns: :data:`METRIC_NAMES`.
    """
    from world import state as S

    fields = plane_fields(friction, slope)
    step_h = test.heading_step
    t, st, _ = run_closed_loop(groups, fields, vehicle,
                               lambda t: step_h if t >= warmup else 0.0,
                               lambda t: test.cruise_speed, duration=warmup + duration,
                               dt=test.dt)
    after = t > warmup + 0.5 * test.dt
    e_h = st[after, :, S.YAW] - step_h
    _, st2, _ = run_closed_loop(groups, fields, vehicle, lambda t: 0.0,
                                lambda t: test.speed_target, duration=duration, dt=test.dt)
    e_u = st2[:, :, S.U] - test.speed_target
    return np.stack([
        np.abs(e_h).sum(axis=0) * test.dt, np.maximum(e_h.max(axis=0) / step_h, 0.0),
        np.abs(e_u).sum(axis=0) * test.dt,
        np.maximum(e_u.max(axis=0) / test.speed_target, 0.0),
    ], axis=-1)
