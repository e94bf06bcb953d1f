"""Closed-form centroid of a max-aggregated set of min-clipped gaussians (the paper's case).

The aggregated output set of a Mamdani system with min implication and max aggregation is

    mu(y) = max_k min(W_k, h g_k(y)),    g_k(y) = exp(-(y - m_k)^2 / (2 sigma^2)),

where ``W_k`` is term k's activation degree (the largest degree of the rules concluding it) and
all terms share one ``sigma`` and one height ``h``.  Its centroid is found without sampling:

*Single crossing.*  Sort the terms by mean.  For j < k the set where term j's clipped curve
``c_j`` is at least ``c_k`` is a half-line (-inf, s_jk]: left of the midpoint
``(m_j + m_k) / 2`` the curve with the larger clip level wins outright (both of its arguments are
larger), and past it the winner changes exactly once, at

    s_jk = max(mid, m_j + sigma D(W_k))   if W_j >= W_k,
    s_jk = min(mid, m_k - sigma D(W_j))   otherwise,         D(w) = sqrt(2 ln(h / w)),

the point where the falling tail of j meets the plateau of k (or vice versa), or the midpoint.
Every pair switching once, in mean order, term j is the upper envelope exactly on

    [max_{i<j} s_ij, min_{k>j} s_jk] intersected with [lo, hi],

an interval that may be empty.  On it, ``c_j`` is its left gaussian tail, its plateau
``[m_j - sigma D(W_j), m_j + sigma D(W_j)]`` at height W_j, and its right tail, each integrated
in closed form (erfc differences for the area, exp for the first moment).  Zero degrees give
D = inf and an empty interval, so inactive terms drop out on their own; all-zero degrees give
0/0 = NaN, the "no rule fired" value.

:func:`centroid` works on arrays ``W[N, K]`` after packing each sample's active terms first
(:func:`pack_active`, term-major so every pairwise step is one contiguous vector operation),
so the pairwise work is ``A (A - 1) / 2`` for the ``A`` active terms, not ``K^2``;
:func:`centroid_one` is the same sequence of operations on Python floats for a single point,
so both give the same bits (numpy's exp and log in both; scipy's erfc algorithm, which
``fuzzylang.erfc`` reproduces on floats without importing scipy).
"""

from __future__ import annotations

import math

import numpy as np

from fuzzylang.erfc import erfc_float
from fuzzylang.exact_pl import pack_indices

_SQRT2 = math.sqrt(2.0)
_SQRT_HALF_PI = math.sqrt(math.pi / 2.0)
_INF = math.inf


def pack_active(W: np.ndarray, means: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each sample's nonzero degrees first, in mean order, as term-major ``[A, N]`` arrays.

    Args:
        W: float[N, K] term degrees, columns sorted by term mean.
        means: float[K] term means (output units), ascending.

    Returns:
        (W_packed[A, N], means_packed[A, N]) with ``A`` the largest active count of any
        sample (at least 1); unused slots hold degree 0 (they then drop out, whatever
        their mean: here the first term's).
    """
    packed_w, index = pack_indices(W)
    return packed_w, means[index]


def centroid(W: np.ndarray, means, sigma: float, height: float, lo: float, hi: float,
             implication: str = "min"):
    """Exact centroid of ``max_k min(W_k, height * g_k)`` over ``[lo, hi]``.

    With ``implication="product"`` the set is ``max_k W_k height g_k`` instead: scaled
    gaussians of one sigma also cross once per pair, at
    ``mid + sigma^2 ln(W_j / W_k) / (m_k - m_j)``, and have no plateau.

    Args:
        W: float[N, K] activation degrees in [0, 1], columns in ascending-mean order.
        means: float[K] ascending term means (output units).
        sigma: common standard deviation of the terms (output units, > 0).
        height: common term height (dimensionless, > 0).
        lo, hi: output universe (output units).
        implication: "min" (clipping) or "product" (scaling).

    Returns:
        float[N] centroid (output units); NaN where every degree is 0.  A row's value does
        not depend on the other rows and equals :func:`centroid_one` on it, bit for bit.
    """
    from scipy.special import erfc  # here, not at import: the single-point path (which
    # computes the same function with fuzzylang.erfc) must not pay scipy's start-up time

    W, m = pack_active(np.asarray(W, dtype=float), np.asarray(means, dtype=float))
    product = implication == "product"
    with np.errstate(all="ignore"):
        log_w = np.log(W)
        d = np.zeros_like(W) if product else (
            sigma * np.sqrt(np.maximum(0.0, 2.0 * (math.log(height) - log_w))))  # [A, N]
        left = np.full_like(W, lo)  # L_k = max(lo, max_{j<k} s_jk)
        right = np.full_like(W, hi)  # R_j = min(hi, min_{k>j} s_jk)
        A = W.shape[0]
        for j in range(A):
            for k in range(j + 1, A):
                mid = 0.5 * (m[j] + m[k])
                if product:
                    s = mid + sigma * sigma * (log_w[j] - log_w[k]) / (m[k] - m[j])
                    # a spare slot (W = 0, any mean) loses; equal means: the larger W wins
                    undefined = (W[k] == 0.0) | (W[j] == 0.0) | ~np.isfinite(s)
                    s = np.where(undefined, np.where(W[j] >= W[k], np.inf, -np.inf), s)
                else:
                    s = np.where(W[j] >= W[k], np.maximum(mid, m[j] + d[k]),
                                 np.minimum(mid, m[k] - d[j]))
                np.minimum(right[j], s, out=right[j])
                np.maximum(left[k], s, out=left[k])
        area, moment = _slot_integrals(left, right, W, m, d, sigma, height, product, erfc)
        active = W > 0.0
        area, moment = np.where(active, area, 0.0), np.where(active, moment, 0.0)
        total_area, total_moment = 0.0 + area[0], 0.0 + moment[0]  # slot by slot from +0.0:
        for j in range(1, A):  # the spare slots add +0.0, which changes no sum
            total_area += area[j]
            total_moment += moment[j]
        return total_moment / total_area


def _slot_integrals(a, b, W, m, d, sigma, height, product, erfc):
    """Area and first moment of each slot's curve over its interval ``[a, b]`` (a >= b: 0).

    The curve is ``min(W, gain height g)`` with plateau half-width ``d`` (0: no plateau),
    ``gain = W`` for product implication, else 1.  Elementwise only, so every row is
    independent; :func:`_slot_integral_one` is the same sequence of operations on floats.
    """
    p_lo, p_hi = m - d, m + d  # plateau
    t1 = np.minimum(b, p_lo)  # left tail [a, t1]
    t2 = np.maximum(a, p_hi)  # right tail [t2, b]
    u, v = np.maximum(a, p_lo), np.minimum(b, p_hi)  # plateau part [u, v]
    scale = 1.0 / (sigma * _SQRT2)
    za, z1, z2, zb = ((x - m) * scale for x in (a, t1, t2, b))
    ga, g1, g2, gb = (np.exp(-np.square(z)) for z in (za, z1, z2, zb))
    left_ok = t1 > a
    right_ok = b > t2
    flat_ok = (v - u > 0.0) & (not product)
    k_area = height * sigma * _SQRT_HALF_PI
    k_mom = height * sigma * sigma
    tail_area = (np.where(left_ok, _erf_diff(za, z1, erfc), 0.0)
                 + np.where(right_ok, _erf_diff(z2, zb, erfc), 0.0))
    tail_mom = np.where(left_ok, ga - g1, 0.0) + np.where(right_ok, g2 - gb, 0.0)
    plateau_area = np.where(flat_ok, W * (v - u), 0.0)
    plateau_mom = np.where(flat_ok, plateau_area * (0.5 * (u + v)), 0.0)
    gain = W if product else 1.0
    area = gain * k_area * tail_area + plateau_area
    moment = gain * (m * k_area * tail_area + k_mom * tail_mom) + plateau_mom
    return area, moment


def _erf_diff(u, v, erfc):
    """erf(v) - erf(u) for u <= v without cancellation far out in the tails.

    Reflected so that the interval leans to the positive side, then erfc(u) - erfc(v): both
    terms are tiny where the plain difference of erf values near +-1 would lose digits.
    """
    flip = (u + v) < 0.0
    return erfc(np.where(flip, -v, u)) - erfc(np.where(flip, -u, v))


def _erf_diff_one(u: float, v: float) -> float:
    """:func:`_erf_diff` on floats."""
    if u + v < 0.0:
        u, v = -v, -u
    return erfc_float(u) - erfc_float(v)


def centroid_one(W, means, sigma: float, height: float, lo: float, hi: float,
                 implication: str = "min") -> float:
    """:func:`centroid` for one point: ``W`` and ``means`` are sequences of the active terms.

    ``W`` must hold positive degrees only, in ascending-mean order (``means`` likewise).
    Returns NaN when ``W`` is empty.  The same operations as :func:`centroid` on Python floats
    (exp and log through numpy, whose kernels differ from the C library's; minima and maxima
    as numpy's, which keep the second operand on a tie), so the result equals
    :func:`centroid`'s row bit for bit.
    """
    n = len(W)
    if n == 0:
        return math.nan
    product = implication == "product"
    log_h = math.log(height)
    log_w = np.log(W).tolist()  # numpy's log, as the vectorized path (not math.log)
    d = [0.0] * n if product else [sigma * math.sqrt(_max(0.0, 2.0 * (log_h - lw)))
                                   for lw in log_w]
    left = [lo] * n
    right = [hi] * n
    for j in range(n):
        wj, mj = W[j], means[j]
        for k in range(j + 1, n):
            mid = 0.5 * (mj + means[k])
            if product:
                s = _INF if wj >= W[k] else -_INF
                if means[k] != mj:
                    t = mid + sigma * sigma * (log_w[j] - log_w[k]) / (means[k] - mj)
                    if math.isfinite(t):
                        s = t
            elif wj >= W[k]:
                s = _max(mid, mj + d[k])
            else:
                s = _min(mid, means[k] - d[j])
            right[j] = _min(right[j], s)
            left[k] = _max(left[k], s)
    scale = 1.0 / (sigma * _SQRT2)
    pieces, args = [], []
    for j in range(n):  # as _slot_integrals, slot by slot
        a, b, m, dj = left[j], right[j], means[j], d[j]
        p_lo, p_hi = m - dj, m + dj
        t1, t2 = _min(b, p_lo), _max(a, p_hi)
        z = ((a - m) * scale, (t1 - m) * scale, (t2 - m) * scale, (b - m) * scale)
        pieces.append((z, t1 > a, b > t2, _max(a, p_lo), _min(b, p_hi)))
        args += [-(zi * zi) for zi in z]
    g = np.exp(args).tolist()  # numpy's exp, as the vectorized path
    k_area = height * sigma * _SQRT_HALF_PI
    k_mom = height * sigma * sigma
    total_area = total_moment = 0.0
    for j, ((za, z1, z2, zb), left_ok, right_ok, u, v) in enumerate(pieces):
        ga, g1, g2, gb = g[4 * j : 4 * j + 4]
        w, m = W[j], means[j]
        flat_ok = v - u > 0.0 and not product
        tail_area = ((_erf_diff_one(za, z1) if left_ok else 0.0)
                     + (_erf_diff_one(z2, zb) if right_ok else 0.0))
        tail_mom = ((ga - g1) if left_ok else 0.0) + ((g2 - gb) if right_ok else 0.0)
        plateau_area = w * (v - u) if flat_ok else 0.0
        plateau_mom = plateau_area * (0.5 * (u + v)) if flat_ok else 0.0
        gain = w if product else 1.0
        total_area += gain * k_area * tail_area + plateau_area
        total_moment += gain * (m * k_area * tail_area + k_mom * tail_mom) + plateau_mom
    if total_area == 0.0:  # as numpy divides (the batched path): 0/0 NaN, x/0 inf
        with np.errstate(all="ignore"):
            return float(np.float64(total_moment) / total_area)
    return total_moment / total_area


def _min(a: float, b: float) -> float:
    """``np.minimum`` on floats (NaN propagates, a tie gives ``b``)."""
    return a if a < b or a != a else b


def _max(a: float, b: float) -> float:
    """``np.maximum`` on floats (NaN propagates, a tie gives ``b``)."""
    return a if a > b or a != a else b
