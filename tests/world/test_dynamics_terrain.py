"""Invariants of the dynamics on random terrain: surface contact, attitude, robustness,
batch bit-identity, field edges and input checks."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from world import state as S
from world.dynamics import step
from world.errors import WorldError
from world.field_batch import FieldBatch
from world.fields import (
    Fields,
    build_field,
    flat_spec,
    random_friction_spec,
    random_terrain_spec,
)
from world.geometry import rotation_matrix
from world.vehicle import VehicleParams

P = VehicleParams()
DT = 0.01


def seed_worlds(seeds, per_seed):
    """A FieldBatch world: ``per_seed`` vehicles on each seed's own terrain and friction."""
    terrains = [build_field(random_terrain_spec(s)) for s in seeds]
    frictions = [build_field(random_friction_spec(10_000 + s)) for s in seeds]
    member = np.repeat(np.arange(len(seeds)), per_seed)
    fields = Fields(FieldBatch(terrains, member), FieldBatch(frictions, member))
    return fields, terrains, member


def random_start(rng, n, fields):
    return S.make_state(x=rng.uniform(100, 400, n), y=rng.uniform(80, 220, n),
                        yaw=rng.uniform(-math.pi, math.pi, n), fields=fields)


def test_stays_on_the_surface_with_e3_on_the_normal_and_body_yaw_rate_r():
    seeds, per_seed = range(6), 16
    fields, terrains, member = seed_worlds(seeds, per_seed)
    rng = np.random.default_rng(42)
    st = random_start(rng, member.size, fields)
    worst_z = worst_n = 0.0
    omega_err, terrain_term = [], []
    for k in range(6000):  # 60 s of random driving, forces redrawn every second
        if k % 100 == 0:
            forces = rng.uniform(-P.max_track_force_lb, P.max_track_force_lb, (member.size, 2))
        new = step(st, forces, fields, P, DT)
        if k % 50 == 0:
            rot0 = rotation_matrix(st[:, S.ROLL], st[:, S.PITCH], st[:, S.YAW])
            rot1 = rotation_matrix(new[:, S.ROLL], new[:, S.PITCH], new[:, S.YAW])
            rel = np.einsum("nji,njk->nik", rot0, rot1)  # R0^T R1 = exp(dt [omega_body]x)
            omega = Rotation.from_matrix(rel).as_rotvec() / DT
            omega_err.append(omega[:, 2] - new[:, S.R])
            terrain_term.append(np.sin(new[:, S.PITCH]) * (new[:, S.ROLL] - st[:, S.ROLL]) / DT)
            for j, terrain in enumerate(terrains):
                rows = member == j
                z = terrain.height(new[rows, S.X], new[rows, S.Y])
                worst_z = max(worst_z, np.abs(new[rows, S.Z] - z).max())
                e3 = rot1[rows][:, :, 2]
                worst_n = max(worst_n, np.abs(e3 - terrain.normal(new[rows, S.X],
                                                                  new[rows, S.Y])).max())
        st = new
    assert worst_z == 0.0  # Z is h(X, Y) itself
    assert worst_n < 1e-14  # R e3 equals the unit normal to rounding
    # The body yaw rate implied by the attitude sequence is r: the exact term of eq. 2.20
    # (corrected) is needed; leaving it out (eq. 2.17) would leave errors of its size.
    omega_err, terrain_term = np.abs(np.concatenate(omega_err)), np.abs(
        np.concatenate(terrain_term))
    assert terrain_term.mean() > 1e-4 and terrain_term.max() > 1e-3
    assert omega_err.max() < 1e-6 and omega_err.mean() < 1e-4 * terrain_term.mean()


def test_robustness_100_seeds_300_s_random_forces():
    """No NaN/inf, speeds within the energy bound, everyone inside the field.

    Bounds: the v r / u r terms exchange energy between u and v without creating any, so
    the speed q = |(u, v)| settles where drag power balances the largest drive plus the
    whole weight: q <= sqrt(sqrt(2) (2 F_max + W) / min(c_u, c_v)) = 13.3 ft/s; likewise
    |r| <= sqrt(b F_max / c_r) = 6.6 rad/s.
    """
    seeds, per_seed = range(100), 6
    fields, _, member = seed_worlds(seeds, per_seed)
    rng = np.random.default_rng(2024)
    n = member.size
    st = random_start(rng, n, fields)
    q_bound = math.sqrt(math.sqrt(2) * (2 * P.max_track_force_lb + P.weight_lb)
                        / min(P.surge_drag_lb_s2_ft2, P.sway_drag_lb_s2_ft2))
    r_bound = math.sqrt(P.track_gauge_ft * P.max_track_force_lb / P.yaw_drag_lb_ft_s2)
    q_max = r_max = 0.0
    edges = 0
    dt = 0.02  # coarser than the production 0.01 s: a harder test of the integrator
    for k in range(round(300.0 / dt)):
        if k % 150 == 0:  # new random forces every 3 s, beyond the actuator limits
            forces = rng.uniform(-1.5, 1.5, (n, 2)) * P.max_track_force_lb
        st = step(st, forces, fields, P, dt)
        if k % 25 == 0:
            assert np.isfinite(st).all()
            q_max = max(q_max, np.hypot(st[:, S.U], st[:, S.V]).max())
            r_max = max(r_max, np.abs(st[:, S.R]).max())
            edges += int(st[:, S.EDGE].sum())
    assert np.isfinite(st).all()
    assert q_max <= q_bound and r_max <= r_bound
    assert q_max > 3.0 and r_max > 1.0  # the drive was not trivially gentle
    assert fields.terrain.contains(st[:, S.X], st[:, S.Y]).all()
    assert edges > 0  # some vehicles hit the boundary on the way, and survived it


def test_alone_and_in_a_batch_of_1000_is_bit_identical():
    fields = Fields(build_field(random_terrain_spec(5)), build_field(random_friction_spec(6)))
    rng = np.random.default_rng(9)
    n = 1000
    st = S.make_state(x=rng.uniform(0, 500, n), y=rng.uniform(0, 300, n),
                      yaw=rng.uniform(-4, 4, n), u=rng.uniform(-3, 3, n) * (rng.random(n) > 0.2),
                      v=rng.normal(0, 0.2, n) * (rng.random(n) > 0.5), r=rng.normal(0, 0.5, n),
                      fields=fields)
    st[:10, S.X] = 500.0  # some on the edge, some at rest
    st[10:20, S.U:S.R + 1] = 0.0
    forces = rng.uniform(-80, 80, (n, 2))
    batch = [st]
    for _ in range(3):
        batch.append(step(batch[-1], forces, fields, P, DT))
    for i in range(n):
        one = st[i:i + 1]
        for k in range(1, 4):
            one = step(one, forces[i:i + 1], fields, P, DT)
            assert one.tobytes() == batch[k][i:i + 1].tobytes(), (i, k)
    # A few rows at different SIMD lane positions, over a longer run.
    rows = [0, 1, 7, 8, 15, 16, 499, 998, 999]
    long = st
    singles = [st[i:i + 1] for i in rows]
    for _ in range(100):
        long = step(long, forces, fields, P, DT)
        singles = [step(s, forces[i:i + 1], fields, P, DT) for s, i in zip(singles, rows,
                                                                          strict=True)]
    for s, i in zip(singles, rows, strict=True):
        assert s.tobytes() == long[i:i + 1].tobytes()


def test_vehicle_stops_at_the_field_edge_and_can_drive_back():
    fields = Fields(build_field(random_terrain_spec(3)), build_field(flat_spec(value=1.0)))
    st = S.make_state(x=[495.0, 5.0, 495.0], y=[150.0, 150.0, 295.0],
                      yaw=[0.0, math.pi, math.pi / 4], fields=fields)
    push = np.full((3, 2), P.max_track_force_lb)
    hits = np.zeros(3, dtype=int)
    arrivals = np.zeros(3, dtype=int)
    for _ in range(1000):
        new = step(st, push, fields, P, DT)
        hits += S.edge_mask(new)
        arrivals += S.edge_arrivals(st, new)
        assert np.isfinite(new).all()
        st = new
    assert (hits > 100).all() and (arrivals == 1).all()  # one event each, many steps pushing
    assert S.edge_mask(st).all()  # still pressing against the boundary
    assert st[0, S.X] == 500.0 and st[1, S.X] == 0.0
    assert st[2, S.X] == 500.0 or st[2, S.Y] == 300.0
    # pushing straight in: nothing of the velocity is left across the wall it presses on
    axes = rotation_matrix(st[:, S.ROLL], st[:, S.PITCH], st[:, S.YAW])
    across = axes[:, 0, 0] * st[:, S.U] + axes[:, 0, 1] * st[:, S.V]
    assert np.abs(across[:2]).max() < 1e-3
    np.testing.assert_array_equal(st[:, S.Z], fields.terrain.height(st[:, S.X], st[:, S.Y]))
    for _ in range(200):
        st = step(st, -push, fields, P, DT)
    assert not S.edge_mask(st).any()
    assert st[0, S.X] < 500.0 and st[1, S.X] > 0.0


@pytest.mark.parametrize("slope_y", [0.0, 0.2])
def test_vehicle_at_the_edge_keeps_its_motion_along_the_edge(slope_y):
    # along x = 500 at 30 lb per track, heading 3 deg into the wall; it used to stop
    # dead (0.89 ft in 5 s); only the motion across the wall may stop (flat: about 25 ft)
    from world.fields import plane_spec

    terrain = build_field(plane_spec(slope_y=slope_y)) if slope_y else build_field(flat_spec())
    fields = Fields(terrain, build_field(flat_spec(value=1.0)))
    st = S.make_state(x=[500.0], y=[100.0], yaw=[math.pi / 2 - math.radians(3.0)],
                      fields=fields)
    push = np.full((1, 2), 30.0)
    for _ in range(500):
        st = step(st, push, fields, P, DT)
        assert st[0, S.X] == 500.0 and S.edge_mask(st)[0]
    travelled = st[0, S.Y] - 100.0
    # force balance on the flat: 60 lb = rolling 10 lb + drag c_u u^2: terminal 5 ft/s
    assert travelled > (20.0 if slope_y == 0.0 else 10.0)
    assert st[0, S.U] > 1.0
    np.testing.assert_allclose(st[0, S.Z], fields.terrain.height(st[:1, S.X], st[:1, S.Y])[0])


def test_corner_stops_both_motions():
    fields = Fields(build_field(flat_spec()), build_field(flat_spec(value=1.0)))
    st = S.make_state(x=[499.0], y=[299.0], yaw=[math.pi / 4], fields=fields)
    for _ in range(300):
        st = step(st, np.full((1, 2), 75.0), fields, P, DT)
    assert (st[0, S.X], st[0, S.Y]) == (500.0, 300.0)
    assert st[0, S.U] == 0.0 and st[0, S.V] == 0.0


def test_step_is_pure_and_checks_its_inputs():
    fields = Fields(build_field(flat_spec()), build_field(flat_spec(value=1.0)))
    st = S.make_state(x=[10.0, 20.0], y=[10.0, 10.0], yaw=0.0, u=1.0, fields=fields)
    before = st.copy()
    forces = np.ones((2, 2))
    out = step(st, forces, fields, P, DT)
    assert out is not st and np.array_equal(st, before)
    assert out.shape == (2, S.WIDTH) and out.flags.c_contiguous
    with pytest.raises(WorldError, match=r"track_forces: expected shape \(2, 2\), got \(2,\)"):
        step(st, np.ones(2), fields, P, DT)
    with pytest.raises(WorldError, match=r"state: expected shape \(N, 11\)"):
        step(st[:, :5], forces, fields, P, DT)
    with pytest.raises(WorldError, match=r"track_forces: vehicle 1: non-finite force \[nan, 1.0\]"):
        step(st, np.array([[1.0, 1.0], [np.nan, 1.0]]), fields, P, DT)
    with pytest.raises(WorldError, match="dt: expected a time step > 0 s"):
        step(st, forces, fields, P, 0.0)
    with pytest.raises(WorldError, match=r"vehicle 1: position \(600.0, 10.0\) ft is outside"):
        S.make_state(x=[10.0, 600.0], y=10.0, yaw=0.0, fields=fields)


def test_make_state_rests_on_the_surface():
    terrain = build_field(random_terrain_spec(8))
    fields = Fields(terrain, build_field(flat_spec(value=1.0)))
    x, y = np.array([0.0, 250.0, 500.0]), np.array([0.0, 123.0, 300.0])
    st = S.make_state(x=x, y=y, yaw=[0.1, 2.0, -3.0], fields=fields)
    assert st.shape == (3, S.WIDTH)
    np.testing.assert_array_equal(st[:, S.Z], terrain.height(x, y))
    e3 = rotation_matrix(st[:, S.ROLL], st[:, S.PITCH], st[:, S.YAW])[:, :, 2]
    np.testing.assert_allclose(e3, terrain.normal(x, y), atol=1e-15)
    np.testing.assert_allclose(st[:, S.NORMAL_FORCE], P.weight_lb * terrain.normal(x, y)[:, 2])
    assert (st[:, S.U:S.R + 1] == 0.0).all() and (st[:, S.EDGE] == 0.0).all()


def test_frictionless_sliding_conserves_energy_to_first_order_in_dt():
    """With friction and drag off and no drive, E = m (u^2 + v^2) / 2 + W Z is constant in
    continuous time (gravity's work along the slope equals the loss of height, the v r / u r
    terms do no work); semi-implicit Euler drifts by O(dt), so halving dt halves the drift."""
    params = dataclasses.replace(P, mu_x0=0.0, mu_y0=0.0, mu_phi0=0.0, drag_coefficient=0.0)
    fields = Fields(build_field(random_terrain_spec(4)), build_field(flat_spec(value=1.0)))
    rng = np.random.default_rng(0)
    n = 30
    st0 = S.make_state(x=rng.uniform(150, 350, n), y=rng.uniform(100, 200, n),
                       yaw=rng.uniform(-3, 3, n), u=rng.uniform(-2, 2, n),
                       v=rng.uniform(-1, 1, n), r=rng.uniform(-0.5, 0.5, n), fields=fields)

    def energy(s):
        return 0.5 * params.mass_slug * (s[:, S.U] ** 2 + s[:, S.V] ** 2) + (
            params.weight_lb * s[:, S.Z])

    drift = {}
    for dt in (0.01, 0.005):
        s, hit = st0, np.zeros(n, dtype=bool)
        for _ in range(round(8.0 / dt)):
            s = step(s, np.zeros((n, 2)), fields, params, dt)
            hit |= S.edge_mask(s)  # the edge takes the kinetic energy: leave those out
        drift[dt] = np.abs(energy(s) - energy(st0))[~hit]
    assert (~hit).sum() >= n // 2
    scale = params.weight_lb * 30.0  # the terrain's full potential-energy range, lb ft
    assert drift[0.01].max() < 0.01 * scale
    assert 1.7 < drift[0.01].max() / drift[0.005].max() < 2.3
