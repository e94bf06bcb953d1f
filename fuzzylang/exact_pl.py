"""Exact centroid of a max-aggregated set of min-clipped triangles and trapezoids.

With piecewise-linear output terms (triangle, trapezoid, rectangle: any corners and heights),
min implication and max aggregation, the aggregated set

    mu(y) = max_k min(W_k, h_k T_k(y))

is itself piecewise linear.  Its corners lie among

- each clipped term's own corners: feet ``a``, ``d`` and the points where it reaches its clip
  level ``t = min(W, h)``: ``a + (b - a) t / h`` and ``d - (d - c) t / h``;
- the crossings of any two of the terms' lines (rising edge, plateau at ``t``, falling
  edge), all 3 x 3 of them per pair of terms, whether or not the crossing lies on both
  segments (a spare point only splits a linear piece in two);
- the universe bounds ``lo``, ``hi``.

Between consecutive candidates ``mu`` is linear, so two-point Gauss-Legendre quadrature on
each piece gives its area and first moment exactly (it integrates cubics exactly; ``y mu`` is
quadratic), and the Gauss points are interior, so vertical edges (shoulders, rectangles) need
no special value.  Only active terms (W > 0) take part, packed per sample as in
``fuzzylang.exact``.
"""

from __future__ import annotations

import math

import numpy as np

_GAUSS = 0.5 / math.sqrt(3.0)  # half-offset of the 2-point Gauss-Legendre nodes per width


def pack_indices(W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each sample's active terms first: (W_packed[A, N], term_index[A, N]); spare slots 0."""
    active = W > 0.0
    count = np.cumsum(active, axis=1)
    A = max(1, int(count[:, -1].max(initial=0)))
    rows, cols = np.nonzero(active)
    slot = count[rows, cols] - 1
    packed = np.zeros((A, W.shape[0]))
    index = np.zeros((A, W.shape[0]), dtype=np.intp)
    packed[slot, rows] = W[rows, cols]
    index[slot, rows] = cols
    return packed, index


def ordered_sum(values: np.ndarray) -> np.ndarray:
    """Row sums of ``values[N, M]``, column by column from +0.0 (float[N]).

    numpy's ``sum`` adds pairwise in blocks whose grouping depends on the length and layout,
    so a row padded with zeros (its batch has more active terms) or a single row could round
    differently; here zeros anywhere leave a row's sum unchanged, bit for bit.
    """
    total = np.zeros(values.shape[0])
    for i in range(values.shape[1]):
        total = total + values[:, i]
    return total


def _lines(a, b, c, d, h, top):
    """(intercept, slope) of each term's rising edge, plateau and falling edge: [3, A, N]."""
    with np.errstate(all="ignore"):
        rise = h / (b - a)
        fall = -h / (d - c)
    slope = np.stack([rise, np.zeros_like(top), fall])
    intercept = np.stack([-rise * a, top, -fall * d])
    return intercept, slope


def _candidates(a, b, c, d, h, top, lo: float, hi: float) -> np.ndarray:
    """Sorted candidate corners of the envelope, float[N, M], clipped to [lo, hi].

    Points of spare slots (top 0) are put at ``lo``: they then only add empty intervals, so a
    row's pieces do not depend on the batch's largest active count.
    """
    active = top > 0.0
    with np.errstate(all="ignore"):
        frac = top / h
        own = [np.where(active, p, np.nan) for p in (a, a + (b - a) * frac, d - (d - c) * frac,
                                                     d)]
        intercept, slope = _lines(a, b, c, d, h, top)
        crossings = []
        A = top.shape[0]
        for j in range(A):
            for k in range(j + 1, A):
                num = intercept[None, :, k] - intercept[:, None, j]  # [3, 3, N]
                den = slope[:, None, j] - slope[None, :, k]
                both = active[j] & active[k]
                crossings.append(np.where(both, num / den, np.nan).reshape(9, -1))
    n = top.shape[1]
    points = np.concatenate([np.concatenate(own, axis=0)] + crossings
                            + [np.full((1, n), lo), np.full((1, n), hi)], axis=0)
    points = np.where(np.isfinite(points), points, lo)
    return np.sort(np.clip(points, lo, hi).T, axis=1)


def _envelope(y, a, b, c, d, h, top):
    """max_k min(top_k, h_k T_k(y)) at points y[N, P]; term arrays [A, N]."""
    best = np.zeros_like(y)
    with np.errstate(all="ignore"):
        for k in range(top.shape[0]):
            ak, bk, ck, dk = (v[k][:, None] for v in (a, b, c, d))
            rising = np.where(bk > ak, (y - ak) / (bk - ak), y >= ak)
            falling = np.where(dk > ck, (dk - y) / (dk - ck), y <= dk)
            shape = np.clip(np.minimum(rising, falling), 0.0, 1.0)
            np.maximum(best, np.minimum(top[k][:, None], h[k][:, None] * shape), out=best)
    return best


def centroid(W: np.ndarray, corners: np.ndarray, heights: np.ndarray, lo: float, hi: float):
    """Exact centroid of ``max_k min(W_k, h_k T_k)`` over ``[lo, hi]``.

    Args:
        W: float[N, K] activation degrees (dimensionless).
        corners: float[4, K] trapezoid corners a <= b <= c <= d of each term (output units);
            a triangle is (a, b, b, c), a rectangle (s, s, e, e).
        heights: float[K] term heights (> 0).
        lo, hi: output universe.

    Returns:
        float[N] centroid (output units); NaN where every degree is 0.
    """
    W, index = pack_indices(np.asarray(W, dtype=float))
    a, b, c, d = (np.asarray(v, dtype=float)[index] for v in corners)
    h = np.asarray(heights, dtype=float)[index]
    top = np.minimum(W, h)
    x = _candidates(a, b, c, d, h, top, lo, hi)
    x1, x2 = x[:, :-1], x[:, 1:]
    mid, half = 0.5 * (x1 + x2), 0.5 * (x2 - x1)
    y1, y2 = mid - 2.0 * _GAUSS * half, mid + 2.0 * _GAUSS * half
    mu1, mu2 = np.split(_envelope(np.concatenate([y1, y2], axis=1), a, b, c, d, h, top), 2,
                        axis=1)
    with np.errstate(all="ignore"):
        area = half * mu1 + half * mu2
        moment = half * y1 * mu1 + half * y2 * mu2
        return ordered_sum(moment) / ordered_sum(area)


#: output shapes this module integrates, with their corners as a trapezoid.
PL_CORNERS = {
    "triangle": lambda p: (p[0], p[1], p[1], p[2]),
    "trapezoid": lambda p: tuple(p),
    "rectangle": lambda p: (min(p), min(p), max(p), max(p)),
}
