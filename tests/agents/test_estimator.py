"""The friction-multiplier estimator: RLS algebra by hand, then convergence on the real dynamics."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from agents.controller import MU_HAT, ControllerConfig, PlantModel, control_step, init_controller
from agents.design_model import plane_fields
from agents.estimator import (
    EstimatorConfig,
    axis_values,
    filter_axis,
    friction_confidence,
    friction_variance,
    gated_estimate,
    lumped_resistance,
    prior_information,
    rls3_update,
    sliding,
    surge_regression,
    update_estimate,
)
from world import state as S
from world.dynamics import step
from world.fields import Fields, build_field, flat_spec, random_terrain_spec
from world.vehicle import VehicleParams

VEHICLE = VehicleParams()
GAINS = np.array([180.0, 100.0, 25.0, 26.0, 23.0, 0.02, 1.0, 1.0])


def _config(**kw) -> ControllerConfig:
    return ControllerConfig(fixed_gains=GAINS, plant=PlantModel.from_vehicle(VEHICLE),
                            adaptive=True, **kw)


def _prior(n=1):
    return np.tile([1.0, 1.0, 1.0], (n, 1)), prior_information(EstimatorConfig(), n)


def test_least_squares_recovers_three_parameters_from_noise_free_data():
    rng = np.random.default_rng(0)
    theta = np.ones((1, 3))
    info = prior_information(EstimatorConfig(p0=1e6, drag_p0=1e6, mass_p0=1e6), 1)
    for _ in range(30):
        phi = rng.uniform(-3, 3, (1, 3))
        y = phi @ np.array([0.7, 1.3, 0.9])
        theta, info = rls3_update(theta, info, y, phi, np.array([True]), forgetting=1.0)
    # the estimate is (R0 theta0 + sum phi y) / (R0 + sum phi phi^T): with a negligible prior
    # R0 = 1e-6 I, the batch least-squares solution, i.e. the truth
    np.testing.assert_allclose(theta[0], [0.7, 1.3, 0.9], rtol=1e-4)


def test_least_squares_holds_inactive_rows():
    theta, info = _prior(2)
    new, new_info = rls3_update(theta, info, np.array([9.0, 9.0]), np.ones((2, 3)),
                                np.array([False, True]), forgetting=0.9)
    assert new[0].tolist() == theta[0].tolist() and new_info[0].tolist() == info[0].tolist()
    assert new[1].tolist() != theta[1].tolist()


def test_directional_forgetting_keeps_what_the_data_does_not_excite():
    """Cruising at one speed excites one direction only: the estimate must not drift along
    the others, however long it lasts (exponential forgetting would let it)."""
    theta, info = _prior()
    rng = np.random.default_rng(1)
    for _ in range(300):  # rich data first: s = 0.6, k = 1.2, q = 1.0
        phi = rng.uniform(-3, 3, (1, 3))
        theta, info = rls3_update(theta, info, phi @ np.array([0.6, 1.2, 1.0]), phi,
                                  np.array([True]), forgetting=0.99)
    before = theta.copy()
    phi = np.array([[2.0, 1.0, 0.0]])
    for _ in range(5000):  # then one direction, consistent data, slightly noisy
        y = phi @ np.array([0.6, 1.2, 1.0]) + rng.normal(0, 0.01, 1)
        theta, info = rls3_update(theta, info, y, phi, np.array([True]), forgetting=0.99)
    np.testing.assert_allclose(theta, before, atol=0.01)
    assert np.all(np.isfinite(info)) and info[0, 0] < 1e5


def _synthetic_surge(s, k, *, mass=3.0, drag=2.0, rolling=10.0, dt=0.01, sub=20):
    """A surge axis integrated with RK4 on a 20x finer step (not the world's integrator),
    sampled every dt: speeds float[T + 1] and the force held over each sample step."""
    def accel(u, f):
        return (f - s * rolling - k * drag * u * abs(u)) / mass
    u, us, fs = 0.5, [0.5], []
    h = dt / sub
    for i in range(400):
        f = 30.0 + 20.0 * np.sin(1.3 * i * dt)
        for _ in range(sub):
            a1 = accel(u, f)
            a2 = accel(u + 0.5 * h * a1, f)
            a3 = accel(u + 0.5 * h * a2, f)
            a4 = accel(u + h * a3, f)
            u += h * (a1 + 2 * a2 + 2 * a3 + a4) / 6
        us.append(u)
        fs.append(f)
    return np.array(us), np.array(fs)


def test_filtered_regression_needs_no_knowledge_of_the_integrator():
    """The continuous-time balance, filtered, recovers s and the drag scale from a plant
    integrated by RK4 on a finer step (within the discretization of the regressors)."""
    us, fs = _synthetic_surge(0.8, 1.3)
    theta, _ = _estimate_cruise(us, fs, np.full(us.size, 100.0),
                                EstimatorConfig(forgetting=1.0, surge_noise=1.0))
    assert abs(theta[0, 0] - 0.8) < 0.01 and abs(theta[0, 1] - 1.3) < 0.03
    assert abs(theta[0, 2] - 1.0) < 0.02


def test_filters_reset_while_the_axis_sticks():
    filters = np.ones((2, 4))
    values = np.full((2, 4), 3.0)
    out = filter_axis(filters, values, np.array([True, False]), 0.5)
    assert out[0].tolist() == [2.0] * 4 and out[1].tolist() == [0.0] * 4
    assert sliding(np.array([0.01, 0.5, -0.5, 0.4]), np.array([0.0, -0.3, -0.3, 0.3]),
                   0.05).tolist() == [False, False, True, True]


def test_estimate_is_clipped_to_the_known_bounds():
    cfg = EstimatorConfig()
    theta, p = _prior()
    for _ in range(20):
        reg = (np.array([30.0]), np.array([[10.0, 0.0, 0.0]]), np.array([True]))  # s = 3
        theta, p = update_estimate(theta, p, [reg, reg], cfg)
    assert theta[0, 0] == 1.5
    assert theta[0, 1:] == pytest.approx([1.0, 1.0], abs=1e-12)  # unexcited: kept


def _drive(fields, n_steps, *, speed=1.0, heading=lambda t: 0.3 * np.sin(t), cfg=None):
    cfg = cfg or _config()
    state = S.make_state(x=100.0, y=150.0, yaw=0.0, fields=fields)
    cst = init_controller(1, cfg)
    mu = np.empty(n_steps)
    for i in range(n_steps):
        t = i * 0.01
        cst, forces = control_step(cst, state, heading(t), speed(t) if callable(speed) else speed,
                                   cfg, 0.01)
        state = step(state, forces, fields, VEHICLE, 0.01)
        mu[i] = cst[0, MU_HAT]
    return mu


@pytest.mark.parametrize("friction", [0.5, 0.8, 1.3, 1.5])
def test_estimate_converges_on_uniform_flat_ground(friction):
    """Stated tolerance: |mu_hat - s| <= 0.01 within 1 s of starting from rest, and after."""
    mu = _drive(plane_fields(friction, 0.0), 300)
    assert np.all(np.abs(mu[100:] - friction) <= 0.01)


def test_estimate_converges_uphill_on_a_30_degree_plane():
    mu = _drive(plane_fields(0.7, np.deg2rad(30.0)), 300)
    assert np.all(np.abs(mu[150:] - 0.7) <= 0.01)


def test_estimate_converges_on_curved_terrain_with_uniform_friction():
    """Curvature changes N_f; the estimator reads the vehicle's own measured normal load."""
    fields = Fields(terrain=build_field(random_terrain_spec(3)),
                    friction=build_field(flat_spec(value=1.2)))
    mu = _drive(fields, 400)
    assert np.all(np.abs(mu[200:] - 1.2) <= 0.02)


def test_estimate_is_held_at_rest_and_after_stopping():
    fields = plane_fields(0.6, 0.0)
    at_rest = _drive(fields, 100, speed=0.0, heading=lambda t: 0.0)
    assert np.all(at_rest == 1.0)  # never informative: stays at the mid-bound prior
    mu = _drive(fields, 600, speed=lambda t: 1.0 if t < 3.0 else 0.0, heading=lambda t: 0.0)
    # a start-up and a straight cruise: within 0.02 (measured 0.016; the prior, variance 1/12,
    # still weighs where only the start-up separated friction from drag)
    assert abs(mu[290] - 0.6) <= 0.02
    assert np.all(np.abs(mu[450:] - mu[450]) == 0.0)  # stopped: held exactly
    assert abs(mu[-1] - 0.6) <= 0.02


MISMATCHED = {
    "heavier, draggier, wider": dataclasses.replace(VEHICLE, weight_lb=110.0,
                                                    drag_coefficient=1.3, track_gauge_ft=1.68),
    "lighter, sleeker, narrower": dataclasses.replace(VEHICLE, weight_lb=90.0,
                                                      drag_coefficient=0.7,
                                                      track_gauge_ft=1.52),
}


def _estimates(vehicle, friction, slope_deg, noise=None):
    from agents import design_model as dm

    fields = plane_fields(friction, np.deg2rad(slope_deg))
    _, _, ctrl = dm.run_closed_loop(
        [(_config(), 1)], fields, vehicle, lambda t: 0.3 * np.sin(0.7 * t),
        lambda t: 1.0 + 0.5 * np.sin(0.3 * t), duration=12.0, dt=0.01, noise=noise)
    return ctrl[500:, 0, MU_HAT]


@pytest.mark.parametrize("name", sorted(MISMATCHED))
@pytest.mark.parametrize("friction, slope", [(0.55, 25.0), (1.45, 0.0)])
def test_estimate_bias_under_a_mismatched_plant_is_within_5_percent(name, friction, slope):
    """The mismatched plants: mass +-10 %, drag +-30 %, gauge +-5 % against the controller's
    model, with sensor noise on speed (0.02 ft/s) and yaw rate (0.01 rad/s); measured bias is
    below 1 %."""
    mu = _estimates(MISMATCHED[name], friction, slope, noise=(0.02, 0.01, 3))
    assert abs(mu.mean() / friction - 1.0) <= 0.05
    assert mu.std() / friction <= 0.03


def test_gated_estimate_keeps_the_fixed_design_until_the_data_identifies_s():
    """The confidence gate (off in the shipped design: ``confidence: 0``) when it is set."""
    cfg = EstimatorConfig(confidence=3.0)
    prior = prior_information(cfg, 2)
    np.testing.assert_allclose(friction_variance(prior), cfg.p0)
    mu = np.array([1.3, 0.7])
    # at the prior (sd 0.29) a 0.3 departure is inside the 3-sd dead zone: almost nothing
    assert np.all(np.abs(gated_estimate(mu, prior, cfg) - 1.0) < 0.03)
    # a cruise at 2 ft/s excites friction and drag together: s stays uncertain
    theta = np.tile([1.0, 1.0, 1.0], (2, 1))
    cruise = np.array([[10.0, 8.0, 0.0]] * 2)
    info = prior
    for _ in range(200):
        _, info = rls3_update(theta, info, np.zeros(2), cruise, np.ones(2, bool),
                              forgetting=1.0)
    assert friction_variance(info)[0] > 0.1 * cfg.p0
    # speed changes separate them: then the estimate is used (less a small width)
    for u in np.tile(np.linspace(0.2, 2.0, 100), 20):
        phi = np.array([[10.0, 2.0 * u * u, 0.0]] * 2)
        _, info = rls3_update(theta, info, np.zeros(2), phi, np.ones(2, bool), forgetting=1.0)
    assert friction_variance(info)[0] < 1e-3 * cfg.p0
    np.testing.assert_allclose(gated_estimate(mu, info, cfg), mu, atol=0.02)
    off = dataclasses.replace(cfg, confidence=0.0)
    np.testing.assert_array_equal(gated_estimate(mu, prior, off), mu)


# --- what the data identifies: the lumped resistance always, the friction with excitation ----

def _synthetic_cruise(s, k, *, load, accel, steps=1500, dt=0.01, sub=20, mass=3.0, drag=2.0,
                      mu_x0=0.1, u0=1.2):
    """A surge axis (RK4 on a 20x finer step) whose drive holds it near ``u0``: the true
    resistance at the current speed plus ``mass accel(t)``, held over each sample step, with
    the normal load ``load(t)`` (lb).  Returns speeds float[T + 1], drives float[T], loads
    float[T]."""
    u, us, fs, ns = u0, [u0], [], []
    h = dt / sub
    for i in range(steps):
        t = i * dt
        n_f = load(t)
        f = s * mu_x0 * n_f + k * drag * u * abs(u) + mass * accel(t)

        def a(v, f=f, n_f=n_f):
            return (f - s * mu_x0 * n_f - k * drag * v * abs(v)) / mass
        for _ in range(sub):
            a1 = a(u)
            a2 = a(u + 0.5 * h * a1)
            a3 = a(u + 0.5 * h * a2)
            a4 = a(u + h * a3)
            u += h * (a1 + 2 * a2 + 2 * a3 + a4) / 6
        us.append(u)
        fs.append(f)
        ns.append(n_f)
    return np.array(us), np.array(fs), np.array(ns)


def _estimate_cruise(us, fs, ns, cfg=None, dt=0.01):
    """(theta, info) after feeding the cruise to the surge balance's estimator."""
    cfg = cfg or EstimatorConfig()
    alpha = dt / (cfg.filter_tau + dt)
    filters = np.zeros((1, 4))
    theta, info = np.ones((1, 3)), prior_information(cfg, 1)
    for i in range(1, us.size):
        u, prev = us[i:i + 1], us[i - 1:i]
        active = sliding(u, prev, cfg.min_speed)
        values = axis_values(fs[i - 1:i], u, prev, ns[i - 1:i], coefficient=0.1, drag=2.0,
                             dt=dt)
        filters = filter_axis(filters, values, active, alpha)
        y, phi = surge_regression(filters, mass=3.0, noise=cfg.surge_noise)
        theta, info = update_estimate(theta, info, [(y, phi, active)], cfg)
    return theta, info


@pytest.mark.parametrize("friction", [0.55, 1.45])
@pytest.mark.parametrize("excitation", ["terrain load", "speed changes"])
def test_friction_is_identified_with_excitation_and_confidence_says_so(friction, excitation):
    """Friction scales with the normal load, hull drag with u^2: a load that varies (the
    terrain's slope) or a speed that changes separates them, and the confidence rises."""
    if excitation == "terrain load":
        kw = dict(load=lambda t: 100.0 * (1.0 + 0.15 * np.sin(0.8 * t)), accel=lambda t: 0.0)
    else:
        kw = dict(load=lambda t: 100.0, accel=lambda t: 0.4 * np.cos(0.8 * t))
    us, fs, ns = _synthetic_cruise(friction, 1.2, **kw)
    theta, info = _estimate_cruise(us, fs, ns)
    assert abs(theta[0, 0] - friction) < 0.02
    assert abs(theta[0, 1] - 1.2) < 0.1
    assert friction_confidence(info, EstimatorConfig())[0] > 0.98
    assert np.sqrt(friction_variance(info))[0] < 0.035


@pytest.mark.parametrize("friction", [0.55, 1.45])
def test_a_cruise_without_excitation_pins_the_lumped_resistance_not_the_friction(friction):
    """At one speed (2 ft/s: drag 8 lb beside 5-15 lb of rolling resistance) on a constant load
    only the sum (rolling resistance + hull drag) is
    identifiable: it is estimated to 0.5 % with a standard deviation below 1 %, while the friction
    is left near the prior's share of the error and its confidence stays low."""
    us, fs, ns = _synthetic_cruise(friction, 1.2, load=lambda t: 100.0, accel=lambda t: 0.0,
                                   u0=2.0)
    theta, info = _estimate_cruise(us, fs, ns)
    true = friction * 0.1 * 100.0 + 1.2 * 2.0 * us[-1] ** 2
    r, sd = lumped_resistance(theta, info, np.array([us[-1]]), np.array([100.0]), mu_x0=0.1,
                              surge_drag=2.0)
    assert abs(r[0] / true - 1.0) < 0.005 and sd[0] < 0.01 * true
    assert abs(theta[0, 0] - friction) > 0.05  # the split is not identified ...
    assert friction_confidence(info, EstimatorConfig())[0] < 0.6  # ... and it says so
    assert np.sqrt(friction_variance(info))[0] > 0.15
    # the prior's confidence is 0
    assert friction_confidence(prior_information(EstimatorConfig(), 1), EstimatorConfig())[0] \
        == pytest.approx(0.0, abs=1e-12)
