"""What ``uucv tune`` designs for (:class:`TuneSpec`), shared by the SQP design
(:mod:`agents.tune`) and the real-dynamics refinement (:mod:`agents.refine`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from agents import design_model as dm
from agents.controller import ControllerConfig, PlantModel
from world.vehicle import VehicleParams

#: ``progress(stage, done, total, message)``: the tuner's only side effect.
Progress = Callable[[str, int, int, str], None]


@dataclass(frozen=True)
class TuneSpec:
    """What ``uucv tune`` designs for.

    Attributes:
        grid: friction multipliers of the delta-gain table (inside ``bounds``).
        bounds: the known friction bounds.
        test: the design model's step-plus-disturbance test.
        vehicle: the vehicle (world.vehicle.VehicleParams) of the real-dynamics check; the
            controller's nominal model is derived from it.
        verify_slopes_deg: slopes of the real-dynamics check of every grid point, degrees.
        verify_scales: blend factors between the fixed-equivalent and the SQP deltas tried in
            the real-dynamics check (0, fixed-equivalent, is always tried).
        refine_rounds: rounds of compass search on the real dynamics per grid point.
        refine_step: first compass step, fraction of each fixed gain.
        start_bandwidth: (heading, speed) closed-loop bandwidths of the start design, rad/s.
        log_range: |y| bound of the multiplicative gain parameters (K = K_ref exp(y)).
        fd_step: forward-difference step in y.
        maxiter: SLSQP iterations per problem.
        n_starts: starting points per grid point (the first is y = 0).
        seed: seed of the random starting points.
        goal_factors: stage-1 goals as fractions of the start design's objectives.
        weight_floor: smallest weight per objective (goals of zero overshoot stay usable).
        regularization: ridge on y in stage 2 (prefers the smallest gain change), 1/unit y^2.
    """

    grid: tuple[float, ...] = tuple(np.round(np.linspace(0.5, 1.5, 9), 4))
    bounds: tuple[float, float] = (0.5, 1.5)
    test: dm.StepTest = field(default_factory=dm.StepTest)
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    verify_slopes_deg: tuple[float, ...] = (0.0, 18.0, 36.0)
    verify_scales: tuple[float, ...] = (1.0, 0.75, 0.5, 0.25)
    refine_rounds: int = 4
    refine_step: float = 0.2
    start_bandwidth: tuple[float, float] = (4.0, 3.0)
    log_range: float = 2.0
    fd_step: float = 1e-4
    maxiter: int = 60
    n_starts: int = 2
    seed: int = 0
    goal_factors: tuple[float, ...] = (0.8, 0.5, 1.0, 0.8, 0.5, 1.0)
    weight_floor: tuple[float, ...] = (0.01, 0.02, 1.0, 0.01, 0.02, 1.0)
    regularization: float = 1e-3

    @property
    def plant(self) -> PlantModel:
        """The controller's nominal model of :attr:`vehicle`."""
        return PlantModel.from_vehicle(self.vehicle)

    @classmethod
    def quick(cls, seed: int = 0, **kw) -> TuneSpec:
        """A coarse grid for the test suite (3 points, one start, fewer iterations)."""
        return cls(grid=(0.5, 1.0, 1.5), maxiter=15, n_starts=1, seed=seed,
                   verify_slopes_deg=(0.0,), verify_scales=(1.0, 0.5), refine_rounds=1, **kw)


def fixed_config(spec: TuneSpec, gains) -> ControllerConfig:
    """The fixed controller (no ANNFL) with ``gains`` float[8] on the spec's vehicle."""
    return ControllerConfig(fixed_gains=np.asarray(gains, float), plant=spec.plant,
                            adaptive=False)


def adaptive_config(spec: TuneSpec, fixed, annfl) -> ControllerConfig:
    """The adaptive controller: ``fixed`` float[8] plus ``annfl(mu_hat)`` delta-gains."""
    return ControllerConfig(fixed_gains=np.asarray(fixed, float), plant=spec.plant,
                            adaptive=True, annfl=annfl)
