"""fuzzylang.checks: the warnings of ``uucv fuzzy check`` on small systems derived by hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import fuzzylang
from fuzzylang import checks, fll
from fuzzylang import model as m

REPO = Path(__file__).resolve().parents[2]
PAPER_RULES = REPO / "missions" / "rules" / "formation_heading.fz"

HEAD = """\
Engine: e
InputVariable: a
  range: 0 1
  term: lo Triangle 0 0 0.5
  term: hi Triangle 0 0.5 0.5
  term: spare Triangle 0 0.5 1
InputVariable: b
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
InputVariable: idle
  range: 0 1
  term: t Triangle 0 0 1
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
  term: never Triangle 0 0.5 1
RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
"""


def system(rules: str) -> m.System:
    return fll.loads(HEAD + rules, source="c.fll")


def kinds(warnings) -> list[str]:
    return [w.kind for w in warnings]


def test_unused_terms_and_variables():
    s = system("  rule: if a is lo and b is lo then y is lo\n"
               "  rule: if a is hi or b is hi then y is hi\n")
    found = checks.unused_terms(s)
    assert [w.message for w in found] == [
        "term 'spare' of input 'a' is used by no rule",
        "input variable 'idle' is used by no rule",
        "term 'never' of output 'y' is used by no rule",
    ]
    spare = s.inputs[0].terms[2]
    assert found[0].pos == spare.pos
    assert found[0].format("c.fll") == (f"c.fll:{spare.pos.line}:{spare.pos.column}: warning: "
                                        "term 'spare' of input 'a' is used by no rule")


def test_duplicates_ignore_operand_order_and_contradictions_name_both_terms():
    s = system("  rule: if a is lo and b is hi then y is lo\n"
               "  rule: if b is hi and a is lo then y is lo\n"
               "  rule: if b is hi and a is lo then y is hi\n"
               "  rule: if b is hi and a is very lo then y is hi\n")
    found = checks.duplicate_rules(s)
    first_line = s.rules[0].pos.line
    assert kinds(found) == ["duplicate-rule", "contradicting-rules"]
    assert found[0].pos == s.rules[1].pos and f"line {first_line}" in found[0].message
    assert "'y' is 'hi' here but 'lo' there" in found[1].message
    assert found[1].pos == s.rules[2].pos  # the hedged rule is a different condition


def test_canonical_form_flattens_chains_of_one_operator():
    a, b, c = m.Is("a", "lo"), m.Is("b", "hi"), m.Is("a", "hi", ("not",))
    left = m.Connective("and", m.Connective("and", a, b), c)
    right = m.Connective("and", c, m.Connective("and", b, a))
    assert checks.canonical(left) == checks.canonical(right)
    mixed = m.Connective("or", m.Connective("and", a, b), c)
    assert checks.canonical(mixed) != checks.canonical(m.Connective("and", m.Connective(
        "or", a, b), c))


def test_input_grid_covers_the_universe_with_its_edges():
    s = system("  rule: if a is lo then y is lo\n")
    x, axes = checks.input_grid(s, points=20_000)
    per = int(20_000 ** (1 / 3))  # 27 points per input for three inputs
    assert x.shape == (per ** 3, 3) and [len(ax) for ax in axes] == [per] * 3
    assert x.min(axis=0).tolist() == [0.0, 0.0, 0.0] and x.max(axis=0).tolist() == [1, 1, 1]


def test_uncovered_region_found_where_no_term_reaches():
    # 'a is lo' (feet 0 and 0.5) and 'a is hi' (peak at 0.5) both vanish for a > 0.5; 'b'
    # and 'idle' do not matter.  The grid has 27 points per input, a = i/26: the 13 values
    # i = 14..26 (a >= 0.5385) fire nothing.
    s = system("  rule: if a is lo then y is lo\n  rule: if a is hi then y is hi\n")
    (w,) = checks.uncovered_regions(s)
    assert w.kind == "no-rule-fires" and w.pos == s.outputs[0].pos
    assert f"on {13 / 27:.1%} of an input grid of {27 ** 3} points" in w.message
    assert "within a in [0.5385, 1], b in [0, 1], idle in [0, 1]" in w.message


def test_defaults_do_not_hide_uncovered_regions():
    text = HEAD.replace("  defuzzifier: Centroid\n", "  defuzzifier: Centroid\n  default: 0.5\n")
    s = fll.loads(text + "  rule: if a is lo then y is lo\n")
    assert fuzzylang.infer(fuzzylang.compile(s), np.array([[0.9, 0.5, 0.5]]))[0, 0] == 0.5
    assert kinds(checks.uncovered_regions(s)) == ["no-rule-fires"]


def test_full_coverage_gives_no_coverage_warning():
    s = system("  rule: if b is lo then y is lo\n  rule: if b is hi then y is hi\n")
    assert checks.uncovered_regions(s) == []


def test_the_papers_rule_file_checks_clean():
    s = fuzzylang.load(PAPER_RULES)
    assert len(s.rules) == 45
    assert checks.check(s) == []


ONE_INPUT = """\
Engine: one
InputVariable: a
  range: 0 1
  term: lo Triangle 0 0 0.25
  term: hi Triangle 0.75 1 1
  term: all Rectangle 0 1
OutputVariable: f
  range: -10 10
  aggregation: none
  defuzzifier: WeightedAverage
  term: sinc Function sin(a) / a
RuleBlock:
  conjunction: Minimum
  activation: General
"""


def test_one_input_gaps_are_reported_as_intervals():
    # lo vanishes from 0.25 and hi up to 0.75, both ends included: grid points 50..150 of
    # the 201 points i/200 (50.2%).
    s = fll.loads(ONE_INPUT + "  rule: if a is lo then f is sinc\n"
                  "  rule: if a is hi then f is sinc\n")
    (w,) = checks.uncovered_regions(s)
    assert f"on {101 / 201:.1%} of an input grid of 201 points (a in [0.25, 0.75])" in w.message


def test_outputs_that_are_nan_for_other_reasons_are_not_uncovered():
    s = fll.loads(ONE_INPUT + "  rule: if a is all then f is sinc\n")
    engine = fuzzylang.compile(s)
    assert np.isnan(fuzzylang.infer(engine, np.array([[0.0]]))[0, 0])  # sin(0) / 0
    assert checks.uncovered_regions(s) == []
    firing = fuzzylang.infer(fuzzylang.compile(checks.firing_system(s)), np.array([[0.0]]))
    assert firing[0, 0] == 1.0  # one rule at full strength
