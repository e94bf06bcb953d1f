"""The fuzzylang inference engine: ``compile(system) -> CompiledSystem``, ``infer``, ``infer_one``.

Pipeline per call, vectorized over the leading sample (vehicle) axis ``N``:

1. inputs: lock-range clipping, then every term's membership (terms of one shape in one call);
2. rule blocks in order (``fuzzylang.rules``): activation degrees, activation method, the
   activations each rule adds to its outputs;
3. outputs in declaration order: defuzzify, then default (replaces NaN, e.g. no rule fired)
   and lock-range clipping, as fuzzylite does.

Defuzzification of the integrating defuzzifiers depends on the output's resolution (or
``compile(resolution=...)``): an integer is fuzzylite's midpoint rule on that many divisions
(imported FLL engines use 1000 and reproduce fuzzylite's tables); None (the default) is exact,
a closed form where one applies (centroid, max aggregation, and: gaussian terms with min or
product implication, ``fuzzylang.exact`` for one sigma and height (the paper's system) and
``fuzzylang.exact_gauss`` otherwise; or triangles, trapezoids and rectangles of any corners
and heights with min implication, ``fuzzylang.exact_pl``), and otherwise the midpoint rule
on :data:`FALLBACK_RESOLUTION` divisions.

``infer_one`` runs a plain-Python path (``fuzzylang.single``) when the system allows it and
falls back to ``infer`` on one row otherwise.  Every path gives the same bits for a row,
whatever the batch it is in (its size, its other rows, the row's position): no reduction
depends on the batch (sums over terms, slots and grid points run in a fixed order, see
``defuzz.row_sum`` and ``exact_pl.ordered_sum``), and the single-point path repeats the
vectorized operations on floats in the same order, with numpy's exp/log and scipy's erfc
algorithm (``fuzzylang.erfc``).  tests/fuzzylang/test_bitwise.py checks it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzylang import defuzz, exact, exact_gauss, exact_pl, model, single, terms
from fuzzylang.operators import SNORMS, TNORMS
from fuzzylang.plans import (
    FALLBACK_RESOLUTION,
    InputPlan,
    OutputPlan,
    input_plan,
    output_plan,
)
from fuzzylang.rules import CompiledBlock, EngineError, State, compile_block, error, run_block

#: Batches up to this size run row by row on the single-point path (cheaper than numpy's
#: per-call overhead for a handful of rows).
SMALL_BATCH = 16
#: Rows per block in :func:`infer` (a cache-friendly size, measured on the paper's system).
ROW_BLOCK = 4096
#: Bound on rows * grid points * terms held in memory at once by the grid path.
_CHUNK_ELEMENTS = 1 << 21

__all__ = ["CompiledSystem", "EngineError", "compile", "infer", "infer_one", "infer_stream"]


@dataclass(frozen=True)
class CompiledSystem:
    """A system compiled for inference.  ``input_names``/``output_names`` give column order."""

    system: model.System
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    inputs: tuple[InputPlan, ...]
    blocks: tuple[CompiledBlock, ...]
    outputs: tuple[OutputPlan, ...]
    single: single.SinglePlan | None  # the single-point path, None if it does not apply


def compile(  # noqa: A001
    system: model.System,
    *,
    resolution: int | None = None,
) -> CompiledSystem:
    """Compile ``system`` for :func:`infer`.

    Args:
        system: the resolved model.
        resolution: integration divisions for every integrating defuzzifier, overriding the
            outputs' own ``resolution``; None keeps each output's setting (None = exact).
    """
    if not system.inputs and not system.outputs:
        raise error(f"system {system.name!r} has no variables", system, None)
    inputs = tuple(input_plan(v, system) for v in system.inputs)
    blocks = tuple(compile_block(b, system) for b in system.blocks)
    outputs = tuple(output_plan(v, system, resolution) for v in system.outputs)
    return CompiledSystem(system, system.input_names, system.output_names, inputs, blocks,
                          outputs, single.plan(system, inputs, outputs))


def _fuzzify(plan: InputPlan, x: np.ndarray, env) -> np.ndarray:
    mu = np.empty((x.shape[0], len(plan.terms)))
    xc = x[:, None]
    with np.errstate(all="ignore"):
        for shape, idx, params, h in plan.groups:
            mu[:, idx] = h * terms.MEMBERSHIP[shape](xc, *params)
        mu[np.isnan(x)] = np.nan
    for i in plan.others:
        mu[:, i] = plan.terms[i].fn(x, env)
    return mu


def _grouped(state: State, o: int, k: int, n: int):
    return state.grouped_all(o, k, n)


def _integral(plan: OutputPlan, state: State, o: int, env, n: int) -> np.ndarray:
    var, k = plan.var, len(plan.terms)
    if plan.closed_form is not None:
        w, _ = _grouped(state, o, k, n)
        if plan.closed_form[0] == "gaussian":
            _, order, means, sigma, height, implication = plan.closed_form
            return exact.centroid(w[:, order], means, sigma, height, var.lo, var.hi, implication)
        if plan.closed_form[0] == "gaussian_general":
            _, means, sigmas, heights, implication = plan.closed_form
            return exact_gauss.centroid(w, means, sigmas, heights, var.lo, var.hi, implication)
        _, corners, heights = plan.closed_form
        return exact_pl.centroid(w, corners, heights, var.lo, var.hi)
    res = plan.resolution or FALLBACK_RESOLUTION
    x = defuzz.midpoints(var.lo, var.hi, res)
    acts = state.activations[o]
    grouped = var.aggregation == "max" and len(set(plan.implications)) <= 1
    w = _grouped(state, o, k, n)[0] if grouped else None
    out = np.empty(n)
    step = max(1, _CHUNK_ELEMENTS // (res * max(1, k if grouped else 1)))
    for start in range(0, n, step):
        rows = slice(start, min(n, start + step))
        sub_env = {name: v[rows] for name, v in env.items()}
        mus = [p.fn(x, {nm: v[:, None] for nm, v in sub_env.items()}) for p in plan.terms]
        m = rows.stop - rows.start
        if grouped:
            mu = np.zeros((m, res))
            for t, imp in enumerate(_term_implications(acts, k)):
                if imp is not None:
                    mu = np.maximum(mu, TNORMS[imp](w[rows, t, None], mus[t]))
        else:
            mu = np.zeros((m, res))
            agg = SNORMS[var.aggregation]
            for a in acts:
                new = agg(mu, TNORMS[a.implication](a.degree[rows, None], mus[a.term]))
                mu = new if a.mask is None else np.where(a.mask[rows, None], new, mu)
        out[rows] = defuzz.INTEGRAL[var.defuzzifier](x, mu)
    return out


def _term_implications(acts, k):
    imps = [None] * k
    for a in acts:
        imps[a.term] = a.implication
    return imps


def _weighted(plan: OutputPlan, state: State, o: int, env, n: int) -> np.ndarray:
    w, present = _grouped(state, o, len(plan.terms), n)
    num, den = np.zeros(n), np.zeros(n)
    with np.errstate(all="ignore"):
        for t, p in enumerate(plan.terms):
            if plan.tsukamoto:
                z = terms.INVERSE[p.shape](w[:, t], p.height, *p.params)
            else:
                z = p.fn(w[:, t], env)
            num = num + np.where(present[:, t], w[:, t] * z, 0.0)
            den = den + np.where(present[:, t], w[:, t], 0.0)
        y = num / den
        if plan.var.defuzzifier == "weighted_sum":
            y = y * den
    return np.where(present.any(axis=1), y, np.nan)


def _run(compiled: CompiledSystem, x: np.ndarray, previous=None) -> np.ndarray:
    x = _check(compiled, x)
    n = x.shape[0]
    values: dict[str, np.ndarray] = {}
    for j, p in enumerate(compiled.inputs):
        col = x[:, j]
        values[p.name] = np.clip(col, p.lo, p.hi) if p.lock_range else col
    for p in compiled.outputs:
        values[p.var.name] = np.full(n, np.nan)
    state = State(values, [], [[] for _ in compiled.outputs],
                  [p.var.aggregation for p in compiled.outputs])
    state.mu = [_fuzzify(p, values[p.name], values) for p in compiled.inputs]
    for block in compiled.blocks:
        run_block(block, state, n)
    y = np.empty((n, len(compiled.outputs)))
    for o, plan in enumerate(compiled.outputs):
        if plan.var.defuzzifier in defuzz.WEIGHTED:
            v = _weighted(plan, state, o, values, n)
        else:
            v = _integral(plan, state, o, values, n)
        if previous is not None and plan.var.lock_previous:
            v = _hold_previous(v, previous[o])
        if not np.isnan(plan.var.default):
            v = np.where(np.isnan(v), plan.var.default, v)
        if plan.var.lock_range:
            v = np.clip(v, plan.var.lo, plan.var.hi)
        values[plan.var.name] = v
        y[:, o] = v
    return y


def _hold_previous(v: np.ndarray, last: float) -> np.ndarray:
    """Replace each NaN by the latest non-NaN value before it (``last`` before the first)."""
    ok = ~np.isnan(v)
    idx = np.where(ok, np.arange(v.size), -1)
    np.maximum.accumulate(idx, out=idx)
    return np.where(idx >= 0, v[np.maximum(idx, 0)], last)


def _check(compiled: CompiledSystem, x) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    n_in = len(compiled.input_names)
    if x.ndim != 2 or x.shape[1] != n_in:
        raise error(
            f"system {compiled.system.name!r}: expected inputs of shape (N, {n_in}) "
            f"({', '.join(compiled.input_names)}), got {x.shape}", compiled.system, None
        )
    return x


def infer(compiled: CompiledSystem, x) -> np.ndarray:
    """Outputs ``float[N, n_out]`` for inputs ``x[N, n_in]`` (columns as ``input_names``).

    Stateless: ``lock_previous`` is honoured only by :func:`infer_stream`.  Large batches run
    in blocks of :data:`ROW_BLOCK` rows, which keeps the working set in cache; batches of at
    most :data:`SMALL_BATCH` rows go through the single-point path when it is numpy-free.
    """
    x = _check(compiled, x)
    n = x.shape[0]
    if n <= SMALL_BATCH and compiled.single is not None and compiled.single.pure:
        return _small_batch(compiled, x)
    if n <= ROW_BLOCK:
        return _run(compiled, x)
    y = np.empty((n, len(compiled.outputs)))
    for start in range(0, n, ROW_BLOCK):
        y[start : start + ROW_BLOCK] = _run(compiled, x[start : start + ROW_BLOCK])
    return y


def _small_batch(compiled: CompiledSystem, x: np.ndarray) -> np.ndarray:
    """A few rows on the single-point path; rows it declines (NaN) on the vectorized one."""
    y = np.empty((x.shape[0], len(compiled.outputs)))
    declined = []
    for i, row in enumerate(x):
        one = compiled.single(row)
        if one is None:
            declined.append(i)
        else:
            y[i] = one
    if declined:
        y[declined] = _run(compiled, x[declined])
    return y


def infer_stream(compiled: CompiledSystem, x, *, previous=None) -> np.ndarray:
    """Like :func:`infer`, with rows taken as consecutive time steps of one controller.

    Outputs with ``lock_previous`` hold their last valid value through NaN rows; ``previous``
    (float[n_out], NaN by default) is the value before the first row.
    """
    prev = np.full(len(compiled.outputs), np.nan) if previous is None else np.asarray(previous)
    return _run(compiled, x, prev)


def infer_one(compiled: CompiledSystem, x) -> np.ndarray:
    """Outputs ``float[n_out]`` for one input vector ``x[n_in]`` (fast single-point path).

    The same bits as the row of :func:`infer` for ``x`` in any batch.
    """
    if compiled.single is not None:
        y = compiled.single(x)
        if y is not None:
            return y
    return _run(compiled, np.asarray(x, dtype=float).reshape(1, -1))[0]
