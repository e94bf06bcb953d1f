"""One vehicle's own step between two guidance instants: pure, over a vehicle axis.

What an agent process runs for its vehicle, and what ``uucv sim`` runs for all vehicles at
once (a row stepped alone or in a batch gives the same bits):

1. :func:`guidance_update` at a guidance instant: the vehicle's new commands from the board's
   command (centralized mode) or, in decentralized mode, from its own navigation data and its
   leader's at the same instant (eq. 3.6-3.7, the Table 3.1 fuzzy system); the group leader
   follows the plan (its heading polynomial at V_nom);
2. :func:`control_period`: the vehicle's controller and dynamics through the guidance period,
   step by step, returning the new rows and a :class:`Trace` of what the record needs (the
   rows at output instants, the group leader's yaw at every step, boundary arrivals).

A vehicle's rows: its dynamics state (``world.state``), its controller state
(``agents.controller``) and its guidance memory (:data:`MEMORY_COLUMNS`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from agents import formation as F
from agents.board_step import BoardCommand
from agents.controller import ControllerConfig
from agents.formation import MODE_CENTRALIZED
from agents.guidance import Links, Plan
from agents.kernels import DEFAULT as DEFAULT_KERNEL
from agents.kernels import compiled_period, step_functions
from world import state as S

#: Columns of the guidance memory ``float[N, MEMORY_WIDTH]``.
MEMORY_COLUMNS: tuple[str, ...] = (
    "mode",         # MODE_CENTRALIZED or MODE_DECENTRALIZED
    "heading_cmd",  # rad, the heading in force (the group leader's is replaced at every step)
    "speed_cmd",    # ft/s, the speed in force
    "dy_prev",      # ft, spacing error dY at the last guidance instant (followers)
)
MODE, HEADING_CMD, SPEED_CMD, DY_PREV = range(4)
MEMORY_WIDTH = len(MEMORY_COLUMNS)

#: The Table 3.1 heading system: float[F, 2] (dY, RtY) -> float[F] (normalized output).
HeadingSystem = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class RulesByVehicle:
    """Heading systems per vehicle: ``own`` (mission id -> system) and a ``default``."""

    default: HeadingSystem
    own: Mapping[int, HeadingSystem]

    def evaluate(self, x: np.ndarray, ids: np.ndarray) -> np.ndarray:
        """Each row of ``x`` through the system of vehicle ``ids[row]``."""
        out = np.empty(x.shape[0])
        chosen = np.array([self.own.get(int(i), self.default) for i in ids], dtype=object)
        for system in {id(s): s for s in chosen}.values():
            rows = np.flatnonzero([c is system for c in chosen])
            out[rows] = system(x[rows])
        return out


def _system_for(rules: HeadingSystem | RulesByVehicle, ids: np.ndarray) -> HeadingSystem:
    if isinstance(rules, RulesByVehicle):
        return lambda x: rules.evaluate(x, ids)
    return rules


@dataclass(frozen=True)
class VehicleRows:
    """The state of ``N`` vehicles (one row each; ``ids`` are their mission indices)."""

    ids: np.ndarray  # int[N]
    dynamics: np.ndarray  # float[N, world.state.WIDTH]
    controller: np.ndarray  # float[N, agents.controller.WIDTH]
    memory: np.ndarray  # float[N, MEMORY_WIDTH]

    def nav(self) -> np.ndarray:
        """float[N, 3], the navigation data (X ft, Y ft, yaw rad) published to the others."""
        return self.dynamics[:, [S.X, S.Y, S.YAW]]


@dataclass(frozen=True)
class VehicleConfig:
    """What one vehicle runs with (its own controller and rule files may differ per vehicle)."""

    controller: ControllerConfig
    heading_system: HeadingSystem
    vehicle: object  # world.vehicle.VehicleParams
    fields: object  # world.fields.Fields
    #: Implementation of the controller and dynamics steps (``agents.kernels``).
    kernel: str = DEFAULT_KERNEL


@dataclass(frozen=True)
class Trace:
    """What a :func:`control_period` leaves for the record.

    Attributes:
        steps: int[R], control steps of the output instants in the period.
        states: float[R, N, world.state.WIDTH], the rows at those steps.
        heading: float[R, N], headings in force from those steps on, rad.
        speed: float[R, N], speeds in force, ft/s.
        mode: int8[R, N], modes in force.
        root_yaw: float[P], the group leader's yaw before each control step of the period (empty
            when none of the rows is the group leader).
        edges: (step, vehicle id) of each arrival at the field boundary in the period (the step
            whose dynamics stopped the vehicle).
    """

    steps: np.ndarray
    states: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    mode: np.ndarray
    root_yaw: np.ndarray
    edges: tuple[tuple[int, int], ...]


def initial_memory(n: int) -> np.ndarray:
    """Guidance memory before the first instant: centralized, no command yet."""
    memory = np.zeros((n, MEMORY_WIDTH))
    memory[:, MODE] = MODE_CENTRALIZED
    return memory


def guidance_update(rows: VehicleRows, leader_nav: np.ndarray, links: Links,
                    command: BoardCommand, k: int, plan: Plan,
                    heading_system: HeadingSystem | RulesByVehicle) -> np.ndarray:
    """The rows' new guidance memory at guidance step ``k``.

    Args:
        rows: the vehicles (their own navigation data and memory).
        leader_nav: float[N, 3], each row's leader's navigation data at step k (rows without a
            leader, or in centralized mode, are not read).
        links: the links in force.
        command: the board's command at step k (indexed by mission id).
        k: control step index of the instant.
        plan: the formation's plan.
        heading_system: the Table 3.1 system, one for all rows or :class:`RulesByVehicle`.
    """
    memory = rows.memory.copy()
    ids = rows.ids
    vehicle_mode = command.vehicle_modes(plan.topology.group_of[ids])
    memory[:, MODE] = vehicle_mode
    central = vehicle_mode == MODE_CENTRALIZED
    if central.any():
        c = np.flatnonzero(central)
        memory[c, HEADING_CMD] = command.heading[ids[c]]
        memory[c, SPEED_CMD] = command.speed[ids[c]]
        memory[c, DY_PREV] = command.dy[ids[c]]
    if central.all():
        return memory
    is_root = root_mask(ids, links.all_roots) & ~central
    follows = (links.leaders[ids] >= 0) & ~central
    if follows.any():
        f = np.flatnonzero(follows)
        fid = ids[f]
        heading, speed, dy = F.decentralized_commands(
            rows.nav()[f], leader_nav[f], links.side[fid], memory[f, DY_PREV],
            _system_for(heading_system, fid), plan.params, spacing_ft=links.spacing_ft[fid])
        memory[f, HEADING_CMD], memory[f, SPEED_CMD], memory[f, DY_PREV] = heading, speed, dy
    memory[is_root, HEADING_CMD] = plan.root_commands(ids[is_root], k)
    memory[is_root, SPEED_CMD] = plan.params.v_nom
    return memory


def hold_course(before: np.ndarray, memory: np.ndarray, silent: np.ndarray,
                speed_ft_s: float) -> np.ndarray:
    """The guidance memory with the ``silent`` rows (bool[N]: followers whose leader has been
    silent too long) holding the heading and spacing error they had before the instant, at
    ``speed_ft_s`` (0: they stop); the other rows as ``memory`` has them."""
    if not silent.any():
        return memory
    memory = memory.copy()
    memory[silent, HEADING_CMD] = before[silent, HEADING_CMD]
    memory[silent, DY_PREV] = before[silent, DY_PREV]
    memory[silent, SPEED_CMD] = speed_ft_s
    return memory


def root_mask(ids: np.ndarray, root) -> np.ndarray:
    """bool[N], the rows whose id is ``root`` (one id, or any of int[G])."""
    if np.ndim(root) == 0:
        return ids == root
    root = np.asarray(root)
    if ids.size * root.size <= SMALL_MEMBERSHIP:  # an agent's few rows: 4 us, np.isin's 17
        return (ids[:, None] == root[None, :]).any(axis=1)
    return np.isin(ids, root)


#: Rows x roots up to which :func:`root_mask` compares all pairs instead of ``np.isin``.
SMALL_MEMBERSHIP = 4096


def commands_at(rows: VehicleRows, k: int, root, plan: Plan, *,
                is_root: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """(heading rad, speed ft/s) in force during control step ``k``, float[N] each.

    ``root``: the mission id of the vehicle following the plan, or int[G] of them (one per
    group); each follows its own group's heading polynomial.  ``is_root``: the rows' mask
    of ``root`` when already known (:func:`root_mask`).
    """
    heading = rows.memory[:, HEADING_CMD].copy()
    is_root = root_mask(rows.ids, root) if is_root is None else is_root
    if is_root.any():
        heading[is_root] = plan.root_commands(rows.ids[is_root], k)
    return heading, np.ascontiguousarray(rows.memory[:, SPEED_CMD])


def control_period(rows: VehicleRows, k0: int, n_steps: int, root, plan: Plan,
                   config: VehicleConfig, *, sample_yaw=None) -> tuple[VehicleRows, Trace]:
    """Step the rows' controllers and dynamics ``n_steps`` control steps from step ``k0``.

    ``root`` is the group leader's mission id (or int[G], every group's): its heading
    command is its plan's polynomial at every step.  The trace's ``root_yaw`` samples the
    first root among the rows, or with ``sample_yaw`` (row indices, int[K]) those rows:
    float[P, K].  Returns the rows at step ``k0 + n_steps`` and the period's :class:`Trace`.

    With the numba kernel the period is one compiled call (:func:`compiled_control_period`),
    else the loop of :func:`stepped_control_period`; the two give the same bits.
    """
    period = compiled_period(config.kernel, config.controller)
    if period is None:
        return stepped_control_period(rows, k0, n_steps, root, plan, config,
                                      sample_yaw=sample_yaw)
    return compiled_control_period(period, rows, k0, n_steps, root, plan, config,
                                   sample_yaw=sample_yaw)


def compiled_control_period(period, rows: VehicleRows, k0: int, n_steps: int, root,
                            plan: Plan, config: VehicleConfig, *, sample_yaw=None
                            ) -> tuple[VehicleRows, Trace]:
    """:func:`control_period` through ``period`` (``agents.period_numba.run_period``): the
    group leaders' headings of every step and the output steps found here, the steps in one
    compiled call, its arrays made into the :class:`Trace` of :func:`stepped_control_period`."""
    root_rows = np.flatnonzero(root_mask(rows.ids, root))
    yaw_rows = root_rows[:1] if sample_yaw is None else np.asarray(sample_yaw, dtype=np.intp)
    steps = np.arange(k0, k0 + n_steps, dtype=np.int64)
    output_steps = steps[steps % plan.steps_per_output == 0]
    speed = np.ascontiguousarray(rows.memory[:, SPEED_CMD])
    dyn, cst, states, heading, yaw, arrivals = period(
        rows.dynamics, rows.controller, rows.memory[:, HEADING_CMD], speed,
        root_rows=root_rows, root_heading=plan.root_commands_over(rows.ids[root_rows], k0,
                                                                  n_steps),
        yaw_rows=yaw_rows, output_at=output_steps - k0, config=config.controller,
        fields=config.fields, vehicle=config.vehicle, dt=plan.dt)
    step, row = np.nonzero(arrivals)
    r = output_steps.size
    if yaw.size == 0:
        yaw = np.array([], dtype=float)
    elif sample_yaw is None:
        yaw = np.ascontiguousarray(yaw[:, 0])
    trace = Trace(output_steps, states, heading, np.repeat(speed[None, :], r, axis=0),
                  np.repeat(rows.memory[None, :, MODE].astype(np.int8), r, axis=0), yaw,
                  tuple(zip((k0 + step).tolist(), rows.ids[row].tolist(), strict=True)))
    return VehicleRows(rows.ids, dyn, cst, rows.memory), trace


def stepped_control_period(rows: VehicleRows, k0: int, n_steps: int, root, plan: Plan,
                           config: VehicleConfig, *, sample_yaw=None
                           ) -> tuple[VehicleRows, Trace]:
    """:func:`control_period` step by step, the kernel's step functions called from Python
    at each step (the numpy kernel's period, and the reference of the compiled one)."""
    dyn, cst = rows.dynamics, rows.controller
    out_steps, out_states, out_heading, out_speed = [], [], [], []
    is_root = root_mask(rows.ids, root)
    root_row = np.flatnonzero(is_root)[:1] if sample_yaw is None else (
        np.asarray(sample_yaw, dtype=np.intp))
    root_yaw = []
    edges: list[tuple[int, int]] = []
    dt = plan.dt
    control_step, dynamics_step = step_functions(config.kernel)
    for k in range(k0, k0 + n_steps):
        current = VehicleRows(rows.ids, dyn, cst, rows.memory)
        heading, speed = commands_at(current, k, root, plan, is_root=is_root)
        if root_row.size:
            root_yaw.append(dyn[root_row[0], S.YAW] if sample_yaw is None else
                            dyn[root_row, S.YAW])
        if k % plan.steps_per_output == 0:
            out_steps.append(k)
            out_states.append(dyn)
            out_heading.append(heading)
            out_speed.append(speed)
        cst, forces = control_step(cst, dyn, heading, speed, config.controller, dt)
        new = dynamics_step(dyn, forces, config.fields, config.vehicle, dt)
        arrived = S.edge_arrivals(dyn, new)
        edges.extend((k, int(rows.ids[i])) for i in np.flatnonzero(arrived))
        dyn = new
    n, r = rows.ids.size, len(out_steps)
    mode = np.repeat(rows.memory[None, :, MODE].astype(np.int8), r, axis=0)
    trace = Trace(np.array(out_steps, dtype=np.int64),
                  np.array(out_states).reshape(r, n, S.WIDTH),
                  np.array(out_heading).reshape(r, n), np.array(out_speed).reshape(r, n),
                  mode, np.array(root_yaw, dtype=float), tuple(edges))
    return VehicleRows(rows.ids, dyn, cst, rows.memory), trace


def final_row(rows: VehicleRows, k: int, root, plan: Plan) -> tuple[np.ndarray, ...]:
    """(state float[N, W], heading float[N], speed float[N], mode int8[N]) recorded at the
    end of a run, step ``k``: the state reached and the commands in force."""
    heading, speed = commands_at(rows, k, root, plan)
    return rows.dynamics, heading, speed, rows.memory[:, MODE].astype(np.int8)
