"""Defuzzifiers on a grid of ``resolution`` divisions, as fuzzylite 8 computes them.

The integral defuzzifiers take the aggregated membership sampled at the midpoints
``lo + (i + 1/2) (hi - lo) / resolution``, i = 0 .. resolution - 1 (fuzzylite's midpoint
rule), as ``mu[N, R]`` with the grid ``x[R]`` in output units, and return ``float[N]``:

- centroid: sum(x mu) / sum(mu);
- bisector: the mean of the grid points where |cumsum(mu) / sum(mu) - 1/2| is smallest;
- smallest/mean/largest of maximum: min/mean/max of the grid points where mu equals its
  (positive) maximum.

Sums over the grid are :func:`row_sum`, a fixed pairwise tree of elementwise additions, not
``mu @ x`` (BLAS picks kernels, and so the order of additions, by the number of rows) nor
``ndarray.sum`` (its pairwise blocking depends on the layout): a row's value is then the same
whatever the other rows of the call, down to the last bit.

A row whose set is empty (all zero) gives NaN, which the engine replaces by the output's default.
The weighted defuzzifiers (weighted average and sum) live in the engine because they need the
rule consequents, not a sampled set.
"""

from __future__ import annotations

import warnings

import numpy as np


def midpoints(lo: float, hi: float, resolution: int) -> np.ndarray:
    """The ``resolution`` midpoints of equal divisions of ``[lo, hi]``."""
    return lo + (np.arange(resolution) + 0.5) * ((hi - lo) / resolution)


def row_sum(values: np.ndarray) -> np.ndarray:
    """Sums of the rows of ``values[N, R]`` (R >= 1) by a fixed pairwise tree: float[N].

    Each level adds the first half of the columns to the second (an odd last column is
    carried over), so the order of additions depends on R only, never on N.
    """
    v = np.asarray(values, dtype=float)
    while v.shape[1] > 1:
        half = v.shape[1] // 2
        paired = v[:, :half] + v[:, half : 2 * half]
        v = np.concatenate([paired, v[:, 2 * half :]], axis=1) if v.shape[1] % 2 else paired
    return v[:, 0].copy()


def centroid(x: np.ndarray, mu: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        return row_sum(mu * x) / row_sum(mu)


def _mean_where(x: np.ndarray, chosen: np.ndarray) -> np.ndarray:
    """Mean of the grid points ``x[R]`` where ``chosen[N, R]`` (NaN where none is)."""
    with np.errstate(all="ignore"):
        return row_sum(np.where(chosen, x, 0.0)) / row_sum(chosen.astype(float))


def bisector(x: np.ndarray, mu: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        area = np.nancumsum(mu, axis=1)
        gap = np.abs(area / area[:, -1:] - 0.5)
        best = gap == gap.min(axis=1, keepdims=True)
        return _mean_where(x, best)


def _of_maximum(reduce):
    def defuzzify(x: np.ndarray, mu: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            top = (mu > 0.0) & (mu == mu.max(axis=1, keepdims=True))
            if reduce is None:
                return _mean_where(x, top)
            return reduce(np.where(top, x, np.nan), axis=1)

    return defuzzify


smallest_of_maximum = _of_maximum(np.nanmin)
mean_of_maximum = _of_maximum(None)
largest_of_maximum = _of_maximum(np.nanmax)

#: integral defuzzifier name -> f(x[R], mu[N, R]) -> float[N].
INTEGRAL = {
    "centroid": centroid,
    "bisector": bisector,
    "mean_of_maximum": mean_of_maximum,
    "smallest_of_maximum": smallest_of_maximum,
    "largest_of_maximum": largest_of_maximum,
}
WEIGHTED = ("weighted_average", "weighted_sum")
