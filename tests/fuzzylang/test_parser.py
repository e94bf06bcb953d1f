"""The .fz language: every construct parses and resolves to the model it describes."""

from __future__ import annotations

import math

import pytest

import fuzzylang
from fuzzylang import model as m
from fuzzylang.parser import parse

HEAD = """\
system s
input x in [0, 1]
    A = triangle(0, 0.5, 1)
    B = triangle(0.5, 1, 1)
input z in [-2, 2]
    C = gaussian(0, 1)
    D = gaussian(1, 0.5)
output y in [0, 10] unit "m/s"
    L = triangle(0, 5, 10)
    H = trapezoid(5, 8, 10, 10)
"""


def load(text: str, **kw) -> m.System:
    return fuzzylang.loads(text, "t.fz", **kw)


def rules_of(body: str) -> tuple[m.Rule, ...]:
    return load(HEAD + "rules\n" + body).rules


def test_minimal_system_and_defaults():
    s = load(HEAD + "rules\n    if x is A then y is L\n")
    assert s.name == "s" and s.kind == "mamdani" and s.source == "t.fz"
    assert s.input_names == ("x", "z") and s.output_names == ("y",)
    (b,) = s.blocks
    assert (b.name, b.conjunction, b.disjunction, b.implication) == ("", "min", "max", "min")
    assert (b.activation, b.activation_param) == ("general", ())
    y = s.outputs[0]
    assert (y.aggregation, y.defuzzifier, y.resolution) == ("max", "centroid", None)
    assert math.isnan(y.default) and not y.lock_previous and not y.lock_range
    assert y.unit == "m/s" and s.inputs[0].unit is None
    assert s.inputs[0].terms[0] == m.Term("A", "triangle", (0.0, 0.5, 1.0))
    assert s.rules == (m.Rule(m.Is("x", "A"), (m.Is("y", "L"),)),)


def test_positions_point_at_the_source():
    s = load(HEAD + "rules\n    if x is A then y is L\n")
    assert s.inputs[0].pos.line == 2 and s.inputs[0].pos.column == 7
    assert s.inputs[0].terms[1].pos.line == 4 and s.inputs[0].terms[1].pos.column == 5
    rule = s.rules[0]
    assert (rule.pos.line, rule.pos.column) == (12, 5)
    assert (rule.consequents[0].pos.line, rule.consequents[0].pos.column) == (12, 20)


def test_comments_blank_lines_continuations_and_crlf():
    text = (
        "# leading comment\n\n"
        + HEAD.replace("input z", "# between\n\ninput z").replace('"m/s"', '"m/s"  # trailing')
        + "rules   # block\n    # inside\n    if x is A and \\\n       z is C then y is L\n"
    )
    s = load(text)
    assert s.rules[0].antecedent == m.Connective("and", m.Is("x", "A"), m.Is("z", "C"))
    assert load(text.replace("\n", "\r\n")) == s
    assert load(text.rstrip("\n")) == s


def test_hedges_weights_and_several_consequents():
    (r,) = rules_of("    if x is very not A then y is somewhat L and y2 is H with 0.25\n".replace(
        " and y2 is H", ""))
    assert r.antecedent == m.Is("x", "A", ("very", "not"))
    assert r.consequents == (m.Is("y", "L", ("somewhat",)),) and r.weight == 0.25
    text = HEAD + "output w in [0, 1]\n    W = triangle(0, 0.5, 1)\n"
    s = load(text + "rules\n    if x is extremely seldom A then y is L and w is W\n")
    assert s.rules[0].antecedent.hedges == ("extremely", "seldom")
    assert [c.variable for c in s.rules[0].consequents] == ["y", "w"]


def test_any_hedge_has_no_term():
    (r,) = rules_of("    if x is any then y is L\n")
    assert r.antecedent == m.Is("x", "", ("any",))


def test_and_binds_tighter_than_or_and_parentheses_group():
    a, b, c = m.Is("x", "A"), m.Is("x", "B"), m.Is("z", "C")
    r1, r2, r3 = rules_of(
        "    if x is A or x is B and z is C then y is L\n"
        "    if (x is A or x is B) and z is C then y is L\n"
        "    if x is A and x is B and z is C then y is L\n"
    )
    assert r1.antecedent == m.Connective("or", a, m.Connective("and", b, c))
    assert r2.antecedent == m.Connective("and", m.Connective("or", a, b), c)
    assert r3.antecedent == m.Connective("and", m.Connective("and", a, b), c)


def test_rule_table_expands_row_major_and_skips_dashes():
    rules = rules_of(
        "    table y\n"
        "        x \\ z  C  D\n"
        "        A      L  -\n"
        "        B      H  L\n"
    )
    got = [(r.antecedent.left.term, r.antecedent.right.term, r.consequents[0].term) for r in rules]
    assert got == [("A", "C", "L"), ("B", "C", "H"), ("B", "D", "L")]
    assert all(r.antecedent.op == "and" and r.weight == 1.0 for r in rules)


def test_tables_and_rules_mix_in_one_block_and_blocks_keep_their_operators():
    s = load(HEAD + (
        "rules first\n    and prod\n    or probor\n    implication product\n"
        "    activation highest 2\n    description \"block one\"\n"
        "    table y\n        x \\ z  C  D\n        A  L  H\n"
        "    if x is B then y is H\n"
        "rules second\n    and lukasiewicz\n    or lukasiewicz\n    implication none\n"
        "    activation threshold >= 0.5\n    if x is A then y is L\n"
    ))
    b1, b2 = s.blocks
    assert (b1.name, b1.conjunction, b1.disjunction, b1.implication) == (
        "first", "product", "probabilistic_sum", "product")
    assert (b1.activation, b1.activation_param, b1.description) == ("highest", (2.0,), "block one")
    assert len(b1.rules) == 3 and b1.rules[2].antecedent == m.Is("x", "B")
    assert (b2.conjunction, b2.disjunction, b2.implication) == (
        "bounded_difference", "bounded_sum", None)
    assert (b2.activation, b2.activation_param) == ("threshold", (">=", 0.5))


@pytest.mark.parametrize(("spelling", "family", "canonical"), [
    ("AlgebraicProduct", "and", "product"), ("einstein", "and", "einstein_product"),
    ("einstein", "or", "einstein_sum"), ("Hamacher", "or", "hamacher_sum"),
    ("NilpotentMinimum", "and", "nilpotent_min"), ("drastic", "or", "drastic_sum"),
    ("bsum", "or", "bounded_sum"), ("normalized_sum", "or", "normalized_sum"),
    ("none", "or", None),
])
def test_operator_aliases(spelling, family, canonical):
    (b,) = load(HEAD + f"rules\n    {family} {spelling}\n    if x is A then y is L\n").blocks
    assert (b.conjunction if family == "and" else b.disjunction) == canonical


@pytest.mark.parametrize(("spelling", "canonical"), [
    ("cog", "centroid"), ("bisector", "bisector"), ("MeanOfMaximum", "mean_of_maximum"),
    ("som", "smallest_of_maximum"), ("lom", "largest_of_maximum"),
])
def test_defuzzifier_aliases(spelling, canonical):
    s = load(HEAD.replace('unit "m/s"\n', f'unit "m/s"\n    defuzzifier {spelling}\n')
             + "rules\n    if x is A then y is L\n")
    assert s.outputs[0].defuzzifier == canonical


def test_output_settings():
    head = HEAD.replace('unit "m/s"\n', (
        'unit "m/s"\n    description "speed"\n    aggregation probabilistic_sum\n'
        "    defuzzifier bisector resolution 500\n    default 0\n    lock previous\n"
        "    lock range\n"))
    y = load(head + "rules\n    if x is A then y is L\n").outputs[0]
    assert (y.description, y.aggregation, y.defuzzifier, y.resolution) == (
        "speed", "probabilistic_sum", "bisector", 500)
    assert y.default == 0.0 and y.lock_previous and y.lock_range


ALL_SHAPES = {
    "triangle(0, 0.5, 1)": ("triangle", (0.0, 0.5, 1.0)),
    "trimf(0, 0.5, 1)": ("triangle", (0.0, 0.5, 1.0)),
    "trapezoid(0, 0.2, 0.8, 1)": ("trapezoid", (0.0, 0.2, 0.8, 1.0)),
    "rectangle(0.2, 0.8)": ("rectangle", (0.2, 0.8)),
    "gaussian(0.5, 0.2)": ("gaussian", (0.5, 0.2)),
    "gauss2mf(0.3, 0.1, 0.7, 0.2)": ("gaussian2", (0.3, 0.1, 0.7, 0.2)),
    "bell(0.5, 0.2, 3)": ("bell", (0.5, 0.2, 3.0)),
    "sigmoid(0.5, 10)": ("sigmoid", (0.5, 10.0)),
    "sigmoid_difference(0.2, 10, 0.8, 10)": ("sigmoid_difference", (0.2, 10.0, 0.8, 10.0)),
    "psigmf(0.2, 10, 0.8, -10)": ("sigmoid_product", (0.2, 10.0, 0.8, -10.0)),
    "s_shape(0.1, 0.9)": ("s_shape", (0.1, 0.9)),
    "ZShape(0.1, 0.9)": ("z_shape", (0.1, 0.9)),
    "pi_shape(0, 0.4, 0.6, 1)": ("pi_shape", (0.0, 0.4, 0.6, 1.0)),
    "ramp(1, 0)": ("ramp", (1.0, 0.0)),
    "spike(0.5, 0.1)": ("spike", (0.5, 0.1)),
    "cosine(0.5, 0.4)": ("cosine", (0.5, 0.4)),
    "concave(0.5, 1)": ("concave", (0.5, 1.0)),
    "arc(0, 1)": ("arc", (0.0, 1.0)),
    "semi_ellipse(0.2, 0.8)": ("semi_ellipse", (0.2, 0.8)),
    "binary(0.5, inf)": ("binary", (0.5, math.inf)),
    "discrete((0, 0), (0.5, 1), (1, 0))": ("discrete", (0.0, 0.0, 0.5, 1.0, 1.0, 0.0)),
}


@pytest.mark.parametrize("spelling", sorted(ALL_SHAPES))
def test_every_membership_shape(spelling):
    text = HEAD.replace("    B = triangle(0.5, 1, 1)\n", f"    B = {spelling} height 0.5\n")
    term = load(text + "rules\n    if x is B then y is L\n").inputs[0].terms[1]
    assert (term.shape, term.params) == ALL_SHAPES[spelling] and term.height == 0.5
    assert {s for s, _ in ALL_SHAPES.values()} | {"constant", "linear", "function"} == set(
        m.TERM_SHAPES)


def test_function_terms_keep_their_formula():
    formula = "max(0, 1 - 2 * abs(x - 0.5))"
    text = HEAD.replace("    B = triangle(0.5, 1, 1)\n", f'    B = function("{formula}")\n')
    term = load(text + "rules\n    if x is B then y is L\n").inputs[0].terms[1]
    assert (term.shape, term.params, term.formula) == ("function", (), formula)


def test_sugeno_system_with_constant_and_linear_terms():
    s = load(
        "system tip\n    kind sugeno\n"
        "input food in [0, 10]\n    bad = ramp(5, 0)\n    good = ramp(5, 10)\n"
        "input service in [0, 10]\n    poor = ramp(5, 0)\n"
        "output tip in [0, 30]\n    cheap = constant(5)\n    fair = linear(1, 0.5, 2)\n"
        "rules\n    and prod\n    if food is bad or service is poor then tip is cheap\n"
        "    if food is good then tip is fair\n"
    )
    tip = s.outputs[0]
    assert (tip.aggregation, tip.defuzzifier) == (None, "weighted_average")
    assert tip.terms[1] == m.Term("fair", "linear", (1.0, 0.5, 2.0))
    assert s.blocks[0].implication is None and s.blocks[0].conjunction == "product"


def test_tsukamoto_and_hybrid_kinds():
    base = "input x in [0, 1]\n    A = triangle(0, 0.5, 1)\n"
    ts = load("system t\n    kind tsukamoto\n" + base
              + "output y in [0, 1]\n    U = ramp(0, 1)\n    D = sigmoid(0.5, -10)\n"
              + "rules\n    if x is A then y is U\n")
    assert ts.kind == "tsukamoto" and ts.outputs[0].defuzzifier == "weighted_average"
    hy = load("system h\n    kind hybrid\n" + base
              + "output y in [0, 1]\n    U = triangle(0, 0.5, 1)\n"
              + "output w in [0, 1]\n    K = constant(0.5)\n"
              + "rules\n    if x is A then y is U and w is K\n")
    assert [o.defuzzifier for o in hy.outputs] == ["centroid", "weighted_average"]
    assert [o.aggregation for o in hy.outputs] == ["max", None]


def test_backquoted_names_and_contextual_keywords():
    text = ("system `my system`\ninput range in [0, 1]\n    `is` = triangle(0, 0.5, 1)\n"
            "output x in [0, 1]\n    `very good` = triangle(0, 0.5, 1)\n"
            "rules\n    if range is `is` then x is `very good`\n")
    s = load(text)
    assert s.name == "my system" and s.inputs[0].name == "range"
    assert s.rules[0].antecedent == m.Is("range", "is")
    assert s.rules[0].consequents[0].term == "very good"


def test_numbers_in_every_spelling():
    text = HEAD.replace("    B = triangle(0.5, 1, 1)\n", "    B = triangle(+.5, 7.5e-1, 1.)\n")
    assert load(text + "rules\n    if x is B then y is L\n").inputs[0].terms[1].params == (
        0.5, 0.75, 1.0)


def test_string_escapes():
    s = load(HEAD.replace("system s\n", 'system s\n    description "a \\"quoted\\" \\\\ b\\tc"\n')
             + "rules\n    if x is A then y is L\n")
    assert s.description == 'a "quoted" \\ b\tc'


def test_parse_builds_a_syntax_tree_with_positions():
    doc = parse(HEAD + "rules r\n    if x is A then y is L\n", "t.fz")
    assert doc.system.name.text == "s"
    assert [type(sec).__name__ for sec in doc.sections] == [
        "VariableDecl", "VariableDecl", "VariableDecl", "BlockDecl"]
    block = doc.sections[-1]
    assert block.name.text == "r" and (block.pos.line, block.pos.column) == (11, 1)


def test_strict_false_accepts_chaining_and_points_outside_the_range():
    text = HEAD.replace("trapezoid(5, 8, 10, 10)", "trapezoid(5, 8, 12, 14)")
    text += "output w in [0, 1]\n    W = triangle(0, 0.5, 1)\n"
    text += "rules\n    if x is A then y is L\n    if y is H then w is W\n"
    s = load(text, strict=False)
    assert s.rules[1].antecedent == m.Is("y", "H")
    assert s.outputs[0].terms[1].params == (5.0, 8.0, 12.0, 14.0)
    with pytest.raises(fuzzylang.FuzzyError):
        load(text)


def test_lenient_line_relaxes_the_checks_and_dumps_writes_it_only_when_needed():
    text = HEAD.replace("trapezoid(5, 8, 10, 10)", "trapezoid(5, 8, 12, 14)")
    text += "rules\n    if x is A then y is H\n"
    with pytest.raises(fuzzylang.FuzzyError):
        load(text)
    lenient = load(text.replace("system s\n", "system s\n    lenient\n"))
    assert lenient == load(text, strict=False)
    assert "    lenient\n" in fuzzylang.dumps(lenient)
    assert load(fuzzylang.dumps(lenient)) == lenient
    assert "lenient" not in fuzzylang.dumps(load(HEAD + "rules\n    if x is A then y is H\n"))


def test_load_reads_a_file(tmp_path):
    path = tmp_path / "s.fz"
    path.write_text("\ufeff" + HEAD + "rules\n    if x is A then y is L\n", encoding="utf-8")
    s = fuzzylang.load(path)
    assert s.source == str(path) and len(s.rules) == 1


def test_engine_names_are_reexported():
    assert callable(fuzzylang.compile) and callable(fuzzylang.infer)
    assert callable(fuzzylang.infer_one) and isinstance(fuzzylang.CompiledSystem, type)
    with pytest.raises(AttributeError):
        _ = fuzzylang.no_such_name
