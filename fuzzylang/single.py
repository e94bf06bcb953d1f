"""The single-point path of ``infer_one``: plain Python floats wherever possible.

For one input vector, numpy's per-call overhead (about a microsecond per operation) dominates,
so systems of the common form run here instead:

- input terms of the shapes in :data:`SCALAR_SHAPES` as float functions (other shapes through
  numpy on one value);
- rule blocks with ``general`` activation whose rules are conjunctions (``min`` or
  ``product``) of plain propositions on distinct inputs, found by a table lookup on the
  combination of *nonzero* terms (a rule with a zero membership has degree 0 and adds
  nothing), plus, for anything else, a per-rule closure over Python floats;
- outputs whose engine plan is the closed-form centroid (``fuzzylang.exact.centroid_one``;
  ``fuzzylang.exact_pl`` on one row), an integral defuzzifier with max aggregation on the
  output's grid (numpy over the grid points only, active terms only), or a weighted
  average/sum of constant and linear terms.

:func:`plan` returns a callable ``x[n_in] -> float[n_out]`` or None when the system is outside
that form; for a row it cannot take (a NaN input) a call returns None and the engine runs
the vectorized path.  The numbers equal the vectorized path's bit for bit: every step repeats
the vectorized operations on floats in the same order (memberships, t-norms in the
antecedent's order, aggregation in rule order, weighted sums in term order), and whatever
needs a transcendental function the C library computes differently from numpy (gaussian,
bell and sigmoid memberships, exp and log in the closed-form centroid) goes through numpy.
``SinglePlan.pure`` tells whether a call touches numpy at all (the engine then also runs
batches of a few rows here).

This module reads the compiled plans (``fuzzylang.plans``) and never the engine.
"""

from __future__ import annotations

import bisect
import itertools
import math

import numpy as np

from fuzzylang import defuzz, exact, exact_gauss, exact_pl, model, terms
from fuzzylang.operators import TNORMS
from fuzzylang.plans import FALLBACK_RESOLUTION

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


def _rectangle(x, start, end):
    return 1.0 if min(start, end) <= x <= max(start, end) else 0.0


def _ramp(x, start, end):
    if start == end:
        return math.nan
    if start < end:
        return 0.0 if x <= start else 1.0 if x >= end else (x - start) / (end - start)
    return 0.0 if x >= start else 1.0 if x <= end else (start - x) / (start - end)


#: shape -> scalar membership f(x, *params) (height not applied): the shapes whose numpy
#: formula uses only correctly rounded operations, written out on floats.
SCALAR_SHAPES = {
    "triangle": _triangle,
    "trapezoid": _trapezoid,
    "rectangle": _rectangle,
    "ramp": _ramp,
}


def _fmin(a: float, b: float) -> float:
    """``np.minimum`` on floats: NaN propagates, a tie gives ``b`` (Python's min drops NaN)."""
    return a if a < b or a != a else b


def _fmax(a: float, b: float) -> float:
    """``np.maximum`` on floats: NaN propagates, a tie gives ``b``."""
    return a if a > b or a != a else b


_T = {"min": _fmin, "product": lambda a, b: a * b}
_S = {"max": _fmax, "probabilistic_sum": lambda a, b: a + b - a * b,
      "unbounded_sum": lambda a, b: a + b}
_HEDGE = {  # the operations of fuzzylang.operators, in the same order
    "very": lambda x: x * x,
    "somewhat": math.sqrt,
    "extremely": lambda x: 2.0 * (x * x) if x <= 0.5 else 1.0 - 2.0 * ((1.0 - x) * (1.0 - x)),
    "seldom": lambda x: math.sqrt(0.5 * x) if x <= 0.5 else 1.0 - math.sqrt(0.5 * (1.0 - x)),
    "not": lambda x: 1.0 - x,
    "any": lambda x: 1.0,
}


def _finite_degree(d: float) -> float:
    """NaN -> 0, -inf -> 0, +inf -> 1 (fuzzylite's activated-degree rule)."""
    if d != d or d == -_INF:
        return 0.0
    return 1.0 if d == _INF else d


def _scalar_shape(shape: str):
    """A float membership function for ``shape``: hand-written, or numpy on one value."""
    if shape in SCALAR_SHAPES:
        return SCALAR_SHAPES[shape]
    if shape not in terms.MEMBERSHIP:  # constant, linear, function inputs
        raise _Unsupported
    return lambda v, *p: float(terms.membership(shape, v, p))


def _support(shape: str, params) -> tuple[float, float]:
    """Where a term can be nonzero (closed interval; the whole line if not bounded)."""
    if shape == "triangle":
        return params[0], params[2]
    if shape == "trapezoid":
        return params[0], params[3]
    return -_INF, _INF


def _window(fns):
    """(sorted support starts, term order, widest support) for a bisect search, or None."""
    starts = [f[0] for f in fns]
    widths = [f[1] - f[0] for f in fns]
    if not fns or not all(math.isfinite(w) for w in widths):
        return None
    order = sorted(range(len(fns)), key=lambda t: starts[t])
    return [starts[t] for t in order], order, max(widths)


class _Unsupported(Exception):
    pass


def _hedge(hedges, d):
    for h in reversed(hedges):
        d = _HEDGE[h](d)
    return d


def _conjuncts(expr, left_deep: bool = False):
    """The propositions of an and-only tree, left to right, or None.

    ``left_deep``: only ``((a and b) and c) ...`` trees, whose vectorized evaluation is the
    left-to-right fold (needed when the conjunction does not round the same in any order).
    """
    if isinstance(expr, model.Is):
        return [expr]
    if expr.op != "and" or (left_deep and not isinstance(expr.right, model.Is)):
        return None
    left, right = _conjuncts(expr.left, left_deep), _conjuncts(expr.right, left_deep)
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

    def __init__(self, system: model.System, inputs, outputs):
        self.n_in = len(system.inputs)
        self.inputs = []
        for p in inputs:
            fns = []
            for t in p.terms:
                fns.append((*_support(t.shape, t.params), _scalar_shape(t.shape), t.params,
                            t.height))
            self.inputs.append((p.lo, p.hi, p.lock_range, tuple(fns)))
        in_index = {v.name: i for i, v in enumerate(system.inputs)}
        term_index = [{t.name: i for i, t in enumerate(v.terms)} for v in system.inputs]
        out_terms = [{t.name: i for i, t in enumerate(v.terms)} for v in system.outputs]
        out_index = {v.name: i for i, v in enumerate(system.outputs)}
        self.table: dict[tuple, list] = {}
        self.others: list = []
        order = itertools.count()  # rule index over all blocks: the vectorized firing order
        for block in system.blocks:
            if block.activation != "general":
                raise _Unsupported
            for rule in block.rules:
                index = next(order)
                cons = tuple(
                    (out_index[c.variable], out_terms[out_index[c.variable]][c.term], c.hedges)
                    for c in rule.consequents
                )
                props = _conjuncts(rule.antecedent, left_deep=block.conjunction != "min")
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
                    used = tuple(in_index[p.variable] for p in props)  # the antecedent's order
                    entry = (_T[block.conjunction], rule.weight, cons, used, index)
                    self.table.setdefault(tuple(key), []).append(entry)
                else:
                    fn = _closure(rule.antecedent, in_index, term_index, block)
                    self.others.append((fn, rule.weight, cons, index))
        concluded = [sorted({t for _, _, cs, *_ in self._rules() for o2, t, _ in cs if o2 == o})
                     for o in range(len(outputs))]
        self.outputs = [self._output(p, concluded[o]) for o, p in enumerate(outputs)]
        #: True when no step calls numpy (then a few rows are cheaper here than vectorized)
        self.pure = all(t.shape in SCALAR_SHAPES for p in inputs for t in p.terms) and all(
            spec[0] in ("exact", "weighted") for spec in self.outputs)
        # inputs some rule leaves out need the "any term" wildcard (-1) in the combinations
        self.wildcard = [any(key[v] < 0 for key in self.table) for v in range(self.n_in)]
        self.windows = [_window(fns) for _, _, _, fns in self.inputs]

    def _rules(self):
        """Every compiled rule entry (table and closures)."""
        for entries in self.table.values():
            for tnorm, weight, cons, _, index in entries:
                yield tnorm, weight, cons, index
        for fn, weight, cons, index in self.others:
            yield fn, weight, cons, index

    @staticmethod
    def _output(plan, concluded):
        var = plan.var
        if plan.closed_form is not None and plan.closed_form[0] == "gaussian":
            _, order, means, sigma, height, implication = plan.closed_form
            rank = {int(t): r for r, t in enumerate(order)}
            return ("exact", rank, [float(m) for m in means], sigma, height, implication, var)
        if plan.closed_form is not None:  # one-row numpy closed forms
            return (plan.closed_form[0], plan.closed_form[1:], len(plan.terms), var)
        if var.defuzzifier in defuzz.INTEGRAL:
            return SinglePlan._grid_output(plan, concluded)
        if var.defuzzifier in ("weighted_average", "weighted_sum") and not plan.tsukamoto:
            agg = var.aggregation or "unbounded_sum"
            if agg not in _S or any(t.shape not in ("constant", "linear") for t in plan.terms):
                raise _Unsupported
            return ("weighted", _S[agg], [(t.shape, t.params) for t in plan.terms], var)
        raise _Unsupported

    @staticmethod
    def _grid_output(plan, concluded):
        """Integral defuzzifier on the grid, max aggregation, one implication: numpy on R points."""
        var = plan.var
        implications = set(plan.implications)
        shapes_ok = all(t.shape in terms.MEMBERSHIP for t in plan.terms)
        if var.aggregation != "max" or len(implications) != 1 or not shapes_ok:
            raise _Unsupported
        x = defuzz.midpoints(var.lo, var.hi, plan.resolution or FALLBACK_RESOLUTION)
        G = np.array([t.fn(x, {}) for t in plan.terms])  # [K, R], heights applied
        tnorm = TNORMS[implications.pop()]
        return ("grid", x, G, tnorm, defuzz.INTEGRAL[var.defuzzifier], concluded, var)

    def __call__(self, x) -> np.ndarray | None:
        """Outputs float[n_out] for inputs x[n_in]; None for a row the vectorized path takes."""
        xs = x.tolist() if isinstance(x, np.ndarray) else [float(v) for v in x]
        bad = len(xs) != self.n_in or any(v != v for v in xs)
        if bad or (xs and not isinstance(xs[0], float)):
            return None
        need_all = bool(self.others)
        mu, active, values = [], [], []
        for i, (lo, hi, lock, fns) in enumerate(self.inputs):
            v = xs[i]
            if lock:
                v = lo if v < lo else hi if v > hi else v
            values.append(v)
            found = {-1: 1.0} if self.wildcard[i] else {}
            window = self.windows[i]
            if window is None:
                candidates = range(len(fns))
            else:  # only terms whose support can contain v
                starts, order, widest = window
                first = bisect.bisect_left(starts, v - widest)
                candidates = order[first : bisect.bisect_right(starts, v)]
            for t in candidates:
                s_lo, s_hi, f, p, h = fns[t]
                if s_lo <= v <= s_hi:
                    d = h * f(v, *p)
                    if d > 0.0:
                        found[t] = d
            active.append(found)
            if need_all:
                mu.append([h * f(v, *p) for _, _, f, p, h in fns])
        fired = []  # (rule index, degree, consequents)
        get = self.table.get
        for key in itertools.product(*active):
            entries = get(key)
            if entries:
                for tnorm, weight, cons, used, index in entries:
                    d = active[used[0]][key[used[0]]]
                    for v in used[1:]:
                        d = tnorm(d, active[v][key[v]])
                    fired.append((index, weight * d, cons))
        for fn, weight, cons, index in self.others:
            fired.append((index, weight * fn(mu), cons))
        fired.sort(key=_first)  # aggregate in rule order, as the vectorized path does
        return self._defuzzify(fired, values)

    def _defuzzify(self, fired, xs) -> np.ndarray:
        groups = [dict() for _ in self.outputs]
        aggs = [o[1] if o[0] == "weighted" else _fmax for o in self.outputs]
        for _, degree, cons in fired:
            for o, t, hedges in cons:
                d = _hedge(hedges, degree) if hedges else degree
                if not 0.0 <= d < _INF:  # NaN, inf or negative: fuzzylite's rule
                    d = _finite_degree(d)
                g = groups[o]
                prev = g.get(t)
                g[t] = aggs[o](0.0 if prev is None else prev, d)  # from 0, as vectorized
        y = np.empty(len(self.outputs))
        for o, spec in enumerate(self.outputs):
            y[o] = self._finish(spec, groups[o], xs)
        return y

    @staticmethod
    def _finish(spec, group, xs) -> float:
        var = spec[-1]
        kind = spec[0]
        if kind == "exact":
            _, rank, means, sigma, height, implication, _ = spec
            items = sorted((rank[t], w) for t, w in group.items() if w > 0.0)
            value = exact.centroid_one([w for _, w in items], [means[r] for r, _ in items],
                                       sigma, height, var.lo, var.hi, implication)
        elif kind in ("piecewise_linear", "gaussian_general"):
            _, args, k, _ = spec
            W = np.zeros((1, k))
            for t, w in group.items():
                W[0, t] = w
            fn = exact_pl.centroid if kind == "piecewise_linear" else exact_gauss.centroid
            if kind == "piecewise_linear":
                value = float(fn(W, *args, var.lo, var.hi)[0])
            else:
                means, sigmas, heights, implication = args
                value = float(fn(W, means, sigmas, heights, var.lo, var.hi, implication)[0])
        elif kind == "grid":  # every concluded term, in term order, as the vectorized path
            _, x, G, tnorm, defuzzify, concluded, _ = spec
            mu = np.zeros_like(x)
            for t in concluded:
                mu = np.maximum(mu, tnorm(group.get(t, 0.0), G[t]))
            value = float(defuzzify(x, mu[None, :])[0])
        else:
            _, _, terms, _ = spec
            num = den = 0.0
            for t, w in sorted(group.items()):  # term order, as the vectorized path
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


def _first(item):
    return item[0]


def plan(system: model.System, inputs, outputs) -> SinglePlan | None:
    """A single-point evaluator for a system's compiled input and output plans
    (``fuzzylang.plans``), or None if the system needs the vectorized engine."""
    try:
        return SinglePlan(system, inputs, outputs)
    except (_Unsupported, KeyError):
        return None
