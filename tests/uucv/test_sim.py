"""The reference run on the paper's mission: determinism, hand-checked first commands, targets."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from agents import formation as F
from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED
from uucv import engine
from uucv.mission import load_mission
from world import state as S

PAPER = Path(__file__).resolve().parents[2] / "missions" / "paper.yaml"


@pytest.fixture(scope="module")
def paper():
    return load_mission(PAPER)


@pytest.fixture(scope="module")
def run_seed(paper):
    """Cached runs: (seed, duration, trim) -> RunResult."""
    cache = {}

    def get(seed, duration, trim=False):
        key = (seed, duration, trim)
        if key not in cache:
            m = paper.with_overrides(seed=seed, duration_s=duration)
            if trim:
                f = m.formation
                p = dataclasses.replace(f.params, trim_enabled=True)
                m = dataclasses.replace(m, formation=dataclasses.replace(f, params=p))
            cache[key] = engine.run(m)
        return cache[key]

    return get


#: Run length of the tests, s: long enough for the targets (settling within a few seconds).
TEST_S = 60.0


def test_record_shapes_and_start(run_seed, paper):
    res = run_seed(1, TEST_S)
    assert res.t.shape == (61,) and res.t[0] == 0.0 and res.t[-1] == pytest.approx(TEST_S)
    assert res.states.shape == (61, 5, S.WIDTH)
    assert res.heading_cmd.shape == res.speed_cmd.shape == res.mode.shape == (61, 5)
    assert res.mode.dtype == np.int8
    assert res.fine_t.shape == res.fine_leader_yaw.shape == (6000,)
    x0, y0 = paper.start_positions()
    np.testing.assert_array_equal(res.states[0, :, S.X], x0)
    np.testing.assert_array_equal(res.states[0, :, S.Y], y0)
    assert res.leader == 2 and list(res.leaders) == [1, 2, -1, 2, 3]
    z = res.fields.terrain.height(res.states[:, :, S.X], res.states[:, :, S.Y])
    np.testing.assert_allclose(res.states[:, :, S.Z], z, atol=1e-9)


def test_first_guidance_step_is_the_central_board_by_hand(run_seed):
    res = run_seed(1, TEST_S)
    # dL = (-6, -3, 0, 3, 6) ft, Lh_0 = 2 ft: the outmost head off at atan(3), at V_max.
    assert res.mode[0, 0] == MODE_CENTRALIZED
    np.testing.assert_allclose(res.heading_cmd[0], [-math.atan(3), -math.atan(1.5), 0.0,
                                                    math.atan(1.5), math.atan(3)], atol=1e-12)
    lh = np.hypot([6.0, 3.0, 0.0, 3.0, 6.0], 2.0)
    np.testing.assert_allclose(res.speed_cmd[0], 2.0 * lh / lh.max())


def test_run_is_deterministic_and_equals_the_pure_step_loop(run_seed, paper):
    """A fresh context stepped by hand reproduces the recorded run bit for bit."""
    res = run_seed(1, TEST_S)
    ctx = engine.prepare(paper.with_overrides(seed=1, duration_s=10.0))
    state = engine.initial_state(ctx)
    for _ in range(10):
        state, _, _ = engine.run_period(state, ctx)
    assert state.k == 1000
    np.testing.assert_array_equal(state.vehicles, res.states[10])


def test_the_last_row_is_at_the_duration(paper):
    """--duration 2.5 with a 1 s output period ends the record at t = 2.5 s."""
    res = engine.run(paper.with_overrides(duration_s=2.5))
    np.testing.assert_array_equal(res.t, [0.0, 1.0, 2.0, 2.5])
    assert res.summary["duration_s"] == 2.5 and res.fine_t.shape == (250,)
    assert np.isfinite(res.states).all() and np.isfinite(res.heading_cmd).all()


def test_seed_changes_the_field(run_seed, paper):
    a = engine.build_fields(paper.with_overrides(seed=1))
    b = engine.build_fields(paper.with_overrides(seed=2))
    x, y = np.meshgrid(np.linspace(0, 500, 11), np.linspace(0, 300, 7))
    assert not np.array_equal(a.terrain.height(x, y), b.terrain.height(x, y))
    assert not np.array_equal(a.friction.value(x, y), b.friction.value(x, y))
    h = a.terrain.height(*np.meshgrid(np.linspace(0, 500, 101), np.linspace(0, 300, 61)))
    assert h.min() >= -1e-9 and h.max() <= 30.0 + 1e-9


@pytest.mark.parametrize("seed", [1, 7, 13])
def test_paper_targets_on_a_few_seeds(run_seed, seed):
    """The reproduction targets over 60 s (last half 30-60 s); benchmarks/paper_seeds.py runs
    240 s."""
    res = run_seed(seed, TEST_S)
    s = res.summary
    assert s["mode_switches"] == 1 and s["switch_time_s"] <= 20.0, s
    switch = np.flatnonzero(res.mode[:, 0] == MODE_DECENTRALIZED)[0]
    assert np.all(res.mode[switch:] == MODE_DECENTRALIZED)
    assert s["settling_time_s"] is not None and s["settling_time_s"] <= 60.0, s
    assert s["spacing_error_rms_ft"] <= 0.5 and s["spacing_error_max_ft"] <= 1.5, s
    assert s["leader_heading_rms_deg"] <= 2.0, s
    assert s["vehicles_inside_field"] is True
    assert s["min_separation_ft"] > 20.0


def test_decentralized_followers_use_their_leaders_heading(run_seed):
    res = run_seed(1, TEST_S)
    k = np.flatnonzero(res.mode[:, 0] == MODE_DECENTRALIZED)[-1]
    leaders = np.array([1, 2, -1, 2, 3])
    yaw = res.states[k, :, S.YAW]
    offset = res.heading_cmd[k] - yaw[np.maximum(leaders, 0)]
    assert np.all(np.abs(offset[[0, 1, 3, 4]]) <= math.pi / 2 + 1e-12)
    np.testing.assert_allclose(res.speed_cmd[k, [0, 1, 3, 4]], 1.5)
    assert res.heading_cmd[k, 2] == pytest.approx(F.leader_heading(res.t[k], PAPER_COEFFS))


def test_interrupt_keeps_what_was_recorded(paper):
    def stop_at_5_s(k, total):
        if k >= 500:
            raise KeyboardInterrupt

    res = engine.run(paper.with_overrides(duration_s=10.0), progress=stop_at_5_s)
    assert res.summary["interrupted"] is True
    assert res.t[-1] == pytest.approx(5.0) and res.fine_t.shape == (500,)
    assert res.events[-1] == {"t": 5.0, "kind": "interrupted"}


PAPER_COEFFS = np.array([0, 0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, 1.93572e-13])


def test_along_track_trim_reduces_the_drift(run_seed):
    off = run_seed(7, TEST_S)
    on = run_seed(7, TEST_S, trim=True)
    assert on.summary["along_track_drift_max_ft"] < off.summary["along_track_drift_max_ft"]
    assert on.summary["spacing_error_max_ft"] <= 1.5


# --- uucv sim (the command line) ----------------------------------------------------------------


def test_cli_writes_trajectories_and_summary(tmp_path, capsys, monkeypatch):
    import json
    import sys

    from uucv.cli import main
    from uucv.record import files as record_files

    monkeypatch.setitem(sys.modules, "uucv.record.figures", None)  # figures unavailable: a message
    out = tmp_path / "run"
    code = main(["sim", str(PAPER), "--out", str(out), "--duration", "3", "--seed", "4"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "figures skipped: uucv.record.figures unavailable" in captured.err
    assert "sim [" in captured.err and "100%" in captured.err  # the progress bar
    assert "switch to decentralized" in captured.out
    header, numbers, modes = record_files.read_trajectories(out / "trajectories.csv")
    assert header == list(record_files.HEADER)
    assert numbers.shape == (4 * 5, 13)  # t = 0, 1, 2, 3 s; 5 vehicles
    np.testing.assert_array_equal(numbers[:5, 0], 0.0)
    np.testing.assert_array_equal(numbers[:5, 1], np.arange(5))
    np.testing.assert_allclose(numbers[:5, 3], [102.0, 126.0, 150.0, 174.0, 198.0])
    assert modes[0] == "centralized"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed"] == 4 and summary["duration_s"] == pytest.approx(3.0)
    for key in ("switch_time_s", "spacing_error_rms_ft", "spacing_error_max_ft",
                "settling_time_s", "leader_heading_rms_deg", "min_separation_ft",
                "vehicles_inside_field", "mode_switches", "along_track_drift_max_ft", "events"):
        assert key in summary


def test_cli_writes_the_figures(tmp_path, capsys):
    """With the plot extra, ``uucv sim`` writes the paper's three figures (a five-vehicle line
    is too short for the chain figure) and says nothing about them on stderr."""
    pytest.importorskip("matplotlib")
    from uucv.cli import main
    from uucv.record.figures import FIGURE_NAMES

    out = tmp_path / "run"
    code = main(["sim", str(PAPER), "--out", str(out), "--duration", "3", "--quiet"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    for name in FIGURE_NAMES:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert not (out / "chain_error.png").exists()
    assert "Traceback" not in captured.err and "skipped" not in captured.err


@pytest.mark.parametrize(
    ("argv", "message"),
    [(["--duration", "-2"], "--duration: expected seconds > 0"),
     (["--seed", "x"], "invalid int value"),
     (["--seed", "-1"], "--seed: expected an integer >= 0")],
)
def test_cli_bad_flags_are_one_line(tmp_path, capsys, argv, message):
    from uucv.cli import main

    code = main(["sim", str(PAPER), "--out", str(tmp_path / "o"), "--quiet", *argv])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1 and "Traceback" not in err


def test_cli_bad_mission_is_one_line(tmp_path, capsys):
    from uucv.cli import main

    bad = tmp_path / "bad.yaml"
    bad.write_text(PAPER.read_text().replace("count: 5", "count: five"))
    code = main(["sim", str(bad), "--out", str(tmp_path / "o"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert err == f"uucv: {bad}: formation.count: expected an integer, got 'five'\n"


def test_heading_system_matches_inputs_by_name(paper, tmp_path):
    import fuzzylang

    system = fuzzylang.load(paper.formation.rules)
    swapped = dataclasses.replace(system, inputs=system.inputs[::-1])
    path = tmp_path / "swapped.fz"
    path.write_text(fuzzylang.dumps(swapped))
    other = dataclasses.replace(paper, formation=dataclasses.replace(paper.formation, rules=path))
    x = np.random.default_rng(3).uniform([-1.2, -1.35], [1.2, 3.0], size=(50, 2))
    ours, theirs = engine.mission_heading_system(paper)(x), engine.mission_heading_system(other)(x)
    np.testing.assert_array_equal(ours, theirs)
    naive = fuzzylang.infer(fuzzylang.compile(fuzzylang.load(path)), x)[:, 0]
    assert not np.allclose(naive, ours)  # the file's order really is different
    # Table 3.1's sign: too far out (dY < 0) with a steady error turns a -Y follower to +Y.
    assert engine.mission_heading_system(paper)(np.array([[-0.6, 1.0]]))[0] > 0.3


def test_guidance_of_each_follower_alone_equals_the_batch(paper):
    """What the distributed runtime relies on: a follower's commands do not depend on the batch."""
    from agents.vehicle_step import VehicleRows, guidance_update

    ctx = engine.prepare(paper.with_overrides(duration_s=10.0))
    state = engine.initial_state(ctx)
    for _ in range(7):  # decentralized by now
        state, _, command = engine.run_period(state, ctx)
    assert command.mode == MODE_DECENTRALIZED
    batch, command = engine.guidance_instant(state, ctx)
    links, rows = ctx.links, state.rows
    nav = rows.nav()
    for k in range(5):
        alone = VehicleRows(rows.ids[[k]], rows.dynamics[[k]], rows.controller[[k]],
                            rows.memory[[k]])
        memory = guidance_update(alone, nav[[max(links.leaders[k], 0)]], links, command, 700,
                                 ctx.plan, ctx.vehicle.heading_system)
        np.testing.assert_array_equal(memory[0], batch.rows.memory[k])


def test_reaching_the_field_edge_is_an_event_not_a_crash(paper):
    start = dataclasses.replace(paper.formation, start_x_ft=496.0)
    res = engine.run(dataclasses.replace(paper, formation=start, duration_s=8.0))
    assert np.isfinite(res.states).all()
    assert res.states[:, :, S.X].max() <= 500.0
    kinds = [e["kind"] for e in res.events]
    assert "boundary" in kinds
    assert res.summary["vehicles_inside_field"] is False
