"""The paper's heading system (missions/rules/formation_heading.fz) against docs/paper.md."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzylang

ROOT = Path(__file__).resolve().parents[2]
RULE_FILE = ROOT / "missions" / "rules" / "formation_heading.fz"
PAPER_DOC = ROOT / "docs" / "paper.md"

DY_TERMS = ("NVL", "NL", "NM", "NS", "ZR", "PS", "PM", "PL", "PVL")
RT_TERMS = ("VInc", "Inc", "Same", "Dec", "VDec")
OUT_TERMS = ("NVLH", "NLH", "NMH", "NSH", "ZrH", "PSH", "PMH", "PLH", "PVLH")

# The corrected Table 3.1 (docs/paper.md#table-31-corrected), typed in by hand:
# rows dY, columns RtY.
TABLE_3_1 = {
    "NVL": ("ZrH", "PVLH", "PVLH", "PLH", "PMH"),
    "NL": ("ZrH", "PVLH", "PLH", "PMH", "PSH"),
    "NM": ("ZrH", "PLH", "PMH", "PSH", "ZrH"),
    "NS": ("ZrH", "PMH", "PSH", "ZrH", "ZrH"),
    "ZR": ("ZrH", "ZrH", "ZrH", "ZrH", "ZrH"),
    "PS": ("ZrH", "NMH", "NSH", "ZrH", "ZrH"),
    "PM": ("ZrH", "NLH", "NMH", "NSH", "ZrH"),
    "PL": ("ZrH", "NVLH", "NLH", "NMH", "NSH"),
    "PVL": ("ZrH", "NVLH", "NVLH", "NLH", "NMH"),
}


@pytest.fixture(scope="module")
def system() -> fuzzylang.System:
    return fuzzylang.load(RULE_FILE)


def _mirror(term: str) -> str:
    """The odd-symmetric partner of a term name: NVL <-> PVL, NSH <-> PSH, ZR and ZrH fixed."""
    if term[0] == "N":
        return "P" + term[1:]
    if term[0] == "P":
        return "N" + term[1:]
    return term


def _table(system) -> dict[tuple[str, str], str]:
    table = {}
    for rule in system.rules:
        a = rule.antecedent
        assert isinstance(a, fuzzylang.Connective) and a.op == "and"
        assert (a.left.variable, a.right.variable) == ("dY", "RtY")
        assert not a.left.hedges and not a.right.hedges and rule.weight == 1.0
        (c,) = rule.consequents
        assert c.variable == "dTheta" and not c.hedges
        assert (a.left.term, a.right.term) not in table
        table[a.left.term, a.right.term] = c.term
    return table


def test_system_kind_and_operators(system):
    assert system.kind == "mamdani"
    (block,) = system.blocks
    assert (block.conjunction, block.disjunction, block.implication) == ("min", "max", "min")
    assert block.activation == "general"
    (out,) = system.outputs
    assert (out.aggregation, out.defuzzifier) == ("max", "centroid")


def test_variables_ranges_and_terms(system):
    assert system.input_names == ("dY", "RtY")
    assert system.output_names == ("dTheta",)
    dy, rt = system.inputs
    (out,) = system.outputs
    assert (dy.lo, dy.hi) == (-1.2, 1.2)
    assert (rt.lo, rt.hi) == (-1.35, 3.0)
    assert (out.lo, out.hi) == (-1.0, 1.0)
    assert tuple(t.name for t in dy.terms) == DY_TERMS
    assert tuple(t.name for t in rt.terms) == RT_TERMS
    assert tuple(t.name for t in out.terms) == OUT_TERMS


def test_dy_terms_peak_every_0_3_with_feet_at_neighbours(system):
    dy = system.inputs[0]
    peaks = [-1.2 + 0.3 * i for i in range(9)]
    for i, term in enumerate(dy.terms[1:-1], start=1):
        assert term.shape == "triangle"
        np.testing.assert_allclose(term.params, (peaks[i - 1], peaks[i], peaks[i + 1]), atol=1e-12)
    nvl, pvl = dy.terms[0], dy.terms[-1]
    assert nvl.shape == pvl.shape == "trapezoid"
    np.testing.assert_allclose(nvl.params, (-1.2, -1.2, -1.2, -0.9), atol=1e-12)
    np.testing.assert_allclose(pvl.params, (0.9, 1.2, 1.2, 1.2), atol=1e-12)


def test_output_terms_are_gaussians_every_quarter(system):
    out = system.outputs[0]
    for i, term in enumerate(out.terms):
        assert term.shape == "gaussian"
        np.testing.assert_allclose(term.params, (-1.0 + 0.25 * i, 0.1), atol=1e-12)


def test_rule_table_is_the_corrected_table_3_1(system):
    table = _table(system)
    assert len(system.rules) == 45
    expected = {(r, c): TABLE_3_1[r][j] for r in DY_TERMS for j, c in enumerate(RT_TERMS)}
    assert table == expected


def test_rule_table_is_odd_symmetric(system):
    table = _table(system)
    for (row, col), out in table.items():
        assert table[_mirror(row), col] == _mirror(out)


def _markdown_cells(line: str) -> list[str]:
    """The cells of one markdown table row, stripped of spaces and backticks."""
    return [c.strip().strip("`").strip() for c in line.strip().strip("|").split("|")]


def _paper_doc_table(text: str) -> tuple[tuple[str, ...], dict[str, tuple[str, ...]]]:
    """(column names, {row name: cells}) of the one table headed ``dY \\ RtY`` in ``text``."""
    lines = text.splitlines()
    starts = [i for i, line in enumerate(lines)
              if line.lstrip().startswith("|") and _markdown_cells(line)[0] == "dY \\ RtY"]
    if len(starts) != 1:
        raise ValueError(f"expected one 'dY \\ RtY' table, found {len(starts)}")
    header = _markdown_cells(lines[starts[0]])
    separator = lines[starts[0] + 1] if starts[0] + 1 < len(lines) else ""
    if "-" not in separator or not set(separator.strip()) <= set("|-: "):
        raise ValueError(f"no separator row below the header, got {separator!r}")
    rows: dict[str, tuple[str, ...]] = {}
    for line in lines[starts[0] + 2:]:
        if not line.lstrip().startswith("|"):
            break
        cells = _markdown_cells(line)
        if len(cells) != len(header) or cells[0] in rows:
            raise ValueError(f"row {line!r}: {len(cells)} cells for {len(header)} columns, "
                             f"or a repeated row name")
        rows[cells[0]] = tuple(cells[1:])
    return tuple(header[1:]), rows


def test_paper_doc_table_parser_reads_a_small_table():
    text = ("intro\n\n| dY \\ RtY | A | B |\n|---|:-:|---|\n| r1 | `x` | y |\n| r2 | z | w |\n"
            "\nafter\n")
    assert _paper_doc_table(text) == (("A", "B"), {"r1": ("x", "y"), "r2": ("z", "w")})
    with pytest.raises(ValueError, match="found 2"):
        _paper_doc_table(text + text)
    with pytest.raises(ValueError, match="cells"):
        _paper_doc_table(text.replace("| r2 | z | w |", "| r2 | z |"))


def test_rule_file_matches_the_table_in_docs_paper_md(system):
    """The rule file, the hand-typed table and docs/paper.md's corrected Table 3.1 agree."""
    columns, rows = _paper_doc_table(PAPER_DOC.read_text(encoding="utf-8"))
    assert columns == RT_TERMS
    assert tuple(rows) == DY_TERMS
    assert rows == TABLE_3_1
    documented = {(r, c): rows[r][j] for r in DY_TERMS for j, c in enumerate(RT_TERMS)}
    assert _table(system) == documented


def _trapezoid(x, a, b, c, d):
    """Trapezoid membership written out from its definition (a triangle when b == c)."""
    rise = np.where(b > a, (x - a) / max(b - a, 1e-300), 1.0)
    fall = np.where(d > c, (d - x) / max(d - c, 1e-300), 1.0)
    inside = (x >= a) & (x <= d)
    return np.where(inside, np.clip(np.minimum(rise, fall), 0.0, 1.0), 0.0)


def _membership(term, x):
    p = term.params
    if term.shape == "triangle":
        return _trapezoid(x, p[0], p[1], p[1], p[2])
    assert term.shape == "trapezoid"
    return _trapezoid(x, *p)


def test_every_point_of_the_input_square_fires_a_rule(system):
    dy, rt = system.inputs
    x = np.linspace(dy.lo, dy.hi, 481)
    r = np.linspace(rt.lo, rt.hi, 871)
    mu_x = {t.name: _membership(t, x) for t in dy.terms}
    mu_r = {t.name: _membership(t, r) for t in rt.terms}
    strongest = np.zeros((x.size, r.size))
    for (row, col) in _table(system):
        strongest = np.maximum(strongest, np.minimum.outer(mu_x[row], mu_r[col]))
    assert strongest.min() > 0.0
    assert mu_x["NVL"][0] == 1.0 and mu_x["PVL"][-1] == 1.0
    assert mu_r["VInc"][0] == 1.0 and mu_r["VDec"][-1] == 1.0


def test_inputs_are_clipped_into_their_range(system):
    assert all(v.lock_range for v in system.inputs)


def test_units_and_descriptions(system):
    dy, rt = system.inputs
    assert dy.unit == "ft/ft" and rt.unit == "1" and system.outputs[0].unit == "pi/2 rad"
    assert all(v.description for v in system.inputs + system.outputs)


def test_inferred_heading_is_an_odd_function_of_dy(system):
    engine = fuzzylang.compile(system)
    assert engine.input_names == ("dY", "RtY")
    dy = np.linspace(-1.2, 1.2, 25)
    rt = np.linspace(-1.35, 3.0, 30)
    grid = np.array([(a, b) for a in dy for b in rt])
    mirrored = grid * np.array([-1.0, 1.0])
    out = fuzzylang.infer(engine, grid)[:, 0]
    out_m = fuzzylang.infer(engine, mirrored)[:, 0]
    np.testing.assert_allclose(out_m, -out, atol=1e-9)
    zero = fuzzylang.infer(engine, np.column_stack([np.zeros_like(rt), rt]))[:, 0]
    np.testing.assert_allclose(zero, 0.0, atol=1e-9)
    # A follower that is too close (dY > 0) and whose error stays the same turns away (< 0).
    assert fuzzylang.infer_one(engine, np.array([0.6, 1.0]))[0] < -0.2
