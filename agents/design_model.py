"""The smooth design model the SQP tuner simulates, and the same scenarios on the real dynamics.

Inside the optimizer the gains must map smoothly to the objectives, so the design model keeps
the contact model's structure (docs/paper.md#model-choices) but makes Coulomb friction smooth
and integrates it linearly-implicitly (stable at dt = 0.01 s even with a steep smoothing)::

    m  du/dt = F - s mu_x0 N_f tanh(u / eps_u) - c_u u |u| + G_x     (surge, lb)
    Iz dr/dt = M - s mu_phi0 l_phi N_f tanh(r / eps_r) - c_r r |r|  (yaw, lb ft)
    dpsi/dt  = r

with ``s`` the friction multiplier and ``N_f = W cos(slope)``, ``G_x = -W sin(slope)`` for
driving straight up an inclined plane.  Sway is not modelled (the sideways friction holds it on
the slopes the tests use).  The closed loop uses the controller's own law
(:func:`agents.controller.control_law`), so saturation, heading priority and anti-windup are
exactly those of the vehicle.

The tests are :class:`agents.scenarios.Scenario` command histories, all rows (gain vectors x
scenarios) side by side on the vehicle axis; the design model starts each one in the steady
state of its warm-up (cruising at ``speed_from``, or at rest with empty integrators).

Objectives per scenario (:func:`objective_names`): the integrated absolute heading error (rad s)
if the heading command changes, the speed error (ft) if the speed command changes, and for
steps the overshoot of each (fraction of the step; a smooth maximum inside the optimizer); plus
the control-rate effort of each loop summed over the scenarios (total variation of M, lb ft,
and F, lb).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from agents.controller import ControllerConfig, control_law, friction_feedforward
from agents.scenarios import command_histories
from world import state as S


@dataclass(frozen=True)
class DesignTest:
    """Settings of the scenario runs (units: s, rad, ft/s).

    Attributes:
        duration: simulated time after the warm-up, s.
        warmup: warm-up before the scenario's commands change, s (real dynamics).
        dt: integration and control step, s.
        slope: inclination of the design model's plane, driven straight up, rad.
        eps_speed: friction smoothing speed, ft/s.
        eps_yaw_rate: friction smoothing yaw rate, rad/s.
        overshoot_softness: temperature of the smooth maximum, fraction of the step.
    """

    duration: float = 6.0
    warmup: float = 3.0
    dt: float = 0.01
    slope: float = 0.0
    eps_speed: float = 0.02
    eps_yaw_rate: float = 0.02
    overshoot_softness: float = 0.002


def objective_names(scenarios) -> tuple[str, ...]:
    """Names of :func:`objectives`' columns for a scenario family."""
    names = []
    for sc in scenarios:
        if sc.turns:
            names.append(f"{sc.name}:iae_heading")
        if sc.accelerates:
            names.append(f"{sc.name}:iae_speed")
        if sc.has_overshoot and sc.heading_step != 0.0:
            names.append(f"{sc.name}:overshoot_heading")
        if sc.has_overshoot and sc.speed_to != sc.speed_from:
            names.append(f"{sc.name}:overshoot_speed")
    return tuple(names) + ("effort_heading", "effort_speed")


def _implicit_friction(vel, drive, coulomb, drag, inertia, eps, dt):
    """One linearly-implicit Euler step of ``I dv/dt = drive - coulomb tanh(v/eps) - c v|v|``.

    Both resistances are linearized about the current velocity and taken at the new one.
    """
    t = np.tanh(vel / eps)
    slope = coulomb * (1.0 - t * t) / eps + 2.0 * drag * np.abs(vel)
    force = drive - coulomb * t - drag * vel * np.abs(vel)
    return vel + dt * force / (inertia + dt * slope)


def simulate(gains: np.ndarray, friction: np.ndarray, scenarios, test: DesignTest,
             cfg: ControllerConfig, compensated: np.ndarray | None = None):
    """Run every scenario for each row of ``gains`` on the design model.

    Args:
        gains: float[N, 8] gains (controller order) per row.
        friction: float[N] friction multiplier per row.
        scenarios: F :class:`agents.scenarios.Scenario`.
        compensated: float[N] multiplier the controller's friction compensation assumes
            (None: the true one, i.e. a converged estimate).
    Returns:
        dict of float[N, F, T] traces ``heading`` (rad), ``speed`` (ft/s), ``moment`` (lb ft),
        ``surge`` (lb), the commands ``heading_cmd``, ``speed_cmd`` float[F, T], and ``t``.
    """
    p, dt = cfg.plant, test.dt
    n, nf, steps = gains.shape[0], len(scenarios), int(round(test.duration / test.dt))
    t = np.arange(steps) * dt
    psi_c, u_c = command_histories(scenarios, t + test.warmup, test.warmup)
    n_f = p.weight * np.cos(test.slope)
    g_x = -p.weight * np.sin(test.slope)
    k = np.repeat(gains, nf, axis=0)
    f_c = np.repeat(friction * p.mu_x0 * n_f, nf)
    m_c = np.repeat(friction * p.mu_phi0 * p.turn_arm * n_f, nf)
    mu_c = np.repeat(friction if compensated is None else compensated, nf)
    u0 = np.tile([sc.speed_from for sc in scenarios], n)
    psi, r, u, accel = np.zeros(n * nf), np.zeros(n * nf), u0.copy(), np.zeros(n * nf)
    integrals = np.zeros((n * nf, 2))
    cruise = u0 > 0.0
    miss = f_c * np.tanh(u0 / test.eps_speed) - g_x + p.surge_drag * u0 * u0
    if cfg.friction_compensation:
        ff0 = friction_feedforward(mu_c * k[:, 6], mu_c * k[:, 7], n_f, g_x, u0, cfg)
        miss = miss - ff0.surge_bias
    integrals[:, 1] = np.where(cruise, miss, 0.0)  # steady cruise: the integrator holds it
    out = {key: np.empty((n * nf, steps)) for key in ("heading", "speed", "moment", "surge")}
    alpha = dt / (cfg.accel_filter_tau + dt)
    for i in range(steps):
        h_cmd, s_cmd = np.tile(psi_c[:, i], n), np.tile(u_c[:, i], n)
        ff = None
        if cfg.friction_compensation:
            ff = friction_feedforward(mu_c * k[:, 6], mu_c * k[:, 7], n_f, g_x, s_cmd, cfg)
        integrals, surge, moment = control_law(integrals, h_cmd - psi, r, s_cmd - u, accel, k,
                                               cfg, dt, ff)
        r = _implicit_friction(r, moment, m_c, p.yaw_drag, p.inertia, test.eps_yaw_rate, dt)
        psi = psi + dt * r
        u_new = _implicit_friction(u, surge + g_x, f_c, p.surge_drag, p.mass,
                                   test.eps_speed, dt)
        accel = accel + alpha * ((u_new - u) / dt - accel)
        u = u_new
        out["heading"][:, i], out["speed"][:, i] = psi, u
        out["moment"][:, i], out["surge"][:, i] = moment, surge
    traces = {key: v.reshape(n, nf, steps) for key, v in out.items()}
    traces.update(t=t + dt, heading_cmd=psi_c, speed_cmd=u_c)
    return traces


def smooth_max(x: np.ndarray, softness: float) -> np.ndarray:
    """Smooth upper bound of ``max(x, 0)`` along the last axis (log-sum-exp, softplus)."""
    z = np.concatenate([x, np.zeros(x.shape[:-1] + (1,))], axis=-1) / softness
    top = z.max(axis=-1, keepdims=True)
    return softness * (top[..., 0] + np.log(np.exp(z - top).sum(axis=-1)))


def _total_variation(signal: np.ndarray, scale: float) -> np.ndarray:
    """Smoothed total variation along the last axis (same units as ``signal``)."""
    d = np.diff(signal, axis=-1)
    return np.sqrt(d * d + (1e-3 * scale) ** 2).sum(axis=-1)


def scenario_metrics(heading, speed, heading_cmd, speed_cmd, scenarios, dt, *,
                     smooth_softness: float | None = None) -> np.ndarray:
    """IAE and overshoot of traces float[..., F, T] against their commands float[F, T]:
    float[..., F, 4] in :data:`METRIC_NAMES` order (rad s, fraction, ft, fraction).

    Overshoot is the largest excursion beyond the final command in the direction of the step,
    as a fraction of the step (0 for profiles and unchanged loops); ``smooth_softness`` gives
    a log-sum-exp smooth maximum instead of the plain one.
    """
    e_h, e_u = heading - heading_cmd, speed - speed_cmd
    d_h = np.array([sc.heading_step if sc.has_overshoot else 0.0 for sc in scenarios])
    d_u = np.array([sc.speed_to - sc.speed_from if sc.has_overshoot else 0.0
                    for sc in scenarios])

    def over(err, step):
        rel = err * (np.sign(step) / np.where(step != 0.0, np.abs(step), 1.0))[:, None]
        if smooth_softness is None:
            peak = np.maximum(rel.max(axis=-1), 0.0)
        else:
            peak = smooth_max(rel, smooth_softness)
        return np.where(step != 0.0, peak, 0.0)

    return np.stack([np.abs(e_h).sum(axis=-1) * dt, over(e_h, d_h),
                     np.abs(e_u).sum(axis=-1) * dt, over(e_u, d_u)], axis=-1)


def objectives(traces: dict, scenarios, test: DesignTest, *, smooth: bool = True) -> np.ndarray:
    """The design objectives float[N, K] (:func:`objective_names`) of simulated traces.

    ``smooth=False`` gives the exact overshoot (plain maximum) for reporting.
    """
    m = scenario_metrics(traces["heading"], traces["speed"], traces["heading_cmd"],
                         traces["speed_cmd"], scenarios, test.dt,
                         smooth_softness=test.overshoot_softness if smooth else None)
    cols = []
    for f, sc in enumerate(scenarios):
        if sc.turns:
            cols.append(m[:, f, 0])
        if sc.accelerates:
            cols.append(m[:, f, 2])
        if sc.has_overshoot and sc.heading_step != 0.0:
            cols.append(m[:, f, 1])
        if sc.has_overshoot and sc.speed_to != sc.speed_from:
            cols.append(m[:, f, 3])
    cols.append(_total_variation(traces["moment"], 100.0).sum(axis=-1))
    cols.append(_total_variation(traces["surge"], 100.0).sum(axis=-1))
    return np.stack(cols, axis=-1)


def evaluate(gains: np.ndarray, friction, scenarios, test: DesignTest, cfg: ControllerConfig,
             *, smooth: bool = True, compensated: float | None = None) -> np.ndarray:
    """Objectives float[N, K] of gain rows float[N, 8] at multipliers float[N].

    ``compensated``: the multiplier the friction compensation assumes (None: the true one,
    the adaptive controller with a converged estimate; 1.0: the fixed controller).
    """
    gains = np.atleast_2d(np.asarray(gains, float))
    friction = np.broadcast_to(np.asarray(friction, float), (gains.shape[0],))
    comp = None if compensated is None else np.full(gains.shape[0], float(compensated))
    traces = simulate(gains, friction, scenarios, test, cfg, comp)
    return objectives(traces, scenarios, test, smooth=smooth)


# --- the same scenarios on the real dynamics (world.dynamics.step) ---------------------------

#: Columns of :func:`scenario_metrics` and :func:`family_metrics` rows.
METRIC_NAMES: tuple[str, ...] = (
    "iae_heading", "overshoot_heading", "iae_speed", "overshoot_speed",
)


def plane_fields(friction: float, slope: float):
    """World fields: a plane rising along +X at ``slope`` rad, uniform friction multiplier."""
    from world.fields import Fields, build_field, flat_spec, plane_spec

    return Fields(terrain=build_field(plane_spec(slope_x=float(np.tan(slope)))),
                  friction=build_field(flat_spec(value=float(friction))))


def sensor_noise(noise, steps: int) -> np.ndarray | None:
    """float[steps, 2]: the surge-speed (ft/s) and yaw-rate (rad/s) measurement errors of
    each step, for ``noise`` = (sigma_u, sigma_r, seed); None without noise."""
    if noise is None:
        return None
    return np.random.default_rng(noise[2]).standard_normal((steps, 2)) * np.asarray(noise[:2])


def sensed(state: np.ndarray, draws: np.ndarray | None, i: int) -> np.ndarray:
    """What the controller measures of ``state`` (float[N, W]) at step ``i``: the state with
    the step's errors on the surge speed and the yaw rate (``draws``: :func:`sensor_noise`)."""
    if draws is None:
        return state
    seen = state.copy()
    seen[:, S.U] += draws[i, 0]
    seen[:, S.R] += draws[i, 1]
    return seen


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
    from world.dynamics import step

    sizes = [int(k) for _, k in groups]
    n = sum(sizes)
    bounds = np.cumsum([0] + sizes)
    state = S.make_state(x=np.full(n, x0), y=np.full(n, y0), yaw=0.0, fields=fields,
                         weight_lb=vehicle.weight_lb, u=u0)
    csts = [init_controller(k, c) for c, k in groups]
    steps = int(round(duration / dt))
    states, ctrl = np.empty((steps, n, state.shape[1])), np.empty((steps, n, csts[0].shape[1]))
    draws = sensor_noise(noise, steps)
    for i in range(steps):
        t = i * dt
        forces = np.empty((n, 2))
        seen = sensed(state, draws, i)
        h_cmd = np.broadcast_to(heading_cmd(t), (n,))
        u_cmd = np.broadcast_to(speed_cmd(t), (n,))
        for g, (c, _) in enumerate(groups):
            lo, hi = bounds[g], bounds[g + 1]
            csts[g], forces[lo:hi] = control_step(csts[g], seen[lo:hi], h_cmd[lo:hi],
                                                  u_cmd[lo:hi], c, dt)
        state = step(state, forces, fields, vehicle, dt)
        states[i], ctrl[i] = state, np.vstack(csts)
    return (np.arange(steps) + 1) * dt, states, ctrl


def family_metrics(groups, vehicle, friction: float, slope: float, scenarios,
                   test: DesignTest, *, noise=None) -> np.ndarray:
    """Every scenario on the real dynamics, float[n, F, 4] (:data:`METRIC_NAMES`).

    Each ``(config, count)`` group's vehicles are replicated once per scenario (row
    ``vehicle * F + scenario``) and all run side by side, from rest on a plane rising along +X
    at ``slope`` rad with a uniform friction multiplier; the metrics cover the ``duration`` s
    after the warm-up.  A group whose ANNFL gives per-vehicle rows must give them for
    ``count * F`` vehicles.  ``noise`` as in :func:`run_closed_loop`.
    """

    fields = plane_fields(friction, slope)
    nf = len(scenarios)
    steps = int(round((test.warmup + test.duration) / test.dt))
    t = np.arange(steps) * test.dt
    psi_c, u_c = command_histories(scenarios, t, test.warmup)
    n = sum(int(k) for _, k in groups)
    runs = [(c, int(k) * nf) for c, k in groups]
    t_out, st, _ = run_closed_loop(
        runs, fields, vehicle, lambda tt: np.tile(psi_c[:, int(round(tt / test.dt))], n),
        lambda tt: np.tile(u_c[:, int(round(tt / test.dt))], n),
        duration=test.warmup + test.duration, dt=test.dt, noise=noise)
    # state i is after step i, under the commands of step i
    after = t >= test.warmup - 1e-9
    heading = st[after, :, S.YAW].T.reshape(n, nf, -1)
    speed = st[after, :, S.U].T.reshape(n, nf, -1)
    return scenario_metrics(heading, speed, psi_c[:, after], u_c[:, after], scenarios,
                            test.dt)


def relevant_metrics(scenarios) -> np.ndarray:
    """bool[F, 4]: the :data:`METRIC_NAMES` entries that mean something for each scenario
    (the IAE of a loop whose command changes, the overshoot of a stepped loop)."""
    return np.array([[sc.turns, sc.has_overshoot and sc.heading_step != 0.0, sc.accelerates,
                      sc.has_overshoot and sc.speed_to != sc.speed_from] for sc in scenarios])
