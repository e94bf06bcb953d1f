"""What the world, board and agent processes share, without zenoh: the run's identity and
timeouts, the field description the world serves and checks, and which vehicles a process hosts.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from uucv.runtime import wire as W
from uucv.runtime.configuration import check_configuration, configuration_items
from uucv_common.errors import UucvError

#: Default ``--step-timeout``, s: a process silent this long at a lock-step instant is lost.
#: Generous, so that a loaded machine (a laptop, a shared CI host) is not mistaken for a hung
#: process; a killed one is seen at once through its liveliness token whatever this is.
STEP_TIMEOUT_S = 30.0
#: Version of the field description served by the world.
DESCRIPTION_FORMAT = "uucv-run/1"


@dataclass(frozen=True)
class Timeouts:
    """How long a process waits, s.

    Attributes:
        start: for the others to join, and for the world to answer (at start-up).
        step: for a message of the current lock-step instant; a peer silent for longer is
            treated as dead (a hung process).
    """

    start: float = 60.0
    step: float = STEP_TIMEOUT_S

    @property
    def upstream(self) -> float:
        """How long agents and the board wait for the world's clock and the board's command,
        s: longer than the world waits for a silent vehicle (it must declare it lost first)."""
        return 2.0 * self.step + 1.0

    @property
    def lease(self) -> float:
        """The link lease every process announces on the bus, s (zenoh's
        ``transport/link/tx/lease``, 10 s by default): twice the longest silence a process
        waits out (:attr:`upstream`).  A peer that stops answering (SIGSTOP, a frozen host)
        is then found silent by these timeouts, with that reason, before zenoh's lease
        expires and withdraws its liveliness tokens as if it had left; a process that exits
        or is killed still closes its connection, and its tokens go, at once."""
        return 2.0 * self.upstream


@dataclass(frozen=True)
class RunSpec:
    """One run of a mission on the bus."""

    mission: Any  # uucv.mission.Mission (overrides applied)
    run: str
    timeouts: Timeouts = Timeouts()

    @property
    def key(self) -> int:
        return W.run_key(self.run)

    @property
    def n_vehicles(self) -> int:
        return self.mission.n_vehicles

    @cached_property
    def configuration(self) -> list[list[str]]:
        """The run's configuration items (``uucv.runtime.configuration``), read once."""
        return configuration_items(self.mission)

    def expect(self) -> W.Expect:
        m = self.mission
        return W.Expect(self.key, m.n_vehicles, tuple(m.field.size_ft), m.n_steps, m.n_groups)


def process_age_s() -> float | None:
    """Seconds since this process started (Linux ``/proc``; None elsewhere)."""

    try:
        with open("/proc/self/stat", encoding="ascii") as fh:
            start_ticks = int(fh.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime", encoding="ascii") as fh:
            uptime = float(fh.read().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    return uptime - start_ticks / os.sysconf("SC_CLK_TCK")


def describe_run(spec: RunSpec, fields: Any) -> dict[str, Any]:
    """The world's description of the run: mission identity, the configuration items
    (``uucv.runtime.configuration``) and the fields' specs (JSON)."""
    m = spec.mission
    return {"format": DESCRIPTION_FORMAT, "mission": m.name, "seed": m.seed,
            "n_vehicles": m.n_vehicles, "n_steps": m.n_steps, "dt_s": m.dt_s,
            "kernel": m.kernel, "configuration": spec.configuration,
            "fields": fields.to_dict()}


def check_description(doc: dict[str, Any], spec: RunSpec, source: str) -> dict[str, Any]:
    """The fields part of a description, after checking it is this process's mission and
    configuration (one line naming ``source`` and the first item that differs)."""
    m = spec.mission
    if doc.get("format") != DESCRIPTION_FORMAT:
        raise UucvError(f"{source}: description format {doc.get('format')!r}, expected "
                        f"{DESCRIPTION_FORMAT!r}")
    mine = {"mission": m.name, "seed": m.seed, "n_vehicles": m.n_vehicles,
            "n_steps": m.n_steps, "dt_s": m.dt_s, "kernel": m.kernel}
    for key, value in mine.items():
        if doc.get(key) != value:
            raise UucvError(f"{source}: the world runs {key} = {doc.get(key)!r}, this process "
                            f"{value!r} (same mission file, --seed, --duration and --kernel "
                            "everywhere)")
    check_configuration(doc.get("configuration"), spec.configuration, source)
    return doc.get("fields")  # checked by world.fields.Fields.from_dict


def parse_ids(text: str, n_vehicles: int, *, flag: str = "--ids") -> np.ndarray:
    """Sorted unique vehicle ids of ``text`` (``0-999``, ``3``, ``0-4,7``): int64[K].

    Raises UucvError (one line naming ``flag``) on bad syntax or an id outside the mission.
    """
    ids: set[int] = set()
    for part in str(text).split(","):
        part = part.strip()
        lo, sep, hi = part.partition("-")
        try:
            a = int(lo)
            b = int(hi) if sep else a
        except ValueError:
            raise UucvError(f"{flag}: expected ids like 0-999 or 0,3,5-7, got {text!r}"
                            ) from None
        if a < 0 or b < a:
            raise UucvError(f"{flag}: bad range {part!r} in {text!r}")
        if b >= n_vehicles:
            raise UucvError(f"{flag}: vehicle {b} is not in the mission (0..{n_vehicles - 1})")
        ids.update(range(a, b + 1))
    return np.array(sorted(ids), dtype=np.int64)


def format_ids(ids) -> str:
    """The ``--ids`` text of sorted ids (ranges joined by commas)."""
    ids = [int(i) for i in ids]
    parts, start = [], None
    for i, v in enumerate(ids):
        if start is None:
            start = v
        if i + 1 == len(ids) or ids[i + 1] != v + 1:
            parts.append(str(v) if v == start else f"{start}-{v}")
            start = None
    return ",".join(parts)


def split_ids(n_vehicles: int, processes: int) -> list[np.ndarray]:
    """``processes`` contiguous blocks of the vehicle ids, sizes differing by at most one."""
    if not 1 <= processes <= n_vehicles:
        raise UucvError(f"--processes: expected 1..{n_vehicles} (the mission's vehicles), "
                        f"got {processes}")
    return [b.astype(np.int64) for b in np.array_split(np.arange(n_vehicles), processes)]
