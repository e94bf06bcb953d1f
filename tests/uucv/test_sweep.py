"""``uucv sweep``: seeds and overrides, one row per run equal to the run alone, failures as rows,
reruns that skip finished runs, interruption, and the same rows on a dask LocalCluster."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from fuzzylang import FuzzyError
from uucv import cli, engine, sweep
from uucv.mission import load_mission

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "missions" / "paper.yaml")
DURATION_S = 3.0


def _rows(out: Path) -> list[dict]:
    with open(out / sweep.RESULTS_FILE, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _alone(seed: int, overrides=()) -> dict:
    """The row of one run made directly with uucv.engine.run, as results.csv spells it."""
    spec = sweep.SweepPoint(seed, tuple(overrides))
    result = engine.run(sweep.mission_of(PAPER, spec, DURATION_S))
    row = {"mission_file": PAPER, "seed": seed, "overrides": spec.overrides_text,
           "status": "ok", "error": ""} | sweep.flatten_summary(result.summary)
    return {k: str(v) for k, v in row.items()}


# --- parsing --------------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "seeds"), [
    ("7", [7]), ("1-4", [1, 2, 3, 4]), ("3, 1-2,3", [3, 1, 2]), ("0-0", [0])])
def test_seed_lists(text, seeds):
    assert sweep.parse_seeds(text) == seeds


@pytest.mark.parametrize(("text", "message"), [
    ("5-1", "range 5-1 is empty"), ("a-b", "expected N, A-B"), ("", "expected N, A-B"),
    ("-3", "expected N, A-B"), ("1-2000000000", "more than 1,000,000 runs")])
def test_bad_seed_lists(text, message):
    with pytest.raises(sweep.SweepError, match=message):
        sweep.parse_seeds(text)


def test_overrides_are_yaml_values_and_each_key_once():
    got = sweep.parse_overrides(["formation.v_nom_ft_s=1.2", "field.size_ft=[400, 300]",
                                 "formation.along_track_trim.enabled=true", "dt_s=1e-2"])
    assert dict(got) == {"formation.v_nom_ft_s": 1.2, "field.size_ft": [400, 300],
                         "formation.along_track_trim.enabled": True, "dt_s": 0.01}
    with pytest.raises(sweep.SweepError, match=r"--set formation.v_nom_ft_s: given twice"):
        sweep.parse_overrides(["formation.v_nom_ft_s=1", "formation.v_nom_ft_s=2"])
    for bad in ("novalue", "=3", "a..b=1", "x="):
        with pytest.raises(sweep.SweepError, match="--set"):
            sweep.parse_overrides([bad])
    with pytest.raises(sweep.SweepError, match="use --seeds"):
        sweep.parse_overrides(["seed=3"])


def test_overrides_reach_the_mission_and_unknown_keys_name_the_field():
    spec = sweep.SweepPoint(4, sweep.parse_overrides(["formation.desired_spacing_ft=30"]))
    mission = sweep.mission_of(PAPER, spec, DURATION_S)
    assert mission.formation.params.desired_spacing_ft == 30.0 and mission.seed == 4
    assert mission.field == load_mission(PAPER).with_overrides(seed=4).field
    bad = sweep.SweepPoint(1, sweep.parse_overrides(["formation.v_nomm_ft_s=1.2"]))
    with pytest.raises(Exception, match=r"paper.yaml: formation.v_nomm_ft_s"):
        sweep.mission_of(PAPER, bad)


def test_an_override_with_a_vehicle_index_reaches_that_vehicle():
    cautious = str(ROOT / "missions/rules/cautious.fz")
    spec = sweep.SweepPoint(1, sweep.parse_overrides([f"vehicles.3.rules={cautious}"]))
    mission = sweep.mission_of(PAPER, spec, DURATION_S)
    assert dict(mission.vehicle_rules) == {3: Path(cautious)}
    # an index the mission has not: the schema names it, as for the same key in the file
    bad = sweep.SweepPoint(1, sweep.parse_overrides([f"vehicles.7.rules={cautious}"]))
    with pytest.raises(Exception, match=r"paper.yaml: vehicles: expected vehicle indices 0..4, "
                                        r"got 7$"):
        sweep.mission_of(PAPER, bad)


@pytest.mark.parametrize(("part", "key"), [
    ("3", 3), ("0", 0), ("03", "03"), ("+3", "+3"), ("\u0663", "\u0663"), ("x3", "x3"),
    ("9" * 19, "9" * 19)])
def test_only_a_canonical_decimal_key_part_is_an_integer(part, key):
    doc = sweep.apply_overrides({"vehicles": {}}, [(f"vehicles.{part}.rules", "r.fz")], "m")
    assert doc == {"vehicles": {key: {"rules": "r.fz"}}}


def test_an_override_keeps_a_string_key_the_document_already_has():
    doc = sweep.apply_overrides({"a": {"3": {"b": 1}}}, [("a.3.b", 2)], "m")
    assert doc == {"a": {"3": {"b": 2}}}


# --- running ---------------------------------------------------------------------------------


def test_each_row_is_the_run_alone_and_a_rerun_skips_it(tmp_path, monkeypatch):
    specs = [sweep.SweepPoint(s) for s in (2, 1)]
    rows = sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(),
                           duration_s=DURATION_S)
    assert [r["seed"] for r in _rows(tmp_path)] == ["1", "2"]  # ordered by seed, not by finish
    assert _rows(tmp_path) == [_alone(1), _alone(2)]
    assert len(rows) == 2
    calls = []
    monkeypatch.setattr(sweep, "run_one", lambda *a: calls.append(a) or {})
    sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S)
    assert calls == [] and _rows(tmp_path) == [_alone(1), _alone(2)]


def test_a_rule_file_error_is_a_failed_row_of_one_line(monkeypatch):
    def broken(mission, **kw):  # as fuzzylang reports a bad rule file: position, line, caret
        raise FuzzyError("unknown term 'NX'", path="h.fz", line=3, column=9,
                         source_line="if dY is NX then dTheta is Z")

    monkeypatch.setattr(engine, "run", broken)
    row = sweep.run_one(PAPER, sweep.SweepPoint(1), DURATION_S)
    assert (row["status"], row["error"]) == ("failed", "h.fz:3:9: unknown term 'NX'")


def test_a_failed_run_is_a_row_and_the_sweep_goes_on(tmp_path, monkeypatch):
    real_run = engine.run

    def flaky(mission, **kw):
        if mission.seed == 2:
            raise FloatingPointError("non-finite force")
        return real_run(mission, **kw)

    monkeypatch.setattr(engine, "run", flaky)
    specs = [sweep.SweepPoint(s) for s in (1, 2, 3)]
    sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S)
    rows = _rows(tmp_path)
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    assert rows[1]["error"] == "FloatingPointError: non-finite force"
    # Rerun: failed runs are kept unless asked to retry; with --retry-failed seed 2 runs again.
    monkeypatch.setattr(engine, "run", real_run)
    sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S)
    assert _rows(tmp_path)[1]["status"] == "failed"
    sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S, retry_failed=True)
    assert _rows(tmp_path)[1] == _alone(2)


def test_interrupted_sweep_keeps_finished_rows(tmp_path, monkeypatch):
    real = sweep.run_one

    def interrupt_on_seed_3(path, spec, duration):
        if spec.seed == 3:
            raise KeyboardInterrupt
        return real(path, spec, duration)

    monkeypatch.setattr(sweep, "run_one", interrupt_on_seed_3)
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(PAPER, [sweep.SweepPoint(s) for s in (1, 2, 3, 4)], tmp_path,
                        executor=sweep.SerialExecutor(), duration_s=DURATION_S)
    assert [r["seed"] for r in _rows(tmp_path)] == ["1", "2"]
    assert not list(tmp_path.glob(".*.part"))  # no half-written results file left


def test_dask_local_cluster_gives_the_same_rows(tmp_path):
    distributed = pytest.importorskip("distributed")
    # In this process, over dask's inproc:// transport (no sockets).
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        executor = sweep.DaskExecutor("unused", client=client)
        sweep.run_sweep(PAPER, [sweep.SweepPoint(s) for s in (1, 2)], tmp_path,
                        executor=executor, duration_s=DURATION_S)
    assert _rows(tmp_path) == [_alone(1), _alone(2)]


def test_cli_scheduler_local_runs_on_worker_processes(tmp_path, capsys):
    pytest.importorskip("distributed")
    argv = ["sweep", PAPER, "--seeds", "1-2", "--duration", str(DURATION_S), "--out",
            str(tmp_path), "--quiet", "--no-figure", "--scheduler", "local"]
    assert cli.main(argv) == 0
    assert _rows(tmp_path) == [_alone(1), _alone(2)]


# --- the command line ------------------------------------------------------------------------


def test_cli_writes_results_and_figure_and_exit_codes(tmp_path, capsys):
    out = tmp_path / "sw"
    argv = ["sweep", PAPER, "--seeds", "1-2", "--duration", str(DURATION_S), "--out", str(out),
            "--quiet", "--set", "formation.desired_spacing_ft=28"]
    assert cli.main(argv) == 0
    rows = _rows(out)
    assert [r["overrides"] for r in rows] == ['{"formation.desired_spacing_ft":28}'] * 2
    assert rows[0] == _alone(1, [("formation.desired_spacing_ft", 28)])
    assert (out / "summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "2 of 2 runs ok" in capsys.readouterr().out


@pytest.mark.parametrize(("extra", "message"), [
    (["--seeds", "9-1"], "--seeds: range 9-1 is empty"),
    (["--seeds", "1", "--set", "a=1", "--set", "a=2"], "--set a: given twice"),
    (["--seeds", "1", "--set", "formation.v_nom_ft_s=-1"], "formation.v_nom_ft_s"),
    (["--seeds", "1", "--jobs", "0"], "--jobs: expected an integer >= 1"),
    (["--seeds", "1", "--batch", "0"], "--batch: expected an integer >= 1"),
])
def test_cli_bad_input_is_one_line_exit_2(tmp_path, capsys, extra, message):
    code = cli.main(["sweep", PAPER, "--out", str(tmp_path / "o"), "--quiet", *extra])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err and not (tmp_path / "o" / sweep.RESULTS_FILE).exists()


def test_cli_refuses_a_foreign_results_file(tmp_path, capsys):
    (tmp_path / sweep.RESULTS_FILE).write_text("a,b\n1,2\n", encoding="utf-8")
    code = cli.main(["sweep", PAPER, "--seeds", "1", "--out", str(tmp_path), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "not a uucv sweep results file" in err
    assert (tmp_path / sweep.RESULTS_FILE).read_text(encoding="utf-8") == "a,b\n1,2\n"
