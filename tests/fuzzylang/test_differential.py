"""Differential tests: random fuzzy systems give the same outputs here and in pyfuzzylite.

Hypothesis (derandomized) generates systems: random terms of every shape FLL shares with the
model, random antecedent trees with hedges, rule weights, every t-norm and s-norm, Mamdani
outputs with every integrating defuzzifier, Sugeno outputs with constant and linear terms,
Tsukamoto outputs with monotonic terms,
and every activation method (General, Proportional, Threshold, First, Last, Highest, Lowest).
Each system is written as FLL by ``fuzzylang.fll.dumps``, read back by ``fuzzylang.fll.loads``,
compiled and evaluated on random inputs (some outside the range, some NaN).  All systems go
to the reference engine in one subprocess call, so the generation runs first (collecting
cases) and the comparison after; a failure prints the FLL text of the first system that
differs, ready for ``uucv fuzzy eval``.  Outputs match to 1e-6, except a smallest, mean or
largest of maximum on a plateau of tied maxima, where the two engines' roundings pick
different tied points: there the reference's answer must be one of our tied maxima (a
weaker check, needed once in 100 systems of an earlier draw).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from fuzzylang import fll
from fuzzylang import model as m
from tests.hypothesis_constants import without_project_constants

pytestmark = pytest.mark.reference

N_SYSTEMS = 100
N_POINTS = 8
ATOL = 1e-6

#: Shapes drawn for input terms and Mamdani output terms, with their parameter generators.
SHAPES = ("triangle", "trapezoid", "rectangle", "gaussian", "gaussian2", "bell", "sigmoid",
          "sigmoid_difference", "sigmoid_product", "s_shape", "z_shape", "pi_shape", "ramp",
          "spike", "cosine", "concave", "discrete")
DEFUZZIFIERS = ("centroid", "bisector", "mean_of_maximum", "smallest_of_maximum",
                "largest_of_maximum")
OF_MAXIMUM = ("mean_of_maximum", "smallest_of_maximum", "largest_of_maximum")
HEDGES = ("very", "somewhat", "extremely", "seldom", "not")


def _round(x: float) -> float:
    return round(x, 3)


@st.composite
def term_params(draw, shape: str, lo: float, hi: float) -> tuple[float, ...]:
    """Valid, non-degenerate parameters of ``shape`` inside ``[lo, hi]``."""
    span = hi - lo
    frac = st.integers(0, 1000).map(lambda i: lo + span * i / 1000)

    def points(k: int) -> list[float]:
        return sorted(draw(st.lists(frac, min_size=k, max_size=k, unique=True)))

    width = st.integers(5, 50).map(lambda i: _round(span * i / 100))
    slope = st.integers(2, 40).map(lambda i: i / span).map(_round)
    if shape in ("triangle", "rectangle", "s_shape", "z_shape"):
        return tuple(points(3 if shape == "triangle" else 2))
    if shape in ("trapezoid", "pi_shape"):
        return tuple(points(4))
    if shape in ("gaussian", "spike", "cosine"):
        return (draw(frac), draw(width))
    if shape == "gaussian2":
        a, b = points(2)
        return (a, draw(width), b, draw(width))
    if shape == "bell":
        return (draw(frac), draw(width), draw(st.sampled_from([0.5, 1.0, 2.0, 3.0])))
    if shape == "sigmoid":
        return (draw(frac), draw(slope) * draw(st.sampled_from([-1, 1])))
    if shape in ("sigmoid_difference", "sigmoid_product"):
        a, b = points(2)
        sign = -1 if shape == "sigmoid_product" else 1
        return (a, draw(slope), b, sign * draw(slope))
    if shape in ("ramp", "concave"):
        a, b = points(2)
        return (a, b) if draw(st.booleans()) else (b, a)
    if shape == "discrete":
        xs = points(draw(st.integers(3, 5)))
        ys = draw(st.lists(st.integers(0, 10).map(lambda i: i / 10), min_size=len(xs),
                           max_size=len(xs)))
        return tuple(v for pair in zip(xs, ys, strict=True) for v in pair)
    raise AssertionError(shape)


@st.composite
def terms(draw, lo: float, hi: float, count: int, heights: bool = True) -> tuple[m.Term, ...]:
    out = []
    for i in range(count):
        shape = draw(st.sampled_from(SHAPES))
        height = draw(st.sampled_from([1.0, 1.0, 1.0, 0.75, 0.5])) if heights else 1.0
        out.append(m.Term(f"t{i}", shape, draw(term_params(shape, lo, hi)), height=height))
    return tuple(out)


@st.composite
def universe(draw) -> tuple[float, float]:
    lo = draw(st.integers(-100, 100)) / 10
    return lo, lo + draw(st.integers(5, 200)) / 10


@st.composite
def sugeno_terms(draw, lo: float, hi: float, n_inputs: int, count: int):
    out = []
    for i in range(count):
        if draw(st.booleans()):
            value = _round(lo + (hi - lo) * draw(st.integers(0, 100)) / 100)
            out.append(m.Term(f"t{i}", "constant", (value,)))
        else:
            coef = st.integers(-20, 20).map(lambda k: k / 10)
            out.append(m.Term(f"t{i}", "linear", tuple(draw(coef) for _ in range(n_inputs + 1))))
    return tuple(out)


@st.composite
def tsukamoto_terms(draw, lo: float, hi: float, count: int):
    """Monotonic terms (Tsukamoto consequents: the engine inverts them)."""
    shapes = st.sampled_from(["ramp", "sigmoid", "s_shape", "z_shape", "concave"])
    return tuple(m.Term(f"t{i}", shape, draw(term_params(shape, lo, hi)))
                 for i, shape in enumerate(draw(st.lists(shapes, min_size=count,
                                                         max_size=count))))


@st.composite
def antecedent(draw, inputs: tuple[m.InputVariable, ...], depth: int = 0) -> m.Expr:
    if depth >= 2 or draw(st.integers(0, 2)) == 0:
        v = draw(st.sampled_from(inputs))
        hedges = tuple(draw(st.lists(st.sampled_from(HEDGES), max_size=2)))
        return m.Is(v.name, draw(st.sampled_from(v.terms)).name, hedges)
    op = draw(st.sampled_from(["and", "or"]))
    return m.Connective(op, draw(antecedent(inputs, depth + 1)),
                        draw(antecedent(inputs, depth + 1)))


@st.composite
def systems(draw) -> m.System:
    n_in = draw(st.integers(1, 3))
    inputs = []
    for i in range(n_in):
        lo, hi = draw(universe())
        count = draw(st.integers(2, 4))
        inputs.append(m.InputVariable(f"in{i}", lo, hi, draw(terms(lo, hi, count)),
                                      lock_range=draw(st.booleans())))
    inputs = tuple(inputs)
    outputs = []
    for k in range(draw(st.integers(1, 2))):
        lo, hi = draw(universe())
        if draw(st.integers(0, 2)) > 0:  # Mamdani output, fuzzylite's resolution
            defuzzifier = draw(st.sampled_from(DEFUZZIFIERS))
            # The of-maximum defuzzifiers pick the grid points tied at the maximum, so a
            # one-ulp difference (fuzzylite's h / (1 + e) against h * (1 / (1 + e)) for a
            # sigmoid of height h < 1 near saturation) moves them by whole grid steps; see
            # docs/fuzzylite-interop.md.  Their output terms keep height 1.
            plain = defuzzifier in OF_MAXIMUM
            outputs.append(m.OutputVariable(
                f"out{k}", lo, hi, draw(terms(lo, hi, draw(st.integers(2, 4)), not plain)),
                aggregation=draw(st.sampled_from(m.SNORM_NAMES)),
                defuzzifier=defuzzifier, resolution=1000,
                default=draw(st.sampled_from([math.nan, math.nan, lo])),
                lock_range=draw(st.booleans())))
        else:
            count = draw(st.integers(2, 3))
            kind = draw(st.sampled_from(["sugeno", "sugeno", "tsukamoto"]))
            made = (draw(sugeno_terms(lo, hi, n_in, count)) if kind == "sugeno"
                    else draw(tsukamoto_terms(lo, hi, count)))
            outputs.append(m.OutputVariable(
                f"out{k}", lo, hi, made,
                aggregation=draw(st.sampled_from((None, None, "max", "probabilistic_sum"))),
                defuzzifier=draw(st.sampled_from(("weighted_average", "weighted_sum")))))
    rules = []
    for _ in range(draw(st.integers(2, 6))):
        targets = draw(st.lists(st.sampled_from(outputs), min_size=1, max_size=len(outputs),
                                unique_by=lambda v: v.name))
        # A hedge on one conclusion (fuzzylite carries consequent hedges on to the following
        # conclusions; fll.dumps orders them so that one hedged conclusion is expressible).
        hedge = tuple(draw(st.lists(st.sampled_from(["very", "somewhat"]), max_size=1)))
        consequents = tuple(m.Is(v.name, draw(st.sampled_from(v.terms)).name,
                                 hedge if i == 0 else ())
                            for i, v in enumerate(targets))
        rules.append(m.Rule(draw(antecedent(inputs)), consequents,
                            draw(st.sampled_from([1.0, 1.0, 0.5, 0.8]))))
    block = m.RuleBlock(tuple(rules), conjunction=draw(st.sampled_from(m.TNORM_NAMES)),
                        disjunction=draw(st.sampled_from(m.SNORM_NAMES)),
                        implication=draw(st.sampled_from(m.TNORM_NAMES)))
    return m.System("random", "hybrid", inputs, tuple(outputs), (block,))


@st.composite
def cases(draw):
    system = draw(systems())
    rows = []
    for _ in range(N_POINTS):
        row = []
        for v in system.inputs:
            span = v.hi - v.lo
            row.append(v.lo - 0.1 * span + 1.2 * span * draw(st.integers(0, 1000)) / 1000)
        rows.append(row)
    if draw(st.booleans()):
        rows[draw(st.integers(0, N_POINTS - 1))][0] = math.nan
    return system, np.array(rows, dtype=float)


#: Activation methods, assigned in turn to the generated systems (hypothesis would favour
#: the first of a sampled list): General for 4 in 10, every other method at least once.
ACTIVATIONS = (("general", ()), ("proportional", ()), ("general", ()),
               ("threshold", (">=", 0.25)), ("first", (2.0, 0.1)), ("general", ()),
               ("last", (1.0, 0.0)), ("highest", (2.0,)), ("general", ()),
               ("lowest", (1.0,)), ("threshold", ("<", 0.5)))


def _cycle_defuzzifier(v: m.OutputVariable, i: int) -> m.OutputVariable:
    """Outputs take the defuzzifiers of their kind in turn (see :func:`systems` for why the
    of-maximum ones keep height-1 terms)."""
    if v.defuzzifier not in DEFUZZIFIERS:  # weighted: average and sum in turn
        return replace(v, defuzzifier=("weighted_average", "weighted_sum")[i % 2])
    name = DEFUZZIFIERS[i % len(DEFUZZIFIERS)]
    if name in OF_MAXIMUM:
        v = replace(v, terms=tuple(replace(t, height=1.0) for t in v.terms))
    return replace(v, defuzzifier=name)


def _collect() -> list[tuple[m.System, np.ndarray]]:
    collected: list = []

    @settings(max_examples=N_SYSTEMS, derandomize=True, database=None, deadline=None,
              phases=[Phase.generate], suppress_health_check=list(HealthCheck))
    @given(case=cases())
    def collect(case):
        system, x = case
        i = len(collected)
        activation, param = ACTIVATIONS[i % len(ACTIVATIONS)]
        block = replace(system.blocks[0], activation=activation, activation_param=param)
        outputs = tuple(_cycle_defuzzifier(v, i) for v in system.outputs)
        collected.append((replace(system, outputs=outputs, blocks=(block,)), x))

    with without_project_constants():  # the draw depends on this file alone
        collect()
    return collected


@pytest.fixture(scope="module")
def compared(fuzzylite_ref):
    """[(fll_text, x, ours, theirs)] for every generated case, one reference call for all."""
    import fuzzylang

    generated = _collect()
    texts = [fll.dumps(system) for system, _ in generated]
    theirs = fuzzylite_ref.evaluate([(t, x) for t, (_, x) in zip(texts, generated, strict=True)])
    out = []
    for text, (_, x), ref in zip(texts, generated, theirs, strict=True):
        engine = fuzzylang.compile(fll.loads(text))
        out.append((text, x, fuzzylang.infer(engine, x), ref))
    return out


def test_generated_enough_distinct_systems(compared):
    assert len(compared) == N_SYSTEMS
    assert len({text for text, *_ in compared}) > 0.9 * N_SYSTEMS


def test_reference_engine_accepted_every_system(compared):
    errors = [(text, ref) for text, _, _, ref in compared if isinstance(ref, str)]
    assert not errors, errors[0]


#: Relative margin within which two sampled memberships tie for the maximum.
TIE_RTOL = 1e-9


def _near_maximum_hulls(text: str, x: np.ndarray) -> dict[int, np.ndarray]:
    """``{output index: float[N, 2]}``: for each of-maximum output, the smallest and largest
    grid point where *our* aggregated membership is within :data:`TIE_RTOL` of its row's
    maximum.  Where the maximum is a plateau (a clipped term, a saturated s-norm) the engines'
    roundings decide which of its points compare equal to the maximum, so a smallest, mean or
    largest of maximum may differ by grid steps without either engine being wrong; any
    answer inside this hull is one of the tied maxima."""
    import fuzzylang
    from fuzzylang import defuzz

    system = fll.loads(text)
    outputs = [o for o, v in enumerate(system.outputs) if v.defuzzifier in OF_MAXIMUM]
    captured: list = []
    saved = {name: defuzz.INTEGRAL[name] for name in OF_MAXIMUM}

    def recording(fn):
        def wrapper(grid, mu):
            captured.append((grid, mu.copy()))
            return fn(grid, mu)
        return wrapper

    try:
        for name in OF_MAXIMUM:
            defuzz.INTEGRAL[name] = recording(saved[name])
        fuzzylang.infer(fuzzylang.compile(system), x)
    finally:
        defuzz.INTEGRAL.update(saved)
    hulls = {}
    for o, (grid, mu) in zip(outputs, captured, strict=True):  # the engine's output order
        top = mu.max(axis=1, keepdims=True)
        tied = (mu > 0.0) & (mu >= top * (1.0 - TIE_RTOL))
        lo = np.where(tied, grid, np.inf).min(axis=1)
        hi = np.where(tied, grid, -np.inf).max(axis=1)
        hulls[o] = np.stack([lo, hi], axis=-1)
    return hulls


def _ties_explain(text: str, x: np.ndarray, ref: np.ndarray, same: np.ndarray) -> bool:
    """Every mismatch is an of-maximum output whose reference value is one of our tied
    maxima (:func:`_near_maximum_hulls`)."""
    hulls = _near_maximum_hulls(text, x)
    for i, o in np.argwhere(~same):
        if o not in hulls or not hulls[o][i, 0] - ATOL <= ref[i, o] <= hulls[o][i, 1] + ATOL:
            return False
    return True


def test_outputs_match_pyfuzzylite(compared):
    bad = []
    for text, x, ours, ref in compared:
        if isinstance(ref, str):
            continue
        same = np.isclose(ours, ref, rtol=0.0, atol=ATOL) | (np.isnan(ours) & np.isnan(ref))
        if not same.all() and not _ties_explain(text, x, ref, same):
            i = int(np.argwhere(~same)[0][0])
            bad.append(f"{text}\ninput {x[i].tolist()}: ours {ours[i].tolist()}, "
                       f"fuzzylite {ref[i].tolist()}")
    assert not bad, f"{len(bad)} of {len(compared)} systems differ; first:\n{bad[0]}"
