"""Bad gains files, loaded on their own (no mission in front), fail in one line naming the file
and the field; the file is read as strictly as a mission file."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from agents.controller import ControllerConfig
from agents.gains import GainsError
from fuzzylang import FuzzyError
from uucv_common import strict_yaml
from uucv_common.errors import YamlError

ROOT = Path(__file__).resolve().parents[2]
GAINS = ROOT / "missions/gains/paper.yaml"
ANNFL = ROOT / "missions/rules/annfl_paper.fz"


@pytest.fixture
def folder(tmp_path):
    """A copy of the gains file and its ANNFL rule file, laid out as in missions/."""
    (tmp_path / "rules").mkdir()
    shutil.copy(ANNFL, tmp_path / "rules/annfl_paper.fz")
    (tmp_path / "gains").mkdir()
    return tmp_path


def error_of(path: Path) -> str:
    with pytest.raises(GainsError) as err:
        ControllerConfig.from_files(path)
    message = str(err.value)
    assert "\n" not in message
    return message


def write(folder: Path, text: str | bytes) -> Path:
    path = folder / "gains/paper.yaml"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def edited(old: str, new: str) -> str:
    text = GAINS.read_text()
    assert old in text
    return text.replace(old, new, 1)


@pytest.mark.parametrize("data, expected", [
    (GAINS.read_text().encode("utf-16"), "paper.yaml: not UTF-8 text: byte 0 (0xff)"),
    (edited("  kp_heading: 760.302", "  kp_heading: caf\xe9").encode("latin-1"),
     "paper.yaml: not UTF-8 text: byte"),
    (b"format: uucv-gains/1\nfixed_gains: {kp_heading: [1\n", "paper.yaml: invalid YAML: line"),
    (b"- format\n- uucv-gains/1\n", "paper.yaml: format: expected 'uucv-gains/1'"),
    (b"", "paper.yaml: format: expected"),
    (b"\x00\x01", "paper.yaml: invalid YAML"),
])
def test_unreadable_or_malformed_files(folder, data, expected):
    message = error_of(write(folder, data))
    assert message.startswith(str(folder / "gains")) and expected in message


@pytest.mark.parametrize("old, new, expected", [
    ("  kp_heading: 760.302\n", "  kp_heading: 760.302\n  kp_heading: 1.0\n",
     "fixed_gains.kp_heading: duplicate key"),
    ("  ki_speed: 27.9729\n", "  ki_speed: 27.9729\n  1: 2.0\n", "fixed_gains.1: unknown field"),
    ("  mass: 3.1081", "  mass: 0", "plant.mass: must be > 0, got 0"),
    ("  surge_drag: 1.99", "  surge_drag: -1.99", "plant.surge_drag: must be >= 0, got -1.99"),
    ("  forgetting: 0.995", "  forgetting: 1.5", "estimator.forgetting: must be <= 1, got 1.5"),
    ("  yaw_noise: 1.0", "  yaw_noise: .nan", "estimator.yaw_noise: expected a finite number"),
    ("  accel_filter_tau: 0.05", "  accel_filter_tau: -1",
     "limits.accel_filter_tau: must be >= 0"),
    ("  integral_approach_rate: 2.0", "  integral_approach_rate: -2",
     "limits.integral_approach_rate: must be >= 0"),
    ("  kd_speed: 1.1483", "  kd_speed: true", "fixed_gains.kd_speed: expected a finite number"),
    ("plant:\n", "plant: 3\nunused:\n", "plant: expected a mapping"),
    ("adaptive: true", "adaptive: yes please", "adaptive: expected true or false"),
    ("compensation_gains: absolute", "compensation_gains: sideways",
     "compensation_gains: expected one of relative, absolute, got 'sideways'"),
    ("annfl: ../rules/annfl_paper.fz", "annfl: 7", "annfl: missing"),
    ("annfl: ../rules/annfl_paper.fz", "annfl: ''", "annfl: missing"),
])
def test_bad_fields_are_named(folder, old, new, expected):
    message = error_of(write(folder, edited(old, new)))
    assert message.startswith(str(folder / "gains/paper.yaml") + ": ") and expected in message


@pytest.mark.parametrize("value, shown", [
    ("1" + "0" * 400, "inf"), ("-1" + "0" * 400, "-inf"), ("9" * 5000, None),
])
def test_integers_beyond_the_float_range_are_named(folder, value, shown):
    message = error_of(write(folder, edited("  kp_heading: 760.302", f"  kp_heading: {value}")))
    if shown:
        assert message == (f"{folder / 'gains/paper.yaml'}: fixed_gains.kp_heading: expected a "
                           f"finite number, got {shown}")
    else:  # beyond the interpreter's digit limit: refused while the YAML is read
        assert message.startswith(f"{folder / 'gains/paper.yaml'}: invalid YAML: line ")
        assert "an integer of 5,000 digits" in message


def test_a_missing_or_unreadable_rule_file_is_named(folder):
    (folder / "rules/annfl_paper.fz").unlink()
    with pytest.raises(Exception) as err:
        ControllerConfig.from_files(write(folder, GAINS.read_text()))
    assert "annfl_paper.fz" in str(err.value) and "\n" not in str(err.value)
    assert isinstance(err.value, FuzzyError)  # the rule file's: uucv.cli prints it in one line


def test_dev_zero_is_not_read_without_end():
    assert error_of(Path("/dev/zero")) == ("/dev/zero: the gains file is larger than 16 MiB "
                                           "(is it a device or an endless stream?)")


def test_a_directory_is_not_a_gains_file(folder):
    assert "cannot read" in error_of(folder / "gains")


def test_yaml_1_2_numbers_as_in_mission_files(folder):
    path = write(folder, edited("  min_speed: 0.1", "  min_speed: 1e-1"))
    assert ControllerConfig.from_files(path).estimator.min_speed == 0.1


def test_both_parsers_read_the_committed_file_alike():
    text = GAINS.read_text()
    pure = strict_yaml.load_yaml(text, "g", loader_class=strict_yaml.StrictLoader)
    assert strict_yaml.load_yaml(text, "g") == pure
    assert pure["fixed_gains"]["kp_heading"] == 760.302


@pytest.mark.skipif(not strict_yaml.FAST, reason="PyYAML without libyaml")
@pytest.mark.parametrize("text, expected", [
    ("a: 1\na: 2\n", "a: duplicate key"),
    ("a: " + "[" * 70 + "]" * 70 + "\n", "nested more than 64 levels deep"),
    ("a: " + "[" * 5000 + "]" * 5000 + "\n", "nested more than 64 levels deep"),
    ("a: &x [1, 2]\nb: *x\nc: 010\nd: 1:00\ne: 0x1f\n", None),
])
def test_the_libyaml_path_keeps_the_strict_semantics(text, expected):
    results = []
    for loader in (strict_yaml.StrictLoader, strict_yaml.FastStrictLoader):
        try:
            results.append(strict_yaml.load_yaml(text, "f.yaml", loader_class=loader))
        except YamlError as exc:
            assert expected is not None and expected in str(exc)
            results.append("error")
    assert results[0] == results[1]
    if expected is None:
        assert results[0] == {"a": [1, 2], "b": [1, 2], "c": 10, "d": "1:00", "e": 31}


def test_uucv_sim_reports_a_bad_gains_file_in_one_line(folder):
    mission = (ROOT / "missions/paper.yaml").read_text()
    for name in ("formation_heading.fz",):
        shutil.copy(ROOT / "missions/rules" / name, folder / "rules" / name)
    write(folder, edited("  inertia: 2.40619", "  inertia: -2"))
    (folder / "m.yaml").write_text(mission)
    proc = subprocess.run([sys.executable, "-m", "uucv", "sim", str(folder / "m.yaml"),
                           "--duration", "1", "--out", str(folder / "out")],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "paper.yaml: plant.inertia: must be > 0, got -2" in proc.stderr
