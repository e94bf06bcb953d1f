"""The controller on the real dynamics in cases the tuner never designs for.

Two measurements, fixed PID against PID + ANNFL (docs/controller.md quotes both):

* the validation suite: :data:`agents.scenarios.VALIDATION` on the nominal vehicle and on two
  vehicles that differ from the controller's model (:data:`PLANTS`), compared by the IAE ratio
  adaptive / fixed of each loop whose command changes (:func:`case_ratio`);
* the formation's command pattern: a new heading and speed every 1 s guidance period, the
  errors at the end of each period (what the guidance sees, :func:`pattern_errors`).

benchmarks/bench_controller.py and benchmarks/bench_controller_tracking.py print their tables;
tests/agents/test_controller.py asserts bounds on the same runs.  Every function is pure (the
noise and the commands come from fixed seeds).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from agents import design_model as dm
from agents.controller import DRAG_HAT, MU_HAT, ControllerConfig
from agents.scenarios import VALIDATION, command_histories
from world import state as S
from world.geometry import wrap_angle
from world.vehicle import VehicleParams

#: White sensor noise of the mismatched plants, 1 sigma: surge speed ft/s, yaw rate rad/s.
NOISE = (0.02, 0.01)
#: The vehicle the controller's model describes.
NOMINAL = VehicleParams()
#: name -> (vehicle, sensor noise or None).  ``heavy`` and ``light``: weight and mass +-10 %,
#: hull drag +-30 %, track gauge +-5 % from :data:`NOMINAL`, with :data:`NOISE`.
PLANTS = {
    "nominal": (NOMINAL, None),
    "heavy": (dataclasses.replace(NOMINAL, weight_lb=110.0, drag_coefficient=1.3,
                                  track_gauge_ft=1.6 * 1.05), NOISE),
    "light": (dataclasses.replace(NOMINAL, weight_lb=90.0, drag_coefficient=0.7,
                                  track_gauge_ft=1.6 * 0.95), NOISE),
}
#: Warm-up, duration and step of the validation runs.
TEST = dm.DesignTest()


def validation_run(fixed, adaptive, vehicle, friction, slope, noise):
    """Every validation scenario under both configs on a plane of ``slope`` rad with uniform
    ``friction``; ``noise`` as in :func:`agents.design_model.run_closed_loop`.

    Returns metrics float[2, F, 4] (fixed, adaptive; :data:`agents.design_model.METRIC_NAMES`)
    and the adaptive rows' estimate over the last 4 s: ``{"mu": s_hat, "drag": k_hat, "u":
    surge speed}``, float[T, F] each.
    """
    fields = dm.plane_fields(friction, slope)
    nf = len(VALIDATION)
    steps = int(round((TEST.warmup + TEST.duration) / TEST.dt))
    t = np.arange(steps) * TEST.dt
    psi_c, u_c = command_histories(VALIDATION, t, TEST.warmup)
    _, st, ctrl = dm.run_closed_loop(
        [(fixed, nf), (adaptive, nf)], fields, vehicle,
        lambda tt: np.tile(psi_c[:, int(round(tt / TEST.dt))], 2),
        lambda tt: np.tile(u_c[:, int(round(tt / TEST.dt))], 2),
        duration=TEST.warmup + TEST.duration, dt=TEST.dt, noise=noise)
    after = t >= TEST.warmup - 1e-9
    heading = st[after, :, S.YAW].T.reshape(2, nf, -1)
    speed = st[after, :, S.U].T.reshape(2, nf, -1)
    m = dm.scenario_metrics(heading, speed, psi_c[:, after], u_c[:, after], VALIDATION, TEST.dt)
    est = {"mu": ctrl[-400:, nf:, MU_HAT], "drag": ctrl[-400:, nf:, DRAG_HAT],
           "u": st[-400:, nf:, S.U]}
    return m, est


def case_ratio(m: np.ndarray, relevant: np.ndarray) -> np.ndarray:
    """float[F]: the worst adaptive / fixed IAE ratio over each scenario's relevant loops
    (``m`` from :func:`validation_run`, ``relevant`` from
    :func:`agents.design_model.relevant_metrics`)."""
    ratio = m[1][:, [0, 2]] / np.maximum(m[0][:, [0, 2]], 1e-12)
    return np.where(relevant[:, [0, 2]], ratio, 0.0).max(axis=1)


def pattern_errors(cfg: ControllerConfig, friction: float):
    """The formation's command pattern on flat ground, nominal vehicle, uniform ``friction``: a
    new heading (a random walk of steps up to 30 deg) and speed (0.5-2 ft/s) every 1 s for
    20 s.  Returns (heading RMS deg, heading max deg, speed RMS ft/s) at the end of each 1 s
    period."""
    rng = np.random.default_rng(11)
    heading = np.cumsum(rng.uniform(-np.pi / 6, np.pi / 6, 20))
    speed = rng.uniform(0.5, 2.0, 20)
    _, st, _ = dm.run_closed_loop([(cfg, 1)], dm.plane_fields(friction, 0.0), NOMINAL,
                                  lambda t: heading[int(t)], lambda t: speed[int(t)],
                                  duration=20.0, dt=0.01)
    ends = np.arange(99, 2000, 100)  # last control step of each period
    e_h = np.rad2deg(st[ends, 0, S.YAW] - heading)
    e_u = st[ends, 0, S.U] - speed
    return np.sqrt(np.mean(e_h ** 2)), np.abs(e_h).max(), np.sqrt(np.mean(e_u ** 2))


# --- the held-out suite: several controllers side by side on the same cases -----------------

#: Friction multipliers and slopes (deg) of the held-out suite: none is on the tuner's grid.
HELD_OUT_FRICTIONS = (0.55, 0.8, 1.2, 1.45)
HELD_OUT_SLOPES_DEG = (0.0, 25.0)
#: name -> (vehicle, sensor noise or None): the nominal vehicle with exact sensors, with
#: :data:`NOISE`, and two mismatched ones (weight and mass +-10 %, hull drag +-20 %, track gauge
#: +-5 %) with :data:`NOISE`; the controllers keep their nominal model.
MISMATCH = {
    "nominal": (NOMINAL, None),
    "noise": (NOMINAL, NOISE),
    "heavy": (dataclasses.replace(NOMINAL, weight_lb=110.0, drag_coefficient=1.2,
                                  track_gauge_ft=1.6 * 1.05), NOISE),
    "light": (dataclasses.replace(NOMINAL, weight_lb=90.0, drag_coefficient=0.8,
                                  track_gauge_ft=1.6 * 0.95), NOISE),
}
#: Seeds of the random terrain and friction fields of :func:`field_run` (the paper mission
#: uses 1-20).
FIELD_SEEDS = (101, 102, 103)


@dataclass(frozen=True)
class Controller:
    """One controller to run: its functions, configuration, the column of its friction
    estimate in its state (any version's ``init_controller`` / ``control_step``) and, where
    its control law uses something else, a function of its state giving that (float[N])."""

    name: str
    init: Callable
    step: Callable
    cfg: object
    mu_column: int = MU_HAT
    used_estimate: Callable | None = None

    def estimates(self, cst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(the estimate, the estimate the control law uses), float[N] each."""
        mu = cst[:, self.mu_column]
        return mu, mu if self.used_estimate is None else self.used_estimate(cst)


def current_controllers(cfg: ControllerConfig) -> list[Controller]:
    """The current code's fixed and adaptive controllers of ``cfg``."""
    from agents.controller import control_step, init_controller, used_estimate

    out = []
    for name, mode in (("fixed", False), ("adaptive", True)):
        c = cfg.with_mode(mode)
        out.append(Controller(name, init_controller, control_step, c,
                              used_estimate=lambda cst, c=c: used_estimate(cst, c)))
    return out


def run_controllers(controllers, counts, fields, vehicle, heading_cmd, speed_cmd, *,
                    duration, dt, noise=None, x0=100.0, y0=150.0):
    """Drive ``counts[g]`` vehicles under each controller side by side on the real dynamics.

    As :func:`agents.design_model.run_closed_loop` (same noise model, all vehicles from rest at
    (x0, y0) heading +X), but every group may be another version's controller.  Returns
    ``(states float[T, n, W], (estimates, used) float[T, n] each)``: the state after each step,
    each vehicle's friction estimate and the estimate its control law uses.
    """
    from world.dynamics import step

    bounds = np.cumsum([0, *counts])
    n = int(bounds[-1])
    state = S.make_state(x=np.full(n, x0), y=np.full(n, y0), yaw=0.0, fields=fields,
                         weight_lb=vehicle.weight_lb)
    csts = [c.init(k, c.cfg) for c, k in zip(controllers, counts, strict=True)]
    steps = int(round(duration / dt))
    states, mu, used = (np.empty((steps, n, state.shape[1])), np.empty((steps, n)),
                        np.empty((steps, n)))
    draws = dm.sensor_noise(noise, steps)
    for i in range(steps):
        t = i * dt
        seen = dm.sensed(state, draws, i)
        h_cmd = np.broadcast_to(heading_cmd(t), (n,))
        u_cmd = np.broadcast_to(speed_cmd(t), (n,))
        forces = np.empty((n, 2))
        for g, c in enumerate(controllers):
            lo, hi = bounds[g], bounds[g + 1]
            csts[g], forces[lo:hi] = c.step(csts[g], seen[lo:hi], h_cmd[lo:hi],
                                            u_cmd[lo:hi], c.cfg, dt)
            mu[i, lo:hi], used[i, lo:hi] = c.estimates(csts[g])
        state = step(state, forces, fields, vehicle, dt)
        states[i] = state
    return states, (mu, used)


def held_out_run(controllers, vehicle, friction, slope, noise, scenarios=None):
    """Every held-out scenario under every controller on a plane of ``slope`` rad with uniform
    ``friction``.  Returns float[G, F, 6]: :data:`agents.design_model.METRIC_NAMES` and the
    heading error (rad) and speed error (ft/s) at the end of the run, 6 s after the step."""
    from agents.scenarios import HELD_OUT

    scenarios = HELD_OUT if scenarios is None else scenarios
    nf, ng = len(scenarios), len(controllers)
    steps = int(round((TEST.warmup + TEST.duration) / TEST.dt))
    t = np.arange(steps) * TEST.dt
    psi_c, u_c = command_histories(scenarios, t, TEST.warmup)
    st, _ = run_controllers(
        controllers, [nf] * ng, dm.plane_fields(friction, slope), vehicle,
        lambda tt: np.tile(psi_c[:, int(round(tt / TEST.dt))], ng),
        lambda tt: np.tile(u_c[:, int(round(tt / TEST.dt))], ng),
        duration=TEST.warmup + TEST.duration, dt=TEST.dt, noise=noise)
    after = t >= TEST.warmup - 1e-9
    heading = st[after, :, S.YAW].T.reshape(ng, nf, -1)
    speed = st[after, :, S.U].T.reshape(ng, nf, -1)
    m = dm.scenario_metrics(heading, speed, psi_c[:, after], u_c[:, after], scenarios, TEST.dt)
    final_h = np.abs(wrap_angle(heading[..., -1] - psi_c[:, -1]))
    final_u = np.abs(speed[..., -1] - u_c[:, -1])
    return np.concatenate([m, final_h[..., None], final_u[..., None]], axis=-1)


def field_fields(seed: int):
    """Random terrain (0-30 ft, as the paper mission's) and a random friction field (0.5-1.5)
    drawn from ``seed``."""
    from world.fields import Fields, build_field, random_friction_spec, random_terrain_spec

    return Fields(terrain=build_field(random_terrain_spec(seed)),
                  friction=build_field(random_friction_spec(seed + 1000)))


def field_run(controllers, vehicle, seed: int, noise, *, duration=90.0, dt=0.01):
    """One vehicle per controller driving 90 s at 1.5 ft/s with gentle turns (+-20 deg, a
    30 s period) over :func:`field_fields` of ``seed``.  Returns ``((estimate, used
    estimate) float[T, G] each, true friction under each vehicle float[T, G], heading IAE
    float[G], speed IAE float[G])`` (after a 3 s start from rest)."""
    fields = field_fields(seed)
    ng = len(controllers)
    heading = lambda t: np.deg2rad(20.0) * np.sin(2.0 * np.pi * t / 30.0)  # noqa: E731
    speed = lambda t: 1.5  # noqa: E731
    st, mu = run_controllers(controllers, [1] * ng, fields, vehicle, heading, speed,
                             duration=duration, dt=dt, noise=noise, x0=60.0, y0=150.0)
    true = fields.friction.value(st[:, :, S.X].ravel(), st[:, :, S.Y].ravel())
    true = true.reshape(st.shape[:2])
    t = (np.arange(st.shape[0]) + 1) * dt
    late = t >= 3.0
    e_h = wrap_angle(st[late, :, S.YAW] - heading(t[late])[:, None])
    e_u = st[late, :, S.U] - 1.5
    return mu, true, np.abs(e_h).sum(axis=0) * dt, np.abs(e_u).sum(axis=0) * dt
