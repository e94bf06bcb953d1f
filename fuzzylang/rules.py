"""Rule evaluation for the vectorized engine: antecedents, activation methods, consequents.

Semantics follow fuzzylite 8.  A rule's activation degree is ``weight * antecedent``; the
block's activation method decides which rules trigger (per sample); a triggered rule adds, for
each consequent ``out is [hedges] term``, an activation of ``term`` with degree
``hedges(degree)`` (hedges act on the degree, as in fuzzylite), NaN counted as 0.  Rules run in
order, so a proposition on an *output* variable (chained systems) sees the activations of the
rules before it: its degree is the output's grouped degree of that term so far.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fuzzylang import model
from fuzzylang.errors import FuzzyError
from fuzzylang.model import ACTIVATION_NAMES
from fuzzylang.operators import HEDGES, SNORMS, TNORMS, apply_hedges


class EngineError(FuzzyError):
    """A system the engine cannot compile (unknown operator, missing conjunction, ...)."""


def error(message: str, system: model.System | None, pos: model.Pos | None) -> EngineError:
    """An :class:`EngineError` naming the system's file and, when known, line and column."""
    path = "<system>"
    if system is not None:
        path = system.source or f"<system {system.name}>"
    line = column = source_line = None
    if pos is not None:
        line, column = pos.line, pos.column
        try:
            source_line = Path(path).read_text().splitlines()[line - 1]
        except (OSError, IndexError, ValueError):
            source_line = None
    return EngineError(message, path=path, line=line, column=column, source_line=source_line)


@dataclass
class Activation:
    """One triggered consequent: ``term`` of an output with ``degree[N]`` where ``mask[N]``."""

    term: int
    degree: np.ndarray
    mask: np.ndarray | None  # None: present in every row
    implication: str | None


@dataclass
class State:
    """Per-call state: input memberships and the activations of each output so far."""

    values: dict[str, np.ndarray]  # variable name -> value[N] (inputs after lock-range)
    mu: list[np.ndarray]  # per input: float[N, n_terms]
    activations: list[list[Activation]] = field(default_factory=list)
    aggregations: list[str | None] = field(default_factory=list)

    def grouped(self, out: int, term: int, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Grouped degree of ``term`` in output ``out`` (aggregation or unbounded sum) and
        the rows where it is present."""
        w, present = self.grouped_all(out, term + 1, n, only=term)
        return w[:, term], present[:, term]

    def grouped_all(self, out: int, k: int, n: int, only: int | None = None):
        """Grouped degrees ``float[N, k]`` of every term of output ``out`` and where present.

        fuzzylite groups an output's activations by term with its aggregation (unbounded sum
        when it has none); a term no rule activated has degree 0 and is absent.
        """
        agg = SNORMS[self.aggregations[out] or "unbounded_sum"]
        w, present = np.zeros((k, n)), np.zeros((k, n), dtype=bool)  # term-major
        for act in self.activations[out]:
            t = act.term
            if only is not None and t != only:
                continue
            if act.mask is None:
                w[t] = agg(w[t], act.degree)
                present[t] = True
            else:
                w[t] = np.where(act.mask, agg(w[t], act.degree), w[t])
                present[t] |= act.mask
        return w.T, present.T


class _Names:
    """Name -> index tables of one system, built once per compile (the last of repeated names
    but for inputs, as before), so compiling a rule costs O(1) per proposition, not O(terms)."""

    def __init__(self, system: model.System) -> None:
        n_in = len(system.inputs)  # inputs: the first of a repeated name (as list.index)
        self.inputs = {system.inputs[i].name: i for i in range(n_in - 1, -1, -1)}
        self.outputs = {v.name: i for i, v in enumerate(system.outputs)}
        self.input_terms = [{t.name: j for j, t in enumerate(v.terms)} for v in system.inputs]
        self.output_terms = [{t.name: j for j, t in enumerate(v.terms)} for v in system.outputs]

    @staticmethod
    def find(table: dict[str, int], name: str, what: str, system, pos) -> int:
        index = table.get(name)
        if index is None:
            raise error(f"unknown {what} {name!r}", system, pos)
        return index


def compile_expr(expr: model.Expr, system: model.System, block: model.RuleBlock,
                 names: _Names | None = None):
    """Compile an antecedent to ``f(state, n) -> float[N]``."""
    names = _Names(system) if names is None else names
    if isinstance(expr, model.Connective):
        op = block.conjunction if expr.op == "and" else block.disjunction
        table = TNORMS if expr.op == "and" else SNORMS
        if op is None:
            kind = "conjunction" if expr.op == "and" else "disjunction"
            raise error(f"rule block {block.name!r} uses {expr.op!r} but has no {kind}", system,
                        expr.pos)
        if op not in table:
            raise error(f"unknown operator {op!r} in rule block {block.name!r}", system,
                        block.pos)
        fn, left = table[op], compile_expr(expr.left, system, block, names)
        right = compile_expr(expr.right, system, block, names)
        return lambda state, n: fn(left(state, n), right(state, n))
    return _compile_is(expr, system, names)


def _compile_is(prop: model.Is, system: model.System, names: _Names):
    for h in prop.hedges:
        if h not in HEDGES:
            raise error(f"unknown hedge {h!r}", system, prop.pos)
    hedges = prop.hedges
    if hedges and hedges[-1] == "any":
        return lambda state, n: apply_hedges(hedges, np.full(n, np.nan))
    if prop.variable in names.inputs:
        v = names.inputs[prop.variable]
        t = names.find(names.input_terms[v], prop.term, "term", system, prop.pos)
        return lambda state, n: apply_hedges(hedges, state.mu[v][:, t])
    o = names.find(names.outputs, prop.variable, "variable", system, prop.pos)
    t = names.find(names.output_terms[o], prop.term, "term", system, prop.pos)
    return lambda state, n: apply_hedges(hedges, state.grouped(o, t, n)[0])


@dataclass(frozen=True)
class CompiledRule:
    antecedent: object  # f(state, n) -> float[N]
    weight: float
    consequents: tuple[tuple[int, int, tuple[str, ...]], ...]  # (output, term, hedges)


@dataclass(frozen=True)
class CompiledBlock:
    rules: tuple[CompiledRule, ...]
    implication: str | None
    activation: str
    activation_param: tuple


def compile_block(block: model.RuleBlock, system: model.System) -> CompiledBlock:
    if block.implication is not None and block.implication not in TNORMS:
        raise error(f"unknown implication {block.implication!r}", system, block.pos)
    if block.activation not in ACTIVATION_NAMES:
        raise error(f"unknown activation method {block.activation!r}", system, block.pos)
    param = tuple(block.activation_param)
    if block.activation == "threshold" and param and (
            len(param) != 2 or str(param[0]) not in _COMPARE):
        raise error(f"threshold activation takes a comparison ({' '.join(_COMPARE)}) and a "
                    f"value, got {param!r}", system, block.pos)
    names = _Names(system)
    rules = []
    for rule in block.rules:
        cons = []
        for c in rule.consequents:
            o = names.find(names.outputs, c.variable, "output variable", system, c.pos)
            t = names.find(names.output_terms[o], c.term, "term", system, c.pos)
            cons.append((o, t, tuple(c.hedges)))
        rules.append(CompiledRule(compile_expr(rule.antecedent, system, block, names),
                                  rule.weight, tuple(cons)))
    return CompiledBlock(tuple(rules), block.implication, block.activation,
                         tuple(block.activation_param))


_COMPARE = {
    "<": np.less,
    "<=": np.less_equal,
    "==": np.equal,
    "!=": np.not_equal,
    ">=": np.greater_equal,
    ">": np.greater,
}


def run_block(block: CompiledBlock, state: State, n: int) -> None:
    """Fire ``block``'s rules on ``state`` (appends activations), per its activation method."""
    method, param = block.activation, block.activation_param
    if method in ("general", "threshold", "first", "last"):
        order = range(len(block.rules))
        if method == "last":
            order = reversed(order)
        count = np.zeros(n, dtype=int)
        for r in order:
            rule = block.rules[r]
            degree = rule.weight * rule.antecedent(state, n)
            mask = None
            if method == "threshold":
                comparator = param[0] if param else ">"
                mask = _COMPARE[str(comparator)](degree, float(param[1]) if param else 0.0)
            elif method in ("first", "last"):
                limit = int(param[0]) if param else 1
                threshold = float(param[1]) if len(param) > 1 else 0.0
                mask = (count < limit) & (degree > 0.0) & (degree >= threshold)
                count += mask
            _trigger(block, rule, degree, mask, state)
        return
    degrees = np.stack([r.weight * r.antecedent(state, n) for r in block.rules], axis=1)
    positive = degrees > 0.0
    if method in ("highest", "lowest"):
        limit = int(param[0]) if param else 1
        key = np.where(positive, -degrees if method == "highest" else degrees, np.inf)
        rank = np.argsort(np.argsort(key, axis=1, kind="stable"), axis=1, kind="stable")
        masks = positive & (rank < limit)
    elif method == "proportional":
        with np.errstate(all="ignore"):
            total = np.zeros((n, 1))  # rule by rule: a row's sum does not depend on the batch
            for r in range(degrees.shape[1]):
                total = total + np.where(positive[:, r : r + 1], degrees[:, r : r + 1], 0.0)
            degrees = degrees / total
        masks = positive
    else:
        raise error(f"unknown activation method {method!r}", None, None)
    for r, rule in enumerate(block.rules):
        _trigger(block, rule, degrees[:, r], masks[:, r], state)


def _trigger(block, rule, degree, mask, state: State) -> None:
    for o, t, hedges in rule.consequents:
        d = apply_hedges(hedges, degree)
        if not np.isfinite(d).all():
            d = np.nan_to_num(d, nan=0.0, neginf=0.0, posinf=1.0)
        state.activations[o].append(Activation(t, d, mask, block.implication))
