"""Defuzzifiers on a grid of ``resolution`` divisions, as fuzzylite 8 computes them.

The integral defuzzifiers take the aggregated membership sampled at the midpoints
``lo + (i + 1/2) (hi - lo) / resolution``, i = 0 .. resolution - 1 (fuzzylite's midpoint
rule), as ``mu[N, R]`` with the grid ``x[R]`` in output units, and return ``float[N]``:

- centroid: sum(x mu) / sum(mu);
- bisector: the mean of the grid points where |cumsum(mu) / sum(mu) - 1/2| is smallest;
- smallest/mean/largest of maximum: min/mean/max of the grid points where mu equals its
  (positive) maximum.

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


def centroid(x: np.ndarray, mu: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        return (mu @ x) / mu.sum(axis=1)


def bisector(x: np.ndarray, mu: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        area = np.nancumsum(mu, axis=1)
        gap = np.abs(area / area[:, -1:] - 0.5)
        best = gap == gap.min(axis=1, keepdims=True)
        return np.nanmean(np.where(best, x, np.nan), axis=1)


def _of_maximum(reduce):
    def defuzzify(x: np.ndarray, mu: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            top = (mu > 0.0) & (mu == mu.max(axis=1, keepdims=True))
            return reduce(np.where(top, x, np.nan), axis=1)

    return defuzzify


smallest_of_maximum = _of_maximum(np.nanmin)
mean_of_maximum = _of_maximum(np.nanmean)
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
