"""Field descriptions, their numpy-only rebuild, and the geometry of the queries."""

import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import minimize

from world.errors import FieldSpecError
from world.field_batch import FieldBatch
from world.fields import (
    Fields,
    FieldSpec,
    build_field,
    flat_spec,
    plane_spec,
    random_friction_spec,
    random_terrain_spec,
    spline_extremes,
)


@pytest.fixture(scope="module")
def terrain_spec():
    return random_terrain_spec(11)


def _grid(field, n=(251, 151)):
    xs = np.linspace(*field.x_range, n[0])
    ys = np.linspace(*field.y_range, n[1])
    return np.meshgrid(xs, ys, indexing="ij")


def test_spec_json_round_trip_is_exact(terrain_spec):
    text = json.dumps(terrain_spec.to_dict())
    again = FieldSpec.from_dict(json.loads(text))
    assert again == terrain_spec
    x, y = _grid(build_field(terrain_spec))
    a, b = build_field(terrain_spec).height(x, y), build_field(again).height(x, y)
    assert a.tobytes() == b.tobytes()


def test_fields_pair_round_trips_through_json(terrain_spec):
    fields = Fields(build_field(terrain_spec), build_field(random_friction_spec(3)))
    again = Fields.from_dict(json.loads(json.dumps(fields.to_dict())), source="hello")
    assert again.terrain.spec == terrain_spec and again.friction.spec == fields.friction.spec
    bad = fields.to_dict()
    bad["friction"]["version"] = 7
    with pytest.raises(FieldSpecError, match="^hello: friction: version: expected 1, got 7$"):
        Fields.from_dict(bad, source="hello")
    with pytest.raises(FieldSpecError, match="^hello: expected a mapping with keys"):
        Fields.from_dict({"terrain": {}}, source="hello")


def test_paper_grid_and_seed(terrain_spec):
    assert terrain_spec.shape == (6, 4)  # 500 x 300 ft at 100 ft knot spacing
    assert terrain_spec.seed == 11
    assert random_terrain_spec(11) == terrain_spec
    assert random_terrain_spec(12) != terrain_spec


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_terrain_spans_exactly_0_to_30_ft(seed):
    field = build_field(random_terrain_spec(seed))
    lo, hi = spline_extremes(field)
    assert abs(lo - 0.0) < 1e-9 and abs(hi - 30.0) < 1e-9
    x, y = _grid(field, (501, 301))
    z = field.height(x, y)
    assert z.min() >= -1e-9 and z.max() <= 30.0 + 1e-9
    # The 1 ft sample grid comes within a curvature-sized distance of both bounds.
    assert z.min() < 0.05 and z.max() > 29.95
    # Reference: scipy's bounded quasi-Newton from the best samples finds nothing outside.
    for sign, bound in ((1.0, 0.0), (-1.0, -30.0)):
        def fun(p, sign=sign):
            g = field.gradient(p[0], p[1])
            return sign * float(field.height(p[0], p[1])), sign * g

        flat = np.argsort(sign * z.ravel())[:8]
        for k in flat:
            res = minimize(fun, [x.ravel()[k], y.ravel()[k]], jac=True, method="L-BFGS-B",
                           bounds=[field.x_range, field.y_range],
                           options={"ftol": 1e-15, "gtol": 1e-12})
            assert res.fun >= bound - 1e-9


def test_friction_clipped_to_bounds():
    spec = random_friction_spec(5, bounds=(0.5, 1.5))
    field = build_field(spec)
    x, y = _grid(field)
    s = field.value(x, y)
    raw = field.height(x, y)
    assert s.min() == 0.5 and s.max() == 1.5  # the raw spline overshoots, the clip holds
    assert raw.min() < 0.5 and raw.max() > 1.5
    np.testing.assert_array_equal(s, np.clip(raw, 0.5, 1.5))
    assert spec.shape == (11, 7)  # 50 ft knot spacing


def test_gradient_and_hessian_match_finite_differences(terrain_spec):
    field = build_field(terrain_spec)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(1, 499, 200), rng.uniform(1, 299, 200)
    e = 1e-4
    g = field.gradient(x, y)
    np.testing.assert_allclose(g[:, 0], (field.height(x + e, y) - field.height(x - e, y)) / (2 * e),
                               atol=1e-7)
    np.testing.assert_allclose(g[:, 1], (field.height(x, y + e) - field.height(x, y - e)) / (2 * e),
                               atol=1e-7)
    h = field.hessian(x, y)
    dgx = (field.gradient(x + e, y) - field.gradient(x - e, y)) / (2 * e)
    dgy = (field.gradient(x, y + e) - field.gradient(x, y - e)) / (2 * e)
    np.testing.assert_allclose(h[:, 0, 0], dgx[:, 0], atol=1e-8)
    np.testing.assert_allclose(h[:, 0, 1], dgx[:, 1], atol=1e-8)
    np.testing.assert_allclose(h[:, 1, 0], dgy[:, 0], atol=1e-8)
    np.testing.assert_allclose(h[:, 1, 1], dgy[:, 1], atol=1e-8)


def test_normal_is_unit_upward_and_perpendicular_to_surface(terrain_spec):
    field = build_field(terrain_spec)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 500, 300), rng.uniform(0, 300, 300)
    n = field.normal(x, y)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-15)
    assert (n[:, 2] > 0).all()
    e = 1e-3  # chords of the surface along X and Y are perpendicular to the normal
    tx = np.stack([np.full_like(x, 2 * e), np.zeros_like(x),
                   field.height(x + e, y) - field.height(x - e, y)], axis=1)
    ty = np.stack([np.zeros_like(x), np.full_like(x, 2 * e),
                   field.height(x, y + e) - field.height(x, y - e)], axis=1)
    assert np.abs((n * tx).sum(1)).max() < 1e-9
    assert np.abs((n * ty).sum(1)).max() < 1e-9


def test_spec_accepts_arrays_and_normalizes_them():
    knots = np.arange(16.0).reshape(4, 4)
    spec = FieldSpec(100.0, 50.0, knots, clip=np.array([0, 20]))
    assert spec.knots[1] == (4.0, 5.0, 6.0, 7.0) and spec.clip == (0.0, 20.0)
    assert hash(spec) == hash(FieldSpec(100.0, 50.0, knots.tolist(), clip=(0.0, 20.0)))
    with pytest.raises(FieldSpecError, match="<FieldSpec>: size_x_ft: expected a finite"):
        FieldSpec(float("inf"), 50.0, knots)


def test_plane_and_flat_are_exact():
    plane = build_field(plane_spec(slope_x=0.25, slope_y=-0.1, z0_ft=3.0))
    x, y = np.array([0.0, 123.4, 500.0]), np.array([0.0, 77.7, 300.0])
    np.testing.assert_allclose(plane.height(x, y), 3.0 + 0.25 * x - 0.1 * y, atol=1e-12)
    np.testing.assert_allclose(plane.gradient(x, y), [[0.25, -0.1]] * 3, atol=1e-15)
    np.testing.assert_allclose(plane.hessian(x, y), 0.0, atol=1e-15)
    flat = build_field(flat_spec(value=1.25))
    assert (flat.value(x, y) == 1.25).all() and (flat.gradient(x, y) == 0.0).all()


def test_queries_broadcast_and_keep_shape(terrain_spec):
    field = build_field(terrain_spec)
    x = np.full((3, 4), 200.0)
    assert field.height(x, 100.0).shape == (3, 4)
    assert field.gradient(x, 100.0).shape == (3, 4, 2)
    assert field.hessian(x, 100.0).shape == (3, 4, 2, 2)
    assert field.normal(x, 100.0).shape == (3, 4, 3)
    assert field.contains([0.0, 500.0, 500.1], [300.0, 0.0, 1.0]).tolist() == [True, True, False]


def test_field_batch_is_bit_identical_to_each_member():
    specs = [random_terrain_spec(s) for s in (1, 2, 3)]
    fields = [build_field(s) for s in specs]
    rng = np.random.default_rng(3)
    member = rng.integers(0, 3, 500)
    x, y = rng.uniform(0, 500, 500), rng.uniform(0, 300, 500)
    batch = FieldBatch(fields, member)
    got = batch.evaluate(x, y, 2)
    for k, f in enumerate(fields):
        rows = member == k
        want = f.evaluate(x[rows], y[rows], 2)
        for a, b in zip(got, want, strict=True):
            assert a[rows].tobytes() == b.tobytes()
    fr = [build_field(random_friction_spec(s)) for s in (4, 5, 6)]
    vb = FieldBatch(fr, member).value(x, y)
    for k, f in enumerate(fr):
        assert vb[member == k].tobytes() == f.value(x[member == k], y[member == k]).tobytes()


_CHILD = """
import hashlib, json, sys
import numpy as np
from world import state as S
from world.dynamics import step
from world.fields import Fields, FieldSpec, build_field
from world.vehicle import VehicleParams
spec = FieldSpec.from_dict(json.loads(sys.stdin.read()))
field = build_field(spec)
x, y = np.meshgrid(np.linspace(0, 500, 97), np.linspace(0, 300, 61), indexing="ij")
out = np.concatenate([field.height(x, y).ravel(), field.gradient(x, y).ravel(),
                      field.hessian(x, y).ravel(), field.value(x, y).ravel()])
fields = Fields(field, field)
st = step(S.make_state(x=250.0, y=150.0, yaw=0.3, fields=fields), np.ones((1, 2)), fields,
          VehicleParams(), 0.01)
print(hashlib.sha256(out.tobytes()).hexdigest(), "scipy" in sys.modules)
"""


def test_rebuild_in_fresh_process_is_bit_identical_and_scipy_free(terrain_spec):
    """An agent process: rebuild from JSON, query, step once; scipy never imported."""
    for spec in (terrain_spec, random_friction_spec(9)):
        proc = subprocess.run([sys.executable, "-c", _CHILD], input=json.dumps(spec.to_dict()),
                              capture_output=True, text=True, check=True, timeout=60)
        digest, scipy_loaded = proc.stdout.split()
        field = build_field(spec)
        x, y = np.meshgrid(np.linspace(0, 500, 97), np.linspace(0, 300, 61), indexing="ij")
        out = np.concatenate([field.height(x, y).ravel(), field.gradient(x, y).ravel(),
                              field.hessian(x, y).ravel(), field.value(x, y).ravel()])
        import hashlib

        assert digest == hashlib.sha256(out.tobytes()).hexdigest()
        assert scipy_loaded == "False"


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda d: d.update(version=2), "version: expected 1"),
        (lambda d: d.update(format="x"), "format: expected"),
        (lambda d: d.pop("knots"), "knots: missing"),
        (lambda d: d.update(knots=[[0.0] * 4] * 3), "knots: expected a rectangular grid"),
        (lambda d: d.update(knots=[[0.0] * 4, [0.0] * 3] * 2), "knots: expected a rectangular"),
        (lambda d: d.update(size_x_ft=-5), "size_x_ft: expected a finite number > 0"),
        (lambda d: d.update(clip=[2.0, 1.0]), "clip: expected [low, high]"),
        (lambda d: d.update(colour="red"), "unknown field(s): colour"),
        (lambda d: d.update(knots="abc"), "knots: expected rows of numbers"),
        (lambda d: d.update(knots=[1.0, 2.0, 3.0, 4.0]), "knots: expected rows of numbers"),
        (lambda d: d.pop("size_y_ft"), "size_y_ft: expected a number, got None"),
        (lambda d: d.update(clip=[1.0]), "clip: expected [low, high]"),
        (lambda d: d.update(seed="x"), "seed: expected an integer"),
    ],
)
def test_bad_descriptions_name_the_field(mutate, message):
    d = flat_spec().to_dict()
    mutate(d)
    with pytest.raises(FieldSpecError) as info:
        FieldSpec.from_dict(d, source="world.json")
    text = str(info.value)
    assert text.startswith("world.json: ") and message in text and "\n" not in text


def test_field_batch_rejects_mismatched_members_and_point_counts():
    a = build_field(flat_spec())
    b = build_field(flat_spec(size_x_ft=400.0))
    with pytest.raises(FieldSpecError, match=r"fields\[1\]: grid or size differs"):
        FieldBatch([a, b], [0, 1])
    with pytest.raises(FieldSpecError, match=r"member: expected indices in \[0, 1\)"):
        FieldBatch([a], [0, 1])
    batch = FieldBatch([a, a], [0, 1, 1])
    with pytest.raises(FieldSpecError, match=r"expected 3 points, got shape \(2,\)"):
        batch.evaluate(np.zeros(2), np.zeros(2), 0)
