"""What ``uucv tune`` designs for (:class:`TuneSpec`), shared by the SQP design
(:mod:`agents.tune`) and the real-dynamics refinement (:mod:`agents.refine`), and the tuning
spec file that states the design family (``missions/tune/paper.yaml``, format
``uucv-tune-spec/1``)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from agents import design_model as dm
from agents.controller import ControllerConfig, PlantModel
from agents.scenarios import Scenario, scenario_from_mapping
from uucv_common.errors import UucvError
from uucv_common.files import read_document
from world.vehicle import VehicleParams

#: ``progress(stage, done, total, message)``: the tuner's only side effect.
TuneProgress = Callable[[str, int, int, str], None]
SPEC_FORMAT = "uucv-tune-spec/1"
DEFAULT_SPEC = Path(__file__).resolve().parents[1] / "missions" / "tune" / "paper.yaml"

#: Goal factor and weight floor per objective kind (the suffix of the objective's name).
GOAL_FACTORS = {"iae": 0.8, "overshoot": 0.5, "effort": 1.0}
WEIGHT_FLOORS = {"iae": 0.01, "overshoot": 0.02, "effort": 1.0}


def objective_kind(name: str) -> str:
    """``iae``, ``overshoot`` or ``effort`` of an objective name (design_model)."""
    tail = name.rsplit(":", 1)[-1]
    return tail.split("_", 1)[0]


@dataclass(frozen=True)
class TuneSpec:
    """What ``uucv tune`` designs for.

    Attributes:
        scenarios: the design family (:class:`agents.scenarios.Scenario`).
        grid: friction multipliers of the delta-gain table (inside ``bounds``; must hold 1.0,
            where the deltas are zero by construction).
        bounds: the known friction bounds.
        test: run settings of the scenarios (design model and real dynamics).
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
        n_starts: starting points per grid point (the first is the inner neighbour's).
        seed: seed of the random starting points.
        regularization: ridge on y in stage 2 (prefers the smallest gain change), 1/unit y^2.
        deltas: how the delta-gains are designed: ``compensation`` (the compensation
            schedule of :mod:`agents.schedule`: zero PID deltas, the estimated friction fed
            forward through a smooth dead zone) or ``sqp`` (per-grid-point SQP, then the
            real-dynamics check and refinement of :mod:`agents.refine`).
        deadzone_heading, deadzone_speed: candidate dead-zone half-widths of the schedule
            (dimensionless, >= 0; "off", the fixed controller's compensation, is always a
            candidate).
        deadzone_ramp: candidate widths of the schedule's ramp-in from the dead zone's edge to
            full compensation of the estimate (dimensionless, >= 0).
        heading_gain_low, heading_damping_low: candidate slopes of the heading PID's gains
            below nominal friction (:func:`agents.schedule.heading_pid_scale`: ``Kp`` and
            ``Ki`` times ``1 + c max(1 - s_hat, 0)``, ``Kd`` with the damping slope;
            dimensionless, >= 0; 0: no PID deltas).
        select_tolerance: relative IAE margin within which a schedule candidate still counts as
            no worse than the fixed controller in the schedule selection.
        robust_plants: plant variations the schedule's widths must also be no worse than
            fixed on, each ``(weight factor, hull-drag factor, track-gauge factor)`` of the
            vehicle (the controller keeps its nominal model of it), driven with
            ``robust_noise``.
        robust_noise: ``(sigma_u ft/s, sigma_r rad/s, seed)`` white noise on the measured surge
            speed and yaw rate of the robust plants (empty: none).
        annfl_terms: input terms of the ANNFL written for the schedule (evenly spread over the
            bounds; the schedule is smooth, so a finer partition than the design grid).
        overshoot_limit: hard bound on every step's overshoot in the fixed design (stage 1),
            fraction of the step (the design model's smooth maximum, which bounds the plain one).
        heading_sides: 1, the heading schedule adapts only estimates above nominal (a low
            friction keeps the fixed controller's nominal heading compensation); 2, both sides.
        settle_rate_heading, settle_rate_speed: lower bounds on ``ki / kp`` of each loop in the
            fixed design, 1/s (0: none): the rate at which a PI loop's slow mode removes a
            constant disturbance (a friction other than the nominal one the fixed controller
            compensates); ``ln(e0 / e_tol) / t_settle`` settles an error ``e0`` to ``e_tol``
            within ``t_settle``.
        separation_margin: with m > 0, lower bounds on ``kp`` of each loop in the fixed
            design (:func:`agents.tune.separation_floors`): the steady error that the largest
            friction error within the bounds leaves the proportional action is at most ``1 /
            m`` of the integral separation band, so the integrator that removes it starts
            (0: none).
        source: the spec file this came from (provenance), or "" for the built-in defaults.
    """

    scenarios: tuple[Scenario, ...] = (
        Scenario("heading+30@1.0", heading_step=np.deg2rad(30.0), speed_from=1.0,
                 speed_to=1.0),
        Scenario("speed0-1.5", speed_from=0.0, speed_to=1.5),
    )
    grid: tuple[float, ...] = tuple(np.round(np.linspace(0.5, 1.5, 9), 4))
    bounds: tuple[float, float] = (0.5, 1.5)
    test: dm.DesignTest = field(default_factory=dm.DesignTest)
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
    regularization: float = 1e-3
    overshoot_limit: float = 0.01
    heading_sides: int = 1
    settle_rate_heading: float = 0.0
    settle_rate_speed: float = 0.0
    separation_margin: float = 0.0
    deltas: str = "compensation"
    deadzone_heading: tuple[float, ...] = (0.1, 0.2, 0.3)
    deadzone_speed: tuple[float, ...] = (0.0, 0.05, 0.1, 0.15, 0.2)
    deadzone_ramp: tuple[float, ...] = (0.5,)
    heading_gain_low: tuple[float, ...] = (0.0,)
    heading_damping_low: tuple[float, ...] = (0.0,)
    annfl_terms: int = 41
    select_tolerance: float = 1e-3
    robust_plants: tuple[tuple[float, float, float], ...] = ()
    robust_noise: tuple[float, ...] = ()
    source: str = ""

    @property
    def plant(self) -> PlantModel:
        """The controller's nominal model of :attr:`vehicle`."""
        return PlantModel.from_vehicle(self.vehicle)

    @property
    def objective_names(self) -> tuple[str, ...]:
        return dm.objective_names(self.scenarios)

    def goal_factors(self) -> np.ndarray:
        """Stage-1 goals as fractions of the start design's objectives, float[K]."""
        return np.array([GOAL_FACTORS[objective_kind(n)] for n in self.objective_names])

    def weight_floor(self) -> np.ndarray:
        """Smallest goal-attainment weight per objective, float[K]."""
        return np.array([WEIGHT_FLOORS[objective_kind(n)] for n in self.objective_names])

    @classmethod
    def from_file(cls, path=DEFAULT_SPEC, *, quick: bool = False, seed: int = 0) -> TuneSpec:
        """The spec a tuning spec file states (its ``quick:`` section with ``quick``)."""
        return load_spec(cls, Path(path), quick=quick, seed=seed)

    @classmethod
    def quick(cls, seed: int = 0, **kw) -> TuneSpec:
        """The default spec file's quick section (3 points, a subset of the family)."""
        spec = cls.from_file(DEFAULT_SPEC, quick=True, seed=seed)
        return dataclasses.replace(spec, **kw)


_NUMBERS = ("refine_rounds", "maxiter", "n_starts", "refine_step", "log_range",
            "regularization", "overshoot_limit", "annfl_terms", "select_tolerance",
            "settle_rate_heading", "settle_rate_speed", "heading_sides", "separation_margin")
_LISTS = ("grid", "verify_slopes_deg", "verify_scales", "deadzone_heading", "deadzone_speed",
          "deadzone_ramp", "heading_gain_low", "heading_damping_low")
#: Ways of designing the delta-gains (``deltas:``).
DELTA_DESIGNS = ("compensation", "sqp")


def _numbers(path, d: dict, key: str) -> tuple[float, ...]:
    v = d[key]
    if not isinstance(v, list) or not v or not all(
            isinstance(x, int | float) and not isinstance(x, bool) for x in v):
        raise UucvError(f"{path}: {key}: expected a non-empty list of numbers")
    return tuple(float(x) for x in v)


def _apply(path, base: dict, d: dict, where: str, known_scenarios=None) -> dict:
    """Spec fields of one mapping (top level or ``quick``) onto ``base``."""
    known = {"scenarios", "deltas", "robust_plants", "robust_noise", *_LISTS, *_NUMBERS}
    extra = {"format", "quick"} if where == "" else set()
    unknown = sorted(set(d) - known - extra)
    if unknown:
        raise UucvError(f"{path}: {where}{unknown[0]}: unknown field")
    out = dict(base)
    for key in _LISTS:
        if key in d:
            out[key] = _numbers(path, d, key)
            if key.startswith("deadzone") and min(out[key]) < 0.0:
                raise UucvError(f"{path}: {where}{key}: widths must be >= 0")
            if key.startswith("heading_") and min(out[key]) < 0.0:
                raise UucvError(f"{path}: {where}{key}: slopes must be >= 0")
    if "robust_plants" in d:
        out["robust_plants"] = _robust_plants(path, d["robust_plants"], where)
    if "robust_noise" in d:
        v = d["robust_noise"]
        if not (isinstance(v, list) and len(v) == 3 and all(
                isinstance(x, int | float) and not isinstance(x, bool) and x >= 0 for x in v)):
            raise UucvError(f"{path}: {where}robust_noise: expected [sigma_u, sigma_r, seed], "
                            "numbers >= 0")
        out["robust_noise"] = (float(v[0]), float(v[1]), int(v[2]))
    if "deltas" in d:
        if d["deltas"] not in DELTA_DESIGNS:
            raise UucvError(f"{path}: {where}deltas: expected one of "
                            f"{', '.join(DELTA_DESIGNS)}, got {d['deltas']!r}")
        out["deltas"] = d["deltas"]
    for key in _NUMBERS:
        if key in d:
            v = d[key]
            if isinstance(v, bool) or not isinstance(v, int | float) or v < 0:
                raise UucvError(f"{path}: {where}{key}: expected a number >= 0, got {v!r}")
            out[key] = (int(v) if key in ("refine_rounds", "maxiter", "n_starts", "annfl_terms",
                                          "heading_sides") else float(v))
    if out.get("heading_sides", 1) not in (1, 2):
        raise UucvError(f"{path}: {where}heading_sides: expected 1 or 2")
    if "annfl_terms" in out and out["annfl_terms"] < 2:
        raise UucvError(f"{path}: {where}annfl_terms: expected an integer >= 2")
    if "scenarios" in d:
        items = d["scenarios"]
        if not isinstance(items, list) or not items:
            raise UucvError(f"{path}: {where}scenarios: expected a non-empty list")
        if known_scenarios is None:
            out["scenarios"] = tuple(scenario_from_mapping(s, f"{path}: scenarios[{i}]")
                                     for i, s in enumerate(items))
        else:
            for i, name in enumerate(items):
                if name not in known_scenarios:
                    raise UucvError(f"{path}: {where}scenarios[{i}]: no scenario named "
                                    f"{name!r} in scenarios")
            out["scenarios"] = tuple(known_scenarios[n] for n in items)
    return out


def _robust_plants(path, items, where: str) -> tuple[tuple[float, float, float], ...]:
    if not isinstance(items, list):
        raise UucvError(f"{path}: {where}robust_plants: expected a list")
    out = []
    for i, item in enumerate(items):
        keys = ("weight", "drag", "gauge")
        if not isinstance(item, dict) or sorted(item) != sorted(keys) or not all(
                isinstance(item[k], int | float) and not isinstance(item[k], bool)
                and 0.5 <= item[k] <= 2.0 for k in keys):
            raise UucvError(f"{path}: {where}robust_plants[{i}]: expected {{weight, drag, "
                            "gauge}, factors in [0.5, 2]")
        out.append(tuple(float(item[k]) for k in keys))
    return tuple(out)


def robust_vehicles(spec) -> list[tuple[VehicleParams, tuple | None]]:
    """``(vehicle, noise)`` of the nominal plant (exact sensors) and of every robust plant."""
    v = spec.vehicle
    runs = [(v, None)]
    noise = tuple(spec.robust_noise) or None
    for w, c, b in spec.robust_plants:
        runs.append((dataclasses.replace(v, weight_lb=v.weight_lb * w,
                                         drag_coefficient=v.drag_coefficient * c,
                                         track_gauge_ft=v.track_gauge_ft * b), noise))
    return runs


def load_spec(cls, path: Path, *, quick: bool, seed: int) -> TuneSpec:
    """Read and validate a tuning spec file (errors: one-line UucvError naming the field)."""
    import yaml

    try:
        data = yaml.safe_load(read_document(path, "the tuning spec").decode("utf-8"))
    except OSError as exc:
        raise UucvError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise UucvError(f"{path}: not UTF-8 text (byte {exc.start}); save it as UTF-8") from None
    except ValueError as exc:  # beyond uucv_common.files.MAX_DOCUMENT_BYTES
        raise UucvError(f"{path}: {exc}") from None
    except yaml.YAMLError as exc:
        raise UucvError(f"{path}: not valid YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(data, dict) or data.get("format") != SPEC_FORMAT:
        raise UucvError(f"{path}: format: expected {SPEC_FORMAT!r}")
    if "scenarios" not in data:
        raise UucvError(f"{path}: scenarios: missing")
    fields = _apply(path, {}, data, "")
    _check_grid(path, fields.get("grid", TuneSpec.grid), "")
    names = [s.name for s in fields["scenarios"]]
    if len(set(names)) != len(names):
        raise UucvError(f"{path}: scenarios: names must be unique")
    if quick:
        q = data.get("quick", {})
        if not isinstance(q, dict):
            raise UucvError(f"{path}: quick: expected a mapping")
        fields = _apply(path, fields, q, "quick.", dict(zip(names, fields["scenarios"],
                                                             strict=True)))
        _check_grid(path, fields.get("grid", TuneSpec.grid), "quick.")
    return cls(seed=seed, source=str(path), **fields)


def _check_grid(path, grid, where: str) -> None:
    lo, hi = TuneSpec.bounds
    if 1.0 not in grid or min(grid) < lo or max(grid) > hi:
        raise UucvError(f"{path}: {where}grid: must hold 1.0 and lie inside [{lo}, {hi}]")


def fixed_config(spec: TuneSpec, gains) -> ControllerConfig:
    """The fixed controller (no ANNFL) with ``gains`` float[8] on the spec's vehicle."""
    return ControllerConfig(fixed_gains=np.asarray(gains, float), plant=spec.plant,
                            adaptive=False)


def adaptive_config(spec: TuneSpec, fixed, annfl,
                    compensation_gains: str = "relative") -> ControllerConfig:
    """The adaptive controller: ``fixed`` float[8] plus ``annfl(mu_hat)`` delta-gains
    (``compensation_gains`` as :class:`agents.controller.ControllerConfig`'s)."""
    return ControllerConfig(fixed_gains=np.asarray(fixed, float), plant=spec.plant,
                            adaptive=True, annfl=annfl, compensation_gains=compensation_gains)
