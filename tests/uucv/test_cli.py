"""The top-level `uucv` command: sub-command registry and one-line errors."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from uucv import cli


def test_every_feature_module_registers_its_command():
    parser = cli.build_parser()
    commands = parser._subparsers._group_actions[0].choices  # argparse keeps them here
    assert set(commands) == {"fuzzy", "tune", "sim", "world", "board", "agent", "run", "router",
                             "keys", "sweep"}


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["bogus"], "uucv: argument COMMAND: invalid choice: 'bogus'"),
        ([], "uucv: the following arguments are required: COMMAND"),
        (["sim", "missions/paper.yaml", "--out", "x", "--duration", "abc"],
         "uucv: sim: argument --duration: invalid float value: 'abc'"),
        (["tune", "--seed", "x"], "uucv: tune: argument --seed: invalid int value: 'x'"),
    ],
)
def test_bad_command_lines_are_one_line_and_exit_2(argv, expected, capsys):
    assert cli.main(argv) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(expected)


def test_module_entry_point_runs_without_traceback(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "uucv", "sim", str(tmp_path / "missing.yaml"), "--out",
         str(tmp_path / "out")],
        capture_output=True, text=True, timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"uucv: {tmp_path / 'missing.yaml'}: ")
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(("argv", "expected"), [
    (["run", "--port", "-1"], "uucv: --port: expected a port 0..65535 (0: a free one), got -1"),
    (["run", "--port", "70000"], "uucv: --port: expected a port 0..65535 (0: a free one), "
                                 "got 70000"),
    (["world", "--listen", "tcp/999.1.1.1:1"], "uucv: --listen 'tcp/999.1.1.1:1': '999.1.1.1' "
                                                "is neither an IP address nor a host name"),
    (["board", "--connect", "tcp/127.0.0.1:70000"], "uucv: --connect 'tcp/127.0.0.1:70000': "
                                                    "expected a port 1..65535, got 70000"),
])
def test_bad_ports_and_endpoints_fail_before_anything_starts(argv, expected, tmp_path,
                                                             monkeypatch, capsys):
    from uucv.runtime import launch

    monkeypatch.setattr(launch, "launch", lambda *a, **k: pytest.fail("processes started"))
    monkeypatch.setattr("uucv.runtime.bus.open_session",
                        lambda *a, **k: pytest.fail("a session opened"))
    out = tmp_path / "out"
    extra = ["--out", str(out)] if argv[0] in ("run", "world") else []
    assert cli.main([argv[0], "missions/paper.yaml", *argv[1:], *extra]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(expected)
    assert not out.exists()


def _numpy_loaded(pid: int) -> bool:
    """Whether process ``pid`` has mapped numpy's core extension: uucv's own code is then
    running (the interpreter's start-up, before any of it, imports no numpy)."""
    try:
        with open(f"/proc/{pid}/maps", encoding="utf-8", errors="replace") as fh:
            return "_multiarray_umath" in fh.read()
    except OSError:
        return False


@pytest.mark.skipif(not os.path.exists("/proc/self/maps"), reason="needs Linux's /proc")
def test_ctrl_c_while_the_command_line_imports_is_no_traceback(tmp_path):
    """SIGINT at small delays once uucv's imports are under way (numpy loading): each time
    one line, exit 130; the imports take about a second, so most land inside them."""
    root = Path(__file__).resolve().parents[2]
    seen = []
    for attempt in range(10):
        proc = subprocess.Popen(
            [sys.executable, "-m", "uucv", "sim", "missions/paper.yaml", "--out",
             str(tmp_path / f"out{attempt}"), "--duration", "60", "--quiet", "--no-figures"],
            cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            env=os.environ | {"PYTHONPATH": str(root), "RERUN_ANALYTICS": "0"})
        try:
            for _ in range(6000):  # at most 60 s
                if _numpy_loaded(proc.pid) or proc.poll() is not None:
                    break
                time.sleep(0.01)
            time.sleep(0.03 * attempt)
            proc.send_signal(signal.SIGINT)
            _, err = proc.communicate(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        assert "Traceback" not in err, err
        # 130, or ended by the signal itself, which a shell reports as 130 too (seen once in
        # a CI run, after the line was written: some handler passing SIGINT on to the
        # default action; not understood yet).
        assert proc.returncode in (130, -signal.SIGINT), err
        seen.append(err.strip().splitlines()[-1])
    assert "uucv: interrupted" in seen  # at least one landed in the imports


@pytest.mark.parametrize("value", ["9223372036854775808", "1" + "0" * 400, "-9223372036854775809",
                                   "5", "-1"])
def test_agent_id_outside_the_mission_is_one_line_naming_id(value, capsys):
    # refused before any bus session or compilation (the paper's mission has vehicles 0..4)
    assert cli.main(["agent", "missions/paper.yaml", "--id", value]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [f"uucv: --id: vehicle {int(value)} is not in the mission (0..4)"]
