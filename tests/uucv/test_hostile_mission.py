"""Hostile mission files (the hostile probe's mission inputs): each gives one line naming
the file and the field, exit 2 from ``uucv sim``, fast, and leaves no output folder behind."""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import pytest

from uucv import cli
from uucv.mission import MissionError, load_mission
from uucv_common import limits
from uucv_common.files import MAX_DOCUMENT_BYTES
from uucv_common.strict_yaml import MAX_DEPTH, MAX_NODES
from world.vehicle import PARAMETER_RANGES, VehicleParams

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
PAPER = MISSIONS / "paper.yaml"


def paper_text() -> str:
    """missions/paper.yaml with its rule and gains files named by absolute paths."""
    text = PAPER.read_text(encoding="utf-8")
    for rel in ("gains/paper.yaml", "rules/annfl_paper.fz", "rules/formation_heading.fz"):
        text = text.replace(f" {rel}", f" {MISSIONS / rel}")
    return text


def edited(old: str, new: str) -> str:
    text = paper_text()
    assert old in text, old
    return text.replace(old, new, 1)


def write(tmp_path: Path, text: str | bytes, name: str = "m.yaml") -> Path:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def error_of(path: Path) -> str:
    with pytest.raises(MissionError) as info:
        load_mission(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: ")
    return message


def sim_exit(path: Path, tmp_path: Path, *extra: str, capsys) -> str:
    """Run ``uucv sim`` in-process: exit 2, one stderr line, no output folder created."""
    out = tmp_path / "out"
    assert cli.main(["sim", str(path), "--out", str(out), "--quiet", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert not out.exists()
    return err[0]


# --- 1. runs that overflow or never finish ----------------------------------------------------

@pytest.mark.parametrize(("old", "new", "field"), [
    ("output_period_s: 1.0 ", "output_period_s: 1.0e+308 ", "output_period_s"),
    ("guidance_period_s: 1.0", "guidance_period_s: 1.0e+308", "formation.guidance_period_s"),
    ("dt_s: 0.01 ", "dt_s: 1.0e-320 ", "duration_s"),
    ("duration_s: 240.0 ", "duration_s: 1.0e+300 ", "duration_s"),
])
def test_step_counts_that_overflow_or_never_finish_are_refused(tmp_path, old, new, field, capsys):
    path = write(tmp_path, edited(old, new))
    message = error_of(path)
    assert f": {field}: " in message
    assert f"at most {limits.MAX_STEPS:,} steps" in message
    assert sim_exit(path, tmp_path, capsys=capsys).startswith(f"uucv: {path}: {field}: ")


@pytest.mark.parametrize("value", ["1e308", "1e300", "1e7"])
def test_duration_flag_that_never_finishes_is_refused(tmp_path, value, capsys):
    path = write(tmp_path, paper_text())
    line = sim_exit(path, tmp_path, "--duration", value, capsys=capsys)
    assert line.startswith(f"uucv: {path}: --duration: ")
    assert "shorten --duration" in line


# --- 2. not UTF-8 ------------------------------------------------------------------------------

@pytest.mark.parametrize("data", [
    paper_text().replace("name: paper", "name: caf\u00e9").encode("latin-1"),
    paper_text().encode("utf-16"),
])
def test_mission_not_utf8(tmp_path, data, capsys):
    path = write(tmp_path, data)
    message = error_of(path)
    assert "not UTF-8 text" in message and "save it as UTF-8" in message
    sim_exit(path, tmp_path, capsys=capsys)


def test_gains_file_not_utf8_is_named(tmp_path):
    gains = tmp_path / "gains.yaml"
    gains.write_bytes((MISSIONS / "gains/paper.yaml").read_text().encode("utf-16"))
    path = write(tmp_path, edited(f" {MISSIONS / 'gains/paper.yaml'}", f" {gains}"))
    message = error_of(path)
    assert f": controller.gains: {gains} is not UTF-8 text" in message


# --- 3., 4. deep nesting and alias bombs ---------------------------------------------------------

@pytest.mark.parametrize("depth", [MAX_DEPTH + 1, 100_000])
def test_deep_nesting_is_refused_fast(tmp_path, depth, capsys):
    path = write(tmp_path, edited("name: paper", "name: " + "[" * depth + "]" * depth))
    start = time.perf_counter()
    message = error_of(path)
    assert time.perf_counter() - start < 5.0  # generous: it stops at MAX_DEPTH levels
    assert f"nested more than {MAX_DEPTH} levels deep" in message
    sim_exit(path, tmp_path, capsys=capsys)


def test_nesting_within_the_limit_reaches_the_schema(tmp_path):
    path = write(tmp_path, edited("name: paper", "name: " + "[" * 40 + "]" * 40))
    assert ": name: expected a non-empty string" in error_of(path)


def billion_laughs(levels: int = 20) -> str:
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    return "\n".join(lines)


def test_alias_bomb_is_refused_within_a_small_budget(tmp_path, capsys):
    text = paper_text().replace("name: paper\n", "") + "\n" + billion_laughs() + "\nname: *a19\n"
    path = write(tmp_path, text)
    message = error_of(path)
    assert f"more than {MAX_NODES:,} values through aliases" in message
    sim_exit(path, tmp_path, capsys=capsys)


def test_self_referencing_alias_is_refused(tmp_path):
    path = write(tmp_path, edited("name: paper", "name: &x [*x]"))
    assert "through aliases" in error_of(path)


def test_small_aliases_still_work(tmp_path):
    text = edited("  v_max_ft_s: 2.0", "  v_max_ft_s: &vmax 2.0\n  extra_alias_user: *vmax")
    path = write(tmp_path, text)
    assert "formation.extra_alias_user: unknown field" in error_of(path)


# --- 5., 6. sizes that cannot be built ---------------------------------------------------------

@pytest.mark.parametrize(("old", "new", "field", "hint"), [
    ("size_ft: [500.0, 300.0]", "size_ft: [1e300, 300]", "field.terrain.knot_spacing_ft",
     "set field.terrain.knot_spacing_ft"),
    ("size_ft: [500.0, 300.0]", "size_ft: [1e7, 1e7]", "field.terrain.knot_spacing_ft",
     "shrink field.size_ft"),
    ("size_ft: [500.0, 300.0]", "size_ft: [5000, 3000]\n  terrain: {knot_spacing_ft: 1}",
     "field.terrain.knot_spacing_ft", "at least"),
    ("knot_spacing_ft: 50.0", "knot_spacing_ft: 1.0", "field.friction.knot_spacing_ft", None),
    ("count: 5", "count: 1000000000000000000000000000000", "formation.count", "must be <="),
    ("length_ft: 2.3", "length_ft: 1e300", "vehicle.length_ft", "must be within [0.1, 100]"),
    ("length_ft: 2.3", "length_ft: 400", "vehicle.length_ft", "must be within [0.1, 100]"),
    ("length_ft: 2.3", "length_ft: 95", "vehicle.length_ft", "does not fit"),
    ("height_ft: 1.0", "height_ft: 1e300", "vehicle.height_ft", "must be within [0.1, 100]"),
    ("initial_spacing_ft: 24.0", "initial_spacing_ft: 1e-300", "formation.initial_spacing_ft",
     "on top of each other"),
    ("z_range_ft: [0.0, 30.0]", "z_range_ft: [0, 1e300]", "field.z_range_ft[1]", "within"),
], ids=["size-1e300", "size-1e7", "knots-1ft", "friction-knots", "count-1e30", "length-1e300",
        "length-400", "length-95", "height-1e300", "spacing-1e-300", "z-1e300"])
def test_sizes_that_cannot_be_built_are_refused_before_allocating(tmp_path, old, new, field,
                                                                  hint, capsys):
    text = paper_text()
    if "terrain: {" in new:  # replace the whole terrain block
        text = text.replace("  terrain:\n    knot_spacing_ft: 100.0  # coarse knots: slopes of a "
                            "few tens of degrees at most\n", "")
    if old == "knot_spacing_ft: 50.0":
        text = text.replace("size_ft: [500.0, 300.0]", "size_ft: [5000.0, 3000.0]")
    if new == "length_ft: 95":  # a field narrower than the hull is long
        text = text.replace("size_ft: [500.0, 300.0]", "size_ft: [500.0, 90.0]")
    path = write(tmp_path, text.replace(old, new, 1))
    message = error_of(path)
    assert f"{path}: {field}: " in message
    if hint:
        assert hint in message
    sim_exit(path, tmp_path, capsys=capsys)


def test_record_too_large_says_what_to_change(tmp_path):
    text = edited("count: 5", "count: 100000").replace("size_ft: [500.0, 300.0]",
                                                       "size_ft: [5000.0, 30000000.0]")
    text = text.replace("knot_spacing_ft: 100.0", "knot_spacing_ft: 30000.0")
    text = text.replace("knot_spacing_ft: 50.0", "knot_spacing_ft: 30000.0")
    text = text.replace("y_ft: 150.0", "y_ft: 1000000.0")
    text = text.replace("output_period_s: 1.0 ", "output_period_s: 0.01 ")
    message = error_of(write(tmp_path, text))
    assert ": output_period_s: " in message and "GiB of record" in message
    assert "raise output_period_s" in message


# --- 7. duplicate keys, at any depth ------------------------------------------------------------

@pytest.mark.parametrize(("old", "new", "field"), [
    ("seed: 1 ", "seed: 1\nseed: 7 ", "seed"),
    ("  count: 5", "  count: 5\n  count: 3", "formation.count"),
    ("  terrain:\n    knot_spacing_ft: 100.0", "  terrain:\n    knot_spacing_ft: 100.0\n"
     "    knot_spacing_ft: 50.0", "field.terrain.knot_spacing_ft"),
    ("start: {x_ft: 50.0,", "start: {x_ft: 50.0, x_ft: 60.0,", "formation.start.x_ft"),
])
def test_duplicate_keys_are_errors_at_any_depth(tmp_path, old, new, field, capsys):
    path = write(tmp_path, edited(old, new))
    message = error_of(path)
    assert message.startswith(f"{path}: {field}: duplicate key (line ")
    sim_exit(path, tmp_path, capsys=capsys)


# --- YAML 1.1 quirks --------------------------------------------------------------------------

def test_exponent_without_a_dot_is_a_number(tmp_path):
    m = load_mission(write(tmp_path, edited("dt_s: 0.01 ", "dt_s: 1e-2 ")))
    assert m.dt_s == 0.01


def test_sexagesimal_is_not_a_number(tmp_path):
    message = error_of(write(tmp_path, edited("duration_s: 240.0 ", "duration_s: 4:00 ")))
    assert "duration_s: expected a number, got '4:00'" in message


def test_leading_zero_is_decimal(tmp_path):
    assert load_mission(write(tmp_path, edited("seed: 1 ", "seed: 010 "))).seed == 10


# --- overlapping starts --------------------------------------------------------------------------

# --- values that pass the types but are no crawler, or longer than the field ------------------

def with_vehicle(values: dict[str, str]) -> str:
    """The paper's mission with its ``vehicle:`` section holding exactly ``values``."""
    text = paper_text()
    start = text.index("vehicle:")
    end = text.index("\n\n", start)
    body = "".join(f"  {k}: {v}\n" for k, v in values.items())
    return text[:start] + "vehicle:\n" + body + text[end + 1:]


@pytest.mark.parametrize(("key", "value"), [
    ("weight_lb", "1e-6"), ("weight_lb", "1e-300"), ("weight_lb", "1e7"),
    ("length_ft", "0.001"), ("width_ft", "1e-300"), ("height_ft", "500"),
    ("track_gauge_ft", "1e-9"), ("max_track_force_lb", "1e300"), ("mu_x0", "1e9"),
    ("mu_phi0", "-0.5"), ("turn_arm_fraction", "3"), ("drag_coefficient", "1e20"),
    ("water_density_slug_ft3", "1e200"), ("gravity_ft_s2", "1e-6"),
])
def test_vehicle_parameters_outside_their_physical_range_are_refused(tmp_path, key, value,
                                                                      capsys):
    lo, hi = PARAMETER_RANGES[key]
    path = write(tmp_path, with_vehicle({key: value}))
    message = error_of(path)
    assert message == (f"{path}: vehicle.{key}: must be within [{lo:g}, {hi:g}], "
                       f"got {float(value):g}")
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


def test_every_vehicle_parameter_has_a_physical_range_holding_the_paper_vehicle():
    paper = VehicleParams()
    assert set(PARAMETER_RANGES) == {f.name for f in dataclasses.fields(VehicleParams)}
    for name, (lo, hi) in PARAMETER_RANGES.items():
        assert 0 <= lo <= getattr(paper, name) <= hi < math.inf, name


def test_vehicle_parameters_at_their_range_ends_load(tmp_path):
    for end in (0, 1):
        values = {k: repr(r[end]) for k, r in PARAMETER_RANGES.items()}
        if end:  # the hull must still fit in the field
            values.update(length_ft="2.3", width_ft="2.0")
        m = load_mission(write(tmp_path, with_vehicle(values)))
        assert m.vehicle.to_mapping() == {k: float(v) for k, v in values.items()}


@pytest.mark.parametrize(("old", "new", "field"), [
    ("desired_spacing_ft: 27.0", "desired_spacing_ft: 1e308", "formation.desired_spacing_ft"),
    ("desired_spacing_ft: 27.0", "desired_spacing_ft: 600", "formation.desired_spacing_ft"),
    ("initial_spacing_ft: 24.0", "initial_spacing_ft: 1e308", "formation.initial_spacing_ft"),
    ("dy_scale_ft: 9.0", "dy_scale_ft: 1e308", "formation.dy_scale_ft"),
])
def test_formation_lengths_longer_than_the_field_are_refused(tmp_path, old, new, field,
                                                             capsys):
    path = write(tmp_path, edited(old, new))
    message = error_of(path)
    assert message.startswith(f"{path}: {field}: ")
    assert "longer than the field's diagonal (583.095 ft for 500 x 300 ft)" in message
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


def test_start_spacing_below_the_vehicle_width_is_refused(tmp_path):
    message = error_of(write(tmp_path, edited("initial_spacing_ft: 24.0",
                                              "initial_spacing_ft: 0.5")))
    assert ": formation.initial_spacing_ft: 0.5 ft is not more than the vehicle width" in message


def test_the_paper_mission_still_loads():
    m = load_mission(PAPER)
    assert (m.n_steps, m.formation.count) == (24_000, 5)


# --- files the mission names, speeds and the heading polynomial ----------------------------------

def test_gains_file_with_a_duplicate_key_is_named(tmp_path):
    gains = tmp_path / "gains.yaml"
    text = (MISSIONS / "gains/paper.yaml").read_text(encoding="utf-8")
    gains.write_text(text.replace("adaptive: true", "adaptive: true\nadaptive: false", 1),
                     encoding="utf-8")
    assert "adaptive: false" in gains.read_text()
    message = error_of(write(tmp_path, edited(f" {MISSIONS / 'gains/paper.yaml'}", f" {gains}")))
    assert f": controller.gains: {gains}: adaptive: duplicate key (line " in message


def test_heading_polynomial_that_overflows_is_refused(tmp_path):
    message = error_of(write(tmp_path, edited("coefficients_rad: [0.0, 0.0,",
                                              "coefficients_rad: [0.0, 1e308,")))
    assert ": leader_heading.coefficients_rad: the heading polynomial reaches inf rad" in message


def test_duration_flag_checks_the_heading_polynomial_too(tmp_path, capsys):
    path = write(tmp_path, paper_text())
    line = sim_exit(path, tmp_path, "--duration", "100000", capsys=capsys)
    assert line.startswith(f"uucv: {path}: --duration: the heading polynomial reaches ")


def test_speeds_beyond_the_bound_are_refused(tmp_path):
    message = error_of(write(tmp_path, edited("v_max_ft_s: 2.0", "v_max_ft_s: 1e300")))
    assert f": formation.v_max_ft_s: must be <= {limits.MAX_SPEED_FT_S:g}" in message


def test_an_integer_beyond_the_float_range_is_not_finite(tmp_path):
    message = error_of(write(tmp_path, edited("duration_s: 240.0 ", "duration_s: 1" + "0" * 400
                                              + " ")))
    assert ": duration_s: expected a finite number, got inf" in message


@pytest.mark.parametrize("sign", ["", "-"])
def test_an_integer_beyond_the_float_range_in_a_group_heading_is_named(tmp_path, sign, capsys):
    big = sign + "1" + "0" * 400
    path = write(tmp_path, edited("  start: {x_ft: 50.0, y_ft: 150.0, heading_rad: 0.0}",
                                  "  start: {x_ft: 50.0, y_ft: 150.0, heading_rad: 0.0}\n"
                                  f"  groups: {{count: 1, pitch_y_ft: 200, leader_heading: "
                                  f"[[0.0, {big}]]}}"))
    message = error_of(path)
    assert message == (f"{path}: formation.groups.leader_heading[0][1]: expected a finite "
                       f"number, got {sign}inf")
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


@pytest.mark.parametrize(("old", "new"), [
    ("seed: 1 ", "seed: " + "9" * 5000 + " "),
    ("coefficients_rad: [0.0, 0.0,", "coefficients_rad: [0.0, " + "1" * 4301 + ","),
])
def test_an_integer_beyond_the_digit_limit_is_refused_with_its_line(tmp_path, old, new, capsys):
    path = write(tmp_path, edited(old, new))
    message = error_of(path)
    line = next(i for i, text in enumerate(path.read_text().splitlines(), 1) if new in text)
    assert message.startswith(f"{path}: invalid YAML: line {line}, column ")
    assert "digits is far beyond any value a field takes" in message
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


@pytest.mark.parametrize("value", ["1" + "0" * 400, "-" + "9" * 400])
def test_a_huge_integer_where_an_integer_is_expected_is_shown_short(tmp_path, value):
    message = error_of(write(tmp_path, edited("count: 5", f"count: {value}")))
    assert ": formation.count: must be " in message and len(message) < len(str(tmp_path)) + 120


@pytest.mark.parametrize("index", ["1" + "0" * 400, "99999999999999999999", "5"])
def test_topology_indices_out_of_range_are_named(tmp_path, index):
    path = write(tmp_path, edited("topology: chain", f"topology: [1, {index}, -1, 2, 3]"))
    assert ": formation.topology[1]: expected a vehicle index 0..4 or -1, got " in error_of(path)


# --- names the system refuses (a component over 255 bytes) ------------------------------------

LONG = "n" * 300


@pytest.mark.parametrize(("rel", "field"), [
    ("rules/formation_heading.fz", "formation.rules"), ("gains/paper.yaml", "controller.gains"),
    ("rules/annfl_paper.fz", "controller.annfl"),
])
def test_a_file_name_too_long_is_one_line_naming_the_field(tmp_path, rel, field, capsys):
    long_name = tmp_path / f"{LONG}.fz"
    path = write(tmp_path, edited(f" {MISSIONS / rel}", f" {long_name}"))
    message = error_of(path)
    assert message == f"{path}: {field}: cannot use {long_name}: File name too long"
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


def test_an_out_folder_name_too_long_is_one_line_naming_out(tmp_path, capsys):
    out = tmp_path / LONG / "run"
    assert cli.main(["sim", str(PAPER), "--out", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err == f"uucv: --out: cannot use {out}: File name too long\n"


def test_a_mission_file_name_too_long_is_one_line(tmp_path, capsys):
    path = tmp_path / f"{LONG}.yaml"
    message = error_of(path)
    assert message == f"{path}: cannot read mission file: File name too long"
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


# --- documents without end: a device, a pipe, a huge file --------------------------------------

def test_dev_zero_as_the_mission_is_refused_after_a_bounded_read(tmp_path, capsys):
    path = Path("/dev/zero")
    message = error_of(path)
    assert message == (f"{path}: mission file is larger than "
                       f"{MAX_DOCUMENT_BYTES // 1024**2} MiB (is it a device or an endless "
                       "stream?)")
    assert sim_exit(path, tmp_path, capsys=capsys) == f"uucv: {message}"


def test_a_mission_through_a_pipe_is_still_read(tmp_path):
    import os
    import threading

    fifo = tmp_path / "m.fifo"
    os.mkfifo(fifo)
    text = paper_text().encode()
    writer = threading.Thread(target=lambda: fifo.write_bytes(text), daemon=True)
    writer.start()
    assert load_mission(fifo).formation.count == 5
    writer.join(timeout=30)


def test_a_gains_file_beyond_the_bound_names_the_field(tmp_path, monkeypatch):
    from uucv_common import files

    gains = tmp_path / "gains.yaml"
    gains.write_text((MISSIONS / "gains/paper.yaml").read_text(encoding="utf-8"))
    monkeypatch.setattr(files, "MAX_DOCUMENT_BYTES", gains.stat().st_size - 1)
    path = write(tmp_path, edited(f" {MISSIONS / 'gains/paper.yaml'}", f" {gains}"))
    message = error_of(path)
    assert message.startswith(f"{path}: controller.gains: {gains}: file is larger than ")
