"""The top-level `uucv` command: sub-command registry and one-line errors."""

import subprocess
import sys

import pytest

from uucv import cli


def test_every_feature_module_registers_its_command():
    parser = cli.build_parser()
    commands = parser._subparsers._group_actions[0].choices  # argparse keeps them here
    assert set(commands) == {"fuzzy", "tune", "sim", "world", "board", "agent", "run", "router",
                             "sweep"}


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


@pytest.mark.parametrize("value", ["9223372036854775808", "1" + "0" * 400, "-9223372036854775809",
                                   "5", "-1"])
def test_agent_id_outside_the_mission_is_one_line_naming_id(value, capsys):
    # refused before any bus session or compilation (the paper's mission has vehicles 0..4)
    assert cli.main(["agent", "missions/paper.yaml", "--id", value]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [f"uucv: --id: vehicle {int(value)} is not in the mission (0..4)"]
