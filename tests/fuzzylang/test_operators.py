"""t-norms, s-norms, hedges and the formula evaluator."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzylang import FuzzyError, model
from fuzzylang.formula import FormulaError, compile_formula, formula_names
from fuzzylang.operators import HEDGES, SNORMS, TNORMS, apply_hedges

unit = st.floats(0.0, 1.0)

# (name, a, b, expected) worked out from the definitions
TNORM_VALUES = [
    ("min", 0.3, 0.7, 0.3),
    ("product", 0.5, 0.4, 0.2),
    ("bounded_difference", 0.5, 0.4, 0.0),
    ("bounded_difference", 0.9, 0.4, 0.3),
    ("drastic_product", 1.0, 0.4, 0.4),
    ("drastic_product", 0.9, 0.4, 0.0),
    ("einstein_product", 0.5, 0.5, 0.25 / 1.25),
    ("hamacher_product", 0.5, 0.5, 0.25 / 0.75),
    ("hamacher_product", 0.0, 0.0, 0.0),
    ("nilpotent_min", 0.6, 0.5, 0.5),
    ("nilpotent_min", 0.5, 0.5, 0.0),
]
SNORM_VALUES = [
    ("max", 0.3, 0.7, 0.7),
    ("probabilistic_sum", 0.5, 0.4, 0.7),
    ("bounded_sum", 0.5, 0.7, 1.0),
    ("drastic_sum", 0.0, 0.4, 0.4),
    ("drastic_sum", 0.1, 0.4, 1.0),
    ("einstein_sum", 0.5, 0.5, 1.0 / 1.25),
    ("hamacher_sum", 0.5, 0.5, 0.5 / 0.75),
    ("hamacher_sum", 1.0, 1.0, 1.0),
    ("nilpotent_max", 0.3, 0.4, 0.4),
    ("nilpotent_max", 0.6, 0.4, 1.0),
    ("normalized_sum", 0.6, 0.8, 1.0),
    ("normalized_sum", 0.2, 0.3, 0.5),
    ("unbounded_sum", 0.6, 0.8, 1.4),
]


@pytest.mark.parametrize(("name", "a", "b", "expected"), TNORM_VALUES)
def test_tnorm_values(name, a, b, expected):
    assert TNORMS[name](a, b) == pytest.approx(expected)


@pytest.mark.parametrize(("name", "a", "b", "expected"), SNORM_VALUES)
def test_snorm_values(name, a, b, expected):
    assert SNORMS[name](a, b) == pytest.approx(expected)


@pytest.mark.parametrize("name", sorted(TNORMS))
@given(a=unit, b=unit)
def test_tnorm_axioms(name, a, b):
    t = TNORMS[name]
    assert t(a, 1.0) == pytest.approx(a)  # 1 is neutral
    assert t(a, 0.0) == 0.0  # 0 annihilates (the single-point path relies on it)
    assert t(a, b) == pytest.approx(t(b, a))
    assert t(a, b) <= min(a, b) + 1e-12


@pytest.mark.parametrize("name", sorted(set(SNORMS) - {"unbounded_sum"}))
@given(a=unit, b=unit)
def test_snorm_axioms(name, a, b):
    s = SNORMS[name]
    assert s(a, 0.0) == pytest.approx(a)  # 0 is neutral (the engine aggregates from 0)
    assert s(a, b) == pytest.approx(s(b, a))
    assert s(a, b) >= max(a, b) - 1e-12


def test_nan_propagates_through_min_and_max():
    assert np.isnan(TNORMS["min"](np.nan, 0.5)) and np.isnan(SNORMS["max"](0.5, np.nan))


def test_registries_cover_the_model():
    assert set(TNORMS) == set(model.TNORM_NAMES)
    assert set(SNORMS) == set(model.SNORM_NAMES)
    assert set(HEDGES) == set(model.HEDGE_NAMES)


@pytest.mark.parametrize(
    ("hedge", "x", "expected"),
    [
        ("very", 0.5, 0.25),
        ("somewhat", 0.25, 0.5),
        ("extremely", 0.25, 0.125),
        ("extremely", 0.75, 0.875),
        ("seldom", 0.125, 0.25),
        ("seldom", 0.875, 0.75),
        ("not", 0.3, 0.7),
        ("any", 0.3, 1.0),
    ],
)
def test_hedge_values(hedge, x, expected):
    assert HEDGES[hedge](np.float64(x)) == pytest.approx(expected)


def test_hedges_apply_innermost_first():
    # "very not x" is very(not(x)): (1 - 0.2)^2
    assert apply_hedges(("very", "not"), 0.2) == pytest.approx(0.64)
    assert apply_hedges(("not", "very"), 0.2) == pytest.approx(0.96)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1 + 2 * 3", 7.0),
        ("(1 + 2) * 3", 9.0),
        ("-2 ^ 2", -4.0),
        ("2 ^ -1", 0.5),
        ("2 ^ 3 ^ 2", 512.0),
        ("7 % 4 + fmod(-7, 4)", 3.0 - 3.0),
        ("sin(pi / 2) + cos(0) + exp(0) + log(e) + log10(100)", 6.0),
        ("sqrt(16) + abs(-3) + pow(2, 3) + min(1, 2) + max(1, 2)", 18.0),
        ("eq(1, 1) + neq(1, 2) + lt(1, 2) + le(2, 2) + gt(3, 2) + ge(1, 2)", 5.0),
        ("1 and 0 or 1", 1.0),
        ("not(0) + !1 + ~2", -1.0),
        ("tan(0) + atan2(0, 1) + floor(1.5) + ceil(1.5) + round(2.4)", 5.0),
        ("1e-3 * 1000 + .5", 1.5),
    ],
)
def test_formula_values(text, expected):
    assert float(compile_formula(text)({})) == pytest.approx(expected)


def test_formula_variables_broadcast():
    f = compile_formula("sin(inputX) / inputX + x", ["inputX"])
    got = f({"inputX": np.array([1.0, 2.0]), "x": np.array([[0.0], [1.0]])})
    want = np.sin([1.0, 2.0]) / [1.0, 2.0] + np.array([[0.0], [1.0]])
    np.testing.assert_allclose(got, want)
    assert formula_names("fabs(outputFx - trueFx) + x") == {"outputFx", "trueFx", "x"}


@pytest.mark.parametrize(
    "text",
    ["__import__('os')", "x.real", "1 +", "(1 + 2", "foo(1)", "sin(1, 2)", "1 2", "x;", "y"],
)
def test_bad_formulas_raise_a_fuzzy_error(text):
    with pytest.raises(FormulaError) as info:
        compile_formula(text, ["inputX"])
    assert isinstance(info.value, FuzzyError)
    assert "formula" in str(info.value)


def test_formula_nan_and_division_by_zero_are_values_not_errors():
    f = compile_formula("1 / x")
    got = f({"x": np.array([0.0, np.nan, 2.0])})
    assert got[0] == math.inf and np.isnan(got[1]) and got[2] == 0.5
