"""fuzzylang.fll: FLL text <-> fuzzylang.model.System (names, defaults, errors, round trips)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzylang import fll
from fuzzylang import model as m
from fuzzylang.errors import FuzzyError

FULL = """\
Engine: demo   # a comment
  description: every feature the reader maps
InputVariable: a  # uucv: unit=ft
  description: first input
  enabled: true
  range: -1.000 1.000
  lock-range: true
  term: lo Triangle -1.0 -0.5 0.0
  term: hi Trapezoid 0 0.5 1 1 0.75
  term: sd SigmoidDifference 0.1 10 30 0.6
  term: sp SigmoidProduct 0.2 20 -10 0.7 0.5
  term: g2 GaussianProduct 0.1 0.2 0.3 0.4
  term: dd Discrete 0 0 0.5 1 1 0 0.8
InputVariable: b
  range: 0 10
  term: s SShape 0 10
  term: z ZShape 0 10
OutputVariable: y
  range: 0 1
  lock-range: false
  aggregation: AlgebraicSum
  defuzzifier: Centroid 500
  default: 0.25
  lock-previous: true
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: w
  range: -5 5
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: k Constant 2.5
  term: lin Linear 1 2
  term: lin3 Linear 1 2 3
  term: f Function a + b
RuleBlock: mamdani
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: Minimum
  activation: Threshold >= 0.5
  rule: if a is lo and b is s or a is very not hi then y is lo with 0.5
  rule: if a is hi and (b is z or b is s) then y is somewhat hi
  rule: if a is any then y is hi
RuleBlock: sugeno
  enabled: true
  conjunction: Minimum
  activation: First 2 0.1
  rule: if a is lo then w is k and y is lo
RuleBlock: off
  enabled: false
  rule: if a is lo then w is k
"""


@pytest.fixture(scope="module")
def demo() -> m.System:
    return fll.loads(FULL, source="demo.fll")


def test_engine_and_variables(demo):
    assert (demo.name, demo.description, demo.kind) == ("demo", "every feature the reader maps",
                                                         "hybrid")
    a, b = demo.inputs
    assert (a.lo, a.hi, a.lock_range, a.unit, a.description) == (-1.0, 1.0, True, "ft",
                                                                 "first input")
    assert (b.lock_range, b.unit) == (False, None)
    assert demo.input_names == ("a", "b") and demo.output_names == ("y", "w")


def test_terms_map_to_canonical_shapes_and_orders(demo):
    terms = {t.name: t for t in demo.inputs[0].terms}
    assert terms["lo"] == m.Term("lo", "triangle", (-1.0, -0.5, 0.0))
    assert terms["hi"] == m.Term("hi", "trapezoid", (0.0, 0.5, 1.0, 1.0), height=0.75)
    # FLL: left rising falling right -> model: left rising right falling
    assert terms["sd"].params == (0.1, 10.0, 0.6, 30.0)
    assert (terms["sp"].params, terms["sp"].height) == ((0.2, 20.0, 0.7, -10.0), 0.5)
    assert terms["g2"].shape == "gaussian2"
    assert (terms["dd"].params, terms["dd"].height) == ((0.0, 0.0, 0.5, 1.0, 1.0, 0.0), 0.8)
    assert [t.shape for t in demo.inputs[1].terms] == ["s_shape", "z_shape"]


def test_output_settings_keep_fuzzylite_semantics(demo):
    y, w = demo.outputs
    assert (y.aggregation, y.defuzzifier, y.resolution) == ("probabilistic_sum", "centroid", 500)
    assert (y.default, y.lock_previous, y.lock_range) == (0.25, True, False)
    assert (w.aggregation, w.defuzzifier, w.resolution) == (None, "weighted_average", None)
    assert math.isnan(w.default)
    linear = {t.name: t.params for t in w.terms}
    assert linear["lin"] == (1.0, 2.0, 0.0)  # fuzzylite's implicit k = 0
    assert linear["lin3"] == (1.0, 2.0, 3.0)
    assert w.terms[3] == m.Term("f", "function", (), formula="a + b")


def test_default_resolution_is_fuzzylites():
    text = FULL.replace("defuzzifier: Centroid 500", "defuzzifier: Bisector")
    assert fll.loads(text).outputs[0].resolution == fll.FUZZYLITE_RESOLUTION == 1000
    exact = FULL.replace("defuzzifier: Centroid 500", "defuzzifier: Centroid  # uucv: exact")
    assert fll.loads(exact).outputs[0].resolution is None


def test_rule_blocks_operators_and_activation(demo):
    assert [b.name for b in demo.blocks] == ["mamdani", "sugeno"]  # disabled block dropped
    mam, sug = demo.blocks
    assert (mam.conjunction, mam.disjunction, mam.implication) == ("product", "max", "min")
    assert (mam.activation, mam.activation_param) == ("threshold", (">=", 0.5))
    # keys missing from the file are fuzzylite's 'none', not the model's defaults
    assert (sug.conjunction, sug.disjunction, sug.implication) == ("min", None, None)
    assert (sug.activation, sug.activation_param) == ("first", (2.0, 0.1))


def test_rules_precedence_hedges_weights(demo):
    r1, r2, r3 = demo.blocks[0].rules
    a_lo, b_s = m.Is("a", "lo"), m.Is("b", "s")
    not_hi = m.Is("a", "hi", ("very", "not"))
    assert r1.antecedent == m.Connective("or", m.Connective("and", a_lo, b_s), not_hi)
    assert r1.consequents == (m.Is("y", "lo"),) and r1.weight == 0.5
    assert r2.antecedent == m.Connective(
        "and", m.Is("a", "hi"), m.Connective("or", m.Is("b", "z"), b_s))
    assert r2.consequents == (m.Is("y", "hi", ("somewhat",)),)
    assert r3.antecedent == m.Is("a", "", ("any",))
    assert demo.blocks[1].rules[0].consequents == (m.Is("w", "k"), m.Is("y", "lo"))


def test_positions_point_into_the_file(demo):
    rule = demo.blocks[0].rules[0]
    line = FULL.splitlines()[rule.pos.line - 1]
    assert line[rule.pos.column - 1:].startswith("if a is lo")
    term = demo.inputs[0].terms[1]
    assert FULL.splitlines()[term.pos.line - 1][term.pos.column - 1:].startswith("hi Trapezoid")


def test_round_trip_of_the_full_file(demo):
    text = fll.dumps(demo)
    again = fll.loads(text)
    assert again == demo
    assert fll.dumps(again) == text
    assert "# uucv: unit=ft" in text and "Centroid 500" in text


def test_write_then_read_a_file(tmp_path: Path, demo):
    path = tmp_path / "demo.fll"
    fll.write(demo, path)
    back = fll.read(path)
    assert back == demo and back.source == str(path)


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("Engine: e\nInputVariable: a\n  range: 0 1\n  term: t Triangel 0 1 2\n", (4, 11),
         "unknown term type 'Triangel'; did you mean 'Triangle'?"),
        ("Engine: e\nInputVariable: a\n  range: 0 x\n", (3, 10), "expected a number, got 'x'"),
        ("Engine: e\nInputVariable: a\n  range: 0 1\n  term: lo Triangle 0 x 1\n", (4, 23),
         "expected a number, got 'x'"),
        ("Engine: e\nInputVariable: a\n  rang: 0 1\n", (3, 3), "'rang' is not a key"),
        ("Engine: e\nInputVariable: a\n  enabled: false\n  range: 0 1\n", (3, 12), "disabled"),
        ("Engine: e\nInputVariable: a\n  term: t Triangle 0 1 2\n", (2, 16), "has no 'range"),
        ("Engine: e\nInputVariable: a\n  range: 0 1\n  term: t Triangle 0 1\n", (4, 20),
         "Triangle takes 3 parameters (or 4 with a height), got 2"),
        ("InputVariable: a\n", (1, 1), "expected 'Engine: name' first"),
        ("Engine: e\nthis is not fll\n", (2, 1), "expected 'key: value'"),
        ("Engine: e\nOutputVariable: y\n  range: 0 1\n  term: t Constant 1\n", (2, 17),
         "has no defuzzifier"),
        ("Engine: e\nOutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid 0\n", (4, 25),
         "resolution must be a positive integer"),
        ("Engine: e\nOutputVariable: y\n  range: 0 1\n  aggregation: Maxi\n"
         "  defuzzifier: Centroid\n", (4, 16), "did you mean 'Maximum'?"),
        ("Engine: e\nInputVariable: a\n  range: 0 1\n  term: t Linear 1 2 3\n", (4, 9),
         "Linear needs 1 coefficients (+1 constant), got 3"),
    ],
)
def test_errors_name_file_line_and_column(text, where, message):
    with pytest.raises(FuzzyError) as info:
        fll.loads(text, source="bad.fll")
    first = str(info.value).splitlines()[0]
    assert first.startswith(f"bad.fll:{where[0]}:{where[1]}: "), first
    assert message in first
    if info.value.source_line is not None:  # caret under the column
        assert str(info.value).splitlines()[2].index("^") == where[1] - 1


RULES_HEAD = """\
Engine: e
InputVariable: a
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
OutputVariable: y
  range: 0 1
  defuzzifier: Centroid
  term: lo Triangle 0 0 1
RuleBlock:
"""


@pytest.mark.parametrize(
    ("rule", "column", "message"),
    [
        ("rule: if a is loo then y is lo", 17, "unknown term 'loo' of variable 'a'; did you "
         "mean 'lo'?"),
        ("rule: if b is lo then y is lo", 12, "unknown variable 'b'"),
        ("rule: if a is lo then a is lo", 25, "unknown output variable 'a'"),
        ("rule: if a lo then y is lo", 14, "expected 'is', got 'lo'"),
        ("rule: if a is lo y is lo", 20, "expected 'then', got 'y'"),
        ("rule: if a is lo then y is lo with", 37, "expected the rule weight after 'with'"),
        ("rule: if a is lo then y is lo with 0.5 extra", 42, "unexpected 'extra' after the rule"),
        ("rule: if (a is lo then y is lo", 21, "expected ')', got 'then'"),
        ("rule: a is lo then y is lo", 9, "expected 'if', got 'a'"),
        ("rule: if a is lo then y is any", 30, "'any' cannot appear in a consequent"),
    ],
)
def test_rule_errors(rule, column, message):
    line = RULES_HEAD.count("\n") + 1
    with pytest.raises(FuzzyError) as info:
        fll.loads(RULES_HEAD + "  " + rule + "\n", source="r.fll")
    assert str(info.value).splitlines()[0] == f"r.fll:{line}:{column}: {message}"


def test_unreadable_file_is_a_fuzzy_error(tmp_path: Path):
    with pytest.raises(FuzzyError, match=r"missing\.fll: cannot read"):
        fll.read(tmp_path / "missing.fll")


def test_writer_rejects_what_fll_cannot_say():
    system = fll.loads(RULES_HEAD + "  rule: if a is lo then y is lo\n")
    bad_height = m.Term("c", "constant", (1.0,), height=0.5)
    out = system.outputs[0]
    broken = m.System("e", "sugeno", system.inputs,
                      (m.OutputVariable("y", 0, 1, (bad_height,), defuzzifier="weighted_sum"),),
                      system.blocks)
    with pytest.raises(FuzzyError, match="Constant has no height"):
        fll.dumps(broken)
    with pytest.raises(FuzzyError, match="no fuzzylite equivalent"):
        fll.dumps(m.System("e", "mamdani", system.inputs,
                           (m.OutputVariable("y", 0, 1, out.terms, aggregation="nope"),),
                           system.blocks))


# ---- antecedent trees: any shape prints and parses back to the same tree


def _leaves():
    return st.builds(m.Is, st.sampled_from(["a", "b"]), st.sampled_from(["lo", "hi"]),
                     st.lists(st.sampled_from(["very", "not", "somewhat", "seldom"]),
                              max_size=2).map(tuple))


TREES = st.recursive(_leaves(), lambda sub: st.builds(
    m.Connective, st.sampled_from(["and", "or"]), sub, sub), max_leaves=7)

TREE_HEAD = RULES_HEAD.replace(
    "OutputVariable", "InputVariable: b\n  range: 0 1\n  term: lo Triangle 0 0 1\n"
    "  term: hi Triangle 0 1 1\nOutputVariable").replace("RuleBlock:\n", "")


@settings(max_examples=60, derandomize=True, deadline=None)
@given(tree=TREES, weight=st.sampled_from([1.0, 0.5, 0.125]))
def test_any_antecedent_tree_round_trips(tree, weight):
    block = m.RuleBlock((m.Rule(tree, (m.Is("y", "lo"),), weight),))
    base = fll.loads(TREE_HEAD)
    system = m.System("e", "mamdani", base.inputs, base.outputs, (block,))
    again = fll.loads(fll.dumps(system))
    assert again.blocks[0].rules == system.blocks[0].rules


def test_every_fuzzylite_example_round_trips(fuzzylite_ref):
    files = sorted(fuzzylite_ref.examples_dir().rglob("*.fll"))
    assert len(files) == 61
    for path in files:
        first = fll.read(path)
        text = fll.dumps(first)
        second = fll.loads(text, source=str(path))
        assert second == first, path.name
        assert fll.dumps(second) == text, path.name


def test_every_fuzzylite_example_converts_to_fz_and_back(fuzzylite_ref):
    """``uucv fuzzy convert x.fll x.fz``: the .fz text reads back as the same system."""
    import fuzzylang

    for path in sorted(fuzzylite_ref.examples_dir().rglob("*.fll")):
        system = fll.read(path)
        again = fuzzylang.loads(fuzzylang.dumps(system), strict=False)
        assert again == system, path.name


TWO_OUT = """\
Engine: e
InputVariable: a
  range: 0 1
  term: lo Triangle 0 0 1
OutputVariable: y
  range: 0 1
  defuzzifier: Centroid
  term: t Triangle 0 0 1
  term: t Triangle 0 1 1
OutputVariable: z
  range: 0 1
  defuzzifier: Centroid
  term: u Triangle 0 1 1
RuleBlock:
  implication: Minimum
  activation: General
"""


def test_consequent_hedges_carry_on_as_in_fuzzylite():
    rule = "  rule: if a is lo then y is very t and z is somewhat u\n"
    system = fll.loads(TWO_OUT + rule)
    y, z = system.rules[0].consequents
    assert (y.hedges, z.hedges) == (("very",), ("somewhat", "very"))
    assert rule in fll.dumps(system)


def test_writer_orders_or_splits_conclusions_it_cannot_chain():
    system = fll.loads(TWO_OUT + "  rule: if a is lo then y is t\n")
    ante = system.rules[0].antecedent
    one_hedge = (m.Is("y", "t", ("very",)), m.Is("z", "u"))
    two_hedges = (m.Is("y", "t", ("very",)), m.Is("z", "u", ("somewhat",)))
    block = system.blocks[0]
    ordered = replace(system, blocks=(replace(block, rules=(m.Rule(ante, one_hedge),)),))
    assert "then z is u and y is very t\n" in fll.dumps(ordered)
    assert fll.loads(fll.dumps(ordered)).rules[0].consequents == one_hedge[::-1]
    split = replace(system, blocks=(replace(block, rules=(m.Rule(ante, two_hedges, 0.5),)),))
    text = fll.dumps(split)
    assert "then y is very t with 0.5\n" in text and "then z is somewhat u with 0.5\n" in text
    proportional = replace(split, blocks=(replace(split.blocks[0], activation="proportional"),))
    with pytest.raises(FuzzyError, match="one conclusion per rule"):
        fll.dumps(proportional)


def test_duplicate_term_names_keep_the_last_as_fuzzylite_does():
    system = fll.loads(TWO_OUT + "  rule: if a is lo then y is t\n")
    assert system.outputs[0].terms == (m.Term("t", "triangle", (0.0, 1.0, 1.0)),)


def test_names_are_identifiers_as_fuzzylite_imports_them():
    text = RULES_HEAD.replace("InputVariable: a", "InputVariable: a-1").replace(
        "term: hi Triangle", "term: 2hi Triangle") + "  rule: if a1 is _2hi then y is lo\n"
    system = fll.loads(text)
    assert system.input_names == ("a1",) and system.inputs[0].terms[1].name == "_2hi"


@pytest.mark.parametrize("bad", ["my var", "very", "and"])
def test_writer_rejects_names_fll_cannot_hold(bad):
    system = fll.loads(RULES_HEAD + "  rule: if a is lo then y is lo\n")
    renamed = replace(system, inputs=(replace(system.inputs[0], name=bad),), blocks=())
    with pytest.raises(FuzzyError, match="is not a name FLL can use"):
        fll.dumps(renamed)


@settings(max_examples=150, derandomize=True, deadline=None)
@given(cuts=st.lists(st.tuples(st.integers(0, len(FULL) - 1), st.integers(0, 6),
                               st.sampled_from(["", " ", ":", "#", "(", ")", "x", "-", "\n",
                                                "1e999", "nan", "and", "is"])),
                     min_size=1, max_size=4))
def test_mutated_files_parse_or_raise_fuzzy_error(cuts):
    text = FULL
    for at, length, insert in cuts:
        text = text[:at] + insert + text[at + length:]
    try:
        system = fll.loads(text, source="mutated.fll")
    except FuzzyError as exc:
        assert str(exc).startswith("mutated.fll")
    else:
        assert isinstance(system, m.System)


def test_byte_order_mark_and_windows_line_ends_are_accepted(demo):
    assert fll.loads("\ufeff" + FULL.replace("\n", "\r\n")) == demo


@pytest.mark.parametrize("term, column", [("Gaussian 0.5 1e-170", 24), ("Gaussian 0.5 1e170", 24),
                                          ("GaussianProduct 0.2 0.1 0.8 1e-200", 39)])
def test_a_gaussian_too_narrow_or_wide_to_evaluate_is_refused_at_its_position(term, column):
    """As in .fz files: a standard deviation whose square under- or overflows would make the
    term NaN, so the FLL reader refuses it with the file, line and column of the value."""
    text = ("Engine: e\nInputVariable: x\n  range: 0 1\n  term: t " + term + "\n"
            "OutputVariable: y\n  range: 0 1\n  term: a Triangle 0 0.5 1\n")
    with pytest.raises(FuzzyError) as info:
        fll.loads(text, "bad.fll")
    assert info.value.short.startswith(f"bad.fll:4:{column}: term 't': ")
    assert "to evaluate" in info.value.message
