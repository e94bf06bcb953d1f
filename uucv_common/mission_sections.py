"""The mission's sections: ``field:``, ``vehicle:`` and ``formation:`` (with its groups).

Each reader takes a :class:`uucv_common.section.Section` and returns a frozen config, raising
:class:`MissionError` with the file and dotted field on bad input.  :mod:`uucv_common.mission`
assembles them into a :class:`Mission`; the configs are importable from there as well.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from agents.formation import FormationParams, build_topology, chain_leaders
from uucv_common import limits
from uucv_common.errors import UucvError
from uucv_common.section import MISSING, MissionError, Section, describe
from world.vehicle import VehicleParams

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
    """The ``vehicle:`` mapping: known parameter names to numbers (defaults for the rest)."""
    known = {f.name for f in dataclasses.fields(VehicleParams)}
    for key in list(sec.data):
        if str(key) in known:
            sec.number(str(key), lo=0.0, hi=limits.MAX_VEHICLE_PARAMETER)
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
    _check_derived_finite(sec, vehicle)
    return vehicle


def _check_derived_finite(sec: Section, vehicle: VehicleParams) -> None:
    """Derived values (mass, inertia, drag) must not overflow: name the property that does."""
    for name in dir(type(vehicle)):
        if isinstance(getattr(type(vehicle), name), property):
            value = getattr(vehicle, name)
            sec.require("", math.isfinite(value),
                        f"the derived {name} overflows ({value}); use physical sizes and weights")


def read_formation(sec: Section, base: Path, dt: float, field: FieldConfig,
                    vehicle: VehicleParams) -> tuple[FormationConfig, GroupsConfig]:
    count = sec.integer("count", lo=1, hi=limits.MAX_VEHICLES)
    leader = sec.integer("leader", (count - 1) // 2, lo=0, hi=count - 1)
    leaders = _read_topology(sec, count, leader)
    initial = sec.number("initial_spacing_ft", lo=0.0, lo_open=True)
    sec.require("initial_spacing_ft", count == 1 or initial > vehicle.width_ft,
                f"{initial:g} ft is not more than the vehicle width ({vehicle.width_ft:g} ft): "
                "the vehicles would start on top of each other")
    desired = sec.number("desired_spacing_ft", lo=0.0, lo_open=True)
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
        dy_scale = sec.number("dy_scale_ft", lo=0.0, lo_open=True)
    rules = sec.file("rules", base)
    trim = sec.section("along_track_trim", {})
    trim_on = trim.boolean("enabled", False)
    trim_gain = trim.number("gain_per_s", 0.2, lo=0.0)
    trim.done()
    sec.done()
    params = FormationParams(desired, v_nom, v_max, v_min, period, dy_scale, trim_on, trim_gain)
    return FormationConfig(count, leader, leaders, initial, x0, y0, heading0, rules,
                           params), groups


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
            isinstance(p, list) and p and all(isinstance(c, int | float) and not isinstance(
                c, bool) and math.isfinite(c) for c in p) for p in plans):
        g.fail("leader_heading", f"expected a list of coefficient lists ([[C0, C1, ...], "
               f"...]), got {describe(plans)}")
    g.done()
    return GroupsConfig(n, across, float(pitch_x), float(pitch_y),
                        tuple(tuple(float(c) for c in p) for p in plans))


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
