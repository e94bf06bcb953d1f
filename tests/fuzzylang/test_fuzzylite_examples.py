"""pyfuzzylite's 61 example engines: our outputs reproduce every row of their ``.fld`` tables.

The examples (GPL) are never copied here: they are read at run time from the reference
environment's site-packages (see tests/reference/README.md).  Each ``.fll`` goes through
``fuzzylang.fll.read -> engine.compile -> infer`` (``infer_stream`` for engines with
``lock-previous``, whose tables are one row after the other) and must match fuzzylite's table
to ``ATOL``, NaN matching NaN.  Known gaps, if any, are listed in docs/fuzzylite-interop.md.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzylang import fll
from fuzzylang.engine import compile, infer, infer_stream

pytestmark = pytest.mark.reference

EXPECTED_EXAMPLES = 61
ATOL = 1e-6
#: Tables that pyfuzzylite 8.0.6 itself does not reproduce, with the gap it has to them (see
#: docs/fuzzylite-interop.md); we must match the live reference engine on them to ATOL.
TABLE_GAPS = {"terms/discrete": 1e-4}


def _id(path: Path) -> str:
    return "/".join(path.with_suffix("").parts[-2:])


def test_all_examples_are_found(fuzzylite_ref):
    files = sorted(fuzzylite_ref.examples_dir().rglob("*.fll"))
    assert len(files) == EXPECTED_EXAMPLES
    assert all(f.with_suffix(".fld").is_file() for f in files)


def evaluate_example(path: Path, fuzzylite_ref) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(ours[N, n_out], fuzzylite's[N, n_out], output names) on the example's table."""
    system = fll.read(path)
    names, table = fuzzylite_ref.read_fld(path.with_suffix(".fld"))
    assert names == [*system.input_names, *system.output_names]
    x, expected = table[:, :len(system.inputs)], table[:, len(system.inputs):]
    engine = compile(system)
    stateful = any(v.lock_previous for v in system.outputs)
    ours = infer_stream(engine, x) if stateful else infer(engine, x)
    return ours, expected, list(system.output_names)


def _same(a: np.ndarray, b: np.ndarray, atol: float) -> np.ndarray:
    return np.isclose(a, b, rtol=0.0, atol=atol) | (np.isnan(a) & np.isnan(b))


def test_example_matches_its_fld_table(fll_example: Path, fuzzylite_ref):
    """``fll_example`` is parametrized over the examples by conftest.pytest_generate_tests."""
    path = fll_example
    ours, expected, names = evaluate_example(path, fuzzylite_ref)
    same = _same(ours, expected, TABLE_GAPS.get(_id(path), ATOL))
    if not same.all():
        rows, cols = np.nonzero(~same)
        i, k = rows[0], cols[0]
        worst = np.nanmax(np.abs(ours - expected))
        pytest.fail(f"{_id(path)}: {len(rows)} of {same.size} values differ (max |diff| "
                    f"{worst:.3g}); first at row {i + 2}, output {names[k]}: ours "
                    f"{ours[i, k]!r}, fuzzylite {expected[i, k]!r}")


def test_examples_match_live_pyfuzzylite(fuzzylite_ref):
    """Every example on its table's inputs, against pyfuzzylite 8.0.6 itself (one call)."""
    files = sorted(fuzzylite_ref.examples_dir().rglob("*.fll"))
    jobs, ours = [], []
    for path in files:
        system = fll.read(path)
        _, table = fuzzylite_ref.read_fld(path.with_suffix(".fld"))
        x = table[:, :len(system.inputs)]
        stateful = any(v.lock_previous for v in system.outputs)
        ours.append((infer_stream if stateful else infer)(compile(system), x))
        jobs.append((path.read_text(), x))
    live = fuzzylite_ref.evaluate(jobs)
    bad = [_id(p) for p, a, b in zip(files, ours, live, strict=True)
           if isinstance(b, str) or not _same(a, b, ATOL).all()]
    assert not bad


@pytest.mark.parametrize("example", sorted(TABLE_GAPS))
def test_table_gaps_are_the_tables_own(example, fuzzylite_ref):
    """Where we miss a table, pyfuzzylite misses it by as much: the table is off, not us."""
    path = fuzzylite_ref.examples_dir() / f"{example}.fll"
    ours, expected, _ = evaluate_example(path, fuzzylite_ref)
    n_in = len(fll.read(path).inputs)
    x = fuzzylite_ref.read_fld(path.with_suffix(".fld"))[1][:, :n_in]
    live = fuzzylite_ref.evaluate([(path.read_text(), x)])[0]
    assert _same(ours, live, ATOL).all()
    gap = np.nanmax(np.abs(live - expected))
    assert ATOL < gap < TABLE_GAPS[example]
