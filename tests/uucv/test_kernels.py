"""Kernel selection: the mission's ``kernel``, ``--kernel`` on sim and sweep, the
kernel in summary.json and in the run's description, the one-line error without numba, and
in-process threads that change nothing."""

from __future__ import annotations

import dataclasses
import importlib.util
import io
import json
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from agents import kernels
from uucv import cli, engine, sweep
from uucv.mission import load_mission
from uucv.sweep_cli import with_kernel
from uucv_common import numba_support
from uucv_common.errors import UucvError
from uucv_common.section import MissionError

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "missions" / "paper.yaml"
needs_numba = pytest.mark.skipif(importlib.util.find_spec("numba") is None,
                                 reason="numba (the fast extra) is not installed")


def paper_with(tmp_path: Path, line: str) -> Path:
    """paper.yaml with one more top-level line, in tmp_path (its files found from there)."""
    text = PAPER.read_text()
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz", "rules/formation_heading.fz"):
        text = text.replace(f": {rel}", f": {ROOT / 'missions' / rel}")
    path = tmp_path / "mission.yaml"
    path.write_text(text + f"\n{line}\n")
    return path


def test_the_mission_names_its_kernel(tmp_path):
    assert load_mission(PAPER).kernel == "numpy"
    assert load_mission(paper_with(tmp_path, "kernel: numba")).kernel == "numba"
    assert load_mission(PAPER).with_overrides(kernel="numba").kernel == "numba"
    bad = paper_with(tmp_path, "kernel: cuda")
    with pytest.raises(MissionError) as exc:
        load_mission(bad)
    assert str(exc.value) == f"{bad}: kernel: expected numpy or numba, got 'cuda'"
    with pytest.raises(MissionError, match="--kernel: expected numpy or numba"):
        load_mission(PAPER).with_overrides(kernel="fortran")


def test_kernels_give_the_step_functions():
    from agents.controller import control_step
    from world.dynamics import step

    assert kernels.step_functions("numpy") == (control_step, step)
    with pytest.raises(kernels.KernelError, match="expected one of numpy, numba"):
        kernels.step_functions("cuda")


def _without_numba(monkeypatch):
    from uucv_common import numba_support

    monkeypatch.setattr(numba_support, "numba", None)
    monkeypatch.setattr(numba_support, "IMPORT_ERROR", "No module named 'numba'")


def test_numba_missing_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys):
    _without_numba(monkeypatch)
    with pytest.raises(kernels.KernelError) as exc:
        kernels.check_kernel("numba")
    assert "\n" not in str(exc.value)
    assert str(exc.value).startswith("--kernel: numba: numba is not importable (No module")
    out = tmp_path / "out"
    assert cli.main(["sim", str(PAPER), "--out", str(out), "--kernel", "numba"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "numba is not importable" in err
    assert not out.exists()  # nothing started, nothing written
    # the mission's own setting is named as such
    mission = paper_with(tmp_path, "kernel: numba")
    assert cli.main(["sim", str(mission), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"uucv: {mission}: kernel: numba: numba is not importable")
    assert err.count("\n") == 1
    assert cli.main(["sweep", str(PAPER), "--seeds", "1", "--out", str(out),
                     "--kernel", "numba"]) == 2
    assert "numba is not importable" in capsys.readouterr().err


def test_the_layout_guard_names_the_kernel_file_the_constant_and_both_values():
    layout = types.ModuleType("layout")
    layout.WIDTH = 11
    numba_support.check_layout("kernel.py", {layout: {"WIDTH": 11}})
    with pytest.raises(ImportError) as exc:
        numba_support.check_layout("kernel.py", {layout: {"WIDTH": 12}})
    assert str(exc.value) == ("kernel.py: layout.WIDTH is 11, the kernel was written for 12: "
                              "update the layout there")
    with pytest.raises(ImportError, match=r"^kernel.py: layout.EDGE is not defined, "):
        numba_support.check_layout("kernel.py", {layout: {"EDGE": 10}})


@pytest.mark.parametrize(("kernel_module", "reference", "name"), [
    ("world.dynamics_numba", "world.state", "YAW"),
    ("agents.controller_numba", "world.state", "YAW"),
    ("agents.controller_numba", "agents.controller", "MU_HAT"),
    ("world.dynamics_numba", "uucv_common.numba_support", "JIT_OPTIONS"),
])
def test_both_kernels_refuse_to_import_with_a_layout_they_were_not_written_for(
        kernel_module, reference, name):
    """A kernel's cached code would keep the old constants: the import fails instead."""
    code = (f"import {reference} as ref; ref.{name} = 99\n"
            f"import {kernel_module}")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode != 0
    file = kernel_module.replace(".", "/") + ".py"
    assert f"ImportError: {ROOT / file}: {reference}.{name} is 99, the kernel was written for " \
        in proc.stderr


def test_runs_of_different_kernels_are_not_mixed_on_the_wire():
    from uucv.runtime.spec import RunSpec, check_description, describe_run

    mission = load_mission(PAPER).with_overrides(duration_s=2.0)
    fields = engine.build_fields(mission)
    world = describe_run(RunSpec(mission, "r"), fields)
    agent = RunSpec(mission.with_overrides(kernel="numba"), "r")
    with pytest.raises(UucvError, match="the world runs kernel = 'numpy', this process 'numba'"):
        check_description(world, agent, "agent 3")
    assert check_description(world, RunSpec(mission, "r"), "agent 3") == fields.to_dict()


@needs_numba
def test_numba_runs_record_their_kernel_and_match_numpy():
    mission = load_mission(PAPER).with_overrides(duration_s=4.0)
    fields = engine.build_fields(mission)
    ref = engine.run(mission, fields=fields)
    ours = engine.run(mission.with_overrides(kernel="numba"), fields=fields)
    assert (ref.summary["kernel"], ours.summary["kernel"]) == ("numpy", "numba")
    # the same run to rounding (both step kernels match numpy to a few ulps a step)
    np.testing.assert_allclose(ours.states, ref.states, rtol=1e-9, atol=1e-9)
    assert ours.summary["switch_time_s"] == ref.summary["switch_time_s"]


@needs_numba
def test_sweep_kernel_flag_is_an_override_and_batches_give_the_rows_alone(tmp_path):
    overrides = with_kernel((), "numba")
    assert overrides == (("kernel", "numba"),)
    with pytest.raises(UucvError, match="--kernel and --set kernel"):
        with_kernel((("kernel", "numpy"),), "numba")
    specs = [sweep.SweepPoint(s, overrides) for s in (1, 2, 3)]
    alone = [sweep.run_one(str(PAPER), s, 2.0) for s in specs]
    together = sweep.run_batch(str(PAPER), specs, 2.0)
    assert together == alone and all(r["status"] == "ok" for r in alone)
    assert {r["kernel"] for r in alone} == {"numba"}
    assert alone[0]["overrides"] == '{"kernel":"numba"}'


@needs_numba
@pytest.mark.parametrize("threads", [2, 3])
def test_threads_give_the_same_run(monkeypatch, threads):
    """Blocks of one or two rows (the group leader in a middle block) stepped in threads."""
    monkeypatch.setattr(engine, "MIN_ROWS_PER_THREAD", 1)
    mission = load_mission(PAPER).with_overrides(duration_s=3.0, kernel="numba")
    fields = engine.build_fields(mission)
    one = engine.run(mission, fields=fields, threads=1)
    many = engine.run(mission, fields=fields, threads=threads)
    assert one.states.tobytes() == many.states.tobytes()
    assert one.fine_leader_yaw.tobytes() == many.fine_leader_yaw.tobytes()
    assert one.events == many.events
    assert json.dumps(one.summary) == json.dumps(many.summary)


@needs_numba
def test_uucv_sim_threads_write_the_same_files(tmp_path):
    """1,000 vehicles (two blocks of 500): byte-identical files with 1 and 2 threads."""
    outs = []
    for threads in ("1", "2"):
        out = tmp_path / threads
        stream = io.StringIO()
        args = cli.build_parser().parse_args(
            ["sim", str(ROOT / "missions" / "swarm-1000.yaml"), "--out", str(out), "--quiet",
             "--no-figures", "--duration", "1.5", "--kernel", "numba", "--threads", threads])
        assert args.func(args, out_stream=stream) == 0
        outs.append(out)
    for name in ("trajectories.csv", "summary.json"):
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes()


def test_default_threads(tmp_path, capsys):
    mission = load_mission(ROOT / "missions" / "swarm-10000.yaml")
    assert mission.kernel == "numba"  # the shipped 10,000-vehicle mission runs compiled
    assert engine.default_threads(mission.with_overrides(kernel="numpy")) == 1  # threads only cost
    numba = mission.with_overrides(kernel="numba")
    assert engine.default_threads(numba) == engine.usable_cores()
    small = dataclasses.replace(load_mission(PAPER), kernel="numba")
    assert engine.default_threads(small) == 1
    assert cli.main(["sim", str(PAPER), "--out", str(tmp_path / "x"), "--threads", "0"]) == 2
    assert capsys.readouterr().err == "uucv: --threads: expected an integer >= 1, got 0\n"
    assert not (tmp_path / "x").exists()


@needs_numba
def test_uucv_sim_says_how_long_the_compiled_kernel_took_before_its_first_step(tmp_path,
                                                                               capsys):
    code = cli.main(["sim", str(PAPER), "--kernel", "numba", "--duration", "0.5",
                     "--no-figures", "--out", str(tmp_path / "out")])
    assert code == 0
    lines = capsys.readouterr().err.replace("\r", "\n").splitlines()
    ready = [i for i, line in enumerate(lines) if line.startswith("sim: numba kernel: ready in")]
    first = [i for i, line in enumerate(lines) if line.startswith("sim [")]
    assert lines[0] == "sim: numba kernel: compiling it, or loading it from numba's cache ..."
    assert len(ready) == 1 and first and ready[0] < first[0]


def test_the_reference_kernel_has_nothing_to_compile_and_says_nothing(tmp_path, capsys):
    code = cli.main(["sim", str(PAPER), "--duration", "0.5", "--no-figures",
                     "--out", str(tmp_path / "out")])
    assert code == 0
    assert "kernel" not in capsys.readouterr().err
