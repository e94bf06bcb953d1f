"""Compiled plans of a system's variables: what both inference paths evaluate.

:func:`input_plan` and :func:`output_plan` turn the resolved model's variables into
:class:`InputPlan` / :class:`OutputPlan` (term functions, shape groups, the closed form an
output's centroid takes, if any).  ``fuzzylang.engine`` (vectorized) and ``fuzzylang.single``
(one point, plain floats) both read them; this module depends on neither.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzylang import defuzz, exact_pl, model, terms
from fuzzylang.formula import FormulaError, compile_formula
from fuzzylang.operators import SNORMS
from fuzzylang.rules import error

#: Divisions used by integrating defuzzifiers in exact mode when no closed form applies.
FALLBACK_RESOLUTION = 20_000


@dataclass(frozen=True)
class TermPlan:
    """One term, ready to evaluate: ``fn(x, env) -> membership`` (height applied)."""

    name: str
    shape: str
    params: tuple[float, ...]
    height: float
    fn: object


@dataclass(frozen=True)
class InputPlan:
    name: str
    lo: float
    hi: float
    lock_range: bool
    terms: tuple[TermPlan, ...]
    groups: tuple[tuple[str, np.ndarray, np.ndarray, np.ndarray], ...]  # shape, idx, params, h
    others: tuple[int, ...]  # terms evaluated one by one


@dataclass(frozen=True)
class OutputPlan:
    var: model.OutputVariable
    terms: tuple[TermPlan, ...]
    resolution: int | None
    implications: tuple[str | None, ...]
    closed_form: tuple | None  # ("gaussian", order, means, sigma, height, implication),
    # ("gaussian_general", means, sigmas, heights, implication) or
    # ("piecewise_linear", corners[4, K], heights[K]) when a closed form applies
    tsukamoto: bool


def term_plan(term: model.Term, system: model.System) -> TermPlan:
    shape, params, h = term.shape, tuple(float(p) for p in term.params), float(term.height)
    if shape == "function":
        if not term.formula:
            raise error(f"function term {term.name!r} has no formula", system, term.pos)
        names = [v.name for v in system.inputs] + [v.name for v in system.outputs]
        try:
            run = compile_formula(term.formula, names)
        except FormulaError as exc:
            raise error(f"term {term.name!r}: {exc}", system, term.pos) from None
        fn = lambda x, env: run({**env, "x": x})  # noqa: E731
    elif shape == "constant":
        if len(params) != 1:
            raise error(f"term {term.name!r}: constant takes 1 parameter, got {len(params)}",
                        system, term.pos)
        value = params[0]
        fn = lambda x, env: np.full(np.shape(x), value)  # noqa: E731
    elif shape == "linear":
        n_in = len(system.inputs)
        if len(params) not in (n_in, n_in + 1):
            raise error(f"linear term {term.name!r} needs {n_in} or {n_in + 1} coefficients",
                        system, term.pos)
        coef, const = params[:n_in], (params[n_in] if len(params) > n_in else 0.0)
        names = [v.name for v in system.inputs]

        def fn(x, env, coef=coef, const=const, names=names):
            y = const + sum(c * env[name] for c, name in zip(coef, names, strict=True))
            return np.broadcast_to(y, np.broadcast_shapes(np.shape(y), np.shape(x)))
    elif shape in terms.MEMBERSHIP:
        arity = terms.ARITY.get(shape)
        if shape == "discrete" and (len(params) < 2 or len(params) % 2):
            raise error(f"term {term.name!r}: discrete takes x y pairs, got {len(params)} "
                        "numbers", system, term.pos)
        if arity is not None and len(params) != arity:
            raise error(f"term {term.name!r}: {shape} takes {arity} parameters, got {len(params)}",
                        system, term.pos)
        fn = lambda x, env: terms.membership(shape, x, params, h)  # noqa: E731
    else:
        raise error(f"term {term.name!r}: unknown shape {shape!r}", system, term.pos)
    return TermPlan(term.name, shape, params, h, fn)


def input_plan(var: model.InputVariable, system: model.System) -> InputPlan:
    plans = tuple(term_plan(t, system) for t in var.terms)
    by_shape: dict[str, list[int]] = {}
    others = []
    for i, p in enumerate(plans):
        if p.shape in terms.ARITY and p.shape != "constant":
            by_shape.setdefault(p.shape, []).append(i)
        else:
            others.append(i)
    groups = tuple(
        (shape, np.array(idx), np.array([plans[i].params for i in idx]).T,
         np.array([plans[i].height for i in idx]))
        for shape, idx in by_shape.items()
    )
    return InputPlan(var.name, float(var.lo), float(var.hi), var.lock_range, plans, groups,
                     tuple(others))


def closed_form(var: model.OutputVariable, plans, implications) -> tuple | None:
    ok = (
        var.defuzzifier == "centroid"
        and var.aggregation == "max"
        and implications
        and len(set(implications)) == 1
        and plans
    )
    if not ok:
        return None
    implication = implications[0]
    if all(p.shape == "gaussian" for p in plans) and implication in ("min", "product"):
        means, sigmas = (np.array([p.params[i] for p in plans]) for i in (0, 1))
        heights = np.array([p.height for p in plans])
        if not (np.isfinite(means).all() and (np.abs(sigmas) > 0).all() and (heights > 0).all()):
            return None
        if len(set(np.abs(sigmas))) == 1 and len(set(heights)) == 1:  # the paper's case
            order = np.argsort(means, kind="stable")
            return ("gaussian", order, means[order], float(abs(sigmas[0])), float(heights[0]),
                    implication)
        return "gaussian_general", means, np.abs(sigmas), heights, implication
    if all(p.shape in exact_pl.PL_CORNERS for p in plans) and implication == "min":
        corners = np.array([exact_pl.PL_CORNERS[p.shape](p.params) for p in plans]).T
        heights = np.array([p.height for p in plans])
        ordered = (np.diff(corners, axis=0) >= 0).all()
        if np.isfinite(corners).all() and ordered and (heights > 0).all():
            return "piecewise_linear", corners, heights
    return None


def output_plan(var, system, resolution) -> OutputPlan:
    plans = tuple(term_plan(t, system) for t in var.terms)
    implications = tuple(
        b.implication for b in system.blocks
        for r in b.rules for c in r.consequents if c.variable == var.name
    )
    res = var.resolution if resolution is None else resolution
    where = (system, var.pos)
    if var.defuzzifier in defuzz.INTEGRAL:
        if any(i is None for i in implications):
            raise error(f"output {var.name!r}: {var.defuzzifier} needs an implication", *where)
        if var.aggregation is None and implications:
            raise error(f"output {var.name!r}: {var.defuzzifier} needs an aggregation", *where)
    elif var.defuzzifier not in defuzz.WEIGHTED:
        raise error(f"output {var.name!r}: unknown defuzzifier {var.defuzzifier!r}", *where)
    if var.aggregation is not None and var.aggregation not in SNORMS:
        raise error(f"output {var.name!r}: unknown aggregation {var.aggregation!r}", *where)
    if res is not None and int(res) < 1:
        raise error(f"output {var.name!r}: resolution must be >= 1, got {res}", *where)
    closed = closed_form(var, plans, implications) if res is None else None
    tsukamoto = bool(plans) and all(p.shape in terms.INVERSE for p in plans)
    return OutputPlan(var, plans, None if res is None else int(res), implications, closed,
                      tsukamoto)
