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
:func:`centroid_one` is the same algorithm on Python floats for a single point.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzylang.exact_pl import pack_indices

_SQRT2 = math.sqrt(2.0)
_SQRT_HALF_PI = math.sqrt(math.pi / 2.0)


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
        float[N] centroid (output units); NaN where every degree is 0.
    """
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
        gain = W if product else 1.0
        area, moment = _clipped_gaussian_integral(left, right, W, m, d, sigma, height, gain)
        return moment.sum(axis=0) / area.sum(axis=0)


def _erf_diff(u, v):
    """erf(v) - erf(u) for u <= v without cancellation far out in the tails.

    Reflected so that the interval leans to the positive side, then erfc(u) - erfc(v): both
    terms are tiny where the plain difference of erf values near +-1 would lose digits.
    """
    from scipy.special import erfc  # here, not at import: an agent's single-point path
    # (math.erfc) must not pay scipy's start-up time

    flip = (u + v) < 0.0
    lo = np.where(flip, -v, u)
    hi = np.where(flip, -u, v)
    return erfc(lo) - erfc(hi)


def _erf_diff_one(u: float, v: float) -> float:
    """:func:`_erf_diff` on floats."""
    if u + v < 0.0:
        u, v = -v, -u
    return math.erfc(u) - math.erfc(v)


def _clipped_gaussian_integral(a, b, W, m, d, sigma, height, gain=1.0):
    """Area and first moment of ``min(W, gain height g)`` over ``[a, b]`` (a >= b -> 0).

    ``d`` is the plateau half-width (0: no plateau); ``gain`` scales the gaussian tails.
    """
    p_lo, p_hi = m - d, m + d  # plateau
    t1 = np.minimum(b, p_lo)  # left tail [a, t1]
    t2 = np.maximum(a, p_hi)  # right tail [t2, b]
    plateau = np.maximum(0.0, np.minimum(b, p_hi) - np.maximum(a, p_lo))
    scale = 1.0 / (sigma * _SQRT2)
    za, z1, z2, zb = ((v - m) * scale for v in (a, t1, t2, b))
    ga, g1, g2, gb = (np.exp(-np.square(z)) for z in (za, z1, z2, zb))
    left_ok = t1 > a
    right_ok = b > t2
    k_area = height * sigma * _SQRT_HALF_PI
    k_mom = height * sigma * sigma
    tail_area = np.where(left_ok, _erf_diff(za, z1), 0.0)
    tail_area = tail_area + np.where(right_ok, _erf_diff(z2, zb), 0.0)
    tail_mom = np.where(left_ok, ga - g1, 0.0) + np.where(right_ok, g2 - gb, 0.0)
    plateau_area = np.where(plateau > 0.0, W * plateau, 0.0)
    plateau_mid = 0.5 * (np.minimum(b, p_hi) + np.maximum(a, p_lo))
    plateau_mom = np.where(plateau > 0.0, plateau_area * plateau_mid, 0.0)
    area = gain * k_area * tail_area + plateau_area
    moment = gain * (m * k_area * tail_area + k_mom * tail_mom) + plateau_mom
    return area, moment


def centroid_one(W, means, sigma: float, height: float, lo: float, hi: float,
                 implication: str = "min") -> float:
    """:func:`centroid` for one point: ``W`` and ``means`` are sequences of the active terms.

    ``W`` must hold positive degrees only, in ascending-mean order (``means`` likewise).
    Returns NaN when ``W`` is empty.
    """
    n = len(W)
    if n == 0:
        return math.nan
    product = implication == "product"
    log_h = math.log(height)
    log_w = [math.log(w) for w in W]
    d = [0.0] * n if product else [sigma * math.sqrt(max(0.0, 2.0 * (log_h - lw)))
                                   for lw in log_w]
    left = [lo] * n
    right = [hi] * n
    for j in range(n):
        wj, mj = W[j], means[j]
        for k in range(j + 1, n):
            mid = 0.5 * (mj + means[k])
            if product:
                if means[k] > mj:
                    s = mid + sigma * sigma * (log_w[j] - log_w[k]) / (means[k] - mj)
                else:
                    s = math.inf if wj >= W[k] else -math.inf
            elif wj >= W[k]:
                s = mj + d[k]
                if s < mid:
                    s = mid
            else:
                s = means[k] - d[j]
                if s > mid:
                    s = mid
            if s < right[j]:
                right[j] = s
            if s > left[k]:
                left[k] = s
    scale = 1.0 / (sigma * _SQRT2)
    k_area = height * sigma * _SQRT_HALF_PI
    k_mom = height * sigma * sigma
    erf_diff, exp_ = _erf_diff_one, math.exp
    area = moment = 0.0
    for j in range(n):
        a, b = left[j], right[j]
        if a >= b:
            continue
        w, mj, dj = W[j], means[j], d[j]
        gain = w if product else 1.0
        p_lo, p_hi = mj - dj, mj + dj
        if a < p_lo:  # left tail [a, min(b, p_lo)]
            t = b if b < p_lo else p_lo
            za, zt = (a - mj) * scale, (t - mj) * scale
            ta = gain * k_area * erf_diff(za, zt)
            area += ta
            moment += mj * ta + gain * k_mom * (exp_(-za * za) - exp_(-zt * zt))
        if b > p_hi:  # right tail [max(a, p_hi), b]
            t = a if a > p_hi else p_hi
            zt, zb = (t - mj) * scale, (b - mj) * scale
            tb = gain * k_area * erf_diff(zt, zb)
            area += tb
            moment += mj * tb + gain * k_mom * (exp_(-zt * zt) - exp_(-zb * zb))
        u = a if a > p_lo else p_lo
        v = b if b < p_hi else p_hi
        if v > u and not product:
            area += w * (v - u)
            moment += w * (v - u) * 0.5 * (u + v)
    return moment / area if area > 0.0 else math.nan
