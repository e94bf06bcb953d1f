"""Multi-objective SQP design of the fixed PID gains and the ANNFL delta-gains (`uucv tune`).

Goal attainment (Gembicki; the form Fleming and Pashkevich use for computer-aided control
design), solved by sequential quadratic programming (``scipy.optimize.minimize``, SLSQP)::

    minimize gamma  over (y, gamma)
    subject to  J_i(K(y)) <= G_i + w_i gamma       for every objective i
                y_lo <= y <= y_hi

The gains are parametrized multiplicatively, ``K = K_ref * exp(y)``: every gain stays positive,
and the six gains, which differ by three orders of magnitude, get one common scale.  The
objectives ``J`` are those of the design model on the spec's whole scenario family
(:mod:`agents.design_model`, :mod:`agents.scenarios`): the IAE and overshoot of every scenario
and the control-rate effort of each loop.  The weights are the goals themselves (``w = G``),
so ``gamma`` is the worst relative
over- (or, below zero, under-) attainment.  Gradients are forward differences, all perturbed
gain vectors simulated in one batched run.

Stage 1, fixed PID: goals ``G = J(K_init, s = 1)`` (a pole-placement start), so the SQP improves
the worst objective of the start at nominal friction.
Stage 2, delta-gains: at each grid multiplier ``s_j`` other than 1 the goals are the *nominal
response pattern* ``J(K_fixed, s = 1)`` (the paper: the PID "establishes a desired system
response pattern", the ANNFL restores it under uncertainty), with the extra hard constraints
that every IAE and overshoot of the family is no worse than the fixed gains' at that
multiplier.  At ``s = 1`` the deltas are zero by construction: there the adaptive controller
is the fixed design.  Each point is started from its inner neighbour's solution and from
``n_starts - 1`` random points drawn from ``numpy.random.default_rng(seed)``.
A point whose optimizer fails is reported with its status and falls back to zero deltas
unless its last iterate is feasible and better.

The real-dynamics refinement of the fixed gains, the check and refinement of the deltas and
the final ANNFL check are in :mod:`agents.refine` (their names are re-exported here); the spec
is :class:`agents.tune_spec.TuneSpec`.  All functions are pure apart from the optional
``progress(stage, done, total, message)`` callback.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from agents import design_model as dm
from agents.controller import ControllerConfig, PlantModel
from agents.gains import GAIN_NAMES, N_GAINS
from agents.refine import (
    VerifyReport,
    check_annfl,
    refine_fixed,
    verify_deltas,
)
from agents.schedule import ScheduleReport, schedule_table, select_widths
from agents.tune_spec import TuneProgress, TuneSpec, fixed_config, objective_kind

__all__ = [
    "PointReport", "TuneResult", "continuation_order", "design_deltas", "design_fixed",
    "design_point", "gains_dict", "goal_attainment", "no_worse_indices", "start_gains", "tune"
]



#: Goal-attainment weight of the overshoot objectives in the fixed design, as a fraction of
#: the overshoot limit (their goal): a small weight makes the limit nearly hard (every
#: 0.25 % of overshoot above it costs as much as doubling an IAE over its goal).
OVERSHOOT_WEIGHT = 0.25


def no_worse_indices(spec: TuneSpec) -> np.ndarray:
    """Objectives that must not get worse than the fixed gains' (all but the efforts)."""
    return np.array([i for i, n in enumerate(spec.objective_names)
                     if not n.startswith("effort")])


@dataclass(frozen=True)
class PointReport:
    """The optimizer's outcome at one design point."""

    friction: float
    success: bool
    status: int
    message: str
    iterations: int
    gamma: float
    used: str  # "optimum", "last_iterate" or "fallback_zero"
    objectives: tuple[float, ...]
    objectives_fixed: tuple[float, ...]


def start_gains(plant: PlantModel, bandwidth: tuple[float, float]) -> np.ndarray:
    """Pole-placement start, float[8]: triple pole at w_h (heading), double at w_u (speed),
    full friction compensation."""
    w, wu = bandwidth
    iz, m = plant.inertia, plant.mass
    return np.array([3 * w * w * iz, w ** 3 * iz, 3 * w * iz, 2 * wu * m, wu * wu * m,
                     0.05 * m, 1.0, 1.0])


def _y_bounds(spec: TuneSpec, *, stage: int) -> list[tuple[float, float]]:
    """Bounds of y = log(K / K_ref): +-log_range for the PID gains.  The fixed design keeps
    full friction compensation (stage 1: y = 0); the delta-gains may scale it by
    exp(-log_range) .. 1.5 (stage 2)."""
    pid = [(-spec.log_range, spec.log_range)] * 6
    ff = (0.0, 0.0) if stage == 1 else (-spec.log_range, float(np.log(1.5)))
    return pid + [ff] * 2


class _Problem:
    """Objectives of ``K = K_ref exp(y)`` at one multiplier, with a batched FD Jacobian."""

    def __init__(self, k_ref, friction, spec: TuneSpec, cfg: ControllerConfig,
                 compensated: float | None = None):
        self.k_ref, self.friction, self.spec, self.cfg = k_ref, friction, spec, cfg
        self.compensated = compensated
        self._key, self._val = None, None

    def values_and_jacobian(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        key = y.tobytes()
        if key != self._key:
            h = self.spec.fd_step
            ys = np.vstack([y, y + h * np.eye(y.size)])
            j = dm.evaluate(self.k_ref * np.exp(ys), self.friction, self.spec.scenarios,
                            self.spec.test, self.cfg, compensated=self.compensated)
            self._key, self._val = key, (j[0], (j[1:] - j[0]).T / h)
        return self._val


def goal_attainment(problem: _Problem, y0, goals, weights, *, y_bounds, limits=None,
                    maxiter=60, regularization=0.0, linear=None):
    """Solve min gamma + reg |y|^2 s.t. J(y) <= goals + weights gamma (and J_i <= limit_i).

    ``limits`` is ``(indices, values)`` of hard upper bounds on some objectives; ``linear``
    ``(A float[L, n], b float[L])`` the linear constraints ``A y >= b``.  Returns the
    scipy ``OptimizeResult`` of SLSQP (``x`` holds ``[y, gamma]``).
    """
    n = y0.size

    def ineq(z):
        j, _ = problem.values_and_jacobian(z[:n])
        c = goals + weights * z[n] - j
        if limits is not None:
            c = np.concatenate([c, (limits[1] - j[limits[0]]) / weights[limits[0]]])
        return c

    def ineq_jac(z):
        _, dj = problem.values_and_jacobian(z[:n])
        jac = np.hstack([-dj, weights[:, None]])
        if limits is not None:
            idx = limits[0]
            rows = np.hstack([-dj[idx] / weights[idx, None], np.zeros((len(idx), 1))])
            jac = np.vstack([jac, rows])
        return jac

    def cost(z):
        return z[n] + regularization * float(z[:n] @ z[:n])

    def cost_jac(z):
        return np.append(2.0 * regularization * z[:n], 1.0)

    y0 = np.asarray(y0, float)
    j0, _ = problem.values_and_jacobian(y0)
    z0 = np.append(y0, float(np.max((j0 - goals) / weights)))
    bounds = list(y_bounds) + [(None, None)]
    constraints = [{"type": "ineq", "fun": ineq, "jac": ineq_jac}]
    if linear is not None:
        a = np.hstack([linear[0], np.zeros((linear[0].shape[0], 1))])
        constraints.append({"type": "ineq", "fun": lambda z: a @ z - linear[1],
                            "jac": lambda z: a})
    return minimize(cost, z0, jac=cost_jac, method="SLSQP", bounds=bounds,
                    constraints=constraints, options={"maxiter": maxiter, "ftol": 1e-7})


def settle_constraints(spec: TuneSpec, k_ref: np.ndarray):
    """``(A, b)`` of ``A y >= b`` on ``K = k_ref exp(y)``, or None: ``ki / kp >= settle_rate``
    in each loop that has one (``y_ki - y_kp >= log(rate kp_ref / ki_ref)``), and, with
    ``separation_margin`` m > 0, ``kp >=`` :func:`separation_floors` (``y_kp >= log(floor /
    kp_ref)``)."""
    rows, rhs = [], []
    floors = separation_floors(spec) if spec.separation_margin > 0.0 else (0.0, 0.0)
    for kp, floor in zip((0, 3), floors, strict=True):
        if floor > 0.0:
            row = np.zeros(N_GAINS)
            row[kp] = 1.0
            rows.append(row)
            rhs.append(float(np.log(floor / k_ref[kp])))
    for kp, ki, rate in ((0, 1, spec.settle_rate_heading), (3, 4, spec.settle_rate_speed)):
        if rate > 0.0:
            row = np.zeros(N_GAINS)
            row[ki], row[kp] = 1.0, -1.0
            rows.append(row)
            rhs.append(float(np.log(rate * k_ref[kp] / k_ref[ki])))
    return (np.array(rows), np.array(rhs)) if rows else None


def separation_floors(spec: TuneSpec) -> tuple[float, float]:
    """(heading lb ft/rad, speed lb s/ft): the proportional gains whose steady error under the
    largest friction error the fixed controller meets (the friction bounds' farthest from
    nominal, uncompensated) is ``1 / separation_margin`` of the integral separation band
    (:attr:`agents.controller.ControllerConfig.integral_band_heading`, ``_speed``): with a
    smaller gain that error stays outside the band, the integrator never starts and the
    error never settles."""
    p, cfg = spec.plant, ControllerConfig(fixed_gains=np.zeros(N_GAINS))
    worst = max(abs(b - 1.0) for b in spec.bounds)
    moment = worst * p.mu_phi0 * p.turn_arm * p.weight
    force = worst * p.mu_x0 * p.weight
    m = spec.separation_margin
    return m * moment / cfg.integral_band_heading, m * force / cfg.integral_band_speed


def _start_in_constraints(y: np.ndarray, linear) -> np.ndarray:
    """``y`` raised where the rows of :func:`settle_constraints` need (the proportional
    floors first, then the integral rates on the raised proportional gains)."""
    y = y.copy()
    if linear is None:
        return y
    for row, b in sorted(zip(*linear, strict=True), key=lambda rb: int(np.sum(rb[0] != 0))):
        up = int(np.argmax(row))
        down = [i for i in np.flatnonzero(row < 0)]
        y[up] = max(y[up], b + sum(y[i] for i in down))
    return y


def _weights(spec: TuneSpec, goals: np.ndarray) -> np.ndarray:
    return np.maximum(np.abs(goals), spec.weight_floor())


def design_fixed(spec: TuneSpec, progress: TuneProgress | None = None):
    """Stage 1: the fixed PID gains at nominal friction. Returns ``(gains[8], PointReport)``.

    Two goal-attainment passes: the first towards the specified goals (fractions of the
    pole-placement start), the second from there with the goals set to what the first
    achieved.  Goal attainment only guarantees *weak* Pareto optimality (objectives whose
    constraints are not active may keep slack); the second pass takes that slack up, so the
    nominal design is one the delta-gains cannot improve at nominal friction.
    """
    k0 = start_gains(spec.plant, spec.start_bandwidth)
    problem = _Problem(k0, 1.0, spec, fixed_config(spec, k0))
    j_start = problem.values_and_jacobian(np.zeros(N_GAINS))[0].copy()
    goals = j_start * spec.goal_factors()
    y = np.zeros(N_GAINS)
    linear = settle_constraints(spec, k0)
    y = _start_in_constraints(y, linear)  # start where the settling constraints hold
    over = np.array([objective_kind(n) == "overshoot" for n in spec.objective_names])
    goals[over] = spec.overshoot_limit
    weights = _weights(spec, goals)
    weights[over] = OVERSHOOT_WEIGHT * spec.overshoot_limit
    for npass in (1, 2):
        if progress:
            progress("fixed", npass - 1, 2, f"goal attainment pass {npass} at friction 1.0")
        res = goal_attainment(problem, y, goals, weights,
                              y_bounds=_y_bounds(spec, stage=1), maxiter=spec.maxiter,
                              linear=linear)
        y = res.x[:N_GAINS]
        if progress:
            progress("fixed", npass, 2, f"status {res.status} ({res.message}), "
                     f"{res.nit} iterations, gamma {res.x[N_GAINS]:+.3f}")
        goals = problem.values_and_jacobian(y)[0].copy()
        weights = _weights(spec, goals)
        weights[over] = OVERSHOOT_WEIGHT * spec.overshoot_limit
    gains = k0 * np.exp(y)
    j = dm.evaluate(gains, 1.0, spec.scenarios, spec.test, fixed_config(spec, gains),
                    smooth=False)[0]
    j0 = dm.evaluate(k0, 1.0, spec.scenarios, spec.test, fixed_config(spec, k0),
                     smooth=False)[0]
    report = PointReport(1.0, bool(res.success), int(res.status), str(res.message),
                         int(res.nit), float(res.x[N_GAINS]),
                         "optimum" if res.success else "last_iterate", tuple(j), tuple(j0))
    return gains, report


def design_point(spec, fixed, friction, goals, y_start, rng) -> tuple[np.ndarray, PointReport]:
    """Stage 2 at one multiplier: ``(y float[8], report)``, K = fixed exp(y).

    Starts from ``y_start`` (the neighbouring grid point's solution) and from
    ``n_starts - 1`` random points; keeps the best successful, feasible result.
    """
    problem = _Problem(fixed, friction, spec, fixed_config(spec, fixed))
    nominal = _Problem(fixed, friction, spec, fixed_config(spec, fixed), compensated=1.0)
    j_fixed = nominal.values_and_jacobian(np.zeros(N_GAINS))[0].copy()
    idx = no_worse_indices(spec)
    weights = _weights(spec, goals)
    starts = [np.asarray(y_start, float)]
    pid = np.arange(N_GAINS) < 6  # random starts move the PID gains only
    starts += [rng.uniform(-0.5, 0.5, N_GAINS) * pid for _ in range(spec.n_starts - 1)]
    best, best_key = None, None
    for y0 in starts:
        res = goal_attainment(problem, y0, goals, weights, limits=(idx, j_fixed[idx]),
                              y_bounds=_y_bounds(spec, stage=2), maxiter=spec.maxiter,
                              regularization=spec.regularization)
        j_new = problem.values_and_jacobian(res.x[:N_GAINS])[0]
        feasible = bool(np.all(j_new[idx] <= j_fixed[idx] * (1 + 1e-6) + 1e-9))
        key = (bool(res.success) and feasible, feasible, -float(np.max((j_new - goals) / weights)))
        if best is None or key > best_key:
            best, best_key = res, key
    if best_key[0]:
        used, y = "optimum", best.x[:N_GAINS]
    elif best_key[1]:
        used, y = "last_iterate", best.x[:N_GAINS]
    else:
        used, y = "fallback_zero", np.zeros(N_GAINS)
    cfg = fixed_config(spec, fixed)
    exact = dm.evaluate(fixed * np.exp(y), friction, spec.scenarios, spec.test, cfg,
                        smooth=False)[0]
    exact_fixed = dm.evaluate(fixed, friction, spec.scenarios, spec.test, cfg, smooth=False,
                              compensated=1.0)[0]
    return y, PointReport(float(friction), bool(best.success), int(best.status),
                          str(best.message), int(best.nit), float(best.x[N_GAINS]), used,
                          tuple(exact), tuple(exact_fixed))


def nominal_report(spec: TuneSpec, fixed) -> PointReport:
    """The grid point s = 1: no optimization, the deltas are zero by construction."""
    j = dm.evaluate(fixed, 1.0, spec.scenarios, spec.test, fixed_config(spec, fixed),
                    smooth=False)[0]
    return PointReport(1.0, True, 0, "nominal point: zero deltas by construction", 0, 0.0,
                       "nominal", tuple(j), tuple(j))


def continuation_order(grid) -> list[int]:
    """Grid indices from the point nearest s = 1 outwards (upwards first, then downwards)."""
    grid = np.asarray(grid, float)
    centre = int(np.argmin(np.abs(grid - 1.0)))
    up = [i for i in np.argsort(grid) if grid[i] > grid[centre]]
    down = [i for i in np.argsort(grid)[::-1] if grid[i] < grid[centre]]
    return [centre] + up + down


def design_deltas(spec: TuneSpec, fixed: np.ndarray, progress: TuneProgress | None = None):
    """Stage 2 over the grid: ``(table float[G, 8], [PointReport])`` in grid order.

    The points are solved by continuation from the nominal multiplier outwards, each started
    from its inner neighbour's solution, which keeps the gain table smooth in ``s``.
    """
    rng = np.random.default_rng(spec.seed)
    goals = dm.evaluate(fixed, 1.0, spec.scenarios, spec.test, fixed_config(spec, fixed))[0]
    order = continuation_order(spec.grid)
    ys, reports = {}, {}
    for done, i in enumerate(order, start=1):
        s = spec.grid[i]
        if s == 1.0:  # the nominal point: the fixed design itself, zero deltas
            ys[i], reports[i] = np.zeros(N_GAINS), nominal_report(spec, fixed)
            if progress:
                progress("delta", done, len(order), "friction 1.000: zero deltas (nominal)")
            continue
        inner = [j for j in ys if abs(spec.grid[j] - 1.0) < abs(s - 1.0)]
        y0 = ys[min(inner, key=lambda j: abs(spec.grid[j] - s))] if inner else np.zeros(N_GAINS)
        ys[i], reports[i] = design_point(spec, fixed, s, goals, y0, rng)
        if progress:
            rep = reports[i]
            progress("delta", done, len(order), f"friction {s:.3f}: status {rep.status} "
                     f"({rep.message}), {rep.iterations} iterations, {rep.used}")
    table = np.array([fixed * (np.exp(ys[i]) - 1.0) for i in range(len(spec.grid))])
    return table, [reports[i] for i in range(len(spec.grid))]


@dataclass(frozen=True)
class TuneResult:
    """What the tuner found: fixed gains, the delta-gain table and every report.

    ``table`` is given on ``annfl_grid`` (the ANNFL's term centres): the spec's grid for the
    SQP design, a finer one for the compensation schedule (``schedule`` holds its report;
    ``reports``, ``verify`` and ``sqp_table`` are then empty).
    """

    spec: TuneSpec
    fixed: np.ndarray
    fixed_report: PointReport
    table: np.ndarray
    reports: list[PointReport]
    verify: list[VerifyReport]
    sqp_table: np.ndarray
    reset: list[int]
    annfl_grid: tuple[float, ...] = ()
    schedule: ScheduleReport | None = None


def tune(spec: TuneSpec, progress: TuneProgress | None = None) -> TuneResult:
    """The fixed design (SQP, refined on the real dynamics), then the delta-gains: the
    compensation schedule with its widths chosen on the real dynamics (``deltas:
    compensation``), or the SQP over the grid, its real-dynamics check and refinement and
    the final ANNFL check (``deltas: sqp``).  Deterministic for ``spec.seed``."""
    fixed, fixed_report = design_fixed(spec, progress)
    fixed = refine_fixed(spec, fixed, progress)
    if spec.deltas == "compensation":
        sched = select_widths(spec, fixed, progress)
        grid = tuple(np.round(np.linspace(*spec.bounds, spec.annfl_terms), 9))
        table = schedule_table(grid, fixed, sched.width_heading, sched.width_speed,
                               sched.ramp, spec.heading_sides, sched.heading_gain,
                               sched.heading_damping)
        return TuneResult(spec, fixed, fixed_report, table, [], [], np.zeros((0, N_GAINS)),
                          [], grid, sched)
    sqp_table, reports = design_deltas(spec, fixed, progress)
    table, verify = verify_deltas(spec, fixed, sqp_table, progress)
    table, reset = check_annfl(spec, fixed, table, progress)
    return TuneResult(spec, fixed, fixed_report, table, reports, verify, sqp_table, reset,
                      tuple(spec.grid))


def gains_dict(fixed) -> dict[str, float]:
    """Gain vector as the YAML mapping, rounded to 6 significant digits."""
    return {name: float(f"{v:.6g}") for name, v in zip(GAIN_NAMES, fixed, strict=True)}
