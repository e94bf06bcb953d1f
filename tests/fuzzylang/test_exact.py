"""The closed-form centroid against brute-force midpoint integration on 10^6 points."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzylang import exact, exact_gauss, exact_pl, terms

MEANS = np.linspace(-1.0, 1.0, 9)  # the paper's output terms
SIGMA = 0.1


def brute_centroid(W, means=MEANS, sigma=SIGMA, height=1.0, lo=-1.0, hi=1.0, n=10**6,
                   implication="min"):
    """Midpoint rule on n divisions of max_k min(W_k, height g_k) (or max_k W_k height g_k)."""
    x = lo + (np.arange(n) + 0.5) * ((hi - lo) / n)
    mu = np.zeros(n)
    for w, m in zip(W, means, strict=True):
        if w > 0:
            g = height * np.exp(-((x - m) ** 2) / (2 * sigma**2))
            mu = np.maximum(mu, w * g if implication == "product" else np.minimum(w, g))
    area = mu.sum()
    return float((x * mu).sum() / area) if area > 0 else math.nan


def _cases():
    rng = np.random.default_rng(20261213)
    cases = {
        "one active term": np.eye(9)[3] * 0.4,
        "one term at full strength": np.eye(9)[0],
        "ties between neighbours": np.array([0, 0, 0.6, 0.6, 0, 0, 0, 0, 0]),
        "all equal": np.full(9, 0.35),
        "all one": np.ones(9),
        "tiny strength": np.eye(9)[8] * 1e-9,
        "far apart": np.array([0.2, 0, 0, 0, 0, 0, 0, 0, 0.9]),
        "tall next to short": np.array([0, 0, 0, 1.0, 0.05, 0, 0, 0, 0]),
    }
    for i in range(8):
        w = rng.random(9)
        w[rng.random(9) < 0.5] = 0.0
        cases[f"random {i}"] = w
    return cases


CASES = _cases()


@pytest.mark.parametrize("name", list(CASES))
def test_closed_form_matches_brute_force(name):
    W = CASES[name]
    got = exact.centroid(W[None, :], MEANS, SIGMA, 1.0, -1.0, 1.0)[0]
    assert got == pytest.approx(brute_centroid(W), abs=1e-9)


@pytest.mark.parametrize("name", ["one active term", "ties between neighbours", "all equal",
                                  "far apart", "tall next to short", "random 0", "random 1"])
def test_product_implication_closed_form_matches_brute_force(name):
    W = CASES[name]
    got = exact.centroid(W[None, :], MEANS, SIGMA, 1.0, -1.0, 1.0, implication="product")[0]
    assert got == pytest.approx(brute_centroid(W, implication="product"), abs=1e-9)
    active = W > 0
    one = exact.centroid_one(list(W[active]), list(MEANS[active]), SIGMA, 1.0, -1.0, 1.0,
                             implication="product")
    assert one == pytest.approx(got, abs=1e-13)


def test_zero_strength_everywhere_is_nan():
    got = exact.centroid(np.zeros((3, 9)), MEANS, SIGMA, 1.0, -1.0, 1.0)
    assert np.isnan(got).all()
    assert math.isnan(exact.centroid_one([], [], SIGMA, 1.0, -1.0, 1.0))


def test_symmetric_set_has_centroid_at_zero():
    W = np.array([[0.3, 0.5, 0.1, 0.7, 0.2, 0.7, 0.1, 0.5, 0.3]])
    assert exact.centroid(W, MEANS, SIGMA, 1.0, -1.0, 1.0)[0] == pytest.approx(0.0, abs=1e-15)


def test_single_full_term_inside_range_has_its_mean():
    # a gaussian of sigma 0.1 at 0.25 is symmetric within [-1, 1] up to exp(-28): mean 0.25
    W = np.eye(9)[5][None, :]
    assert exact.centroid(W, MEANS, SIGMA, 1.0, -1.0, 1.0)[0] == pytest.approx(0.25, abs=1e-12)


def test_height_and_clip_above_height():
    # height 0.8 and a degree 0.9 above it: the set is the unclipped term, centroid its mean
    # truncated to [lo, hi]; a gaussian at -1 cut at -1 has centroid -1 + sigma sqrt(2/pi)
    W = np.eye(9)[0][None, :] * 0.9
    got = exact.centroid(W, MEANS, SIGMA, 0.8, -1.0, 1.0)[0]
    assert got == pytest.approx(-1.0 + SIGMA * math.sqrt(2 / math.pi), abs=1e-12)
    assert got == pytest.approx(brute_centroid(W[0], height=0.8), abs=1e-9)


def test_uneven_means_and_narrow_range():
    means = np.array([-0.7, -0.1, 0.05, 0.6])
    W = np.array([0.3, 0.8, 0.45, 0.6])
    got = exact.centroid(W[None, :], means, 0.2, 1.0, -0.5, 0.4)[0]
    want = brute_centroid(W, means=means, sigma=0.2, lo=-0.5, hi=0.4)
    assert got == pytest.approx(want, abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=9, max_size=9), st.integers(0, 8))
def test_single_point_version_equals_array_version(W, zero_from):
    W = np.array(W)
    W[zero_from:] *= W[zero_from:] > 0.5  # mix of zero and nonzero degrees
    got = exact.centroid(W[None, :], MEANS, SIGMA, 1.0, -1.0, 1.0)[0]
    active = W > 0
    one = exact.centroid_one(list(W[active]), list(MEANS[active]), SIGMA, 1.0, -1.0, 1.0)
    if math.isnan(got):
        assert math.isnan(one)
    else:
        assert one == pytest.approx(got, abs=1e-13)


def test_rows_are_independent_of_packing():
    # rows with different active counts are packed together; each must equal its own result
    W = np.array([CASES["one active term"], CASES["random 0"], CASES["all equal"]])
    together = exact.centroid(W, MEANS, SIGMA, 1.0, -1.0, 1.0)
    alone = [exact.centroid(w[None, :], MEANS, SIGMA, 1.0, -1.0, 1.0)[0] for w in W]
    np.testing.assert_allclose(together, alone, atol=1e-15)


# --- piecewise-linear terms (fuzzylang.exact_pl) ------------------------------------------------


def brute_pl(W, corners, heights, lo=-1.0, hi=1.0, n=10**6):
    x = lo + (np.arange(n) + 0.5) * ((hi - lo) / n)
    mu = np.zeros(n)
    for k, w in enumerate(W):
        if w > 0:
            mu = np.maximum(mu, np.minimum(w, heights[k] * terms.trapezoid(x, *corners[:, k])))
    return float((x * mu).sum() / mu.sum())


@pytest.mark.parametrize("seed", range(6))
def test_piecewise_linear_closed_form_matches_brute_force(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(2, 6))
    a = rng.uniform(-1.0, 0.6, k)
    widths = rng.uniform(0.05, 0.5, (3, k)) * [[1], [rng.random() > 0.5], [1]]
    corners = np.vstack([a, a + widths[0], a + widths[:2].sum(0), a + widths.sum(0)])
    heights = rng.uniform(0.3, 1.0, k)
    W = rng.random(k)
    got = exact_pl.centroid(W[None, :], corners, heights, -1.0, 1.0)[0]
    assert got == pytest.approx(brute_pl(W, corners, heights), abs=1e-9)


def test_piecewise_linear_vertical_edges_by_hand():
    # a rectangle [0.2, 0.6] clipped at 0.5: centroid 0.4; a left shoulder (-1, -1, -1, -0.5)
    # at full strength is a right triangle: centroid -1 + 0.5 / 3
    rect = np.array([[0.2], [0.2], [0.6], [0.6]])
    assert exact_pl.centroid(np.array([[0.5]]), rect, np.ones(1), -1, 1)[0] == pytest.approx(0.4)
    shoulder = np.array([[-1.0], [-1.0], [-1.0], [-0.5]])
    got = exact_pl.centroid(np.array([[1.0]]), shoulder, np.ones(1), -1, 1)[0]
    assert got == pytest.approx(-1 + 0.5 / 3, abs=1e-14)
    assert np.isnan(exact_pl.centroid(np.zeros((1, 1)), shoulder, np.ones(1), -1, 1)[0])


# --- gaussians of any sigma and height (fuzzylang.exact_gauss) -----------------------------------


def brute_gauss(W, means, sigmas, heights, implication, lo=-1.0, hi=1.0, n=10**6):
    x = lo + (np.arange(n) + 0.5) * ((hi - lo) / n)
    mu = np.zeros(n)
    for w, m, s, h in zip(W, means, sigmas, heights, strict=True):
        if w > 0:
            g = h * np.exp(-((x - m) ** 2) / (2 * s * s))
            mu = np.maximum(mu, w * g if implication == "product" else np.minimum(w, g))
    return float((x * mu).sum() / mu.sum())


@pytest.mark.parametrize("implication", ["min", "product"])
@pytest.mark.parametrize("seed", range(5))
def test_general_gaussian_closed_form_matches_brute_force(seed, implication):
    rng = np.random.default_rng(100 + seed)
    k = int(rng.integers(2, 6))
    means, sigmas = rng.uniform(-1, 1, k), rng.uniform(0.05, 0.5, k)
    heights, W = rng.uniform(0.3, 1.0, k), rng.random(k)
    W[0] = 0.0  # an inactive term among them
    got = exact_gauss.centroid(W[None, :], means, sigmas, heights, -1.0, 1.0, implication)[0]
    want = brute_gauss(W, means, sigmas, heights, implication)
    assert got == pytest.approx(want, abs=1e-9)


def test_general_gaussian_equals_the_one_sigma_special_case():
    W = np.array([CASES[name] for name in CASES])
    fast = exact.centroid(W, MEANS, SIGMA, 1.0, -1.0, 1.0)
    general = exact_gauss.centroid(W, MEANS, np.full(9, SIGMA), np.ones(9), -1.0, 1.0)
    np.testing.assert_allclose(general, fast, atol=1e-12)
