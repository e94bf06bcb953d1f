"""Fast field building gives today's fields bit for bit.

``tests/world/data/field_reference.json`` was written once by the code before the
linear-time extremes search (commit dff971f): for a few random terrain and friction specs,
the SHA-256 of the knot values, the spline extremes and the values and derivatives at 40
points (as float.hex).  The specs rebuilt now must reproduce every bit.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from tests.oracles import legacy_spline_extremes
from world import fields as W
from world import spline

REFERENCE = json.loads((Path(__file__).parent / "data" / "field_reference.json").read_text())
NAMES = ("f", "fx", "fy", "fxx", "fxy", "fyy")


def _spec(case: dict) -> W.FieldSpec:
    kw = {k: v for k, v in case.items() if k not in ("kind", "seed")}
    fn = W.random_terrain_spec if case["kind"] == "terrain" else W.random_friction_spec
    return fn(case["seed"], **kw)


def _hex(values) -> list[str]:
    return [float(v).hex() for v in values]


@pytest.mark.parametrize("ref", REFERENCE["cases"], ids=lambda r: f"{r['case']['kind']}"
                         f"{r['case']['seed']}")
def test_specs_and_values_are_bit_identical_to_the_reference(ref):
    spec = _spec(ref["case"])
    assert list(spec.shape) == ref["shape"]
    assert hashlib.sha256(spec.knot_array().tobytes()).hexdigest() == ref["knots_sha256"]
    field = W.build_field(spec)
    assert _hex(W.spline_extremes(field)) == ref["extremes"]
    x = np.array([float.fromhex(v) for v in ref["x"]])
    y = np.array([float.fromhex(v) for v in ref["y"]])
    for name, values in zip(NAMES, field.evaluate(x, y, 2), strict=True):
        assert _hex(values) == ref["values"][name], name
    assert _hex(field.value(x, y)) == ref["value"]


@pytest.mark.parametrize("seed", range(6))
def test_extremes_equal_the_legacy_search(seed):
    rng = np.random.default_rng(seed)
    nx, ny = int(rng.integers(4, 12)), int(rng.integers(4, 40))
    knots = rng.uniform(0.0, 1.0, (nx, ny))
    if seed % 2:  # plateaus: many equal samples, ties in the candidate selection
        knots = np.round(knots * 2) / 2
    spec = W.FieldSpec(float(rng.uniform(50, 600)), float(rng.uniform(50, 3000)),
                       tuple(map(tuple, knots.tolist())))
    field = W.build_field(spec)
    assert _hex(W.spline_extremes(field)) == _hex(legacy_spline_extremes(field))
    flat = W.build_field(W.flat_spec(value=2.5))
    assert W.spline_extremes(flat) == legacy_spline_extremes(flat)


def test_height_grid_is_height_on_the_meshgrid_bit_for_bit():
    rng = np.random.default_rng(1)
    spec = W.random_terrain_spec(4, size_x_ft=700.0, size_y_ft=1900.0, knot_spacing_ft=60.0)
    field = W.build_field(spec)
    xs = np.concatenate([rng.uniform(-50, 750, 57), [0.0, 700.0, np.nan, 350.0]])  # unsorted
    ys = np.concatenate([rng.uniform(-50, 1950, 3001), [0.0, 1900.0, np.nan]])
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    want = field.height(gx, gy)
    got = field.height_grid(xs, ys)
    assert got.shape == want.shape and got.tobytes() == want.tobytes()
    tiny = spline.evaluate_grid(field._coef, xs[:1], ys[:2], field._hx, field._hy, field._ncx,
                                field._ncy)
    assert tiny.tobytes() == want[:1, :2].tobytes()


def test_smallest_is_the_stable_sort_prefix():
    rng = np.random.default_rng(2)
    for n in (1, 5, 8, 9, 100, 5000):
        for levels in (2, 5, 1000):
            v = rng.integers(0, levels, n).astype(float)
            for k in (1, 3, 8):
                assert W._smallest(v, k).tolist() == np.argsort(v, kind="stable")[:k].tolist()
