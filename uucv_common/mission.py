"""Mission files: a validated YAML description of one run (field, vehicles, controller, formation).

``load_mission(path)`` reads and checks the whole file before anything runs: an unknown key, a
wrong type or an out-of-range value raises :class:`MissionError` with a one-line message naming
the file and the dotted field (``missions/paper.yaml: formation.v_max_ft_s: must be > 0, got -1``).
Relative paths (rule and gains files) are resolved against the mission file's folder.  The schema
is described in ``missions/README.md``; :meth:`Mission.with_overrides` applies the CLI's
``--seed`` and ``--duration``.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from agents.formation import FormationParams, build_topology, chain_leaders
from uucv_common.errors import UucvError
from world.vehicle import VehicleParams

_MISSING = object()
#: Relative tolerance when checking that periods are whole multiples of dt.
_MULTIPLE_TOL = 1e-9


class MissionError(UucvError):
    """A mission file that cannot be used; the message is ``file: field: problem``."""


@dataclass(frozen=True)
class FieldConfig:
    """The mission field: terrain and friction (``field:``).  Lengths in ft."""

    size_ft: tuple[float, float]
    z_range_ft: tuple[float, float]
    knot_spacing_ft: float
    terrain_seed: int
    friction_bounds: tuple[float, float]
    friction_knot_spacing_ft: float
    friction_seed: int


@dataclass(frozen=True)
class FormationConfig:
    """The formation (``formation:``).  Vehicles are indexed in order of increasing start Y."""

    count: int
    leader: int
    leaders: tuple[int, ...]
    initial_spacing_ft: float
    start_x_ft: float
    start_y_ft: float
    start_heading_rad: float
    rules: Path
    params: FormationParams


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
        """Start (X, Y) of every vehicle: abreast along Y, the leader at ``start.y_ft``, ft."""
        f = self.formation
        k = np.arange(f.count, dtype=float)
        x = np.full(f.count, f.start_x_ft)
        return x, f.start_y_ft + f.initial_spacing_ft * (k - f.leader)

    def topology(self):
        """The :class:`agents.formation.Topology` of the formation at its start positions."""
        _, y0 = self.start_positions()
        f = self.formation
        return build_topology(np.array(f.leaders), y0, f.params.desired_spacing_ft)

    def with_overrides(self, *, seed: int | None = None, duration_s: float | None = None
                       ) -> Mission:
        """The mission with the CLI's ``--seed`` (replaces every field seed) and ``--duration``."""
        m = self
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
            m = dataclasses.replace(m, duration_s=float(duration_s))
        return m


def derived_seeds(seed: int) -> tuple[int, int]:
    """Independent (terrain, friction) seeds spawned from one mission seed (``SeedSequence``)."""
    children = np.random.SeedSequence(seed).spawn(2)
    return tuple(int(c.generate_state(1, dtype=np.uint32)[0]) for c in children)


def load_mission(path: str | Path) -> Mission:
    """Read and validate a mission YAML file (see ``missions/README.md``)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise MissionError(f"{path}: cannot read mission file: {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise MissionError(f"{path}: invalid YAML: {_yaml_problem(exc)}") from None
    return parse_mission(data, path)


def _yaml_problem(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    if mark is not None:
        return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return problem


def parse_mission(data: Any, path: Path) -> Mission:
    """Validate an already-parsed mission document from file ``path``."""
    top = Section(data if data is not None else {}, path)
    base = path.parent
    seed = top.integer("seed", lo=0)
    dt = top.number("dt_s", lo=0.0, lo_open=True, hi=1.0)
    duration = top.number("duration_s", lo=dt)
    field = _read_field(top.section("field"), seed)
    formation = _read_formation(top.section("formation"), base, dt, field)
    output_period = top.number("output_period_s", formation.params.guidance_period_s,
                               lo=0.0, lo_open=True)
    _check_multiple(top, "output_period_s", output_period, dt)
    controller = top.section("controller")
    gains, annfl = controller.file("gains", base), controller.file("annfl", base)
    controller.done()
    vehicle = _read_vehicle(top.section("vehicle"))
    heading = top.section("leader_heading")
    coefficients = heading.numbers("coefficients_rad")
    heading.done()
    name = top.string("name", path.stem)
    vehicle_rules = _read_vehicles(top, base, formation.count)
    top.done()
    return Mission(path, name, seed, duration, dt, output_period, field, vehicle, gains, annfl,
                   formation, coefficients, vehicle_rules)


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


def _check_multiple(sec: Section, key: str, period: float, dt: float) -> None:
    ratio = period / dt
    sec.require(key, abs(ratio - round(ratio)) <= _MULTIPLE_TOL * ratio and round(ratio) >= 1,
                f"must be a whole multiple of dt_s ({dt:g} s), got {period:g}")


def _read_field(sec: Section, seed: int) -> FieldConfig:
    size = sec.numbers("size_ft", length=2)
    for i, v in enumerate(size):
        sec.require(f"size_ft[{i}]", v > 0, f"must be > 0, got {v:g}")
    z_range = sec.interval("z_range_ft")
    t_seed, f_seed = derived_seeds(seed)
    terrain = sec.section("terrain", {})
    knots = terrain.number("knot_spacing_ft", 100.0, lo=1.0)
    terrain_seed = terrain.integer("seed", t_seed, lo=0)
    terrain.done()
    friction = sec.section("friction")
    bounds = friction.interval("bounds", lo=0.0, strict=False)
    friction.require("bounds", bounds[0] > 0, f"lower bound must be > 0, got {bounds[0]:g}")
    f_knots = friction.number("knot_spacing_ft", 50.0, lo=1.0)
    friction_seed = friction.integer("seed", f_seed, lo=0)
    friction.done()
    sec.done()
    return FieldConfig(tuple(size), z_range, knots, terrain_seed, bounds, f_knots, friction_seed)


def _read_vehicle(sec: Section) -> VehicleParams:
    """The ``vehicle:`` mapping: known parameter names to numbers (defaults for the rest)."""
    known = {f.name for f in dataclasses.fields(VehicleParams)}
    for key in list(sec.data):
        if str(key) in known:
            sec.number(str(key), lo=0.0)
    sec.seen.update(known)
    sec.done()
    try:
        return VehicleParams.from_mapping(dict(sec.data), source=f"{sec.path}: vehicle")
    except UucvError as exc:
        raise MissionError(str(exc).replace(": vehicle: ", ": vehicle.", 1)) from None


def _read_formation(sec: Section, base: Path, dt: float, field: FieldConfig) -> FormationConfig:
    count = sec.integer("count", lo=1)
    leader = sec.integer("leader", (count - 1) // 2, lo=0, hi=count - 1)
    leaders = _read_topology(sec, count, leader)
    initial = sec.number("initial_spacing_ft", lo=0.0, lo_open=True)
    desired = sec.number("desired_spacing_ft", lo=0.0, lo_open=True)
    start = sec.section("start", {})
    x0 = start.number("x_ft", 50.0)
    y0 = start.number("y_ft", field.size_ft[1] / 2)
    heading0 = start.number("heading_rad", 0.0, lo=-math.pi, hi=math.pi)
    _check_inside(start, field, x0, y0, initial, count, leader)
    start.done()
    v_nom = sec.number("v_nom_ft_s", lo=0.0, lo_open=True)
    v_max = sec.number("v_max_ft_s", lo=v_nom)
    v_min = sec.number("v_min_ft_s", lo=0.0, lo_open=True, hi=v_nom)
    period = sec.number("guidance_period_s", lo=dt)
    _check_multiple(sec, "guidance_period_s", period, dt)
    dy_scale = sec.raw("dy_scale_ft", None)
    if dy_scale is not None:
        dy_scale = sec.number("dy_scale_ft", lo=0.0, lo_open=True)
    rules = sec.file("rules", base)
    trim = sec.section("along_track_trim", {})
    trim_on = trim.boolean("enabled", False)
    trim_gain = trim.number("gain_per_s", 0.2, lo=0.0)
    trim.done()
    sec.done()
    params = FormationParams(desired, v_nom, v_max, v_min, period, dy_scale, trim_on, trim_gain)
    return FormationConfig(count, leader, leaders, initial, x0, y0, heading0, rules, params)


def _read_topology(sec: Section, count: int, leader: int) -> tuple[int, ...]:
    """``topology: chain`` (the paper's) or an explicit list: each vehicle's leader, -1 for one."""
    value = sec.raw("topology", "chain")
    if value == "chain":
        return tuple(int(v) for v in chain_leaders(count, leader))
    if not isinstance(value, list) or not all(
        isinstance(v, int) and not isinstance(v, bool) for v in value
    ):
        sec.fail("topology", f"expected 'chain' or a list of leader indices, got {describe(value)}")
    sec.require("topology", len(value) == count,
                f"expected {count} leader indices (one per vehicle), got {len(value)}")
    sec.require("topology", value[leader] == -1,
                f"the group leader (vehicle {leader}) must have leader -1, got {value[leader]}")
    try:
        build_topology(np.array(value), np.arange(count, dtype=float), 1.0)
    except ValueError as exc:
        sec.fail("topology", str(exc))
    return tuple(value)


def _check_inside(sec: Section, field: FieldConfig, x0: float, y0: float, spacing: float,
                  count: int, leader: int) -> None:
    """Every start position must lie strictly inside the field."""
    w, h = field.size_ft
    sec.require("x_ft", 0 < x0 < w, f"must be inside the field (0, {w:g}) ft, got {x0:g}")
    lo, hi = y0 - spacing * leader, y0 + spacing * (count - 1 - leader)
    sec.require("y_ft", 0 < lo and hi < h,
                f"the vehicles would start at Y {lo:g}..{hi:g} ft, outside the field (0, {h:g})")


# --- a small reader for validated YAML mappings ----------------------------------------------


def describe(value: Any) -> str:
    """A short representation of a bad value for an error message."""
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


class Section:
    """One mapping of a mission document, at dotted path ``prefix`` in file ``path``."""

    def __init__(self, data: Any, path: Path | str, prefix: str = "") -> None:
        self.path = str(path)
        self.prefix = prefix
        if not isinstance(data, Mapping):
            self.fail("", f"expected a mapping, got {describe(data)}")
        self.data = data
        self.seen: set[str] = set()

    def field(self, key: str) -> str:
        """The dotted name of ``key`` in this section."""
        return f"{self.prefix}.{key}" if self.prefix else key

    def fail(self, key: str, message: str) -> None:
        """Raise a :class:`MissionError` about ``key`` (or the section itself if empty)."""
        name = self.field(key) if key else (self.prefix or "<top level>")
        raise MissionError(f"{self.path}: {name}: {message}")

    def raw(self, key: str, default: Any = _MISSING) -> Any:
        """The value at ``key``; missing and no default -> error."""
        self.seen.add(key)
        if key in self.data:
            return self.data[key]
        if default is _MISSING:
            self.fail(key, "required field is missing")
        return default

    def section(self, key: str, default: Any = _MISSING) -> Section:
        """The sub-mapping at ``key`` (an empty one if missing and ``default`` is ``{}``)."""
        return Section(self.raw(key, default), self.path, self.field(key))

    def number(self, key: str, default: Any = _MISSING, *, lo: float | None = None,
               hi: float | None = None, lo_open: bool = False) -> float:
        """A finite real number in [lo, hi] (``(lo, hi]`` with ``lo_open``)."""
        value = self.raw(key, default)
        return self.check_number(key, value, lo=lo, hi=hi, lo_open=lo_open)

    def check_number(self, key, value, *, lo=None, hi=None, lo_open=False) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            self.fail(key, f"expected a number, got {describe(value)}")
        value = float(value)
        if not math.isfinite(value):
            self.fail(key, f"expected a finite number, got {value}")
        if lo is not None and (value <= lo if lo_open else value < lo):
            self.fail(key, f"must be {'>' if lo_open else '>='} {lo:g}, got {value:g}")
        if hi is not None and value > hi:
            self.fail(key, f"must be <= {hi:g}, got {value:g}")
        return value

    def integer(self, key: str, default: Any = _MISSING, *, lo: int | None = None,
                hi: int | None = None) -> int:
        """An integer in [lo, hi]."""
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"expected an integer, got {describe(value)}")
        if lo is not None and value < lo:
            self.fail(key, f"must be >= {lo}, got {value}")
        if hi is not None and value > hi:
            self.fail(key, f"must be <= {hi}, got {value}")
        return int(value)

    def boolean(self, key: str, default: Any = _MISSING) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            self.fail(key, f"expected true or false, got {describe(value)}")
        return value

    def string(self, key: str, default: Any = _MISSING) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str) or not value:
            self.fail(key, f"expected a non-empty string, got {describe(value)}")
        return value

    def numbers(self, key: str, default: Any = _MISSING, *, length: int | None = None
                ) -> tuple[float, ...]:
        """A list of finite numbers (exactly ``length`` long if given)."""
        value = self.raw(key, default)
        if not isinstance(value, list | tuple):
            self.fail(key, f"expected a list of numbers, got {describe(value)}")
        if length is not None and len(value) != length:
            self.fail(key, f"expected {length} numbers, got {len(value)}")
        if not value:
            self.fail(key, "expected at least one number, got an empty list")
        return tuple(self.check_number(f"{key}[{i}]", v) for i, v in enumerate(value))

    def interval(self, key: str, default: Any = _MISSING, *, lo: float | None = None,
                 strict: bool = True) -> tuple[float, float]:
        """A pair ``[a, b]`` with ``a < b`` (``a <= b`` if not ``strict``), both >= lo."""
        a, b = self.numbers(key, default, length=2)
        if lo is not None and a < lo:
            self.fail(key, f"lower bound must be >= {lo:g}, got {a:g}")
        if (a >= b) if strict else (a > b):
            self.fail(key, f"expected [low, high] with low {'<' if strict else '<='} high, "
                      f"got [{a:g}, {b:g}]")
        return a, b

    def file(self, key: str, base: Path, default: Any = _MISSING) -> Path:
        """A path to an existing file, relative paths resolved against ``base`` (a folder)."""
        value = self.string(key, default)
        path = Path(value)
        if not path.is_absolute():
            path = base / path
        if not path.is_file():
            self.fail(key, f"file not found: {path}")
        return path

    def require(self, key: str, ok: bool, message: str) -> None:
        """Fail with ``message`` about ``key`` unless ``ok``."""
        if not ok:
            self.fail(key, message)

    def done(self) -> None:
        """Reject keys that were never read (unknown fields), suggesting the closest known one."""
        for key in self.data:
            if key not in self.seen:
                hint = _closest(str(key), self.seen)
                extra = f" (did you mean '{hint}'?)" if hint else ""
                self.fail(str(key), "unknown field" + extra)


def _closest(key: str, known: set[str]) -> str | None:
    match = difflib.get_close_matches(key, sorted(known), n=1, cutoff=0.6)
    return match[0] if match else None
