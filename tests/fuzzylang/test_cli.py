"""``uucv fuzzy`` check, eval, convert, surface and plot, run through uucv.cli.main."""

from __future__ import annotations

import io
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzylang
from fuzzylang import fll
from uucv.cli import main

REPO = Path(__file__).resolve().parents[2]
PAPER = REPO / "missions" / "rules" / "formation_heading.fz"

SMALL_FLL = """\
Engine: small
InputVariable: a
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
InputVariable: b
  range: 0 2
  term: some Ramp 0 2
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a is lo then y is lo
  rule: if a is hi then y is hi
"""


def run(capsys, *argv: str, stdin: str | None = None, monkeypatch=None):
    if stdin is not None:
        monkeypatch.setattr("sys.stdin", io.StringIO(stdin))
    code = main(["fuzzy", *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def small(tmp_path: Path) -> Path:
    path = tmp_path / "small.fll"
    path.write_text(SMALL_FLL)
    return path


def test_check_the_papers_rule_file_is_clean(capsys):
    code, out, err = run(capsys, "check", str(PAPER))
    assert code == 0, err
    assert "2 inputs, 1 outputs, 45 rules" in out
    assert "input  dY in [-1.2, 1.2] ft/ft: 9 terms" in out
    assert "input  RtY in [-1.35, 3] 1: 5 terms" in out
    assert "output dTheta in [-1, 1] pi/2 rad: 9 terms" in out
    assert out.rstrip().endswith("ok: no warnings") and "warning:" not in out


def test_check_reports_warnings_and_strict_fails(capsys, small):
    code, out, _ = run(capsys, "check", str(small))
    assert code == 0
    assert f"{small}:6:16: warning: input variable 'b' is used by no rule" in out
    assert out.rstrip().endswith("1 warning(s)")
    assert run(capsys, "check", "--strict", str(small))[0] == 1


def test_eval_one_point_with_set(capsys):
    # dY = 0.3 is fully PS and RtY = 1 fully Same, every other term is 0 there: one rule fires
    # (PS, Same -> NSH), so dTheta is the centroid of gaussian(-0.25, 0.1) on [-1, 1]: -0.25
    # (both cut tails lie 7.5 sigma out).
    code, out, err = run(capsys, "eval", str(PAPER), "--set", "dY=0.3", "--set", "RtY=1.0")
    assert code == 0, err
    header, row = out.strip().splitlines()
    assert header == "dY,RtY,dTheta"
    values = [float(v) for v in row.split(",")]
    assert values[:2] == [0.3, 1.0] and abs(values[2] + 0.25) < 1e-9


def test_eval_csv_from_stdin_any_column_order(capsys, monkeypatch, small):
    code, out, err = run(capsys, "eval", str(small), stdin="\ufeffb,a\n1,0.25\n0, 1\n\n2,nan\n",
                         monkeypatch=monkeypatch)
    assert code == 0, err
    lines = out.strip().splitlines()
    assert lines[0] == "a,b,y" and len(lines) == 4
    got = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    engine = fuzzylang.compile(fll.read(small))
    want = fuzzylang.infer(engine, np.array([[0.25, 1.0], [1.0, 0.0], [math.nan, 2.0]]))
    np.testing.assert_array_equal(got[:, :2], [[0.25, 1.0], [1.0, 0.0], [math.nan, 2.0]])
    np.testing.assert_allclose(got[:, 2], want[:, 0], rtol=0, atol=1e-15)
    assert math.isnan(got[2, 2])


@pytest.mark.parametrize(
    ("argv", "stdin", "expected"),
    [
        (["check", "{tmp}/missing.fz"], None, "uucv: {tmp}/missing.fz: no such file"),
        (["check", "{tmp}/rules.txt"], None, "uucv: {tmp}/rules.txt: unknown extension '.txt'"),
        (["eval", "{small}", "--set", "c=1", "--set", "a=0"], None,
         "uucv: {small}: --set c=1: unknown input variable 'c' (inputs: a, b)"),
        (["eval", "{small}", "--set", "a=zero", "--set", "b=1"], None,
         "uucv: {small}: --set a: expected a number, got 'zero'"),
        (["eval", "{small}", "--set", "a"], None, "uucv: {small}: --set a: expected NAME=VALUE"),
        (["eval", "{small}", "--set", "a=1"], None,
         "uucv: {small}: --set: missing input variable(s) b"),
        (["eval", "{small}"], "a,c\n1,2\n", "uucv: <stdin>: CSV header: unknown column(s) c"),
        (["eval", "{small}"], "a\n1\n", "uucv: <stdin>: CSV header: missing column(s) b"),
        (["eval", "{small}"], "", "uucv: <stdin>: empty CSV"),
        (["eval", "{small}"], "a,b\n1,x\n",
         "uucv: <stdin>: row 2, column 'b': expected a number, got 'x'"),
        (["eval", "{small}"], "a,b\n1\n", "uucv: <stdin>: row 2: expected 2 values, got 1"),
        (["convert", "{small}", "{tmp}/out.json"], None,
         "uucv: {tmp}/out.json: unknown extension '.json'"),
        (["surface", "{small}", "-o", "{tmp}/s.png", "--x", "q"], None,
         "uucv: {small}: unknown input variable 'q'"),
        (["surface", "{small}", "-o", "{tmp}/s.bmp"], None, "uucv: {tmp}/s.bmp: unknown image"),
        (["plot", "{bad_fz}", "-o", "{tmp}/t.png"], None, "uucv: {bad_fz}:"),
        (["convert", "{anyterm}", "{tmp}/a.fll"], None,
         "uucv: {tmp}/a.fll: cannot write FLL: 'any' (in variable 'b') is not a name FLL"),
        (["convert", "{small}", "{tmp}/no/dir.fll"], None,
         "uucv: {tmp}/no/dir.fll: cannot write: No such file or directory"),
        (["plot", "{small}", "-o", "{tmp}/no/dir.png"], None,
         "uucv: {tmp}/no/dir.png: cannot write: No such file or directory"),
        (["surface", "{one}", "-o", "{tmp}/s.png"], None,
         "uucv: {one}: a control surface needs two inputs, the system has 1"),
        (["surface", "{small}", "-o", "{tmp}/s.png", "--points", "1"], None,
         "uucv: {small}: --points must be between 2 and 1000, got 1"),
        (["check", "{bad_fll}"], None, "uucv: {bad_fll}:4:12: unknown term type 'Triangel'"),
    ],
)
def test_bad_input_is_one_clear_line_and_exit_2(capsys, monkeypatch, tmp_path, small, argv,
                                                 stdin, expected):
    bad_fz = tmp_path / "bad.fz"
    bad_fz.write_text(PAPER.read_text().replace("triangle(", "triangel(", 1))
    bad_fll = tmp_path / "bad.fll"
    bad_fll.write_text(SMALL_FLL.replace("lo Triangle", "lo Triangel", 1))
    (tmp_path / "rules.txt").write_text("x")
    one = tmp_path / "one.fll"
    one.write_text(SMALL_FLL.replace("InputVariable: b\n  range: 0 2\n  term: some Ramp 0 2\n",
                                     ""))
    anyterm = tmp_path / "anyterm.fll"  # fuzzylite reads a term named 'any', never uses it
    anyterm.write_text(SMALL_FLL.replace("term: some Ramp", "term: any Ramp"))
    names = {"tmp": str(tmp_path), "small": str(small), "bad_fz": str(bad_fz),
             "bad_fll": str(bad_fll), "one": str(one), "anyterm": str(anyterm)}
    argv = [a.format(**names) for a in argv]
    code, out, err = run(capsys, *argv, stdin=stdin if stdin is not None else "",
                         monkeypatch=monkeypatch)
    assert code == 2
    assert "Traceback" not in err and out == ""
    first = err.splitlines()[0]
    assert first.startswith(expected.format(**names)), first
    if argv[1].endswith(("bad.fz", "bad.fll")):  # rule files: the source line and a caret
        assert len(err.splitlines()) == 3 and err.splitlines()[2].strip() == "^"
    else:
        assert len(err.splitlines()) == 1


def test_unknown_subcommand_and_missing_argument_exit_2(capsys):
    assert main(["fuzzy", "nope"]) == 2
    assert main(["fuzzy", "check"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.startswith("uucv: ")


def test_convert_round_trips_both_ways(capsys, tmp_path):
    fll_path, fz_path = tmp_path / "paper.fll", tmp_path / "paper.fz"
    assert run(capsys, "convert", str(PAPER), str(fll_path))[0] == 0
    assert run(capsys, "convert", str(fll_path), str(fz_path))[0] == 0
    original = fuzzylang.load(PAPER)
    assert fll.read(fll_path) == original  # units travel in '# uucv:' comments, exact too
    assert fuzzylang.load(fz_path) == original
    assert "# uucv: exact" in fll_path.read_text()


def test_converted_fz_of_a_chained_engine_loads_and_lenient_reads_any_fz(capsys, tmp_path,
                                                                          small):
    chained = SMALL_FLL + "OutputVariable: z\n  range: 0 1\n  aggregation: Maximum\n" \
        "  defuzzifier: Centroid\n  term: t Triangle 0 1 1\nRuleBlock: more\n" \
        "  implication: Minimum\n  rule: if y is hi then z is t\n"
    small.write_text(chained)
    out_fz = tmp_path / "chained.fz"
    assert run(capsys, "convert", str(small), str(out_fz))[0] == 0
    assert run(capsys, "check", str(out_fz))[0] == 0  # the printer marks the file lenient
    hand_written = tmp_path / "hand.fz"
    hand_written.write_text("\n".join(line for line in out_fz.read_text().splitlines()
                                       if line.strip() != "lenient") + "\n")
    code, _, err = run(capsys, "check", str(hand_written))
    assert code == 2 and "is an output" in err
    assert run(capsys, "check", "--lenient", str(hand_written))[0] == 0


def test_surface_and_plot_write_images(capsys, tmp_path):
    surface, terms = tmp_path / "surface.png", tmp_path / "terms.png"
    assert run(capsys, "surface", str(PAPER), "-o", str(surface), "--points", "21")[0] == 0
    assert run(capsys, "plot", str(PAPER), "-o", str(terms))[0] == 0
    for path in (surface, terms):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 20_000


def test_surface_grid_is_the_engine_on_a_mesh():
    from fuzzylang import plotting

    system = fuzzylang.load(PAPER)
    engine = fuzzylang.compile(system)
    gx, gy, z = plotting.surface_grid(system, engine, ix=0, iy=1, k=0, fixed={}, points=5)
    np.testing.assert_array_equal(gx[0], np.linspace(-1.2, 1.2, 5))
    np.testing.assert_array_equal(gy[:, 0], np.linspace(-1.35, 3.0, 5))
    want = fuzzylang.infer(engine, np.column_stack([gx.ravel(), gy.ravel()]))[:, 0]
    np.testing.assert_array_equal(z.ravel(), want)
    # odd symmetry of Table 3.1: dTheta(-dY, Rt) = -dTheta(dY, Rt)
    np.testing.assert_allclose(z[:, ::-1], -z, atol=1e-12)


def test_terms_figure_labels_every_panel_with_units():
    from fuzzylang import plotting

    fig = plotting.terms_figure(fuzzylang.load(PAPER))
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_xlabel() for ax in visible] == ["dY [ft/ft]", "RtY [1]", "dTheta [pi/2 rad]"]
    assert all(ax.get_ylabel() == "membership degree" for ax in visible)
    assert [len(ax.get_lines()) for ax in visible] == [9, 5, 9]
    assert "formation_heading" in fig.get_suptitle()


def test_eval_rows_are_consecutive_steps_for_lock_previous(capsys, monkeypatch, small):
    # a = 0.5 fires both rules equally: y = 0.5; b is unused.  NaN input fires nothing, so
    # with lock-previous the row keeps the last valid output, as in fuzzylite's FLD tables.
    small.write_text(SMALL_FLL.replace("  defuzzifier: Centroid\n",
                                       "  defuzzifier: Centroid\n  lock-previous: true\n"))
    code, out, err = run(capsys, "eval", str(small), stdin="a,b\n0.5,0\nnan,0\n",
                         monkeypatch=monkeypatch)
    assert code == 0, err
    ys = [float(line.split(",")[2]) for line in out.strip().splitlines()[1:]]
    assert abs(ys[0] - 0.5) < 1e-12 and ys[1] == ys[0]


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs Linux's /dev/full")
@pytest.mark.parametrize("argv", [
    ["eval", str(PAPER), "--set", "dY=0.3", "--set", "RtY=1.0"],  # one row, flushed at the end
    ["eval", str(PAPER)],  # thousands of rows from stdin: the error comes mid-output
    ["check", str(PAPER)],
])
def test_a_full_disk_under_stdout_is_one_line_naming_stdout(argv):
    rows = "dY,RtY\n" + "0.25,1.0\n" * 5000
    with open("/dev/full", "w") as full:
        done = subprocess.run([sys.executable, "-m", "uucv", "fuzzy", *argv], input=rows,
                              stdout=full, stderr=subprocess.PIPE, text=True, timeout=120,
                              cwd=REPO, env=os.environ | {"PYTHONPATH": str(REPO)})
    assert done.returncode == 2
    assert done.stderr.splitlines() == ["uucv: stdout: cannot write: No space left on device"]
