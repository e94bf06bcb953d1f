"""The friction-multiplier estimator: RLS algebra by hand, then convergence on the real dynamics."""

from __future__ import annotations

import numpy as np
import pytest

from agents.controller import MU_HAT, ControllerConfig, PlantModel, control_step, init_controller
from agents.design_model import plane_fields
from agents.estimator import EstimatorConfig, friction_regression, rls_update, update_estimate
from world import state as S
from world.dynamics import step
from world.fields import Fields, build_field, flat_spec, random_terrain_spec
from world.vehicle import VehicleParams

VEHICLE = VehicleParams()
GAINS = np.array([180.0, 100.0, 25.0, 26.0, 23.0, 0.02, 1.0, 1.0])


def _config(**kw) -> ControllerConfig:
    return ControllerConfig(fixed_gains=GAINS, plant=PlantModel.from_vehicle(VEHICLE),
                            adaptive=True, **kw)


def test_rls_recovers_a_scalar_exactly_from_noise_free_data():
    theta, p = np.array([1.0]), np.array([1.0])
    for phi in (3.0, -2.0, 5.0, 1.0):
        theta, p = rls_update(theta, p, np.array([0.7 * phi]), np.array([phi]),
                              np.array([True]), forgetting=1.0, p_max=10.0)
    # with P0 = 1 the RLS estimate is (theta0 + sum phi y) / (1 + sum phi^2)
    phis = np.array([3.0, -2.0, 5.0, 1.0])
    expected = (1.0 + 0.7 * (phis ** 2).sum()) / (1.0 + (phis ** 2).sum())
    assert theta[0] == pytest.approx(expected, rel=1e-12)
    assert p[0] == pytest.approx(1.0 / (1.0 + (phis ** 2).sum()), rel=1e-12)


def test_rls_holds_inactive_rows():
    theta, p = rls_update(np.array([1.0, 1.0]), np.array([1.0, 1.0]), np.array([5.0, 5.0]),
                          np.array([2.0, 2.0]), np.array([False, True]), forgetting=0.9,
                          p_max=10.0)
    assert theta[0] == 1.0 and p[0] == 1.0
    assert theta[1] != 1.0


def test_friction_regression_by_hand():
    # m = 2 slug, drag 0.5 lb s^2/ft^2, dt = 0.1 s: u_prev = 1, free 1.2, measured 0.9
    # projected = 0.9 (1 + 0.1 * 0.5 * 1 / 2) = 0.9225; friction = 2 (1.2 - 0.9225) / 0.1 = 5.55 lb
    y, phi, active = friction_regression(
        np.array([1.2]), np.array([0.9]), np.array([1.0]), np.array([80.0]),
        inertia=2.0, drag=0.5, coefficient=0.1, dt=0.1, min_speed=0.05)
    assert y[0] == pytest.approx(5.55, rel=1e-12)
    assert phi[0] == pytest.approx(8.0)  # 0.1 * 80 lb, sign of the free speed
    assert active[0]


def test_friction_regression_is_inactive_when_stuck_or_reversed():
    _, _, active = friction_regression(
        np.array([0.01, 0.5, -0.5]), np.array([0.0, -0.2, -0.4]), np.array([0.0, 0.3, -0.3]),
        np.full(3, 80.0), inertia=2.0, drag=0.0, coefficient=0.1, dt=0.01, min_speed=0.05)
    assert active.tolist() == [False, False, True]


def test_estimate_is_clipped_to_the_known_bounds():
    cfg = EstimatorConfig()
    theta, p = np.array([1.0]), np.array([1.0])
    for _ in range(20):
        reg = (np.array([30.0]), np.array([10.0]), np.array([True]))  # says s = 3
        theta, p = update_estimate(theta, p, reg, reg, cfg)
    assert theta[0] == 1.5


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
    assert abs(mu[290] - 0.6) <= 0.01
    assert np.all(np.abs(mu[450:] - mu[450]) == 0.0)  # stopped: held exactly
    assert abs(mu[-1] - 0.6) <= 0.01
