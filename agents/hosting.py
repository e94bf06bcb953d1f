"""What an agent host needs besides the step functions: pure helpers, no zenoh.

An agent host (``uucv agent MISSION --ids 0-999``) steps many vehicles together over the
vehicle axis, while each vehicle stays its own participant on the wire.  This module holds
the parts of that which are plain data:

* :func:`parse_ids`: the ``--ids`` syntax (``0-999``, ``3``, ``0-4,7,9-11``);
* :func:`split_ids`: how ``uucv run --processes N`` spreads the vehicles (contiguous blocks);
* :func:`default_processes`: the launcher's default number of agent processes;
* :func:`vehicles_to_watch`: whose states a set of vehicles may need (their chains up to the
  group leader and the group leader's direct followers), in linear time;
* :func:`row_report`: one vehicle's :class:`uucv_common.wire.StateMsg` from a batch's rows and
  :class:`agents.vehicle_step.Trace` (the same message a one-vehicle agent sends).
"""

from __future__ import annotations

import numpy as np

from uucv_common import wire as W
from uucv_common.errors import UucvError

#: ``uucv run`` starts one process per vehicle up to this many vehicles per core ...
ONE_PER_VEHICLE_PER_CORE = 8
#: ... and beyond that one agent host per core.
HOSTS_PER_CORE = 1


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


def usable_cores() -> int:
    """CPU cores this process may run on."""
    import os

    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def default_processes(n_vehicles: int, cores: int | None = None) -> int:
    """The launcher's default number of agent processes for ``n_vehicles`` vehicles.

    One process per vehicle while there are at most :data:`ONE_PER_VEHICLE_PER_CORE` vehicles
    per core (16 on a 2-core machine); beyond that :data:`HOSTS_PER_CORE` agent host per core
    (a host steps its vehicles as one batch, so its cost per vehicle is far lower).
    """
    cores = usable_cores() if cores is None else max(1, int(cores))
    if n_vehicles <= ONE_PER_VEHICLE_PER_CORE * cores:
        return n_vehicles
    return min(n_vehicles, HOSTS_PER_CORE * cores)


def split_ids(n_vehicles: int, processes: int) -> list[np.ndarray]:
    """``processes`` contiguous blocks of the vehicle ids, sizes differing by at most one."""
    if not 1 <= processes <= n_vehicles:
        raise UucvError(f"--processes: expected 1..{n_vehicles} (the mission's vehicles), "
                        f"got {processes}")
    return [b.astype(np.int64) for b in np.array_split(np.arange(n_vehicles), processes)]


def vehicles_to_watch(leaders: np.ndarray, group_leader, ids) -> np.ndarray:
    """Sorted ids of the vehicles whose states ``ids`` may have to follow, hosted elsewhere.

    Each vehicle may follow any vehicle up its chain (after losses) or, once its group
    leader is lost, the group leader's promoted direct follower.  ``group_leader``: the
    group leader (one id) or the leaders of the groups of ``ids`` (int[G]).  Linear in the
    mission's size: a chain is walked up only until it meets a vehicle already seen.
    """
    leaders = np.asarray(leaders)
    mine = set(int(i) for i in ids)
    seen: set[int] = set()
    for v in mine:
        k = int(leaders[v])
        while k >= 0 and k not in seen:
            seen.add(k)
            k = int(leaders[k])
    roots = np.atleast_1d(np.asarray(group_leader, dtype=np.int64))
    seen.update(int(v) for v in roots)
    seen.update(int(v) for v in np.flatnonzero(np.isin(leaders, roots)))
    return np.array(sorted(seen - mine), dtype=np.int64)


#: Groups of up to this many vehicles are watched whole (any of them may be promoted).
WHOLE_GROUP_WATCH = 16


def small_group_members(group_of: np.ndarray, ids) -> np.ndarray:
    """Sorted ids of every vehicle in the groups of ``ids`` that have at most
    :data:`WHOLE_GROUP_WATCH` vehicles, ``ids`` excluded: after several losses near a group
    leader its plan may pass to any of them (a swarm's 5-vehicle groups cost 4 keys each)."""
    group_of = np.asarray(group_of)
    sizes = np.bincount(group_of)
    mine = np.unique(group_of[np.asarray(ids, dtype=np.int64)])
    small = mine[sizes[mine] <= WHOLE_GROUP_WATCH]
    members = np.flatnonzero(np.isin(group_of, small))
    return np.setdiff1d(members, ids)


def edges_by_vehicle(edges) -> dict[int, list[int]]:
    """{vehicle id: [steps]} of a trace's boundary arrivals."""
    out: dict[int, list[int]] = {}
    for step, v in edges:
        out.setdefault(int(v), []).append(int(step))
    return out


def row_report(vehicle: int, row: int, k: int, period_start: int, dynamics: np.ndarray,
               heading: float, speed: float, mode: int, trace, period_root: int,
               edges: dict[int, list[int]]) -> W.StateMsg:
    """Vehicle ``vehicle`` (row ``row`` of the batch)'s state message at step ``k``.

    ``trace`` is the batch's trace of the period ``[period_start, k)`` (None before the first
    period); the group leader's yaw goes with the message of ``period_root`` only.
    """
    empty = np.zeros(0)
    if trace is None:
        return W.StateMsg(vehicle, k, period_start, dynamics, heading, speed, mode,
                          np.zeros(0, np.int64), np.zeros((0, W.STATE_WIDTH)), empty, empty,
                          np.zeros(0, np.int8), empty, np.zeros(0, np.int64))
    root_yaw = trace.root_yaw if vehicle == period_root else empty
    return W.StateMsg(vehicle, k, period_start, dynamics, heading, speed, mode, trace.steps,
                      trace.states[:, row], trace.heading[:, row], trace.speed[:, row],
                      trace.mode[:, row], root_yaw,
                      np.array(edges.get(vehicle, []), dtype=np.int64))


def links_for(plan, alive: np.ndarray, cache: dict):
    """The links in force for the alive flags ``alive`` (bool[N]), computed once per pattern:
    :func:`agents.guidance.mission_links` while every vehicle is alive, else
    :func:`agents.guidance.relink` (the same links; the former is the cheap one)."""
    from agents.guidance import mission_links, relink

    key = np.asarray(alive, dtype=bool).tobytes()
    if key not in cache:
        spacing = plan.params.desired_spacing_ft
        cache[key] = (mission_links(plan.topology, spacing) if np.all(alive)
                      else relink(plan.topology, alive, spacing))
    return cache[key]


#: Fewest rows per thread worth a thread of their own in :func:`threaded_control_period`.
MIN_ROWS_PER_THREAD = 256


def threaded_control_period(rows, k0: int, n_steps: int, root: int, plan, config, pool,
                            parts: int):
    """:func:`agents.vehicle_step.control_period` over ``parts`` contiguous blocks of the rows
    in the thread pool ``pool``, merged: the same bits as one call (rows are independent).

    numpy releases the GIL inside its array loops, so on a machine with free cores the blocks
    overlap; with ``parts`` <= 1, or too few rows, this is one plain call.
    """
    from agents.vehicle_step import Trace, VehicleRows, control_period

    n = rows.ids.size
    parts = min(int(parts), n // MIN_ROWS_PER_THREAD)
    if pool is None or parts <= 1:
        return control_period(rows, k0, n_steps, root, plan, config)
    blocks = [slice(int(b[0]), int(b[-1]) + 1)
              for b in np.array_split(np.arange(n), parts)]
    futures = [pool.submit(control_period,
                           VehicleRows(rows.ids[b], rows.dynamics[b], rows.controller[b],
                                       rows.memory[b]), k0, n_steps, root, plan, config)
               for b in blocks]
    done = [f.result() for f in futures]
    out = VehicleRows(rows.ids, *(np.concatenate([getattr(r, name) for r, _ in done])
                                  for name in ("dynamics", "controller", "memory")))
    traces = [t for _, t in done]
    root_yaw = next((t.root_yaw for t in traces if t.root_yaw.size), traces[0].root_yaw)
    edges = tuple(sorted((e for t in traces for e in t.edges), key=lambda e: e[0]))
    trace = Trace(traces[0].steps, *(np.concatenate([getattr(t, name) for t in traces], axis=1)
                                     for name in ("states", "heading", "speed", "mode")),
                  root_yaw, edges)
    return out, trace
