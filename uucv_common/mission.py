"""Mission files: a validated YAML description of one run (field, vehicles, controller, formation).

``load_mission(path)`` reads and checks the whole file before anything runs: an unknown key, a
wrong type or an out-of-range value raises :class:`MissionError` with a one-line message naming
the file and the dotted field (``missions/paper.yaml: formation.v_max_ft_s: must be > 0, got -1``).
Relative paths (rule and gains files) are resolved against the mission file's folder.  The schema
is described in ``missions/README.md``; :meth:`Mission.with_overrides` applies the CLI's
``--seed`` and ``--duration``.  The readers of the ``field:``, ``vehicle:`` and ``formation:``
sections are in :mod:`uucv_common.mission_sections`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.formation import build_forest, build_topology
from agents.kernels import KERNELS
from uucv_common import limits
from uucv_common.mission_sections import (
    ONE_GROUP,
    FieldConfig,
    FormationConfig,
    GroupsConfig,
    check_multiple,
    derived_seeds,
    polynomial_problem,
    read_field,
    read_formation,
    read_vehicle,
)
from uucv_common.section import MissionError, Section, describe
from uucv_common.strict_yaml import YamlError, load_yaml
from world.vehicle import VehicleParams

#: Re-exported: the section configs and the seed derivation live in ``mission_sections``.
__all__ = [
    "ONE_GROUP", "FieldConfig", "FormationConfig", "GroupsConfig", "Mission", "MissionError",
    "derived_seeds", "load_document", "load_mission", "parse_mission", "read_text",
]


@dataclass(frozen=True)
class Mission:
    """One validated mission.  Times in s, lengths in ft, angles in rad.

    ``vehicle`` holds the ``vehicle:`` mapping's parameters (``world.vehicle``).
    ``heading_coefficients`` are the leader's heading polynomial C0..Cn (rad / s^i).
    """

    path: Path
    name: str
    seed: int
    duration_s: float
    dt_s: float
    output_period_s: float
    field: FieldConfig
    vehicle: VehicleParams
    gains: Path
    annfl: Path
    formation: FormationConfig
    heading_coefficients: tuple[float, ...]
    #: Vehicles with their own heading rule file (``vehicles: {3: {rules: ...}}``).
    vehicle_rules: Mapping[int, Path] = dataclasses.field(default_factory=dict)
    #: The formation's groups (one by default).
    groups: GroupsConfig = ONE_GROUP
    #: The step functions' implementation (``agents.kernels``): numpy (reference) or numba.
    kernel: str = "numpy"

    @property
    def n_groups(self) -> int:
        return self.groups.count

    @property
    def n_vehicles(self) -> int:
        """Vehicles of the mission: ``formation.count`` per group, times the groups."""
        return self.formation.count * self.groups.count

    def group_plans(self) -> list[tuple[float, ...]]:
        """Each group's heading polynomial (empty for one group following the mission's)."""
        g = self.groups
        if g.count == 1 and not g.heading_coefficients:
            return []
        own = g.heading_coefficients or (tuple(self.heading_coefficients),)
        return [tuple(own[i % len(own)]) for i in range(g.count)]

    @property
    def n_steps(self) -> int:
        """Number of control steps of length dt in the run."""
        return int(round(self.duration_s / self.dt_s))

    @property
    def steps_per_guidance(self) -> int:
        """Control steps per guidance period."""
        return int(round(self.formation.params.guidance_period_s / self.dt_s))

    @property
    def steps_per_output(self) -> int:
        """Control steps per recorded row."""
        return int(round(self.output_period_s / self.dt_s))

    def start_positions(self) -> tuple[np.ndarray, np.ndarray]:
        """Start (X, Y) of every vehicle: abreast along Y, the leader at ``start.y_ft``, ft
        (several groups: each group so, at its place in the grid of groups)."""
        f, g = self.formation, self.groups
        k = np.arange(f.count, dtype=float)
        x = np.full(f.count, f.start_x_ft)
        y = f.start_y_ft + f.initial_spacing_ft * (k - f.leader)
        if g.count == 1:
            return x, y
        group = np.arange(g.count)
        gx = (group // g.across) * g.pitch_x_ft
        gy = (group % g.across) * g.pitch_y_ft
        return (x[None, :] + gx[:, None]).ravel(), (y[None, :] + gy[:, None]).ravel()

    def topology(self):
        """The :class:`agents.formation.Topology` of the formation at its start positions
        (a forest of groups for a multi-group mission)."""
        _, y0 = self.start_positions()
        f, g = self.formation, self.groups
        if g.count == 1:
            return build_topology(np.array(f.leaders), y0, f.params.desired_spacing_ft)
        one = np.array(f.leaders, dtype=np.int64)
        offsets = (np.arange(g.count, dtype=np.int64) * f.count)[:, None]
        leaders = np.where(one[None, :] < 0, -1, one[None, :] + offsets).ravel()
        return build_forest(leaders, y0, f.params.desired_spacing_ft)

    def with_overrides(self, *, seed: int | None = None, duration_s: float | None = None,
                       kernel: str | None = None) -> Mission:
        """The mission with the CLI's ``--seed`` (replaces every field seed), ``--duration``
        and ``--kernel``."""
        if kernel is not None and kernel not in KERNELS:
            raise MissionError(f"--kernel: expected {' or '.join(KERNELS)}, got {kernel!r}")
        m = self if kernel is None else dataclasses.replace(self, kernel=kernel)
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise MissionError(f"--seed: expected an integer >= 0, got {seed!r}")
            t_seed, f_seed = derived_seeds(seed)
            fld = dataclasses.replace(m.field, terrain_seed=t_seed, friction_seed=f_seed)
            m = dataclasses.replace(m, seed=seed, field=fld)
        if duration_s is not None:
            if not (math.isfinite(duration_s) and duration_s > 0):
                raise MissionError(f"--duration: expected seconds > 0, got {duration_s}")
            if duration_s < m.dt_s:
                raise MissionError(f"--duration: {duration_s:g} s is shorter than dt {m.dt_s:g} s")
            problem = limits.steps_problem("--duration", duration_s, m.dt_s) or (
                limits.record_problem(count=m.n_vehicles, duration_s=duration_s,
                                      dt_s=m.dt_s, output_period_s=m.output_period_s))
            for c in (m.heading_coefficients, *m.groups.heading_coefficients):
                problem = problem or polynomial_problem(c, duration_s)
            if problem:
                raise MissionError(f"{m.path}: --duration: {problem}")
            m = dataclasses.replace(m, duration_s=float(duration_s))
        return m


def load_mission(path: str | Path) -> Mission:
    """Read and validate a mission YAML file (see ``missions/README.md``)."""
    path = Path(path)
    return parse_mission(load_document(path), path)


def load_document(path: Path) -> Any:
    """The mission file's YAML document, not yet validated (``uucv sweep`` edits it first)."""
    text = read_text(path, "mission file")
    try:
        return load_yaml(text, str(path))
    except YamlError as exc:
        raise MissionError(str(exc)) from None


def read_text(path: Path, what: str, field: str = "") -> str:
    """The UTF-8 text of ``path``; unreadable or not UTF-8 -> :class:`MissionError`."""
    where = f"{path}: {field + ': ' if field else ''}"
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise MissionError(f"{where}cannot read {what}: {exc.strerror or exc}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        bom = " (it starts with a UTF-16 byte-order mark)" if data[:2] in (
            b"\xff\xfe", b"\xfe\xff") else ""
        raise MissionError(f"{where}{what} is not UTF-8 text: byte {exc.start} "
                           f"(0x{data[exc.start]:02x}){bom}; save it as UTF-8") from None


def parse_mission(data: Any, path: Path) -> Mission:
    """Validate an already-parsed mission document from file ``path``."""
    top = Section(data if data is not None else {}, path)
    base = path.parent
    seed = top.integer("seed", lo=0)
    dt = top.number("dt_s", lo=0.0, lo_open=True, hi=1.0)
    duration = top.number("duration_s", lo=dt)
    limits.check_steps(top, "duration_s", duration, dt)
    field = read_field(top.section("field"), seed)
    vehicle = read_vehicle(top.section("vehicle"), field)
    formation, groups = read_formation(top.section("formation"), base, dt, field, vehicle)
    n_vehicles = formation.count * groups.count
    output_period = top.number("output_period_s", formation.params.guidance_period_s,
                               lo=0.0, lo_open=True)
    check_multiple(top, "output_period_s", output_period, dt)
    problem = limits.record_problem(count=n_vehicles, duration_s=duration, dt_s=dt,
                                    output_period_s=output_period)
    if problem:
        top.fail("output_period_s", problem)
    controller = top.section("controller")
    gains = controller.file("gains", base, utf8=True)
    _check_yaml_file(controller, "gains", gains)
    annfl = controller.file("annfl", base)
    controller.done()
    heading = top.section("leader_heading")
    coefficients = heading.numbers("coefficients_rad")
    _check_polynomial(heading, "coefficients_rad", coefficients, duration)
    heading.done()
    for i, own in enumerate(groups.heading_coefficients):
        problem = polynomial_problem(own, duration)
        if problem:
            raise MissionError(f"{path}: formation.groups.leader_heading[{i}]: {problem}")
    name = top.string("name", path.stem)
    vehicle_rules = _read_vehicles(top, base, n_vehicles)
    kernel = top.string("kernel", "numpy")
    top.require("kernel", kernel in KERNELS,
                f"expected {' or '.join(KERNELS)}, got {describe(kernel)}")
    top.done()
    return Mission(path, name, seed, duration, dt, output_period, field, vehicle, gains, annfl,
                   formation, coefficients, vehicle_rules, groups, kernel)


def _read_vehicles(top: Section, base: Path, count: int) -> dict[int, Path]:
    """``vehicles:``: per-vehicle settings by index; today each may name its own ``rules``."""
    data = top.raw("vehicles", {})
    if not isinstance(data, Mapping):
        top.fail("vehicles", f"expected a mapping of vehicle index -> settings, got "
                 f"{describe(data)}")
    rules: dict[int, Path] = {}
    for key, value in data.items():
        if isinstance(key, bool) or not isinstance(key, int) or not 0 <= key < count:
            top.fail("vehicles", f"expected vehicle indices 0..{count - 1}, got {describe(key)}")
        sec = Section(value, top.path, f"vehicles.{key}")
        rules[key] = sec.file("rules", base)
        sec.done()
    return rules


def _check_yaml_file(sec: Section, key: str, path: Path) -> None:
    """A YAML file the mission names must pass the same strict reading (duplicate keys,
    nesting, aliases) as the mission itself."""
    try:
        load_yaml(path.read_text(encoding="utf-8"), str(path))
    except YamlError as exc:
        sec.fail(key, str(exc))


def _check_polynomial(sec: Section, key: str, coefficients: tuple[float, ...],
                      duration: float) -> None:
    """The heading polynomial must stay finite over the run."""
    problem = polynomial_problem(coefficients, duration)
    if problem:
        sec.fail(key, problem)


