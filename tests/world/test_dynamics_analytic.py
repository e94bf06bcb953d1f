"""Contact dynamics against numbers derived by hand on planes, flat ground and a trough.

Notation: W weight (lb), m = W/g mass, alpha slope angle (tan alpha = dz/dx), s friction
multiplier, mu_x0 / mu_y0 / mu_phi0 nominal coefficients, c_u = rho C_d B h / 2 surge drag,
c_r yaw drag, b track gauge, arm = L/4 turning-friction arm.

Every test of a step runs on both kernels (``step``: the numpy reference and the compiled
twin, ``agents.kernels.step_functions``).
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as hs

from agents.kernels import step_functions
from world import state as S
from world.dynamics import coulomb_projection
from world.fields import Fields, FieldSpec, build_field, flat_spec, plane_spec
from world.vehicle import VehicleParams

P = VehicleParams()
NO_DRAG = dataclasses.replace(P, drag_coefficient=0.0)
DT = 0.01


@pytest.fixture
def step(kernel):
    """``world.dynamics.step`` of the kernel under test."""
    return step_functions(kernel)[1]


def plane_world(slope_x=0.0, slope_y=0.0, s=1.0):
    return Fields(build_field(plane_spec(slope_x=slope_x, slope_y=slope_y)),
                  build_field(flat_spec(value=s)))


def run(step, state, forces, fields, params, seconds, dt=DT):
    """Step ``seconds`` with constant forces (by ``step``); returns the final state and the
    history of states."""
    forces = np.broadcast_to(np.asarray(forces, dtype=float), (state.shape[0], 2))
    history = []
    for _ in range(round(seconds / dt)):
        state = step(state, forces, fields, params, dt)
        history.append(state.copy())
    return state, np.array(history)


def slope_terms(tan_alpha):
    alpha = math.atan(tan_alpha)
    return P.weight_lb * math.sin(alpha), P.weight_lb * math.cos(alpha)


def test_uphill_drive_reaches_the_force_balance_speed(step):
    tan_a, s, f = 0.2, 0.8, 40.0
    w_sin, w_cos = slope_terms(tan_a)
    u_ss = math.sqrt((2 * f - w_sin - P.mu_x0 * s * w_cos) / P.surge_drag_lb_s2_ft2)  # 5.14
    fields = plane_world(slope_x=tan_a, s=s)
    st0 = S.make_state(x=50.0, y=150.0, yaw=0.0, fields=fields)
    st, hist = run(step, st0, [f, f], fields, P, 20.0)
    assert math.isclose(st[0, S.U], u_ss, rel_tol=1e-9)
    assert math.isclose(st[0, S.NORMAL_FORCE], w_cos, rel_tol=1e-12)
    assert math.isclose(st[0, S.PITCH], -math.atan(tan_a), rel_tol=1e-12)
    assert st[0, S.V] == 0.0 and st[0, S.R] == 0.0 and st[0, S.YAW] == 0.0
    assert math.isclose(st[0, S.Y], 150.0, abs_tol=1e-12)
    dx = hist[-1, 0, S.X] - hist[-2, 0, S.X]  # ground speed along X = u cos(alpha)
    assert math.isclose(dx / DT, u_ss * math.cos(math.atan(tan_a)), rel_tol=1e-9)


@pytest.mark.parametrize("s", [1.0, 0.6])
def test_holding_force_band_on_a_slope(s, step):
    tan_a = 0.3
    w_sin, w_cos = slope_terms(tan_a)
    f_lo = (w_sin - P.mu_x0 * s * w_cos) / 2  # per track: least force that holds
    f_hi = (w_sin + P.mu_x0 * s * w_cos) / 2  # per track: most force that still holds
    fields = plane_world(slope_x=tan_a, s=s)
    forces = np.array([1.001 * f_lo, 0.5 * (f_lo + f_hi), 0.999 * f_hi, 0.9 * f_lo, 1.1 * f_hi])
    st0 = S.make_state(x=np.full(5, 250.0), y=150.0, yaw=0.0, fields=fields)
    st, hist = run(step, st0, np.repeat(forces[:, None], 2, axis=1), fields, P, 30.0)
    assert (hist[:, :3, S.U] == 0.0).all() and (st[:3, S.X] == 250.0).all()
    # Outside the band: drag-limited slide back / climb (tanh approach, tau < 2 s).
    c_u = P.surge_drag_lb_s2_ft2
    assert math.isclose(st[3, S.U], -math.sqrt(2 * (f_lo - forces[3]) / c_u), rel_tol=1e-9)
    assert math.isclose(st[4, S.U], math.sqrt(2 * (forces[4] - f_hi) / c_u), rel_tol=1e-9)


def test_zero_force_slides_down_a_steep_slope_and_rests_on_a_gentle_one(step):
    steep, gentle = 0.15, 0.09  # tan(alpha) either side of mu_x0 s = 0.1
    fields = plane_world(slope_x=steep)
    st0 = S.make_state(x=250.0, y=150.0, yaw=0.0, fields=fields)
    st = step(st0, np.zeros((1, 2)), fields, P, DT)
    w_sin, w_cos = slope_terms(steep)
    assert math.isclose(st[0, S.U], -DT * (w_sin - P.mu_x0 * w_cos) / P.mass_slug,
                        rel_tol=1e-12)
    st, _ = run(step, st0, [0.0, 0.0], fields, P, 5.0)
    assert st[0, S.U] < -1.0 and st[0, S.X] < 245.0
    fields = plane_world(slope_x=gentle)
    st0 = S.make_state(x=250.0, y=150.0, yaw=0.0, fields=fields)
    st, hist = run(step, st0, [0.0, 0.0], fields, P, 30.0)
    assert (hist[:, 0, S.U] == 0.0).all() and np.array_equal(st[:, :S.Z + 1], st0[:, :S.Z + 1])


@pytest.mark.parametrize(("tan_a", "s", "slides"), [(0.55, 1.0, False), (0.65, 1.0, True),
                                                    (0.55, 0.5, True)])
def test_sideways_on_a_slope_holds_below_mu_y(tan_a, s, slides, step):
    # Facing +Y across a slope rising along +X: gravity acts along e2 (downhill, -X).
    fields = plane_world(slope_x=tan_a, s=s)
    st0 = S.make_state(x=250.0, y=150.0, yaw=math.pi / 2, fields=fields)
    st = step(st0, np.zeros((1, 2)), fields, P, DT)
    w_sin, w_cos = slope_terms(tan_a)
    want_v = max(0.0, DT * (w_sin - P.mu_y0 * s * w_cos) / P.mass_slug)
    assert st[0, S.U] == 0.0
    assert math.isclose(st[0, S.V], want_v, rel_tol=1e-12, abs_tol=0.0)
    st, _ = run(step, st0, [0.0, 0.0], fields, P, 2.0)
    assert (st[0, S.X] < 249.0) == slides and (st[0, S.X] == 250.0) == (not slides)


def test_flat_straight_drive_terminal_speed_and_track(step):
    s, f, yaw = 1.2, 30.0, 0.3
    fields = plane_world(s=s)
    st0 = S.make_state(x=100.0, y=100.0, yaw=yaw, fields=fields)
    st, _ = run(step, st0, [f, f], fields, P, 15.0)
    u_ss = math.sqrt((2 * f - P.mu_x0 * s * P.weight_lb) / P.surge_drag_lb_s2_ft2)  # 4.91
    assert math.isclose(st[0, S.U], u_ss, rel_tol=1e-9)
    assert math.isclose(st[0, S.Y] - 100.0, math.tan(yaw) * (st[0, S.X] - 100.0), rel_tol=1e-12)
    assert st[0, S.NORMAL_FORCE] == P.weight_lb


def test_turn_in_place_at_the_friction_limited_rate(step):
    fields = plane_world(s=1.0)
    m_fric = P.mu_phi0 * 1.0 * P.weight_lb * P.turn_arm_ft  # 28.75 lb ft
    st0 = S.make_state(x=250.0, y=150.0, yaw=0.0, fields=fields)
    f = 0.95 * m_fric / P.track_gauge_ft  # below breakaway: no turn at all
    st, hist = run(step, st0, [-f, f], fields, P, 5.0)
    assert (hist[:, 0, S.R] == 0.0).all() and st[0, S.YAW] == 0.0
    f = 40.0  # b f = 64 lb ft > 28.75: steady rate where drag takes the excess moment
    st, _ = run(step, st0, [-f, f], fields, P, 10.0)
    r_ss = math.sqrt((P.track_gauge_ft * f - m_fric) / P.yaw_drag_lb_ft_s2)  # 3.59 rad/s
    assert math.isclose(st[0, S.R], r_ss, rel_tol=1e-9)
    assert st[0, S.U] == 0.0 and st[0, S.V] == 0.0
    assert (st[0, S.X], st[0, S.Y]) == (250.0, 150.0)
    # Without drag, r grows at (b f - M_fric) / I_z; semi-implicit Euler sums it exactly.
    n = 300
    st, _ = run(step, st0, [-f, f], fields, NO_DRAG, n * DT)
    accel = (P.track_gauge_ft * f - m_fric) / P.iz_slug_ft2
    assert math.isclose(st[0, S.R], n * DT * accel, rel_tol=1e-12)
    assert math.isclose(st[0, S.YAW], DT * DT * accel * n * (n + 1) / 2, rel_tol=1e-12)


def test_low_friction_patch_turns_where_nominal_ground_holds(step):
    f = 17.0  # b f = 27.2 lb ft: below 28.75 at s = 1, above 17.25 at s = 0.6
    for s, turns in ((1.0, False), (0.6, True)):
        fields = plane_world(s=s)
        st0 = S.make_state(x=250.0, y=150.0, yaw=0.0, fields=fields)
        st, _ = run(step, st0, [-f, f], fields, P, 1.0)
        assert (st[0, S.R] > 0.0) == turns


def test_no_sign_chattering_when_coasting_to_a_stop(step):
    u0, s = 2.0, 1.0
    fields = plane_world(s=s)
    st0 = S.make_state(x=100.0, y=150.0, yaw=0.0, u=u0, r=1.0, fields=fields)
    st, hist = run(step, st0, [0.0, 0.0], fields, NO_DRAG, 10.0)
    u, r = hist[:, 0, S.U], hist[:, 0, S.R]
    for q in (u, r):
        assert np.count_nonzero(np.diff(np.sign(q)) != 0) == 1  # positive -> 0, once
        assert (q >= 0.0).all() and (q[-200:] == 0.0).all()
    decel = P.mu_x0 * s * P.gravity_ft_s2  # Coulomb deceleration, ft/s^2
    n_stop = int(np.argmax(u == 0.0)) + 1  # steps taken to stop
    assert n_stop == math.ceil(u0 / (decel * DT) - 1e-9)
    # Stopping distance u0^2 / (2 a), to within one step's travel.
    assert abs((st[0, S.X] - 100.0) - u0**2 / (2 * decel)) < u0 * DT
    # Dithering forces below breakaway never move a vehicle at rest.
    rng = np.random.default_rng(0)
    st = S.make_state(x=100.0, y=150.0, yaw=0.0, fields=fields)
    limit = P.mu_x0 * s * P.weight_lb / 2
    flips = 0
    for _ in range(500):
        f = rng.uniform(-0.99, 0.99) * limit
        st = step(st, np.array([[f, f]]), fields, P, DT)
        flips += st[0, S.U] != 0.0
    assert flips == 0 and st[0, S.X] == 100.0


def trough(k):
    """z = k (y - 150)^2 / 2 on a 500 x 300 ft field (cubic splines reproduce quadratics)."""
    xs, ys = np.linspace(0, 500, 6), np.linspace(0, 300, 7)
    knots = 0.5 * k * (ys[None, :] - 150.0) ** 2 + 0.0 * xs[:, None]
    spec = FieldSpec(500.0, 300.0, tuple(map(tuple, knots.tolist())), kind="trough")
    return Fields(build_field(spec), build_field(flat_spec(value=1.0)))


def test_normal_force_carries_the_curvature_term(step):
    k, u0 = 0.01, 3.0
    fields = trough(k)
    across = S.make_state(x=250.0, y=150.0, yaw=math.pi / 2, u=u0, fields=fields)
    along = S.make_state(x=250.0, y=150.0, yaw=0.0, u=u0, fields=fields)
    st = step(np.vstack([across, along]), np.zeros((2, 2)), fields, NO_DRAG, DT)
    n_f = P.weight_lb + P.mass_slug * u0**2 * k  # W N_Z + m u^2 kappa at the bottom, N_Z = 1
    assert math.isclose(st[0, S.NORMAL_FORCE], n_f, rel_tol=1e-12)
    assert math.isclose(st[1, S.NORMAL_FORCE], P.weight_lb, rel_tol=1e-12)
    # ... and friction scales with it: u1 = u0 - dt mu_x0 N_f / m.
    assert math.isclose(st[0, S.U], u0 - DT * P.mu_x0 * n_f / P.mass_slug, rel_tol=1e-12)


def test_normal_force_clamps_at_zero_over_a_crest(step):
    k, u0 = -0.1, 20.0  # m u^2 |k| = 124 lb > W: the tracks unload, no friction acts
    fields = trough(k)
    st0 = S.make_state(x=250.0, y=150.0, yaw=math.pi / 2, u=u0, fields=fields)
    st = step(st0, np.zeros((1, 2)), fields, NO_DRAG, DT)
    assert st[0, S.NORMAL_FORCE] == 0.0 and st[0, S.U] == u0


@given(hs.floats(-50, 50), hs.floats(0, 50))
def test_coulomb_projection_never_reverses_and_removes_at_most_the_impulse(velocity, impulse):
    out = float(coulomb_projection(np.array([velocity]), np.array([impulse]))[0])
    assert out * velocity >= 0.0  # never reverses
    assert abs(out) <= abs(velocity)
    if abs(velocity) > impulse:  # slides: loses exactly the impulse
        assert math.isclose(abs(velocity) - abs(out), impulse, rel_tol=1e-12, abs_tol=1e-12)
    else:  # sticks
        assert out == 0.0


def test_spinning_while_sliding_keeps_the_speed_exactly_without_dissipation(step):
    # Frictionless, dragless flat ground, r = 5 rad/s: the body frame turns under a constant
    # fixed-frame velocity, so |(u, v)| stays 2 ft/s and the track stays a straight line.
    params = dataclasses.replace(P, mu_x0=0.0, mu_y0=0.0, mu_phi0=0.0, drag_coefficient=0.0)
    fields = plane_world()
    st0 = S.make_state(x=100.0, y=150.0, yaw=0.0, u=2.0, r=5.0, fields=fields)
    st, hist = run(step, st0, [0.0, 0.0], fields, params, 10.0)
    speed = np.hypot(hist[:, 0, S.U], hist[:, 0, S.V])
    np.testing.assert_allclose(speed, 2.0, rtol=1e-12)
    assert math.isclose(st[0, S.X], 120.0, abs_tol=1e-9)  # 2 ft/s for 10 s along +X
    assert math.isclose(st[0, S.Y], 150.0, abs_tol=1e-9)
    # Body components rotate at -r: u = 2 cos(r t), to second order in dt.
    t = np.arange(1, hist.shape[0] + 1) * DT
    np.testing.assert_allclose(hist[:, 0, S.U], 2.0 * np.cos(5.0 * t), atol=2e-3)
