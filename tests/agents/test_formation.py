"""Formation guidance: eq. 3.1-3.7 by hand, invariants, and a kinematic closed loop."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from agents import formation as F

RULES = Path(__file__).resolve().parents[2] / "missions" / "rules" / "formation_heading.fz"
PAPER_COEFFS = np.array([0, 0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, 1.93572e-13])


def paper_params(**kw) -> F.FormationParams:
    base = dict(desired_spacing_ft=27.0, v_nom=1.5, v_max=2.0, v_min=0.5, guidance_period_s=1.0)
    return F.FormationParams(**(base | kw))


def paper_topology() -> F.Topology:
    y0 = 150.0 + 24.0 * (np.arange(5) - 2)
    return F.build_topology(F.chain_leaders(5, 2), y0, 27.0)


def test_leader_heading_is_the_polynomial():
    assert F.leader_heading(0.0, PAPER_COEFFS) == 0.0
    t = 100.0
    by_hand = sum(c * t**i for i, c in enumerate(PAPER_COEFFS))
    assert F.leader_heading(t, PAPER_COEFFS) == pytest.approx(by_hand, rel=1e-12)
    theta = F.leader_heading(np.linspace(0, 240, 241), PAPER_COEFFS)
    assert theta.shape == (241,)
    assert 24.0 < math.degrees(theta.max()) < 26.0 and -26.0 < math.degrees(theta.min()) < -24.0


@pytest.mark.parametrize(
    ("n", "leader", "expected"),
    [(5, 2, [1, 2, -1, 2, 3]), (1, 0, [-1]), (4, 0, [-1, 0, 1, 2]), (3, 2, [1, 2, -1])],
)
def test_chain_leaders(n, leader, expected):
    np.testing.assert_array_equal(F.chain_leaders(n, leader), expected)


def test_topology_sides_and_targets():
    topo = paper_topology()
    assert topo.leader == 2
    np.testing.assert_array_equal(topo.side, [-1, -1, 0, 1, 1])
    np.testing.assert_array_equal(topo.target_offset_ft, [-54, -27, 0, 27, 54])
    np.testing.assert_array_equal(topo.followers, [0, 1, 3, 4])


@pytest.mark.parametrize(
    "leaders", [[1, 0, -1], [-1, -1, 0], [0, 1, 2], [-1, 5, 0], [-1, 1, 0]]
)
def test_bad_topologies_are_rejected(leaders):
    with pytest.raises(ValueError):
        F.build_topology(np.array(leaders), np.arange(3.0), 27.0)


def test_lateral_corrections_from_the_paper_start():
    y = 150.0 + 24.0 * (np.arange(5) - 2)
    np.testing.assert_allclose(F.lateral_corrections(y, paper_topology()), [-6, -3, 0, 3, 6])
    # Only relative positions matter: shifting everyone changes nothing.
    np.testing.assert_allclose(F.lateral_corrections(y + 40.0, paper_topology()), [-6, -3, 0, 3, 6])


def test_centralized_commands_arrive_together():
    params = paper_params()
    dl = np.array([-6.0, -3.0, 0.0, 3.0, 6.0])
    ref = 0.1
    heading, speed = F.centralized_commands(dl, ref, params)
    # Lh_0 = V_max dt = 2 ft; Lh_n = sqrt(36 + 4); the outmost run at V_max.
    lh_n = math.sqrt(40.0)
    assert speed[0] == pytest.approx(2.0) and speed[4] == pytest.approx(2.0)
    assert speed[2] == pytest.approx(2.0 * 2.0 / lh_n)
    assert speed[3] == pytest.approx(2.0 * math.sqrt(13.0) / lh_n)
    assert heading[4] - ref == pytest.approx(math.atan(3.0))  # asin(6 / sqrt(40))
    assert heading[2] == pytest.approx(ref)
    # Every vehicle advances equally along track and covers its dL in the same time.
    offset = heading - ref
    np.testing.assert_allclose(speed * np.cos(offset), 2.0 * 2.0 / lh_n)
    np.testing.assert_allclose(speed * np.sin(offset) * lh_n / 2.0, dl)


def test_centralized_speeds_are_clipped_to_the_bounds():
    heading, speed = F.centralized_commands(np.array([0.0, 40.0]), 0.0, paper_params())
    assert speed[0] == 0.5 and speed[1] == 2.0


def test_switch_rule_is_three_v_nom_dt():
    params = paper_params()
    assert F.should_switch(np.array([4.49, -4.49, 0.0]), params)
    assert not F.should_switch(np.array([4.51, 0.0, 0.0]), params)
    assert not F.should_switch(np.array([0.0, -4.5]), params)


def test_spacing_error_sign():
    side = np.array([-1.0, 1.0])
    # -Y follower 30 ft below its leader: too far (dY < 0); +Y follower 25 ft above: too close.
    dy = F.spacing_error(np.array([120.0, 175.0]), np.array([150.0, 150.0]), side, 27.0)
    np.testing.assert_allclose(dy, [-3.0, 2.0])


@pytest.mark.parametrize(
    ("prev", "now", "rt"),
    [(2.0, 1.0, 2.0), (1.0, 2.0, 0.5), (-1.0, 1.0, -1.0), (10.0, 1.0, 3.0), (-10.0, 1.0, -1.35),
     (1.0, 0.0, 3.0), (-1.0, 0.0, 3.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)],
)
def test_error_ratio(prev, now, rt):
    assert F.error_ratio(np.array([prev]), np.array([now]))[0] == pytest.approx(rt)


def test_fuzzy_inputs_are_normalized_and_clipped():
    x = F.fuzzy_inputs(np.array([-3.0, 9.0, 0.0]), np.array([-3.0, 4.5, 0.0]), paper_params())
    np.testing.assert_allclose(x, [[-3 / 4.5, 1.0], [1.2, 0.5], [0.0, 1.0]])
    x = F.fuzzy_inputs(np.array([1.0]), np.array([1.0]), paper_params(dy_scale_ft=2.0))
    np.testing.assert_allclose(x, [[0.5, 1.0]])


def test_follower_heading_mirrors_by_side():
    h = F.follower_heading(np.array([0.5, 0.5, np.nan]), np.array([0.2, 0.2, 0.2]),
                           np.array([-1.0, 1.0, 1.0]))
    np.testing.assert_allclose(h, [0.2 + math.pi / 4, 0.2 - math.pi / 4, 0.2])


def test_along_track_lag_and_trim():
    np.testing.assert_allclose(F.along_track_lag(np.array([5.0, 12.0]), np.array([10.0, 10.0])),
                               [5.0, -2.0])
    params = paper_params(trim_enabled=True, trim_gain_per_s=0.2)
    lag = np.array([0.0, 1.0, -2.0, 0.0, 0.0])
    heading = np.array([0.0, 0.0, 0.0, 1.2, 0.5])
    leader_yaw = np.array([0.0, 0.0, 0.0, 0.0, 0.5])
    v = F.trimmed_speed(lag, heading, leader_yaw, params)
    # V cos(psi) = V_nom cos(psi_leader) + 0.2 lag; the last two: capped at V_max, and the
    # same heading as the leader gives V_nom.
    np.testing.assert_allclose(v, [1.5, 1.7, 1.1, 2.0, 1.5])


def test_decentralized_commands_turn_towards_the_leader_when_too_far():
    # A stand-in system with the table's sign: output = -dY (normalized).
    def fake(x):
        return -x[:, 0]

    params = paper_params()
    follower = np.array([[50.0, 120.0, 0.0], [50.0, 180.0, 0.0]])  # 30 ft on either side
    leader = np.array([[50.0, 150.0, 0.1], [50.0, 150.0, 0.1]])
    heading, speed, dy = F.decentralized_commands(
        follower, leader, np.array([-1.0, 1.0]), np.array([-3.0, -3.0]), fake, params
    )
    np.testing.assert_allclose(dy, [-3.0, -3.0])
    off = (3.0 / 4.5) * math.pi / 2
    np.testing.assert_allclose(heading, [0.1 + off, 0.1 - off])  # both towards the leader
    np.testing.assert_allclose(speed, 1.5)


def test_decentralized_trim_speeds_up_a_lagging_follower():
    params = paper_params(trim_enabled=True)
    follower = np.array([[48.0, 123.0, 0.0]])
    leader = np.array([[50.0, 150.0, 0.0]])
    _, speed, _ = F.decentralized_commands(follower, leader, np.array([-1.0]), np.array([0.0]),
                                           lambda x: np.zeros(len(x)), params)
    np.testing.assert_allclose(speed, [1.5 + 0.2 * 2.0])


def _kinematic_run(system, params, y0, seconds=60, dt=0.1):
    """Point vehicles that turn and move exactly as commanded; the leader goes straight."""
    topo = F.build_topology(F.chain_leaders(len(y0), len(y0) // 2), y0, params.desired_spacing_ft)
    import fuzzylang

    def heading_system(x):
        return fuzzylang.infer(system, x)[:, 0]

    pose = np.column_stack([np.zeros(len(y0)), y0, np.zeros(len(y0))])
    f = topo.followers
    dy_prev = F.spacing_error(pose[f, 1], pose[topo.leaders[f], 1], topo.side[f], 27.0)
    per = round(params.guidance_period_s / dt)
    speed = np.full(len(y0), params.v_nom)
    history = []
    for step in range(round(seconds / dt)):
        if step % per == 0:
            h, v, dy_prev = F.decentralized_commands(
                pose[f], pose[topo.leaders[f]], topo.side[f], dy_prev, heading_system, params
            )
            pose[f, 2], speed[f] = h, v
            history.append(pose[:, 1].copy())
        pose[:, 0] += speed * np.cos(pose[:, 2]) * dt
        pose[:, 1] += speed * np.sin(pose[:, 2]) * dt
    return np.array(history)


def test_kinematic_formation_converges_to_the_desired_spacing():
    import fuzzylang

    system = fuzzylang.compile(fuzzylang.load(RULES))
    y = _kinematic_run(system, paper_params(), 150.0 + 24.0 * (np.arange(5) - 2))
    spacing = np.diff(y, axis=1)  # neighbours' Y spacing, ft, one row per guidance step
    assert np.all(np.abs(spacing[0] - 24.0) < 1e-9)
    assert np.all(np.abs(spacing[15:] - 27.0) < 0.1), spacing[15]
    assert np.all(np.abs(spacing[30:] - 27.0) < 0.01), spacing[30]
    # Mirror symmetry of the two chains: outer gaps equal, inner gaps equal.
    np.testing.assert_allclose(spacing[:, 0], spacing[:, 3], atol=1e-9)
    np.testing.assert_allclose(spacing[:, 1], spacing[:, 2], atol=1e-9)
