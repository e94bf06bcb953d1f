"""The pure-numpy bicubic spline against scipy's interpolating splines (reference engine)."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, RectBivariateSpline

from world import spline


@pytest.mark.parametrize("n", [4, 5, 9])
def test_slopes_match_scipy_not_a_knot(n):
    rng = np.random.default_rng(n)
    y = rng.normal(size=(n, 3))
    xs = np.arange(n) * 2.5
    m = spline.not_a_knot_slopes(y, 2.5)
    for k in range(3):
        ref = CubicSpline(xs, y[:, k], bc_type="not-a-knot")(xs, 1)
        np.testing.assert_allclose(m[:, k], ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("shape", [(4, 4), (6, 4), (11, 7)])
def test_bicubic_matches_rect_bivariate_spline(shape):
    rng = np.random.default_rng(sum(shape))
    knots = rng.uniform(0.0, 30.0, size=shape)
    hx, hy = 100.0, 50.0
    coef = spline.bicubic_coefficients(knots, hx, hy)
    xs, ys = np.arange(shape[0]) * hx, np.arange(shape[1]) * hy
    ref = RectBivariateSpline(xs, ys, knots, kx=3, ky=3, s=0)
    x = np.concatenate([rng.uniform(0, xs[-1], 2000), xs, np.full(shape[1], xs[-1])])
    y = np.concatenate([rng.uniform(0, ys[-1], 2000), np.zeros(shape[0]), ys])
    cell, t, s = spline.cell_coordinates(x, y, hx, hy, shape[0] - 1, shape[1] - 1)
    got = spline.evaluate(coef, cell, t, s, hx, hy, 2)
    derivs = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]
    for g, (dx, dy) in zip(got, derivs, strict=True):
        want = ref.ev(x, y, dx=dx, dy=dy)
        scale = 30.0 / (hx ** dx * hy ** dy)
        np.testing.assert_allclose(g, want, rtol=0, atol=1e-11 * scale)


def test_interpolates_knots_exactly_to_rounding():
    rng = np.random.default_rng(7)
    knots = rng.uniform(size=(5, 6))
    coef = spline.bicubic_coefficients(knots, 1.0, 1.0)
    gx, gy = np.meshgrid(np.arange(5.0), np.arange(6.0), indexing="ij")
    cell, t, s = spline.cell_coordinates(gx.ravel(), gy.ravel(), 1.0, 1.0, 4, 5)
    (f,) = spline.evaluate(coef, cell, t, s, 1.0, 1.0, 0)
    np.testing.assert_allclose(f, knots.ravel(), rtol=0, atol=1e-14)


def test_cubic_data_is_reproduced():
    # Not-a-knot splines reproduce cubics: p(x, y) = x^3 - 2 x y + y^2 exactly (to rounding).
    xs, ys = np.arange(5.0), np.arange(4.0)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    coef = spline.bicubic_coefficients(gx**3 - 2 * gx * gy + gy**2, 1.0, 1.0)
    x, y = np.array([0.3, 2.71, 3.9]), np.array([0.5, 1.25, 2.99])
    cell, t, s = spline.cell_coordinates(x, y, 1.0, 1.0, 4, 3)
    f, fx, fy, fxx, fxy, fyy = spline.evaluate(coef, cell, t, s, 1.0, 1.0, 2)
    np.testing.assert_allclose(f, x**3 - 2 * x * y + y**2, atol=1e-12)
    np.testing.assert_allclose(fx, 3 * x**2 - 2 * y, atol=1e-12)
    np.testing.assert_allclose(fy, -2 * x + 2 * y, atol=1e-12)
    np.testing.assert_allclose(fxx, 6 * x, atol=1e-11)
    np.testing.assert_allclose(fxy, -2.0, atol=1e-11)
    np.testing.assert_allclose(fyy, 2.0, atol=1e-11)


def test_nan_in_nan_out():
    coef = spline.bicubic_coefficients(np.ones((4, 4)), 1.0, 1.0)
    cell, t, s = spline.cell_coordinates(np.array([np.nan, 1.0]), np.array([1.0, 1.0]),
                                         1.0, 1.0, 3, 3)
    (f,) = spline.evaluate(coef, cell, t, s, 1.0, 1.0, 0)
    assert np.isnan(f[0]) and f[1] == 1.0
