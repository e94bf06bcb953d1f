"""Multi-objective SQP design of the fixed PID gains and the ANNFL delta-gains (`uucv tune`).

Goal attainment (Gembicki; the form Fleming and Pashkevich use for computer-aided control
design), solved by sequential quadratic programming (``scipy.optimize.minimize``, SLSQP)::

    minimize gamma  over (y, gamma)
    subject to  J_i(K(y)) <= G_i + w_i gamma       for every objective i
                y_lo <= y <= y_hi

The gains are parametrized multiplicatively, ``K = K_ref * exp(y)``: every gain stays positive,
and the six gains, which differ by three orders of magnitude, get one common scale.  The
objectives ``J`` are those of the design model's step-plus-disturbance tests
(:mod:`agents.design_model`): IAE, overshoot and control-rate effort for the heading and the speed
loop.  The weights are the goals themselves (``w = G``), so ``gamma`` is the worst relative
over- (or, below zero, under-) attainment.  Gradients are forward differences, all perturbed
gain vectors simulated in one batched run.

Stage 1, fixed PID: goals ``G = J(K_init, s = 1)`` (a pole-placement start), so the SQP improves
the worst objective of the start at nominal friction.
Stage 2, delta-gains: at each grid multiplier ``s_j`` the goals are the *nominal response
pattern* ``J(K_fixed, s = 1)`` (the paper: the PID "establishes a desired system response
pattern", the ANNFL restores it under uncertainty), with the extra hard constraints that IAE and
overshoot are no worse than the fixed gains' at that multiplier.  Each point is started from
``y = 0`` and from ``n_starts - 1`` random points drawn from ``numpy.random.default_rng(seed)``.
A point whose optimizer fails is reported with its status and falls back to zero deltas
unless its last iterate is feasible and better.

All functions are pure apart from the optional ``progress(stage, done, total, message)``
callback.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

from agents import design_model as dm
from agents.controller import (
    GAIN_NAMES,
    HEADING_GAINS,
    N_GAINS,
    SPEED_GAINS,
    ControllerConfig,
    PlantModel,
)
from world.vehicle import VehicleParams

Progress = Callable[[str, int, int, str], None]

#: Objectives that must not get worse than the fixed gains' (indices into OBJECTIVE_NAMES).
NO_WORSE = (0, 1, 3, 4)

#: "No worse than fixed" on the real dynamics: ``adaptive <= fixed (1 + rtol) + atol``.  The
#: fixed-equivalent deltas reproduce the fixed controller only up to the estimator's start-up
#: transient (measured: below 3e-4 relative, 1.3e-5 absolute on the overshoot), so equality
#: needs a tolerance.  Candidates are judged with the strict pair, the fitted ANNFL is
#: checked (and the test suite asserts) with the loose one.
STRICT_TOL = (5e-4, 2e-5)
LOOSE_TOL = (1e-3, 3e-5)


def no_worse(candidate: np.ndarray, fixed: np.ndarray, tol=LOOSE_TOL) -> np.ndarray:
    """Elementwise ``candidate <= fixed (1 + rtol) + atol``."""
    return candidate <= fixed * (1.0 + tol[0]) + tol[1]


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
            j = dm.evaluate(self.k_ref * np.exp(ys), self.friction, self.spec.test, self.cfg,
                            compensated=self.compensated)
            self._key, self._val = key, (j[0], (j[1:] - j[0]).T / h)
        return self._val


def goal_attainment(problem: _Problem, y0, goals, weights, *, y_bounds, limits=None,
                    maxiter=60, regularization=0.0):
    """Solve min gamma + reg |y|^2 s.t. J(y) <= goals + weights gamma (and J_i <= limit_i).

    ``limits`` is ``(indices, values)`` of hard upper bounds on some objectives.  Returns the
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
    return minimize(cost, z0, jac=cost_jac, method="SLSQP", bounds=bounds,
                    constraints=[{"type": "ineq", "fun": ineq, "jac": ineq_jac}],
                    options={"maxiter": maxiter, "ftol": 1e-7})


def _config(spec: TuneSpec, gains) -> ControllerConfig:
    return ControllerConfig(fixed_gains=np.asarray(gains, float), plant=spec.plant,
                            adaptive=False)


def _weights(spec: TuneSpec, goals: np.ndarray) -> np.ndarray:
    return np.maximum(np.abs(goals), np.asarray(spec.weight_floor))


def design_fixed(spec: TuneSpec, progress: Progress | None = None):
    """Stage 1: the fixed PID gains at nominal friction. Returns ``(gains[8], PointReport)``.

    Two goal-attainment passes: the first towards the specified goals (fractions of the
    pole-placement start), the second from there with the goals set to what the first
    achieved.  Goal attainment only guarantees *weak* Pareto optimality (objectives whose
    constraints are not active may keep slack); the second pass takes that slack up, so the
    nominal design is one the delta-gains cannot improve at nominal friction.
    """
    k0 = start_gains(spec.plant, spec.start_bandwidth)
    problem = _Problem(k0, 1.0, spec, _config(spec, k0))
    j_start = problem.values_and_jacobian(np.zeros(N_GAINS))[0].copy()
    goals = j_start * np.asarray(spec.goal_factors)
    y = np.zeros(N_GAINS)
    for npass in (1, 2):
        if progress:
            progress("fixed", npass - 1, 2, f"goal attainment pass {npass} at friction 1.0")
        res = goal_attainment(problem, y, goals, _weights(spec, goals),
                              y_bounds=_y_bounds(spec, stage=1), maxiter=spec.maxiter)
        y = res.x[:N_GAINS]
        if progress:
            progress("fixed", npass, 2, f"status {res.status} ({res.message}), "
                     f"{res.nit} iterations, gamma {res.x[N_GAINS]:+.3f}")
        goals = problem.values_and_jacobian(y)[0].copy()
    gains = k0 * np.exp(y)
    j = dm.evaluate(gains, 1.0, spec.test, _config(spec, gains), smooth=False)[0]
    j0 = dm.evaluate(k0, 1.0, spec.test, _config(spec, k0), smooth=False)[0]
    report = PointReport(1.0, bool(res.success), int(res.status), str(res.message),
                         int(res.nit), float(res.x[N_GAINS]),
                         "optimum" if res.success else "last_iterate", tuple(j), tuple(j0))
    return gains, report


def design_point(spec, fixed, friction, goals, y_start, rng) -> tuple[np.ndarray, PointReport]:
    """Stage 2 at one multiplier: ``(y float[8], report)``, K = fixed exp(y).

    Starts from ``y_start`` (the neighbouring grid point's solution) and from
    ``n_starts - 1`` random points; keeps the best successful, feasible result.
    """
    problem = _Problem(fixed, friction, spec, _config(spec, fixed))
    nominal = _Problem(fixed, friction, spec, _config(spec, fixed), compensated=1.0)
    j_fixed = nominal.values_and_jacobian(np.zeros(N_GAINS))[0].copy()
    idx = np.array(NO_WORSE)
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
    cfg = _config(spec, fixed)
    exact = dm.evaluate(fixed * np.exp(y), friction, spec.test, cfg, smooth=False)[0]
    exact_fixed = dm.evaluate(fixed, friction, spec.test, cfg, smooth=False, compensated=1.0)[0]
    return y, PointReport(float(friction), bool(best.success), int(best.status),
                          str(best.message), int(best.nit), float(best.x[N_GAINS]), used,
                          tuple(exact), tuple(exact_fixed))


def continuation_order(grid) -> list[int]:
    """Grid indices from the point nearest s = 1 outwards (upwards first, then downwards)."""
    grid = np.asarray(grid, float)
    centre = int(np.argmin(np.abs(grid - 1.0)))
    up = [i for i in np.argsort(grid) if grid[i] > grid[centre]]
    down = [i for i in np.argsort(grid)[::-1] if grid[i] < grid[centre]]
    return [centre] + up + down


def design_deltas(spec: TuneSpec, fixed: np.ndarray, progress: Progress | None = None):
    """Stage 2 over the grid: ``(table float[G, 8], [PointReport])`` in grid order.

    The points are solved by continuation from the nominal multiplier outwards, each started
    from its inner neighbour's solution, which keeps the gain table smooth in ``s``.
    """
    rng = np.random.default_rng(spec.seed)
    goals = dm.evaluate(fixed, 1.0, spec.test, _config(spec, fixed))[0]
    order = continuation_order(spec.grid)
    ys, reports = {}, {}
    for done, i in enumerate(order, start=1):
        s = spec.grid[i]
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
class VerifyReport:
    """The real-dynamics check of one grid point's delta-gains.

    ``scale`` is the (heading, speed) pair of blend factors finally applied: 1 = the SQP's
    deltas, 0 = the *fixed-equivalent* deltas (no PID change, friction compensation brought
    back to what the fixed controller feeds forward), in between a linear blend.  The metric
    arrays are float[slopes, 4] (:data:`agents.design_model.METRIC_NAMES`).
    """

    friction: float
    scale: tuple[float, float]
    metrics_fixed: np.ndarray
    metrics_adaptive: np.ndarray
    delta: np.ndarray
    score: float


def fixed_equivalent(fixed, friction: float) -> np.ndarray:
    """Deltas float[8] that make the adaptive controller act as the fixed one at ``friction``:
    the compensated friction ``(ff + d_ff) s`` equals the fixed ``ff * 1``."""
    delta = np.zeros(N_GAINS)
    delta[6:] = np.asarray(fixed, float)[6:] * (1.0 / friction - 1.0)
    return delta


def _candidates(spec: TuneSpec, fixed, delta, friction: float):
    """Blend pairs float[P, 2] and their delta rows float[P, 8]."""
    levels = np.array((0.0,) + tuple(spec.verify_scales))
    pairs = np.array([(a, b) for a in levels for b in levels])
    eq = fixed_equivalent(fixed, friction)
    blend = np.zeros((len(pairs), N_GAINS))
    blend[:, list(HEADING_GAINS)] = pairs[:, :1]
    blend[:, list(SPEED_GAINS)] = pairs[:, 1:]
    return pairs, eq[None, :] + blend * (np.asarray(delta, float) - eq)[None, :]


def _real_metrics(spec: TuneSpec, fixed, rows: np.ndarray, friction: float) -> np.ndarray:
    """Real-dynamics metrics float[slopes, 1 + P, 4]: the fixed controller first, then the
    adaptive one with each delta row (constant: the ANNFL's value once converged)."""
    base = _config(spec, fixed)
    cfg = ControllerConfig(fixed_gains=np.asarray(fixed, float), plant=spec.plant,
                           adaptive=True, annfl=lambda mu: rows)
    return np.stack([
        dm.real_step_metrics([(base, 1), (cfg, len(rows))], spec.vehicle, friction,
                             np.deg2rad(slope), spec.test)
        for slope in spec.verify_slopes_deg
    ])


def _judge(metrics: np.ndarray) -> np.ndarray:
    """Score float[P] of candidates (lower is better; inf if any metric is worse than fixed).

    The score is the mean over slopes of the heading and speed IAE relative to the fixed
    controller's; "worse" is judged with :data:`STRICT_TOL`.
    """
    base, cand = metrics[:, :1], metrics[:, 1:]
    ok = np.all(no_worse(cand, base, STRICT_TOL), axis=(0, 2))
    ratio = (cand[..., [0, 2]] / np.maximum(base[..., [0, 2]], 1e-12)).mean(axis=(0, 2))
    return np.where(ok, ratio, np.inf)


#: Gains the real-dynamics refinement moves (all but kd_speed, which the SQP drives to ~0).
REFINED = (0, 1, 2, 3, 4, 6, 7)


def verify_point(spec: TuneSpec, fixed, delta, friction: float) -> VerifyReport:
    """Check and refine one grid point's deltas on the real dynamics.

    The baseline is the fixed controller (fixed gains, nominal friction compensation).
    1. Each loop's SQP deltas are blended towards the fixed-equivalent ones; all pairs of blend
       factors run side by side in one batch.  The best-scoring pair (:func:`_judge`) among
       those where no metric on any slope is worse than the baseline's is kept; (0, 0), the
       fixed-equivalent deltas, if none qualifies.
    2. Compass search on the real dynamics from there: each refined gain moved by
       +-``refine_step`` of its fixed value, all moves in one batch, the best accepted if it
       improves the score, the step halved otherwise; ``refine_rounds`` rounds.
    """
    pairs, rows = _candidates(spec, fixed, delta, friction)
    metrics = _real_metrics(spec, fixed, rows, friction)
    score = _judge(metrics)
    k = int(np.argmin(score)) if np.isfinite(score).any() else 0
    best, best_score, best_metrics = rows[k], score[k], metrics[:, 1 + k]
    step = spec.refine_step
    for _ in range(spec.refine_rounds):
        moves = [best + sign * step * np.eye(N_GAINS)[i] * max(abs(fixed[i]), 1e-9)
                 for i in REFINED for sign in (1.0, -1.0)]
        moves = np.array([m for m in moves if np.all(fixed + m >= 0.0)])
        m = _real_metrics(spec, fixed, moves, friction)
        sc = _judge(m)
        j = int(np.argmin(sc))
        if sc[j] < best_score - 1e-4:
            best, best_score, best_metrics = moves[j], sc[j], m[:, 1 + j]
        else:
            step *= 0.5
    return VerifyReport(float(friction), (float(pairs[k, 0]), float(pairs[k, 1])),
                        metrics[:, 0], best_metrics, best, float(best_score))


def verify_deltas(spec: TuneSpec, fixed, table, progress: Progress | None = None):
    """:func:`verify_point` over the grid: ``(table float[G, 8], [VerifyReport])``."""
    reports = []
    for i, (s, delta) in enumerate(zip(spec.grid, table, strict=True)):
        rep = verify_point(spec, fixed, np.asarray(delta), s)
        reports.append(rep)
        if progress:
            progress("verify", i + 1, len(spec.grid),
                     f"friction {s:.3f}: SQP deltas kept at (heading {rep.scale[0]:g}, speed "
                     f"{rep.scale[1]:g}), refined IAE ratio {rep.score:.3f}")
    return np.array([r.delta for r in reports]), reports


def check_annfl(spec: TuneSpec, fixed, table, progress: Progress | None = None):
    """Final check of the fitted ANNFL itself (with the estimator running) at every grid point;
    a point where any metric is worse than fixed is reset to its fixed-equivalent deltas and
    the check repeated (at most three passes).  Returns ``(table, reset grid indices)``."""
    from agents.annfl import build_system, evaluate
    from agents.controller import DELTA_NAMES

    table, reset = np.array(table, float), []
    base = _config(spec, fixed)
    for npass in range(3):
        system = build_system(spec.grid, table, DELTA_NAMES, bounds=spec.bounds)
        cfg = ControllerConfig(fixed_gains=np.asarray(fixed, float), plant=spec.plant,
                               adaptive=True, annfl=lambda mu, s=system: evaluate(s, mu))
        worse = []
        for i, s in enumerate(spec.grid):
            m = np.stack([dm.real_step_metrics([(base, 1), (cfg, 1)], spec.vehicle, s,
                                               np.deg2rad(a), spec.test)
                          for a in spec.verify_slopes_deg])
            if not np.all(no_worse(m[:, 1], m[:, 0])):
                worse.append(i)
        if progress:
            progress("check", npass + 1, 3, f"ANNFL worse than fixed at grid points {worse}")
        if not worse:
            break
        for i in worse:
            table[i] = fixed_equivalent(fixed, spec.grid[i])
        reset += worse
    return table, sorted(set(reset))


@dataclass(frozen=True)
class TuneResult:
    """What the tuner found: fixed gains, the delta-gain table and every report."""

    spec: TuneSpec
    fixed: np.ndarray
    fixed_report: PointReport
    table: np.ndarray
    reports: list[PointReport]
    verify: list[VerifyReport]
    sqp_table: np.ndarray
    reset: list[int]


def refine_fixed(spec: TuneSpec, fixed, progress: Progress | None = None) -> np.ndarray:
    """Stage 1b: the same real-dynamics compass search at s = 1 for the fixed gains.

    The design model cannot stick, so its optimum is not the real plant's; the fixed
    controller gets the same refinement on the real dynamics as the delta-gains (nowhere
    worse than the SQP design on any slope), which keeps the adaptive-vs-fixed comparison fair.
    """
    rep = verify_point(spec, fixed, np.zeros(N_GAINS), 1.0)
    if progress:
        progress("fixed", 2, 2, f"real-dynamics refinement at friction 1.0: IAE ratio "
                 f"{rep.score:.3f}")
    return np.maximum(np.asarray(fixed, float) + rep.delta, 0.0)


def tune(spec: TuneSpec, progress: Progress | None = None) -> TuneResult:
    """Both SQP stages (the fixed one refined on the real dynamics), the real-dynamics check
    and refinement of the deltas, and the final ANNFL check (deterministic for ``spec.seed``)."""
    fixed, fixed_report = design_fixed(spec, progress)
    fixed = refine_fixed(spec, fixed, progress)
    sqp_table, reports = design_deltas(spec, fixed, progress)
    table, verify = verify_deltas(spec, fixed, sqp_table, progress)
    table, reset = check_annfl(spec, fixed, table, progress)
    return TuneResult(spec, fixed, fixed_report, table, reports, verify, sqp_table, reset)


def gains_dict(fixed) -> dict[str, float]:
    """Gain vector as the YAML mapping, rounded to 6 significant digits."""
    return {name: float(f"{v:.6g}") for name, v in zip(GAIN_NAMES, fixed, strict=True)}
