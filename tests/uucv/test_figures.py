"""Tests of uucv.record.figures: the neighbour geometry by hand, and the three PNGs on a
synthetic run.

The synthetic run and the paper's field are fixtures of tests/uucv/conftest.py.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from uucv.record import figures, figures_canvas, figures_data
from uucv.record.result import RunResult
from world import state as S


def _hand_result(xyz: np.ndarray, mode: np.ndarray | None = None) -> RunResult:
    """A result with given positions float[T, N, 3] and nothing else of interest."""
    n_steps, n = xyz.shape[:2]
    states = np.zeros((n_steps, n, S.WIDTH))
    states[:, :, [S.X, S.Y, S.Z]] = xyz
    if mode is None:
        mode = np.zeros((n_steps, n), np.int8)
    return RunResult(
        t=np.arange(float(n_steps)), states=states, heading_cmd=np.zeros((n_steps, n)),
        speed_cmd=np.zeros((n_steps, n)), mode=mode, leader=0, leaders=np.full(n, -1),
        desired_spacing_ft=27.0, fine_t=np.arange(float(n_steps)),
        fine_leader_heading_cmd=np.zeros(n_steps), fine_leader_yaw=np.zeros(n_steps),
        fields=None,
    )


def test_neighbours_sorted_by_initial_y_not_by_index():
    # Vehicle 0 starts at Y = 50, 1 at Y = 0, 2 at Y = 20: Y order is 1, 2, 0.
    xyz = np.array([[[0.0, 50.0, 1.0], [3.0, 0.0, 0.0], [1.0, 20.0, 5.0]],
                    [[0.0, 5.0, 1.0], [3.0, 60.0, 0.0], [1.0, 20.0, 5.0]]])  # later order flips
    r = _hand_result(xyz)
    assert figures_data.neighbour_order(r).tolist() == [1, 2, 0]
    assert figures_data.neighbour_pairs(r).tolist() == [[1, 2], [2, 0]]
    off = figures_data.neighbour_offsets(r)
    # pair (1, 2) at t = 0: vehicle 2 minus vehicle 1 = (-2, 20, 5), |.| = sqrt(429)
    np.testing.assert_allclose(off[0, 0], [-2.0, 20.0, 5.0, np.sqrt(429.0)])
    # pair (2, 0) at t = 1: (0, 5, 1) - (1, 20, 5) = (-1, -15, -4), |.| = sqrt(242)
    np.testing.assert_allclose(off[1, 1], [-1.0, -15.0, -4.0, np.sqrt(242.0)])


def test_switch_time_is_first_step_with_every_vehicle_decentralized():
    mode = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [1, 1]], np.int8)
    r = _hand_result(np.zeros((5, 2, 3)), mode)
    assert figures_data.switch_time(r) == 2.0
    assert figures_data.switch_time(replace(r, mode=np.zeros_like(mode))) is None


def test_heading_error_wraps_across_pi(synthetic_result):
    r = synthetic_result(3)
    r = replace(r, fine_leader_heading_cmd=np.array([np.pi - 0.01, 0.0, -0.2]),
                fine_leader_yaw=np.array([-np.pi + 0.02, 2 * np.pi + 0.1, 0.3]),
                fine_t=np.arange(3.0))
    t, cmd, err = figures_data.leader_heading(r)
    np.testing.assert_allclose(err, [0.03, 0.1, 0.5], atol=1e-12)
    assert t.tolist() == [0.0, 1.0, 2.0] and cmd[2] == -0.2


def test_leader_heading_falls_back_to_guidance_steps(synthetic_result):
    r = synthetic_result(4)
    r = replace(r, fine_t=r.fine_t[:0], fine_leader_heading_cmd=r.fine_t[:0],
                fine_leader_yaw=r.fine_t[:0])
    t, cmd, err = figures_data.leader_heading(r)
    np.testing.assert_array_equal(t, r.t)
    np.testing.assert_array_equal(cmd, r.heading_cmd[:, r.leader])
    np.testing.assert_allclose(err, r.states[:, r.leader, S.YAW] - cmd, atol=1e-15)
    assert figures._draw_heading(r).axes[0].get_lines()  # draws without control-step data


def test_field_extent_from_terrain_else_tracks(synthetic_result):
    r = synthetic_result(5)
    pos = figures_data.positions(r)
    assert figures_data.field_extent(r.fields, pos) == ((0.0, 500.0), (0.0, 300.0))
    xyz = np.array([[[10.0, 40.0, 0.0], [30.0, -5.0, 0.0]]])
    assert figures_data.field_extent(None, xyz) == ((10.0, 30.0), (-5.0, 40.0))


def test_terrain_grid_samples_the_height_on_the_field(paper_fields):
    fields = paper_fields()
    gx, gy, gz = figures_data.terrain_grid(fields, (0.0, 500.0), (0.0, 300.0), step_ft=50.0)
    assert gx.shape == gy.shape == gz.shape == (7, 11)
    assert gx[0, 0] == 0.0 and gx[0, -1] == 500.0 and gy[-1, 0] == 300.0
    np.testing.assert_allclose(gz, fields.terrain.height(gx, gy))


def _png_size(path: Path) -> tuple[int, int]:
    """Width and height in pixels from the PNG header."""
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def test_write_figures_writes_three_pngs(tmp_path, synthetic_result):
    out = tmp_path / "figs" / "nested"
    paths = figures.write_figures(synthetic_result(), out)
    assert [p.name for p in paths] == list(figures.FIGURE_NAMES)
    for p in paths:
        assert p.parent == out
        w, h = _png_size(p)
        assert w >= 1000 and h >= 700  # 150 dpi at 8 x 5.6 in or more
    # The spacing figure is taller than wide (four stacked panels); heading wider than tall.
    assert _png_size(paths[2])[1] > _png_size(paths[2])[0]
    assert _png_size(paths[0])[0] > _png_size(paths[0])[1]


def test_trajectories_without_fields_draw_tracks_on_their_bounding_box(synthetic_result):
    r = replace(synthetic_result(30), fields=None)
    fig = figures._draw_trajectories(r)
    plan = fig.axes[0]
    pos = figures_data.positions(r)
    assert plan.get_xlim() == (pos[..., 0].min(), pos[..., 0].max())
    assert len(fig.axes) == 2  # plan and 3-D view; no colour bar without terrain
    assert len([ln for ln in plan.get_lines() if ln.get_label().startswith("vehicle")]) == 5


def test_spacing_figure_plots_the_neighbour_offsets(synthetic_result):
    r = synthetic_result(60)
    fig = figures._draw_spacing(r)
    panels = [ax for ax in fig.axes if ax.get_ylabel()]
    assert [ax.get_ylabel() for ax in panels] == ["dX (ft)", "dY (ft)", "dZ (ft)", "distance (ft)"]
    offsets = figures_data.neighbour_offsets(r)
    for j, ax in enumerate(panels):
        curves = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == len(r.t)]
        assert len(curves) == 4
        for p, line in enumerate(curves):
            np.testing.assert_allclose(line.get_ydata(), offsets[:, p, j])
    desired = [ln for ln in panels[1].get_lines() if ln.get_label() == "desired 27 ft"]
    assert len(desired) == 1 and list(desired[0].get_ydata()) == [27.0, 27.0]
    # the switch line at 9 s on every panel
    for ax in panels:
        assert any(list(ln.get_xdata()) == [9.0, 9.0] for ln in ax.get_lines())


def test_heading_figure_plots_command_and_actual_in_degrees(synthetic_result):
    r = synthetic_result(30)
    r = replace(r, fine_leader_yaw=r.fine_leader_yaw + 2 * np.pi)  # a full turn: same heading
    top, bottom = figures._draw_heading(r).axes
    lines = {ln.get_label(): ln for ln in top.get_lines()}
    np.testing.assert_allclose(lines["command (6th-order polynomial)"].get_ydata(),
                               np.degrees(r.fine_leader_heading_cmd))
    np.testing.assert_allclose(lines["actual yaw"].get_ydata(),
                               np.degrees(r.fine_leader_yaw - 2 * np.pi), atol=1e-9)
    assert top.get_ylabel() == "heading (deg)" and bottom.get_xlabel() == "time (s)"
    assert "RMS after 10 s" in bottom.get_title(loc="left")


def test_trajectory_figure_highlights_the_leader(synthetic_result):
    r = synthetic_result(30)
    plan = figures._draw_trajectories(r).axes[0]
    tracks = {ln.get_label(): ln for ln in plan.get_lines()}
    leader = tracks[f"vehicle {r.leader} (leader)"]
    assert leader.get_linewidth() > tracks["vehicle 0"].get_linewidth()
    np.testing.assert_allclose(leader.get_xdata(), figures_data.positions(r)[:, r.leader, 0])
    assert plan.get_xlim() == (0.0, 500.0) and plan.get_ylim() == (0.0, 300.0)


def test_empty_run_and_unwritable_directory_raise_figure_error(tmp_path, synthetic_result):
    r = synthetic_result(5)
    empty = replace(r, t=r.t[:0], states=r.states[:0], mode=r.mode[:0])
    with pytest.raises(figures_canvas.FigureError, match="empty run"):
        figures.write_figures(empty, tmp_path)
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(figures_canvas.FigureError, match="cannot create the figure directory"):
        figures.write_figures(r, blocker / "sub")


def test_large_formation_names_only_the_leader(synthetic_result):
    """Above LEGEND_MAX_VEHICLES the legend would swamp the plot: the leader alone is named."""
    r = synthetic_result(20, n_vehicles=figures.LEGEND_MAX_VEHICLES + 1)
    assert figures._legend_label(r, r.leader) == f"vehicle {r.leader} (leader)"
    assert figures._legend_label(r, 0) is None
    plan = figures._draw_trajectories(r).axes[0]
    named = [t.get_text() for t in plan.get_legend().get_texts()]
    assert named == [f"vehicle {r.leader} (leader)", "start", "end", "switch to decentralized"]
    assert figures._draw_spacing(r).axes[0].get_legend() is None
    small = synthetic_result(5)
    assert figures._legend_label(small, 0) == "vehicle 0"


def test_a_run_that_never_switches_has_no_switch_marks(synthetic_result):
    r = synthetic_result(20)
    r = replace(r, mode=np.zeros_like(r.mode), events=[])
    assert figures_data.switch_time(r) is None
    top = figures._draw_heading(r).axes[0]
    labels = [t.get_text() for t in top.get_legend().get_texts()]
    assert labels == ["command (6th-order polynomial)", "actual yaw"]
    plan = figures._draw_trajectories(r).axes[0]
    assert "switch to decentralized" not in [t.get_text() for t in plan.get_legend().get_texts()]
