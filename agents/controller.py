"""Each vehicle's own controller: fixed PID gains plus ANNFL delta-gains (paper section 3).

Two loops, both PID with the derivative on the measurement (no derivative kick on command
steps, which the formation guidance issues once per second):

* heading loop -> yaw moment ``M = Kp_h e_psi + I_h - Kd_h r``  (lb ft), with the heading error
  ``e_psi = wrap(psi_cmd - psi)`` in (-pi, pi] and ``r`` the body yaw rate;
* speed loop -> surge force ``F = Kp_u e_u + I_u - Kd_u a_u``  (lb), with ``e_u = u_cmd - u`` and
  ``a_u`` the filtered surge acceleration.

The integrators hold the *integrated term* (``I = int Ki e dt`` in lb ft and lb), so a gain
change from the ANNFL moves no force stepwise (bumpless scheduling).  Allocation to the tracks
with the gauge ``b``: ``F_L = F/2 - M/b``, ``F_R = F/2 + M/b``; saturation gives the heading
priority (the moment is clipped to ``b F_max`` first, the surge force gets what is left of each
track) and each integrator is frozen while its own output is saturated in the direction of its
error (conditional integration), and clamped to a fixed authority.

Adaptive mode: the friction multiplier is estimated online from the vehicle's own force balance
(:mod:`agents.estimator`), and the ANNFL maps the estimate to six delta-gains added to the
fixed ones.  Fixed mode uses the fixed gains only (the estimator still runs, for logging).

Controller state, one row per vehicle, columns :data:`STATE_COLUMNS`.  The gains file that
:meth:`ControllerConfig.from_files` reads is :mod:`agents.gains`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from agents.estimator import (
    EstimatorConfig,
    axis_values,
    filter_axis,
    gated_estimate,
    prior_information,
    sliding,
    surge_regression,
    update_estimate,
    yaw_regression,
)
from agents.gains import (
    COMPENSATION_GAINS,
    N_GAINS,
    load_config,
)
from agents.plant import PlantModel
from world.geometry import wrap_angle

#: Columns of the controller state ``float[N, K]``.
STATE_COLUMNS: tuple[str, ...] = (
    "integral_heading",   # lb ft, integrated Ki_h * e_psi
    "integral_speed",     # lb, integrated Ki_u * e_u
    "mu_hat",             # estimated friction multiplier s
    "drag_hat",           # estimated scale k of the model's surge drag
    "mass_hat",           # estimated scale q of the model's mass and yaw inertia
    "info_ss", "info_sk", "info_sq", "info_kk", "info_kq", "info_qq",  # information matrix
    "u_prev",             # ft/s, surge speed at the previous step
    "r_prev",             # rad/s, yaw rate at the previous step
    "accel_surge",        # ft/s^2, filtered surge acceleration (the speed loop's D term)
    "drive_surge",        # lb, F + G_x + m v r commanded at the previous step
    "drive_yaw",          # lb ft, M commanded at the previous step
    "sf_drive", "sf_accel", "sf_friction", "sf_drag",   # surge balance filters
    "yf_drive", "yf_accel", "yf_friction", "yf_drag",   # yaw balance filters
    "primed",             # 1 once the previous-step columns hold a real step
    "informed",           # 1 once the estimator has used a measurement (0: mu_hat is the prior)
)
I_HEADING, I_SPEED, MU_HAT, DRAG_HAT, MASS_HAT = range(5)
THETA = slice(2, 5)
INFO = slice(5, 11)
U_PREV, R_PREV, ACCEL, DRIVE_U, DRIVE_R = range(11, 16)
SURGE_F = slice(16, 20)
YAW_F = slice(20, 24)
PRIMED, INFORMED = 24, 25
WIDTH = len(STATE_COLUMNS)


@dataclass(frozen=True)
class ControllerConfig:
    """Everything :func:`control_step` needs; build with :meth:`from_files` or directly.

    Attributes:
        fixed_gains: float[8] in :data:`GAIN_NAMES` order.
        plant: the vehicle's own nominal model.
        adaptive: add the ANNFL delta-gains (True) or run the fixed PID only (False).
        annfl: maps ``mu_hat`` float[N] to delta-gains float[N, 8]; None means zero deltas.
        estimator: friction-estimator settings.
        integral_limit_heading: |I_h| bound, lb ft.
        integral_limit_speed: |I_u| bound, lb.
        accel_filter_tau: time constant of the surge-acceleration filter, s.
        integral_band_heading: |heading error| above which the heading integrator holds, rad
            (integral separation: a step's transient winds up no integral that the loop then
            has to unwind in a slow tail; disturbances, whose errors are small, are integrated).
        integral_band_speed: |speed error| above which the speed integrator holds, ft/s.
        integral_approach_rate: relative rate, 1/s, above which an error that is shrinking
            holds its integrator (0: never): while ``e de/dt < 0`` and ``|de/dt| >
            rate |e|`` the proportional action is already taking the error away (a step's
            approach to the command), and what an integrator winds up then only overshoots
            and must be unwound in a slow tail; a steady error (a friction other than the one
            compensated, a vehicle parked against static friction) or one that decays at the
            integrator's own slow rate is integrated.
        friction_compensation: add the model-based feedforward (:class:`Feedforward`): the
            friction estimate (adaptive mode) or the nominal friction (fixed mode), gravity
            along the slope from the vehicle's own attitude, and hull drag.
        compensation_softness_moment: PID moment at which the friction compensation reaches
            76 % (tanh(1)) of the estimate, lb ft.
        compensation_softness_speed: commanded speed at which the rolling-resistance
            compensation reaches 76 % of the estimate, ft/s.
        compensation_softness_yaw_rate: yaw rate at which the adaptive part of the turning
            friction compensation follows the rotation rather than the PID, rad/s
            (:func:`friction_direction`).
        compensation_gains: what the two compensation gains ``ff`` mean in adaptive mode:
            ``"relative"``, the fraction of the (gated) friction *estimate* fed forward (the
            ``sqp`` delta design's tables); ``"absolute"``, the friction multiplier fed forward
            itself, the estimate acting only through the ANNFL's deltas (the compensation
            schedule: where its deltas are zero the adaptive controller computes exactly what
            the fixed one does).  Fixed mode feeds forward ``ff`` times the nominal friction
            either way.
    """

    fixed_gains: np.ndarray
    plant: PlantModel = field(default_factory=PlantModel)
    adaptive: bool = True
    annfl: Callable[[np.ndarray], np.ndarray] | None = None
    estimator: EstimatorConfig = field(default_factory=EstimatorConfig)
    integral_limit_heading: float = 60.0
    integral_limit_speed: float = 100.0
    accel_filter_tau: float = 0.05
    integral_band_heading: float = 0.05
    integral_band_speed: float = 0.15
    integral_approach_rate: float = 2.0
    friction_compensation: bool = True
    compensation_softness_moment: float = 5.0
    compensation_softness_speed: float = 0.05
    compensation_softness_yaw_rate: float = 0.05
    compensation_gains: str = "relative"

    def __post_init__(self):
        if self.compensation_gains not in COMPENSATION_GAINS:
            raise ValueError(f"compensation_gains: expected one of {COMPENSATION_GAINS}, "
                             f"got {self.compensation_gains!r}")

    @classmethod
    def from_files(cls, gains_yaml, annfl_fz=None, *, adaptive: bool | None = None,
                   plant: PlantModel | None = None) -> ControllerConfig:
        """Load the tuner's gains YAML and ANNFL rule file (errors: a UucvError naming the
        field, or the rule file's ``fuzzylang.FuzzyError``).

        Args:
            gains_yaml: path of a gains file written by ``uucv tune`` (``missions/gains/``).
            annfl_fz: path of the ANNFL rule base; None means the file the gains YAML names
                (``annfl:``, relative to the YAML's folder).
            adaptive: override the file's ``adaptive`` flag.
            plant: override the file's design vehicle (e.g. from the mission's vehicle).
        """
        return load_config(cls, gains_yaml, annfl_fz, adaptive=adaptive, plant=plant)

    def with_mode(self, adaptive: bool) -> ControllerConfig:
        """The same configuration in fixed (False) or adaptive (True) mode."""
        return replace(self, adaptive=adaptive)


def init_controller(n: int, cfg: ControllerConfig) -> np.ndarray:
    """Initial controller state ``float[n, WIDTH]``: integrators empty, estimate mid-bound."""
    cst = np.zeros((int(n), WIDTH))
    cst[:, MU_HAT] = cfg.estimator.initial
    cst[:, DRAG_HAT] = cst[:, MASS_HAT] = 1.0
    cst[:, INFO] = prior_information(cfg.estimator, n)
    return cst


def used_estimate(cst: np.ndarray, cfg: ControllerConfig) -> np.ndarray:
    """The friction multiplier float[N] the control law of ``cfg`` uses with the state ``cst``
    (the gated estimate in adaptive mode once informed; the nominal one otherwise)."""
    if not cfg.adaptive:
        return np.full(cst.shape[0], cfg.estimator.initial)
    gated = gated_estimate(cst[:, MU_HAT], cst[:, INFO], cfg.estimator)
    return np.where(cst[:, INFORMED] > 0.5, gated, cfg.estimator.initial)


def scheduled_gains(mu_hat: np.ndarray, cfg: ControllerConfig,
                    informed: np.ndarray | None = None) -> np.ndarray:
    """Gains in effect, float[N, 8]: fixed, plus the ANNFL deltas in adaptive mode.

    Rows whose estimate is still the prior (``informed`` False: the vehicle has not yet slid
    along any axis) run the fixed controller: without information the nominal design is the
    right one, and the ANNFL's value at the prior would be a guess.
    """
    gains = np.broadcast_to(np.asarray(cfg.fixed_gains, dtype=float), (mu_hat.shape[0], N_GAINS))
    if cfg.adaptive and cfg.annfl is not None:
        delta = cfg.annfl(mu_hat)
        gains = gains + (delta if informed is None else delta * informed[:, None])
    return np.maximum(gains, 0.0)


def _saturate_with_heading_priority(
    moment: np.ndarray, surge: np.ndarray, plant: PlantModel
) -> tuple[np.ndarray, np.ndarray]:
    """Clip the yaw moment to the tracks' authority, then the surge force to what remains."""
    b, f_max = plant.track_gauge, plant.track_force_limit
    moment_sat = np.clip(moment, -b * f_max, b * f_max)
    surge_room = 2.0 * (f_max - np.abs(moment_sat) / b)
    return moment_sat, np.clip(surge, -surge_room, surge_room)


def allocate_tracks(surge: np.ndarray, moment: np.ndarray, gauge: float) -> np.ndarray:
    """Track forces float[N, 2] (F_L, F_R), lb, from surge force (lb) and yaw moment (lb ft)."""
    return np.stack([0.5 * surge - moment / gauge, 0.5 * surge + moment / gauge], axis=-1)


def _integrate(integral, rate, unsat, sat, limit, dt, error, band, error_rate=None,
               approach_rate=0.0):
    """Conditional integration: frozen while saturated in the direction of the error, while
    the error is outside ``band`` (integral separation), and while it shrinks faster than
    ``approach_rate |error|`` (``error_rate`` its time derivative; see
    :attr:`ControllerConfig.integral_approach_rate`)."""
    winding = (unsat != sat) & (np.sign(rate) == np.sign(unsat - sat))
    hold = winding | (np.abs(error) > band)
    if approach_rate > 0.0 and error_rate is not None:
        hold = hold | ((error * error_rate < 0.0)
                       & (np.abs(error_rate) > approach_rate * np.abs(error)))
    return np.clip(np.where(hold, integral, integral + rate * dt), -limit, limit)


@dataclass(frozen=True)
class Feedforward:
    """Model-based terms added to the PID outputs, float[N] each.

    Attributes:
        friction_moment: estimated turning-friction moment s_hat mu_phi0 l_phi N_f, lb ft,
            applied in the direction the heading PID pushes.
        surge_bias: force that holds the commanded speed against rolling resistance, gravity
            and hull drag: ``s_hat mu_x0 N_f tanh(u_cmd / u_s) - G_x + c_u u_cmd |u_cmd|``, lb.
        extra_moment: the adaptive controller's turning-friction compensation beyond the fixed
            controller's (lb ft; None: none), applied along :func:`friction_direction`.
    """

    friction_moment: np.ndarray
    surge_bias: np.ndarray
    extra_moment: np.ndarray | None = None


def _compensate(pid: np.ndarray, friction: np.ndarray, softness: float) -> np.ndarray:
    """PID output plus Coulomb-friction compensation in the direction the PID pushes.

    ``friction tanh(pid / softness)``: the full estimated friction once the PID output is
    clearly away from zero, fading out smoothly at the set point (no chattering across it).
    """
    return pid + friction * np.tanh(pid / softness)


def friction_direction(yaw_rate, pid_moment, cfg: ControllerConfig) -> np.ndarray:
    """Direction float[N] in [-1, 1] in which a turning-friction change is compensated.

    While the vehicle turns, friction acts against the rotation, so a change of it is
    cancelled along the yaw rate (``tanh(r / r_s)``); while it sticks, static friction opposes
    whatever the PID pushes, so it is compensated in the PID's direction (``tanh(M_pid /
    M_s)``).  The weight of the first, ``tanh((r / r_s)^2)``, blends the two smoothly.
    Compensating along the PID also while turning would add the friction change to the
    braking whenever the PID brakes (measured: up to 1.5 times the fixed IAE on -45 deg steps
    at s = 1.45).
    """
    x = yaw_rate / cfg.compensation_softness_yaw_rate
    w = np.tanh(x * x)
    return w * np.tanh(x) + (1.0 - w) * np.tanh(pid_moment / cfg.compensation_softness_moment)


def control_law(
    integrals: np.ndarray, heading_error: np.ndarray, yaw_rate: np.ndarray,
    speed_error: np.ndarray, accel_surge: np.ndarray, gains: np.ndarray,
    cfg: ControllerConfig, dt: float, ff: Feedforward | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The PID law, friction compensation, saturation and anti-windup for one step.

    Args:
        integrals: float[N, 2] integrated terms (heading lb ft, speed lb).
        heading_error: float[N] wrapped heading error, rad.
        yaw_rate: float[N] body yaw rate r, rad/s.
        speed_error: float[N] commanded minus actual surge speed, ft/s.
        accel_surge: float[N] filtered surge acceleration, ft/s^2.
        gains: float[N, 8] in :data:`GAIN_NAMES` order (the last two are used by
            :func:`feedforward`, not here).
        ff: model-based feedforward (None: pure PID).
    Returns:
        ``(integrals, surge_force, yaw_moment)`` after the step: float[N, 2], float[N] lb,
        float[N] lb ft (both already saturated).
    """
    kp_h, ki_h, kd_h, kp_u, ki_u, kd_u = gains.T[:6]
    moment = kp_h * heading_error + integrals[:, 0] - kd_h * yaw_rate
    surge = kp_u * speed_error + integrals[:, 1] - kd_u * accel_surge
    if ff is not None:
        pid = moment
        moment = _compensate(pid, ff.friction_moment, cfg.compensation_softness_moment)
        if ff.extra_moment is not None:
            moment = moment + ff.extra_moment * friction_direction(yaw_rate, pid, cfg)
        surge = surge + ff.surge_bias
    moment_sat, surge_sat = _saturate_with_heading_priority(moment, surge, cfg.plant)
    new = np.empty_like(integrals)
    new[:, 0] = _integrate(integrals[:, 0], ki_h * heading_error, moment, moment_sat,
                           cfg.integral_limit_heading, dt, heading_error,
                           cfg.integral_band_heading, -yaw_rate, cfg.integral_approach_rate)
    new[:, 1] = _integrate(integrals[:, 1], ki_u * speed_error, surge, surge_sat,
                           cfg.integral_limit_speed, dt, speed_error, cfg.integral_band_speed,
                           -accel_surge, cfg.integral_approach_rate)
    return new, surge_sat, moment_sat


def gravity_in_body(roll, pitch, yaw, weight: float):
    """Weight components in body axes and the normal force, lb.

    With R = Rx(roll) Ry(pitch) Rz(yaw) mapping body to fixed components (eq. 2.9;
    docs/paper.md#errata-in-section-2)
    the weight ``(0, 0, -W)`` has body components ``-W R^T e_Z``.  Returns
    ``(G_x, G_y, N_f)`` with ``N_f = W cos(roll) cos(pitch)`` (curvature term neglected).
    """
    s1, c1, s2, c2 = np.sin(roll), np.cos(roll), np.sin(pitch), np.cos(pitch)
    s3, c3 = np.sin(yaw), np.cos(yaw)
    g_x = -weight * (-c1 * s2 * c3 + s3 * s1)
    g_y = -weight * (c1 * s2 * s3 + c3 * s1)
    return g_x, g_y, weight * c1 * c2


def measured_weight(normal_force, roll, pitch, nominal: float) -> np.ndarray:
    """The vehicle's weight from its measured normal load, lb: ``N_f / (cos roll cos pitch)``.

    The load cell sees the true weight (a vehicle heavier than its model, or carrying a
    payload), so gravity along the slope is compensated with it.  Where the tracks carry
    almost nothing (a crest, N_f below a tenth of the nominal load) the nominal weight is used.
    """
    tilt = np.cos(roll) * np.cos(pitch)
    weight = normal_force / np.maximum(tilt, 0.1)
    return np.where(normal_force > 0.1 * nominal * tilt, weight, nominal)


def _estimate(cst, u, r, normal_force, cfg: ControllerConfig, dt):
    """The estimator's new columns after the step that just ended (see agents.estimator).

    Returns ``(theta float[N, 3], info float[N, 6], surge filters, yaw filters, informed)``;
    held on a vehicle's first step (nothing is known of the step before it).
    """
    p, ec = cfg.plant, cfg.estimator
    primed = cst[:, PRIMED] > 0.5
    alpha = dt / (ec.filter_tau + dt)
    slide_u = sliding(u, cst[:, U_PREV], ec.min_speed) & primed
    slide_r = sliding(r, cst[:, R_PREV], ec.min_yaw_rate) & primed
    surge_f = filter_axis(cst[:, SURGE_F], axis_values(
        cst[:, DRIVE_U], u, cst[:, U_PREV], normal_force, coefficient=p.mu_x0,
        drag=p.surge_drag, dt=dt), slide_u, alpha)
    yaw_f = filter_axis(cst[:, YAW_F], axis_values(
        cst[:, DRIVE_R], r, cst[:, R_PREV], normal_force, coefficient=p.mu_phi0 * p.turn_arm,
        drag=p.yaw_drag, dt=dt), slide_r, alpha)
    measurements = (
        (*surge_regression(surge_f, mass=p.mass, noise=ec.surge_noise), slide_u),
        (*yaw_regression(yaw_f, inertia=p.inertia, noise=ec.yaw_noise,
                         gauge_uncertainty=ec.gauge_uncertainty), slide_r),
    )
    theta, info = update_estimate(cst[:, THETA], cst[:, INFO], measurements, ec)
    informed = (cst[:, INFORMED] > 0.5) | slide_u | slide_r
    return theta, info, surge_f, yaw_f, informed


def feedforward(mu_hat, normal_force, gravity_surge, speed_cmd, gains,
                cfg: ControllerConfig, drag_scale=1.0) -> Feedforward | None:
    """The model-based terms of one step (None when compensation is off).

    Adaptive mode compensates the fractions ``ff_heading``, ``ff_speed`` (gains[:, 6:8]) of the
    *estimated* friction (``compensation_gains: relative``) or of the nominal one
    (``absolute``: the ANNFL's deltas carry the estimate), fixed mode of the nominal one (the
    estimator's initial value, the mid-bound).  In adaptive mode the turning-friction
    compensation is split: the fixed controller's own part acts as in fixed mode, the rest
    (``extra_moment``) along :func:`friction_direction`, and the hull drag is the estimated
    one, ``drag_scale`` (float[N], the estimate ``k_hat``) times the model's: with the
    friction estimate, the lumped resistance the data identifies.  Fixed mode compensates the
    model's drag; gravity is compensated in full (from the measured attitude and load).
    """
    if not cfg.friction_compensation:
        return None
    if not cfg.adaptive:
        mu = np.full_like(mu_hat, cfg.estimator.initial)
        return friction_feedforward(mu * gains[:, 6], mu * gains[:, 7], normal_force,
                                    gravity_surge, speed_cmd, cfg)
    if cfg.compensation_gains == "absolute":  # the gains are the multipliers themselves
        mu_hat = np.full_like(mu_hat, cfg.estimator.initial)
    # the fixed controller's heading compensation in the PID's direction, the adaptive part
    # beyond it along friction_direction
    fixed_ff = np.asarray(cfg.fixed_gains, float)[..., 6] * cfg.estimator.initial
    base = np.broadcast_to(fixed_ff, mu_hat.shape)
    ff = friction_feedforward(base, mu_hat * gains[:, 7], normal_force, gravity_surge,
                              speed_cmd, cfg, drag_scale)
    p = cfg.plant
    extra = (mu_hat * gains[:, 6] - base) * p.mu_phi0 * p.turn_arm * normal_force
    return replace(ff, extra_moment=extra)


def friction_feedforward(mu_heading, mu_speed, normal_force, gravity_surge, speed_cmd,
                         cfg: ControllerConfig, drag_scale=1.0) -> Feedforward:
    """Feedforward for compensated multipliers ``mu_heading``, ``mu_speed`` (float[N])."""
    p = cfg.plant
    return Feedforward(mu_heading * p.mu_phi0 * p.turn_arm * normal_force,
                       surge_bias(mu_speed * p.mu_x0 * normal_force, gravity_surge, speed_cmd,
                                  cfg, drag_scale))


def surge_bias(rolling, gravity_surge, speed_cmd, cfg: ControllerConfig, drag_scale=1.0):
    """Feedforward surge force, lb: rolling resistance (lb) in the commanded direction,
    minus the weight's component along body x (lb), plus hull drag at the commanded speed
    (``drag_scale`` times the model's)."""
    drag = drag_scale * cfg.plant.surge_drag * speed_cmd * np.abs(speed_cmd)
    return rolling * np.tanh(speed_cmd / cfg.compensation_softness_speed) - gravity_surge + drag


def control_step(
    cst: np.ndarray, state: np.ndarray, heading_cmd, speed_cmd, cfg: ControllerConfig,
    dt: float,
) -> tuple[np.ndarray, np.ndarray]:
    """One control step for every vehicle.

    Args:
        cst: float[N, WIDTH] controller state (from :func:`init_controller`).
        state: float[N, W] world state (columns of ``world.state``): only the vehicle's own
            attitude, surge/sway speed and yaw rate are read.
        heading_cmd: float[N] (or scalar) commanded heading, rad from +X towards +Y.
        speed_cmd: float[N] (or scalar) commanded surge speed, ft/s.
        dt: control period, s.
    Returns:
        ``(cst, track_forces)``: the new controller state and float[N, 2] (F_L, F_R), lb.
    """
    from world import state as S

    n = cst.shape[0]
    p = cfg.plant
    yaw, u, v, r = state[:, S.YAW], state[:, S.U], state[:, S.V], state[:, S.R]
    roll, pitch = state[:, S.ROLL], state[:, S.PITCH]
    n_f = state[:, S.NORMAL_FORCE]
    g_x, _, _ = gravity_in_body(roll, pitch, yaw, measured_weight(n_f, roll, pitch, p.weight))
    theta, info, surge_f, yaw_f, informed = _estimate(cst, u, r, n_f, cfg, dt)
    mu_hat = theta[:, 0]
    if cfg.adaptive:  # what the data identifies of s (agents.estimator.gated_estimate)
        mu_hat = gated_estimate(mu_hat, info, cfg.estimator)
    primed = cst[:, PRIMED] > 0.5
    raw_accel = np.where(primed, (u - cst[:, U_PREV]) / dt, 0.0)
    accel = cst[:, ACCEL] + dt / (cfg.accel_filter_tau + dt) * (raw_accel - cst[:, ACCEL])
    heading_error = wrap_angle(np.broadcast_to(heading_cmd, (n,)) - yaw)
    speed_error = np.broadcast_to(speed_cmd, (n,)) - u
    gains = scheduled_gains(mu_hat, cfg, informed)
    mu_ff = np.where(informed, mu_hat, cfg.estimator.initial)
    drag_scale = np.where(informed, theta[:, 1], 1.0) if cfg.adaptive else 1.0
    ff = feedforward(mu_ff, n_f, g_x, np.broadcast_to(speed_cmd, (n,)), gains, cfg,
                     drag_scale)
    integrals, surge, moment = control_law(
        cst[:, [I_HEADING, I_SPEED]], heading_error, r, speed_error, accel, gains, cfg, dt, ff
    )
    new = np.empty_like(cst)
    new[:, I_HEADING], new[:, I_SPEED] = integrals[:, 0], integrals[:, 1]
    new[:, THETA], new[:, INFO] = theta, info
    new[:, U_PREV], new[:, R_PREV], new[:, ACCEL] = u, r, accel
    new[:, DRIVE_U] = surge + g_x + p.mass * v * r
    new[:, DRIVE_R] = moment
    new[:, SURGE_F], new[:, YAW_F] = surge_f, yaw_f
    new[:, PRIMED], new[:, INFORMED] = 1.0, informed
    return new, allocate_tracks(surge, moment, cfg.plant.track_gauge)
