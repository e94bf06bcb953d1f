"""Multi-group missions: each group is its own formation (rows bit-identical to the group's
mission alone), the mission schema for ``formation.groups``, and the distributed runtime's
refusal."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from uucv import engine
from uucv.mission import MissionError, load_document, parse_mission

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "missions" / "paper.yaml"
OTHER_PLAN = [0.0, 0.002, -1.0e-4]  # a gentle turn to +Y, then back


def mission(edit, duration_s=6.0):
    doc = copy.deepcopy(load_document(PAPER))
    doc["duration_s"] = duration_s
    doc["field"]["size_ft"] = [500.0, 700.0]
    edit(doc)
    return parse_mission(doc, PAPER)


def three_groups(doc):
    doc["formation"]["start"] = {"x_ft": 50.0, "y_ft": 100.0, "heading_rad": 0.0}
    doc["formation"]["groups"] = {"count": 3, "pitch_y_ft": 160.0,
                                  "leader_heading": [doc["leader_heading"]["coefficients_rad"],
                                                     OTHER_PLAN]}


def group_alone(g):
    """Group g of :func:`three_groups` as a mission of its own (same field, same place)."""
    def edit(doc):
        doc["formation"]["start"] = {"x_ft": 50.0, "y_ft": 100.0 + 160.0 * g, "heading_rad": 0.0}
        if g % 2 == 1:
            doc["leader_heading"]["coefficients_rad"] = OTHER_PLAN
    return edit


def test_each_group_has_the_bits_of_its_mission_alone():
    many = mission(three_groups)
    assert (many.n_vehicles, many.n_groups) == (15, 3)
    together = engine.run(many)
    assert together.summary["n_groups"] == 3
    assert len(together.summary["group_switch_times_s"]) == 3
    for g in range(3):
        alone = engine.run(mission(group_alone(g)))
        rows = slice(5 * g, 5 * g + 5)
        np.testing.assert_array_equal(together.states[:, rows], alone.states)
        np.testing.assert_array_equal(together.heading_cmd[:, rows], alone.heading_cmd)
        np.testing.assert_array_equal(together.mode[:, rows], alone.mode)
        assert together.summary["group_switch_times_s"][g] == alone.summary["switch_time_s"]
    # group 1 follows its own plan, so its path differs from group 0's
    assert not np.allclose(together.states[-1, 5:10, 1] - 160.0, together.states[-1, 0:5, 1])


def test_groups_lay_out_in_a_grid_and_topology_is_a_forest():
    m = mission(lambda d: (three_groups(d), d["formation"]["groups"].update(
        count=4, across=2, pitch_x_ft=40.0)))
    x, y = m.start_positions()
    assert x.tolist() == [50.0] * 10 + [90.0] * 10
    np.testing.assert_allclose(y[[2, 7, 12, 17]], [100.0, 260.0, 100.0, 260.0])
    topo = m.topology()
    assert topo.group_roots.tolist() == [2, 7, 12, 17]
    assert topo.group_of.tolist() == np.repeat(np.arange(4), 5).tolist()
    np.testing.assert_array_equal(topo.target_offset_ft[5:10], topo.target_offset_ft[:5])


@pytest.mark.parametrize("edit, message", [
    (lambda g: g.update(pitch_y_ft=97.0), "formation.groups.pitch_y_ft: 97 ft leaves 1 ft"),
    (lambda g: g.update(count=0), "formation.groups.count: must be >= 1"),
    (lambda g: g.update(across=2), "formation.groups.pitch_x_ft: required field is missing"),
    (lambda g: g.update(leader_heading=[[0.0], "fast"]), "formation.groups.leader_heading: "
                                                         "expected a list of coefficient lists"),
    (lambda g: g.update(pitch_y_ft=300.0), "formation.start.y_ft: the vehicles would start"),
    (lambda g: g.update(colour="red"), "formation.groups.colour: unknown field"),
])
def test_bad_groups_name_the_field(edit, message):
    def change(doc):
        three_groups(doc)
        edit(doc["formation"]["groups"])
    with pytest.raises(MissionError) as exc:
        mission(change)
    text = str(exc.value)
    assert text.startswith(f"{PAPER}: {message}"), text
    assert "\n" not in text


def test_a_group_polynomial_that_overflows_is_refused():
    def change(doc):
        three_groups(doc)
        doc["formation"]["groups"]["leader_heading"] = [[0.0], [0.0, 0.0, 1e12]]
    with pytest.raises(MissionError, match=r"formation.groups.leader_heading\[1\]: the heading "
                                           r"polynomial reaches"):
        mission(change)
