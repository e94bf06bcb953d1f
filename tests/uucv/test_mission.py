"""Mission loading: the paper's values, and one-line errors naming the file and the field."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from uucv.mission import MissionError, derived_seeds, load_mission
from uucv_common.errors import UucvError

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
PAPER = MISSIONS / "paper.yaml"


def paper_doc() -> dict:
    return yaml.safe_load(PAPER.read_text())


def write_mission(folder: Path, doc: dict, name: str = "m.yaml") -> Path:
    """Write ``doc`` to ``folder`` with stand-ins for every file it names (paths as in it)."""
    names = [doc.get(k, {}).get(f) for k, f in
             (("controller", "gains"), ("controller", "annfl"), ("formation", "rules"))]
    for rel in filter(None, names):
        target = folder / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text("# stand-in\n")
    path = folder / name
    path.write_text(yaml.safe_dump(doc))
    return path


def load_edited(tmp_path: Path, edit) -> object:
    doc = copy.deepcopy(paper_doc())
    edit(doc)
    return load_mission(write_mission(tmp_path, doc))


def error_of(tmp_path: Path, edit) -> str:
    with pytest.raises(MissionError) as info:
        load_edited(tmp_path, edit)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(tmp_path / "m.yaml") + ": ")
    return message


def test_paper_values_match_the_paper_and_notes(tmp_path):
    m = load_edited(tmp_path, lambda d: None)
    assert m.field.size_ft == (500.0, 300.0) and m.field.z_range_ft == (0.0, 30.0)
    assert m.field.friction_bounds == (0.5, 1.5)
    f = m.formation
    assert (f.count, f.leader, f.initial_spacing_ft) == (5, 2, 24.0)
    assert f.params.desired_spacing_ft == 27.0
    assert (f.params.v_nom, f.params.v_max, f.params.v_min) == (1.5, 2.0, 0.5)
    assert f.leaders == (1, 2, -1, 2, 3)
    assert not f.params.trim_enabled
    assert f.params.switch_threshold_ft == pytest.approx(4.5)  # 3 V_nom dt_g
    assert f.params.dy_scale == 9.0  # the mission's choice, 6 V_nom dt_g
    x, y = m.start_positions()
    np.testing.assert_array_equal(x, 50.0)
    np.testing.assert_array_equal(y, [102.0, 126.0, 150.0, 174.0, 198.0])
    assert m.n_steps == 24_000 and m.steps_per_guidance == 100 and m.steps_per_output == 100
    assert m.heading_coefficients[2] == 4.92560e-4 and len(m.heading_coefficients) == 7
    assert (m.field.terrain_seed, m.field.friction_seed) == derived_seeds(1)


def test_dy_scale_defaults_to_three_v_nom_dt(tmp_path):
    m = load_edited(tmp_path, lambda d: d["formation"].pop("dy_scale_ft"))
    assert m.formation.params.dy_scale_ft is None
    assert m.formation.params.dy_scale == pytest.approx(3 * 1.5 * 1.0)


def test_relative_paths_resolve_against_the_mission_file(tmp_path):
    m = load_edited(tmp_path, lambda d: None)
    assert m.formation.rules == tmp_path / "rules" / "formation_heading.fz"
    assert m.gains.parent.parent == tmp_path and m.annfl.is_file()


def test_the_shipped_rule_file_is_named_by_the_paper_mission():
    doc = paper_doc()
    assert (MISSIONS / doc["formation"]["rules"]).is_file()


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (lambda d: d.update(durtion_s=1), "durtion_s: unknown field (did you mean 'duration_s'?)"),
        (lambda d: d["formation"].update(count="five"), "formation.count: expected an integer"),
        (lambda d: d["formation"].update(count=True), "formation.count: expected an integer"),
        (lambda d: d["formation"].update(v_max_ft_s=1.0), "formation.v_max_ft_s: must be >= 1.5"),
        (lambda d: d["formation"].update(leader=5), "formation.leader: must be <= 4, got 5"),
        (lambda d: d.update(dt_s=0), "dt_s: must be > 0"),
        (lambda d: d.update(dt_s=".01"), "dt_s: expected a number, got '.01'"),
        (lambda d: d["field"].update(z_range_ft=[30, 0]), "field.z_range_ft: expected [low, high]"),
        (lambda d: d["field"]["friction"].update(bounds=[0.5]),
         "field.friction.bounds: expected 2 numbers, got 1"),
        (lambda d: d["field"]["friction"].update(bounds=[0, 1]),
         "field.friction.bounds: lower bound must be > 0"),
        (lambda d: d["field"]["terrain"].update(seed=-3), "field.terrain.seed: must be >= 0"),
        (lambda d: d["formation"].update(guidance_period_s=0.015),
         "formation.guidance_period_s: must be a whole multiple of dt_s"),
        (lambda d: d["formation"]["start"].update(y_ft=20.0),
         "formation.start.y_ft: the vehicles would start at Y -28..68 ft, outside the field"),
        (lambda d: d["formation"].update(topology=[1, 0, -1, 2, 3]),
         "formation.topology: the leaders do not form a tree"),
        (lambda d: d["formation"].update(topology=[1, 2, -1, 2]),
         "formation.topology: expected 5 leader indices"),
        (lambda d: d["formation"].update(topology="star"),
         "formation.topology: expected 'chain' or a list of leader indices"),
        (lambda d: d["formation"]["along_track_trim"].update(enabled="yes"),
         "formation.along_track_trim.enabled: expected true or false"),
        (lambda d: d["leader_heading"].update(coefficients_rad=[0, "x"]),
         "leader_heading.coefficients_rad[1]: expected a number"),
        (lambda d: d["leader_heading"].update(coefficients_rad=[0, math.inf]),
         "leader_heading.coefficients_rad[1]: expected a finite number"),
        (lambda d: d["leader_heading"].update(coefficients_rad=[]),
         "leader_heading.coefficients_rad: expected at least one number"),
        (lambda d: d.pop("formation"), "formation: required field is missing"),
        (lambda d: d.update(field=[1, 2]), "field: expected a mapping"),
        (lambda d: d["vehicle"].update(weight_lb=-1.0),
         "vehicle.weight_lb: must be within [1, 100000], got -1"),
        (lambda d: d["vehicle"].update(weight_lb=0.0),
         "vehicle.weight_lb: must be within [1, 100000], got 0"),
        (lambda d: d["vehicle"].update(wieght_lb=90.0),
         "vehicle.wieght_lb: unknown field (did you mean 'weight_lb'?)"),
    ],
)
def test_bad_values_name_the_file_and_the_field(tmp_path, edit, expected):
    assert expected in error_of(tmp_path, edit)


def test_missing_referenced_file_is_reported(tmp_path):
    doc = paper_doc()
    path = write_mission(tmp_path, doc)
    (tmp_path / doc["formation"]["rules"]).unlink()
    with pytest.raises(MissionError, match=r"formation\.rules: file not found: .*heading"):
        load_mission(path)


def test_yaml_syntax_error_gives_line_and_column(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("seed: 1\nfield: [1, 2\n")
    with pytest.raises(MissionError, match=r"bad\.yaml: invalid YAML: line 3, column 1"):
        load_mission(path)


def test_unreadable_file_is_a_mission_error(tmp_path):
    with pytest.raises(UucvError, match="cannot read mission file"):
        load_mission(tmp_path / "nope.yaml")


def test_explicit_field_seeds_win_over_derived_ones(tmp_path):
    def edit(d):
        d["field"]["terrain"]["seed"] = 11
        d["field"]["friction"]["seed"] = 12

    m = load_edited(tmp_path, edit)
    assert (m.field.terrain_seed, m.field.friction_seed) == (11, 12)


def test_overrides_replace_seeds_and_duration(tmp_path):
    m = load_edited(tmp_path, lambda d: None)
    m7 = m.with_overrides(seed=7, duration_s=30.0)
    assert m7.seed == 7 and m7.duration_s == 30.0 and m7.n_steps == 3000
    assert (m7.field.terrain_seed, m7.field.friction_seed) == derived_seeds(7)
    assert derived_seeds(7) != derived_seeds(1)
    assert m.with_overrides() == m
    with pytest.raises(MissionError, match="--duration"):
        m.with_overrides(duration_s=-1.0)
    with pytest.raises(MissionError, match="--seed"):
        m.with_overrides(seed=-1)


def test_derived_seeds_are_distinct_and_stable():
    t, f = derived_seeds(1)
    assert t != f and (t, f) == derived_seeds(1)


def test_explicit_topology_sets_sides_from_start_positions(tmp_path):
    m = load_edited(tmp_path, lambda d: d["formation"].update(topology=[1, 2, -1, 2, 3]))
    topo = m.topology()
    np.testing.assert_array_equal(topo.side, [-1, -1, 0, 1, 1])
    np.testing.assert_array_equal(topo.target_offset_ft, [-54, -27, 0, 27, 54])
