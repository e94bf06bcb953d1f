"""The compensation schedule: the ANNFL's delta-gains as a smooth function of the friction
estimate that acts through what friction changes (``uucv tune``, spec ``deltas:
compensation``).

What a friction multiplier ``s`` changes in the vehicle is the Coulomb force (``s mu_x0 N_f``)
and moment (``s mu_phi0 l_phi N_f``); the fixed controller compensates their nominal values
(``s = 1``).  The schedule feeds forward a *compensated multiplier* ``g(s_hat)`` instead, through
the two compensation gains of the gain vector (the fraction fed forward is ``ff + d_ff`` of the
estimate, so ``d_ff = ff (g(s_hat) / s_hat - 1)``), and leaves the PID gains alone::

    g(s) = 1 + e - w tanh(e / w),   e = s - 1        (a smooth dead zone of width w)

``g`` is smooth, equals 1 with zero slope at the nominal friction (the deltas vanish there and
an estimate that wanders a little around nominal, from noise or an unidentifiable
friction/drag split, changes nothing) and approaches ``s - w sign(e)`` away from it (the
estimated friction compensated, less the width).  ``w = 0`` compensates the estimate in full;
``w = inf`` (written ``off``) is the fixed controller's compensation.  The heading loop's
schedule is one-sided (``e = max(s - 1, 0)``): the heading compensation pushes in the PID's
direction, so over-compensating a low friction acts as extra gain on small errors (measured:
reducing it to the estimate makes a 10 deg step up to 1.7 times worse at s = 0.55), while a
high friction left under-compensated is a dead band the integrator must wind through.

The widths are chosen by :func:`select_widths` on the real dynamics over the spec's design
family, every grid multiplier and slope, the nominal vehicle and the spec's robust plants
(heavier and lighter, more and less hull drag, another track gauge, with sensor noise; the
controller keeps its nominal model), with the estimator running from its prior: the candidate
pair with the best mean IAE among those no worse than the fixed controller on any case (an
IAE within the spec's ``select_tolerance`` of the fixed one counts as no worse; overshoots
within 0.1 %).  The
robust plants are what makes a dead zone necessary: there the estimate is off by what the
friction/drag split cannot tell on a cruise, and full compensation of it loses to the fixed
controller near nominal friction.  On the noisy plants only the IAEs are judged: the
overshoot there (the largest excursion of the true speed past the command) is the sensor
noise fed through the proportional gains, not the response's.  All functions are pure apart
from the optional ``progress`` callback.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from agents import design_model as dm
from agents.controller import N_GAINS
from agents.tune_spec import Progress, TuneSpec, adaptive_config, fixed_config, robust_vehicles

#: A width meaning "no adaptation in this loop" (the fixed controller's compensation).
OFF = float("inf")
#: "No worse than fixed" in the width selection: ``adaptive <= fixed (1 + rtol) + atol``
#: (the estimator's start-up transient; agents.refine.LOOSE_TOL).
SELECT_TOL = (1e-3, 3e-5)
#: Overshoot (fraction of the step) a candidate may reach whatever the fixed controller's.
OVERSHOOT_ALLOWED = 0.01


def compensated_multiplier(mu, width, *, one_sided: bool = False) -> np.ndarray:
    """``g(mu)``, float[N]: the friction multiplier the compensation assumes (module doc).

    Args:
        mu: float[N] friction estimate (dimensionless).
        width: float or float[N] dead-zone width (0: the estimate itself, inf: 1).
        one_sided: adapt only estimates above nominal.
    """
    mu = np.asarray(mu, float)
    width = np.broadcast_to(np.asarray(width, float), mu.shape)
    e = mu - 1.0
    if one_sided:
        e = np.maximum(e, 0.0)
    usable = np.isfinite(width) & (width > 0.0)
    w = np.where(usable, width, 1.0)
    g = 1.0 + e - w * np.tanh(e / w)
    g = np.where(width == 0.0, 1.0 + e, g)
    return np.where(np.isfinite(width), g, 1.0)


def schedule_deltas(mu, fixed, width_heading, width_speed) -> np.ndarray:
    """Delta-gains float[N, 8] of the schedule: zero PID deltas, compensation deltas
    ``ff (g(mu) / mu - 1)`` (heading one-sided, speed two-sided)."""
    mu = np.asarray(mu, float).reshape(-1)
    fixed = np.asarray(fixed, float)
    out = np.zeros((mu.size, N_GAINS))
    g_h = compensated_multiplier(mu, width_heading, one_sided=True)
    g_u = compensated_multiplier(mu, width_speed)
    out[:, 6] = fixed[6] * (g_h / mu - 1.0)
    out[:, 7] = fixed[7] * (g_u / mu - 1.0)
    return out


@dataclass(frozen=True)
class ScheduleReport:
    """The width selection: the chosen pair, every candidate's outcome.

    Attributes:
        width_heading, width_speed: the chosen widths (inf: off).
        candidates: float[P, 2] candidate pairs.
        ok: bool[P] no worse than fixed on every case of the family.
        score: float[P] mean relevant IAE ratio adaptive / fixed over grid, slopes, scenarios.
        worst: float[P] the largest relevant IAE ratio of each candidate.
    """

    width_heading: float
    width_speed: float
    candidates: np.ndarray
    ok: np.ndarray
    score: np.ndarray
    worst: np.ndarray


def _candidates(spec: TuneSpec) -> np.ndarray:
    heading = (OFF,) + tuple(spec.deadzone_heading)
    speed = (OFF,) + tuple(spec.deadzone_speed)
    return np.array([(h, u) for h in heading for u in speed])


def select_widths(spec: TuneSpec, fixed, progress: Progress | None = None) -> ScheduleReport:
    """Choose the schedule's widths on the real dynamics (module doc).

    Every candidate pair runs the whole family side by side with the fixed controller at each
    grid multiplier and slope, the estimator starting from its prior.  A candidate is
    admissible if no relevant metric is worse than the fixed controller's (within
    :data:`SELECT_TOL`; overshoots up to :data:`OVERSHOOT_ALLOWED` always allowed); the
    admissible one with the lowest mean IAE ratio is chosen (``(off, off)``, the fixed
    controller itself, if none is).
    """
    pairs = _candidates(spec)
    nf = len(spec.scenarios)
    per_vehicle = np.repeat(pairs, nf, axis=0)
    relevant = dm.relevant_metrics(spec.scenarios)
    iae = relevant & np.array([True, False, True, False])
    ok = np.ones(len(pairs), bool)
    ratios = []
    base = fixed_config(spec, fixed)
    cfg = adaptive_config(spec, fixed, lambda mu: schedule_deltas(
        mu, fixed, per_vehicle[:, 0], per_vehicle[:, 1]))
    plants = robust_vehicles(spec)
    for i, s in enumerate(spec.grid):
        for (vehicle, noise), slope in itertools.product(plants, spec.verify_slopes_deg):
            m = dm.family_metrics([(base, 1), (cfg, len(pairs))], vehicle, s,
                                  np.deg2rad(slope), spec.scenarios, spec.test, noise=noise)
            allowed = np.maximum(m[:1], np.array([0.0, OVERSHOOT_ALLOWED, 0.0,
                                                  OVERSHOOT_ALLOWED]))
            rtol = np.where(iae, spec.select_tolerance, SELECT_TOL[0])
            worse = m[1:] > allowed * (1.0 + rtol) + SELECT_TOL[1]
            judged = relevant if noise is None else iae
            ok &= ~np.any(worse & judged, axis=(1, 2))
            ratios.append(np.where(iae, m[1:] / np.maximum(m[:1], 1e-12), np.nan))
        if progress:
            progress("schedule", i + 1, len(spec.grid), f"friction {s:.3f}: "
                     f"{int(ok.sum())} of {len(pairs)} width pairs still no worse than fixed")
    r = np.stack(ratios)  # [grid * slopes, P, F, 4]
    score = np.nanmean(r, axis=(0, 2, 3))
    worst = np.nanmax(r, axis=(0, 2, 3))
    k = int(np.argmin(np.where(ok, score, np.inf))) if ok.any() else 0
    return ScheduleReport(float(pairs[k, 0]), float(pairs[k, 1]), pairs, ok, score, worst)


def schedule_table(grid, fixed, width_heading: float, width_speed: float) -> np.ndarray:
    """The delta-gain table float[G, 8] of the schedule on the ANNFL's grid."""
    return schedule_deltas(np.asarray(grid, float), fixed, width_heading, width_speed)
