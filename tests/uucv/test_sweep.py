"""``uucv sweep``: seeds and overrides, one row per run equal to the run alone, failures as rows,
reruns that skip finished runs, interruption, and the same rows on a dask LocalCluster."""

from __future__ import annotations

import csv
import errno
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fuzzylang import FuzzyError
from uucv import cli, engine, sweep
from uucv.mission import load_mission
from uucv_common.files import default_mode

ROOT = Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "missions" / "paper.yaml")
DURATION_S = 3.0


def _rows(out: Path) -> list[dict]:
    with open(out / sweep.RESULTS_FILE, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _alone(seed: int, overrides=()) -> dict:
    """The row of one run made directly with uucv.engine.run, as results.csv spells it."""
    spec = sweep.SweepPoint(seed, tuple(overrides))
    mission = sweep.mission_of(PAPER, spec, DURATION_S)
    result = engine.run(mission)
    row = {"mission_file": PAPER, "mission_digest": sweep.mission_digest(mission), "seed": seed,
           "overrides": spec.overrides_text, "status": "ok", "error": ""} | sweep.flatten_summary(
               result.summary)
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


@pytest.mark.parametrize("batch", [1, 2])
def test_ctrl_c_inside_a_run_stops_the_sweep_and_leaves_no_row_for_it(tmp_path, monkeypatch,
                                                                       batch):
    real = engine.run_period

    def ctrl_c_in_seed_2(state, ctx, *args):  # Ctrl-C halfway through seed 2's run
        seeds = {ctx.mission.seed} if batch == 1 else {2}
        if 2 in seeds and state.k >= 100:
            raise KeyboardInterrupt
        return real(state, ctx, *args)

    monkeypatch.setattr(engine, "run_period", ctrl_c_in_seed_2)
    specs = [sweep.SweepPoint(s) for s in (1, 2, 3, 4)]
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(batch),
                        duration_s=DURATION_S)
    rows = _rows(tmp_path) if (tmp_path / sweep.RESULTS_FILE).exists() else []
    assert [r["seed"] for r in rows] == (["1"] if batch == 1 else [])  # seed 2 has no row
    assert all(r["interrupted"] == "False" for r in rows)
    # The run cut short is not taken for finished: the rerun makes it (and the rest).
    monkeypatch.setattr(engine, "run_period", real)
    sweep.run_sweep(PAPER, specs, tmp_path, executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S)
    assert _rows(tmp_path) == [_alone(s) for s in (1, 2, 3, 4)]


def _spy_runs(monkeypatch) -> list[int]:
    """The seeds run_one is called for from now on (it still runs them)."""
    calls: list[int] = []
    real = sweep.run_one

    def spy(path, spec, duration):
        calls.append(spec.seed)
        return real(path, spec, duration)

    monkeypatch.setattr(sweep, "run_one", spy)
    return calls


def test_a_rerun_reuses_only_the_same_run(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "out"
    out.mkdir()
    calls = _spy_runs(monkeypatch)
    serial = sweep.SerialExecutor()
    sweep.run_sweep("missions/paper.yaml", [sweep.SweepPoint(1)], out, executor=serial,
                    duration_s=1.0)
    assert calls == [1]
    # The same mission file spelled another way is the same run.
    for spelling in ("./missions/paper.yaml", PAPER, "missions/../missions/paper.yaml"):
        sweep.run_sweep(spelling, [sweep.SweepPoint(1)], out, executor=serial, duration_s=1.0)
    assert calls == [1] and len(_rows(out)) == 1
    # Another --duration is another run; the 1 s row is kept, not taken for the 2 s one.
    sweep.run_sweep(PAPER, [sweep.SweepPoint(1)], out, executor=serial, duration_s=2.0)
    assert calls == [1, 1]
    assert sorted(r["duration_s"] for r in _rows(out)) == ["1.0", "2.0"]
    # --duration equal to the mission's own duration_s is the mission's run.
    own = load_mission(PAPER).duration_s
    assert sweep.spec_keys(PAPER, [sweep.SweepPoint(1)], own) == sweep.spec_keys(
        PAPER, [sweep.SweepPoint(1)])


def test_a_rerun_after_editing_the_mission_or_its_rule_file_runs_again(tmp_path, monkeypatch):
    missions = tmp_path / "missions"
    shutil.copytree(ROOT / "missions", missions, ignore=shutil.ignore_patterns("swarm-*"))
    mission = missions / "paper.yaml"
    out = tmp_path / "out"
    out.mkdir()
    calls = _spy_runs(monkeypatch)
    serial = sweep.SerialExecutor()

    def again() -> None:
        sweep.run_sweep(str(mission), [sweep.SweepPoint(1)], out, executor=serial,
                        duration_s=1.0)

    again()
    again()
    assert calls == [1]
    text = mission.read_text(encoding="utf-8")
    assert "desired_spacing_ft: 27.0" in text
    mission.write_text(text.replace("desired_spacing_ft: 27.0", "desired_spacing_ft: 29.0"),
                       encoding="utf-8")
    again()
    assert calls == [1, 1]
    rules = load_mission(mission).formation.rules
    rules.write_text(rules.read_text(encoding="utf-8") + "\n", encoding="utf-8")
    again()
    assert calls == [1, 1, 1] and len(_rows(out)) == 3  # every earlier row kept


def test_results_from_before_the_digest_column_are_read_and_kept(tmp_path):
    old = "mission_file,seed,overrides,status,error,duration_s\nm.yaml,1,{},ok,,3.0\n"
    (tmp_path / sweep.RESULTS_FILE).write_text(old, encoding="utf-8")
    sweep.run_sweep(PAPER, [sweep.SweepPoint(1)], tmp_path, executor=sweep.SerialExecutor(),
                    duration_s=DURATION_S)
    rows = {r["mission_file"]: r for r in _rows(tmp_path)}
    assert sorted(rows) == sorted(["m.yaml", PAPER])
    assert rows[PAPER] == _alone(1) and rows["m.yaml"]["duration_s"] == "3.0"


# --- real signals to a real sweep process ------------------------------------------------------


def _sweep_process(out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "uucv", "sweep", PAPER, "--out", str(out), "--duration", "60",
         "--no-figure", "--batch", "1", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _children(pid: int) -> set[int]:
    """The processes whose parent is ``pid`` (from /proc/*/stat)."""
    found = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rpartition(")")[2].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.add(int(stat.parent.name))
    return found


def _running(pid: int) -> bool:
    """The process exists and is not a zombie."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_mid_run_stops_the_sweep_and_the_cut_run_has_no_row(tmp_path, sig, code):
    out = tmp_path / "out"
    proc = _sweep_process(out, "--seeds", "1-2")
    try:
        first = proc.stderr.readline()  # progress(0, 2, 0): the first run is starting
        assert "0/2 runs" in first, first
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == code, err
    assert "Traceback" not in err and "the run cut short has no row" in err
    rows = _rows(out) if (out / sweep.RESULTS_FILE).exists() else []
    assert all(r["interrupted"] == "False" and r["duration_s"] == "60.0" for r in rows)
    assert len(rows) < 2


def test_sigterm_stops_the_pool_workers_of_jobs_2(tmp_path):
    out = tmp_path / "out"
    proc = _sweep_process(out, "--seeds", "1-4", "--jobs", "2")
    seen: set[int] = set()
    try:
        assert "0/4 runs" in proc.stderr.readline()
        for _ in range(600):  # up to 60 s for the pool to start both workers
            seen |= _children(proc.pid)
            if len(seen) >= 2 or proc.poll() is not None:
                break
            time.sleep(0.1)
        assert len(seen) >= 2, seen
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
        for _ in range(300):  # up to 30 s for the workers to be gone
            if not any(_running(pid) for pid in seen):
                break
            time.sleep(0.1)
        left = sorted(pid for pid in seen if _running(pid))
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pid in seen:  # the workers this test started, should any have outlived the sweep
            if _running(pid):
                os.kill(pid, signal.SIGKILL)
    assert left == [], f"workers still running after the sweep ended: {left}"
    assert proc.returncode == 143, err
    assert "Traceback" not in err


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
    # The permissions a plain write gives (not the 0600 of a private temporary file).
    assert (out / "summary.png").stat().st_mode & 0o777 == default_mode()
    assert (out / "summary.png").stat().st_mode & 0o777 == (
        (out / "results.csv").stat().st_mode & 0o777)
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


# --- the output folder (uucv.record.folder) ------------------------------------------------


def test_cli_never_replaces_a_summary_png_no_uucv_run_wrote(tmp_path, capsys):
    (tmp_path / "summary.png").write_bytes(b"the user's figure")
    code = cli.main(["sweep", PAPER, "--seeds", "1", "--duration", str(DURATION_S), "--out",
                     str(tmp_path), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "summary.png exists and no uucv run wrote it" in err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.png"]
    assert (tmp_path / "summary.png").read_bytes() == b"the user's figure"


def test_cli_removes_the_earlier_sweeps_figure_it_does_not_write_again(tmp_path, capsys):
    argv = ["sweep", PAPER, "--seeds", "1", "--duration", str(DURATION_S), "--out",
            str(tmp_path), "--quiet"]
    assert cli.main(argv) == 0 and (tmp_path / "summary.png").exists()
    capsys.readouterr()
    assert cli.main([*argv, "--no-figure"]) == 0
    err = capsys.readouterr().err
    assert f"uucv: removed {tmp_path / 'summary.png'}: from an earlier uucv run" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == [".uucv-outputs.json", "results.csv"]


def test_cli_full_disk_for_the_figure_is_one_line_and_leaves_no_partial_file(tmp_path,
                                                                            monkeypatch, capsys):
    from matplotlib.figure import Figure

    def savefig(self, fh, **kwargs):
        fh.write(b"\x89PNG\r\n\x1a\n half an image")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", savefig)
    out = tmp_path / "sw"
    argv = ["sweep", PAPER, "--seeds", "1", "--duration", "1", "--out", str(out), "--quiet"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"uucv: sweep: {out / 'summary.png'}: cannot write the figure: No space "
                   f"left on device (the results are in {out / sweep.RESULTS_FILE})"]
    assert sorted(p.name for p in out.iterdir()) == [".uucv-outputs.json", sweep.RESULTS_FILE]
    assert [r["status"] for r in _rows(out)] == ["ok"]


def test_cli_full_disk_for_results_csv_names_it_and_keeps_the_earlier_file(tmp_path,
                                                                          monkeypatch, capsys):
    out = tmp_path / "sw"
    argv = ["sweep", PAPER, "--seeds", "1", "--duration", "1", "--out", str(out), "--quiet",
            "--no-figure"]
    assert cli.main(argv) == 0
    before = (out / sweep.RESULTS_FILE).read_bytes()
    real = csv.DictWriter.writerows

    def writerows(self, rows):
        real(self, rows[:1])
        self.writer.writerow(["a partial row"])
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(csv.DictWriter, "writerows", writerows)
    capsys.readouterr()
    assert cli.main([*argv[:3], "1-2", *argv[4:]]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"uucv: {out / sweep.RESULTS_FILE}: cannot write the results: No space "
                   "left on device"]
    assert (out / sweep.RESULTS_FILE).read_bytes() == before
    assert sorted(p.name for p in out.iterdir()) == [".uucv-outputs.json", sweep.RESULTS_FILE]


def test_an_out_folder_name_too_long_is_one_line_naming_out(tmp_path, capsys):
    out = tmp_path / ("x" * 300)
    code = cli.main(["sweep", PAPER, "--seeds", "1", "--duration", str(DURATION_S), "--out",
                     str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, err
    assert err[0].startswith("uucv: --out: cannot use ") and "too long" in err[0]
