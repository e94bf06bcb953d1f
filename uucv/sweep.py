"""Many runs of one mission (seeds x parameter overrides) and their results table.

A sweep is a list of :class:`RunSpec` (a seed and the ``--set`` overrides), each run with
``uucv.sim.run`` and summarized in one row of ``results.csv`` (the run's spec, its status and
every metric of its ``summary.json``).  A run that fails is a row with its error, not a
crashed sweep; a sweep started again into the same folder skips the runs it already has.

Runs are dispatched by an executor: one at a time in this process, a pool of local
processes (``jobs``), or a dask.distributed cluster (``scheduler``: an address, or ``local``
for a LocalCluster on 127.0.0.1).  Whatever the executor, a run gives the same row as
``uucv sim`` of the same mission, seed and overrides would.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fuzzylang.errors import FuzzyError
from uucv_common.errors import UucvError

RESULTS_FILE = "results.csv"
#: Columns every row starts with; overrides and metrics follow.
SPEC_COLUMNS = ("mission_file", "seed", "overrides", "status", "error")
#: Most runs one sweep may ask for (a typo like ``1-1000000000`` is refused, not started).
MAX_RUNS = 1_000_000
_RANGE = re.compile(r"^\s*(\d+)\s*(?:-\s*(\d+)\s*)?$")

#: ``progress(done, total, failed)``: called after every finished run.
Progress = Callable[[int, int, int], None]


class SweepError(UucvError):
    """A sweep that cannot start: bad ``--seeds``, ``--set`` or results file."""


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: the mission's seed and the ``--set`` overrides (dotted keys)."""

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
    from uucv_common.strict_yaml import YamlError, load_yaml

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
            node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise SweepError(f"{source}: --set {key}: {'.'.join(parents)} is not a mapping")
        node[last] = value
    return doc


def mission_of(mission_path: str | Path, spec: RunSpec, duration_s: float | None = None):
    """The validated mission of one run: the file, its overrides, then the seed."""
    from uucv_common.mission import load_document, parse_mission

    path = Path(mission_path)
    document = apply_overrides(load_document(path), spec.overrides, str(path))
    mission = parse_mission(document, path)
    return mission.with_overrides(seed=spec.seed, duration_s=duration_s)


def run_one(mission_path: str, spec: RunSpec, duration_s: float | None = None) -> dict:
    """Run one spec in this process: its row, ``status`` ``ok`` or ``failed`` (never raises
    for a run's own failure; KeyboardInterrupt still stops the sweep)."""
    from uucv import sim

    row: dict[str, Any] = {"mission_file": str(mission_path), "seed": spec.seed,
                           "overrides": spec.overrides_text, "status": "ok", "error": ""}
    try:
        result = sim.run(mission_of(mission_path, spec, duration_s))
    except (UucvError, FuzzyError) as exc:  # a rule file's error comes from fuzzylang
        return row | {"status": "failed", "error": str(exc).splitlines()[0]}
    except Exception as exc:  # noqa: BLE001 - a run's crash is its row, not the sweep's end
        return row | {"status": "failed", "error": f"{type(exc).__name__}: {exc}"}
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


def row_key(row: dict) -> tuple[str, str, str]:
    """What identifies a run in results.csv: (mission file, seed, overrides)."""
    return str(row["mission_file"]), str(row["seed"]), str(row["overrides"])


def spec_key(mission_path: str | Path, spec: RunSpec) -> tuple[str, str, str]:
    return str(mission_path), str(spec.seed), spec.overrides_text


def read_results(path: Path) -> list[dict]:
    """The rows of an existing results.csv ([] when there is none)."""
    if not path.exists():
        return []
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            missing = [c for c in SPEC_COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise SweepError(f"{path}: not a uucv sweep results file (no column "
                                 f"{missing[0]!r}); use another --out")
            return list(reader)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise SweepError(f"{path}: cannot read the earlier results: {exc}") from None


def write_results(path: Path, rows: Sequence[dict]) -> None:
    """Write every row (spec columns, then the others in first-seen order), atomically."""
    from uucv.output import atomic_file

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


def pending(mission_path: str, specs: Sequence[RunSpec], done: Sequence[dict], *,
            retry_failed: bool) -> list[RunSpec]:
    """The specs that still need a run: not in ``done`` (or failed there, with retry)."""
    have = {row_key(r): r["status"] for r in done}
    return [s for s in specs if spec_key(mission_path, s) not in have
            or (retry_failed and have[spec_key(mission_path, s)] != "ok")]


def merge_rows(done: Sequence[dict], new: Iterable[dict]) -> list[dict]:
    """``done`` with each new row replacing the one of the same run (or appended)."""
    rows = {row_key(r): r for r in done}
    for row in new:
        rows[row_key(row)] = row
    return list(rows.values())


def run_sweep(mission_path: str, specs: Sequence[RunSpec], out: Path, *,
              executor: Executor, duration_s: float | None = None,
              retry_failed: bool = False, progress: Progress | None = None) -> list[dict]:
    """Run the specs not yet in ``out/results.csv``; the file is rewritten after every run,
    so an interrupted sweep keeps every finished row.  Returns all rows of the file."""
    path = out / RESULTS_FILE
    rows = read_results(path)
    todo = pending(mission_path, specs, rows, retry_failed=retry_failed)
    failed = 0
    if progress is not None:
        progress(0, len(todo), 0)
    for done, row in enumerate(executor.map(mission_path, todo, duration_s), start=1):
        failed += row["status"] != "ok"
        rows = merge_rows(rows, [row])
        write_results(path, rows)
        if progress is not None:
            progress(done, len(todo), failed)
    return rows


def chunks(specs: Sequence[RunSpec], size: int) -> list[list[RunSpec]]:
    """The specs in consecutive batches of at most ``size`` (``size`` >= 1)."""
    return [list(specs[i:i + size]) for i in range(0, len(specs), max(1, size))]


def run_specs(mission_path: str, specs: Sequence[RunSpec], duration_s: float | None = None
              ) -> list[dict]:
    """Rows of several specs: stepped as one batch where possible (``uucv.sweep_batch``)."""
    if len(specs) == 1:
        return [run_one(mission_path, specs[0], duration_s)]
    from uucv.sweep_batch import run_batch

    return run_batch(mission_path, specs, duration_s)


class Executor:
    """Runs specs somewhere and yields their rows as they finish (any order).

    ``batch``: runs stepped together as one batch over the vehicle axis (1: one at a time).
    """

    batch = 1

    def map(self, mission_path: str, specs: Sequence[RunSpec],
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
    """A pool of ``jobs`` local worker processes (each steps a batch at a time)."""

    def __init__(self, jobs: int, batch: int = 1) -> None:
        self.jobs, self.batch = jobs, batch

    def map(self, mission_path, specs, duration_s):
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(max_workers=self.jobs) as pool:
            futures = [pool.submit(run_specs, mission_path, part, duration_s)
                       for part in chunks(specs, self.batch)]
            try:
                for future in as_completed(futures):
                    yield from future.result()
            finally:
                for future in futures:
                    future.cancel()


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
