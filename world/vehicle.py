"""Vehicle parameters (paper section 4; docs/paper.md#vehicle-parameters), from the mission's
``vehicle:`` mapping.

Units: lb, ft, slug, s.  Derived values (mass, inertia, drag coefficients, turning-friction
arm) are properties, so a parameter set is just the numbers a mission file states.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from world.errors import VehicleParamsError

#: Standard gravity, ft/s^2.
G_FT_S2 = 32.174


@dataclass(frozen=True)
class VehicleParams:
    """One crawler type.

    Attributes:
        weight_lb: W, effective (submerged) weight, lb (paper: 100).
        length_ft, width_ft, height_ft: hull L, B and height, ft (paper: 2.3, 2, 1).
        track_gauge_ft: b, distance between the track centre lines, ft (project value: ~1.6).
        max_track_force_lb: |F_L|, |F_R| limit applied by the plant, lb (project value: ~75).
        mu_x0, mu_y0, mu_phi0: nominal rolling, sideways and turning friction coefficients,
            multiplied by the friction field s(X, Y) (project value: 0.1, 0.6, 0.5; 1, 1, 1
            gives the paper's literal reading mu = s).
        turn_arm_fraction: moment arm of turning friction as a fraction of L (project value: 1/4).
        drag_coefficient: C_d of the hull's faces for quadratic hydrodynamic drag (0 = off).
        water_density_slug_ft3: rho of sea water, slug/ft^3.
        gravity_ft_s2: g, ft/s^2.
    """

    weight_lb: float = 100.0
    length_ft: float = 2.3
    width_ft: float = 2.0
    height_ft: float = 1.0
    track_gauge_ft: float = 1.6
    max_track_force_lb: float = 75.0
    mu_x0: float = 0.1
    mu_y0: float = 0.6
    mu_phi0: float = 0.5
    turn_arm_fraction: float = 0.25
    drag_coefficient: float = 1.0
    water_density_slug_ft3: float = 1.99
    gravity_ft_s2: float = G_FT_S2

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            ok = isinstance(value, int | float) and not isinstance(value, bool)
            ok = ok and math.isfinite(value) and value >= 0.0
            if ok and f.name in _POSITIVE:
                ok = value > 0.0
            if not ok:
                bound = "> 0" if f.name in _POSITIVE else ">= 0"
                raise VehicleParamsError(
                    f"<VehicleParams>: {f.name}: expected a finite number {bound}, got {value!r}")

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any] | None, *, source: str = "<vehicle>"):
        """Parameters from a mission's ``vehicle:`` mapping; missing keys take the defaults.

        Raises :class:`VehicleParamsError` naming ``source`` and the field.
        """
        if d is None:
            return cls()
        if not isinstance(d, Mapping):
            raise VehicleParamsError(f"{source}: expected a mapping, got {type(d).__name__}")
        names = {f.name for f in fields(cls)}
        for key in d:
            if key not in names:
                raise VehicleParamsError(f"{source}: {key}: unknown vehicle parameter "
                                         f"(known: {', '.join(sorted(names))})")
        values = {}
        for key, value in d.items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise VehicleParamsError(f"{source}: {key}: expected a number, got {value!r}")
            values[key] = float(value)
        try:
            return cls(**values)
        except VehicleParamsError as exc:
            raise VehicleParamsError(str(exc).replace("<VehicleParams>", source, 1)) from None

    def to_mapping(self) -> dict[str, float]:
        """The ``vehicle:`` mapping that rebuilds these parameters."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def mass_slug(self) -> float:
        """m = W / g, slug (3.108 for the paper's vehicle)."""
        return self.weight_lb / self.gravity_ft_s2

    @property
    def iz_slug_ft2(self) -> float:
        """I_z = m (L^2 + B^2) / 12, slug ft^2 (a uniform box; 2.41 for the paper's vehicle)."""
        return self.mass_slug * (self.length_ft**2 + self.width_ft**2) / 12.0

    @property
    def turn_arm_ft(self) -> float:
        """Moment arm of the turning friction: mu_phi N_f times this is the friction moment, ft."""
        return self.turn_arm_fraction * self.length_ft

    @property
    def surge_drag_lb_s2_ft2(self) -> float:
        """c_u: drag force = c_u u |u| with c_u = rho C_d B h / 2, lb s^2/ft^2."""
        return 0.5 * self.water_density_slug_ft3 * self.drag_coefficient * (
            self.width_ft * self.height_ft)

    @property
    def sway_drag_lb_s2_ft2(self) -> float:
        """c_v: drag force = c_v v |v| with c_v = rho C_d L h / 2, lb s^2/ft^2."""
        return 0.5 * self.water_density_slug_ft3 * self.drag_coefficient * (
            self.length_ft * self.height_ft)

    @property
    def yaw_drag_lb_ft_s2(self) -> float:
        """c_r: drag moment = c_r r |r|, lb ft s^2 (strip theory on the four vertical faces).

        A face of horizontal length l rotating about its centre gives rho C_d h (l/2)^4 / 4,
        so c_r = rho C_d h ((L/2)^4 + (B/2)^4) / 2 for the two sides and two ends.
        """
        return 0.5 * self.water_density_slug_ft3 * self.drag_coefficient * self.height_ft * (
            (self.length_ft / 2.0) ** 4 + (self.width_ft / 2.0) ** 4)

    @property
    def max_surge_force_lb(self) -> float:
        """Both tracks at their limit, lb."""
        return 2.0 * self.max_track_force_lb

    @property
    def max_yaw_moment_lb_ft(self) -> float:
        """Tracks at opposite limits: b F_max, lb ft."""
        return self.track_gauge_ft * self.max_track_force_lb


_POSITIVE = frozenset({"weight_lb", "length_ft", "width_ft", "height_ft", "track_gauge_ft",
                       "gravity_ft_s2"})

#: The physical range [low, high] of every parameter a mission may set, in its unit.  Beyond
#: them the dynamics are not a crawler's any more: a 1e-6 lb vehicle pushed by 75 lb tracks
#: spins at 2e6 rad/s, a 1e-300 lb one jumps to the field's corner in one step, and a 1e6 ft
#: hull overflows its inertia.  The ranges are wide (the paper's vehicle: 100 lb, 2.3 x 2 x
#: 1 ft, 75 lb tracks, mu 0.1-0.6, sea water at 1.99 slug/ft^3 under 32.2 ft/s^2):
PARAMETER_RANGES: dict[str, tuple[float, float]] = {
    "weight_lb": (1.0, 100_000.0),              # a toy crawler to a 50-ton trencher, submerged
    "length_ft": (0.1, 100.0),
    "width_ft": (0.1, 100.0),
    "height_ft": (0.1, 100.0),
    "track_gauge_ft": (0.1, 100.0),
    "max_track_force_lb": (0.0, 1_000_000.0),   # 0: the tracks cannot push (a drifting hull)
    "mu_x0": (0.0, 10.0),                       # friction coefficients of soil: 0.05 to about 2
    "mu_y0": (0.0, 10.0),
    "mu_phi0": (0.0, 10.0),
    "turn_arm_fraction": (0.0, 1.0),            # a moment arm within the hull length
    "drag_coefficient": (0.0, 10.0),            # bluff bodies: about 1 to 2
    "water_density_slug_ft3": (0.0, 10.0),      # fresh or sea water: 1.94 to 1.99; 0 = no drag
    "gravity_ft_s2": (1.0, 1_000.0),            # the Moon 5.3, the Earth 32.2, Jupiter 81
}
