"""The single-point path of ``infer_one``: plain Python floats, no numpy per call.

For one input vector, numpy's per-call overhead (about a microsecond per operation) dominates,
so systems of the common form run here instead:

- input terms of the shapes in :data:`SCALAR_SHAPES`;
- rule blocks with ``general`` activation whose rules are conjunctions (``min`` or
  ``product``) of plain propositions on distinct inputs, found by a table lookup on the
  combination of *nonzero* terms (a rule with a zero membership has degree 0 and adds
  nothing), plus, for anything else, a per-rule closure over Python floats;
- outputs whose engine plan is the closed-form centroid (``fuzzylang.exact.centroid_one``) or
  a weighted average/sum of constant and linear terms.

:func:`plan` returns a callable ``x[n_in] -> float[n_out]`` or None when the system is outside
that form; a NaN input defers to the vectorized engine.  The numbers equal the vectorized
path's to rounding.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from fuzzylang import exact, model

_INF = math.inf


def _triangle(x, a, b, c):
    if x < a or x > c:
        return 0.0
    if x == b or (a == -_INF and x < b) or (c == _INF and x > b):
        return 1.0
    return (x - a) / (b - a) if x < b else (c - x) / (c - b)


def _trapezoid(x, a, b, c, d):
    if x < a or x > d:
        return 0.0
    if b <= x <= c or (a == -_INF and x < b) or (d == _INF and x > c):
        return 1.0
    return (x - a) / (b - a) if x < b else (d - x) / (d - c)


def _gaussian(x, mean, sigma):
    return math.exp(-((x - mean) ** 2) / (2.0 * sigma * sigma))


def _bell(x, center, width, slope):
    return 1.0 / (1.0 + abs((x - center) / width) ** (2.0 * slope))


def _sigmoid(x, inflection, slope):
    z = -slope * (x - inflection)
    return 0.0 if z > 700.0 else 1.0 / (1.0 + math.exp(z))


def _rectangle(x, start, end):
    return 1.0 if min(start, end) <= x <= max(start, end) else 0.0


def _ramp(x, start, end):
    if start == end:
        return math.nan
    if start < end:
        return 0.0 if x <= start else 1.0 if x >= end else (x - start) / (end - start)
    return 0.0 if x >= start else 1.0 if x <= end else (start - x) / (start - end)


#: shape -> scalar membership f(x, *params) (height not applied).
SCALAR_SHAPES = {
    "triangle": _triangle,
    "trapezoid": _trapezoid,
    "gaussian": _gaussian,
    "bell": _bell,
    "sigmoid": _sigmoid,
    "rectangle": _rectangle,
    "ramp": _ramp,
}
_T = {"min": min, "product": lambda a, b: a * b}
_S = {"max": max, "probabilistic_sum": lambda a, b: a + b - a * b,
      "unbounded_sum": lambda a, b: a + b}
_HEDGE = {
    "very": lambda x: x * x,
    "somewhat": math.sqrt,
    "extremely": lambda x: 2.0 * x * x if x <= 0.5 else 1.0 - 2.0 * (1.0 - x) ** 2,
    "seldom": lambda x: math.sqrt(0.5 * x) if x <= 0.5 else 1.0 - math.sqrt(0.5 * (1.0 - x)),
    "not": lambda x: 1.0 - x,
    "any": lambda x: 1.0,
}


def _finite_degree(d: float) -> float:
    """NaN -> 0, -inf -> 0, +inf -> 1 (fuzzylite's activated-degree rule)."""
    if d != d or d == -_INF:
        return 0.0
    return 1.0 if d == _INF else d


def _support(shape: str, params) -> tuple[float, float]:
    """Where a term can be nonzero (closed interval; the whole line if not bounded)."""
    if shape == "triangle":
        return params[0], params[2]
    if shape == "trapezoid":
        return params[0], params[3]
    return -_INF, _INF


class _Unsupported(Exception):
    pass


def _hedge(hedges, d):
    for h in reversed(hedges):
        d = _HEDGE[h](d)
    return d


def _conjuncts(expr):
    """The propositions of an and-only tree, or None."""
    if isinstance(expr, model.Is):
        return [expr]
    if expr.op != "and":
        return None
    left, right = _conjuncts(expr.left), _conjuncts(expr.right)
    return None if left is None or right is None else left + right


def _closure(expr, in_index, term_index, block):
    """A scalar evaluator ``f(mu) -> degree`` for any and/or/hedge tree on inputs."""
    if isinstance(expr, model.Is):
        if expr.hedges and expr.hedges[-1] == "any":
            value = _hedge(expr.hedges, math.nan)
            return lambda mu: value
        if expr.variable not in in_index:
            raise _Unsupported
        v = in_index[expr.variable]
        t, hedges = term_index[v][expr.term], expr.hedges
        return lambda mu: _hedge(hedges, mu[v][t])
    table, name = (_T, block.conjunction) if expr.op == "and" else (_S, block.disjunction)
    if name not in table:
        raise _Unsupported
    fn = table[name]
    left = _closure(expr.left, in_index, term_index, block)
    right = _closure(expr.right, in_index, term_index, block)
    return lambda mu: fn(left(mu), right(mu))


class SinglePlan:
    """Callable single-point evaluator (see the module docstring)."""

    def __init__(self, compiled):
        system = compiled.system
        self.compiled = compiled
        self.n_in = len(system.inputs)
        self.inputs = []
        for p in compiled.inputs:
            fns = []
            for t in p.terms:
                if t.shape not in SCALAR_SHAPES:
                    raise _Unsupported
                support = _support(t.shape, t.params)
                fns.append((*support, SCALAR_SHAPES[t.shape], t.params, t.height))
            self.inputs.append((p.lo, p.hi, p.lock_range, tuple(fns)))
        in_index = {v.name: i for i, v in enumerate(system.inputs)}
        term_index = [{t.name: i for i, t in enumerate(v.terms)} for v in system.inputs]
        out_terms = [{t.name: i for i, t in enumerate(v.terms)} for v in system.outputs]
        out_index = {v.name: i for i, v in enumerate(system.outputs)}
        self.table: dict[tuple, list] = {}
        self.others: list = []
        for block in system.blocks:
            if block.activation != "general":
                raise _Unsupported
            for rule in block.rules:
                cons = tuple(
                    (out_index[c.variable], out_terms[out_index[c.variable]][c.term], c.hedges)
                    for c in rule.consequents
                )
                props = _conjuncts(rule.antecedent)
                vars_ = [p.variable for p in props] if props is not None else []
                table_ok = (
                    props is not None
                    and block.conjunction in _T
                    and all(not p.hedges and p.variable in in_index for p in props)
                    and len(set(vars_)) == len(vars_)
                )
                if table_ok:
                    key = [-1] * self.n_in
                    for p in props:
                        v = in_index[p.variable]
                        key[v] = term_index[v][p.term]
                    used = tuple(v for v in range(self.n_in) if key[v] >= 0)
                    if not used:
                        raise _Unsupported
                    entry = (_T[block.conjunction], rule.weight, cons, used)
                    self.table.setdefault(tuple(key), []).append(entry)
                else:
                    fn = _closure(rule.antecedent, in_index, term_index, block)
                    self.others.append((fn, rule.weight, cons))
        self.outputs = [self._output(p) for p in compiled.outputs]

    @staticmethod
    def _output(plan):
        var = plan.var
        if plan.closed_form is not None and plan.closed_form[0] == "gaussian":
            _, order, means, sigma, height = plan.closed_form
            rank = {int(t): r for r, t in enumerate(order)}
            return ("exact", rank, [float(m) for m in means], sigma, height, var)
        if var.defuzzifier in ("weighted_average", "weighted_sum") and not plan.tsukamoto:
            agg = var.aggregation or "unbounded_sum"
            if agg not in _S or any(t.shape not in ("constant", "linear") for t in plan.terms):
                raise _Unsupported
            return ("weighted", _S[agg], [(t.shape, t.params) for t in plan.terms], var)
        raise _Unsupported

    def __call__(self, x) -> np.ndarray:
        xs = x.tolist() if isinstance(x, np.ndarray) else [float(v) for v in x]
        bad = len(xs) != self.n_in or any(v != v for v in xs)
        if bad or (xs and not isinstance(xs[0], float)):
            from fuzzylang.engine import _run

            return _run(self.compiled, np.asarray(x, dtype=float).reshape(1, -1))[0]
        need_all = bool(self.others)
        mu, active, values = [], [], []
        for v, (lo, hi, lock, fns) in zip(xs, self.inputs, strict=True):
            if lock:
                v = lo if v < lo else hi if v > hi else v
            values.append(v)
            found = {-1: 1.0}
            for t, (s_lo, s_hi, f, p, h) in enumerate(fns):
                if s_lo <= v <= s_hi:
                    d = h * f(v, *p)
                    if d > 0.0:
                        found[t] = d
            active.append(found)
            if need_all:
                mu.append([h * f(v, *p) for _, _, f, p, h in fns])
        fired = []  # (degree, consequents)
        get = self.table.get
        for key in itertools.product(*active):
            entries = get(key)
            if entries:
                for tnorm, weight, cons, used in entries:
                    d = active[used[0]][key[used[0]]]
                    for v in used[1:]:
                        d = tnorm(d, active[v][key[v]])
                    fired.append((weight * d, cons))
        for fn, weight, cons in self.others:
            fired.append((weight * fn(mu), cons))
        return self._defuzzify(fired, values)

    def _defuzzify(self, fired, xs) -> np.ndarray:
        groups = [dict() for _ in self.outputs]
        aggs = [o[1] if o[0] == "weighted" else max for o in self.outputs]
        for degree, cons in fired:
            for o, t, hedges in cons:
                d = _finite_degree(_hedge(hedges, degree) if hedges else degree)
                g = groups[o]
                g[t] = aggs[o](g[t], d) if t in g else d
        y = np.empty(len(self.outputs))
        for o, spec in enumerate(self.outputs):
            y[o] = self._finish(spec, groups[o], xs)
        return y

    @staticmethod
    def _finish(spec, group, xs) -> float:
        var = spec[-1]
        if spec[0] == "exact":
            _, rank, means, sigma, height, _ = spec
            items = sorted((rank[t], w) for t, w in group.items() if w > 0.0)
            value = exact.centroid_one([w for _, w in items], [means[r] for r, _ in items],
                                       sigma, height, var.lo, var.hi)
        else:
            _, _, terms, _ = spec
            num = den = 0.0
            for t, w in group.items():
                shape, params = terms[t]
                if shape == "constant":
                    z = params[0]
                else:
                    z = sum(c * v for c, v in zip(params, xs, strict=False)) + (
                        params[len(xs)] if len(params) > len(xs) else 0.0)
                num += w * z
                den += w
            value = num / den if den != 0.0 else math.nan
            if var.defuzzifier == "weighted_sum" and den != 0.0:
                value *= den
        if value != value and not math.isnan(var.default):
            value = var.default
        if var.lock_range and value == value:
            value = min(max(value, var.lo), var.hi)
        return value


def plan(compiled) -> SinglePlan | None:
    """A single-point evaluator for ``compiled``, or None if the system needs the full engine."""
    try:
        return SinglePlan(compiled)
    except (_Unsupported, KeyError):
        return None
