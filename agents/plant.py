"""What the controller knows of its own vehicle: :class:`PlantModel`, derived from one place.

Every value is taken from a ``world.vehicle.VehicleParams`` (the defaults from the paper's
vehicle, ``VehicleParams()``), so the derived quantities (mass, inertia, hull drag, turning
arm) are computed in ``world.vehicle`` only and never written out by hand here.  A controller
may still be given a model that differs from the vehicle it drives (plant mismatch): that is a
``PlantModel`` built from other ``VehicleParams`` or with :func:`dataclasses.replace`.
"""

from __future__ import annotations

from dataclasses import dataclass

from world.vehicle import VehicleParams

_NOMINAL = VehicleParams()


@dataclass(frozen=True)
class PlantModel:
    """The controller's nominal model of its vehicle (defaults: ``VehicleParams()``).

    Attributes:
        weight: effective submerged weight W, lb.
        mass: m, slug.
        inertia: yaw inertia Iz, slug ft^2.
        track_gauge: b, distance between the track centre lines, ft.
        track_force_limit: F_max per track, lb.
        mu_x0: nominal rolling-resistance coefficient.
        mu_phi0: nominal skid-turning coefficient.
        turn_arm: moment arm of the turning friction, ft (l/4).
        surge_drag: hull drag coefficient c_u (drag = c_u u |u|), lb s^2/ft^2.
        yaw_drag: hull drag coefficient c_r (moment = c_r r |r|), lb ft s^2.
    """

    weight: float = _NOMINAL.weight_lb
    mass: float = _NOMINAL.mass_slug
    inertia: float = _NOMINAL.iz_slug_ft2
    track_gauge: float = _NOMINAL.track_gauge_ft
    track_force_limit: float = _NOMINAL.max_track_force_lb
    mu_x0: float = _NOMINAL.mu_x0
    mu_phi0: float = _NOMINAL.mu_phi0
    turn_arm: float = _NOMINAL.turn_arm_ft
    surge_drag: float = _NOMINAL.surge_drag_lb_s2_ft2
    yaw_drag: float = _NOMINAL.yaw_drag_lb_ft_s2

    @classmethod
    def from_vehicle(cls, params: VehicleParams) -> PlantModel:
        """The nominal model of a ``world.vehicle.VehicleParams``."""
        return cls(
            weight=params.weight_lb, mass=params.mass_slug, inertia=params.iz_slug_ft2,
            track_gauge=params.track_gauge_ft, track_force_limit=params.max_track_force_lb,
            mu_x0=params.mu_x0, mu_phi0=params.mu_phi0, turn_arm=params.turn_arm_ft,
            surge_drag=params.surge_drag_lb_s2_ft2, yaw_drag=params.yaw_drag_lb_ft_s2,
        )

    @property
    def moment_limit(self) -> float:
        """Largest yaw moment the tracks can give, lb ft (both at the limit, opposite)."""
        return self.track_gauge * self.track_force_limit
