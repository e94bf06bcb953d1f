"""``uucv sweep --batch``: runs stepped as one batch over the vehicle axis give every run the
row it has alone (single- and multi-group missions); incompatible runs and failed batches
fall back to one at a time."""

from __future__ import annotations

import csv
from pathlib import Path

from uucv import sweep

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "missions" / "paper.yaml")
DURATION_S = 4.0
TWO_GROUPS = (("formation.groups", {"count": 2, "pitch_y_ft": 120.0}),
              ("formation.start.y_ft", 80.0))


def rows_of(out: Path) -> list[dict]:
    with open(out / sweep.RESULTS_FILE, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_batched_rows_equal_rows_alone(tmp_path):
    specs = ([sweep.SweepPoint(s) for s in (1, 2, 3)]
             + [sweep.SweepPoint(s, TWO_GROUPS) for s in (4, 5)])
    alone = [sweep.run_one(PAPER, s, DURATION_S) for s in specs]
    calls = []
    real = sweep.run_together

    def spy(missions):
        calls.append(len(missions))
        return real(missions)

    sweep.run_together = spy
    try:
        together = sweep.run_specs(PAPER, specs, DURATION_S)
    finally:
        sweep.run_together = real
    assert sorted(calls) == [2, 3]  # the paper runs in one batch, the two-group runs in another
    assert together == alone
    assert all(r["status"] == "ok" for r in together)
    assert together[3]["n_groups"] == 2
    # through the sweep and its results file, as with one run at a time
    (tmp_path / "b").mkdir()
    (tmp_path / "s").mkdir()
    sweep.run_sweep(PAPER, specs, tmp_path / "b", executor=sweep.SerialExecutor(batch=4),
                    duration_s=DURATION_S)
    sweep.run_sweep(PAPER, specs, tmp_path / "s", executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S)
    assert (tmp_path / "b" / sweep.RESULTS_FILE).read_bytes() == (
        tmp_path / "s" / sweep.RESULTS_FILE).read_bytes()


def test_runs_that_differ_beyond_their_seeds_are_not_batched():
    specs = [sweep.SweepPoint(1), sweep.SweepPoint(2), sweep.SweepPoint(3, (("dt_s", 0.02),)),
             sweep.SweepPoint(4, (("field.size_ft", [500.0, 320.0]),))]
    missions = [sweep.mission_of(PAPER, s, DURATION_S) for s in specs]
    assert sweep.compatible_groups(missions) == [[0, 1], [2], [3]]


def test_a_failing_batch_falls_back_to_one_run_at_a_time():
    specs = [sweep.SweepPoint(1), sweep.SweepPoint(2),
             sweep.SweepPoint(3, (("formation.count", 0),))]
    real = sweep.run_together

    def broken(missions):
        raise RuntimeError("boom")

    sweep.run_together = broken
    try:
        rows = sweep.run_specs(PAPER, specs, 2.0)
    finally:
        sweep.run_together = real
    assert [r["status"] for r in rows] == ["ok", "ok", "failed"]
    assert "formation.count" in rows[2]["error"]
    assert rows[0] == sweep.run_one(PAPER, specs[0], 2.0)
