"""Checks of membership-function parameters, for :mod:`fuzzylang.resolve`.

:func:`check_term_params` knows, for every shape of :data:`fuzzylang.model.TERM_SHAPES`, how
many parameters it takes, which of them are points of the variable's universe (these must lie
in ``[lo, hi]``, boundary included, when ``strict``), which must be positive, and how they
must be ordered.  It returns the first problem as ``(parameter index, message)``.
"""

from __future__ import annotations

import math

from fuzzylang.limits import MAX_SIGMA, MIN_SIGMA
from fuzzylang.model import TERM_SHAPES

__all__ = ["check_term_params", "param_names", "ARITY", "POINTS"]

#: Number of parameters of each fixed-arity shape (discrete and linear are variadic).
ARITY: dict[str, int] = {
    "triangle": 3, "trapezoid": 4, "rectangle": 2, "gaussian": 2, "gaussian2": 4, "bell": 3,
    "sigmoid": 2, "sigmoid_difference": 4, "sigmoid_product": 4, "s_shape": 2, "z_shape": 2,
    "pi_shape": 4, "ramp": 2, "spike": 2, "cosine": 2, "concave": 2, "arc": 2,
    "semi_ellipse": 2, "binary": 2, "constant": 1, "function": 0,
}

#: Indices of the parameters that are points of the universe.
POINTS: dict[str, tuple[int, ...]] = {
    "triangle": (0, 1, 2), "trapezoid": (0, 1, 2, 3), "rectangle": (0, 1), "gaussian": (0,),
    "gaussian2": (0, 2), "bell": (0,), "sigmoid": (0,), "sigmoid_difference": (0, 2),
    "sigmoid_product": (0, 2), "s_shape": (0, 1), "z_shape": (0, 1), "pi_shape": (0, 1, 2, 3),
    "ramp": (0, 1), "spike": (0,), "cosine": (0,), "concave": (0, 1), "arc": (0, 1),
    "semi_ellipse": (0, 1), "binary": (0,), "constant": (0,),
}

#: Parameters that must be > 0 (widths and standard deviations).
_POSITIVE: dict[str, tuple[int, ...]] = {
    "gaussian": (1,), "gaussian2": (1, 3), "bell": (1,), "spike": (1,), "cosine": (1,),
}

#: Standard deviations, which must also lie in [MIN_SIGMA, MAX_SIGMA] (``fuzzylang.limits``).
_SIGMAS: dict[str, tuple[int, ...]] = {"gaussian": (1,), "gaussian2": (1, 3)}

#: Shapes whose points must be non-decreasing, and must not all coincide.
_ORDERED = frozenset({"triangle", "trapezoid", "rectangle", "s_shape", "z_shape", "pi_shape",
                      "semi_ellipse"})

#: Shapes whose two points must differ (their direction comes from the order).
_DISTINCT = frozenset({"ramp", "arc", "concave"})

Problem = tuple[int | None, str]


def param_names(shape: str) -> list[str]:
    """The parameter names of ``shape``, from :data:`TERM_SHAPES` (``['a', 'b', 'c']``)."""
    return TERM_SHAPES[shape].split("(")[0].split()


def check_term_params(shape: str, params: tuple[float, ...], lo: float, hi: float, *,
                      n_inputs: int, strict: bool = True) -> Problem | None:
    """The first problem with ``params`` for ``shape`` on universe ``[lo, hi]``, or None."""
    problem = _check_count(shape, params, n_inputs)
    if problem is None:
        problem = _check_finite(shape, params)
    if problem is None:
        problem = _check_values(shape, params)
    if problem is None and strict:
        problem = _check_inside(shape, params, lo, hi)
    return problem


def _check_count(shape: str, params, n_inputs: int) -> Problem | None:
    n = len(params)
    if shape == "discrete":
        return None if n >= 2 else (None, "discrete takes at least one point (x, y)")
    if shape == "linear":
        want = n_inputs + 1
        if n != want:
            return (None, f"linear takes {want} coefficients (one per input in declaration "
                    f"order, then the constant k), got {n}")
        return None
    want = ARITY[shape]
    if shape == "function" or n == want:
        return None
    names = " ".join(param_names(shape))
    return (min(n, want), f"{shape} takes {want} parameter{'s' * (want != 1)} ({names}), got {n}")


def _check_finite(shape: str, params) -> Problem | None:
    names = _names_for(shape, len(params))
    for i, p in enumerate(params):
        infinite_ok = shape == "binary" and i == 1 and not math.isnan(p)
        if not (math.isfinite(p) or infinite_ok):
            return (i, f"{shape} {names[i]} must be a finite number, got {p}")
    return None


def _names_for(shape: str, n: int) -> list[str]:
    if shape == "discrete":
        return [f"{'xy'[i % 2]}{i // 2}" for i in range(n)]
    if shape == "linear":
        return [f"c_{i + 1}" for i in range(n - 1)] + ["k"]
    return param_names(shape)


def sigma_problem(shape: str, params) -> Problem | None:
    """(parameter index, message) when a gaussian's standard deviation lies outside
    [MIN_SIGMA, MAX_SIGMA] (``fuzzylang.limits``: its square under- or overflows and the term
    evaluates to NaN); None otherwise.  The .fz resolver and the FLL reader both check it."""
    names = _names_for(shape, len(params))
    for i in _SIGMAS.get(shape, ()):
        if not MIN_SIGMA <= params[i] <= MAX_SIGMA:
            narrow = params[i] < MIN_SIGMA
            return (i, f"{shape} {names[i]}={params[i]:g} is too {'narrow' if narrow else 'wide'}"
                    f" to evaluate (its square {'underflows' if narrow else 'overflows'}): use "
                    f"a value in [{MIN_SIGMA:g}, {MAX_SIGMA:g}]")
    return None


def _check_values(shape: str, params) -> Problem | None:
    names = _names_for(shape, len(params))
    for i in _POSITIVE.get(shape, ()):
        if params[i] <= 0:
            return (i, f"{shape} {names[i]} must be > 0, got {params[i]:g}")
    problem = sigma_problem(shape, params)
    if problem is not None:
        return problem
    if shape in _ORDERED:
        for i in range(len(params) - 1):
            if params[i] > params[i + 1]:
                order = " <= ".join(names)
                return (i + 1, f"{shape} needs {order}, but {names[i]}={params[i]:g} > "
                        f"{names[i + 1]}={params[i + 1]:g}")
        if params[0] == params[-1]:
            return (len(params) - 1, f"{shape} has zero width ({names[0]} = {names[-1]} = "
                    f"{params[0]:g})")
    if shape in _DISTINCT and params[0] == params[1]:
        return (1, f"{shape} needs {names[0]} != {names[1]}, both are {params[0]:g}")
    if shape == "binary" and params[1] == 0:
        return (1, "binary direction must be positive or negative, got 0")
    if shape == "bell" and params[2] == 0:
        return (2, "bell slope must not be 0")
    if shape == "discrete":
        return _check_discrete(params)
    return None


def _check_discrete(params) -> Problem | None:
    xs, ys = params[0::2], params[1::2]
    for i in range(1, len(xs)):
        if xs[i] < xs[i - 1]:
            return (2 * i, f"discrete points must be in increasing x, but x{i}={xs[i]:g} < "
                    f"x{i - 1}={xs[i - 1]:g}")
    for i, y in enumerate(ys):
        if not 0.0 <= y <= 1.0:
            return (2 * i + 1, f"discrete membership y{i} must be in [0, 1], got {y:g}")
    return None


def _check_inside(shape: str, params, lo: float, hi: float) -> Problem | None:
    if shape in ("linear", "function"):
        return None
    names = _names_for(shape, len(params))
    points = range(0, len(params), 2) if shape == "discrete" else POINTS[shape]
    tol = 1e-9 * (hi - lo)
    for i in points:
        if not lo - tol <= params[i] <= hi + tol:
            return (i, f"{shape} {names[i]}={params[i]:g} lies outside the range "
                    f"[{lo:g}, {hi:g}]")
    return None
