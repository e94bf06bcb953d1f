"""The resolved fuzzy-system model shared by every stage of fuzzylang.

The pipeline is: text --parse--> syntax tree --resolve--> :class:`System` (this module)
--compile--> arrays --infer--> outputs.  Everything here is a frozen dataclass holding plain
Python values, so a system can be compared, hashed, printed back to text (``fuzzylang.printer``)
or converted to and from fuzzylite's FLL (``fuzzylang.fll``) without touching the engine.

Names used in the model are canonical, lower-case, snake_case identifiers; the DSL and the FLL
reader both map their own spellings onto them.  The canonical name sets are the ``*_NAMES``
tuples below; the engine registries (``fuzzylang.terms``, ``fuzzylang.operators``) must
implement every one of them.

Positions (:class:`Pos`) point into the source text a node came from.  They never take part in
equality, so two systems parsed from differently formatted files compare equal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

#: Membership-function shapes.  Parameters are listed in the order the shape takes them.
TERM_SHAPES: dict[str, str] = {
    "triangle": "a b c (feet at a and c, peak at b)",
    "trapezoid": "a b c d (feet at a and d, shoulders b..c)",
    "rectangle": "start end",
    "gaussian": "mean sigma",
    "gaussian2": "mean1 sigma1 mean2 sigma2 (two-sided gaussian, MATLAB gauss2mf)",
    "bell": "center width slope (generalized bell)",
    "sigmoid": "inflection slope",
    "sigmoid_difference": "left rising right falling (s(x; left, rising) - s(x; right, falling))",
    "sigmoid_product": "left rising right falling (s(x; left, rising) * s(x; right, falling))",
    "s_shape": "start end",
    "z_shape": "start end",
    "pi_shape": "bottom_left top_left top_right bottom_right",
    "ramp": "start end (rising if start < end, falling otherwise)",
    "spike": "center width",
    "cosine": "center width",
    "concave": "inflection end",
    "arc": "start end",
    "semi_ellipse": "start end",
    "binary": "start direction",
    "discrete": "x0 y0 x1 y1 ... (piecewise-linear through the points)",
    "constant": "value (Sugeno consequent)",
    "linear": "c_1 ... c_n k (Sugeno: sum(c_i * input_i) + k, inputs in declaration order)",
    "function": "no numeric parameters; the formula is in Term.formula",
}

#: Triangular norms (conjunction, implication).
TNORM_NAMES: tuple[str, ...] = (
    "min",
    "product",
    "bounded_difference",
    "drastic_product",
    "einstein_product",
    "hamacher_product",
    "nilpotent_min",
)

#: Triangular conorms (disjunction, aggregation).
SNORM_NAMES: tuple[str, ...] = (
    "max",
    "probabilistic_sum",
    "bounded_sum",
    "drastic_sum",
    "einstein_sum",
    "hamacher_sum",
    "nilpotent_max",
    "normalized_sum",
    "unbounded_sum",
)

#: Hedges, applied right to left: ``very not x`` is very(not(x)).
HEDGE_NAMES: tuple[str, ...] = ("very", "somewhat", "extremely", "seldom", "not", "any")

#: Defuzzifiers.  The first five integrate the aggregated set; the last two are for
#: Takagi-Sugeno (and Tsukamoto) consequents.
DEFUZZIFIER_NAMES: tuple[str, ...] = (
    "centroid",
    "bisector",
    "mean_of_maximum",
    "smallest_of_maximum",
    "largest_of_maximum",
    "weighted_average",
    "weighted_sum",
)

#: Rule activation methods (fuzzylite's names).  ``general`` fires every rule.
ACTIVATION_NAMES: tuple[str, ...] = (
    "general",
    "first",
    "last",
    "highest",
    "lowest",
    "proportional",
    "threshold",
)

SystemKind = Literal["mamdani", "sugeno", "tsukamoto", "hybrid"]


@dataclass(frozen=True, slots=True)
class Pos:
    """A 1-based source position (line, column), optionally with its end."""

    line: int
    column: int
    end_line: int | None = None
    end_column: int | None = None


@dataclass(frozen=True)
class Term:
    """A linguistic term: a named membership function over its variable's universe.

    ``params`` are in the variable's units (see :data:`TERM_SHAPES` for their order).
    ``height`` scales the membership value (fuzzylite's term height, 1.0 by default).
    """

    name: str
    shape: str
    params: tuple[float, ...]
    height: float = 1.0
    formula: str | None = None
    pos: Pos | None = field(default=None, compare=False)


@dataclass(frozen=True)
class InputVariable:
    """An input variable with universe ``[lo, hi]``.

    ``lock_range`` clips inputs into the universe before fuzzification (fuzzylite's lock-range).
    """

    name: str
    lo: float
    hi: float
    terms: tuple[Term, ...]
    unit: str | None = None
    description: str | None = None
    lock_range: bool = False
    pos: Pos | None = field(default=None, compare=False)


@dataclass(frozen=True)
class OutputVariable:
    """An output variable with universe ``[lo, hi]`` and how its value is formed.

    ``aggregation`` is an s-norm name, or None when no aggregation applies (Sugeno).
    ``resolution`` is the number of integration divisions for integrating defuzzifiers;
    None means the engine's default (exact, closed-form integration where it can).
    ``default`` is returned when no rule fires (NaN by default, as in fuzzylite).
    ``lock_previous`` returns the previous valid output instead of ``default`` (stateful;
    honoured only by the engine's stateful API).  ``lock_range`` clips the output into
    the universe.
    """

    name: str
    lo: float
    hi: float
    terms: tuple[Term, ...]
    aggregation: str | None = "max"
    defuzzifier: str = "centroid"
    resolution: int | None = None
    default: float = math.nan
    lock_previous: bool = False
    lock_range: bool = False
    unit: str | None = None
    description: str | None = None
    pos: Pos | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Is:
    """A proposition ``variable is [hedges] term``; hedges outermost first.

    ``x is any`` is written ``Is("x", "", ("any",))``: the hedge ``any`` takes no term.
    """

    variable: str
    term: str
    hedges: tuple[str, ...] = ()
    pos: Pos | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Connective:
    """``left and right`` / ``left or right``."""

    op: Literal["and", "or"]
    left: Expr
    right: Expr
    pos: Pos | None = field(default=None, compare=False)


Expr = Is | Connective


def infix(expr: Expr, prop: Callable[[Is], str]) -> str:
    """Infix text of an antecedent, each proposition written by ``prop``.

    Parentheses keep the tree: ``and`` binds tighter than ``or`` and both are
    left-associative (as in fuzzylite and the .fz language), so only a right operand of the
    same operator, an ``or`` on the right, or an ``or`` under an ``and`` needs them.
    """
    if isinstance(expr, Is):
        return prop(expr)
    left, right = infix(expr.left, prop), infix(expr.right, prop)
    if isinstance(expr.left, Connective) and expr.left.op == "or" and expr.op == "and":
        left = f"({left})"
    if isinstance(expr.right, Connective) and expr.right.op in (expr.op, "or"):
        right = f"({right})"
    return f"{left} {expr.op} {right}"


@dataclass(frozen=True)
class Rule:
    """``if antecedent then consequents [with weight]``."""

    antecedent: Expr
    consequents: tuple[Is, ...]
    weight: float = 1.0
    pos: Pos | None = field(default=None, compare=False)


@dataclass(frozen=True)
class RuleBlock:
    """Rules sharing the same operators.

    ``conjunction``/``implication`` are t-norm names, ``disjunction`` an s-norm name; None
    means "not used" (fuzzylite's ``none``).  ``activation_param`` is the parameter of
    ``threshold`` (comparison and value, e.g. ``(">=", 0.5)``) or of ``first``/``last``/
    ``highest``/``lowest`` (number of rules, threshold).
    """

    rules: tuple[Rule, ...]
    name: str = ""
    conjunction: str | None = "min"
    disjunction: str | None = "max"
    implication: str | None = "min"
    activation: str = "general"
    activation_param: tuple[str | float, ...] = ()
    description: str | None = None
    pos: Pos | None = field(default=None, compare=False)


@dataclass(frozen=True)
class System:
    """A complete fuzzy inference system."""

    name: str
    kind: SystemKind
    inputs: tuple[InputVariable, ...]
    outputs: tuple[OutputVariable, ...]
    blocks: tuple[RuleBlock, ...]
    description: str | None = None
    source: str | None = field(default=None, compare=False)

    @property
    def input_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.outputs)

    @property
    def rules(self) -> tuple[Rule, ...]:
        return tuple(r for b in self.blocks for r in b.rules)
