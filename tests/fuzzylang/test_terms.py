"""Membership functions: values derived by hand at characteristic points, NaN, inverses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzylang import model, terms

E = math.exp

# (shape, params, x, expected membership) -- each worked out from the shape's definition.
HAND_VALUES = [
    ("triangle", (0, 0.5, 1), 0.25, 0.5),
    ("triangle", (0, 0.5, 1), 0.5, 1.0),
    ("triangle", (0, 0.5, 1), 0.9, 0.2),
    ("triangle", (0, 0.5, 1), 1.0, 0.0),
    ("triangle", (0, 0.5, 1), -0.1, 0.0),
    ("triangle", (0, 0, 1), 0.0, 1.0),  # peak on the left foot
    ("triangle", (-math.inf, 0, 1), -1e9, 1.0),  # open shoulder
    ("trapezoid", (-1.2, -1.2, -1.2, -0.9), -1.2, 1.0),  # the paper's NVL shoulder
    ("trapezoid", (-1.2, -1.2, -1.2, -0.9), -1.05, 0.5),
    ("trapezoid", (-1.2, -1.2, -1.2, -0.9), -1.21, 0.0),
    ("trapezoid", (-1.35, -1.35, -0.2, 0.2), 0.0, 0.5),  # the paper's VInc
    ("trapezoid", (2, 2.5, 3, 3), 2.25, 0.5),
    ("trapezoid", (2, 2.5, 3, 3), 3.0, 1.0),
    ("rectangle", (1, 0), 0.5, 1.0),
    ("rectangle", (0, 1), 1.5, 0.0),
    ("gaussian", (0.25, 0.1), 0.35, E(-0.5)),
    ("gaussian2", (0, 1, 2, 0.5), 1.0, 1.0),  # flat between the means
    ("gaussian2", (0, 1, 2, 0.5), -1.0, E(-0.5)),
    ("gaussian2", (0, 1, 2, 0.5), 2.5, E(-0.5)),
    ("bell", (0, 2, 3), 2.0, 0.5),
    ("bell", (0, 2, 3), 0.0, 1.0),
    ("sigmoid", (1, 5), 1.0, 0.5),
    ("sigmoid", (0, 2), 1.0, 1 / (1 + E(-2))),
    ("sigmoid_difference", (0, 10, 5, 10), 0.0, abs(0.5 - 1 / (1 + E(50)))),
    ("sigmoid_product", (0, 10, 5, -10), 0.0, 0.5 / (1 + E(-50))),
    ("s_shape", (0, 1), 0.5, 0.5),
    ("s_shape", (0, 1), 0.25, 0.125),
    ("s_shape", (0, 1), 0.75, 0.875),
    ("z_shape", (0, 1), 0.25, 0.875),
    ("z_shape", (0, 1), 2.0, 0.0),
    ("pi_shape", (0, 1, 2, 3), 1.5, 1.0),
    ("pi_shape", (0, 1, 2, 3), 0.5, 0.5),
    ("ramp", (0, 2), 0.5, 0.25),
    ("ramp", (2, 0), 0.5, 0.75),
    ("ramp", (0, 2), 3.0, 1.0),
    ("spike", (0, 1), 0.1, E(-1)),
    ("cosine", (0, 2), 0.0, 1.0),
    ("cosine", (0, 2), 0.5, 0.5),
    ("cosine", (0, 2), 1.5, 0.0),
    ("concave", (0.5, 1), 0.5, 0.5),
    ("concave", (0.5, 1), 2.0, 1.0),
    ("arc", (0, 1), 0.0, 0.0),
    ("arc", (0, 1), 1.0, 1.0),
    ("arc", (0, 1), 0.5, math.sqrt(0.75)),
    ("semi_ellipse", (0, 2), 1.0, 1.0),
    ("semi_ellipse", (0, 2), 0.0, 0.0),
    ("binary", (0, 1), 0.0, 1.0),
    ("binary", (0, 1), -0.1, 0.0),
    ("binary", (0, -1), -0.1, 1.0),
]


@pytest.mark.parametrize(("shape", "params", "x", "expected"), HAND_VALUES)
def test_hand_values(shape, params, x, expected):
    assert terms.membership(shape, x, params) == pytest.approx(expected, abs=1e-12)


def test_discrete_interpolates_and_holds_its_end_values():
    pts = (0.0, 0.0, 1.0, 1.0, 3.0, 0.5)
    got = terms.membership("discrete", [-1.0, 0.5, 2.0, 4.0], pts)
    np.testing.assert_allclose(got, [0.0, 0.5, 0.75, 0.5])


@pytest.mark.parametrize("shape", sorted(terms.ARITY.keys() - {"constant"}))
def test_nan_in_gives_nan_out_and_height_scales(shape):
    params = {2: (0.2, 0.9), 3: (0.1, 0.5, 0.9), 4: (0.1, 0.3, 0.6, 0.9)}[terms.ARITY[shape]]
    x = np.array([np.nan, 0.4, 0.55])
    full = terms.membership(shape, x, params)
    half = terms.membership(shape, x, params, height=0.5)
    assert np.isnan(full[0]) and np.isnan(half[0])
    np.testing.assert_allclose(half[1:], 0.5 * full[1:])


def test_ramp_with_equal_ends_is_nan():
    assert np.isnan(terms.membership("ramp", 0.3, (1.0, 1.0)))


@pytest.mark.parametrize(
    ("a", "b", "c"), [(0, 0.5, 1), (-1.2, -0.9, -0.6), (0.3, 0.6, 0.9), (-2, 1, 1.5)]
)
def test_triangle_fast_formula_equals_fuzzylite_branches(a, b, c):
    # the strictly-ordered fast path against the branch form (x = b is exactly 1, feet 0)
    x = np.concatenate([np.linspace(a - 1, c + 1, 2001), [a, b, c]])
    rising, falling = (x - a) / (b - a), (c - x) / (c - b)
    want = np.where((x < a) | (x > c), 0.0, np.where(x == b, 1.0, np.where(x < b, rising, falling)))
    np.testing.assert_allclose(terms.triangle(x, a, b, c), want, atol=1e-15)
    assert terms.triangle(np.array(b), a, b, c) == 1.0


def test_trapezoid_fast_formula_equals_fuzzylite_branches():
    a, b, c, d = -1.35, -0.2, 0.2, 1.0
    x = np.concatenate([np.linspace(-2, 2, 4001), [a, b, c, d]])
    top = (b <= x) & (x <= c)
    want = np.where((x < a) | (x > d), 0.0,
                    np.where(top, 1.0, np.where(x < b, (x - a) / (b - a), (d - x) / (d - c))))
    np.testing.assert_allclose(terms.trapezoid(x, a, b, c, d), want, atol=1e-15)


def test_vectorized_parameters_broadcast_per_term():
    x = np.array([[0.25], [0.75]])
    got = terms.triangle(x, np.array([0.0, 0.5]), np.array([0.5, 1.0]), np.array([1.0, 1.5]))
    np.testing.assert_allclose(got, [[0.5, 0.0], [0.5, 0.5]])


@pytest.mark.parametrize(
    ("shape", "params"),
    [
        ("ramp", (0.0, 0.25)),
        ("ramp", (0.6, 0.4)),
        ("sigmoid", (0.5, -30.0)),
        ("sigmoid", (0.13, 30.0)),
        ("s_shape", (0.0, 0.25)),
        ("z_shape", (0.3, 0.6)),
        ("concave", (0.24, 0.25)),
        ("concave", (0.5, 0.4)),
        ("arc", (0.0, 1.0)),
        ("arc", (1.0, 0.2)),
    ],
)
@pytest.mark.parametrize("height", [1.0, 0.8])
def test_inverse_membership_inverts(shape, params, height):
    y = np.linspace(0.05, 0.95, 19) * height
    x = terms.INVERSE[shape](y, height, *params)
    np.testing.assert_allclose(terms.membership(shape, x, params, height), y, atol=1e-9)


def test_registry_covers_every_shape_of_the_model():
    evaluated_by_engine = {"constant", "linear", "function"}
    assert set(terms.MEMBERSHIP) == set(model.TERM_SHAPES) - evaluated_by_engine
    assert set(terms.INVERSE) <= set(terms.MEMBERSHIP)
