"""Mission files: a validated YAML description of one run (field, vehicles, controller, formation).

``load_mission(path)`` reads and checks the whole file before anything runs: an unknown key, a
wrong type or an out-of-range value raises :class:`MissionError` with a one-line message naming
the file and the dotted field (``missions/paper.yaml: formation.v_max_ft_s: must be > 0, got -1``).
Relative paths (rule and gains files) are resolved against the mission file's folder.  The schema
is described in ``missions/README.md``; :meth:`Mission.with_overrides` applies the CLI's
``--seed`` and ``--duration``.  The readers of the ``field:``, ``vehicle:`` and ``formation:``
sections are in :mod:`uucv.mission`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agents.comms import PREDICTORS, SILENCE_BEHAVIOURS
from agents.formation import FormationParams, build_forest, build_topology, chain_leaders
from agents.kernels import KERNELS
from uucv_common import limits
from uucv_common.errors import UucvError, YamlError
from uucv_common.files import read_document
from uucv_common.section import MISSING, MissionError, Section, as_float, describe
from uucv_common.yaml_cache import cached_load_yaml
from world.vehicle import PARAMETER_RANGES, VehicleParams

#: Relative tolerance when checking that periods are whole multiples of dt.
_MULTIPLE_TOL = 1e-9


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
class GroupsConfig:
    """Several leader-follower groups (``formation.groups:``), each a copy of the formation.

    Group g's leader starts at ``(start.x_ft + (g // across) pitch_x_ft,
    start.y_ft + (g % across) pitch_y_ft)``; its vehicles are ``g * count .. g * count +
    count - 1`` (by increasing start Y within the group).  Group g follows heading
    polynomial ``heading_coefficients[g % len]`` (empty: the mission's ``leader_heading``).
    """

    count: int
    across: int
    pitch_x_ft: float
    pitch_y_ft: float
    heading_coefficients: tuple[tuple[float, ...], ...] = ()


ONE_GROUP = GroupsConfig(1, 1, 0.0, 0.0)

#: The speed of sound in sea water, ft/s (about 1,500 m/s; docs/comms.md).
SOUND_SPEED_FT_S = 4900.0


@dataclass(frozen=True)
class CommsConfig:
    """The underwater link between the vehicles (``comms:``; docs/comms.md).  Times in s.

    ``loss_by_range``: (range ft, probability) points of the range-dependent loss curve;
    ``bit_rate_bps`` None: no bandwidth limit (no TDMA slots); ``silence_after_s`` None: a
    follower never counts its leader as silent.
    """

    update_period_s: float
    latency_s: float = 0.0
    sound_speed_ft_s: float = SOUND_SPEED_FT_S
    loss: float = 0.0
    loss_by_range: tuple[tuple[float, float], ...] = ()
    bit_rate_bps: float | None = None
    message_bits: int = 256
    guard_s: float = 0.0
    predictor: str = "hold"
    silence_after_s: float | None = None
    silence_behaviour: str = "slow"
    silence_speed_ft_s: float = 0.0


def derived_seeds(seed: int) -> tuple[int, int]:
    """Independent (terrain, friction) seeds spawned from one mission seed (``SeedSequence``)."""
    children = np.random.SeedSequence(seed).spawn(2)
    return tuple(int(c.generate_state(1, dtype=np.uint32)[0]) for c in children)


def polynomial_problem(coefficients: tuple[float, ...], duration: float) -> str | None:
    """Why the heading polynomial cannot be evaluated over the run (sum |C_i| T^i), or None."""
    try:
        bound = math.fsum(abs(c) * duration ** i for i, c in enumerate(coefficients))
    except OverflowError:
        bound = math.inf
    if math.isfinite(bound) and bound <= limits.MAX_HEADING_RAD:
        return None
    return (f"the heading polynomial reaches {bound:.3g} rad within {duration:g} s (at most "
            f"{limits.MAX_HEADING_RAD:g}): use smaller coefficients or a shorter run")


def check_multiple(sec: Section, key: str, period: float, dt: float) -> None:
    limits.check_steps(sec, key, period, dt)
    ratio = period / dt
    sec.require(key, abs(ratio - round(ratio)) <= _MULTIPLE_TOL * ratio and round(ratio) >= 1,
                f"must be a whole multiple of dt_s ({dt:g} s), got {period:g}")


def read_field(sec: Section, seed: int) -> FieldConfig:
    size = sec.numbers("size_ft", length=2)
    for i, v in enumerate(size):
        sec.require(f"size_ft[{i}]", v > 0, f"must be > 0, got {v:g}")
    z_range = sec.interval("z_range_ft")
    for i, v in enumerate(z_range):
        sec.require(f"z_range_ft[{i}]", abs(v) <= limits.MAX_ABS_HEIGHT_FT,
                    f"heights must lie within +/-{limits.MAX_ABS_HEIGHT_FT:g} ft, got {v:g}")
    t_seed, f_seed = derived_seeds(seed)
    terrain = sec.section("terrain", {})
    knots = terrain.number("knot_spacing_ft", 100.0, lo=1.0)
    limits.check_knots(terrain, "knot_spacing_ft", size, knots, limits.MAX_TERRAIN_KNOTS)
    terrain_seed = terrain.integer("seed", t_seed, lo=0)
    terrain.done()
    friction = sec.section("friction")
    bounds = friction.interval("bounds", lo=0.0, strict=False)
    friction.require("bounds", bounds[0] > 0, f"lower bound must be > 0, got {bounds[0]:g}")
    f_knots = friction.number("knot_spacing_ft", 50.0, lo=1.0)
    limits.check_knots(friction, "knot_spacing_ft", size, f_knots, limits.MAX_FRICTION_KNOTS)
    friction_seed = friction.integer("seed", f_seed, lo=0)
    friction.done()
    sec.done()
    return FieldConfig(tuple(size), z_range, knots, terrain_seed, bounds, f_knots, friction_seed)


def read_vehicle(sec: Section, field: FieldConfig) -> VehicleParams:
    """The ``vehicle:`` mapping: known parameter names to numbers within their physical
    ranges (:data:`world.vehicle.PARAMETER_RANGES`), defaults for the rest."""
    known = {f.name for f in dataclasses.fields(VehicleParams)}
    for key in list(sec.data):
        if str(key) in known:
            lo, hi = PARAMETER_RANGES[str(key)]
            value = sec.number(str(key))
            sec.require(str(key), lo <= value <= hi,
                        f"must be within [{lo:g}, {hi:g}], got {value:g}")
    sec.seen.update(known)
    sec.done()
    try:
        vehicle = VehicleParams.from_mapping(dict(sec.data), source=f"{sec.path}: vehicle")
    except UucvError as exc:
        raise MissionError(str(exc).replace(": vehicle: ", ": vehicle.", 1)) from None
    smallest = min(field.size_ft)
    for key in ("length_ft", "width_ft"):
        size = getattr(vehicle, key)
        sec.require(key, size < smallest,
                    f"a {size:g} ft vehicle does not fit in the {field.size_ft[0]:g} x "
                    f"{field.size_ft[1]:g} ft field")
    return vehicle


def _field_diagonal(field: FieldConfig) -> float:
    """The longest straight line in the field, ft: no spacing or lateral error can exceed it."""
    return math.hypot(*field.size_ft)


def _length_in_field(sec: Section, key: str, field: FieldConfig, default: Any = MISSING
                     ) -> float:
    """A length > 0 that fits in the field (at most its diagonal), ft."""
    value = sec.number(key, default, lo=0.0, lo_open=True)
    most = _field_diagonal(field)
    sec.require(key, value <= most,
                f"{value:g} ft is longer than the field's diagonal ({most:.6g} ft for "
                f"{field.size_ft[0]:g} x {field.size_ft[1]:g} ft)")
    return value


def read_formation(sec: Section, base: Path, dt: float, field: FieldConfig,
                    vehicle: VehicleParams) -> tuple[FormationConfig, GroupsConfig]:
    count = sec.integer("count", lo=1, hi=limits.MAX_VEHICLES)
    leader = sec.integer("leader", (count - 1) // 2, lo=0, hi=count - 1)
    leaders = _read_topology(sec, count, leader)
    initial = _length_in_field(sec, "initial_spacing_ft", field)
    sec.require("initial_spacing_ft", count == 1 or initial > vehicle.width_ft,
                f"{initial:g} ft is not more than the vehicle width ({vehicle.width_ft:g} ft): "
                "the vehicles would start on top of each other")
    desired = _length_in_field(sec, "desired_spacing_ft", field)
    start = sec.section("start", {})
    x0 = start.number("x_ft", 50.0)
    y0 = start.number("y_ft", field.size_ft[1] / 2)
    heading0 = start.number("heading_rad", 0.0, lo=-math.pi, hi=math.pi)
    groups = _read_groups(sec, count, initial, vehicle)
    _check_inside(start, field, x0, y0, initial, count, leader, groups)
    start.done()
    v_nom = sec.number("v_nom_ft_s", lo=0.0, lo_open=True)
    v_max = sec.number("v_max_ft_s", lo=v_nom, hi=limits.MAX_SPEED_FT_S)
    v_min = sec.number("v_min_ft_s", lo=0.0, lo_open=True, hi=v_nom)
    period = sec.number("guidance_period_s", lo=dt)
    check_multiple(sec, "guidance_period_s", period, dt)
    dy_scale = sec.raw("dy_scale_ft", None)
    if dy_scale is not None:
        dy_scale = _length_in_field(sec, "dy_scale_ft", field)
    rules = sec.file("rules", base)
    trim = sec.section("along_track_trim", {})
    trim_on = trim.boolean("enabled", False)
    trim_gain = trim.number("gain_per_s", 0.2, lo=0.0)
    trim.done()
    sec.done()
    params = FormationParams(desired, v_nom, v_max, v_min, period, dy_scale, trim_on, trim_gain)
    return FormationConfig(count, leader, leaders, initial, x0, y0, heading0, rules,
                           params), groups


def read_comms(sec: Section, dt: float, params: FormationParams) -> CommsConfig:
    """The ``comms:`` mapping: broadcast period, delay, loss, bandwidth, the follower's
    predictor and what it does when its leader is silent (docs/comms.md)."""
    period = params.guidance_period_s
    update = sec.number("update_period_s", period, lo=dt)
    ratio = update / period
    sec.require("update_period_s", abs(ratio - round(ratio)) <= _MULTIPLE_TOL * ratio,
                f"must be a whole multiple of formation.guidance_period_s ({period:g} s: "
                f"states are exchanged at guidance instants), got {update:g}")
    latency = sec.number("latency_s", 0.0, lo=0.0)
    sound = sec.number("sound_speed_ft_s", SOUND_SPEED_FT_S, lo=0.0, lo_open=True)
    loss = sec.number("loss", 0.0, lo=0.0, hi=1.0)
    curve = _read_loss_curve(sec)
    bandwidth = sec.raw("bandwidth", None)
    rate, bits, guard = None, 256, 0.0
    if bandwidth is not None:
        b = sec.section("bandwidth")
        rate = b.number("bit_rate_bps", lo=0.0, lo_open=True)
        bits = b.integer("message_bits", 256, lo=1, hi=1_000_000)
        guard = b.number("guard_s", 0.0, lo=0.0)
        b.done()
    predictor = sec.string("predictor", "hold")
    sec.require("predictor", predictor in PREDICTORS,
                f"expected {' or '.join(PREDICTORS)}, got {describe(predictor)}")
    after, behaviour, speed = None, "slow", params.v_min
    if sec.raw("silence", None) is not None:
        s = sec.section("silence")
        after = s.number("after_s", lo=0.0)
        behaviour = s.string("behaviour", "slow")
        s.require("behaviour", behaviour in SILENCE_BEHAVIOURS,
                  f"expected {' or '.join(SILENCE_BEHAVIOURS)}, got {describe(behaviour)}")
        speed = s.number("speed_ft_s", params.v_min, lo=0.0, hi=params.v_max)
        s.require("speed_ft_s", behaviour == "slow" or "speed_ft_s" not in s.data,
                  "only for behaviour: slow (stop means 0 ft/s)")
        s.done()
    sec.done()
    return CommsConfig(update, latency, sound, loss, curve, rate, bits, guard, predictor, after,
                       behaviour, speed if behaviour == "slow" else 0.0)


def _read_loss_curve(sec: Section) -> tuple[tuple[float, float], ...]:
    """``loss_by_range``: [[range ft, probability], ...], ranges increasing from 0 up."""
    value = sec.raw("loss_by_range", [])
    if not isinstance(value, list) or not all(
            isinstance(p, list) and len(p) == 2 and all(as_float(c) is not None for c in p)
            for p in value):
        sec.fail("loss_by_range", f"expected a list of [range_ft, probability] pairs, got "
                 f"{describe(value)}")
    points = []
    for i, (r, p) in enumerate(value):
        r = sec.check_number(f"loss_by_range[{i}][0]", r, lo=0.0)
        p = sec.check_number(f"loss_by_range[{i}][1]", p, lo=0.0, hi=1.0)
        sec.require(f"loss_by_range[{i}][0]", not points or r > points[-1][0],
                    f"ranges must increase, got {r:g} after {points[-1][0]:g}" if points else "")
        points.append((r, p))
    return tuple(points)


def _read_groups(sec: Section, count: int, initial: float, vehicle: VehicleParams
                 ) -> GroupsConfig:
    """``formation.groups``: how many copies of the formation, and where (a grid)."""
    if sec.raw("groups", None) is None:
        return ONE_GROUP
    g = sec.section("groups")
    n = g.integer("count", lo=1, hi=limits.MAX_VEHICLES)
    g.require("count", n * count <= limits.MAX_VEHICLES,
              f"{n} groups of {count} are {n * count:,} vehicles, more than "
              f"{limits.MAX_VEHICLES:,}")
    across = g.integer("across", n, lo=1, hi=n)
    width = (count - 1) * initial
    pitch_y = g.number("pitch_y_ft", lo=0.0, lo_open=True)
    g.require("pitch_y_ft", across == 1 or pitch_y - width > vehicle.width_ft,
              f"{pitch_y:g} ft leaves {pitch_y - width:g} ft between neighbouring groups "
              f"{width:g} ft wide, not more than the vehicle width ({vehicle.width_ft:g} ft)")
    rows = -(-n // across)
    pitch_x = g.number("pitch_x_ft", 0.0 if rows == 1 else MISSING, lo=0.0)
    g.require("pitch_x_ft", rows == 1 or pitch_x > vehicle.length_ft,
              f"{pitch_x:g} ft between rows of groups is not more than the vehicle length "
              f"({vehicle.length_ft:g} ft)")
    plans = g.raw("leader_heading", [])
    if not isinstance(plans, list) or not all(
            isinstance(p, list) and p and all(as_float(c) is not None for c in p) for p in plans):
        g.fail("leader_heading", f"expected a list of coefficient lists ([[C0, C1, ...], "
               f"...]), got {describe(plans)}")
    own = tuple(tuple(g.check_number(f"leader_heading[{i}][{j}]", c) for j, c in enumerate(p))
                for i, p in enumerate(plans))
    g.done()
    return GroupsConfig(n, across, float(pitch_x), float(pitch_y), own)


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
    for i, v in enumerate(value):
        sec.require(f"topology[{i}]", -1 <= v < count,
                    f"expected a vehicle index 0..{count - 1} or -1, got {describe(v)}")
    sec.require("topology", value[leader] == -1,
                f"the group leader (vehicle {leader}) must have leader -1, got {value[leader]}")
    try:
        build_topology(np.array(value), np.arange(count, dtype=float), 1.0)
    except ValueError as exc:
        sec.fail("topology", str(exc))
    return tuple(value)


def _check_inside(sec: Section, field: FieldConfig, x0: float, y0: float, spacing: float,
                  count: int, leader: int, groups: GroupsConfig = ONE_GROUP) -> None:
    """Every start position must lie strictly inside the field."""
    w, h = field.size_ft
    sec.require("x_ft", 0 < x0 < w, f"must be inside the field (0, {w:g}) ft, got {x0:g}")
    rows = -(-groups.count // groups.across)
    x_last = x0 + (rows - 1) * groups.pitch_x_ft
    sec.require("x_ft", x_last < w, f"the last row of groups would start at X {x_last:g} ft, "
                f"outside the field (0, {w:g})")
    lo = y0 - spacing * leader
    hi = y0 + spacing * (count - 1 - leader) + (min(groups.count, groups.across) - 1) * (
        groups.pitch_y_ft)
    sec.require("y_ft", 0 < lo and hi < h,
                f"the vehicles would start at Y {lo:g}..{hi:g} ft, outside the field (0, {h:g})")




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
    #: The underwater link (``comms:``); None: every leader state arrives at once.
    comms: CommsConfig | None = None

    @property
    def input_files(self) -> tuple[Path, ...]:
        """Every file a run of this mission reads: the mission file, its rule files, the
        gains and the ANNFL (no output may be written over one of them)."""
        return (self.path, self.formation.rules, *self.vehicle_rules.values(), self.gains,
                self.annfl)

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
        return cached_load_yaml(text, str(path))
    except YamlError as exc:
        raise MissionError(str(exc)) from None


def read_text(path: Path, what: str, field: str = "") -> str:
    """The UTF-8 text of ``path``; unreadable or not UTF-8 -> :class:`MissionError`."""
    where = f"{path}: {field + ': ' if field else ''}"
    try:
        data = read_document(path, what)
    except OSError as exc:
        raise MissionError(f"{where}cannot read {what}: {exc.strerror or exc}") from None
    except ValueError as exc:  # larger than MAX_DOCUMENT_BYTES
        raise MissionError(f"{where}{exc}") from None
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
    comms = None
    if top.raw("comms", None) is not None:
        comms = read_comms(top.section("comms"), dt, formation.params)
    top.done()
    return Mission(path, name, seed, duration, dt, output_period, field, vehicle, gains, annfl,
                   formation, coefficients, vehicle_rules, groups, kernel, comms)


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
        cached_load_yaml(read_text(path, "file"), str(path))
    except YamlError as exc:
        sec.fail(key, str(exc))
    except MissionError as exc:
        sec.fail(key, str(exc))


def _check_polynomial(sec: Section, key: str, coefficients: tuple[float, ...],
                      duration: float) -> None:
    """The heading polynomial must stay finite over the run."""
    problem = polynomial_problem(coefficients, duration)
    if problem:
        sec.fail(key, problem)


