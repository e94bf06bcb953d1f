"""Many runs of one mission (seeds x parameter overrides) and their results table.

A sweep is a list of :class:`SweepPoint` (a seed and the ``--set`` overrides), each run with
``uucv.engine.run`` and summarized in one row of ``results.csv`` (the run's spec, its status and
every metric of its ``summary.json``).  A run that fails is a row with its error, not a
crashed sweep; a sweep started again into the same folder skips the runs it already has.
A run is the same run when its mission file (the resolved path), its validated mission
(``mission_digest``: every value after the overrides and ``--duration``, and the bytes of the
gains and rule files it names), its seed and its overrides are; anything else runs again.
A run cut short by Ctrl-C (or SIGTERM) is no row: the sweep stops, and a rerun runs it again.

Runs are dispatched by an executor: one at a time in this process, a pool of local
processes (``jobs``), or a dask.distributed cluster (``scheduler``: an address, or ``local``
for a LocalCluster on 127.0.0.1).  Whatever the executor, a run gives the same row as
``uucv sim`` of the same mission, seed and overrides would.

Runs in batches: a small mission is dominated by numpy's per-call cost, so the runs of a sweep
that differ only in their seeds are stacked into ONE run of the engine over the vehicle axis
(:func:`run_together`): run r's vehicles are rows ``r * n .. r * n + n - 1``, each run's groups
are groups of the batch (its own board state, its own switch), each row reads its own run's
terrain and friction (``world.field_batch.FieldBatch``, bit-identical to the run's own
fields), and every run keeps its own :class:`uucv.record.collect.RunRecord`, so its
results.csv row is that of the run alone.  Runs batch together when their validated missions
are equal but for the seeds; the others run one at a time (:func:`run_one`), and so does a
batch that fails (each run then gets its own row and error).
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import json
import math
import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.board_step import BoardCommand, initial_modes
from agents.comms import heard_instants, make_link
from agents.formation import Topology
from agents.guidance import Plan, mission_links
from agents.vehicle_step import (
    RulesByVehicle,
    Trace,
    VehicleConfig,
    VehicleRows,
    final_row,
)
from fuzzylang.errors import FuzzyError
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

    rows: list[dict | None] = [None] * len(specs)
    missions, ok = [], []
    for i, spec in enumerate(specs):
        try:
            missions.append(mission_of(mission_path, spec, duration_s))
            ok.append(i)
        except UucvError:
            rows[i] = run_one(mission_path, spec, duration_s)  # its own error row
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
            rows[i] = run_one(mission_path, specs[i], duration_s)
    return rows  # type: ignore[return-value]


def _row(mission_path: str, spec, result) -> dict:

    row = {"mission_file": str(mission_path), "seed": spec.seed,
           "overrides": spec.overrides_text, "status": "ok", "error": ""}
    row.update(flatten_summary(result.summary))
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


def batch_link(batch: _Batch):
    """The batch's underwater link (``agents.comms.Link``; None without a ``comms:``
    section): the runs' one link model over the stacked formation, each run's losses drawn
    from its own seed, so that each run hears what it hears alone."""
    from uucv.engine import link_of

    own = link_of(batch.missions[0], batch.plans[0])
    if own is None:
        return None
    model = dataclasses.replace(own.model, batch_seeds=tuple(m.seed for m in batch.missions))
    return make_link(model, batch.plan.topology.group_of, batch.plan.topology.leaders)


def run_together(missions: list) -> list:
    """Step compatible missions as one batch; each run's :class:`RunResult`, in order.

    The batch is one run of the engine (:func:`uucv.engine.drive`) whose periods are split
    into each run's own :class:`uucv.record.RunRecord`.
    """
    from uucv import engine
    from uucv.record.collect import RunRecord

    batch = _prepare(missions)
    plan = batch.plan
    links = mission_links(plan.topology, plan.params.desired_spacing_ft)
    sample = np.array([r * batch.n + p.topology.leader for r, p in enumerate(batch.plans)])
    link = batch_link(batch)
    ctx = engine.RunContext(missions[0], batch.batch_fields, batch.config, plan, links, sample,
                            link)
    records = [RunRecord(p) for p in batch.plans]
    local_ids = np.arange(batch.n)

    def on_period(before, command, trace, after) -> None:
        for r, record in enumerate(records):
            own = _run_command(command, batch, r)
            record.add_period(before.k, _run_modes(before.board_mode, batch, r),
                              engine.board_modes(own), local_ids, _run_trace(trace, batch, r),
                              after.k)
            if after.inbox is not None:
                record.add_heard(before.k, local_ids,
                                 heard_instants(after.inbox)[batch.rows_of(r)])

    rows = _initial_rows(batch)
    inbox = None if link is None else link.empty_inbox(rows.ids.size)
    start = engine.RunState(0, rows, initial_modes(plan), inbox)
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


RESULTS_FILE = "results.csv"
#: Columns every row starts with; overrides and metrics follow.
SPEC_COLUMNS = ("mission_file", "mission_digest", "seed", "overrides", "status", "error")
#: Columns a results file must have to be read (one from before ``mission_digest`` is; its
#: rows then match no run, so they are kept and every run is made again).
_REQUIRED_COLUMNS = ("mission_file", "seed", "overrides", "status", "error")
#: Most runs one sweep may ask for (a typo like ``1-1000000000`` is refused, not started).
MAX_RUNS = 1_000_000
_RANGE = re.compile(r"^\s*(\d+)\s*(?:-\s*(\d+)\s*)?$")

#: ``progress(done, total, failed)``: called after every finished run.
SweepProgress = Callable[[int, int, int], None]


class SweepError(UucvError):
    """A sweep that cannot start: bad ``--seeds``, ``--set`` or results file."""


@dataclass(frozen=True)
class SweepPoint:
    """One point of a sweep: the mission's seed and the ``--set`` overrides (dotted keys)."""

    seed: int
    overrides: tuple[tuple[str, Any], ...] = ()

    @property
    def overrides_text(self) -> str:
        """The overrides as one canonical JSON object (the ``overrides`` column)."""
        return json.dumps(dict(self.overrides), sort_keys=True, separators=(",", ":"))


def parse_seeds(text: str) -> list[int]:
    """``"1-100"``, ``"3"``, ``"1-5,9,20-22"`` -> the seeds in order, each once."""
    seeds: list[int] = []
    for part in text.split(","):
        match = _RANGE.match(part)
        if not match:
            raise SweepError(f"--seeds: expected N, A-B or a comma-separated list of them, "
                             f"got {text!r}")
        low = int(match.group(1))
        high = int(match.group(2)) if match.group(2) is not None else low
        if high < low:
            raise SweepError(f"--seeds: range {low}-{high} is empty (write the lower seed first)")
        if high - low + 1 + len(seeds) > MAX_RUNS:
            raise SweepError(f"--seeds: more than {MAX_RUNS:,} runs; split the sweep")
        seeds.extend(range(low, high + 1))
    return list(dict.fromkeys(seeds))


def parse_overrides(items: Sequence[str]) -> tuple[tuple[str, Any], ...]:
    """``["formation.v_nom_ft_s=1.2", ...]`` -> ((key, value), ...), values read as YAML 1.2."""
    from uucv_common.errors import YamlError
    from uucv_common.strict_yaml import load_yaml

    parsed: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        key = key.strip()
        if not sep or not key or any(not part for part in key.split(".")):
            raise SweepError(f"--set: expected KEY=VALUE with a dotted mission key "
                             f"(formation.v_nom_ft_s=1.2), got {item!r}")
        if key in parsed:
            raise SweepError(f"--set {key}: given twice; keep one")
        if key == "seed":
            raise SweepError("--set seed: use --seeds for the seeds of a sweep")
        try:
            parsed[key] = load_yaml(raw, f"--set {key}") if raw.strip() else None
        except YamlError as exc:
            raise SweepError(str(exc)) from None
        if parsed[key] is None:
            raise SweepError(f"--set {key}: empty value")
    return tuple(parsed.items())


def split_values(raw: str) -> list[str]:
    """The values of ``--set KEY=A,B,C``: split at the commas outside brackets and quotes (a
    flow list ``[1, 2]`` is one value)."""
    parts, depth, quote, current = [], 0, "", []
    for ch in raw:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append("".join(current))
            current = []
            continue
        current.append(ch)
    parts.append("".join(current))
    return parts


def parse_override_grid(items: Sequence[str]) -> list[tuple[tuple[str, Any], ...]]:
    """``--set`` items to the sweep's grid of overrides: ``KEY=A,B,C`` gives one point per
    value, several such keys every combination (in the order given, the first slowest); a
    single value is one point, as :func:`parse_overrides` reads it."""
    import itertools

    keys, choices = [], []
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep:
            parse_overrides([item])  # its own error: not KEY=VALUE
        values = split_values(raw)
        if len(values) > 1 and any(not v.strip() for v in values):
            raise SweepError(f"--set {key.strip()}: an empty value in {raw!r}")
        parsed = [parse_overrides([f"{key}={v}"])[0] for v in values]
        if key.strip() in keys:
            raise SweepError(f"--set {key.strip()}: given twice; keep one")
        keys.append(key.strip())
        choices.append([value for _, value in parsed])
    grid = [tuple(zip(keys, combo, strict=True)) for combo in itertools.product(*choices)]
    if len(grid) > MAX_RUNS:
        raise SweepError(f"--set: more than {MAX_RUNS:,} combinations; split the sweep")
    return grid


def swept_keys(grid: Sequence[tuple[tuple[str, Any], ...]]) -> list[str]:
    """The ``--set`` keys whose value changes over the grid."""
    if not grid:
        return []
    return [key for i, (key, _) in enumerate(grid[0])
            if len({json.dumps(point[i][1], sort_keys=True) for point in grid}) > 1]


#: The metrics of a degradation table (``degradation.csv``), when present in the rows.
DEGRADATION_METRICS = ("switch_time_s", "spacing_error_rms_ft", "spacing_error_max_ft",
                       "settling_time_s", "follower_heading_rms_deg", "leader_heading_rms_deg",
                       "leader_data_age_mean_s", "min_separation_ft")
DEGRADATION_FILE = "degradation.csv"


def degradation_table(rows: Sequence[dict], keys: Sequence[str]) -> list[dict]:
    """One row per value of the swept ``keys`` (in the order first met): for each metric of
    :data:`DEGRADATION_METRICS` the median, quartiles, minimum and maximum over the seeds that
    ran (``ok``), and how many did."""
    groups: dict[str, list[dict]] = {}
    for row in rows:
        over = json.loads(row.get("overrides") or "{}")
        point = json.dumps({k: over.get(k) for k in keys}, sort_keys=True)
        groups.setdefault(point, []).append(row)
    table = []
    for point, members in groups.items():
        ok = [r for r in members if r.get("status") == "ok"]
        out: dict[str, Any] = dict(json.loads(point))
        out |= {"runs": len(members), "ok": len(ok)}
        for metric in DEGRADATION_METRICS:
            values = np.array([float(r[metric]) for r in ok
                               if str(r.get(metric, "")).strip() not in ("", "None")])
            values = values[np.isfinite(values)]
            if not any(metric in r for r in ok):
                continue
            for name, fn in (("median", np.median), ("q25", lambda v: np.quantile(v, 0.25)),
                             ("q75", lambda v: np.quantile(v, 0.75)), ("min", np.min),
                             ("max", np.max)):
                out[f"{metric}_{name}"] = float(fn(values)) if values.size else ""
            out[f"{metric}_n"] = int(values.size)
        table.append(out)
    return table


def write_degradation(path: Path, table: Sequence[dict]) -> None:
    """``degradation.csv`` (atomically), columns in the order of the first row."""
    from uucv_common.files import atomic_file

    columns = list(dict.fromkeys(c for row in table for c in row))
    with atomic_file(path, newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        writer.writeheader()
        for row in table:
            writer.writerow({c: (f"{v:.6g}" if isinstance(v, float) else v)
                             for c, v in row.items()})


def apply_overrides(document: Any, overrides: Iterable[tuple[str, Any]], source: str) -> Any:
    """A copy of a mission document with each dotted key set (mappings made as needed)."""
    import copy

    doc = copy.deepcopy(document) if document is not None else {}
    for key, value in overrides:
        node = doc
        *parents, last = key.split(".")
        for i, part in enumerate(parents):
            if not isinstance(node, dict):
                raise SweepError(f"{source}: --set {key}: "
                                 f"{'.'.join(parents[:i]) or 'the document'} is not a mapping")
            node = node.setdefault(_key_in(node, part), {})
        if not isinstance(node, dict):
            raise SweepError(f"{source}: --set {key}: {'.'.join(parents)} is not a mapping")
        node[_key_in(node, last)] = value
    return doc


def _key_in(node: dict, part: str) -> Any:
    """The mapping key a dotted-key part names: a decimal index such as ``3`` in
    ``vehicles.3.rules`` is the integer key YAML reads from ``vehicles: {3: ...}`` (unless the
    mapping has the string key ``"3"``); any other part is a string."""
    if part in node or not (part.isascii() and part.isdigit()) or len(part) > 18 or (
            part != str(int(part))):
        return part
    return int(part)


def mission_of(mission_path: str | Path, spec: SweepPoint, duration_s: float | None = None):
    """The validated mission of one run: the file, its overrides, then the seed."""
    from uucv.mission import load_document, parse_mission

    path = Path(mission_path)
    document = apply_overrides(load_document(path), spec.overrides, str(path))
    mission = parse_mission(document, path)
    return mission.with_overrides(seed=spec.seed, duration_s=duration_s)


def run_one(mission_path: str, spec: SweepPoint, duration_s: float | None = None) -> dict:
    """Run one spec in this process: its row, ``status`` ``ok`` or ``failed`` (never raises
    for a run's own failure; KeyboardInterrupt still stops the sweep)."""
    from uucv import engine

    row: dict[str, Any] = {"mission_file": str(mission_path), "seed": spec.seed,
                           "overrides": spec.overrides_text, "status": "ok", "error": ""}
    try:
        result = engine.run(mission_of(mission_path, spec, duration_s))
    except (UucvError, FuzzyError) as exc:  # a rule file's error comes from fuzzylang
        return row | {"status": "failed", "error": str(exc).splitlines()[0]}
    except Exception as exc:  # noqa: BLE001 - a run's crash is its row, not the sweep's end
        return row | {"status": "failed", "error": f"{type(exc).__name__}: {exc}"}
    if result.summary.get("interrupted"):
        # engine.run turns Ctrl-C into a partial result; in a sweep a cut-short run is no
        # row (a rerun would take it for finished): stop the sweep instead.
        raise KeyboardInterrupt
    row.update(flatten_summary(result.summary))
    return row


#: Summary keys that describe the run rather than measure it (already in the spec columns).
_NOT_METRICS = {"mission_file", "seed"}


def flatten_summary(summary: dict) -> dict[str, Any]:
    """The summary's metrics as CSV cells: numbers and flags as they are, lists as JSON,
    a missing or non-finite value as an empty cell."""
    cells: dict[str, Any] = {}
    for key, value in summary.items():
        if key in _NOT_METRICS:
            continue
        if isinstance(value, (list, tuple, dict)):
            cells[key] = json.dumps(value, separators=(",", ":"))
        elif value is None or (isinstance(value, float) and not math.isfinite(value)):
            cells[key] = ""  # a metric the run could not measure (too short, no switch, ...)
        else:
            cells[key] = value
    return cells


def row_key(row: dict) -> tuple[str, str, str, str]:
    """What identifies a run in results.csv: (mission file, mission digest, seed, overrides)."""
    return (str(row["mission_file"]), str(row.get("mission_digest") or ""), str(row["seed"]),
            str(row["overrides"]))


def resolved_mission(mission_path: str | Path) -> str:
    """The mission file as results.csv names it: absolute and resolved, so that
    ``./missions/paper.yaml`` and ``missions/paper.yaml`` are one mission."""
    return str(Path(mission_path).resolve())


def mission_digest(mission) -> str:
    """sha256 of a validated mission with its seeds blanked (every value, after the
    overrides and ``--duration``) and of the files it names (gains, rule files)."""
    import hashlib

    digest = hashlib.sha256(repr(_seedless(mission)).encode("utf-8"))
    named = (mission.gains, mission.annfl, mission.formation.rules,
             *mission.vehicle_rules.values())
    for path in named:
        digest.update(f"\0{path}\0".encode())
        try:
            digest.update(Path(path).read_bytes())
        except OSError as exc:  # the run fails on it; its row says why
            digest.update(f"unreadable: {exc.strerror or exc}".encode())
    return digest.hexdigest()


def mission_digests(mission_path: str | Path, specs: Sequence[SweepPoint],
                    duration_s: float | None = None) -> dict[str, str]:
    """The ``mission_digest`` of each of the specs' overrides (by ``overrides_text``); ""
    where the mission does not validate (those runs are failed rows)."""
    digests: dict[str, str] = {}
    for spec in specs:
        if spec.overrides_text not in digests:
            try:
                mission = mission_of(mission_path, SweepPoint(0, spec.overrides), duration_s)
            except UucvError:
                digests[spec.overrides_text] = ""
            else:
                digests[spec.overrides_text] = mission_digest(mission)
    return digests


def spec_keys(mission_path: str | Path, specs: Sequence[SweepPoint],
              duration_s: float | None = None) -> list[tuple[str, str, str, str]]:
    """The :func:`row_key` each spec's row will have."""
    mission = resolved_mission(mission_path)
    digests = mission_digests(mission, specs, duration_s)
    return [(mission, digests[s.overrides_text], str(s.seed), s.overrides_text) for s in specs]


def read_results(path: Path) -> list[dict]:
    """The rows of an existing results.csv ([] when there is none)."""
    if not path.exists():
        return []
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            missing = [c for c in _REQUIRED_COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise SweepError(f"{path}: not a uucv sweep results file (no column "
                                 f"{missing[0]!r}); use another --out")
            return list(reader)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise SweepError(f"{path}: cannot read the earlier results: {exc}") from None


def write_results(path: Path, rows: Sequence[dict]) -> None:
    """Write every row (spec columns, then the others in first-seen order), atomically."""
    from uucv_common.files import atomic_file

    rows = sorted(rows, key=_row_order)
    columns = list(SPEC_COLUMNS)
    for row in rows:
        columns.extend(k for k in row if k not in columns)
    try:
        with atomic_file(path, newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=columns, restval="", lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
    except OSError as exc:
        raise SweepError(f"{path}: cannot write the results: {exc.strerror or exc}") from None


def _row_order(row: dict) -> tuple:
    """Rows by mission, overrides, then seed as a number: the file does not depend on which
    run finished first."""
    seed = str(row["seed"])
    return (str(row["mission_file"]), str(row["overrides"]), int(seed) if seed.isdigit() else -1,
            seed)


def pending(specs: Sequence[SweepPoint], keys: Sequence[tuple], done: Sequence[dict], *,
            retry_failed: bool) -> list[SweepPoint]:
    """The specs that still need a run: their key (``keys``, in order) not in ``done``
    (or failed there, with retry)."""
    have = {row_key(r): r["status"] for r in done}
    return [s for s, key in zip(specs, keys, strict=True)
            if key not in have or (retry_failed and have[key] != "ok")]


def merge_rows(done: Sequence[dict], new: Iterable[dict]) -> list[dict]:
    """``done`` with each new row replacing the one of the same run (or appended)."""
    rows = {row_key(r): r for r in done}
    for row in new:
        rows[row_key(row)] = row
    return list(rows.values())


def run_sweep(mission_path: str, specs: Sequence[SweepPoint], out: Path, *,
              executor: Executor, duration_s: float | None = None,
              retry_failed: bool = False, progress: SweepProgress | None = None) -> list[dict]:
    """Run the specs not yet in ``out/results.csv`` (the same run: :func:`row_key`); the file
    is rewritten after every run, so an interrupted sweep keeps every finished row (and the
    run it cut short has none).  Returns all rows of the file."""
    path = out / RESULTS_FILE
    rows = read_results(path)
    keys = spec_keys(mission_path, specs, duration_s)
    mission = resolved_mission(mission_path)
    digests = {overrides: digest for _, digest, _, overrides in keys}
    todo = pending(specs, keys, rows, retry_failed=retry_failed)
    failed = 0
    if progress is not None:
        progress(0, len(todo), 0)
    # closing: a Ctrl-C here (between two rows) still stops the executor's workers now.
    with contextlib.closing(executor.map(mission, todo, duration_s)) as finished:
        for done, row in enumerate(finished, start=1):
            row = row | {"mission_digest": digests[row["overrides"]]}
            failed += row["status"] != "ok"
            rows = merge_rows(rows, [row])
            write_results(path, rows)
            if progress is not None:
                progress(done, len(todo), failed)
    return rows


def chunks(specs: Sequence[SweepPoint], size: int) -> list[list[SweepPoint]]:
    """The specs in consecutive batches of at most ``size`` (``size`` >= 1)."""
    return [list(specs[i:i + size]) for i in range(0, len(specs), max(1, size))]


def run_specs(mission_path: str, specs: Sequence[SweepPoint], duration_s: float | None = None
              ) -> list[dict]:
    """Rows of several specs: stepped as one batch where possible (``uucv.sweep``)."""
    if len(specs) == 1:
        return [run_one(mission_path, specs[0], duration_s)]

    return run_batch(mission_path, specs, duration_s)


class Executor:
    """Runs specs somewhere and yields their rows as they finish (any order).

    ``batch``: runs stepped together as one batch over the vehicle axis (1: one at a time).
    """

    batch = 1

    def map(self, mission_path: str, specs: Sequence[SweepPoint],
            duration_s: float | None) -> Iterator[dict]:
        raise NotImplementedError

    def close(self) -> None:
        """Release workers and connections."""


class SerialExecutor(Executor):
    """One batch after the other, in this process."""

    def __init__(self, batch: int = 1) -> None:
        self.batch = batch

    def map(self, mission_path, specs, duration_s):
        for part in chunks(specs, self.batch):
            yield from run_specs(mission_path, part, duration_s)


class ProcessExecutor(Executor):
    """A pool of ``jobs`` local worker processes (each steps a batch at a time).

    The workers ignore Ctrl-C and SIGTERM is theirs by default: this process handles both,
    and when the sweep stops early (Ctrl-C, SIGTERM, an error) it terminates its workers
    and waits for them (:data:`STOP_WAIT_S` each, then kills them), so none is left
    running, re-parented to init, after the sweep has exited.
    """

    def __init__(self, jobs: int, batch: int = 1) -> None:
        self.jobs, self.batch = jobs, batch

    def map(self, mission_path, specs, duration_s):
        from concurrent.futures import ProcessPoolExecutor, as_completed

        pool = ProcessPoolExecutor(max_workers=self.jobs, initializer=_worker_signals)
        complete = False
        try:
            futures = [pool.submit(run_specs, mission_path, part, duration_s)
                       for part in chunks(specs, self.batch)]
            for future in as_completed(futures):
                yield from future.result()
            complete = True
        finally:
            if complete:
                pool.shutdown(wait=True)
            else:
                stop_pool(pool)


#: Seconds :func:`stop_pool` waits for a terminated worker before it kills it.
STOP_WAIT_S = 5.0


def _worker_signals() -> None:
    """A pool worker's signals: Ctrl-C (sent to the terminal's whole process group) is the
    parent's to handle; SIGTERM ends the worker (not the handler a forked worker inherits,
    which would turn it into a KeyboardInterrupt inside a run)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def stop_pool(pool) -> None:
    """Cancel a ProcessPoolExecutor's queued work, terminate its workers and wait for them."""
    workers = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for worker in workers:
        with contextlib.suppress(OSError, ValueError):
            worker.terminate()
    for worker in workers:
        with contextlib.suppress(OSError, ValueError):
            worker.join(STOP_WAIT_S)
            if worker.is_alive():
                worker.kill()
                worker.join(STOP_WAIT_S)


class DaskExecutor(Executor):
    """A dask.distributed cluster: ``address`` of a scheduler, or ``"local"`` for a
    LocalCluster of this machine's cores bound to 127.0.0.1 (no dashboard)."""

    def __init__(self, address: str, *, client: Any = None, batch: int = 1) -> None:
        self.batch = batch
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise SweepError("sweep: --scheduler: dask.distributed is not installed "
                             "(pip install 'uucv[sweep]')") from None
        self.cluster = None
        if client is not None:
            self.client = client
        elif address == "local":
            self.cluster = LocalCluster(host="127.0.0.1", dashboard_address=None,
                                        threads_per_worker=1)
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(address, timeout=10)
            except (OSError, TimeoutError, ValueError) as exc:
                raise SweepError(f"sweep: --scheduler: cannot reach {address}: {exc}") from None
        self.owns_client = client is None

    def map(self, mission_path, specs, duration_s):
        from distributed import as_completed

        futures = [self.client.submit(run_specs, mission_path, part, duration_s, pure=False)
                   for part in chunks(specs, self.batch)]
        try:
            for future in as_completed(futures):
                yield from future.result()
        finally:
            self.client.cancel(futures)

    def close(self) -> None:
        if self.owns_client:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
