"""Faults while ``uucv sim`` writes: full disks, read-only
folders, signals, stale files of an earlier run, a user's own files and the run's inputs in
--out, two runs into one folder, an empty --out.  Nothing is ever left truncated under a
final name; nothing uucv did not write is removed or replaced; every error is one line with
exit 2."""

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
from uucv import cli
from uucv.record import files as record_files
from uucv.record import folder as out_folder
from uucv_common.errors import UucvError
from uucv_common.files import atomic_file

PAPER = Path(__file__).resolve().parents[2] / "missions" / "paper.yaml"
RUN = ["--duration", "2", "--no-figures", "--quiet"]


def run_cli(out: Path, *extra: str) -> int:
    return cli.main(["sim", str(PAPER), "--out", str(out), *RUN, *extra])


def leftovers(out: Path) -> list[str]:
    """Temporary files, staging folders or a lock left in ``out`` (the manifest stays)."""
    return sorted(p.name for p in out.iterdir()
                  if p.name.startswith(".") and p.name != out_folder.MANIFEST)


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

    monkeypatch.setattr(out_folder.tempfile, "TemporaryFile", read_only)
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
    assert run_cli(out, "--rrd") == 0  # an earlier run: data and recording
    (out / "notes.txt").write_text("the user's")
    capsys.readouterr()
    assert run_cli(out) == 0
    err = capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == [out_folder.MANIFEST, "notes.txt",
                                                     "summary.json", "trajectories.csv"]
    assert (f"uucv: removed {out / 'recording.rrd'}: from an earlier uucv run, not written by "
            "this one") in err
    assert f"uucv: replaced {out / 'summary.json'}: from an earlier uucv run" in err
    manifest = json.loads((out / out_folder.MANIFEST).read_text())
    assert manifest["files"] == ["summary.json", "trajectories.csv"]


def _users_folder(tmp_path: Path) -> tuple[Path, dict[str, str]]:
    """A folder of the user's own files with the names of uucv's outputs (no manifest)."""
    out = tmp_path / "mine"
    out.mkdir()
    files = {"recording.rrd": "my recording", "fig4_1_heading.png": "my figure",
             "chain_error.png": "my chain", "summary.json": '{"mine": true}',
             "trajectories.csv": "mine\n"}
    for name, text in files.items():
        (out / name).write_text(text)
    return out, files


def test_files_no_uucv_run_wrote_are_never_removed_or_replaced(tmp_path, capsys):
    out, files = _users_folder(tmp_path)
    assert run_cli(out) == 2
    line = one_line(capsys)
    assert line.startswith("uucv: --out: ") and "no uucv run wrote it" in line
    assert "--force" in line
    assert {p.name: p.read_text() for p in out.iterdir()} == files  # untouched, no manifest


def test_force_replaces_the_users_files_but_removes_none(tmp_path, capsys):
    out, files = _users_folder(tmp_path)
    assert run_cli(out, "--force") == 0
    err = capsys.readouterr().err
    assert f"uucv: replaced {out / 'summary.json'}: not written by uucv; --force" in err
    for name in ("recording.rrd", "fig4_1_heading.png", "chain_error.png"):
        assert (out / name).read_text() == files[name]  # not this run's outputs: kept
    assert "mine" not in (out / "summary.json").read_text()


def _mission_copy(tmp_path: Path, **renamed: str) -> Path:
    """missions/ copied to tmp_path/m, the mission's input files renamed as given (an
    original name -> a new name in the mission's folder)."""
    import shutil

    folder = tmp_path / "m"
    shutil.copytree(PAPER.parent, folder)
    mission = folder / PAPER.name
    text = mission.read_text()
    for old, new in renamed.items():
        (folder / old).rename(folder / new)
        text = text.replace(f": {old}", f": {new}")
    mission.write_text(text)
    return mission


@pytest.mark.parametrize(("renamed", "extra"), [
    ({"rules/formation_heading.fz": "recording.rrd"}, ("--rrd",)),
    ({"gains/paper.yaml": "trajectories.csv"}, ()),
    ({"gains/paper.yaml": "trajectories.csv"}, ("--force",)),  # never, even with --force
])
def test_an_output_never_lands_on_an_input_of_the_run(tmp_path, capsys, renamed, extra):
    mission = _mission_copy(tmp_path, **renamed)
    (name,) = renamed.values()
    before = (mission.parent / name).read_bytes()
    code = cli.main(["sim", str(mission), "--out", str(mission.parent), *RUN, *extra])
    assert code == 2
    assert one_line(capsys) == (f"uucv: --out: {mission.parent / name} is an input of this "
                                "run; uucv will not write over it: choose another output")
    assert (mission.parent / name).read_bytes() == before


def test_an_input_named_in_an_earlier_manifest_is_not_removed(tmp_path, capsys):
    """An earlier run wrote recording.rrd there; the rule file now has that name."""
    mission = _mission_copy(tmp_path)
    out = mission.parent
    cli.main(["sim", str(mission), "--out", str(out), *RUN, "--rrd"])
    (out / "recording.rrd").unlink()
    rules = (out / "rules" / "formation_heading.fz").read_bytes()
    (out / "rules" / "formation_heading.fz").rename(out / "recording.rrd")
    mission.write_text(mission.read_text().replace(": rules/formation_heading.fz",
                                                   ": recording.rrd"))
    assert cli.main(["sim", str(mission), "--out", str(out), *RUN]) == 0
    assert (out / "recording.rrd").read_bytes() == rules


def test_a_second_run_into_a_locked_folder_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    other = subprocess.Popen([sys.executable, "-c", (
        "import fcntl, sys, time\n"
        "fh = open(sys.argv[1], 'w'); fh.write('4242\\n'); fh.flush()\n"
        "fcntl.flock(fh, fcntl.LOCK_EX); print('locked', flush=True); sys.stdin.read()"),
        str(out / out_folder.LOCK)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert other.stdout.readline().strip() == "locked"
        assert run_cli(out) == 2
        assert one_line(capsys) == (f"uucv: --out: {out} is in use by another uucv run (pid "
                                    "4242); wait for it to finish or choose another folder")
        assert sorted(p.name for p in out.iterdir()) == [out_folder.LOCK]
    finally:
        other.stdin.close()
        other.wait(timeout=30)
    assert run_cli(out) == 0  # free again
    assert leftovers(out) == []


def test_disk_full_in_the_recording_is_one_line_and_leaves_no_staging(tmp_path, monkeypatch,
                                                                      capsys):
    from uucv.record import rerun as record_rerun

    def full(stream, fh):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(record_rerun, "_drain", full)
    out = tmp_path / "out"
    assert run_cli(out, "--rrd") == 2
    assert one_line(capsys) == (f"uucv: --out: cannot write {out / 'recording.rrd'}: No space "
                                "left on device; the files written completely before it are "
                                "kept")
    assert sorted(p.name for p in out.iterdir()) == [out_folder.MANIFEST, "summary.json",
                                                     "trajectories.csv"]


def test_a_file_size_limit_in_the_recording_neither_hangs_nor_tracebacks(tmp_path):
    """A real write failure inside the recording (RLIMIT_FSIZE: writes past 300 kB fail with
    EFBIG, as on a full disk): one line naming the file, exit 2, no staging folder."""
    import resource

    def limit() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (300_000, 300_000))

    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "uucv", "sim", str(PAPER), "--out", str(out),
                           *RUN, "--rrd"], capture_output=True, text=True, timeout=120,
                          preexec_fn=limit)
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [
        f"uucv: --out: cannot write {out / 'recording.rrd'}: File too large; the files "
        "written completely before it are kept"]
    assert leftovers(out) == [] and not (out / "recording.rrd").exists()


def test_figure_names_match_the_figures_module():
    from uucv.record import figures, figures_chain

    assert record_files.FIGURE_FILES == figures.FIGURE_NAMES
    assert record_files.CHAIN_FILE == figures_chain.CHAIN_FIGURE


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

    def build(argv=None):
        parser = real(argv)
        parser.set_defaults(func=func)
        sub = parser._subparsers._group_actions[0].choices["sim"]  # argparse keeps them here
        sub.set_defaults(func=func)
        return parser

    return build
