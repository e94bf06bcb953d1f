"""Every mission in missions/ loads, and runs a few guidance steps without trouble."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uucv import engine
from uucv.mission import load_mission
from world import state as S

MISSIONS = sorted((Path(__file__).resolve().parents[2] / "missions").glob("*.yaml"))


def test_the_folder_holds_the_paper_mission():
    assert "paper.yaml" in [p.name for p in MISSIONS]


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.name)
def test_mission_runs_a_few_steps(path):
    mission = load_mission(path)
    periods = 3 if mission.n_vehicles <= 1000 else 1  # swarm-10000: one period (a few s)
    short = mission.with_overrides(duration_s=periods * mission.formation.params.guidance_period_s)
    res = engine.run(short)
    assert np.isfinite(res.states).all()
    assert res.states.shape[1] == mission.n_vehicles
    moved = np.hypot(*(res.states[-1, :, [S.X, S.Y]] - res.states[0, :, [S.X, S.Y]]))
    assert np.all(moved > 0.0)
    assert set(res.summary) >= {"switch_time_s", "spacing_error_rms_ft", "settling_time_s",
                                "leader_heading_rms_deg", "min_separation_ft",
                                "vehicles_inside_field", "mode_switches",
                                "along_track_drift_max_ft", "collision_pairs",
                                "vehicles_at_edge", "group_switch_times_s"}
    assert len(res.summary["group_switch_times_s"]) == mission.n_groups
    assert res.summary["collision_pairs"] == 0
