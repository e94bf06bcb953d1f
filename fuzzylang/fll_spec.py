"""fuzzylite's FLL vocabulary: its class names for terms, norms, defuzzifiers and activations,
mapped onto :mod:`fuzzylang.model`'s canonical names, and the names FLL allows.

Shared by the reader (:mod:`fuzzylang.fll_read`) and the writer (:mod:`fuzzylang.fll_write`);
the public facade is :mod:`fuzzylang.fll`.
"""

from __future__ import annotations

from fuzzylang import model as m
from fuzzylang.errors import did_you_mean

#: fuzzylite term class -> (canonical shape, number of parameters or None for variable).
FLL_TERMS: dict[str, tuple[str, int | None]] = {
    "Triangle": ("triangle", 3),
    "Trapezoid": ("trapezoid", 4),
    "Rectangle": ("rectangle", 2),
    "Gaussian": ("gaussian", 2),
    "GaussianProduct": ("gaussian2", 4),
    "Bell": ("bell", 3),
    "Sigmoid": ("sigmoid", 2),
    "SigmoidDifference": ("sigmoid_difference", 4),
    "SigmoidProduct": ("sigmoid_product", 4),
    "SShape": ("s_shape", 2),
    "ZShape": ("z_shape", 2),
    "PiShape": ("pi_shape", 4),
    "Ramp": ("ramp", 2),
    "Spike": ("spike", 2),
    "Cosine": ("cosine", 2),
    "Concave": ("concave", 2),
    "Arc": ("arc", 2),
    "SemiEllipse": ("semi_ellipse", 2),
    "Binary": ("binary", 2),
    "Discrete": ("discrete", None),
    "Constant": ("constant", 1),
    "Linear": ("linear", None),
    "Function": ("function", None),
}
SHAPE_TO_FLL = {shape: name for name, (shape, _) in FLL_TERMS.items()}
#: Shapes without a height in FLL.
NO_HEIGHT = frozenset({"constant", "linear", "function"})
#: Shapes whose FLL parameter order is ``left rising falling right``.
SIGMOID_PAIRS = frozenset({"sigmoid_difference", "sigmoid_product"})

FLL_TNORMS = {
    "Minimum": "min",
    "AlgebraicProduct": "product",
    "BoundedDifference": "bounded_difference",
    "DrasticProduct": "drastic_product",
    "EinsteinProduct": "einstein_product",
    "HamacherProduct": "hamacher_product",
    "NilpotentMinimum": "nilpotent_min",
}
FLL_SNORMS = {
    "Maximum": "max",
    "AlgebraicSum": "probabilistic_sum",
    "BoundedSum": "bounded_sum",
    "DrasticSum": "drastic_sum",
    "EinsteinSum": "einstein_sum",
    "HamacherSum": "hamacher_sum",
    "NilpotentMaximum": "nilpotent_max",
    "NormalizedSum": "normalized_sum",
    "UnboundedSum": "unbounded_sum",
}
FLL_DEFUZZIFIERS = {
    "Centroid": "centroid",
    "Bisector": "bisector",
    "MeanOfMaximum": "mean_of_maximum",
    "SmallestOfMaximum": "smallest_of_maximum",
    "LargestOfMaximum": "largest_of_maximum",
    "WeightedAverage": "weighted_average",
    "WeightedSum": "weighted_sum",
}
FLL_ACTIVATIONS = {name.capitalize(): name for name in m.ACTIVATION_NAMES}
#: fuzzylite's integration resolution (number of midpoint-rule divisions).
FUZZYLITE_RESOLUTION = 1000
INTEGRAL_DEFUZZIFIERS = frozenset(m.DEFUZZIFIER_NAMES[:5])

#: Words an FLL rule reads as keywords or hedges, so no variable or term may be named so.
RESERVED = frozenset({"if", "then", "and", "or", "is", "with", *m.HEDGE_NAMES})


def swap_sigmoid_pair(params):
    """``left rising falling right`` (FLL) <-> ``left rising right falling`` (the model).

    The swap is its own inverse, so the reader and the writer share it."""
    return [params[0], params[1], params[3], params[2]]


def identifier(name: str) -> str:
    """A name as fuzzylite imports it: letters, digits and ``_`` only, not starting with a
    digit (``my-var`` -> ``myvar``, ``2nd`` -> ``_2nd``)."""
    name = "".join(ch for ch in name if ch.isalnum() or ch == "_") or "_"
    return f"_{name}" if name[0].isdigit() else name


def suggest(name: str, names) -> str:
    """The ``"; did you mean 'X'?"`` suffix of an unknown-name error ("" for an empty name)."""
    return did_you_mean(name, names) if name else ""
