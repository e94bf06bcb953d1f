"""The inference engine: the paper's system (exact vs grids vs fuzzylite), semantics by hand."""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fuzzylang
from fuzzylang import engine
from fuzzylang import model as M

ROOT = Path(__file__).resolve().parents[2]
REF_PYTHON = Path(os.environ.get("UUCV_FUZZYLITE_PYTHON") or ROOT / ".venv-ref/bin/python")
REF_SCRIPT = ROOT / "benchmarks/_fuzzylite_bench.py"

DY = "NVL NL NM NS ZR PS PM PL PVL".split()
RT = "VInc Inc Same Dec VDec".split()
TABLE = """ZrH PVLH PVLH PLH PMH | ZrH PVLH PLH PMH PSH | ZrH PLH PMH PSH ZrH | ZrH PMH PSH ZrH ZrH
 | ZrH ZrH ZrH ZrH ZrH | ZrH NMH NSH ZrH ZrH | ZrH NLH NMH NSH ZrH | ZrH NVLH NLH NMH NSH
 | ZrH NVLH NVLH NLH NMH"""


def paper_system(resolution=None) -> M.System:
    """The paper's heading system (docs/paper.md#table-31-corrected), built from the model
    classes."""
    dy = [M.Term("NVL", "trapezoid", (-1.2, -1.2, -1.2, -0.9))]
    dy += [M.Term(n, "triangle", tuple(round(-1.2 + 0.3 * (i + d), 10) for d in (0, 1, 2)))
           for i, n in enumerate(DY[1:-1])]
    dy += [M.Term("PVL", "trapezoid", (0.9, 1.2, 1.2, 1.2))]
    rt = (M.Term("VInc", "trapezoid", (-1.35, -1.35, -0.2, 0.2)),
          M.Term("Inc", "triangle", (0, 0.5, 1)), M.Term("Same", "triangle", (0.5, 1, 1.5)),
          M.Term("Dec", "triangle", (1, 1.75, 2.5)), M.Term("VDec", "trapezoid", (2, 2.5, 3, 3)))
    names = "NVLH NLH NMH NSH ZrH PSH PMH PLH PVLH".split()
    out = tuple(M.Term(n, "gaussian", (-1 + 0.25 * i, 0.1)) for i, n in enumerate(names))
    rows = [r.split() for r in TABLE.replace("\n", " ").split("|")]
    rules = tuple(
        M.Rule(M.Connective("and", M.Is("dY", d), M.Is("RtY", r)), (M.Is("dTheta", cell),))
        for d, row in zip(DY, rows, strict=True) for r, cell in zip(RT, row, strict=True)
    )
    return M.System(
        "heading", "mamdani",
        (M.InputVariable("dY", -1.2, 1.2, tuple(dy)), M.InputVariable("RtY", -1.35, 3.0, rt)),
        (M.OutputVariable("dTheta", -1.0, 1.0, out, resolution=resolution),),
        (M.RuleBlock(rules),),
    )


def paper_inputs(n: int, seed: int = 7) -> np.ndarray:
    """Random points over both universes plus every term corner (ties, single active terms)."""
    rng = np.random.default_rng(seed)
    x = np.column_stack([rng.uniform(-1.2, 1.2, n), rng.uniform(-1.35, 3.0, n)])
    corners_dy = np.round(np.arange(-1.2, 1.21, 0.15), 10)
    corners_rt = np.array([-1.35, -0.2, 0.0, 0.2, 0.5, 0.75, 1.0, 1.5, 1.75, 2.0, 2.5, 3.0])
    grid = np.array([(a, b) for a in corners_dy for b in corners_rt])
    return np.vstack([x, grid])


@pytest.fixture(scope="module")
def paper():
    return engine.compile(paper_system())


def infer_both(compiled, x):
    """``infer`` on the vectorized path and ``infer_one`` row by row; they must agree."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    reps = engine.SMALL_BATCH + 1  # more rows than the small-batch shortcut takes
    vec = engine.infer(compiled, np.repeat(x, reps, axis=0))[::reps]
    one = np.array([engine.infer_one(compiled, row) for row in x])
    np.testing.assert_allclose(one, vec, rtol=1e-13, atol=1e-13, equal_nan=True)
    return vec


def run_fuzzylite(system: M.System, x: np.ndarray, tmp_path: Path, rows_per_call=64):
    from fuzzylang import fll

    if not REF_PYTHON.exists():
        pytest.fail(f"reference interpreter {REF_PYTHON} missing (run scripts/test.sh)")
    fll_path, x_path, y_path = tmp_path / "e.fll", tmp_path / "x.npy", tmp_path / "y.npy"
    fll_path.write_text(fll.dumps(system))
    np.save(x_path, x)
    subprocess.run([str(REF_PYTHON), str(REF_SCRIPT), "eval", str(fll_path), str(x_path),
                    str(y_path), "--rows-per-call", str(rows_per_call)], check=True, timeout=120)
    return np.load(y_path)


# --- the paper's system ---------------------------------------------------------------------


def test_exact_default_agrees_with_a_fine_grid(paper):
    x = paper_inputs(40)
    exact = engine.infer(paper, x)
    grid = engine.infer(engine.compile(paper_system(), resolution=100_000), x)
    assert np.isnan(exact).sum() == 0
    assert np.max(np.abs(exact - grid)) < 1e-6


@pytest.mark.reference
def test_exact_default_agrees_with_fuzzylite_at_100000_divisions(paper, tmp_path):
    x = paper_inputs(12, seed=3)[::8]
    want = run_fuzzylite(paper_system(resolution=100_000), x, tmp_path, rows_per_call=4)
    assert np.max(np.abs(engine.infer(paper, x) - want)) < 1e-6


@pytest.mark.reference
def test_resolution_1000_reproduces_fuzzylite(tmp_path):
    x = paper_inputs(150, seed=5)
    want = run_fuzzylite(paper_system(resolution=1000), x, tmp_path)
    got = engine.infer(engine.compile(paper_system(resolution=1000)), x)
    assert np.max(np.abs(got - want)) < 1e-12


def test_single_point_path_equals_batch(paper):
    assert paper.single is not None  # the paper's system takes the fast single-point path
    x = np.vstack([paper_inputs(300, seed=11), [[np.nan, 1.0], [0.3, 5.0], [-3.0, 1.0]]])
    batch = engine.infer(paper, x)
    one = np.array([engine.infer_one(paper, row) for row in x])
    np.testing.assert_allclose(one, batch, atol=1e-13, equal_nan=True)
    assert engine.infer_one(paper, [0.3, 1.0]).shape == (1,)


def test_known_points_of_the_surface(paper):
    # ZR row and VInc column conclude ZrH only: centroid exactly 0 by symmetry;
    # dY = -1.2 with RtY = 1 fires NVL/Same -> PVLH alone: a gaussian at 1 cut at the universe
    # edge, centroid 1 - sigma sqrt(2 / pi); the table is odd: f(-dY) = -f(dY)
    y = infer_both(paper, [[0.0, 1.0], [0.5, -1.0], [-1.2, 1.0], [1.2, 1.0]])[:, 0]
    assert y[0] == pytest.approx(0.0, abs=1e-15) and y[1] == pytest.approx(0.0, abs=1e-15)
    assert y[2] == pytest.approx(1 - 0.1 * math.sqrt(2 / math.pi), abs=1e-12)
    assert y[3] == pytest.approx(-y[2], abs=1e-15)
    x = paper_inputs(200, seed=2)
    np.testing.assert_allclose(engine.infer(paper, -x * [1, 0] + x * [0, 1]),
                               -engine.infer(paper, x), atol=1e-12)


def test_nan_in_and_no_rule_fired_give_nan_then_default():
    x = np.array([[np.nan, 1.0], [0.3, np.nan], [0.3, 3.5], [0.3, 1.0]])
    y = infer_both(engine.compile(paper_system()), x)[:, 0]
    assert np.isnan(y[:3]).all() and np.isfinite(y[3])
    s = paper_system()
    with_default = M.System(s.name, s.kind, s.inputs, (
        M.OutputVariable("dTheta", -1, 1, s.outputs[0].terms, default=0.0, lock_range=True),),
        s.blocks)
    y = infer_both(engine.compile(with_default), x)[:, 0]
    np.testing.assert_array_equal(y[:3], 0.0)


def test_shipped_rule_file_infers_like_the_model():
    system = fuzzylang.load(ROOT / "missions/rules/formation_heading.fz")
    x = paper_inputs(100)
    np.testing.assert_allclose(engine.infer(engine.compile(system), x),
                               engine.infer(engine.compile(paper_system()), x), atol=1e-15)


# --- semantics on small systems, by hand ------------------------------------------------------




def one_input(terms, lo=0.0, hi=1.0, lock_range=False):
    return M.InputVariable("x", lo, hi, tuple(terms), lock_range=lock_range)


RAMP_UP = M.Term("up", "ramp", (0.0, 1.0))
RAMP_DOWN = M.Term("down", "ramp", (1.0, 0.0))


def sugeno(out_terms, rules, defuzzifier="weighted_average", activation="general", param=()):
    out = M.OutputVariable("y", 0, 30, tuple(out_terms), aggregation=None,
                           defuzzifier=defuzzifier)
    block = M.RuleBlock(tuple(rules), implication=None, activation=activation,
                        activation_param=param)
    return M.System("s", "sugeno", (one_input([RAMP_UP, RAMP_DOWN]),), (out,), (block,))


def rule(term, out_term, weight=1.0, hedges=()):
    return M.Rule(M.Is("x", term, hedges), (M.Is("y", out_term),), weight)


CONSTS = [M.Term("ten", "constant", (10.0,)), M.Term("twenty", "constant", (20.0,))]


def test_weighted_average_and_sum_by_hand():
    # x = 0.25: up = 0.25, down = 0.75 -> (0.25 * 20 + 0.75 * 10) / 1 = 12.5
    rules = [rule("up", "twenty"), rule("down", "ten", weight=0.5)]
    x = np.array([[0.25]])
    avg = infer_both(engine.compile(sugeno(CONSTS, rules)), x)[0, 0]
    assert avg == pytest.approx((0.25 * 20 + 0.375 * 10) / 0.625)
    total = infer_both(engine.compile(sugeno(CONSTS, rules, "weighted_sum")), x)[0, 0]
    assert total == pytest.approx(0.25 * 20 + 0.375 * 10)


def test_linear_consequent_and_single_point_path():
    lin = [M.Term("lin", "linear", (4.0, 1.0)), M.Term("ten", "constant", (10.0,))]
    s = sugeno(lin, [rule("up", "lin"), rule("down", "ten")])
    c = engine.compile(s)
    # x = 0.5: both 0.5; lin = 4 * 0.5 + 1 = 3 -> (3 + 10) / 2
    assert infer_both(c, [[0.5]])[0, 0] == pytest.approx(6.5)
    assert c.single is not None and engine.infer_one(c, [0.5])[0] == pytest.approx(6.5)


def test_same_term_from_two_rules_is_grouped_by_the_aggregation():
    # aggregation None -> unbounded sum of the two degrees of "twenty"
    rules = [rule("up", "twenty"), rule("down", "twenty"), rule("down", "ten")]
    got = infer_both(engine.compile(sugeno(CONSTS, rules)), [[0.25]])[0, 0]
    assert got == pytest.approx((1.0 * 20 + 0.75 * 10) / 1.75)


@pytest.mark.parametrize(
    ("activation", "param", "expected"),
    [
        ("general", (), (0.25 * 20 + 0.75 * 10) / 1.0),
        ("highest", (1,), 10.0),  # only "down" (0.75)
        ("lowest", (1,), 20.0),  # only "up" (0.25)
        ("first", (1, 0.0), 20.0),  # rule order: up first
        ("last", (1, 0.0), 10.0),
        ("threshold", (">=", 0.5), 10.0),
        ("proportional", (), (0.25 * 20 + 0.75 * 10) / 1.0),
    ],
)
def test_activation_methods(activation, param, expected):
    s = sugeno(CONSTS, [rule("up", "twenty"), rule("down", "ten")], activation=activation,
               param=param)
    assert infer_both(engine.compile(s), [[0.25]])[0, 0] == pytest.approx(expected)


def test_hedges_in_antecedents():
    # very up = 0.0625, not up = 0.75 at x = 0.25
    s = sugeno(CONSTS, [rule("up", "twenty", hedges=("very",)),
                        rule("up", "ten", hedges=("not",))])
    got = infer_both(engine.compile(s), [[0.25]])[0, 0]
    assert got == pytest.approx((0.0625 * 20 + 0.75 * 10) / 0.8125)
    anyone = sugeno(CONSTS, [rule("up", "twenty", hedges=("any",))])
    np.testing.assert_allclose(infer_both(engine.compile(anyone), [[0.0], [np.nan]]), 20.0)


def test_tsukamoto_uses_the_inverse_membership():
    # ramp 0 -> 30 with degree w gives z = 30 w: w_up = 0.4 -> 12, w_down = 0.6 -> 18
    out = M.OutputVariable("y", 0, 30, (M.Term("rise", "ramp", (0.0, 30.0)),),
                           aggregation=None, defuzzifier="weighted_average")
    s = M.System("t", "tsukamoto", (one_input([RAMP_UP, RAMP_DOWN]),), (out,),
                 (M.RuleBlock((rule("up", "rise"), rule("down", "rise")), implication=None),))
    # the two activations of "rise" group (unbounded sum): w = 1, z = 30
    assert infer_both(engine.compile(s), [[0.4]])[0, 0] == pytest.approx(30.0)
    single = M.System("t", "tsukamoto", s.inputs, s.outputs,
                      (M.RuleBlock((rule("up", "rise"),), implication=None),))
    assert infer_both(engine.compile(single), [[0.4]])[0, 0] == pytest.approx(12.0)


def mamdani_one(out_terms, defuzzifier="centroid", resolution=None, rules=None, lo=0.0, hi=4.0):
    out = M.OutputVariable("y", lo, hi, tuple(out_terms), defuzzifier=defuzzifier,
                           resolution=resolution)
    rules = rules or (M.Rule(M.Is("x", "up"), (M.Is("y", out_terms[0].name),)),)
    return M.System("m", "mamdani", (one_input([RAMP_UP, RAMP_DOWN]),), (out,),
                    (M.RuleBlock(tuple(rules)),))


TRAP = M.Term("t", "trapezoid", (0.0, 1.0, 2.0, 4.0))


@pytest.mark.parametrize(
    ("defuzzifier", "expected"),
    [
        # set: trapezoid (0, 1, 2, 4) clipped at 0.5 -> plateau [0.5, 3]; areas 0.125, 1.25, 0.25
        ("centroid", (0.125 * (2 / 3) * 0.5 + 1.25 * 1.75 + 0.25 * (3 + 1 / 3)) / 1.625),
        ("bisector", 1.875),  # 0.125 + 0.5 (b - 0.5) = 1.625 / 2
        ("mean_of_maximum", 1.75),
        ("smallest_of_maximum", 0.5),
        ("largest_of_maximum", 3.0),
    ],
)
def test_integral_defuzzifiers_by_hand(defuzzifier, expected):
    c = engine.compile(mamdani_one([TRAP], defuzzifier, resolution=40_000))
    assert infer_both(c, [[0.5]])[0, 0] == pytest.approx(expected, abs=2e-4)
    exact_mode = engine.compile(mamdani_one([TRAP], defuzzifier))  # fallback grid
    assert infer_both(exact_mode, [[0.5]])[0, 0] == pytest.approx(expected, abs=2e-4)


def test_chained_output_in_an_antecedent():
    # y2's rule reads y's activation degree of "t" (0.5 at x = 0.5)
    out2 = M.OutputVariable("z", 0, 10, (M.Term("c", "constant", (7.0,)),), aggregation=None,
                            defuzzifier="weighted_average")
    s = mamdani_one([TRAP])
    block2 = M.RuleBlock((M.Rule(M.Is("y", "t", ("very",)), (M.Is("z", "c"),), 1.0),),
                         implication=None)
    chained = M.System("c", "hybrid", s.inputs, s.outputs + (out2,), s.blocks + (block2,))
    y = infer_both(engine.compile(chained), [[0.5], [0.0]])
    assert y[0, 1] == pytest.approx(7.0) and np.isnan(y[1, 1])  # degree 0.25, then 0


def test_lock_range_on_inputs_and_outputs():
    s = sugeno(CONSTS, [rule("up", "twenty"), rule("down", "ten")])
    locked = M.System(s.name, s.kind, (one_input([RAMP_UP, RAMP_DOWN], lock_range=True),),
                      (M.OutputVariable("y", 0, 12, s.outputs[0].terms, aggregation=None,
                                        defuzzifier="weighted_average", lock_range=True),),
                      s.blocks)
    y = infer_both(engine.compile(locked), [[5.0], [-5.0]])[:, 0]
    assert y[0] == pytest.approx(12.0) and y[1] == pytest.approx(10.0)


def test_stream_holds_previous_value_through_nan():
    s = sugeno(CONSTS, [rule("up", "twenty")])
    held = M.System(s.name, s.kind, s.inputs, (M.OutputVariable(
        "y", 0, 30, s.outputs[0].terms, aggregation=None, defuzzifier="weighted_average",
        lock_previous=True),), s.blocks)
    c = engine.compile(held)
    x = np.array([[np.nan], [0.5], [0.0], [np.nan]])
    np.testing.assert_array_equal(engine.infer_stream(c, x, previous=[3.0])[:, 0],
                                  [3.0, 20.0, 20.0, 20.0])
    assert np.isnan(engine.infer(c, x)[[0, 2, 3], 0]).all()  # stateless infer ignores it


def test_function_terms_see_inputs_and_x():
    fn = M.Term("f", "function", (), formula="x * 2 + 0 * sin(x)")
    s = sugeno([fn], [rule("up", "f")])
    # weighted average with a function consequent: z = f(w) = 2 w, w = x
    assert infer_both(engine.compile(s), [[0.3]])[0, 0] == pytest.approx(0.6)


TWO_RULES = (M.Rule(M.Is("x", "up"), (M.Is("y", "a"),)),
             M.Rule(M.Is("x", "down"), (M.Is("y", "b"),)))


def test_triangle_outputs_take_the_exact_piecewise_linear_path():
    tri = [M.Term("a", "triangle", (0.0, 1.0, 2.0)), M.Term("b", "trapezoid", (1.5, 3.0, 3.5, 4.0),
                                                               height=0.8)]
    c = engine.compile(mamdani_one(tri, rules=TWO_RULES))
    assert c.outputs[0].closed_form[0] == "piecewise_linear"
    x = np.linspace(0.05, 0.95, 7)[:, None]
    fine = engine.compile(mamdani_one(tri, rules=TWO_RULES, resolution=200_000))
    np.testing.assert_allclose(infer_both(c, x), infer_both(fine, x), atol=1e-8)


def test_product_implication_on_the_paper_system_is_exact():
    s = paper_system()
    scaled = M.System(s.name, s.kind, s.inputs, s.outputs,
                      (M.RuleBlock(s.blocks[0].rules, implication="product"),))
    c = engine.compile(scaled)
    assert c.outputs[0].closed_form[-1] == "product"
    x = paper_inputs(30)
    fine = engine.compile(scaled, resolution=100_000)
    np.testing.assert_allclose(infer_both(c, x), engine.infer(fine, x), atol=1e-6)


def test_gaussians_of_different_sigmas_take_the_general_closed_form():
    gs = [M.Term("a", "gaussian", (1.0, 0.6)), M.Term("b", "gaussian", (2.5, 0.3), height=0.7)]
    c = engine.compile(mamdani_one(gs, rules=TWO_RULES))
    assert c.outputs[0].closed_form[0] == "gaussian_general"
    x = np.linspace(0.05, 0.95, 7)[:, None]
    fine = engine.compile(mamdani_one(gs, rules=TWO_RULES, resolution=200_000))
    np.testing.assert_allclose(infer_both(c, x), infer_both(fine, x), atol=1e-8)


def test_exact_mode_falls_back_to_a_fine_grid_without_a_closed_form():
    bells = [M.Term("a", "bell", (1.0, 0.5, 2.0)), M.Term("b", "gaussian", (3.0, 0.4))]
    c = engine.compile(mamdani_one(bells, rules=TWO_RULES))
    assert c.outputs[0].closed_form is None
    x = np.linspace(0.05, 0.95, 7)[:, None]
    fine = engine.compile(mamdani_one(bells, rules=TWO_RULES, resolution=200_000))
    np.testing.assert_allclose(infer_both(c, x), infer_both(fine, x), atol=1e-6)


# --- errors -------------------------------------------------------------------------------


def test_wrong_input_shape_names_the_columns(paper):
    with pytest.raises(fuzzylang.FuzzyError,
                       match=r"expected inputs of shape \(N, 2\) \(dY, RtY\)"):
        engine.infer(paper, np.zeros((3, 3)))


@pytest.mark.parametrize(
    ("term", "message"),
    [
        (M.Term("bad", "wobble", (1.0,)), "unknown shape 'wobble'"),
        (M.Term("bad", "triangle", (0.0, 1.0)), "triangle takes 3 parameters, got 2"),
        (M.Term("bad", "function", (), formula="x +"), "formula"),
        (M.Term("bad", "constant", ()), "constant takes 1 parameter, got 0"),
        (M.Term("bad", "discrete", (0.0, 1.0, 2.0)), "discrete takes x y pairs, got 3"),
    ],
)
def test_bad_terms_raise_project_errors(term, message):
    s = mamdani_one([term])
    with pytest.raises(fuzzylang.FuzzyError, match=message):
        engine.compile(s)


@pytest.mark.parametrize(
    ("activation", "param", "message"),
    [("sometimes", (), "unknown activation method 'sometimes'"),
     ("threshold", (0.5,), "threshold activation takes a comparison")],
)
def test_bad_activation_is_an_error(activation, param, message):
    s = sugeno(CONSTS, [rule("up", "twenty")], activation=activation, param=param)
    with pytest.raises(fuzzylang.FuzzyError, match=message):
        engine.compile(s)


def test_and_without_conjunction_is_an_error():
    s = paper_system()
    block = M.RuleBlock(s.blocks[0].rules, conjunction=None)
    with pytest.raises(fuzzylang.FuzzyError, match="has no conjunction"):
        engine.compile(M.System(s.name, s.kind, s.inputs, s.outputs, (block,)))


def test_compile_errors_name_file_line_and_column(tmp_path):
    src = tmp_path / "bad.fz"
    src.write_text("line one\n  term bad = wobble 1\n")
    bad = M.Term("bad", "wobble", (1.0,), pos=M.Pos(2, 14))
    s = mamdani_one([bad])
    s = M.System(s.name, s.kind, s.inputs, s.outputs, s.blocks, source=str(src))
    with pytest.raises(fuzzylang.FuzzyError) as info:
        engine.compile(s)
    lines = str(info.value).splitlines()
    assert lines[0] == f"{src}:2:14: term 'bad': unknown shape 'wobble'"
    assert lines[1:] == ["  term bad = wobble 1", " " * 13 + "^"]


def test_single_point_path_with_or_hedges_weights_and_two_outputs():
    s = paper_system()
    extra = (
        M.Rule(M.Connective("or", M.Is("dY", "PS", ("very",)), M.Is("RtY", "Dec", ("not",))),
               (M.Is("dTheta", "PSH"),), 0.5),
        M.Rule(M.Is("RtY", "Same", ("somewhat",)), (M.Is("dTheta", "NSH", ("extremely",)),)),
        M.Rule(M.Is("dY", "NM"), (M.Is("dTheta", "ZrH"), M.Is("u", "c"))),
        M.Rule(M.Connective("and", M.Is("dY", "PM"), M.Is("RtY", "Inc")), (M.Is("u", "lin"),),
               0.7),
    )
    u = M.OutputVariable("u", -5, 5, (M.Term("c", "constant", (2.0,)),
                                      M.Term("lin", "linear", (1.0, -2.0, 0.5))),
                         aggregation="max", defuzzifier="weighted_sum")
    block = M.RuleBlock(s.blocks[0].rules + extra, conjunction="product",
                        disjunction="probabilistic_sum")
    c = engine.compile(M.System("mixed", "hybrid", s.inputs, s.outputs + (u,), (block,)))
    assert c.single is not None and c.single.others  # some rules need the closure path
    x = paper_inputs(40, seed=9)
    vec = engine.infer(c, x)
    one = np.array([engine.infer_one(c, row) for row in x])
    np.testing.assert_allclose(one, vec, rtol=1e-12, atol=1e-12, equal_nan=True)
    assert np.isfinite(vec[:, 0]).all()


@pytest.mark.reference
def test_single_point_path_equals_batch_on_fuzzylite_examples(fll_example):
    """``fll_example``: every example engine of the reference environment (tests/fuzzylang/
    conftest.py finds them through the reference interpreter, wherever its venv lives)."""
    from fuzzylang import fll

    path = fll_example
    c = engine.compile(fll.read(path))
    x = np.loadtxt(path.with_suffix(".fld"), skiprows=1, ndmin=2)[::37, : len(c.input_names)]
    vec = engine.infer(c, np.repeat(x, engine.SMALL_BATCH + 1, axis=0))[:: engine.SMALL_BATCH + 1]
    one = np.array([engine.infer_one(c, row) for row in x])
    np.testing.assert_allclose(one, vec, rtol=1e-12, atol=1e-12, equal_nan=True)


@pytest.mark.reference
def test_fuzzylite_examples_are_present(fuzzylite_ref):
    assert len(sorted(fuzzylite_ref.examples_dir().rglob("*.fll"))) == 61
