"""The in-process reference run of a mission: world dynamics + controllers + formation guidance.

The run is a loop over one pure function, :func:`sim_step`, that advances the whole batch of
vehicles by one control step dt:

1. every ``dt_g / dt`` steps, formation guidance (:func:`guidance_step`): the central board's
   commands (eq. 3.1-3.5) until the switch rule holds, then each follower's own fuzzy commands
   from its and its leader's navigation data (eq. 3.6-3.7);
2. the group leader's heading command, the polynomial of time, at every step;
3. ``agents.controller.control_step`` then ``world.dynamics.step``.

Time is the integer step index ``k`` (t = k dt), so the guidance instants are exact and the
distributed runtime, which calls the same functions, reproduces this run bit for bit.
:func:`run` is the thin shell that records a :class:`uucv.result.SimResult`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from agents import formation as F
from agents.controller import ControllerConfig, PlantModel, control_step, init_controller
from uucv.result import MODE_CENTRALIZED, MODE_DECENTRALIZED, SimResult
from uucv_common.mission import Mission, MissionError
from world import state as S
from world.dynamics import step as dynamics_step
from world.fields import Fields, build_field, random_friction_spec, random_terrain_spec

#: ``progress(step, total)``: called at every guidance step and once at the end.
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class SimContext:
    """Everything constant during a run (built once by :func:`prepare`)."""

    mission: Mission
    fields: Fields
    controller: ControllerConfig
    fuzzy_heading: Callable[[np.ndarray], np.ndarray]
    topology: F.Topology
    params: F.FormationParams

    @property
    def dt(self) -> float:
        return self.mission.dt_s


@dataclass(frozen=True)
class Guidance:
    """The formation's commands, held between guidance steps.

    Attributes:
        mode: :data:`MODE_CENTRALIZED` or :data:`MODE_DECENTRALIZED` (the whole formation).
        heading_cmd: float[N], rad (the leader's entry is replaced by the polynomial each step).
        speed_cmd: float[N], ft/s.
        dy_prev: float[F], each follower's spacing error dY at the last guidance step, ft.
    """

    mode: int
    heading_cmd: np.ndarray
    speed_cmd: np.ndarray
    dy_prev: np.ndarray


@dataclass(frozen=True)
class SimState:
    """The whole run's state after ``k`` control steps."""

    k: int
    vehicles: np.ndarray  # float[N, world.state.WIDTH]
    controller: np.ndarray  # float[N, K], agents.controller state
    guidance: Guidance


def build_fields(mission: Mission) -> Fields:
    """Terrain and friction fields of the mission, from its seeds."""
    f = mission.field
    sx, sy = f.size_ft
    terrain = random_terrain_spec(f.terrain_seed, size_x_ft=sx, size_y_ft=sy,
                                  knot_spacing_ft=f.knot_spacing_ft, z_min_ft=f.z_range_ft[0],
                                  z_max_ft=f.z_range_ft[1])
    friction = random_friction_spec(f.friction_seed, size_x_ft=sx, size_y_ft=sy,
                                    knot_spacing_ft=f.friction_knot_spacing_ft,
                                    bounds=f.friction_bounds)
    return Fields(terrain=build_field(terrain), friction=build_field(friction))


def load_heading_system(mission: Mission) -> Callable[[np.ndarray], np.ndarray]:
    """The Table 3.1 system of ``formation.rules`` as ``float[F, 2] -> float[F]``.

    Columns of the argument are (dY, RtY); inputs named ``dY`` and ``RtY`` in the file are
    matched by name, other names by declaration order.  Each row is evaluated on its own
    (``fuzzylang.infer_one``), so a follower's command does not depend on the batch.
    """
    import fuzzylang

    path = mission.formation.rules
    engine = fuzzylang.compile(fuzzylang.load(str(path)))
    if len(engine.input_names) != 2 or len(engine.output_names) != 1:
        raise MissionError(
            f"{mission.path}: formation.rules: {path} must have 2 inputs (dY, RtY) and 1 output, "
            f"has {len(engine.input_names)} and {len(engine.output_names)}")

    names = tuple(engine.input_names)
    order = [names.index("dY"), names.index("RtY")] if set(names) == {"dY", "RtY"} else [0, 1]
    columns = np.argsort(order)  # our (dY, RtY) columns placed in the file's input order

    def heading_system(x: np.ndarray) -> np.ndarray:
        # One follower at a time, as each agent evaluates its own: fuzzylang's batched
        # inference can differ from the single-point path in the last bit.
        rows = x[:, columns]
        return np.array([fuzzylang.infer_one(engine, row)[0] for row in rows], dtype=float)

    return heading_system


def prepare(mission: Mission, *, fields: Fields | None = None) -> SimContext:
    """Build fields, controller and fuzzy system of a mission (the slow, once-only part)."""
    # The vehicle knows its own build (mass, gauge, track limit), never the friction field.
    controller = ControllerConfig.from_files(
        mission.gains, mission.annfl, plant=PlantModel.from_vehicle(mission.vehicle)
    )
    return SimContext(
        mission=mission,
        fields=build_fields(mission) if fields is None else fields,
        controller=controller,
        fuzzy_heading=load_heading_system(mission),
        topology=mission.topology(),
        params=mission.formation.params,
    )


def initial_state(ctx: SimContext) -> SimState:
    """Vehicles at rest at their start positions; guidance not yet evaluated."""
    m = ctx.mission
    x, y = m.start_positions()
    vehicles = S.make_state(x=x, y=y, yaw=m.formation.start_heading_rad, fields=ctx.fields,
                            weight_lb=m.vehicle.weight_lb)
    n = x.size
    f = ctx.topology.followers
    dy0 = F.spacing_error(y[f], y[ctx.topology.leaders[f]], ctx.topology.side[f],
                          ctx.params.desired_spacing_ft)
    guidance = Guidance(MODE_CENTRALIZED, np.zeros(n), np.zeros(n), dy0)
    return SimState(0, vehicles, init_controller(n, ctx.controller), guidance)


def leader_command(k: int, ctx: SimContext) -> float:
    """The group leader's heading command at step k, rad."""
    return float(F.leader_heading(k * ctx.dt, ctx.mission.heading_coefficients))


def guidance_step(g: Guidance, vehicles: np.ndarray, k: int, ctx: SimContext) -> Guidance:
    """Formation guidance at step k from every vehicle's navigation data (X, Y, yaw)."""
    topo, params = ctx.topology, ctx.params
    f = topo.followers
    pose = vehicles[:, [S.X, S.Y, S.YAW]]
    mode = g.mode
    if mode == MODE_CENTRALIZED:
        dl = F.lateral_corrections(pose[:, 1], topo)
        if F.should_switch(dl, params):
            mode = MODE_DECENTRALIZED
        else:
            heading, speed = F.centralized_commands(dl, leader_command(k, ctx), params)
            dy = F.spacing_error(pose[f, 1], pose[topo.leaders[f], 1], topo.side[f],
                                 params.desired_spacing_ft)
            return Guidance(mode, heading, speed, dy)
    heading = np.empty(pose.shape[0])
    speed = np.empty(pose.shape[0])
    heading[f], speed[f], dy = F.decentralized_commands(
        pose[f], pose[topo.leaders[f]], topo.side[f], g.dy_prev, ctx.fuzzy_heading, params)
    heading[topo.leader], speed[topo.leader] = leader_command(k, ctx), params.v_nom
    return Guidance(mode, heading, speed, dy)


def commands(g: Guidance, k: int, ctx: SimContext) -> tuple[np.ndarray, np.ndarray]:
    """(heading float[N] rad, speed float[N] ft/s) applied during step k."""
    heading = g.heading_cmd.copy()
    heading[ctx.topology.leader] = leader_command(k, ctx)
    return heading, g.speed_cmd


def sim_step(sim: SimState, ctx: SimContext) -> SimState:
    """Advance the whole batch by one control step dt (guidance first on guidance steps)."""
    g = sim.guidance
    if sim.k % ctx.mission.steps_per_guidance == 0:
        g = guidance_step(g, sim.vehicles, sim.k, ctx)
    heading, speed = commands(g, sim.k, ctx)
    cst, forces = control_step(sim.controller, sim.vehicles, heading, speed, ctx.controller,
                               ctx.dt)
    vehicles = dynamics_step(sim.vehicles, forces, ctx.fields, ctx.mission.vehicle, ctx.dt)
    return SimState(sim.k + 1, vehicles, cst, g)


class _Recorder:
    """Collects the rows of a :class:`SimResult` while the loop runs."""

    def __init__(self) -> None:
        self.t: list[float] = []
        self.states: list[np.ndarray] = []
        self.heading: list[np.ndarray] = []
        self.speed: list[np.ndarray] = []
        self.mode: list[int] = []
        self.events: list[dict[str, Any]] = []
        self.leader_yaw: list[float] = []

    def row(self, t: float, vehicles: np.ndarray, heading: np.ndarray, g: Guidance) -> None:
        """The state at time t and the commands in force from t on."""
        self.t.append(t)
        self.states.append(vehicles)
        self.heading.append(heading)
        self.speed.append(g.speed_cmd)
        self.mode.append(g.mode)

    def events_of_step(self, before: SimState, after: SimState, t: float) -> None:
        """Mode switches decided at time t, and vehicles newly stopped at the boundary."""
        if after.guidance.mode != before.guidance.mode:
            self.events.append({"t": t, "kind": "mode_switch", "from": "centralized",
                                "to": "decentralized"})
        new_edge = S.edge_mask(after.vehicles) & ~S.edge_mask(before.vehicles)
        for v in np.flatnonzero(new_edge):
            self.events.append({"t": t, "kind": "boundary", "vehicle": int(v)})


def run(mission: Mission, *, progress: Progress | None = None,
        fields: Fields | None = None) -> SimResult:
    """Run a mission in one process and return its record (summary filled by uucv.metrics).

    Rows are recorded every ``output_period_s`` (state at t, commands in force from t) and
    once more at the end; the leader's command and yaw at every control step.  Ctrl-C stops
    the loop and returns what was recorded, with ``summary["interrupted"]`` true.
    """
    from uucv.metrics import summarize

    ctx = prepare(mission, fields=fields)
    rec = _Recorder()
    done, interrupted = _loop(ctx, rec, progress)
    fine_t = np.arange(done) * ctx.dt
    n = ctx.topology.leaders.size
    result = SimResult(
        t=np.array(rec.t), states=np.array(rec.states), heading_cmd=np.array(rec.heading),
        speed_cmd=np.array(rec.speed),
        mode=np.repeat(np.array(rec.mode, dtype=np.int8)[:, None], n, axis=1),
        leader=ctx.topology.leader, leaders=ctx.topology.leaders.copy(),
        desired_spacing_ft=ctx.params.desired_spacing_ft, fine_t=fine_t,
        fine_leader_heading_cmd=F.leader_heading(fine_t, mission.heading_coefficients),
        fine_leader_yaw=np.array(rec.leader_yaw[:done]), fields=ctx.fields, events=rec.events,
    )
    result.summary.update(summarize(result, field_size_ft=mission.field.size_ft))
    result.summary.update(run_info(mission))
    result.summary["interrupted"] = interrupted
    return result


def _loop(ctx: SimContext, rec: _Recorder, progress: Progress | None) -> tuple[int, bool]:
    """Step the whole run, recording into ``rec``; returns (steps done, interrupted)."""
    m = ctx.mission
    total, per_out, per_g = m.n_steps, m.steps_per_output, m.steps_per_guidance
    sim = initial_state(ctx)
    lead = ctx.topology.leader
    done = 0
    try:
        for k in range(total):
            new = sim_step(sim, ctx)
            rec.leader_yaw.append(sim.vehicles[lead, S.YAW])
            if k % per_out == 0:
                rec.row(k * ctx.dt, sim.vehicles, commands(new.guidance, k, ctx)[0],
                        new.guidance)
            rec.events_of_step(sim, new, round(k * ctx.dt, 9))
            if progress is not None and k % per_g == 0:
                progress(k, total)
            sim, done = new, k + 1
    except KeyboardInterrupt:
        if not rec.t:
            raise
        rec.events.append({"t": round(done * ctx.dt, 9), "kind": "interrupted"})
        return done, True
    if total % per_out == 0:
        rec.row(total * ctx.dt, sim.vehicles, commands(sim.guidance, total, ctx)[0],
                sim.guidance)
    if progress is not None:
        progress(total, total)
    return done, False


def run_info(mission: Mission) -> dict[str, Any]:
    """Where a run came from: mission name and file, seeds, steps (for summary.json)."""
    f = mission.field
    return {"mission": mission.name, "mission_file": str(mission.path), "seed": mission.seed,
            "terrain_seed": f.terrain_seed, "friction_seed": f.friction_seed,
            "dt_s": mission.dt_s, "guidance_period_s": mission.formation.params.guidance_period_s,
            "along_track_trim": mission.formation.params.trim_enabled}
