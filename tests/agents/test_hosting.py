"""The agent hosts' pure helpers: --ids syntax, the split, whom a host watches."""

from __future__ import annotations

import numpy as np
import pytest

from agents.guidance import vehicles_to_watch
from uucv.runtime.launch import default_processes
from uucv.runtime.spec import format_ids, parse_ids, split_ids
from uucv_common.errors import UucvError


def test_parse_ids_reads_ranges_and_lists():
    assert parse_ids("0-4", 10).tolist() == [0, 1, 2, 3, 4]
    assert parse_ids("7, 0-2,1", 10).tolist() == [0, 1, 2, 7]
    assert parse_ids("9", 10).tolist() == [9]
    for text in ("0-10", "a", "3-1", "-1", ""):
        with pytest.raises(UucvError, match="--ids"):
            parse_ids(text, 10)


def test_format_ids_round_trips():
    for ids in ([0], [0, 1, 2], [0, 2, 3, 4, 9], list(range(100))):
        assert parse_ids(format_ids(ids), 100).tolist() == ids
    assert format_ids([0, 1, 2, 5, 7, 8]) == "0-2,5,7-8"


def test_split_covers_every_vehicle_once_in_balanced_blocks():
    for n, p in [(9, 1), (9, 2), (9, 7), (10_000, 2), (5, 5)]:
        blocks = split_ids(n, p)
        assert len(blocks) == p
        assert np.concatenate(blocks).tolist() == list(range(n))
        sizes = [b.size for b in blocks]
        assert max(sizes) - min(sizes) <= 1
    with pytest.raises(UucvError, match="--processes: expected 1..5"):
        split_ids(5, 0)


def test_default_is_one_process_per_vehicle_then_one_host_per_core():
    assert default_processes(5, cores=2) == 5
    assert default_processes(16, cores=2) == 16
    assert default_processes(17, cores=2) == 2
    assert default_processes(10_000, cores=2) == 2
    assert default_processes(10_000, cores=1) == 1
    assert default_processes(100, cores=16) == 100


def _watch_brute_force(leaders, root, ids):
    out = set()
    for v in ids:
        k = int(leaders[v])
        while k >= 0:
            out.add(k)
            k = int(leaders[k])
    out |= {root} | {int(v) for v in np.flatnonzero(leaders == root)}
    return sorted(out - set(ids))


def test_vehicles_to_watch_matches_walking_every_chain():
    rng = np.random.default_rng(3)
    for _ in range(30):
        n = int(rng.integers(2, 60))
        order = rng.permutation(n)  # a random tree: each vehicle follows one earlier in order
        leaders = np.full(n, -1)
        for i in range(1, n):
            leaders[order[i]] = order[rng.integers(0, i)]
        ids = np.sort(rng.choice(n, size=int(rng.integers(1, n + 1)), replace=False))
        got = vehicles_to_watch(leaders, int(order[0]), ids).tolist()
        assert got == _watch_brute_force(leaders, int(order[0]), ids.tolist())


def test_threaded_control_period_has_the_bits_of_one_call():
    from concurrent.futures import ThreadPoolExecutor

    from agents.vehicle_step import control_period
    from uucv import engine
    from uucv.mission import load_mission

    mission = load_mission("missions/nine_abreast.yaml").with_overrides(duration_s=2.0)
    ctx = engine.prepare(mission)
    state, _ = engine.guidance_instant(engine.initial_state(ctx), ctx)
    plan = ctx.plan
    root = ctx.links.root
    saved = engine.MIN_ROWS_PER_THREAD
    engine.MIN_ROWS_PER_THREAD = 1  # nine rows: let every block have its own thread
    try:
        with ThreadPoolExecutor(3) as pool:
            got_rows, got = engine.threaded_control_period(state.rows, 0, 100, root, plan,
                                                            ctx.vehicle, pool, 3)
    finally:
        engine.MIN_ROWS_PER_THREAD = saved
    want_rows, want = control_period(state.rows, 0, 100, root, plan, ctx.vehicle)
    for name in ("ids", "dynamics", "controller", "memory"):
        assert np.array_equal(getattr(got_rows, name), getattr(want_rows, name))
    for name in ("steps", "states", "heading", "speed", "mode", "root_yaw"):
        assert getattr(got, name).tobytes() == getattr(want, name).tobytes(), name
    assert got.edges == want.edges
    assert want.root_yaw.size == 100


@pytest.mark.parametrize("sampled", [[4], [], [0, 8, 4]])
def test_threaded_control_period_samples_the_rows_it_is_told_as_one_call(monkeypatch, sampled):
    """An agent host samples the first group's leader (row 4 of nine, in the middle block),
    or none when it does not carry it; the threaded period's yaw is one call's, float[P, K]."""
    from concurrent.futures import ThreadPoolExecutor

    from agents.vehicle_step import control_period
    from uucv import engine
    from uucv.mission import load_mission

    mission = load_mission("missions/nine_abreast.yaml").with_overrides(duration_s=2.0)
    ctx = engine.prepare(mission)
    state, _ = engine.guidance_instant(engine.initial_state(ctx), ctx)
    sample = np.array(sampled, dtype=np.intp)
    monkeypatch.setattr(engine, "MIN_ROWS_PER_THREAD", 1)  # nine rows, three blocks
    with ThreadPoolExecutor(3) as pool:
        got_rows, got = engine.threaded_control_period(
            state.rows, 0, 100, ctx.links.root, ctx.plan, ctx.vehicle, pool, 3,
            sample_yaw=sample)
    want_rows, want = control_period(state.rows, 0, 100, ctx.links.root, ctx.plan,
                                     ctx.vehicle, sample_yaw=sample)
    assert np.array_equal(got_rows.dynamics, want_rows.dynamics)
    assert got.root_yaw.shape == want.root_yaw.shape == ((100, len(sampled)) if sampled
                                                          else (0,))
    assert got.root_yaw.tobytes() == want.root_yaw.tobytes()
    assert got.states.tobytes() == want.states.tobytes() and got.edges == want.edges
