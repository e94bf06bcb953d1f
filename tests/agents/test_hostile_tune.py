"""`uucv tune` output safety: the default goes to a results folder, the
shipped files only with --install, and a design that did not converge is not written as if
it had (exit 1, or --accept-unconverged writes it marked so).  The design itself is one tiny
real run shared by the module; the tests vary only what the command does with it."""

from __future__ import annotations

import dataclasses

import pytest
import yaml

from agents import tune as T
from agents import tune_cli
from agents.controller import ControllerConfig
from agents.tune_spec import TuneSpec
from uucv.cli import main


@pytest.fixture(scope="module")
def tiny_result():
    # the SQP delta design: it has per-point optimizer reports that can fail
    spec = TuneSpec(grid=(0.5, 1.5), maxiter=2, n_starts=1, verify_slopes_deg=(0.0,),
                      verify_scales=(1.0,), refine_rounds=0, deltas="sqp")
    return T.tune(spec)


def converged(result):
    ok = dataclasses.replace
    return ok(result, fixed_report=ok(result.fixed_report, success=True),
              reports=tuple(ok(p, success=True) for p in result.reports))


def unconverged(result):
    return dataclasses.replace(result, reports=(
        dataclasses.replace(result.reports[0], success=False),
        *(dataclasses.replace(p, success=True) for p in result.reports[1:])),
        fixed_report=dataclasses.replace(result.fixed_report, success=True))


@pytest.fixture
def with_result(monkeypatch):
    def use(result):
        monkeypatch.setattr(T, "tune", lambda spec, progress=None: result)
    return use


def tree(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


def test_default_output_is_a_results_folder(tmp_path, monkeypatch, with_result, tiny_result,
                                            capsys):
    monkeypatch.chdir(tmp_path)
    with_result(converged(tiny_result))
    assert main(["tune", "--quick"]) == 0
    assert tree(tmp_path) == ["results/tune/gains/paper.yaml",
                              "results/tune/rules/annfl_paper.fz"]
    doc = yaml.safe_load((tmp_path / "results/tune/gains/paper.yaml").read_text())
    assert doc["provenance"]["converged"] is True and "failed_points" not in doc["provenance"]
    ControllerConfig.from_files(tmp_path / "results/tune/gains/paper.yaml")


def test_install_replaces_the_checkouts_files_wherever_it_runs(tmp_path, monkeypatch,
                                                               with_result, tiny_result, capsys):
    checkout = tmp_path / "checkout" / "missions"
    (checkout / "gains").mkdir(parents=True)
    monkeypatch.setattr(tune_cli, "PROJECT_MISSIONS", checkout)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    with_result(converged(tiny_result))
    assert main(["tune", "--quick", "--install", "--accept-unconverged"]) == 0
    assert tree(elsewhere) == []  # no ./missions/gains/paper.yaml in the current folder
    assert tree(checkout) == ["gains/paper.yaml", "rules/annfl_paper.fz"]
    doc = yaml.safe_load((checkout / "gains/paper.yaml").read_text())
    assert doc["annfl"] == "../rules/annfl_paper.fz"


def test_install_outside_a_checkout_is_refused_before_the_design(tmp_path, monkeypatch,
                                                                 capsys):
    monkeypatch.setattr(tune_cli, "PROJECT_MISSIONS", tmp_path / "site-packages" / "missions")
    monkeypatch.setattr(T, "tune", lambda *a, **k: pytest.fail("the design ran"))
    monkeypatch.chdir(tmp_path)
    assert main(["tune", "--quick", "--install", "--accept-unconverged"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("uucv: tune: --install: no missions folder")
    assert tree(tmp_path) == []


@pytest.mark.parametrize("annfl", ["x.yaml", "sub/../x.yaml", "link.yaml"])
def test_one_file_for_gains_and_annfl_is_refused(tmp_path, monkeypatch, capsys, annfl):
    monkeypatch.setattr(T, "tune", lambda *a, **k: pytest.fail("the design ran"))
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    (tmp_path / "x.yaml").write_text("mine\n")
    (tmp_path / "link.yaml").symlink_to("x.yaml")
    assert main(["tune", "--quick", "--gains", "x.yaml", "--annfl", annfl]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("uucv: tune: --gains and --annfl: both name")
    assert (tmp_path / "x.yaml").read_text() == "mine\n"


@pytest.mark.parametrize("flag", ["--gains", "--annfl"])
def test_a_destination_name_too_long_is_refused_before_the_design(tmp_path, monkeypatch,
                                                                   capsys, flag):
    monkeypatch.setattr(T, "tune", lambda *a, **k: pytest.fail("the design ran"))
    name = str(tmp_path / ("x" * 300 + ".yaml"))
    assert main(["tune", "--quick", flag, name]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"uucv: tune: {flag}: cannot use "), err
    assert "too long" in err[0]


def test_install_takes_no_other_destination(tmp_path, capsys):
    assert main(["tune", "--quick", "--install", "--out-dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err == ("uucv: tune: --install replaces the shipped files; it takes no --out-dir, "
                   "--gains or --annfl\n")


def test_an_unconverged_design_is_not_written(tmp_path, with_result, tiny_result, capsys):
    with_result(unconverged(tiny_result))
    assert main(["tune", "--quick", "--out-dir", str(tmp_path)]) == 1
    out, err = capsys.readouterr()
    assert "1 of 2 grid points failed to converge" in out
    assert "uucv tune: 1 design point(s) did not converge; nothing written" in err
    assert tree(tmp_path) == []


def test_accepting_an_unconverged_design_marks_it(tmp_path, with_result, tiny_result, capsys):
    with_result(unconverged(tiny_result))
    assert main(["tune", "--quick", "--out-dir", str(tmp_path), "--accept-unconverged"]) == 0
    text = (tmp_path / "gains/paper.yaml").read_text()
    assert "NOT CONVERGED (written with --accept-unconverged)" in text.splitlines()[0]
    doc = yaml.safe_load(text)
    assert doc["provenance"]["converged"] is False
    assert doc["provenance"]["failed_points"] == [0.5]
    ControllerConfig.from_files(tmp_path / "gains/paper.yaml")


def test_the_written_files_are_deterministic(tmp_path, with_result, tiny_result, capsys):
    with_result(converged(tiny_result))
    texts = []
    for name in ("a", "b"):
        assert main(["tune", "--quick", "--out-dir", str(tmp_path / name)]) == 0
        texts.append([(tmp_path / name / f).read_bytes() for f in tree(tmp_path / name)])
    assert texts[0] == texts[1]


def test_a_write_error_is_one_line_and_leaves_nothing(tmp_path, with_result, tiny_result,
                                                      capsys):
    with_result(converged(tiny_result))
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["tune", "--quick", "--out-dir", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("uucv: uucv tune: cannot write ")
    assert tree(tmp_path) == ["file"]


def test_empty_out_dir_is_an_error_before_the_design(monkeypatch, capsys):
    monkeypatch.setattr(T, "tune", lambda *a, **k: pytest.fail("the design ran"))
    assert main(["tune", "--quick", "--out-dir", ""]) == 2
    assert capsys.readouterr().err == ("uucv: tune: argument --out-dir: empty folder name (use "
                                       "--out-dir . for the current folder)\n")


def test_dev_zero_as_the_spec_is_refused_after_a_bounded_read(capsys):
    assert main(["tune", "--quick", "--spec", "/dev/zero"]) == 2
    assert capsys.readouterr().err == ("uucv: /dev/zero: the tuning spec is larger than 16 MiB "
                                       "(is it a device or an endless stream?)\n")
