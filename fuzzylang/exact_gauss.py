"""Exact centroid of a max-aggregated set of gaussians of any means, sigmas and heights.

Term k's implied curve is ``c_k(y) = min(L_k, A_k g_k(y))`` with ``g_k`` the unit gaussian
``exp(-(y - m_k)^2 / (2 s_k^2))``: for min implication ``L_k = W_k`` (the clip level) and
``A_k = h_k`` (the height), for product implication ``L_k = inf`` and ``A_k = W_k h_k``.
The aggregated set ``mu = max_k c_k`` is made of pieces, each a plateau ``L_k`` or a tail
``A_k g_k``.  The piece on top can only change where two pieces are equal:

- a tail meets a plateau (including its own: the plateau edges),
  ``A_j g_j(y) = L_k``: ``y = m_j +- s_j sqrt(2 ln(A_j / L_k))``;
- two tails meet, ``A_j g_j = A_k g_k``: a quadratic in y (linear for equal sigmas), 0-2 roots.

With those points (and ``lo``, ``hi``) sorted, the top piece is fixed on each interval; it is
found at the interval's midpoint and integrated in closed form (plateau: a rectangle; tail:
erfc differences for the area, exp for the first moment).  :mod:`fuzzylang.exact` is the
faster special case of one sigma and height, where the top pieces come in mean order.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzylang.exact import _erf_diff
from fuzzylang.exact_pl import ordered_sum, pack_indices

_SQRT2 = math.sqrt(2.0)
_SQRT_HALF_PI = math.sqrt(math.pi / 2.0)


def _crossings(m, s, amp, level, active):
    """Candidate switch points, float[P, N] (NaN where a root does not exist or a spare slot
    takes part, so that a row's points do not depend on the batch's largest active count)."""
    out = []
    inv = 1.0 / (2.0 * s * s)  # [A, N]
    A = m.shape[0]
    for j in range(A):
        for k in range(A):  # tail of j meets the plateau of k (k == j: its own edges)
            reach = s[j] * np.sqrt(2.0 * np.log(amp[j] / level[k]))
            reach = np.where(active[j] & active[k], reach, np.nan)
            out += [m[j] - reach, m[j] + reach]
        for k in range(j + 1, A):  # two tails: qa y^2 + qb y + qc = 0
            qa = inv[j] - inv[k]
            qb = -2.0 * (inv[j] * m[j] - inv[k] * m[k])
            qc = inv[j] * m[j] ** 2 - inv[k] * m[k] ** 2 - np.log(amp[j] / amp[k])
            root = np.sqrt(qb * qb - 4.0 * qa * qc)
            linear = np.abs(qa) < 1e-12 * (inv[j] + inv[k])
            with np.errstate(all="ignore"):
                one = np.where(linear, -qc / qb, (-qb - root) / (2.0 * qa))
                two = np.where(linear, np.nan, (-qb + root) / (2.0 * qa))
            both = active[j] & active[k]
            out += [np.where(both, one, np.nan), np.where(both, two, np.nan)]
    return np.stack(out)


def _pick(term_values, top):
    """term_values[A, N] taken at each interval's top term ``top[1, N, I]`` -> [N, I]."""
    full = np.broadcast_to(term_values[:, :, None], term_values.shape + (top.shape[2],))
    return np.take_along_axis(full, top, axis=0)[0]


def centroid(W, means, sigmas, heights, lo: float, hi: float, implication: str = "min"):
    """Exact centroid of the max-aggregated implied gaussians over ``[lo, hi]``.

    Args:
        W: float[N, K] activation degrees (dimensionless).
        means, sigmas: float[K] term means and standard deviations (output units).
        heights: float[K] term heights (> 0).
        lo, hi: output universe.
        implication: "min" (clip at W) or "product" (scale by W).

    Returns:
        float[N] centroid (output units); NaN where every degree is 0.
    """
    from scipy.special import erfc

    W, index = pack_indices(np.asarray(W, dtype=float))
    m = np.asarray(means, dtype=float)[index]
    s = np.abs(np.asarray(sigmas, dtype=float))[index]
    h = np.asarray(heights, dtype=float)[index]
    active = W > 0.0
    if implication == "product":
        amp, level = np.where(active, W * h, 0.0), np.full_like(W, np.inf)
    else:
        amp, level = np.where(active, h, 0.0), W
    with np.errstate(all="ignore"):
        points = _crossings(m, s, amp, level, active)
        n = W.shape[1]
        points = np.concatenate([points, np.full((1, n), lo), np.full((1, n), hi)])
        points = np.where(np.isfinite(points), np.clip(points, lo, hi), lo)
        x = np.sort(points.T, axis=1)  # [N, M]
        a, b = x[:, :-1], x[:, 1:]
        mid = 0.5 * (a + b)
        tails = amp[:, :, None] * np.exp(-np.square(mid[None] - m[:, :, None])
                                         / (2.0 * np.square(s[:, :, None])))
        curves = np.minimum(level[:, :, None], tails)  # [A, N, I]
        top = np.argmax(curves, axis=0)[None]  # [1, N, I]: the piece on top per interval
        t_level, t_tail = _pick(level, top), np.take_along_axis(tails, top, axis=0)[0]
        t_m, t_s, t_amp = (_pick(v, top) for v in (m, s, amp))
        scale = 1.0 / (t_s * _SQRT2)
        za, zb = (a - t_m) * scale, (b - t_m) * scale
        tail_area = t_amp * t_s * _SQRT_HALF_PI * _erf_diff(za, zb, erfc)
        tail_mom = t_m * tail_area + t_amp * t_s * t_s * (np.exp(-za * za) - np.exp(-zb * zb))
        flat = t_level < t_tail  # the plateau is on top
        width = b - a
        area = np.where(width > 0.0, np.where(flat, t_level * width, tail_area), 0.0)
        moment = np.where(width > 0.0, np.where(flat, t_level * width * mid, tail_mom), 0.0)
        return ordered_sum(moment) / ordered_sum(area)
