"""The per-vehicle step and the board step: rows are bit-identical alone or in a batch."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from agents.board_step import BoardCommand, board_step
from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED
from agents.guidance import Plan, mission_links, relink
from agents.vehicle_step import (
    DY_PREV,
    HEADING_CMD,
    MODE,
    SPEED_CMD,
    VehicleRows,
    control_period,
    guidance_update,
)
from uucv import engine
from uucv.mission import load_mission
from world import state as S

PAPER = Path(__file__).resolve().parents[2] / "missions" / "paper.yaml"


@pytest.fixture(scope="module")
def ctx():
    return engine.prepare(load_mission(PAPER).with_overrides(duration_s=20.0))


@pytest.fixture(scope="module")
def many_rows(ctx):
    """120 vehicles in varied states: the paper's five after 6 s, jittered, mixed modes."""
    state = engine.initial_state(ctx)
    for _ in range(6):
        state, _, _ = engine.run_period(state, ctx)
    rng = np.random.default_rng(11)
    base = np.arange(120) % 5
    dyn = state.rows.dynamics[base].copy()
    dyn[:, S.X] += rng.uniform(-20, 20, 120)
    dyn[:, S.Y] += rng.uniform(-5, 5, 120)
    dyn[:, S.YAW] += rng.uniform(-0.5, 0.5, 120)
    dyn[:, S.U] = rng.uniform(0.0, 2.0, 120)
    dyn[:, S.R] = rng.uniform(-0.2, 0.2, 120)
    memory = state.rows.memory[base].copy()
    memory[:, MODE] = rng.integers(0, 2, 120)
    memory[:, HEADING_CMD] = rng.uniform(-1, 1, 120)
    memory[:, SPEED_CMD] = rng.uniform(0.5, 2.0, 120)
    memory[:, DY_PREV] = rng.uniform(-3, 3, 120)
    return VehicleRows(base, dyn, state.rows.controller[base].copy(), memory)


def _row(rows: VehicleRows, i: int) -> VehicleRows:
    return VehicleRows(rows.ids[[i]], rows.dynamics[[i]], rows.controller[[i]], rows.memory[[i]])


def test_control_period_rows_alone_equal_the_batch(ctx, many_rows):
    batch, trace = control_period(many_rows, 600, 7, ctx.links.root, ctx.plan, ctx.vehicle)
    for i in range(many_rows.ids.size):
        alone, t1 = control_period(_row(many_rows, i), 600, 7, ctx.links.root, ctx.plan,
                                   ctx.vehicle)
        np.testing.assert_array_equal(alone.dynamics[0], batch.dynamics[i])
        np.testing.assert_array_equal(alone.controller[0], batch.controller[i])
        np.testing.assert_array_equal(t1.states[:, 0], trace.states[:, i])
        np.testing.assert_array_equal(t1.heading[:, 0], trace.heading[:, i])
    assert trace.steps.tolist() == [600]  # one output instant in 600..606
    assert trace.root_yaw.shape == (7,)  # the rows include the group leader (id 2)


@pytest.mark.parametrize("mode", [MODE_CENTRALIZED, MODE_DECENTRALIZED])
def test_guidance_update_rows_alone_equal_the_batch(ctx, many_rows, mode):
    nav = many_rows.nav()
    rng = np.random.default_rng(5)
    command = BoardCommand(mode, *rng.uniform(-1, 1, (3, ctx.plan.n_vehicles)))
    leader_nav = nav[::-1].copy()  # any leader data: each row must use only its own
    batch = guidance_update(many_rows, leader_nav, ctx.links, command, 600, ctx.plan,
                            ctx.vehicle.heading_system)
    for i in range(many_rows.ids.size):
        alone = guidance_update(_row(many_rows, i), leader_nav[[i]], ctx.links, command, 600,
                                ctx.plan, ctx.vehicle.heading_system)
        np.testing.assert_array_equal(alone[0], batch[i])
    assert (batch[:, MODE] == mode).all()
    root = many_rows.ids == ctx.links.root
    np.testing.assert_array_equal(batch[root, HEADING_CMD], ctx.plan.leader_command(600)
                                  if mode == MODE_DECENTRALIZED else command.heading[2])


def test_board_first_command_by_hand(ctx):
    nav = engine.initial_state(ctx).rows.nav()
    cmd = board_step(MODE_CENTRALIZED, nav, ctx.links, 0, ctx.plan)
    # dL = (-6, -3, 0, 3, 6) ft, Lh_0 = 2 ft: the outmost head off at atan(3), at V_max.
    np.testing.assert_allclose(cmd.heading, [-math.atan(3), -math.atan(1.5), 0.0,
                                             math.atan(1.5), math.atan(3)], atol=1e-12)
    lh = np.hypot([6.0, 3.0, 0.0, 3.0, 6.0], 2.0)
    np.testing.assert_allclose(cmd.speed, 2.0 * lh / lh.max())
    np.testing.assert_allclose(cmd.dy, [3.0, 3.0, 0.0, 3.0, 3.0])  # 27 - 24 ft


def test_board_switches_once_every_correction_is_small(ctx):
    nav = engine.initial_state(ctx).rows.nav()
    nav[:, 1] = 150.0 + 27.0 * (np.arange(5) - 2) + np.array([4.4, -4.4, 0.0, 1.0, -1.0])
    assert board_step(MODE_CENTRALIZED, nav, ctx.links, 0, ctx.plan).mode == MODE_DECENTRALIZED
    nav[0, 1] += 0.2  # |dL| = 4.6 ft > 3 V_nom dt_g = 4.5 ft
    assert board_step(MODE_CENTRALIZED, nav, ctx.links, 0, ctx.plan).mode == MODE_CENTRALIZED
    # Once decentralized, always decentralized.
    assert board_step(MODE_DECENTRALIZED, nav, ctx.links, 0, ctx.plan).mode == MODE_DECENTRALIZED


def test_board_ignores_lost_vehicles(ctx):
    nav = engine.initial_state(ctx).rows.nav()
    alive = np.array([True, True, True, True, False])
    nav[4] = np.nan  # a lost vehicle's data are never read
    cmd = board_step(MODE_CENTRALIZED, nav, relink(ctx.topology, alive, 27.0), 0, ctx.plan)
    assert np.isfinite(cmd.heading).all() and cmd.heading[4] == 0.0
    lh = np.hypot([6.0, 3.0, 0.0, 3.0], 2.0)
    np.testing.assert_allclose(cmd.speed[:4], 2.0 * lh / lh.max())


def test_links_with_everyone_alive_are_the_mission_topology(ctx):
    links = mission_links(ctx.topology, 27.0)
    np.testing.assert_array_equal(links.leaders, ctx.topology.leaders)
    np.testing.assert_array_equal(links.side, ctx.topology.side)
    np.testing.assert_array_equal(links.spacing_ft[ctx.topology.followers], 27.0)
    assert links.root == 2


def test_a_lost_follower_is_skipped_with_twice_the_spacing(ctx):
    links = relink(ctx.topology, np.array([True, False, True, True, True]), 27.0)
    assert links.leaders.tolist() == [2, -1, -1, 2, 3]
    assert links.side[0] == -1 and links.spacing_ft[0] == 54.0
    assert links.root == 2


def test_a_lost_leader_hands_the_plan_to_the_nearest_follower(ctx):
    links = relink(ctx.topology, np.array([True, True, False, True, True]), 27.0)
    assert links.root == 1
    assert links.leaders.tolist() == [1, -1, -1, 1, 3]
    assert (links.side[3], links.spacing_ft[3]) == (1.0, 54.0)
    assert (links.side[0], links.spacing_ft[0]) == (-1.0, 27.0)


def test_plan_knows_the_leader_command(ctx):
    assert isinstance(ctx.plan, Plan)
    assert ctx.plan.leader_command(0) == 0.0
    assert ctx.plan.is_guidance_step(300) and not ctx.plan.is_guidance_step(301)


def test_rules_of_their_own_per_vehicle_alone_equal_the_batch(ctx, many_rows):
    from agents.heading_rules import load_heading_system
    from agents.vehicle_step import RulesByVehicle

    cautious = load_heading_system(Path(PAPER).parent / "rules" / "cautious.fz")
    rules = RulesByVehicle(ctx.vehicle.heading_system, {3: cautious, 0: cautious})
    command = BoardCommand(MODE_DECENTRALIZED, *np.zeros((3, ctx.plan.n_vehicles)))
    nav = many_rows.nav()
    leader_nav = nav[::-1].copy()
    batch = guidance_update(many_rows, leader_nav, ctx.links, command, 600, ctx.plan, rules)
    plain = guidance_update(many_rows, leader_nav, ctx.links, command, 600, ctx.plan,
                            ctx.vehicle.heading_system)
    for i in range(many_rows.ids.size):
        own = cautious if many_rows.ids[i] in (0, 3) else ctx.vehicle.heading_system
        alone = guidance_update(_row(many_rows, i), leader_nav[[i]], ctx.links, command, 600,
                                ctx.plan, own)
        np.testing.assert_array_equal(alone[0], batch[i])
    own_rows = np.isin(many_rows.ids, [0, 3])
    assert (batch[own_rows, HEADING_CMD] != plain[own_rows, HEADING_CMD]).any()
    np.testing.assert_array_equal(batch[~own_rows], plain[~own_rows])


def test_mission_links_equal_relink_with_everyone_alive(ctx):
    for topo in (ctx.topology, chain_topology(51, 25), chain_topology(40, 0)):
        fast = mission_links(topo, 27.0)
        slow = relink(topo, np.ones(topo.leaders.size, dtype=bool), 27.0)
        assert fast.root == slow.root
        for name in ("leaders", "side", "spacing_ft", "alive"):
            np.testing.assert_array_equal(getattr(fast, name), getattr(slow, name))


def chain_topology(n, leader):
    from agents import formation as F

    return F.build_topology(F.chain_leaders(n, leader), 24.0 * np.arange(n), 27.0)


SWARM = Path(__file__).resolve().parents[2] / "missions" / "swarm-100.yaml"


@pytest.fixture(scope="module")
def swarm():
    """swarm-100 (20 groups) after 3 s, and a board command with the groups' modes mixed."""
    c = engine.prepare(load_mission(SWARM).with_overrides(duration_s=10.0))
    state = engine.initial_state(c)
    for _ in range(3):
        state, _, _ = engine.run_period(state, c)
    return c, state


def test_multi_group_rows_alone_equal_the_batch(swarm):
    c, state = swarm
    rows, plan, links = state.rows, c.plan, c.links
    rng = np.random.default_rng(3)
    modes = rng.integers(0, 2, plan.n_groups).astype(np.int8)
    command = BoardCommand(0, *rng.uniform(-1, 1, (3, plan.n_vehicles)), modes)
    nav = rows.nav()
    leader_nav = nav[np.maximum(links.leaders[rows.ids], 0)]
    memory = guidance_update(rows, leader_nav, links, command, 300, plan,
                             c.vehicle.heading_system)
    assert set(memory[:, MODE]) == {MODE_CENTRALIZED, MODE_DECENTRALIZED}
    batch = VehicleRows(rows.ids, rows.dynamics, rows.controller, memory)
    moved, trace = control_period(batch, 300, 5, links.all_roots, plan, c.vehicle)
    for i in [0, 2, 7, 12, 47, 52, 99]:  # followers and group leaders of several groups
        one = _row(rows, i)
        alone_memory = guidance_update(one, leader_nav[[i]], links, command, 300, plan,
                                       c.vehicle.heading_system)
        np.testing.assert_array_equal(alone_memory[0], memory[i])
        alone, t1 = control_period(_row(batch, i), 300, 5, links.all_roots, plan, c.vehicle)
        np.testing.assert_array_equal(alone.dynamics[0], moved.dynamics[i])
        np.testing.assert_array_equal(t1.heading[:, 0], trace.heading[:, i])
    roots = links.all_roots
    decentralized_roots = roots[modes[plan.topology.group_of[roots]] == MODE_DECENTRALIZED]
    np.testing.assert_array_equal(memory[decentralized_roots, HEADING_CMD],
                                  plan.leader_command(300))


def test_root_mask_is_membership_for_few_and_many_rows():
    """Few rows compare all pairs, many go through np.isin: the same mask either way."""
    from agents import vehicle_step as V

    rng = np.random.default_rng(5)
    for n, g in [(0, 3), (1, 1), (1, 0), (5, 2), (9, 4), (3000, 2), (20000, 600)]:
        ids = np.sort(rng.choice(max(n * 2, 1), size=n, replace=False)).astype(np.int64)
        roots = rng.integers(0, max(n * 2, 1), size=g)
        got = V.root_mask(ids, roots)
        assert got.dtype == bool and np.array_equal(got, np.isin(ids, roots)), (n, g)
    assert V.root_mask(np.array([3, 4]), 4).tolist() == [False, True]
