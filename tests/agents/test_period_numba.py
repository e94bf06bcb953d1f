"""The compiled control period (agents.period_numba) against the step-by-step loop over the
same numba kernel: the same bits for every row, output row, sampled yaw and boundary arrival."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")

from agents import period_numba as pn  # noqa: E402
from agents.kernels import compiled_period  # noqa: E402
from agents.vehicle_step import (  # noqa: E402
    HEADING_CMD,
    MODE,
    SPEED_CMD,
    VehicleRows,
    compiled_control_period,
    control_period,
    stepped_control_period,
)
from uucv import engine  # noqa: E402
from uucv.mission import load_mission  # noqa: E402
from world import state as S  # noqa: E402
from world.errors import WorldError  # noqa: E402

MISSIONS = Path(__file__).resolve().parents[2] / "missions"


def _context(name: str):
    mission = load_mission(MISSIONS / name).with_overrides(duration_s=20.0, kernel="numba")
    ctx = engine.prepare(mission)
    state = engine.initial_state(ctx)
    for _ in range(3):
        state, _, _ = engine.run_period(state, ctx)
    return ctx, state


@pytest.fixture(scope="module")
def paper():
    return _context("paper.yaml")


@pytest.fixture(scope="module")
def swarm():
    return _context("swarm-100.yaml")


def random_rows(state, rng, n: int, *, x_max: float | None = None) -> VehicleRows:
    """``n`` rows drawn from ``state``'s vehicles in jittered states and commands; with
    ``x_max`` a quarter of them heading for the field's +X boundary, a few feet from it."""
    pick = rng.integers(0, state.rows.ids.size, n)
    dyn = state.rows.dynamics[pick].copy()
    dyn[:, S.X] += rng.uniform(-20, 20, n)
    dyn[:, S.YAW] += rng.uniform(-0.5, 0.5, n)
    dyn[:, S.U] = rng.uniform(0.0, 2.0, n)
    dyn[:, S.R] = rng.uniform(-0.2, 0.2, n)
    memory = state.rows.memory[pick].copy()
    memory[:, MODE] = rng.integers(0, 2, n)
    memory[:, HEADING_CMD] = rng.uniform(-1, 1, n)
    memory[:, SPEED_CMD] = rng.uniform(0.5, 2.0, n)
    if x_max is not None:
        edge = rng.random(n) < 0.25
        dyn[edge, S.X] = x_max - rng.uniform(0.05, 2.0, edge.sum())
        dyn[edge, S.YAW] = rng.uniform(-0.3, 0.3, edge.sum())
        dyn[edge, S.U] = 2.0
        memory[edge, HEADING_CMD] = 0.0
        memory[edge, SPEED_CMD] = 2.0
    return VehicleRows(state.rows.ids[pick], dyn, state.rows.controller[pick].copy(), memory)


def assert_same_period(got, expected) -> None:
    """Rows and trace equal to the bit (values, shapes and dtypes)."""
    (rows, trace), (rows_ref, trace_ref) = got, expected
    for name in ("ids", "dynamics", "controller", "memory"):
        a, b = getattr(rows, name), getattr(rows_ref, name)
        assert a.dtype == b.dtype and np.array_equal(a, b), name
    for field in dataclasses.fields(trace):
        a, b = getattr(trace, field.name), getattr(trace_ref, field.name)
        if field.name == "edges":
            assert a == b
        else:
            assert a.dtype == b.dtype and a.shape == b.shape, field.name
            assert np.array_equal(a, b), field.name


def test_the_numba_kernel_steps_its_periods_compiled(paper):
    ctx, _ = paper
    assert compiled_period("numba", ctx.vehicle.controller) is pn.run_period
    assert compiled_period("numpy", ctx.vehicle.controller) is None


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_compiled_period_is_the_stepped_period_bit_for_bit(paper, seed):
    ctx, state = paper
    rng = np.random.default_rng(seed)
    x_max = ctx.fields.terrain.x_range[1]
    rows = random_rows(state, rng, int(rng.integers(1, 60)), x_max=x_max)
    k0, n_steps = int(rng.integers(0, 1500)), int(rng.integers(1, 260))
    roots = ctx.links.all_roots
    args = (rows, k0, n_steps, roots, ctx.plan, ctx.vehicle)
    compiled = control_period(*args)
    stepped = stepped_control_period(*args)
    assert_same_period(compiled, stepped)
    assert not np.array_equal(compiled[0].dynamics, rows.dynamics)  # the rows moved
    sample = rng.integers(0, rows.ids.size, 3)
    assert_same_period(control_period(*args, sample_yaw=sample),
                       stepped_control_period(*args, sample_yaw=sample))


def test_boundary_arrivals_and_output_rows_are_those_of_the_steps(paper):
    ctx, state = paper
    rows = random_rows(state, np.random.default_rng(7), 40,
                       x_max=ctx.fields.terrain.x_range[1])
    args = (rows, 1037, 250, ctx.links.all_roots, ctx.plan, ctx.vehicle)
    compiled, stepped = control_period(*args), stepped_control_period(*args)
    assert_same_period(compiled, stepped)
    trace = compiled[1]
    assert len(trace.edges) >= 3  # vehicles reached the boundary during the period
    assert trace.steps.tolist() == [1100, 1200]  # output instants inside the period


def test_a_group_leader_alone_and_every_group_of_a_swarm(paper, swarm):
    ctx, state = paper
    leader = int(ctx.links.root)
    one = VehicleRows(*(np.ascontiguousarray(a[[leader]]) for a in (
        state.rows.ids, state.rows.dynamics, state.rows.controller, state.rows.memory)))
    args = (one, 300, 100, ctx.links.all_roots, ctx.plan, ctx.vehicle)
    assert_same_period(control_period(*args), stepped_control_period(*args))
    assert control_period(*args)[1].root_yaw.shape == (100,)
    sctx, sstate = swarm
    args = (sstate.rows, 300, 100, sctx.links.all_roots, sctx.plan, sctx.vehicle)
    assert_same_period(control_period(*args), stepped_control_period(*args))


def test_the_group_leaders_headings_of_a_period_are_those_of_each_step(swarm):
    ctx, _ = swarm
    roots = ctx.links.all_roots
    table = ctx.plan.root_commands_over(roots, 1234, 57)
    for step in range(57):
        assert np.array_equal(table[step], ctx.plan.root_commands(roots, 1234 + step))


def test_non_finite_forces_raise_the_stepped_loops_error(paper):
    ctx, state = paper
    memory = state.rows.memory.copy()
    memory[3, SPEED_CMD] = np.nan
    rows = VehicleRows(state.rows.ids, state.rows.dynamics, state.rows.controller, memory)
    args = (rows, 300, 10, ctx.links.all_roots, ctx.plan, ctx.vehicle)
    with pytest.raises(WorldError) as stepped:
        stepped_control_period(*args)
    with pytest.raises(WorldError) as compiled:
        compiled_control_period(pn.run_period, *args)
    assert str(compiled.value) == str(stepped.value)
    assert "vehicle 3: non-finite force" in str(compiled.value)


def test_an_edit_of_a_kernel_file_is_a_new_cache_entry(paper):
    """The cached period embeds the code of the kernels it calls: their files' digest is part
    of numba's cache key (a closure cell), so an edit of them compiles it again."""
    ctx, state = paper
    control_period(state.rows, 300, 2, ctx.links.all_roots, ctx.plan, ctx.vehicle)
    a, b = pn._make_period("digest a"), pn._make_period("digest b")
    sig = pn._period.signatures[0]
    codegen = pn._period.targetctx.codegen()
    key_a = a._cache._index_key(sig, codegen)
    assert key_a != b._cache._index_key(sig, codegen)
    assert key_a == pn._make_period("digest a")._cache._index_key(sig, codegen)


WARM_UP = """
import sys
from pathlib import Path
from uucv import engine
from uucv.mission import load_mission
from agents import period_numba as pn
mission = load_mission(Path(sys.argv[1])).with_overrides(duration_s=2.0, kernel="numba")
engine.warm_up(mission)
after_warm_up = len(pn._period.signatures)
ctx = engine.prepare(mission)
engine.run_period(engine.initial_state(ctx), ctx)
print(after_warm_up, len(pn._period.signatures))
"""


def test_warm_up_compiles_the_period_with_a_runs_argument_types():
    """What ``uucv run`` compiles before it forks is what its processes then call (in a fresh
    interpreter: nothing compiled before the warm-up)."""
    import os
    import subprocess
    import sys

    root = MISSIONS.parent
    env = dict(os.environ, PYTHONPATH=str(root))
    out = subprocess.run([sys.executable, "-c", WARM_UP, str(MISSIONS / "paper.yaml")],
                         cwd=root, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["1", "1"]
