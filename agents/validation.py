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

import numpy as np

from agents import design_model as dm
from agents.controller import DRAG_HAT, MU_HAT, ControllerConfig
from agents.scenarios import VALIDATION, command_histories
from world import state as S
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
