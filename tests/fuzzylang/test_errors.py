"""Malformed files: one FuzzyError with file:line:column, the source line, a caret, and a hint."""

from __future__ import annotations

import pickle

import pytest

import fuzzylang
from fuzzylang import FuzzyError
from fuzzylang.cli_files import FuzzyCliError
from fuzzylang.formula import FormulaError
from fuzzylang.rules import EngineError

HEAD = """\
system s
input x in [0, 1]
    A = triangle(0, 0.5, 1)
    B = triangle(0.5, 1, 1)
output y in [0, 1]
    L = triangle(0, 0.5, 1)
"""
RULE = "rules\n    if x is A then y is L\n"
TABLE = HEAD + "input z in [0, 1]\n    C = triangle(0, 0.5, 1)\nrules\n    table y\n"
SUGENO = "system s\n    kind sugeno\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1)\n"


def error_of(text: str, **kw) -> FuzzyError:
    with pytest.raises(FuzzyError) as info:
        fuzzylang.loads(text, "bad.fz", **kw)
    return info.value


def test_error_shape_path_line_column_source_and_caret():
    err = error_of(HEAD + "rules\n    if x is NVLX then y is L\n")
    assert type(err).__mro__[1:] == (Exception, BaseException, object)  # its own base
    assert (err.path, err.line, err.column) == ("bad.fz", 8, 13)
    assert err.message == "unknown term 'NVLX' of variable 'x'"
    assert str(err).splitlines() == [
        "bad.fz:8:13: unknown term 'NVLX' of variable 'x'",
        "    if x is NVLX then y is L",
        "            ^",
    ]
    assert err.short == str(err).splitlines()[0]


def test_did_you_mean_names_the_nearest_term():
    text = ("system s\ninput dY in [-1.2, 1.2]\n    NVL = triangle(-1.2, -1.2, -0.9)\n"
            "    NL = triangle(-1.2, -0.9, -0.6)\noutput y in [0, 1]\n    L = triangle(0, 0.5, 1)\n"
            "rules\n    if dY is NVLX then y is L\n")
    assert error_of(text).message == "unknown term 'NVLX' of variable 'dY'; did you mean 'NVL'?"


def test_caret_keeps_tabs_aligned():
    err = error_of(HEAD + "rules\n\tif x is Q then y is L\n")
    assert str(err).splitlines()[1:] == ["\tif x is Q then y is L", "\t        ^"]


def test_error_pickles_with_its_fields():
    err = error_of(HEAD + "rules\n    if x is Q then y is L\n")
    back = pickle.loads(pickle.dumps(err))
    assert (back.path, back.line, back.column) == (err.path, err.line, err.column)
    assert str(back) == str(err)


@pytest.mark.parametrize("err", [
    EngineError("has no conjunction", path="a.fz", line=3, column=5, source_line="    x y"),
    FormulaError("formula '1 +': expected a value, got ''"),
    FuzzyCliError("a.fz: no such file"),
])
def test_every_kind_of_fuzzy_error_pickles_as_itself(err):
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err) and isinstance(back, FuzzyError)
    assert str(back) == str(err) and back.short == err.short


def test_an_error_about_no_file_is_just_its_message():
    assert str(FormulaError("formula 'y': unknown name 'y'")) == "formula 'y': unknown name 'y'"
    assert str(FuzzyCliError("a.fz: no such file")) == "a.fz: no such file"
    assert str(FuzzyError("cannot read", path="a.fz")) == "a.fz: cannot read"


SYNTAX_ERRORS = [
    ("input x in [0, 1]\n", 1, 1, "unexpected 'input'; expected 'system'"),
    ("", 1, 1, "unexpected end of file; expected 'system'"),
    ("system s\ninput x in [0 1]\n", 2, 15, "unexpected number '1'; expected ','"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 1 2)\n", 3, 23,
     "unexpected number '2'; expected ',' or ')'"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1\n", 3, 27,
     "unexpected end of line; expected ',' or ')'"),
    (HEAD + "rules\n    if x is A then\n", 8, 19, "unexpected end of line; expected a name"),
    (HEAD + "rules\n    if x is A y is L\n", 8, 17, "unexpected 'is'; expected 'and', 'or'"),
    ("system $\n", 1, 8, "unexpected character '$'; expected a name"),
    ("system s\ninput x [0, 1]\n", 2, 9, "unexpected '['; expected 'in'"),
    ("system s\ninptu x in [0, 1]\n", 2, 1, "unexpected name 'inptu'; did you mean 'input'?"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1) heigth 0.5\n", 3, 29,
     "unexpected name 'heigth'; did you mean 'height'? (expected 'height' or the end of the line)"),
    (HEAD + "rules\n    if x is A then y is L;\n", 8, 26,
     "unexpected character ';'; expected 'and', 'with', a name or the end of the line"),
    (HEAD + "rules\n    table y\n", 8, 12, "unexpected end of file; expected a name"),
    (HEAD + "rules\n    table y\n        x z A\n", 9, 11, "unexpected name 'z'; expected '\\'"),
    (HEAD + "    A = triangle(\"0\", 1, 1)\n", 7, 1, None),
]


@pytest.mark.parametrize(("text", "line", "column", "start"), SYNTAX_ERRORS)
def test_syntax_errors(text, line, column, start):
    err = error_of(text)
    if start is None:  # a semantic error raised after a successful parse
        assert "string" in err.message
        return
    assert (err.line, err.column) == (line, column), str(err)
    assert err.message.startswith(start), err.message
    assert str(err).splitlines()[0].startswith(f"bad.fz:{line}:{column}: ")


SEMANTIC_ERRORS = [
    # names
    (HEAD + "rules\n    if z is A then y is L\n", 8, 8, "unknown input variable 'z'"),
    (HEAD + "rules\n    if x is A then w is L\n", 8, 20, "unknown output variable 'w'"),
    (HEAD + "rules\n    if y is L then y is L\n", 8, 8, "'y' is an output; rule conditions test"),
    (HEAD + "rules\n    if x is A then x is A\n", 8, 20, "'x' is an input; a rule concludes on"),
    (HEAD + "rules\n    if x is vry A then y is L\n", 8, 13,
     "unknown hedge 'vry'; did you mean 'very'?"),
    (HEAD + "rules\n    if x is very then y is L\n", 8, 13, "'very' is a hedge and needs a term"),
    (HEAD + "rules\n    if x is B A then y is L\n", 8, 13, "'B' is a term of 'x'; only hedges"),
    (HEAD + "rules\n    if x is A then y is any\n", 8, 25, "'any' cannot appear in a conclusion"),
    (HEAD + "rules\n    if x is A then y is L and y is L\n", 8, 31,
     "output 'y' is concluded twice"),
    # operators
    (HEAD + "rules\n    and max\n    if x is A then y is L\n", 8, 9,
     "'max' is an s-norm, not a t-norm"),
    (HEAD + "rules\n    or min\n    if x is A then y is L\n", 8, 8,
     "'min' is a t-norm, not an s-norm"),
    (HEAD + "rules\n    and prd\n    if x is A then y is L\n", 8, 9,
     "unknown t-norm 'prd'; did you mean 'prod'?"),
    (HEAD + "rules\n    activation hihgest\n    if x is A then y is L\n", 8, 16,
     "unknown activation 'hihgest'; did you mean 'highest'?"),
    (HEAD + "rules\n    activation highest 0\n    if x is A then y is L\n", 8, 24,
     "the number of rules must be a whole number >= 1"),
    (HEAD + "rules\n    activation threshold 0.5\n    if x is A then y is L\n", 8, 26,
     "expected 'activation threshold comparison value'"),
    (HEAD + "rules\n    activation general 3\n    if x is A then y is L\n", 8, 24,
     "activation general takes no parameters"),
    (HEAD + "    defuzzifier centriod\n" + RULE, 7, 17,
     "unknown defuzzifier 'centriod'; did you mean 'centroid'?"),
    (HEAD + "    defuzzifier centroid resolution 2.5\n" + RULE, 7, 37,
     "resolution must be a whole number"),
    (HEAD + "    defuzzifier weighted_average\n" + RULE, 7, 17,
     "output 'y': weighted_average is for"),
    (HEAD + "    aggregation min\n" + RULE, 7, 17, "'min' is a t-norm, not an s-norm"),
    ("system s\n    kind mamdan\n", 2, 10, "unknown kind 'mamdan'; did you mean 'mamdani'?"),
    ("system s\n    kind mamdani\n    kind sugeno\n", 3, 5,
     "'kind' is set twice in system (first on line 2)"),
    (HEAD + "    lock previous\n    lock previous\n" + RULE, 8, 5, "'lock previous' is set twice"),
    ("system s\ninput x in [0, 1]\n    lock previous\n", 3, 5,
     "'lock previous' applies to outputs only"),
    (HEAD + "    and min\n" + RULE, 7, 9, "unexpected name 'min'; expected '='"),
    # variables and terms
    ("system s\ninput x in [1, 0]\n", 2, 13, "the range of 'x' is empty: [1, 0] needs lo < hi"),
    ("system s\ninput x in [1, 1]\n", 2, 13, "the range of 'x' is empty"),
    ("system s\ninput x in [0, inf]\n", 2, 16, "the range of 'x' must be finite"),
    ("system s\ninput x in [0, 1]\n" + RULE, 2, 1, "variable 'x' has no terms"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 1.5, 1)\n", 3, 26,
     "term 'A' of 'x': triangle needs a <= b <= c, but b=1.5 > c=1"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0.5, 0.5, 0.5)\n", 3, 28,
     "term 'A' of 'x': triangle has zero width"),
    ("system s\ninput x in [0, 1]\n    A = trapezoid(0, 0.5, 0.4, 1)\n", 3, 27,
     "trapezoid needs a <= b <= c <= d"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5)\n", 3, 9,
     "triangle takes 3 parameters (a b c), got 2"),
    ("system s\ninput x in [0, 1]\n    A = gaussian(0.5, 0)\n", 3, 23,
     "gaussian sigma must be > 0, got 0"),
    ("system s\ninput x in [0, 1]\n    A = gaussian(1.5, 0.1)\n", 3, 18,
     "gaussian mean=1.5 lies outside the range [0, 1]"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1.2)\n", 3, 26,
     "triangle c=1.2 lies outside the range [0, 1]"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, nan, 1)\n", 3, 21,
     "triangle b must be a finite number"),
    ("system s\ninput x in [0, 1]\n    A = bell(0.5, -1, 2)\n", 3, 19, "bell width must be > 0"),
    ("system s\ninput x in [0, 1]\n    A = ramp(0.5, 0.5)\n", 3, 19, "ramp needs start != end"),
    ("system s\ninput x in [0, 1]\n    A = discrete((0, 0), (1, 2))\n", 3, 26,
     "discrete membership y1 must be in [0, 1]"),
    ("system s\ninput x in [0, 1]\n    A = discrete((0.5, 0), (0.2, 1))\n", 3, 28,
     "discrete points must be in increasing x"),
    ("system s\ninput x in [0, 1]\n    A = discrete(0, 1)\n", 3, 18,
     "discrete takes points (x, y)"),
    ("system s\ninput x in [0, 1]\n    A = triangle((0, 1), 1, 1)\n", 3, 18,
     "triangle takes numbers, not points"),
    ("system s\ninput x in [0, 1]\n    A = function(1)\n", 3, 9,
     "function takes one formula string"),
    ("system s\ninput x in [0, 1]\n    A = function(\"x + q\")\n", 3, 18,
     "formula 'x + q': unknown name 'q'"),
    ("system s\ninput x in [0, 1]\n    A = function(\" \")\n", 3, 18,
     "the formula of a function term is empty"),
    ("system s\ninput x in [0, 1]\n    A = triangel(0, 0.5, 1)\n", 3, 9,
     "unknown shape 'triangel'; did you mean 'triangle'?"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1) height 1.5\n", 3, 36,
     "height must be in (0, 1]"),
    ("system s\ninput x in [0, 1]\n    A = constant(0.5)\n", 3, 9,
     "constant terms are Sugeno consequents"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1)\n"
     "    A = triangle(0, 0.5, 1)\n", 4, 5,
     "duplicate term 'A' in 'x' (first on line 3)"),
    (HEAD + "input x in [0, 1]\n    A = triangle(0, 0.5, 1)\n" + RULE, 7, 7,
     "duplicate variable 'x' (first on line 2)"),
    (HEAD + "input y in [0, 1]\n    A = triangle(0, 0.5, 1)\n" + RULE, 7, 7,
     "duplicate variable 'y'"),
    # kinds
    (SUGENO + "output y in [0, 1]\n    L = triangle(0, 0.5, 1)\n" + RULE, 6, 9,
     "a Sugeno output takes constant, linear or function terms; 'L' of 'y' is a triangle"),
    (SUGENO + "output y in [0, 1]\n    L = linear(0.5)\n" + RULE, 6, 9,
     "linear takes 2 coefficients (one per input in declaration order, then the constant k), "
     "got 1"),
    (SUGENO + "output y in [0, 1]\n    defuzzifier centroid\n    L = constant(0.5)\n" + RULE, 6, 17,
     "output 'y': a sugeno output is defuzzified by weighted_average"),
    (HEAD + "    K = constant(0.5)\n" + RULE, 7, 9,
     "constant terms are Sugeno consequents; output 'y'"),
    ("system s\n    kind tsukamoto\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1)\n"
     "output y in [0, 1]\n    L = triangle(0, 0.5, 1)\n" + RULE, 6, 9,
     "a Tsukamoto output takes monotonic terms"),
    # blocks, tables, empty systems
    ("system s\n", 1, 1, "the system has no inputs"),
    ("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1)\n", 1, 1,
     "the system has no outputs"),
    (HEAD, 1, 1, "the system has no rules (add a 'rules' section)"),
    (HEAD + "rules\n", 7, 1, "this rule block has no rules"),
    (HEAD + "rules r\n    table y\n        x \\ x  A\n        A  -\n", 9, 1, None),
    (HEAD + "rules r\n    if x is A then y is L\nrules r\n    if x is B then y is L\n", 9, 7,
     "duplicate rule block 'r' (first on line 7)"),
    (HEAD + "rules\n    if x is A then y is L with 2\n", 8, 32,
     "rule weight must be in [0, 1], got 2"),
    (HEAD + "rules\n    table y\n        x \\ w  A\n        A  L\n", 9, 13,
     "unknown input variable 'w'"),
    (TABLE + "        x \\ z  C\n        A  L  L\n",
     12, 15, "row 'A' has 2 cells, but the table has 1 column"),
    (TABLE + "        x \\ z  C\n        A  Q\n",
     12, 12, "unknown term 'Q' of variable 'y'"),
    (TABLE + "        x \\ z  C  C\n        A  L  L\n",
     11, 19, "column 'C' appears twice in the table"),
    (TABLE + "        x \\ z  C\n        A  L\n        A  L\n",
     13, 9, "row 'A' appears twice in the table"),
    (TABLE + "        x \\ z  C\n        A  -\n",
     9, 1, "this rule block has no rules"),
]


@pytest.mark.parametrize(("text", "line", "column", "start"), SEMANTIC_ERRORS)
def test_semantic_errors(text, line, column, start):
    err = error_of(text)
    if start is None:
        assert "two different variables" in err.message
        return
    assert (err.line, err.column) == (line, column), str(err)
    assert start in err.message, err.message
    src = text.split("\n")[line - 1]
    assert str(err).splitlines() == [err.short, src, " " * (column - 1) + "^"]


def test_points_on_the_boundary_are_accepted():
    text = ("system s\ninput x in [0, 1]\n    A = gaussian(0, 0.2)\n    B = triangle(0, 1, 1)\n"
            "output y in [0, 1]\n    L = gaussian(1, 0.2)\n" + RULE)
    assert len(fuzzylang.loads(text).rules) == 1
    # a rounding error on the boundary is tolerated too
    assert fuzzylang.loads(text.replace("triangle(0, 1, 1)", "triangle(0, 1, 1.0000000000001)"))


def test_load_of_a_missing_or_binary_file(tmp_path):
    with pytest.raises(FuzzyError) as info:
        fuzzylang.load(tmp_path / "none.fz")
    assert info.value.short.startswith(f"{tmp_path / 'none.fz'}: cannot read")
    path = tmp_path / "bin.fz"
    path.write_bytes(b"system s\n\xff\xfe\n")
    with pytest.raises(FuzzyError) as info:
        fuzzylang.load(path)
    assert "not UTF-8" in str(info.value) and info.value.line is None


def test_deep_nesting_is_an_error_not_a_crash():
    rule = "if " + "(" * 3000 + "x is A" + ")" * 3000 + " then y is L\n"
    text = HEAD + "rules\n    " + rule
    with pytest.raises(FuzzyError) as info:
        fuzzylang.loads(text)
    err = info.value
    assert err.message == "parentheses nested more than 50 deep"
    assert (err.line, err.column) == (text.count("\n"), 5 + 3 + 50)  # the 51st '('


def test_cli_check_prints_one_clean_message(tmp_path, capsys):
    from uucv.cli import main

    path = tmp_path / "bad.fz"
    path.write_text(HEAD + "rules\n    if x is NVLX then y is L\n", encoding="utf-8")
    assert main(["fuzzy", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:8:13: unknown term 'NVLX' of variable 'x'" in err
    assert "Traceback" not in err
