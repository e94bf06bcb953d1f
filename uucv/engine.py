"""The in-process reference run of a mission: the board, every vehicle's step, one process.

The run is a loop over the same pure functions the distributed runtime's processes call, over
the whole vehicle axis at once (a row's result does not depend on the batch):

1. at every guidance instant (every ``dt_g / dt`` control steps), the central board's step
   (:func:`agents.board_step.board_step`, eq. 3.1-3.5 and the switch rule) from every
   vehicle's navigation data, then each vehicle's guidance update
   (:func:`agents.vehicle_step.guidance_update`: the board's command, or in decentralized mode
   the follower's own fuzzy commands from its and its leader's navigation data, eq. 3.6-3.7);
2. every vehicle's controller and dynamics through the period
   (:func:`agents.vehicle_step.control_period`), the group leader's heading command being the
   polynomial of time at every step.

Time is the integer step index ``k`` (t = k dt), so the guidance instants are exact and the
distributed runtime (``uucv run``) reproduces this run bit for bit.  :func:`run` is the thin
shell that records a :class:`uucv.record.RunResult`.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents import comms as C
from agents.board_step import BoardCommand, board_step, initial_modes
from agents.controller import ControllerConfig, PlantModel, init_controller
from agents.formation import MODE_DECENTRALIZED
from agents.guidance import Links, Plan, links_for, mission_links
from agents.heading_rules import HeadingRulesError, load_heading_system
from agents.kernels import DEFAULT as DEFAULT_KERNEL
from agents.kernels import check_kernel, compiled_period, step_functions
from agents.vehicle_step import (
    MODE,
    RulesByVehicle,
    Trace,
    VehicleConfig,
    VehicleRows,
    control_period,
    final_row,
    guidance_update,
    hold_course,
    initial_memory,
)
from uucv.mission import Mission, MissionError
from uucv.record.collect import RunRecord
from uucv.record.result import RunResult
from world import state as S
from world.fields import (
    Fields,
    build_field,
    flat_spec,
    random_friction_spec,
    random_terrain_spec,
)


def controller_config(mission: Mission) -> ControllerConfig:
    """The vehicle's controller: it knows its own build, never the friction field."""
    return ControllerConfig.from_files(mission.gains, mission.annfl,
                                       plant=PlantModel.from_vehicle(mission.vehicle))


def rules_path(mission: Mission, vehicle: int | None = None) -> Path:
    """The heading rule file of ``vehicle`` (its own if the mission gives one)."""
    own = mission.vehicle_rules
    return Path(own.get(vehicle, mission.formation.rules))


def mission_heading_system(mission: Mission, path=None, *, field: str = "formation.rules"
                        ) -> Callable[[np.ndarray], np.ndarray]:
    """The Table 3.1 system of ``formation.rules`` (or ``path``, the mission's ``field``) as
    ``float[F, 2] -> float[F]`` (see :mod:`agents.heading_rules`)."""
    path = mission.formation.rules if path is None else path
    try:
        return load_heading_system(path, field=f"{mission.path}: {field}")
    except HeadingRulesError as exc:
        raise MissionError(str(exc)) from None


def heading_rules(mission: Mission) -> Callable[[np.ndarray], np.ndarray] | RulesByVehicle:
    """The heading system of every vehicle: one for all, or per vehicle (``vehicles:``)."""
    default = mission_heading_system(mission)
    own = mission.vehicle_rules
    if not own:
        return default
    return RulesByVehicle(default, {
        k: mission_heading_system(mission, p, field=f"vehicles.{k}.rules")
        for k, p in own.items()})


def initial_rows(mission: Mission, ids: np.ndarray, fields, controller: ControllerConfig
                 ) -> VehicleRows:
    """Vehicles ``ids`` at rest at their start positions; guidance not yet evaluated."""
    x, y = mission.start_positions()
    ids = np.asarray(ids, dtype=np.int64)
    dynamics = S.make_state(x=x[ids], y=y[ids], yaw=mission.formation.start_heading_rad,
                            fields=fields, weight_lb=mission.vehicle.weight_lb)
    return VehicleRows(ids, dynamics, init_controller(ids.size, controller),
                       initial_memory(ids.size))


#: ``progress(step, total)``: called at every guidance step and once at the end.
StepProgress = Callable[[int, int], None]


@dataclass(frozen=True)
class RunContext:
    """Everything constant during a run (built once by :func:`prepare`).

    ``sample_yaw``: the rows whose yaw the trace samples at every control step (None: the
    first group leader among the rows; a sweep batch samples every run's leader).
    """

    mission: Mission
    fields: Fields
    vehicle: VehicleConfig
    plan: Plan
    links: Links
    sample_yaw: np.ndarray | None = None
    #: The underwater link between the vehicles (None: every state arrives at once).
    link: C.Link | None = None

    @property
    def dt(self) -> float:
        return self.mission.dt_s

    @property
    def topology(self):
        return self.plan.topology


@dataclass(frozen=True)
class RunState:
    """The whole run's state after ``k`` control steps."""

    k: int
    rows: VehicleRows
    board_mode: int | np.ndarray  # one mode, or int8[G] (each group's) for several groups
    #: What every vehicle holds of its leader's broadcasts (with a ``comms:`` link only).
    inbox: C.Inbox | None = None

    @property
    def vehicles(self) -> np.ndarray:
        """float[N, world.state.WIDTH]."""
        return self.rows.dynamics


#: ``on_period(before, command, trace, after)``: what a driver of :func:`drive` does with each
#: period (the states at its two instants, the board's command of the first, its trace).
PeriodSink = Callable[[RunState, BoardCommand, Trace, RunState], None]


def build_fields(mission: Mission) -> Fields:
    """Terrain and friction fields of the mission, from its seeds."""
    terrain, friction = field_specs(mission)
    return Fields(terrain=build_field(terrain), friction=build_field(friction))


def field_specs(mission: Mission):
    """(terrain, friction) ``FieldSpec`` of the mission (what the world serves to agents)."""
    f = mission.field
    sx, sy = f.size_ft
    terrain = random_terrain_spec(f.terrain_seed, size_x_ft=sx, size_y_ft=sy,
                                  knot_spacing_ft=f.knot_spacing_ft, z_min_ft=f.z_range_ft[0],
                                  z_max_ft=f.z_range_ft[1])
    friction = random_friction_spec(f.friction_seed, size_x_ft=sx, size_y_ft=sy,
                                    knot_spacing_ft=f.friction_knot_spacing_ft,
                                    bounds=f.friction_bounds)
    return terrain, friction


def prepare(mission: Mission, *, fields: Fields | None = None) -> RunContext:
    """Build fields, controller and fuzzy system of a mission (the slow, once-only part).

    The mission's ``kernel`` is checked first (a one-line error when numba is asked for and
    not importable), before anything slow is built.
    """
    check_kernel(mission.kernel, f"{mission.path}: kernel")
    fields = build_fields(mission) if fields is None else fields
    vehicle = VehicleConfig(controller_config(mission), heading_rules(mission),
                            mission.vehicle, fields, mission.kernel)
    plan = Plan.from_mission(mission)
    return RunContext(mission, fields, vehicle, plan,
                      mission_links(plan.topology, plan.params.desired_spacing_ft),
                      link=link_of(mission, plan))


def link_of(mission: Mission, plan: Plan) -> C.Link | None:
    """The mission's ``comms:`` link in control steps (None without the section)."""
    c = mission.comms
    if c is None:
        return None
    transmit = 0.0 if c.bit_rate_bps is None else c.message_bits / c.bit_rate_bps
    ranges = tuple(float(r) for r, _ in c.loss_by_range)
    model = C.LinkModel(
        seed=mission.seed, n_vehicles=plan.n_vehicles, dt=plan.dt,
        steps_per_guidance=plan.steps_per_guidance,
        update_steps=int(round(c.update_period_s / plan.dt)), latency_s=c.latency_s,
        sound_speed_ft_s=c.sound_speed_ft_s, loss=c.loss, loss_range_ft=ranges,
        loss_at_range=tuple(float(p) for _, p in c.loss_by_range), transmit_s=transmit,
        slot_s=0.0 if c.bit_rate_bps is None else transmit + c.guard_s,
        predictor=c.predictor,
        silence_s=float("inf") if c.silence_after_s is None else c.silence_after_s,
        silence_speed_ft_s=c.silence_speed_ft_s,
        max_range_ft=float(np.hypot(*mission.field.size_ft)))
    return C.make_link(model, plan.topology.group_of, plan.topology.leaders)


def initial_state(ctx: RunContext) -> RunState:
    """Every vehicle at rest at its start position, the formation centralized."""
    ids = np.arange(ctx.plan.n_vehicles)
    inbox = None if ctx.link is None else ctx.link.empty_inbox(ids.size)
    return RunState(0, initial_rows(ctx.mission, ids, ctx.fields, ctx.vehicle.controller),
                    initial_modes(ctx.plan), inbox)


def leaders_nav(rows: VehicleRows, links: Links) -> np.ndarray:
    """float[N, 3], each row's leader's navigation data when every vehicle is in ``rows``
    (rows without a leader read their own: not used)."""
    return rows.nav()[np.maximum(links.leaders[rows.ids], 0)]


#: A vehicle's broadcast navigation data: X ft, Y ft, yaw rad, surge speed u ft/s.
BROADCAST_COLUMNS = [S.X, S.Y, S.YAW, S.U]


def heard_leaders(rows: VehicleRows, inbox: C.Inbox, k: int, links: Links, link: C.Link
                  ) -> tuple[C.Inbox, C.LeaderView]:
    """Every row's inbox after the leaders' broadcasts of the instant ``k``, when every
    vehicle is in ``rows`` (the in-process run emulates every link), and what each row makes
    of its leader (:func:`agents.comms.receive`, :func:`agents.comms.leader_view`)."""
    leaders = links.leaders[rows.ids]
    data = rows.dynamics[np.maximum(leaders, 0)][:, BROADCAST_COLUMNS]
    inbox = link.receive(inbox, k, rows.ids, rows.dynamics[:, [S.X, S.Y]], leaders, data)
    return inbox, link.view(inbox, k)


class HeardLog:
    """The record's side of an underwater link in a distributed run: the world, which has
    every vehicle's state of each instant, runs every follower's inbox as ``uucv sim`` does
    (:func:`heard_leaders`; the same bits as each agent's own) and records the instant of
    the leader data each one holds (:meth:`uucv.record.RunRecord.add_heard`)."""

    def __init__(self, link: C.Link, plan: Plan) -> None:
        self.link, self.plan = link, plan
        self.inbox = link.empty_inbox(plan.n_vehicles)
        self.links_cache: dict = {}

    def instant(self, record: RunRecord, k: int, ids: np.ndarray, states: np.ndarray,
                alive: np.ndarray) -> None:
        """The states of vehicles ``ids`` (float[M, W]) at the guidance instant ``k``, with
        the vehicles ``alive`` (bool[N]) after it."""
        if k >= self.plan.n_steps:
            return  # the end of the run: no guidance instant
        n = self.plan.n_vehicles
        dynamics = np.zeros((n, S.WIDTH))
        dynamics[ids] = states
        rows = VehicleRows(np.arange(n), dynamics, np.zeros((n, 0)), np.zeros((n, 0)))
        links = links_for(self.plan, alive, self.links_cache)
        self.inbox, _ = heard_leaders(rows, self.inbox, k, links, self.link)
        record.add_heard(k, ids, C.heard_instants(self.inbox)[ids])


def heard_log(mission: Mission, plan: Plan) -> HeardLog | None:
    """The :class:`HeardLog` of a mission with a ``comms:`` link, else None."""
    link = link_of(mission, plan)
    return None if link is None else HeardLog(link, plan)


def board_modes(command: BoardCommand) -> int | np.ndarray:
    """The board's mode after an instant: one int, or each group's (int8[G])."""
    return command.mode if command.modes is None else command.modes


def period_steps(plan: Plan, k: int) -> int:
    """Control steps of the period from the instant ``k`` (fewer at the end of the run)."""
    return min(plan.steps_per_guidance, plan.n_steps - k)


def vehicle_period(rows: VehicleRows, k: int, command: BoardCommand, leader_nav: np.ndarray,
                   links: Links, plan: Plan, vehicle: VehicleConfig, *,
                   sample_yaw: np.ndarray | None = None,
                   pool: ThreadPoolExecutor | None = None, parts: int = 1,
                   silent: np.ndarray | None = None, silence_speed_ft_s: float = 0.0
                   ) -> tuple[VehicleRows, Trace]:
    """The vehicles' part of the period from the guidance instant ``k``: each row's guidance
    update (the board's ``command``, or its own fuzzy commands from ``leader_nav``), then its
    controller and dynamics to the next instant.

    Every driver calls this: :func:`run_period` (``uucv sim``, the sweep batch) with all the
    vehicles' rows, an agent node with its own rows and what the bus brought.  With a thread
    ``pool`` the control steps run over ``parts`` blocks of rows (the same bits).  With an
    underwater link, ``silent`` (bool[N]) marks the rows whose leader data are too old:
    followers of a decentralized group among them hold their course at
    ``silence_speed_ft_s``.
    """
    rows = guided(rows, k, command, leader_nav, links, plan, vehicle, silent=silent,
                  silence_speed_ft_s=silence_speed_ft_s)
    n_steps = period_steps(plan, k)
    if pool is not None and parts > 1:
        return threaded_control_period(rows, k, n_steps, links.all_roots, plan, vehicle, pool,
                                       parts, sample_yaw=sample_yaw)
    return control_period(rows, k, n_steps, links.all_roots, plan, vehicle,
                          sample_yaw=sample_yaw)


def guided(rows: VehicleRows, k: int, command: BoardCommand, leader_nav: np.ndarray,
           links: Links, plan: Plan, vehicle: VehicleConfig, *,
           silent: np.ndarray | None = None, silence_speed_ft_s: float = 0.0) -> VehicleRows:
    """The rows with their guidance memory after the instant ``k``
    (:func:`agents.vehicle_step.guidance_update`, then
    :func:`agents.vehicle_step.hold_course` for the ``silent`` followers of decentralized
    groups): the first half of :func:`vehicle_period`."""
    memory = guidance_update(rows, leader_nav, links, command, k, plan, vehicle.heading_system)
    if silent is not None:
        silent = (silent & (memory[:, MODE] == MODE_DECENTRALIZED)
                  & (links.leaders[rows.ids] >= 0))
        memory = hold_course(rows.memory, memory, silent, silence_speed_ft_s)
    return VehicleRows(rows.ids, rows.dynamics, rows.controller, memory)


def leader_inputs(state: RunState, ctx: RunContext) -> tuple[np.ndarray, dict, C.Inbox | None]:
    """(each row's leader's navigation data, the keywords of :func:`vehicle_period` for the
    link, the inbox after the instant) at ``state.k``: the leaders' states of the instant
    itself without a link, what each follower has heard of its leader with one."""
    if ctx.link is None:
        return leaders_nav(state.rows, ctx.links), {}, None
    inbox, view = heard_leaders(state.rows, state.inbox, state.k, ctx.links, ctx.link)
    return view.nav, {"silent": view.silent,
                      "silence_speed_ft_s": ctx.link.model.silence_speed_ft_s}, inbox


def guidance_instant(state: RunState, ctx: RunContext) -> tuple[RunState, BoardCommand]:
    """The board's step and every vehicle's guidance update at the instant ``state.k``
    (the first half of :func:`run_period`, for inspecting the commands)."""
    command = board_step(state.board_mode, state.rows.nav(), ctx.links, state.k, ctx.plan)
    nav, heard, inbox = leader_inputs(state, ctx)
    rows = guided(state.rows, state.k, command, nav, ctx.links, ctx.plan, ctx.vehicle, **heard)
    return RunState(state.k, rows, board_modes(command), inbox), command


def run_period(state: RunState, ctx: RunContext, pool: ThreadPoolExecutor | None = None,
               parts: int = 1) -> tuple[RunState, Trace, BoardCommand]:
    """One guidance period of the whole run from the instant ``state.k``: the board's step
    (:func:`agents.board_step.board_step`) on every vehicle's navigation data, then
    :func:`vehicle_period`.  Returns (state after the period, its trace, the board's command).
    """
    command = board_step(state.board_mode, state.rows.nav(), ctx.links, state.k, ctx.plan)
    nav, heard, inbox = leader_inputs(state, ctx)
    rows, trace = vehicle_period(state.rows, state.k, command, nav, ctx.links, ctx.plan,
                                 ctx.vehicle, sample_yaw=ctx.sample_yaw, pool=pool, parts=parts,
                                 **heard)
    k = state.k + period_steps(ctx.plan, state.k)
    return RunState(k, rows, board_modes(command), inbox), trace, command


def drive(ctx: RunContext, state: RunState, on_period: PeriodSink, *,
          progress: StepProgress | None = None, pool: ThreadPoolExecutor | None = None,
          parts: int = 1) -> tuple[RunState, bool]:
    """The run loop: :func:`run_period` from ``state`` to the end of the run, each period
    handed to ``on_period``.  Returns (the state reached, True if Ctrl-C stopped it).

    ``uucv sim`` (:func:`run`) and the sweep batch (``uucv.sweep``) drive it; their
    ``on_period`` feeds a :class:`uucv.record.RunRecord`, as the world node does with the
    traces the agents send (docs/architecture.md).
    """
    total = ctx.plan.n_steps
    try:
        while state.k < total:
            if progress is not None:
                progress(state.k, total)
            after, trace, command = run_period(state, ctx, pool, parts)
            on_period(state, command, trace, after)
            state = after
    except KeyboardInterrupt:
        return state, True
    if progress is not None:
        progress(total, total)
    return state, False


def default_threads(mission: Mission) -> int:
    """Threads ``uucv sim`` steps with when not told: every usable core for the compiled
    kernel from :data:`THREADS_FROM_VEHICLES` vehicles on, else one (numpy's per-call
    cost makes threads slower; docs/benchmarks.md, scale)."""
    if mission.kernel != "numba" or mission.n_vehicles < THREADS_FROM_VEHICLES:
        return 1
    return usable_cores()


#: Vehicles from which :func:`default_threads` uses every core (numba kernel).
THREADS_FROM_VEHICLES = 2000


def run(mission: Mission, *, progress: StepProgress | None = None,
        fields: Fields | None = None, threads: int | None = None) -> RunResult:
    """Run a mission in one process and return its record (summary filled by uucv.record.metrics).

    Rows are recorded every ``output_period_s`` (state at t, commands in force from t) and
    once more at the end (t = duration, or where Ctrl-C stopped the run, with
    ``summary["interrupted"]`` true); the leader's command and yaw at every control step.
    ``threads``: worker threads for the control steps (None: :func:`default_threads`); the
    result is the same whatever the number.
    """
    ctx = prepare(mission, fields=fields)
    record = RunRecord(ctx.plan)
    threads = default_threads(mission) if threads is None else int(threads)
    with ThreadPoolExecutor(threads, thread_name_prefix="uucv-step") if threads > 1 else (
            contextlib.nullcontext()) as pool:
        state, interrupted = drive(ctx, initial_state(ctx), recorder(record),
                                   progress=progress, pool=pool, parts=threads)
    record.add_final(state.k, state.rows.ids,
                     *final_row(state.rows, state.k, ctx.links.all_roots, ctx.plan))
    return record.result(ctx.fields, field_size_ft=mission.field.size_ft,
                         run_info=run_info(mission), interrupted=interrupted)


def recorder(record: RunRecord) -> PeriodSink:
    """The :data:`PeriodSink` that adds each period of the whole run to ``record``."""
    def on_period(before: RunState, command: BoardCommand, trace: Trace, after: RunState
                  ) -> None:
        record.add_period(before.k, before.board_mode, board_modes(command), before.rows.ids,
                          trace, after.k)
        if after.inbox is not None:
            record.add_heard(before.k, before.rows.ids, C.heard_instants(after.inbox))

    return on_period


def run_info(mission: Mission) -> dict[str, Any]:
    """Where a run came from: mission name and file, seeds, steps (for summary.json)."""
    f = mission.field
    return {"mission": mission.name, "mission_file": str(mission.path), "seed": mission.seed,
            "terrain_seed": f.terrain_seed, "friction_seed": f.friction_seed,
            "dt_s": mission.dt_s, "guidance_period_s": mission.formation.params.guidance_period_s,
            "along_track_trim": mission.formation.params.trim_enabled, "kernel": mission.kernel}


def usable_cores() -> int:
    """CPU cores this process may run on."""
    import os

    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


#: Fewest rows per thread worth a thread of their own in :func:`threaded_control_period`.
MIN_ROWS_PER_THREAD = 256


def threaded_control_period(rows, k0: int, n_steps: int, root: int, plan, config, pool,
                            parts: int, *, sample_yaw: np.ndarray | None = None):
    """:func:`agents.vehicle_step.control_period` over ``parts`` contiguous blocks of the rows
    in the thread pool ``pool``, merged: the same bits as one call (rows are independent).

    ``sample_yaw`` (row indices, int[K]; None: the first root among the rows) as in
    ``control_period``: each block samples the rows of it, and the trace's ``root_yaw`` is
    float[P, K] in the order given.  The compiled period and numpy release the GIL inside
    their loops, so on a machine with free cores the blocks overlap; with ``parts`` <= 1, or
    too few rows, this is one plain call.
    """
    from agents.vehicle_step import Trace, VehicleRows, control_period

    n = rows.ids.size
    parts = min(int(parts), n // MIN_ROWS_PER_THREAD)
    if pool is None or parts <= 1:
        return control_period(rows, k0, n_steps, root, plan, config, sample_yaw=sample_yaw)
    blocks = [slice(int(b[0]), int(b[-1]) + 1)
              for b in np.array_split(np.arange(n), parts)]
    sampled = None if sample_yaw is None else np.asarray(sample_yaw, dtype=np.intp)
    local = [None if sampled is None else sampled[(sampled >= b.start) & (sampled < b.stop)]
             - b.start for b in blocks]
    futures = [pool.submit(control_period,
                           VehicleRows(rows.ids[b], rows.dynamics[b], rows.controller[b],
                                       rows.memory[b]), k0, n_steps, root, plan, config,
                           sample_yaw=yaw)
               for b, yaw in zip(blocks, local, strict=True)]
    done = [f.result() for f in futures]
    out = VehicleRows(rows.ids, *(np.concatenate([getattr(r, name) for r, _ in done])
                                  for name in ("dynamics", "controller", "memory")))
    traces = [t for _, t in done]
    edges = tuple(sorted((e for t in traces for e in t.edges), key=lambda e: e[0]))
    trace = Trace(traces[0].steps, *(np.concatenate([getattr(t, name) for t in traces], axis=1)
                                     for name in ("states", "heading", "speed", "mode")),
                  _merged_yaw(traces, blocks, sampled), edges)
    return out, trace


def _merged_yaw(traces, blocks: list[slice], sampled: np.ndarray | None) -> np.ndarray:
    """The ``root_yaw`` of one call from the blocks' traces: the first root's (the first
    block that has one) when ``sampled`` is None, else float[P, K] with each sampled row's
    column from the block holding it (an empty float array when K is 0, as one call gives)."""
    if sampled is None:
        return next((t.root_yaw for t in traces if t.root_yaw.size), traces[0].root_yaw)
    if sampled.size == 0:
        return np.array([], dtype=float)
    columns: dict[int, np.ndarray] = {}
    for t, b in zip(traces, blocks, strict=True):
        mine = np.flatnonzero((sampled >= b.start) & (sampled < b.stop))
        for j, c in enumerate(mine):
            columns[int(c)] = t.root_yaw[:, j]
    return np.column_stack([columns[c] for c in range(sampled.size)])


def warm_up(mission, log: Callable[[str], None] | None = None) -> None:
    """Compile the mission's kernel now (or load it from numba's cache): one vehicle, one step
    on a flat field, with the argument types of a run, and one compiled period
    (:func:`agents.kernels.compiled_period`).  ``uucv run`` does this once before it forks its
    processes, so they inherit the compiled code instead of each compiling it; ``uucv sim``
    before its first step.  ``log``: told before and after, with the time it took (the first
    use compiles, about 30 s; later ones load numba's cache, in under a second)."""
    if mission.kernel == DEFAULT_KERNEL:
        return
    check_kernel(mission.kernel, f"{mission.path}: kernel")  # unavailable: the mission's line
    if log is not None:
        log(f"{mission.kernel} kernel: compiling it, or loading it from numba's cache ...")
    start = time.monotonic()
    _compile(mission)
    if log is not None:
        log(f"{mission.kernel} kernel: ready in {time.monotonic() - start:.1f} s")


def _compile(mission) -> None:
    """:func:`warm_up`'s calls: each compiled function once with a run's argument types."""
    control_step, dynamics_step = step_functions(mission.kernel)
    fields = Fields(build_field(flat_spec()), build_field(flat_spec(value=1.0, clip=(0.5, 1.5))))
    cfg = controller_config(mission)
    state = S.make_state(x=[1.0], y=[1.0], yaw=[0.0], fields=fields)
    cst, forces = control_step(init_controller(1, cfg), state, np.zeros(1), np.ones(1), cfg,
                               mission.dt_s)
    dynamics_step(state, forces, fields, mission.vehicle, mission.dt_s)
    period = compiled_period(mission.kernel, cfg)
    if period is not None:
        none = np.zeros(0, dtype=np.int64)
        period(state, init_controller(1, cfg), np.zeros(1), np.ones(1), root_rows=none,
               root_heading=np.zeros((1, 0)), yaw_rows=none, output_at=none, config=cfg,
               fields=fields, vehicle=mission.vehicle, dt=mission.dt_s)
