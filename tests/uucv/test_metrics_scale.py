"""The swarm-scale metrics: KD-tree separation and collisions (equal to all pairs),
vehicles stopped at the edge, per-group switch times, the error down the chain."""

from __future__ import annotations

import numpy as np

from agents.formation import MODE_DECENTRALIZED
from uucv.record import figures_chain
from uucv.record import metrics as M
from uucv.record.result import RunResult
from world import state as S


def swarm_record(points: np.ndarray, leaders: np.ndarray, events=()) -> RunResult:
    """A RunResult from float[T, N, 3] positions (X, Y, Z) and a leader per vehicle."""
    n_t, n, _ = points.shape
    states = np.zeros((n_t, n, S.WIDTH))
    states[..., [S.X, S.Y, S.Z]] = points
    t = np.arange(n_t, dtype=float)
    return RunResult(t=t, states=states, heading_cmd=np.zeros((n_t, n)),
                     speed_cmd=np.ones((n_t, n)),
                     mode=np.full((n_t, n), MODE_DECENTRALIZED, np.int8),
                     leader=int(np.flatnonzero(leaders < 0)[0]), leaders=leaders,
                     desired_spacing_ft=27.0, fine_t=t, fine_leader_heading_cmd=0 * t,
                     fine_leader_yaw=0 * t, fields=None, events=list(events))


def all_pairs(points: np.ndarray) -> np.ndarray:
    """float[T, P], every pair's 3-D distance (the quadratic reference)."""
    i, j = np.triu_indices(points.shape[1], k=1)
    return np.linalg.norm(points[:, i] - points[:, j], axis=-1)


def test_kd_tree_separation_and_collisions_equal_all_pairs():
    rng = np.random.default_rng(7)
    points = rng.uniform(0.0, 60.0, size=(4, 300, 3))
    points[..., 2] *= 0.05
    res = swarm_record(points, np.full(300, -1))
    dist = all_pairs(points)
    assert M.min_separation_ft(res) == float(dist.min())  # the same bits
    i, j = np.triu_indices(300, k=1)
    flat = all_pairs(np.concatenate([points[..., :2], 0 * points[..., 2:]], axis=-1))
    close = {(int(a), int(b)) for row in flat for a, b in zip(i[row < 2.0], j[row < 2.0],
                                                               strict=True)}
    assert close, "the random case must contain collisions"
    assert M.collisions(res, 2.0) == (len(close), len({v for p in close for v in p}))
    assert M.collisions(res, 0.0) == (0, 0)


def test_edge_stops_and_group_switch_times():
    points = np.zeros((2, 6, 3))
    points[..., 1] = np.arange(6) * 30.0
    leaders = np.array([1, -1, 1, 4, -1, 4])  # two groups of three, led by 1 and 4
    events = [{"t": 3.0, "kind": "mode_switch", "group": 1},
              {"t": 5.0, "kind": "mode_switch", "group": 0}]
    res = swarm_record(points, leaders, events)
    res.states[-1, [0, 5], S.EDGE] = 1.0
    summary = M.summarize(res, field_size_ft=(500.0, 500.0), footprint_ft=2.0)
    assert M.vehicles_at_edge(res) == 2 == summary["vehicles_at_edge"]
    assert summary["group_switch_times_s"] == [5.0, 3.0]
    assert summary["switch_time_s"] == 5.0  # the whole formation: the last group
    assert summary["n_groups"] == 2
    assert "link_spacing_error_rms_ft" not in summary  # one list per link: single lines only
    no_switch = M.summarize(swarm_record(points, leaders, events[:1]),
                            field_size_ft=(500.0, 500.0))
    assert no_switch["group_switch_times_s"] == [None, 3.0]
    assert no_switch["switch_time_s"] is None


def test_error_grows_down_a_line_by_depth():
    n, leader = 7, 3
    leaders = np.array([1, 2, 3, -1, 3, 4, 5])
    depth = np.abs(np.arange(n) - leader)
    y = 27.0 * (np.arange(n) - leader) + 0.1 * depth**2 * np.sign(np.arange(n) - leader)
    points = np.zeros((4, n, 3))
    points[..., 1] = y
    summary = M.summarize(swarm_record(points, leaders), field_size_ft=(500.0, 500.0))
    by_depth = summary["spacing_error_rms_by_depth_ft"]
    np.testing.assert_allclose(by_depth, [0.1, 0.3, 0.5], atol=1e-6)  # 0.1 (d^2 - (d-1)^2)
    assert summary["link_depth"] == [3, 2, 1, 1, 2, 3]
    np.testing.assert_allclose(summary["link_spacing_error_rms_ft"],
                               [0.5, 0.3, 0.1, 0.1, 0.3, 0.5], atol=1e-6)


def test_chain_figure_only_for_long_chains(tmp_path):

    n, leader = 7, 3
    leaders = np.array([1, 2, 3, -1, 3, 4, 5])  # three links deep on each side
    points = np.zeros((5, n, 3))
    points[..., 1] = 27.0 * (np.arange(n) - leader) + np.linspace(0.5, 0.0, 5)[:, None]
    path = figures_chain.write_chain_figure(swarm_record(points, leaders), tmp_path)
    assert path == tmp_path / figures_chain.CHAIN_FIGURE
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    short = np.array([1, 2, -1, 2, 3])  # the paper's: two links deep
    short_chain = swarm_record(points[:, 1:6], short)
    assert figures_chain.write_chain_figure(short_chain, tmp_path / "x") is None
    assert not (tmp_path / "x").exists()
