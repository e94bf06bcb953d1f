"""Hostile rule files for ``uucv fuzzy`` (the hostile probe's rule-file inputs).

Each probe gives exit 2 and one ``uucv: file:line:column: message`` line (rule files add the
source line and a caret), and writes nothing half-done: a refused ``convert`` leaves no output
and no temporary file.  Large probes are generated here.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import fuzzylang
from fuzzylang import checks
from fuzzylang.limits import MAX_PAREN_DEPTH, MAX_RESOLUTION, MAX_RULE_DEPTH, MAX_SIGMA, MIN_SIGMA
from fuzzylang.terms import membership
from uucv import cli

ROOT = Path(__file__).resolve().parents[2]
HEADING = ROOT / "missions" / "rules" / "formation_heading.fz"

FZ = """system s
    kind mamdani
input x in [0, 1]
    a = triangle(0, 0.5, 1)
output y in [0, 1]
    b = triangle(0, 0.5, 1)
{defuzz}rules
    if {antecedent} then y is b
"""

FLL = """Engine: e
InputVariable: x
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: low Triangle 0.000 0.250 0.500
  term: high Triangle 0.500 0.750 1.000
OutputVariable: y
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: small Triangle 0.000 0.250 0.500
  term: big Triangle 0.500 0.750 1.000
RuleBlock: r
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is low then y is small
  rule: if x is high then y is big
"""


def fz(antecedent: str = "x is a", defuzz: str = "") -> str:
    return FZ.format(antecedent=antecedent, defuzz=defuzz)


def chain(n: int, word: str = "and") -> str:
    return f" {word} ".join(["x is a"] * n)


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def error_line(tmp_path, capsys, text: str, name: str = "r.fz") -> str:
    """``uucv fuzzy check`` of ``text``: exit 2, the first stderr line (the message)."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    code, _, err = run(capsys, "fuzzy", "check", str(path))
    assert code == 2, err
    assert "Traceback" not in err
    first = err.splitlines()[0]
    assert first.startswith(f"uucv: {path}:")
    return first


def position(line: str, path_prefix: str) -> tuple[int, int]:
    rest = line.removeprefix(path_prefix)
    row, col, _ = rest.split(":", 2)
    return int(row), int(col)


# --- 8. resolution --------------------------------------------------------------------------

@pytest.mark.parametrize("value", ["1000000000", "1e12", str(MAX_RESOLUTION + 1)])
def test_fz_resolution_beyond_the_bound_is_refused_at_its_position(tmp_path, capsys, value):
    text = fz(defuzz=f"    defuzzifier centroid resolution {value}\n")
    line = error_line(tmp_path, capsys, text)
    assert f"resolution {value} is more than {MAX_RESOLUTION:,} divisions" in line
    assert position(line, f"uucv: {tmp_path / 'r.fz'}:") == (7, 37)  # the number


def test_fz_resolution_at_the_bound_is_accepted():
    system = fuzzylang.loads(fz(defuzz=f"    defuzzifier centroid resolution {MAX_RESOLUTION}\n"))
    assert system.outputs[0].resolution == MAX_RESOLUTION


@pytest.mark.parametrize("value", ["1000000000000", "9" * 5000])
def test_fll_centroid_beyond_the_bound_is_refused_by_check_and_convert(tmp_path, capsys, value):
    text = FLL.replace("Centroid 100", f"Centroid {value}")
    line = error_line(tmp_path, capsys, text, "e.fll")
    assert position(line, f"uucv: {tmp_path / 'e.fll'}:") == (13, 25)
    code, _, err = run(capsys, "fuzzy", "convert", str(tmp_path / "e.fll"),
                       str(tmp_path / "e.fz"))
    assert code == 2 and "more than 100,000 divisions" in err
    assert not (tmp_path / "e.fz").exists()


# --- 9. depth limits, in both formats ---------------------------------------------------------

def test_fz_chain_at_the_limit_loads():
    system = fuzzylang.loads(fz(chain(MAX_RULE_DEPTH + 1)))
    assert len(system.rules) == 1


@pytest.mark.parametrize("n", [MAX_RULE_DEPTH + 2, 500, 2000])
def test_fz_long_chain_is_refused_at_the_first_operand_too_many(tmp_path, capsys, n):
    line = error_line(tmp_path, capsys, fz(chain(n)))
    assert "rule too deep: more than 200 'and'/'or' on one path" in line
    # operand k (1-based) of the chain starts at column 8 + 11 (k - 1)
    assert position(line, f"uucv: {tmp_path / 'r.fz'}:") == (8, 8 + 11 * (MAX_RULE_DEPTH + 1))


def test_depth_counts_the_whole_path_through_parentheses(tmp_path, capsys):
    # a 60-operand 'and' chain (59 deep) as the first of n 'or' operands: 59 + n - 1 deep
    assert len(fuzzylang.loads(fz(f"({chain(60)}) or {chain(130, 'or')}")).rules) == 1  # 189
    line = error_line(tmp_path, capsys, fz(f"({chain(60)}) or {chain(150, 'or')}"))  # 209
    assert "rule too deep" in line


@pytest.mark.parametrize("n", [MAX_PAREN_DEPTH + 1, 100_000])
def test_fz_nested_parentheses_are_refused_at_the_first_too_deep(tmp_path, capsys, n):
    line = error_line(tmp_path, capsys, fz("(" * n + "x is a" + ")" * n))
    assert f"parentheses nested more than {MAX_PAREN_DEPTH} deep" in line
    assert position(line, f"uucv: {tmp_path / 'r.fz'}:") == (8, 8 + MAX_PAREN_DEPTH)


def test_parentheses_in_comments_and_strings_do_not_count():
    many = "(" * (MAX_PAREN_DEPTH + 5)
    text = fz("(" * MAX_PAREN_DEPTH + "x is a" + ")" * MAX_PAREN_DEPTH).replace(
        "system s\n", f'system s  # {many}\n    description "{many}"\n')
    assert fuzzylang.loads(text).description == many


def fll_rule(antecedent: str) -> str:
    return FLL.replace("rule: if x is low then y is small", f"rule: if {antecedent} then y is "
                       "small")


@pytest.mark.parametrize(("antecedent", "message", "column"), [
    # the antecedent starts at column 12; the 51st '(', the 202nd operand (13 chars each)
    ("(" * 250 + "x is low" + ")" * 250, "parentheses nested more than 50 deep", 12 + 50),
    (" and ".join(["x is low"] * 1000), "rule too deep", 12 + 13 * 201),
])
def test_fll_deep_rules_are_refused_at_their_position(tmp_path, capsys, antecedent, message,
                                                      column):
    line = error_line(tmp_path, capsys, fll_rule(antecedent), "e.fll")
    assert message in line
    assert position(line, f"uucv: {tmp_path / 'e.fll'}:") == (24, column)


def test_fll_rules_at_the_limits_load():
    from fuzzylang import fll

    nested = "(" * MAX_PAREN_DEPTH + "x is low" + ")" * MAX_PAREN_DEPTH
    flat = " and ".join(["x is low"] * (MAX_RULE_DEPTH + 1))
    for antecedent in (nested, flat):
        system = fll.loads(fll_rule(antecedent))
        fuzzylang.compile(system)


# --- 10. convert validates like check ----------------------------------------------------------

CONVERT_PROBES = {
    "nan-triangle": ("term: low Triangle 0.000 0.250 0.500", "term: low Triangle 0.000 nan 0.500"),
    "inverted-triangle": ("term: low Triangle 0.000 0.250 0.500",
                          "term: low Triangle 0.500 0.250 0.000"),
    "inverted-range": ("range: 0.000 1.000", "range: 1.000 0.000"),
    "nan-range": ("range: 0.000 1.000", "range: nan 1.000"),
    "infinite-range": ("range: 0.000 1.000", "range: 0.000 inf"),
    "weight-2": ("then y is big", "then y is big with 2"),
    "bad-function": ("term: big Triangle 0.500 0.750 1.000", "term: big Function sin(x"),
    "huge-resolution": ("Centroid 100", "Centroid 1000000000000"),
}


@pytest.mark.parametrize("probe", sorted(CONVERT_PROBES))
def test_convert_refuses_what_check_would_reject(tmp_path, capsys, probe):
    old, new = CONVERT_PROBES[probe]
    src = tmp_path / "in.fll"
    src.write_text(FLL.replace(old, new, 1), encoding="utf-8")
    out = tmp_path / "out.fz"
    code, _, err = run(capsys, "fuzzy", "convert", str(src), str(out))
    assert code == 2, err
    assert err.startswith(f"uucv: {src}") and "Traceback" not in err
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.fll"]  # no temporary file


def test_convert_of_an_engine_without_variables_is_refused(tmp_path, capsys):
    src = tmp_path / "in.fll"
    src.write_text("Engine: empty\n", encoding="utf-8")
    code, _, err = run(capsys, "fuzzy", "convert", str(src), str(tmp_path / "out.fz"))
    assert code == 2 and err.startswith(f"uucv: {src}: ") and "no variables" in err
    assert not (tmp_path / "out.fz").exists()


def test_what_convert_writes_check_accepts(tmp_path, capsys):
    src = tmp_path / "in.fll"
    src.write_text(FLL, encoding="utf-8")
    for out in (tmp_path / "out.fz", tmp_path / "back.fll"):
        code, _, err = run(capsys, "fuzzy", "convert", str(src), str(out))
        assert code == 0, err
        code, _, err = run(capsys, "fuzzy", "check", str(out))
        assert code == 0, err
        src = out


# --- 11. convert onto its own input -------------------------------------------------------------

@pytest.mark.parametrize("spelling", ["same", "dot", "parent", "symlink", "hardlink"])
def test_convert_refuses_to_overwrite_its_input(tmp_path, capsys, monkeypatch, spelling):
    src = tmp_path / "a.fz"
    original = HEADING.read_text(encoding="utf-8")
    src.write_text(original, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    target = {"same": "a.fz", "dot": "./a.fz", "parent": f"../{tmp_path.name}/a.fz"}.get(spelling)
    if spelling == "symlink":
        os.symlink(src, tmp_path / "link.fz")
        target = "link.fz"
    elif spelling == "hardlink":
        os.link(src, tmp_path / "hard.fz")
        target = "hard.fz"
    code, _, err = run(capsys, "fuzzy", "convert", "a.fz", target)
    assert code == 2
    assert err == (f"uucv: {target}: is the input file a.fz; converting onto the source would "
                   "overwrite it (and drop its comments): choose another output\n")
    assert src.read_text(encoding="utf-8") == original


# --- repeated --set ----------------------------------------------------------------------------

@pytest.mark.parametrize("command", ["eval", "surface"])
def test_a_repeated_set_is_an_error(tmp_path, capsys, command):
    argv = ["fuzzy", command, str(HEADING), "--set", "dY=0.3", "--set", "dY=0.5"]
    if command == "eval":
        argv += ["--set", "RtY=1.0"]
    else:
        argv += ["-o", str(tmp_path / "s.png"), "--x", "RtY", "--y", "dY"]
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err == (f"uucv: {HEADING}: --set dY=0.5: input 'dY' is already set (to 0.3); give "
                   "each input once\n")


# --- non-finite outputs are warned about --------------------------------------------------------

@pytest.mark.parametrize(("output", "term"), [
    ("output y in [0, 1]", "b = spike(0.5, 1e-300)"),
    ("output y in [-1e308, 1e308]", "b = triangle(-1e308, 0, 1e308)"),
])
def test_check_warns_about_outputs_that_are_not_finite(tmp_path, capsys, output, term):
    path = tmp_path / "n.fz"
    path.write_text(fz().replace("output y in [0, 1]", output).replace(
        "b = triangle(0, 0.5, 1)", term).replace("    a = triangle(0, 0.5, 1)\noutput",
                                                 "    a = triangle(0, 0.5, 1)\noutput", 1),
                    encoding="utf-8")
    code, out, err = run(capsys, "fuzzy", "check", str(path))
    assert code == 0 and err == ""
    assert f"{path}:5:8: warning: output 'y' is NaN on" in out
    assert "although rules fire there" in out


def test_a_sound_system_gets_no_nonfinite_warning():
    assert checks.check(fuzzylang.load(HEADING)) == []


# --- checks stay linear in the number of rules ---------------------------------------------------

def table_fz(k: int) -> str:
    lines = ["system big", "    kind mamdani"]
    for var in ("x", "y"):
        lines.append(f"input {var} in [0, {k + 1}]")
        lines += [f"    t{i} = triangle({i}, {i + 1}, {i + 2})" for i in range(k)]
    lines.append(f"output z in [0, {k + 1}]")
    lines += [f"    t{i} = triangle({i}, {i + 1}, {i + 2})" for i in range(k)]
    lines.append("rules")
    lines += [f"    if x is t{i} and y is t{j} then z is t{(i + j) % k}"
              for i in range(k) for j in range(k)]
    return "\n".join(lines) + "\n"


def test_check_work_is_bounded_for_many_rules(monkeypatch):
    """Rows x rules handed to the engine stay within the budgets (benchmarks/bench_checks.py
    records the scaling); a 4,900-rule file is checked on a reduced grid."""
    import fuzzylang.engine as engine

    system = fuzzylang.loads(table_fz(70))
    n_rules = len(system.rules)
    calls: list[int] = []
    real = engine.infer

    def counting(compiled, x):
        calls.append(len(x))
        return real(compiled, x)

    monkeypatch.setattr(engine, "infer", counting)
    warnings = checks.check(system)
    assert n_rules == 4900
    points = checks.grid_points(system)
    assert points == checks.GRID_WORK // n_rules < checks.GRID_POINTS
    assert sum(calls) <= 2 * (points + 1) * 1.01  # the firing system and the system itself
    assert max(calls) * n_rules <= max(checks.BLOCK_WORK, 16 * n_rules)
    assert [w.kind for w in warnings if w.kind == "no-rule-fires"] == ["no-rule-fires"]


def test_eval_csv_that_is_not_utf8_is_one_line(monkeypatch, capsys):
    import io
    import sys

    stdin = io.TextIOWrapper(io.BytesIO(b"dY,RtY\n0.3,1\xe9\n"), encoding="utf-8")
    monkeypatch.setattr(sys, "stdin", stdin)
    code, out, err = run(capsys, "fuzzy", "eval", str(HEADING))
    assert code == 2 and out == ""
    assert err == "uucv: <stdin>: CSV is not UTF-8 text (byte 12); save it as UTF-8\n"


@pytest.mark.parametrize(("text", "expected"), [
    ("dY,RtY\n0.3,1\n0.1," + "1" * 131_073 + "\n",
     "uucv: <stdin>: line 3: malformed CSV: field larger than field limit (131072)"),
    ('dY,RtY\n0.3,1\n\n"0.1\n' + "x" * 200_000 + '",1\n',
     "uucv: <stdin>: line 5: malformed CSV: field larger than field limit (131072)"),
    ("dY,RtY\n0.3," + "x" * 100_000 + "\n",
     "uucv: <stdin>: row 2, column 'RtY': expected a number, got '" + "x" * 37 + "...'"),
])
def test_eval_csv_with_a_huge_field_is_one_short_line(monkeypatch, capsys, text, expected):
    import io
    import sys

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(text.encode()),
                                                       encoding="utf-8"))
    code, out, err = run(capsys, "fuzzy", "eval", str(HEADING))
    assert code == 2 and out == ""
    assert err == expected + "\n"


def test_a_failed_plot_leaves_no_partial_image(tmp_path, capsys, monkeypatch):
    from fuzzylang import plotting

    def broken(fig, path):  # as plotting.save reports a full disk, half the file written
        Path(path).write_bytes(b"\x89PNG half")
        raise plotting.FuzzyError("cannot write: No space left on device", path=path)

    monkeypatch.setattr(plotting, "save", broken)
    out = tmp_path / "terms.png"
    code, _, err = run(capsys, "fuzzy", "plot", str(HEADING), "-o", str(out))
    assert code == 2
    assert err == f"uucv: {out}: cannot write: No space left on device\n"
    assert list(tmp_path.iterdir()) == []


def test_plot_writes_a_whole_image(tmp_path, capsys):
    out = tmp_path / "terms.png"
    assert cli.main(["fuzzy", "plot", str(HEADING), "-o", str(out)]) == 0
    assert out.read_bytes().startswith(b"\x89PNG") and len(list(tmp_path.iterdir())) == 1


def test_a_huge_source_line_is_shown_as_a_window_around_the_column():
    from fuzzylang.errors import SHOWN_WIDTH, FuzzyError

    line = "a" * 50_000 + "X" + "b" * 50_000
    err = FuzzyError("bad", path="f.fz", line=3, column=50_001, source_line=line)
    short, shown, caret = str(err).split("\n")
    assert short == "f.fz:3:50001: bad"
    assert len(shown) <= SHOWN_WIDTH + 6 and shown.startswith("...") and shown.endswith("...")
    assert shown[len(caret) - 1] == "X" and caret.strip() == "^"


# --- gaussians too narrow or too wide to evaluate -------------------------------------------------

@pytest.mark.parametrize(("term", "column", "message"), [
    ("a = gaussian(0.5, 1e-170)", 23, "gaussian sigma=1e-170 is too narrow to evaluate (its "
     "square underflows): use a value in [1e-150, 1e+150]"),
    ("a = gaussian(0.5, 1e-320)", 23, "gaussian sigma=9.99989e-321 is too narrow"),
    ("a = gaussian2(0.2, 0.1, 0.6, 1e200)", 34, "gaussian2 sigma2=1e+200 is too wide to "
     "evaluate (its square overflows)"),
])
def test_fz_gaussian_whose_square_underflows_or_overflows_is_refused(tmp_path, capsys, term,
                                                                     column, message):
    line = error_line(tmp_path, capsys, fz().replace("a = triangle(0, 0.5, 1)", term, 1))
    assert position(line, f"uucv: {tmp_path / 'r.fz'}:") == (4, column)
    assert f"term 'a' of 'x': {message}" in line


def test_gaussians_at_the_sigma_bounds_evaluate_finite():
    text = fz().replace("a = triangle(0, 0.5, 1)", f"a = gaussian(0.5, {MIN_SIGMA!r})\n"
                        f"    w = gaussian(0.5, {MAX_SIGMA!r})", 1)
    terms = {t.name: t for t in fuzzylang.loads(text).inputs[0].terms}
    x = np.array([0.0, 0.5, 1.0])
    narrow = membership("gaussian", x, terms["a"].params)
    wide = membership("gaussian", x, terms["w"].params)
    assert narrow.tolist() == [0.0, 1.0, 0.0] and wide.tolist() == [1.0, 1.0, 1.0]


@pytest.mark.parametrize("command", ["check", "eval", "convert"])
def test_a_rule_file_name_too_long_is_one_line(tmp_path, capsys, command):
    path = tmp_path / ("n" * 300 + ".fz")
    argv = ["fuzzy", command, str(path)] + ([str(tmp_path / "o.fll")] if command == "convert"
                                            else ["--set", "x=0"] if command == "eval" else [])
    code, out, err = run(capsys, *argv)
    assert (code, out) == (2, "")
    assert err == f"uucv: {path}: cannot read: File name too long\n"
