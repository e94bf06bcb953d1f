"""Membership functions: one small vectorized function per term shape of ``fuzzylang.model``.

Every function takes ``x`` (any array, in the variable's units) and the shape's parameters (floats
or arrays that broadcast against ``x``, in the order of :data:`fuzzylang.model.TERM_SHAPES`) and
returns the membership degree *before* the term's height is applied.  The formulas, including the
values exactly at corners and outside the support, follow fuzzylite 8 so that imported FLL
engines reproduce its tables; NaN in gives NaN out (the engine applies that rule once for all
shapes, see :func:`membership`).

``constant``, ``linear`` and ``function`` terms depend on more than ``x`` (the inputs, a
formula) and are evaluated by the engine; ``discrete`` takes its point list as one array.

:data:`MEMBERSHIP` maps each shape name to its function and is built from this module, so a new
shape is one new function plus its name in ``TERM_SHAPES``.  :data:`INVERSE` holds the inverse
membership (Tsukamoto consequents) of the monotonic shapes.
"""

from __future__ import annotations

import numpy as np

_INF = np.inf


def _strictly_ordered(*params) -> bool:
    """True when every parameter is finite and each is strictly below the next."""
    values = np.asarray(np.broadcast_arrays(*params), dtype=float)
    return bool(np.isfinite(values).all() and (np.diff(values, axis=0) > 0).all())


def _ordered_finite(*params) -> bool:
    """True when every parameter is finite and none is above the next."""
    values = np.asarray(np.broadcast_arrays(*params), dtype=float)
    return bool(np.isfinite(values).all() and (np.diff(values, axis=0) >= 0).all())


def triangle(x, a, b, c):
    """Triangle with feet ``a``, ``c`` and peak ``b`` (value 1 at ``x == b``)."""
    if _strictly_ordered(a, b, c):  # same values, fewer passes: (b - a) / (b - a) == 1 exactly
        return np.maximum(0.0, np.minimum((x - a) / (b - a), (c - x) / (c - b)))
    rising = (x - a) / (b - a)
    falling = (c - x) / (c - b)
    peak = (x == b) | ((a == -_INF) & (x < b)) | ((c == _INF) & (x > b))
    inner = np.where(peak, 1.0, np.where(x < b, rising, np.where(x > b, falling, np.nan)))
    return np.where((x < a) | (x > c), 0.0, inner)


def trapezoid(x, a, b, c, d):
    """Trapezoid with feet ``a``, ``d`` and shoulders ``b..c``."""
    if _ordered_finite(a, b, c, d):  # same values as the branches below, fewer passes
        up, down = b > a, d > c
        rising = np.where(up, (x - a) / np.where(up, b - a, 1.0), x >= a)
        falling = np.where(down, (d - x) / np.where(down, d - c, 1.0), x <= d)
        return np.maximum(0.0, np.minimum(np.minimum(rising, 1.0), falling))
    top = ((b <= x) & (x <= c)) | ((a == -_INF) & (x < b)) | ((d == _INF) & (x > c))
    rising = (x - a) / (b - a)
    falling = (d - x) / (d - c)
    inner = np.where(top, 1.0, np.where(x < b, rising, np.where(x > c, falling, np.nan)))
    return np.where((x < a) | (x > d), 0.0, inner)


def rectangle(x, start, end):
    """1 on ``[min(start, end), max(start, end)]``, 0 elsewhere."""
    lo, hi = np.minimum(start, end), np.maximum(start, end)
    return ((lo <= x) & (x <= hi)).astype(float)


def gaussian(x, mean, sigma):
    """exp(-(x - mean)^2 / (2 sigma^2))."""
    return np.exp(-np.square(x - mean) / (2.0 * np.square(sigma)))


def gaussian2(x, mean1, sigma1, mean2, sigma2):
    """Two-sided gaussian: left tail of (mean1, sigma1), 1 between the means, right tail of 2."""
    left = np.where(x < mean1, gaussian(x, mean1, sigma1), 1.0)
    right = np.where(x > mean2, gaussian(x, mean2, sigma2), 1.0)
    return left * right


def bell(x, center, width, slope):
    """Generalized bell 1 / (1 + |(x - center) / width|^(2 slope))."""
    return 1.0 / (1.0 + np.power(np.abs((x - center) / width), 2.0 * slope))


def sigmoid(x, inflection, slope):
    """Logistic 1 / (1 + exp(-slope (x - inflection)))."""
    return 1.0 / (1.0 + np.exp(-slope * (x - inflection)))


def sigmoid_difference(x, left, rising, right, falling):
    """|s(x; left, rising) - s(x; right, falling)| (fuzzylite takes the absolute value)."""
    return np.abs(sigmoid(x, left, rising) - sigmoid(x, right, falling))


def sigmoid_product(x, left, rising, right, falling):
    """s(x; left, rising) * s(x; right, falling)."""
    return sigmoid(x, left, rising) * sigmoid(x, right, falling)


def s_shape(x, start, end):
    """Smooth step from 0 at ``start`` to 1 at ``end`` (two parabolas)."""
    span = end - start
    first = 2.0 * np.square((x - start) / span)
    second = 1.0 - 2.0 * np.square((x - end) / span)
    upper = np.where(x < end, second, 1.0)
    return np.where(x <= start, 0.0, np.where(x <= 0.5 * (start + end), first, upper))


def z_shape(x, start, end):
    """Smooth step from 1 at ``start`` down to 0 at ``end``."""
    span = end - start
    first = 1.0 - 2.0 * np.square((x - start) / span)
    second = 2.0 * np.square((x - end) / span)
    lower = np.where(x < end, second, 0.0)
    return np.where(x <= start, 1.0, np.where(x < 0.5 * (start + end), first, lower))


def pi_shape(x, bottom_left, top_left, top_right, bottom_right):
    """S-shape over ``bottom_left..top_left`` times Z-shape over ``top_right..bottom_right``."""
    return s_shape(x, bottom_left, top_left) * z_shape(x, top_right, bottom_right)


def ramp(x, start, end):
    """Linear from 0 at ``start`` to 1 at ``end`` (either direction); NaN when start == end."""
    up, down = start < end, start > end
    rising = (x - start) / (end - start)
    falling = (start - x) / (start - end)
    saturated = (up & (x >= end)) | (down & (x <= end))
    inner = np.where(down & (end < x) & (x < start), falling, saturated.astype(float))
    value = np.where(up & (end > x) & (x > start), rising, inner)
    return np.where(up == down, np.nan, value)


def spike(x, center, width):
    """exp(-|10 (x - center) / width|)."""
    return np.exp(-np.abs(10.0 / width * (x - center)))


def cosine(x, center, width):
    """Raised cosine of total width ``width`` centred at ``center``; 0 outside."""
    within = (x >= center - 0.5 * width) & (x <= center + 0.5 * width) & np.isfinite(x)
    value = 0.5 * (1.0 + np.cos(2.0 / width * np.pi * (x - center)))
    return np.where(within, value, 0.0)


def concave(x, inflection, end):
    """Concave rise (inflection <= end) or fall towards 1 at ``end``; 0.5 at the inflection."""
    increasing = (inflection <= end) & (x < end)
    decreasing = (inflection >= end) & (x > end)
    rise = (end - inflection) / (2.0 * end - inflection - x)
    fall = (inflection - end) / (inflection - 2.0 * end + x)
    return np.where(increasing, rise, np.where(decreasing, fall, 1.0))


def arc(x, start, end):
    """Quarter circle from 0 at ``start`` to 1 at ``end`` (fuzzylite's Arc), 1 beyond ``end``."""
    radius = end - start
    left, right = start > end, start < end
    on_arc = (left & (end <= x) & (x <= start)) | (right & (start <= x) & (x <= end))
    value = np.sqrt(np.square(radius) - np.square(x - end)) / np.abs(radius)
    beyond = ((left & (x < end)) | (right & (x > end))).astype(float)
    return np.where(on_arc, value, beyond)


def semi_ellipse(x, start, end):
    """Upper half of the ellipse spanning ``[start, end]`` with height 1."""
    lo, hi = np.minimum(start, end), np.maximum(start, end)
    radius = 0.5 * (hi - lo)
    centre = lo + radius
    value = np.sqrt(np.square(radius) - np.square(x - centre)) / radius
    return np.where((x >= lo) & (x <= hi), value, 0.0)


def binary(x, start, direction):
    """1 from ``start`` towards ``direction`` (inclusive), 0 on the other side."""
    right = (direction > start) & (x >= start)
    left = (direction < start) & (x <= start)
    return (right | left).astype(float)


def discrete(x, points):
    """Piecewise-linear through ``points = (x0, y0, x1, y1, ...)``, constant beyond the ends."""
    xy = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.interp(x, xy[:, 0], xy[:, 1])


#: shape name -> membership function (shapes the engine evaluates from ``x`` alone).
MEMBERSHIP = {
    name: fn
    for name, fn in dict(globals()).items()
    if callable(fn) and not name.startswith("_") and getattr(fn, "__module__", "") == __name__
}


# ----------------------------------------------------------------------------------------------
# Inverse membership of the monotonic shapes (Tsukamoto consequents): x such that mu(x) = y,
# where ``height`` is the term's height.  Formulas as fuzzylite's ``Term.tsukamoto``.


def _inv_ramp(y, height, start, end):
    return start + (end - start) * y / height


def _inv_sigmoid(y, height, inflection, slope):
    return inflection + np.log(height / y - 1.0) / -slope


def _inv_s_shape(y, height, start, end):
    span = end - start
    low = start + span * np.sqrt(y / (2.0 * height))
    high = end - span * np.sqrt((height - y) / (2.0 * height))
    return np.where(y <= height / 2.0, low, high)


def _inv_z_shape(y, height, start, end):
    span = end - start
    low = end - span * np.sqrt(y / (2.0 * height))
    high = start + span * np.sqrt((height - y) / (2.0 * height))
    return np.where(y <= height / 2.0, low, high)


def _inv_concave(y, height, inflection, end):
    return height * (inflection - end) / y + 2.0 * end - inflection


def _inv_arc(y, height, start, end):
    radius = end - start
    sign = np.where(start < end, -1.0, 1.0)
    return end + sign * np.sqrt(np.square(radius) - np.square(y * radius / height))


#: shape name -> inverse membership ``f(y, height, *params)`` (monotonic shapes only).
INVERSE = {
    "ramp": _inv_ramp,
    "sigmoid": _inv_sigmoid,
    "s_shape": _inv_s_shape,
    "z_shape": _inv_z_shape,
    "concave": _inv_concave,
    "arc": _inv_arc,
}

#: number of numeric parameters per fixed-arity shape.
ARITY = {
    "triangle": 3,
    "trapezoid": 4,
    "rectangle": 2,
    "gaussian": 2,
    "gaussian2": 4,
    "bell": 3,
    "sigmoid": 2,
    "sigmoid_difference": 4,
    "sigmoid_product": 4,
    "s_shape": 2,
    "z_shape": 2,
    "pi_shape": 4,
    "ramp": 2,
    "spike": 2,
    "cosine": 2,
    "concave": 2,
    "arc": 2,
    "semi_ellipse": 2,
    "binary": 2,
    "constant": 1,
}


def membership(shape: str, x, params, height: float = 1.0):
    """Membership of a term of ``shape`` with ``params`` at ``x`` times ``height``; NaN x -> NaN.

    Not for ``constant``/``linear``/``function`` terms (the engine evaluates those).
    """
    fn = MEMBERSHIP[shape]
    x = np.asarray(x, dtype=float)
    with np.errstate(all="ignore"):
        y = fn(x, params) if shape == "discrete" else fn(x, *params)
        return np.where(np.isnan(x), np.nan, height * y)
