"""Batched inference gives the same bits as the single-point path, whatever the batch.

For every system (the repository's .fz files, generated systems of every term shape,
operator, activation method and defuzzifier, pyfuzzylite's example engines), rows on and
around the edges (NaN, every term breakpoint, the domain ends and beyond, no rule firing)
and random rows are evaluated one by one with ``infer_one`` and inside shuffled batches of
1, 2, 15, 16, 17, 1,000 (and 10,000) rows among other rows: the bit patterns must be equal
(NaN equal to NaN).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import fuzzylang
from fuzzylang import engine, erfc, terms
from fuzzylang import model as M

ROOT = Path(__file__).resolve().parents[2]
RULE_FILES = sorted((ROOT / "missions").rglob("*.fz"))
SMALL_SIZES = (1, 2, 15, 16, 17)


def same_bits(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Elementwise: equal bit patterns, or both NaN."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return (a.view(np.int64) == b.view(np.int64)) | (np.isnan(a) & np.isnan(b))


def edge_rows(system: M.System, rng: np.random.Generator, n_random: int,
              breakpoints: int | None = None) -> np.ndarray:
    """Random rows, then rows with one input on an edge: NaN, a term breakpoint (at most
    ``breakpoints`` of them per input, drawn at random), a domain end or beyond it (the other
    inputs random), and rows with every input on a breakpoint."""
    lo = np.array([v.lo for v in system.inputs])
    hi = np.array([v.hi for v in system.inputs])
    rows = [rng.uniform(lo, hi) for _ in range(n_random)]
    for i, var in enumerate(system.inputs):
        span = var.hi - var.lo
        points = {var.lo, var.hi, var.lo - 0.5 * span, var.hi + 0.5 * span, math.nan}
        corners = sorted({float(p) for t in var.terms for p in t.params
                          if t.shape in terms.MEMBERSHIP and math.isfinite(p)})
        if breakpoints is not None and len(corners) > breakpoints:
            corners = rng.choice(corners, breakpoints, replace=False).tolist()
        points |= set(corners)
        for p in sorted(points, key=lambda v: (math.isnan(v), v)):
            row = rng.uniform(lo, hi)
            row[i] = p
            rows.append(row)
    corners = [sorted({float(p) for t in v.terms for p in t.params
                       if t.shape in terms.MEMBERSHIP and math.isfinite(p)} | {v.lo, v.hi})
               for v in system.inputs]
    for _ in range(3 * n_random // 4 + 4):
        rows.append(np.array([rng.choice(c) for c in corners]))
    return np.array(rows, dtype=float)


def check_system(compiled, x: np.ndarray, rng: np.random.Generator, big=(1000,)) -> int:
    """Assert every batch reproduces ``infer_one`` row by row; returns the rows checked."""
    one = np.array([engine.infer_one(compiled, row) for row in x])
    assert one.shape == (len(x), len(compiled.output_names))
    n = len(x)
    for size in SMALL_SIZES:
        for _ in range(3):
            idx = rng.choice(n, size=min(size, n), replace=size > n)
            _assert_batch(compiled, x, one, idx, f"batch of {size}")
    whole = rng.permutation(n)
    _assert_batch(compiled, x, one, whole, f"all {n} rows shuffled")
    for size in big:
        idx = rng.integers(0, n, size)  # each row among many others, anywhere in the batch
        _assert_batch(compiled, x, one, idx, f"batch of {size}")
    return n


def _assert_batch(compiled, x, one, idx, what: str) -> None:
    got = engine.infer(compiled, x[idx])
    same = same_bits(got, one[idx]).all(axis=1)
    if not same.all():
        k = int(np.flatnonzero(~same)[0])
        row = x[idx[k]]
        raise AssertionError(
            f"{compiled.system.name}: {what}: {np.count_nonzero(~same)} rows differ; first: "
            f"x = {row.tolist()}, batch {got[k].tolist()} != infer_one {one[idx[k]].tolist()}")


# --- the repository's rule files ------------------------------------------------------------


@pytest.mark.parametrize("path", RULE_FILES, ids=lambda p: p.stem)
def test_repo_rule_files_batch_equals_single_point(path):
    rng = np.random.default_rng(10)
    system = fuzzylang.load(path)
    compiled = engine.compile(system)
    x = edge_rows(system, rng, 1500)
    check_system(compiled, x, rng, big=(1000, 10_000))


def test_paper_system_takes_the_fast_paths():
    compiled = engine.compile(fuzzylang.load(ROOT / "missions/rules/formation_heading.fz"))
    assert compiled.single is not None and compiled.single.pure
    assert compiled.outputs[0].closed_form[0] == "gaussian"


def test_a_row_does_not_depend_on_the_others():
    # the same row alone, among rows with more active terms, and in blocks of 4096
    compiled = engine.compile(fuzzylang.load(ROOT / "missions/rules/formation_heading.fz"))
    rng = np.random.default_rng(3)
    row = np.array([[0.05, 1.0]])  # ZrH-dominated: few active terms
    crowd = np.column_stack([rng.uniform(-1.2, 1.2, 9000), rng.uniform(-1.35, 3.0, 9000)])
    alone = engine.infer(compiled, row)
    for pos in (0, 17, 4095, 4096, 8999):
        batch = np.insert(crowd, pos, row[0], axis=0)
        assert same_bits(engine.infer(compiled, batch)[pos], alone[0]).all()


# --- generated systems --------------------------------------------------------------------------

MEMBERSHIP_SHAPES = sorted(s for s in terms.MEMBERSHIP)
ANY_SHAPE = [*MEMBERSHIP_SHAPES, "function"]
MONOTONIC = ("ramp", "sigmoid", "s_shape", "z_shape", "concave")
PIECEWISE_LINEAR = ("triangle", "trapezoid", "rectangle")


def _params(shape: str, lo: float, hi: float, rng) -> tuple[float, ...]:
    span = hi - lo

    def pts(k):
        return tuple(sorted(np.round(rng.uniform(lo, hi, k), 2).tolist()))

    width = round(float(rng.uniform(0.05, 0.5)) * span, 3)
    slope = round(float(rng.uniform(2, 40)) / span, 3) * float(rng.choice([-1.0, 1.0]))
    if shape in ("triangle", "rectangle", "s_shape", "z_shape", "arc", "semi_ellipse"):
        p = pts(3 if shape == "triangle" else 2)
        if shape == "triangle" and rng.random() < 0.2:
            p = (p[0], p[0], p[2])  # a shoulder
        return p
    if shape in ("trapezoid", "pi_shape"):
        p = pts(4)
        if shape == "trapezoid" and rng.random() < 0.3:
            p = (lo, lo, p[2], p[3]) if rng.random() < 0.5 else (p[0], p[1], hi, hi)
        return p
    if shape in ("gaussian", "spike", "cosine"):
        return (round(float(rng.uniform(lo, hi)), 2), width)
    if shape == "gaussian2":
        a, b = pts(2)
        return (a, width, b, width * 0.5)
    if shape == "bell":
        return (round(float(rng.uniform(lo, hi)), 2), width, float(rng.choice([0.5, 1, 2, 3])))
    if shape == "sigmoid":
        return (round(float(rng.uniform(lo, hi)), 2), slope)
    if shape in ("sigmoid_difference", "sigmoid_product"):
        a, b = pts(2)
        return (a, abs(slope), b, -abs(slope) if shape == "sigmoid_product" else abs(slope))
    if shape in ("ramp", "concave", "binary"):
        a, b = pts(2)
        return (a, b) if rng.random() < 0.5 else (b, a)
    if shape == "discrete":
        xs = pts(int(rng.integers(3, 6)))
        return tuple(v for x in xs for v in (x, round(float(rng.uniform(0, 1)), 1)))
    raise AssertionError(shape)


def _terms(shapes, lo, hi, count, rng, heights=True):
    out = []
    for i in range(count):
        shape = str(rng.choice(shapes))
        h = float(rng.choice([1.0, 1.0, 0.75, 0.5])) if heights else 1.0
        if shape == "function":  # a formula of x (fuzzylite's Function term)
            c, w = round(float(rng.uniform(lo, hi)), 2), round(0.3 * (hi - lo), 2)
            out.append(M.Term(f"t{i}", shape, (), formula=f"1 / (1 + ((x - {c}) / {w})^2)"))
            continue
        out.append(M.Term(f"t{i}", shape, _params(shape, lo, hi, rng), height=h))
    return tuple(out)


def _antecedent(inputs, rng, depth=0):
    if depth >= 2 or rng.random() < 0.45:
        var = inputs[int(rng.integers(len(inputs)))]
        hedges = () if rng.random() < 0.7 else (str(rng.choice(M.HEDGE_NAMES[:5])),)
        return M.Is(var.name, str(rng.choice([t.name for t in var.terms])), hedges)
    op = "and" if rng.random() < 0.65 else "or"
    return M.Connective(op, _antecedent(inputs, rng, depth + 1), _antecedent(inputs, rng,
                                                                                 depth + 1))


def _activation(rng):
    method = str(rng.choice(M.ACTIVATION_NAMES))
    param = {"first": (int(rng.integers(1, 3)),), "last": (int(rng.integers(1, 3)),),
             "highest": (int(rng.integers(1, 3)),), "lowest": (2,),
             "threshold": (str(rng.choice([">", ">=", "<"])), 0.3)}.get(method, ())
    return method, param


def random_system(seed: int) -> M.System:
    """A random valid-looking system (the engine may still reject it: the caller skips)."""
    rng = np.random.default_rng(seed)
    kind = str(rng.choice(["mamdani", "mamdani", "mamdani", "sugeno", "tsukamoto"]))
    inputs = []
    for i in range(int(rng.integers(1, 4))):
        lo = round(float(rng.uniform(-5, 5)), 1)
        hi = lo + round(float(rng.uniform(0.5, 10)), 1)
        inputs.append(M.InputVariable(f"x{i}", lo, hi, _terms(ANY_SHAPE, lo, hi,
                                                              int(rng.integers(2, 5)), rng),
                                      lock_range=bool(rng.random() < 0.5)))
    closed = kind == "mamdani" and rng.random() < 0.5  # steer towards a closed form
    outputs = []
    for o in range(int(rng.integers(1, 3))):
        lo = round(float(rng.uniform(-3, 3)), 1)
        hi = lo + round(float(rng.uniform(0.5, 6)), 1)
        k = int(rng.integers(2, 6))
        if kind == "sugeno":
            ts = tuple(M.Term(f"t{i}", "constant", (round(float(rng.uniform(lo, hi)), 2),))
                       if rng.random() < 0.5 else
                       M.Term(f"t{i}", "linear", tuple(np.round(rng.uniform(-2, 2, len(inputs)
                                                                            + 1), 1).tolist()))
                       for i in range(k))
            defuzz = str(rng.choice(["weighted_average", "weighted_sum"]))
            agg = rng.choice([None, "max", "probabilistic_sum", "unbounded_sum"])
            res = None
        elif kind == "tsukamoto":
            ts = _terms(MONOTONIC, lo, hi, k, rng, heights=False)
            defuzz, agg, res = "weighted_average", None, None
        else:
            if closed:
                shapes = ["gaussian"] if rng.random() < 0.5 else list(PIECEWISE_LINEAR)
                ts = _terms(shapes, lo, hi, k, rng, heights=rng.random() < 0.5)
                if shapes == ["gaussian"] and rng.random() < 0.5:  # one sigma: exact.py
                    sigma = round(float(rng.uniform(0.1, 0.5)) * (hi - lo), 3)
                    ts = tuple(M.Term(t.name, "gaussian", (t.params[0], sigma)) for t in ts)
                defuzz, agg, res = "centroid", "max", None
            else:
                ts = _terms(ANY_SHAPE, lo, hi, k, rng)
                defuzz = str(rng.choice(M.DEFUZZIFIER_NAMES[:5]))
                agg = str(rng.choice(M.SNORM_NAMES))
                res = int(rng.choice([37, 200, 501]))
        outputs.append(M.OutputVariable(f"y{o}", lo, hi, ts, aggregation=agg,
                                        defuzzifier=defuzz, resolution=res,
                                        default=float(rng.choice([math.nan, 0.0])),
                                        lock_range=bool(rng.random() < 0.5)))
    blocks = []
    for b in range(int(rng.integers(1, 3))):
        rules = []
        for _ in range(int(rng.integers(2, 9))):
            cons = []
            for out in outputs[: int(rng.integers(1, len(outputs) + 1))]:
                hedges = () if kind != "mamdani" or rng.random() < 0.8 else ("very",)
                cons.append(M.Is(out.name, str(rng.choice([t.name for t in out.terms])),
                                 hedges))
            rules.append(M.Rule(_antecedent(inputs, rng), tuple(cons),
                                weight=float(rng.choice([1.0, 1.0, 0.5, 0.8]))))
        simple = closed or rng.random() < 0.4
        method, param = ("general", ()) if simple else _activation(rng)
        blocks.append(M.RuleBlock(
            tuple(rules), name=f"b{b}",
            conjunction="min" if closed else str(rng.choice(M.TNORM_NAMES)),
            disjunction="max" if closed else str(rng.choice(M.SNORM_NAMES)),
            implication="min" if closed or rng.random() < 0.3 else str(
                rng.choice(M.TNORM_NAMES)),
            activation=method, activation_param=param))
    return M.System(f"random{seed}", kind, tuple(inputs), tuple(outputs), tuple(blocks))


def test_generated_systems_batch_equals_single_point():
    checked, kinds, closed, single, no_rule_fired, huge = 0, set(), set(), 0, 0, 0
    seen = set()
    for seed in range(120):
        system = random_system(seed)
        try:
            compiled = engine.compile(system)
        except engine.EngineError:
            continue
        rng = np.random.default_rng(seed)
        x = edge_rows(system, rng, 12, breakpoints=8)
        cheap = all(p.closed_form is not None or p.resolution is None and p.var.defuzzifier
                    in ("weighted_average", "weighted_sum") for p in compiled.outputs)
        big = (1000, 10_000) if cheap and huge < 12 else (1000,)
        huge += len(big) == 2
        check_system(compiled, x, rng, big=big)
        checked += 1
        kinds.add(system.kind)
        seen |= {("shape", t.shape) for v in system.inputs + system.outputs for t in v.terms}
        seen |= {("defuzzifier", v.defuzzifier) for v in system.outputs}
        seen |= {("aggregation", v.aggregation) for v in system.outputs}
        for blk in system.blocks:
            seen |= {("tnorm", blk.conjunction), ("tnorm", blk.implication),
                     ("snorm", blk.disjunction), ("activation", blk.activation)}
        closed |= {p.closed_form[0] for p in compiled.outputs if p.closed_form is not None}
        single += compiled.single is not None
        y = engine.infer(compiled, x[~np.isnan(x).any(axis=1)])
        no_rule_fired += int(np.isnan(y).any())  # rows where nothing fired: NaN (no default)
    assert checked >= 85 and kinds == {"mamdani", "sugeno", "tsukamoto"}
    assert closed == {"gaussian", "gaussian_general", "piecewise_linear"}
    assert single >= 20  # the single-point path itself took part, not only its fallback
    assert no_rule_fired >= 10 and huge == 12
    every = ({("shape", sh) for sh in M.TERM_SHAPES}
             | {("defuzzifier", d) for d in M.DEFUZZIFIER_NAMES}
             | {("tnorm", t) for t in M.TNORM_NAMES} | {("snorm", t) for t in M.SNORM_NAMES}
             | {("aggregation", t) for t in M.SNORM_NAMES}
             | {("activation", a) for a in M.ACTIVATION_NAMES})
    assert every <= seen, sorted(every - seen)


# --- pyfuzzylite's example engines ----------------------------------------------------------


@pytest.mark.reference
def test_fuzzylite_examples_batch_equals_single_point(fll_example):
    from fuzzylang import fll

    system = fll.read(fll_example)
    compiled = engine.compile(system)
    rng = np.random.default_rng(4)
    table = np.loadtxt(fll_example.with_suffix(".fld"), skiprows=1, ndmin=2)
    x = np.vstack([table[:: max(1, len(table) // 40), : len(system.inputs)],
                   edge_rows(system, rng, 8)])
    check_system(compiled, x, rng, big=(300,))


# --- the pieces the single-point path relies on ----------------------------------------------


def test_erfc_float_is_scipys_erfc_bit_for_bit():
    from scipy.special import erfc as scipy_erfc

    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(-30, 30, 40_000), rng.standard_normal(40_000),
                        rng.uniform(0.99, 1.01, 5000), rng.uniform(7.99, 8.01, 5000),
                        [0.0, -0.0, 1.0, -1.0, 8.0, -8.0, 26.6, 27.3, -27.3, 1e-300,
                         math.inf, -math.inf, math.nan]])
    ours = np.array([erfc.erfc_float(v) for v in x.tolist()])
    assert same_bits(ours, scipy_erfc(x)).all()


@pytest.mark.parametrize("fn", [np.exp, np.log], ids=["exp", "log"])
def test_numpy_transcendentals_do_not_depend_on_the_array(fn):
    # the single-point path calls them on a few values; the batched path on long arrays
    rng = np.random.default_rng(1)
    x = rng.uniform(1e-6, 40.0, 4099) * (1.0 if fn is np.log else -1.0)
    whole = fn(x)
    for size in range(1, 18):
        for start in (0, 1, 5, 8, 4000):
            assert same_bits(fn(np.array(x[start : start + size].tolist())),
                             whole[start : start + size]).all()
    assert same_bits(np.array([fn(v) for v in x[:200].tolist()]), whole[:200]).all()
