"""Many runs of a sweep stepped as ONE batch over the vehicle axis (issue 11).

A small mission is dominated by numpy's per-call cost, so the runs of a sweep that differ only
in their seeds are stacked: run r's vehicles are rows ``r * n .. r * n + n - 1`` of one batch,
each run's groups are groups of the batch (its own board state, its own switch), and each row
reads its own run's terrain and friction (``world.field_batch.FieldBatch``, bit-identical to
the run's own fields).  Every run keeps its own :class:`uucv.record.RunRecord`, so its
``summary.json`` metrics, and its results.csv row, are those of the run alone.

Runs batch together when their validated missions are equal but for the seeds (same field
grid, dt, duration, vehicle, controller, rules, formation); the others run one at a time
(:func:`uucv.sweep.run_one`), and so does a batch that fails (each run then gets its own row
and error).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from agents.board_step import BoardCommand, initial_modes
from agents.formation import Topology
from agents.guidance import Plan, mission_links
from agents.vehicle_step import (
    RulesByVehicle,
    Trace,
    VehicleConfig,
    VehicleRows,
    final_row,
)
from uucv_common.errors import UucvError

#: Runs per batch by default: 5-vehicle runs cost about the same per step up to a few
#: hundred rows (docs/benchmarks.md, sweeps).
DEFAULT_BATCH = 32


def _seedless(mission):
    """The mission with its seeds blanked: what two runs must share to be batched."""
    field = dataclasses.replace(mission.field, terrain_seed=0, friction_seed=0)
    return dataclasses.replace(mission, seed=0, field=field)


def compatible_groups(missions: Sequence[Any]) -> list[list[int]]:
    """Indices of the missions, grouped so that each group can be stepped as one batch."""
    groups: list[tuple[Any, list[int]]] = []
    for i, m in enumerate(missions):
        key = _seedless(m)
        for other, members in groups:
            if other == key:
                members.append(i)
                break
        else:
            groups.append((key, [i]))
    return [members for _, members in groups]


def run_batch(mission_path: str, specs: Sequence[Any], duration_s: float | None = None
              ) -> list[dict]:
    """The rows of ``specs`` (in order), compatible runs stepped together."""
    from uucv import sweep

    rows: list[dict | None] = [None] * len(specs)
    missions, ok = [], []
    for i, spec in enumerate(specs):
        try:
            missions.append(sweep.mission_of(mission_path, spec, duration_s))
            ok.append(i)
        except UucvError:
            rows[i] = sweep.run_one(mission_path, spec, duration_s)  # its own error row
    for members in compatible_groups(missions):
        idx = [ok[j] for j in members]
        if len(idx) > 1:
            try:
                results = run_together([missions[j] for j in members])
            except Exception:  # noqa: BLE001 - fall back: each run its own row and error
                results = None
            if results is not None:
                for i, result in zip(idx, results, strict=True):
                    rows[i] = _row(mission_path, specs[i], result)
                continue
        for i in idx:
            rows[i] = sweep.run_one(mission_path, specs[i], duration_s)
    return rows  # type: ignore[return-value]


def _row(mission_path: str, spec, result) -> dict:
    from uucv import sweep

    row = {"mission_file": str(mission_path), "seed": spec.seed,
           "overrides": spec.overrides_text, "status": "ok", "error": ""}
    row.update(sweep.flatten_summary(result.summary))
    return row


@dataclasses.dataclass(frozen=True)
class _Batch:
    """R runs of one mission (n vehicles, G groups each) as one formation of R*G groups."""

    missions: list
    fields: list  # world.fields.Fields of each run
    batch_fields: object  # the batch's (world.field_batch.FieldBatch per field)
    plans: list  # each run's own Plan
    plan: Plan  # the batch's
    config: VehicleConfig
    n: int
    groups: int

    def rows_of(self, r: int) -> slice:
        return slice(r * self.n, (r + 1) * self.n)


def stack_topology(topo: Topology, runs: int) -> Topology:
    """``runs`` copies of a run's topology, run r's vehicles offset by ``r * n``."""
    n = topo.leaders.size
    offsets = np.repeat(np.arange(runs, dtype=np.int64) * n, n)
    leaders = np.tile(topo.leaders, runs)
    leaders = np.where(leaders < 0, -1, leaders + offsets)
    g = topo.n_groups
    group = np.tile(topo.group_of, runs) + np.repeat(np.arange(runs) * g, n)
    roots = np.tile(topo.group_roots, runs) + np.repeat(np.arange(runs) * n, g)
    return Topology(int(roots[0]), leaders, np.tile(topo.side, runs),
                    np.tile(topo.target_offset_ft, runs), group, roots)


def _prepare(missions: list) -> _Batch:
    from uucv import engine
    from uucv.engine import controller_config, heading_rules
    from world.field_batch import FieldBatch
    from world.fields import Fields

    runs, first = len(missions), missions[0]
    fields = [engine.build_fields(m) for m in missions]
    plans = [Plan.from_mission(m) for m in missions]
    n, g = first.n_vehicles, first.n_groups
    member = np.repeat(np.arange(runs), n)
    batch_fields = Fields(terrain=FieldBatch([f.terrain for f in fields], member),
                          friction=FieldBatch([f.friction for f in fields], member))
    own = plans[0].group_coefficients or (plans[0].heading_coefficients,) * g
    plan = dataclasses.replace(plans[0], topology=stack_topology(plans[0].topology, runs),
                               group_coefficients=tuple(own) * runs)
    rules = heading_rules(first)
    if isinstance(rules, RulesByVehicle):
        rules = RulesByVehicle(rules.default, {r * n + k: s for r in range(runs)
                                               for k, s in rules.own.items()})
    config = VehicleConfig(controller_config(first), rules, first.vehicle, batch_fields,
                           first.kernel)
    return _Batch(missions, fields, batch_fields, plans, plan, config, n, g)


def _initial_rows(batch: _Batch) -> VehicleRows:
    from uucv.engine import initial_rows

    parts = [initial_rows(m, np.arange(batch.n), f, batch.config.controller)
             for m, f in zip(batch.missions, batch.fields, strict=True)]
    return VehicleRows(np.arange(batch.n * len(parts)),
                       np.concatenate([p.dynamics for p in parts]),
                       np.concatenate([p.controller for p in parts]),
                       np.concatenate([p.memory for p in parts]))


def _run_modes(modes, batch: _Batch, r: int):
    """Run r's board mode(s) out of the batch's int8[R*G]."""
    own = np.asarray(modes)[r * batch.groups:(r + 1) * batch.groups]
    return int(own[0]) if batch.groups == 1 else own.copy()


def _run_command(command: BoardCommand, batch: _Batch, r: int) -> BoardCommand:
    sl = batch.rows_of(r)
    modes = _run_modes(command.modes, batch, r)
    if batch.groups == 1:
        return BoardCommand(modes, command.heading[sl], command.speed[sl], command.dy[sl])
    return BoardCommand(int(np.all(modes == 1)), command.heading[sl], command.speed[sl],
                        command.dy[sl], modes)


def _run_trace(trace: Trace, batch: _Batch, r: int) -> Trace:
    sl = batch.rows_of(r)
    lo, hi = sl.start, sl.stop
    edges = tuple((k, v - lo) for k, v in trace.edges if lo <= v < hi)
    return Trace(trace.steps, trace.states[:, sl], trace.heading[:, sl], trace.speed[:, sl],
                 trace.mode[:, sl], trace.root_yaw[:, r] if trace.root_yaw.size else
                 trace.root_yaw, edges)


def run_together(missions: list) -> list:
    """Step compatible missions as one batch; each run's :class:`RunResult`, in order.

    The batch is one run of the engine (:func:`uucv.engine.drive`) whose periods are split
    into each run's own :class:`uucv.record.RunRecord`.
    """
    from uucv import engine
    from uucv.record import RunRecord

    batch = _prepare(missions)
    plan = batch.plan
    links = mission_links(plan.topology, plan.params.desired_spacing_ft)
    sample = np.array([r * batch.n + p.topology.leader for r, p in enumerate(batch.plans)])
    ctx = engine.RunContext(missions[0], batch.batch_fields, batch.config, plan, links, sample)
    records = [RunRecord(p) for p in batch.plans]
    local_ids = np.arange(batch.n)

    def on_period(before, command, trace, after) -> None:
        for r, record in enumerate(records):
            own = _run_command(command, batch, r)
            record.add_period(before.k, _run_modes(before.board_mode, batch, r),
                              engine.board_modes(own), local_ids, _run_trace(trace, batch, r),
                              after.k)

    start = engine.RunState(0, _initial_rows(batch), initial_modes(plan))
    state, interrupted = engine.drive(ctx, start, on_period)
    if interrupted:
        raise KeyboardInterrupt
    final = final_row(state.rows, state.k, links.all_roots, plan)
    results = []
    for r, (record, m) in enumerate(zip(records, missions, strict=True)):
        sl = batch.rows_of(r)
        record.add_final(state.k, local_ids, *(a[sl] for a in final))
        results.append(record.result(batch.fields[r], field_size_ft=m.field.size_ft,
                                     run_info=engine.run_info(m), interrupted=False))
    return results
