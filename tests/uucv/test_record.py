"""One record for every run: RunRecord makes the same result from the same pieces however they
arrive (one batch per period as ``uucv sim`` gives them, or one vehicle at a time over the
wire in any order, as the world node gets them), and it owns the order of the events."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uucv import engine
from uucv.mission import load_mission
from uucv.record import files
from uucv.record.collect import RunRecord
from uucv.runtime import wire as W
from uucv.runtime.spec import RunSpec

ROOT = Path(__file__).resolve().parents[2]
TWO_GROUPS = ROOT / "missions" / "swarm-100.yaml"


def _pieces(mission):
    """Every period of the in-process run: (before, command, trace, after), and the end."""
    ctx = engine.prepare(mission)
    pieces = []
    state, interrupted = engine.drive(ctx, engine.initial_state(ctx),
                                      lambda *piece: pieces.append(piece))
    assert not interrupted
    return ctx, pieces, state


def _as_reports(spec, ids, trace, k0, k, state_rows, root) -> list[W.StateMsg]:
    """The period as the agents send it: one message per vehicle, through the codec."""
    edges = W.edges_by_vehicle(trace.edges)
    out = []
    for row, v in enumerate(ids.tolist()):
        msg = W.row_report(v, row, k, k0, state_rows[row], 0.0, 1.0, 0, trace, root, edges)
        out.append(W.decode_state(W.encode_state(spec.key, msg), spec.expect(), sender=v))
    return out


@pytest.mark.parametrize("path, duration", [(ROOT / "missions" / "paper.yaml", 4.0),
                                            (TWO_GROUPS, 3.0)])
def test_the_record_does_not_depend_on_how_the_pieces_arrive(tmp_path, path, duration):
    mission = load_mission(path).with_overrides(duration_s=duration)
    ctx, pieces, final = _pieces(mission)
    final_row = engine.final_row(final.rows, final.k, ctx.links.all_roots, ctx.plan)

    batched = RunRecord(ctx.plan)
    for before, command, trace, after in pieces:
        batched.add_period(before.k, before.board_mode, engine.board_modes(command),
                           before.rows.ids, trace, after.k)
    batched.add_final(final.k, final.rows.ids, *final_row)

    rng = np.random.default_rng(3)
    spec = RunSpec(mission, "test")
    scattered = RunRecord(ctx.plan)
    for before, command, trace, after in pieces:
        ids = before.rows.ids
        root = int(ids[np.flatnonzero(np.isin(ids, ctx.links.all_roots))[0]])
        reports = _as_reports(spec, ids, trace, before.k, after.k, after.rows.dynamics, root)
        order = rng.permutation(len(reports))
        for i in order:  # one vehicle at a time, in any order, the board's switch last
            for one_ids, one_trace, k0 in W.traces_of([reports[i]]):
                scattered.add_trace(one_ids, one_trace, k0)
        scattered.mode_switches(before.k, before.board_mode, engine.board_modes(command))
        scattered.steps_done = after.k
    scattered.add_final(final.k, final.rows.ids, *final_row)

    info = engine.run_info(mission)
    a = batched.result(ctx.fields, field_size_ft=mission.field.size_ft, run_info=info,
                       interrupted=False)
    b = scattered.result(ctx.fields, field_size_ft=mission.field.size_ft, run_info=info,
                         interrupted=False)
    assert a.events == b.events
    assert any(e["kind"] == "mode_switch" for e in a.events)
    for name in ("t", "states", "heading_cmd", "speed_cmd", "mode", "fine_leader_yaw"):
        assert getattr(a, name).tobytes() == getattr(b, name).tobytes(), name
    for writer, name in ((files.write_trajectories, "trajectories.csv"),
                         (files.write_summary, "summary.json")):
        (tmp_path / "a").mkdir(exist_ok=True)
        (tmp_path / "b").mkdir(exist_ok=True)
        writer(a, tmp_path / "a" / name)
        writer(b, tmp_path / "b" / name)
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_the_record_orders_its_events():
    """Events recorded in any order come out by time, then the switch, boundary arrivals and
    the rest, each kind by vehicle; the interruption goes at the last step recorded."""
    mission = load_mission(ROOT / "missions" / "paper.yaml").with_overrides(duration_s=2.0)
    record = RunRecord(engine.prepare(mission).plan)
    record.event(1.0, "vehicle_lost", vehicle=3, reason="r")
    record.event(1.0, "boundary", vehicle=4)
    record.event(1.0, "boundary", vehicle=1)
    record.event(0.5, "rules_reloaded", vehicle=2, detail="d")
    record.mode_switches(100, 0, 1)
    record.steps_done = 150
    kinds = [(e["t"], e["kind"], e.get("vehicle")) for e in
             record.ordered_events(interrupted=True)]
    assert kinds == [(0.5, "rules_reloaded", 2), (1.0, "mode_switch", None),
                     (1.0, "boundary", 1), (1.0, "boundary", 4), (1.0, "vehicle_lost", 3),
                     (1.5, "interrupted", None)]


def test_vehicles_lost_before_their_first_row_keep_the_start_sides_of_the_links():
    """Vehicles 2 (the leader) and 3 lost before any of their rows was recorded (a loaded
    machine: their processes never reported): the survivors' links and sides are the
    mission's, not guessed from rows the lost vehicles never had."""
    mission = load_mission(ROOT / "missions" / "paper.yaml").with_overrides(duration_s=2.0)
    ctx = engine.prepare(mission)
    record = RunRecord(ctx.plan)
    start = engine.initial_state(ctx)
    survivors = np.array([0, 1, 4])
    rows = start.vehicles[survivors]
    for k in (0, ctx.plan.steps_per_output):
        record.add_row(k, survivors, rows, np.zeros(3), np.full(3, 1.5), np.zeros(3, np.int8))
    record.steps_done = ctx.plan.steps_per_output
    for v in (2, 3):
        record.event(0.0, "vehicle_lost", vehicle=v, reason="silent")
    result = record.result(None, field_size_ft=mission.field.size_ft, run_info={},
                           interrupted=True)
    s = result.summary
    assert [e["vehicle"] for e in s["lost_vehicles"]] == [2, 3]
    spacing = mission.formation.params.desired_spacing_ft
    assert s["links"] == [[0, 1, spacing], [4, 1, 3 * spacing]]
    assert s["final_spacing_ft"] == pytest.approx([24.0, 72.0], abs=1e-3)  # abreast, 24 ft
