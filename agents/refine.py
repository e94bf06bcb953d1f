"""Real-dynamics verification and refinement of the tuner's gains (``uucv tune``): the fixed
gains' refinement (stage 1b, :func:`refine_fixed`), the check and refinement of the delta-gains
(:func:`verify_deltas`) and the final check of the fitted ANNFL (:func:`check_annfl`).

The SQP design (:mod:`agents.tune`) optimizes the design model, which cannot stick; here every
candidate runs the spec's whole scenario family on the real dynamics
(:func:`agents.design_model.family_metrics`) on each of the spec's slopes, against the fixed
controller as baseline, all candidates and scenarios of a step side by side in one batch.
All functions are pure apart from the optional ``progress`` callback.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from agents import design_model as dm
from agents.gains import DELTA_NAMES, HEADING_GAINS, N_GAINS, SPEED_GAINS
from agents.tune_spec import TuneProgress, TuneSpec, adaptive_config, fixed_config

#: "No worse than fixed" on the real dynamics: ``adaptive <= fixed (1 + rtol) + atol``.  The
#: fixed-equivalent deltas reproduce the fixed controller only up to the estimator's start-up
#: transient (measured: below 3e-4 relative, 1.3e-5 absolute on the overshoot), so equality
#: needs a tolerance.  Candidates are judged with the strict pair, the fitted ANNFL is
#: checked (and the test suite asserts) with the loose one.
STRICT_TOL = (5e-4, 2e-5)
LOOSE_TOL = (1e-3, 3e-5)
#: The final check of the fitted ANNFL runs the estimator from its prior: while the estimate
#: converges the deltas move through the table, so the check allows 1 % on the IAEs.
CHECK_TOL = (1e-2, 3e-5)
#: Overshoot (fraction of the step) allowed whatever the fixed controller's: the controller's
#: goal is an overshoot of at most 1 %, so a candidate may overshoot up to that even where the fixed
#: controller creeps in without any (under-compensated high friction).
OVERSHOOT_ALLOWED = 0.01


def allowance(baseline: np.ndarray) -> np.ndarray:
    """The baseline metrics float[..., 4] with each overshoot raised to at least
    :data:`OVERSHOOT_ALLOWED` (the IAEs unchanged)."""
    floor = np.array([0.0, OVERSHOOT_ALLOWED, 0.0, OVERSHOOT_ALLOWED])
    return np.maximum(baseline, floor)


def no_worse(candidate: np.ndarray, fixed: np.ndarray, tol=LOOSE_TOL) -> np.ndarray:
    """Elementwise ``candidate <= fixed (1 + rtol) + atol``."""
    return candidate <= fixed * (1.0 + tol[0]) + tol[1]


@dataclass(frozen=True)
class VerifyReport:
    """The real-dynamics check of one grid point's delta-gains.

    ``scale`` is the (heading, speed) pair of options finally applied: 1 = the SQP's
    deltas, 0 = the *fixed-equivalent* deltas (no PID change, friction compensation brought
    back to what the fixed controller feeds forward), in between a linear blend; -1 = zero
    deltas (PID unchanged, the estimated friction compensated in full), -0.5 half-way between
    that and the fixed-equivalent.  The metric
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
    """Blend pairs float[P, 2] and their delta rows float[P, 8].

    Per loop, the options are the fixed-equivalent deltas blended towards the SQP's by each
    factor ``(0,) + verify_scales`` (0: fixed-equivalent, 1: the SQP's), plus two that keep
    the PID gains and compensate the *estimated* friction: fully (zero deltas, coded -1) and
    half-way between that and the fixed-equivalent (coded -0.5).
    """
    levels = (0.0,) + tuple(spec.verify_scales) + (-1.0, -0.5)
    eq = fixed_equivalent(fixed, friction)
    delta = np.asarray(delta, float)

    def option(level):
        return eq * (1.0 + level) if level < 0.0 else eq + level * (delta - eq)

    pairs = np.array([(a, b) for a in levels for b in levels])
    rows = np.zeros((len(pairs), N_GAINS))
    for k, (a, b) in enumerate(pairs):
        rows[k, list(HEADING_GAINS)] = option(a)[list(HEADING_GAINS)]
        rows[k, list(SPEED_GAINS)] = option(b)[list(SPEED_GAINS)]
    return pairs, rows


def _real_metrics(spec: TuneSpec, fixed, rows: np.ndarray, friction: float, *,
                  as_fixed: bool = False) -> np.ndarray:
    """Real-dynamics metrics float[slopes, 1 + P, F, 4]: the fixed controller first, then the
    adaptive one with each delta row (constant: the ANNFL's value once converged)."""
    per_vehicle = np.repeat(rows, len(spec.scenarios), axis=0)
    if as_fixed:  # fixed controllers with the gains fixed + row (one gain row per vehicle)
        cfg = fixed_config(spec, np.asarray(fixed, float)[None, :] + per_vehicle)
    else:
        cfg = adaptive_config(spec, fixed, lambda mu: per_vehicle)
    return _on_slopes(spec, [(fixed_config(spec, fixed), 1), (cfg, len(rows))], friction)


def _on_slopes(spec: TuneSpec, runs, friction: float) -> np.ndarray:
    """:func:`agents.design_model.family_metrics` of ``runs`` (``(config, count)`` pairs) on
    each of the spec's slopes: float[slopes, sum of counts, F, 4]."""
    return np.stack([dm.family_metrics(runs, spec.vehicle, friction, np.deg2rad(slope),
                                       spec.scenarios, spec.test)
                     for slope in spec.verify_slopes_deg])


def _judge(metrics: np.ndarray, relevant: np.ndarray, baseline=None) -> np.ndarray:
    """Score float[P] of candidates (lower is better; inf if any metric is worse than fixed).

    ``metrics`` float[slopes, 1 + P, F, 4] (baseline first), ``relevant`` bool[F, 4]
    (:func:`agents.design_model.relevant_metrics`).  The score is the mean, over slopes and
    scenarios, of the relevant IAEs relative to the fixed controller's; "worse" (any relevant
    metric on any slope and scenario) is judged with :data:`STRICT_TOL` against ``baseline``
    (float[slopes, F, 4]; None: the fixed controller's, ``metrics[:, 0]``).
    """
    base = allowance(metrics[:, :1] if baseline is None else baseline[:, None])
    cand = metrics[:, 1:]
    ok = np.all(no_worse(cand, base, STRICT_TOL) | ~relevant, axis=(0, 2, 3))
    iae = relevant & np.array([True, False, True, False])
    ratio = cand / np.maximum(base, 1e-12)
    score = (ratio * iae).sum(axis=(2, 3)).mean(axis=0) / iae.sum()
    return np.where(ok, score, np.inf)


#: Gains the real-dynamics refinement moves (all but kd_speed, which the SQP drives to ~0).
REFINED = (0, 1, 2, 3, 4, 6, 7)


def verify_point(spec: TuneSpec, fixed, delta, friction: float, *,
                 blend: bool = True) -> VerifyReport:
    """Check and refine one grid point's deltas on the real dynamics.

    The baseline is the fixed controller (fixed gains, nominal friction compensation).
    1. Each loop's SQP deltas are blended towards the fixed-equivalent ones; all pairs of blend
       factors run side by side in one batch.  The best-scoring pair (:func:`_judge`) among
       those where no metric on any slope is worse than the baseline's is kept; (0, 0), the
       fixed-equivalent deltas, if none qualifies.  At s = 1 nothing is searched: the
       deltas are zero there by construction (``blend=False`` searches from ``delta`` itself,
       the fixed design's own refinement).
    2. Compass search on the real dynamics from there: each refined gain moved by
       +-``refine_step`` of its fixed value, all moves in one batch, the best accepted if it
       improves the score, the step halved otherwise; ``refine_rounds`` rounds.
    """
    relevant = dm.relevant_metrics(spec.scenarios)
    if friction == 1.0 and blend:  # the nominal point: the fixed design, zero deltas
        zero = np.zeros(N_GAINS)
        m = _real_metrics(spec, fixed, zero[None, :], friction)
        return VerifyReport(1.0, (0.0, 0.0), m[:, 0], m[:, 1], zero,
                            float(_judge(m, relevant)[0]))
    pairs, rows = _candidates(spec, fixed, delta, friction)
    if not blend:
        pairs, rows = pairs[:1], rows[:1]
    metrics = _real_metrics(spec, fixed, rows, friction, as_fixed=not blend)
    # the fixed-equivalent deltas (pair (0, 0), row 0) reproduce the fixed controller up to
    # the estimator's start-up transient: "no worse" is judged against the larger of the two
    baseline = metrics[:, 0] if not blend else np.maximum(metrics[:, 0], metrics[:, 1])
    score = _judge(metrics, relevant, baseline)
    k = int(np.argmin(score)) if np.isfinite(score).any() else 0
    best, best_score, best_metrics = rows[k], score[k], metrics[:, 1 + k]
    step = spec.refine_step
    for _ in range(spec.refine_rounds):
        moves = [best + sign * step * np.eye(N_GAINS)[i] * max(abs(fixed[i]), 1e-9)
                 for i in REFINED for sign in (1.0, -1.0)]
        moves = np.array([m for m in moves if np.all(fixed + m >= 0.0)])
        m = _real_metrics(spec, fixed, moves, friction, as_fixed=not blend)
        sc = _judge(m, relevant, baseline)
        j = int(np.argmin(sc))
        if sc[j] < best_score - 1e-4:
            best, best_score, best_metrics = moves[j], sc[j], m[:, 1 + j]
        else:
            step *= 0.5
    return VerifyReport(float(friction), (float(pairs[k, 0]), float(pairs[k, 1])),
                        metrics[:, 0], best_metrics, best, float(best_score))


def verify_deltas(spec: TuneSpec, fixed, table, progress: TuneProgress | None = None):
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


def check_annfl(spec: TuneSpec, fixed, table, progress: TuneProgress | None = None):
    """Final check of the fitted ANNFL itself (with the estimator running) at every grid point;
    a point where any metric is worse than fixed is reset to its fixed-equivalent deltas and
    the check repeated (at most three passes).  Returns ``(table, reset grid indices)``."""
    from agents.annfl import build_system, evaluate

    table, reset = np.array(table, float), []
    base = fixed_config(spec, fixed)
    relevant = dm.relevant_metrics(spec.scenarios)
    eq_table = np.array([fixed_equivalent(fixed, s) for s in spec.grid])
    eq_system = build_system(spec.grid, eq_table, DELTA_NAMES, bounds=spec.bounds)
    eq_cfg = adaptive_config(spec, fixed, lambda mu: evaluate(eq_system, mu))
    for npass in range(3):
        system = build_system(spec.grid, table, DELTA_NAMES, bounds=spec.bounds)
        cfg = adaptive_config(spec, fixed, lambda mu, s=system: evaluate(s, mu))
        worse = []
        for i, s in enumerate(spec.grid):
            # baseline: the fixed controller, or the fixed-equivalent ANNFL where the
            # estimator's start-up transient makes that one larger
            m = _on_slopes(spec, [(base, 1), (eq_cfg, 1), (cfg, 1)], s)
            baseline = allowance(np.maximum(m[:, 0], m[:, 1]))
            if not np.all(no_worse(m[:, 2], baseline, CHECK_TOL) | ~relevant):
                worse.append(i)
        if progress:
            progress("check", npass + 1, 3, f"ANNFL worse than fixed at grid points {worse}")
        if not worse:
            break
        for i in worse:
            if spec.grid[i] == 1.0:  # already the fixed design: the transient's tolerance
                continue
            table[i] = fixed_equivalent(fixed, spec.grid[i])
        reset += worse
    return table, sorted(set(reset))


def refine_fixed(spec: TuneSpec, fixed, progress: TuneProgress | None = None) -> np.ndarray:
    """Stage 1b: the same real-dynamics compass search at s = 1 for the fixed gains.

    The design model cannot stick, so its optimum is not the real plant's; the fixed
    controller gets the same refinement on the real dynamics as the delta-gains (nowhere
    worse than the SQP design on any slope), which keeps the adaptive-vs-fixed comparison fair.
    """
    rep = verify_point(spec, fixed, np.zeros(N_GAINS), 1.0, blend=False)
    if progress:
        progress("fixed", 2, 2, f"real-dynamics refinement at friction 1.0: IAE ratio "
                 f"{rep.score:.3f}")
    return np.maximum(np.asarray(fixed, float) + rep.delta, 0.0)
