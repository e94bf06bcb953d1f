"""Faults while ``uucv sim`` writes: full disks, read-only
folders, signals, stale files of an earlier run, an empty --out.  Nothing is ever left
truncated under a final name; every error is one line with exit 2."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzylang import FuzzyError
from uucv import cli, sim_cli
from uucv.record import files as record_files
from uucv_common.errors import UucvError
from uucv_common.files import atomic_file

PAPER = Path(__file__).resolve().parents[2] / "missions" / "paper.yaml"
RUN = ["--duration", "2", "--no-figures", "--quiet"]


def run_cli(out: Path, *extra: str) -> int:
    return cli.main(["sim", str(PAPER), "--out", str(out), *RUN, *extra])


def leftovers(out: Path) -> list[str]:
    """Temporary files or staging folders left in ``out``."""
    return sorted(p.name for p in out.iterdir() if p.name.startswith("."))


def fail_after(n: int, exc: BaseException):
    """A stand-in for record_files._num that raises ``exc`` at its n-th call (mid-row)."""
    real, calls = record_files._num, [0]

    def num(value):
        calls[0] += 1
        if calls[0] >= n:
            raise exc
        return real(value)

    return num


def one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_disk_full_mid_csv_leaves_no_truncated_file(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    monkeypatch.setattr(record_files, "_num", fail_after(100, OSError(errno.ENOSPC,
                                                                "No space left on device")))
    assert run_cli(out) == 2
    line = one_line(capsys)
    assert line.startswith("uucv: --out: cannot write ") and "No space left on device" in line
    assert not (out / "trajectories.csv").exists() and not (out / "summary.json").exists()
    assert not out.exists() or leftovers(out) == []


def test_disk_full_keeps_the_previous_complete_files(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    assert run_cli(out) == 0
    before = (out / "trajectories.csv").read_bytes()
    monkeypatch.setattr(record_files, "_num", fail_after(50, OSError(errno.ENOSPC, "disk full")))
    assert run_cli(out, "--seed", "9") == 2
    assert (out / "trajectories.csv").read_bytes() == before
    assert leftovers(out) == []


def test_ctrl_c_during_the_csv_write_leaves_no_truncated_file(tmp_path, monkeypatch, capsys):
    out = tmp_path / "out"
    monkeypatch.setattr(record_files, "_num", fail_after(100, KeyboardInterrupt()))
    assert run_cli(out) == 130
    assert one_line(capsys) == ("uucv: interrupted while writing the results: the files "
                                "already written are complete, the one being written was "
                                "discarded")
    assert not (out / "trajectories.csv").exists()
    assert not out.exists() or leftovers(out) == []


def test_read_only_out_fails_before_the_run(tmp_path, monkeypatch, capsys):
    def read_only(*args, **kwargs):
        raise OSError(errno.EROFS, "Read-only file system")

    monkeypatch.setattr(sim_cli.tempfile, "TemporaryFile", read_only)
    monkeypatch.setattr("uucv.engine.run", lambda *a, **k: pytest.fail("the run started"))
    out = tmp_path / "ro"
    assert run_cli(out) == 2
    assert one_line(capsys) == f"uucv: --out: cannot write into {out}: Read-only file system"
    assert not out.exists()


def test_empty_out_is_an_error(capsys):
    assert cli.main(["sim", str(PAPER), "--out", "", *RUN]) == 2
    assert one_line(capsys) == ("uucv: --out: empty folder name (use --out . for the current "
                                "folder)")


@pytest.mark.parametrize(("error", "message"), [
    (UucvError("step: track_forces: vehicle 0: non-finite force"),
     "step: track_forces: vehicle 0: non-finite force"),
    (FuzzyError("cannot read: No such file or directory", path="heading.fz"),  # fuzzylang's own
     "heading.fz: cannot read: No such file or directory"),
])
def test_a_failed_run_names_the_mission_and_leaves_no_empty_folder(tmp_path, monkeypatch,
                                                                   capsys, error, message):
    def broken(*args, **kwargs):
        raise error

    monkeypatch.setattr("uucv.engine.run", broken)
    out = tmp_path / "out"
    assert run_cli(out) == 2
    assert one_line(capsys) == f"uucv: {PAPER}: the run failed: {message}"
    assert not out.exists()


def test_rerun_removes_outputs_it_did_not_write_again(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    for name in ("recording.rrd", "fig4_1_heading.png", "notes.txt"):
        (out / name).write_text("from an earlier run")
    assert run_cli(out) == 0
    err = capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "summary.json",
                                                     "trajectories.csv"]
    assert f"uucv: removed {out / 'recording.rrd'}: from an earlier run" in err
    assert f"uucv: removed {out / 'fig4_1_heading.png'}: from an earlier run" in err


def test_figure_names_match_the_figures_module():
    from uucv.record import figures

    assert sim_cli.FIGURE_FILES == figures.FIGURE_NAMES


def test_written_files_get_the_usual_permissions(tmp_path):
    path = tmp_path / "x.txt"
    with atomic_file(path) as fh:
        fh.write("hello\n")
    mask = os.umask(0)
    os.umask(mask)
    assert path.read_text() == "hello\n" and (path.stat().st_mode & 0o777) == 0o666 & ~mask


def test_sigterm_mid_run_writes_the_partial_result_and_exits_143(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "uucv", "sim", str(PAPER), "--out", str(out), "--duration",
         "240", "--no-figures"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stderr.readline()  # the progress bar's first line: the loop is running
        assert first.startswith("sim ["), first
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 143, err
    assert "uucv: terminated at t = " in err and "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True and summary["interrupted_by"] == "SIGTERM"
    header, numbers, _ = record_files.read_trajectories(out / "trajectories.csv")
    assert numbers.shape[0] % 5 == 0 and numbers.shape[0] >= 5  # whole rows of 5 vehicles
    assert leftovers(out) == []


@pytest.mark.parametrize(("exc", "line"), [
    (OSError(errno.ENOSPC, "No space left on device", "/x/y.csv"),
     "uucv: /x/y.csv: No space left on device"),
    (MemoryError(), "uucv: out of memory; try a smaller input"),
])
def test_unhandled_os_and_memory_errors_are_one_line(monkeypatch, capsys, exc, line):
    def boom(args):
        raise exc

    monkeypatch.setattr(cli, "build_parser", _parser_calling(boom))
    assert cli.main(["sim", str(PAPER), "--out", "x"]) == 1
    assert one_line(capsys) == line


def _parser_calling(func):
    real = cli.build_parser

    def build():
        parser = real()
        parser.set_defaults(func=func)
        sub = parser._subparsers._group_actions[0].choices["sim"]  # argparse keeps them here
        sub.set_defaults(func=func)
        return parser

    return build
