"""The compiled dynamics step (world.dynamics_numba) against the numpy reference
(world.dynamics), and its batch independence: bits equal alone, in any batch, in any order,
in threads and in another process.

Tolerance against numpy: elementwise arithmetic and sqrt are correctly rounded in both, and
the kernel repeats numpy's order of operations, but numpy's sin, cos, arctan2 and arcsin are
its own code (vectorized on some CPUs) while numba calls the C library's; the two may differ
by an ulp or a few.  One step is checked to RTOL = 1e-14 of each quantity's magnitude (or
its column's scale, SCALE: about 45 ulps; measured here: 1 ulp, in roll, pitch and yaw
only), and a 5 s trajectory to 1e-10 (measured: 1e-14).  Most rows come out bit-equal.
"""

import hashlib
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

pytest.importorskip("numba")

from world import dynamics_numba as DN  # noqa: E402
from world import state as S  # noqa: E402
from world.dynamics import step as reference_step  # noqa: E402
from world.errors import WorldError  # noqa: E402
from world.field_batch import FieldBatch  # noqa: E402
from world.fields import (  # noqa: E402
    Fields,
    build_field,
    flat_spec,
    plane_spec,
    random_friction_spec,
    random_terrain_spec,
)
from world.vehicle import VehicleParams  # noqa: E402

P = VehicleParams()
DT = 0.01
RTOL = 1e-14
#: Scale of each column for the relative tolerance (ft, rad, ft/s, rad/s, lb, flag).
SCALE = np.array([500.0, 300.0, 30.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 100.0, 1.0])


def steep_fields(seed: int = 5) -> Fields:
    """Random terrain with 25 ft knots (slopes of 60-75 degrees) and random friction."""
    return Fields(build_field(random_terrain_spec(seed, knot_spacing_ft=25.0)),
                  build_field(random_friction_spec(seed + 1)))


def varied_state(fields: Fields, n: int = 600, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Rows of every kind: driving on slopes, on each edge and corner pushing out, at
    standstill with forces that stick or slide, spinning, forces beyond the limit."""
    rng = np.random.default_rng(seed)
    st = S.make_state(x=rng.uniform(0, 500, n), y=rng.uniform(0, 300, n),
                      yaw=rng.uniform(-4, 4, n), u=rng.uniform(-3, 3, n),
                      v=rng.normal(0, 0.4, n), r=rng.normal(0, 0.6, n), fields=fields)
    forces = rng.uniform(-90, 90, (n, 2))
    # on the four edges and corners, driving outwards
    edge = np.arange(0, 80)
    st[edge[:20], S.X], st[edge[:20], S.YAW] = 500.0, 0.0
    st[edge[20:40], S.X], st[edge[20:40], S.YAW] = 0.0, math.pi
    st[edge[40:60], S.Y], st[edge[40:60], S.YAW] = 300.0, math.pi / 2
    st[edge[60:70], S.X], st[edge[60:70], S.Y], st[edge[60:70], S.YAW] = 500.0, 300.0, 0.8
    st[edge[70:80], S.X], st[edge[70:80], S.Y], st[edge[70:80], S.YAW] = 0.0, 0.0, -2.4
    st[edge, S.U] = 2.0
    forces[edge] = 75.0
    # standstill: tiny forces (stick) and large ones (slide)
    still = np.arange(80, 160)
    st[still, S.U:S.R + 1] = 0.0
    forces[still[:40]] = rng.uniform(-2, 2, (40, 2))
    forces[still[40:]] = rng.uniform(-75, 75, (40, 2))
    forces[160:200] *= 10.0  # beyond the actuator limit: clipped
    # put every row back on the surface with its attitude (positions changed above)
    z, hx, hy = fields.terrain.evaluate(np.ascontiguousarray(st[:, S.X]),
                                        np.ascontiguousarray(st[:, S.Y]), 1)
    from world.geometry import attitude_from_gradient

    st[:, S.Z] = z
    st[:, S.ROLL], st[:, S.PITCH] = attitude_from_gradient(hx, hy)
    return st, forces


def assert_close(a: np.ndarray, b: np.ndarray, rtol: float) -> None:
    bad = np.abs(a - b) > rtol * np.maximum(np.abs(b), SCALE[: b.shape[1]])
    assert not bad.any(), (np.argwhere(bad)[:5], a[bad][:5], b[bad][:5])


def test_one_step_matches_numpy_on_varied_states():
    fields = steep_fields()
    st, forces = varied_state(fields)
    ours = DN.step(st, forces, fields, P, DT)
    ref = reference_step(st, forces, fields, P, DT)
    assert_close(ours, ref, RTOL)
    # the discrete outcomes are the same: edge flags, stick (exact zeros), clipped positions
    np.testing.assert_array_equal(ours[:, S.EDGE], ref[:, S.EDGE])
    np.testing.assert_array_equal(ours[:, [S.U, S.V, S.R]] == 0.0, ref[:, [S.U, S.V, S.R]] == 0.0)
    assert ref[:80, S.EDGE].all()
    assert (ref[80:120, S.U] == 0.0).sum() >= 5 and (ref[80:120, S.R] == 0.0).all()  # stick
    assert (ref[120:160, S.U] != 0.0).sum() >= 20  # slide
    assert (ours == ref).all(axis=1).mean() > 0.5  # most rows to the bit


def test_one_step_matches_numpy_on_field_batches_planes_and_flats():
    seeds = range(4)
    member = np.repeat(np.arange(4), 150)
    fields = Fields(FieldBatch([build_field(random_terrain_spec(s)) for s in seeds], member),
                    FieldBatch([build_field(random_friction_spec(20 + s)) for s in seeds],
                               member))
    st, forces = varied_state(fields, n=600, seed=8)
    assert_close(DN.step(st, forces, fields, P, DT), reference_step(st, forces, fields, P, DT),
                 RTOL)
    for terrain in (plane_spec(slope_x=0.3, slope_y=-0.2), flat_spec(value=4.0)):
        flat = Fields(build_field(terrain), build_field(flat_spec(value=1.0, clip=(0.5, 1.5))))
        st, forces = varied_state(flat, n=300, seed=9)
        assert_close(DN.step(st, forces, flat, P, DT), reference_step(st, forces, flat, P, DT),
                     RTOL)


def test_a_trajectory_stays_close_to_numpy():
    fields = steep_fields(11)
    st, forces = varied_state(fields, n=300, seed=4)
    ours, ref = st, st
    for k in range(500):  # 5 s, forces redrawn every second
        if k % 100 == 0:
            forces = np.random.default_rng(k).uniform(-75, 75, forces.shape)
        ours = DN.step(ours, forces, fields, P, DT)
        ref = reference_step(ref, forces, fields, P, DT)
    assert_close(ours, ref, 1e-10)
    assert ref[:, S.EDGE].any() and np.isfinite(ours).all()


def _digest(a: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


def test_rows_alone_in_a_batch_permuted_and_in_threads_give_the_same_bits():
    fields = steep_fields()
    st, forces = varied_state(fields, n=400, seed=6)
    batch = DN.step(st, forces, fields, P, DT)
    for i in range(0, 400, 7):
        assert DN.step(st[i:i + 1], forces[i:i + 1], fields, P, DT).tobytes() == (
            batch[i:i + 1].tobytes())
    order = np.random.default_rng(1).permutation(400)
    assert DN.step(st[order], forces[order], fields, P, DT).tobytes() == batch[order].tobytes()
    # strided inputs (a view of every other row) are read the same
    assert DN.step(st[::2], forces[::2], fields, P, DT).tobytes() == batch[::2].tobytes()
    # blocks stepped by threads into one output array
    out, args = DN.prepare_step(st, forces, fields, P, DT)
    with ThreadPoolExecutor(3) as pool:
        list(pool.map(lambda b: DN.step_rows(*args, b[0], b[1]),
                      [(0, 133), (133, 250), (250, 400)]))
    assert out.tobytes() == batch.tobytes()


def test_another_process_gives_the_same_bits():
    script = """
import hashlib, sys
import numpy as np
sys.path.insert(0, {root!r})
from tests.world.test_dynamics_numba import DN, P, DT, steep_fields, varied_state
fields = steep_fields()
st, forces = varied_state(fields, n=200, seed=2)
print(hashlib.sha256(DN.step(st, forces, fields, P, DT).tobytes()).hexdigest())
"""
    from pathlib import Path

    root = str(Path(__file__).resolve().parents[2])
    proc = subprocess.run([sys.executable, "-c", script.format(root=root)], capture_output=True,
                          text=True, timeout=300, cwd=root)
    assert proc.returncode == 0, proc.stderr
    fields = steep_fields()
    st, forces = varied_state(fields, n=200, seed=2)
    assert proc.stdout.split()[-1] == _digest(DN.step(st, forces, fields, P, DT))


def test_input_checks_are_the_numpy_steps():
    fields = steep_fields()
    st, forces = (a[:20] for a in varied_state(fields, n=300))
    with pytest.raises(WorldError, match=r"state: expected shape \(N, 11\)"):
        DN.step(st[:, :10], forces, fields, P, DT)
    with pytest.raises(WorldError, match=r"track_forces: expected shape \(20, 2\)"):
        DN.step(st, forces[:5], fields, P, DT)
    bad = forces.copy()
    bad[3, 1] = np.nan
    with pytest.raises(WorldError, match="vehicle 3: non-finite force"):
        DN.step(st, bad, fields, P, DT)
    with pytest.raises(WorldError, match="dt: expected a time step > 0 s"):
        DN.step(st, forces, fields, P, 0.0)
    with pytest.raises(WorldError, match="the numba kernel evaluates"):
        DN.step(st, forces, Fields(object(), fields.friction), P, DT)
    # the same messages as the numpy step's
    for args in ((st[:, :10], forces), (st, bad)):
        with pytest.raises(WorldError) as ours:
            DN.step(*args, fields, P, DT)
        with pytest.raises(WorldError) as ref:
            reference_step(*args, fields, P, DT)
        assert str(ours.value) == str(ref.value)
