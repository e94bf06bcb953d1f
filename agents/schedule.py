"""The compensation schedule: the ANNFL's delta-gains as a smooth function of the friction
estimate that acts through what friction changes (``uucv tune``, spec ``deltas:
compensation``).

What a friction multiplier ``s`` changes in the vehicle is the Coulomb force (``s mu_x0 N_f``)
and moment (``s mu_phi0 l_phi N_f``); the fixed controller compensates their nominal values
(``s = 1``).  The schedule feeds forward a *compensated multiplier* ``g(s_hat)`` instead, through
the two compensation gains of the gain vector (read as absolute multipliers,
``compensation_gains: absolute``: ``ff + d_ff`` of the *nominal* friction is fed forward, so
``d_ff = ff (g(s_hat) - 1)``), and leaves the PID gains alone::

    g(s) = 1 + sign(e) |e| S((|e| - a) / b),   e = s - 1,
    S(t) = 6 t^5 - 15 t^4 + 10 t^3 on [0, 1] (0 below, 1 above)

a flat dead zone of half-width ``a`` with a C2 ramp-in of width ``b``: ``g`` is exactly 1 for
``|e| <= a`` (an estimate that wanders around nominal, from noise, the estimator's start-up or
an unidentifiable friction/drag split, changes nothing at all: the deltas are exactly zero,
also between the ANNFL's grid points, and the adaptive controller computes the fixed one's
forces to the bit), rises with zero slope and curvature from the zone's edge and is the
estimate itself (the estimated friction compensated in full) beyond ``a + b``.  ``a = 0`` and
``b = 0`` compensate the estimate everywhere; ``a = inf`` (written ``off``) is the fixed
controller's compensation.  (The previous, ``1 + e - w tanh(e / w)``, was flat only to third
order: near nominal it moved the compensation a little on every estimate, which lost 0.01-0.2 %
against the fixed controller on 82 of the 756 validation cases, and it never compensated more
than the estimate less ``w``.)  The heading loop's schedule is one-sided (``e = max(s - 1,
0)``): the heading compensation pushes in the PID's direction, so over-compensating a low
friction acts as extra gain on small errors (measured: reducing it to the estimate makes a 10
deg step up to 1.7 times worse at s = 0.55), while a high friction left under-compensated is a
dead band the integrator must wind through.

The schedule can also raise the heading PID's gains below nominal friction
(:func:`heading_pid_scale`: ``Kp`` and ``Ki`` times ``1 + c max(1 - s_hat, 0)``, ``Kd`` with
its own slope; spec ``heading_gain_low``, ``heading_damping_low``, candidates of the same
selection), which is what matching the fixed controller's relay on small turns with the
two-sided compensation takes.  The shipped spec offers none (docs/controller.md: it wins the
held-out turns at low friction but loses the follower profile on steep climbs, where the
larger moment takes the surge force through the heading priority).

The half-widths are chosen by :func:`select_widths` on the real dynamics over the spec's design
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
from agents.gains import N_GAINS
from agents.tune_spec import TuneProgress, TuneSpec, adaptive_config, fixed_config, robust_vehicles

#: A width meaning "no adaptation in this loop" (the fixed controller's compensation).
OFF = float("inf")
#: "No worse than fixed" in the schedule selection: ``adaptive <= fixed (1 + rtol) + atol``
#: (the estimator's start-up transient; agents.refine.LOOSE_TOL).
SELECT_TOL = (1e-3, 3e-5)
#: Overshoot (fraction of the step) a candidate may reach whatever the fixed controller's.
OVERSHOOT_ALLOWED = 0.01


def ramp_in(t) -> np.ndarray:
    """``S(t)``: 0 for ``t <= 0``, 1 for ``t >= 1``, ``6 t^5 - 15 t^4 + 10 t^3`` between (C2)."""
    t = np.clip(np.asarray(t, float), 0.0, 1.0)
    return t * t * t * (t * (6.0 * t - 15.0) + 10.0)


def compensated_multiplier(mu, width, ramp=0.0, *, one_sided: bool = False) -> np.ndarray:
    """``g(mu)``, float[N]: the friction multiplier the compensation assumes (module doc).

    Args:
        mu: float[N] friction estimate (dimensionless).
        width: float or float[N] dead-zone half-width ``a`` (0: the estimate itself beyond the
            ramp, inf: 1 everywhere).
        ramp: float or float[N] width ``b`` of the ramp-in beyond the dead zone (0: a step
            to full compensation at ``|e| = a``).
        one_sided: adapt only estimates above nominal.
    """
    mu = np.asarray(mu, float)
    width = np.broadcast_to(np.asarray(width, float), mu.shape)
    e = mu - 1.0
    if one_sided:
        e = np.maximum(e, 0.0)
    x = np.abs(e)
    finite = np.isfinite(width)
    a = np.where(finite, width, 0.0)
    b = np.broadcast_to(np.asarray(ramp, float), mu.shape)
    weight = np.where(b > 0.0, ramp_in((x - a) / np.where(b > 0.0, b, 1.0)), x > a)
    return np.where(finite, 1.0 + e * weight, 1.0)


def heading_pid_scale(mu, slope) -> np.ndarray:
    """float[N]: the factor ``1 + slope max(1 - mu, 0)`` on a heading PID gain (module doc):
    1 at and above nominal friction, growing linearly as the estimate ``mu`` (float[N],
    clipped to the ANNFL's range [0.5, 1.5]) falls below it."""
    mu = np.clip(np.asarray(mu, float), 0.5, 1.5)
    return 1.0 + np.asarray(slope, float) * np.maximum(1.0 - mu, 0.0)


def schedule_deltas(mu, fixed, width_heading, width_speed, ramp=0.0, *,
                    heading_sides: int = 1, heading_gain=0.0,
                    heading_damping=0.0) -> np.ndarray:
    """Delta-gains float[N, 8] of the schedule: compensation deltas ``ff (g(mu) - 1)`` for
    absolute compensation gains (heading one-sided unless ``heading_sides`` is 2, speed
    two-sided; ``ramp`` the ramp-in width of both) and, where the heading loop adapts (its
    width finite), heading PID deltas below nominal friction: ``Kp`` and ``Ki`` times
    :func:`heading_pid_scale` of ``heading_gain``, ``Kd`` of ``heading_damping`` (both 0: no
    PID deltas).  Every width and slope is a float or float[N]."""
    mu = np.asarray(mu, float).reshape(-1)
    fixed = np.asarray(fixed, float)
    out = np.zeros((mu.size, N_GAINS))
    g_h = compensated_multiplier(mu, width_heading, ramp, one_sided=heading_sides == 1)
    g_u = compensated_multiplier(mu, width_speed, ramp)
    adapts = np.isfinite(np.broadcast_to(np.asarray(width_heading, float), mu.shape))
    gain = np.where(adapts, heading_pid_scale(mu, heading_gain) - 1.0, 0.0)
    damping = np.where(adapts, heading_pid_scale(mu, heading_damping) - 1.0, 0.0)
    out[:, 0] = fixed[0] * gain
    out[:, 1] = fixed[1] * gain
    out[:, 2] = fixed[2] * damping
    out[:, 6] = fixed[6] * (g_h - 1.0)
    out[:, 7] = fixed[7] * (g_u - 1.0)
    return out


@dataclass(frozen=True)
class ScheduleReport:
    """The schedule selection: the chosen candidate, every candidate's outcome.

    Attributes:
        width_heading, width_speed: the chosen dead-zone half-widths (inf: off).
        ramp: the chosen ramp-in width (both loops).
        heading_gain, heading_damping: the chosen slopes of the heading PID's gains below
            nominal friction (:func:`heading_pid_scale`; 0: none).
        candidates: float[P, 5] candidates (heading, speed, ramp-in, heading gain slope,
            heading damping slope).
        ok: bool[P] no worse than fixed on every case of the family.
        score: float[P] mean relevant IAE ratio adaptive / fixed over grid, slopes, scenarios.
        worst: float[P] the largest relevant IAE ratio of each candidate.
        worst_case: str[P] where each candidate's largest ratio occurs (scenario, friction,
            plant, slope), or "no case worse than fixed".
    """

    width_heading: float
    width_speed: float
    ramp: float
    heading_gain: float
    heading_damping: float
    candidates: np.ndarray
    ok: np.ndarray
    score: np.ndarray
    worst: np.ndarray
    worst_case: tuple[str, ...] = ()


def _candidates(spec: TuneSpec) -> np.ndarray:
    """float[P, 5] candidate (heading half-width, speed half-width, ramp-in, heading gain
    slope, heading damping slope): the fixed controller (off, off) once, then every
    combination (the heading PID slopes only where the heading loop adapts)."""
    heading = [(OFF, 0.0, 0.0)] + [(h, c, d) for h in spec.deadzone_heading
                                   for c in spec.heading_gain_low
                                   for d in spec.heading_damping_low]
    speed = (OFF,) + tuple(spec.deadzone_speed)
    ramps = tuple(spec.deadzone_ramp)
    out = [(OFF, OFF, ramps[0], 0.0, 0.0)]
    out += [(h, u, b, c, d) for b in ramps for (h, c, d) in heading for u in speed
            if (h, u) != (OFF, OFF)]
    return np.array(out)


def select_widths(spec: TuneSpec, fixed, progress: TuneProgress | None = None) -> ScheduleReport:
    """Choose the schedule's widths on the real dynamics (module doc).

    Every candidate runs the whole family side by side with the fixed controller at each
    grid multiplier and slope, the estimator starting from its prior.  A candidate is
    admissible if no relevant metric is worse than the fixed controller's (within
    :data:`SELECT_TOL`; overshoots up to :data:`OVERSHOOT_ALLOWED` always allowed); the
    admissible one with the lowest mean IAE ratio is chosen, or, if none is, the one with the
    lowest mean IAE ratio of all (its ``ok`` False in the report).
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
        mu, fixed, per_vehicle[:, 0], per_vehicle[:, 1], per_vehicle[:, 2],
        heading_sides=spec.heading_sides, heading_gain=per_vehicle[:, 3],
        heading_damping=per_vehicle[:, 4]),
        compensation_gains="absolute")
    plants = robust_vehicles(spec)
    where = []  # (friction, plant, slope) of each entry of ratios
    for i, s in enumerate(spec.grid):
        for (j, (vehicle, noise)), slope in itertools.product(enumerate(plants),
                                                              spec.verify_slopes_deg):
            where.append((s, _plant_name(spec, j), slope))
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
                     f"{int(ok.sum())} of {len(pairs)} candidates still no worse than fixed")
    r = np.stack(ratios)  # [grid * slopes, P, F, 4]
    score = np.nanmean(r, axis=(0, 2, 3))
    worst = np.nanmax(r, axis=(0, 2, 3))
    # the admissible candidate with the lowest mean ratio; if none is (the adaptive controller
    # differs from the fixed one by more than the tolerance somewhere on every candidate),
    # the lowest mean ratio of all: the report's ``ok`` and ``worst_case`` say where
    k = int(np.argmin(np.where(ok, score, np.inf) if ok.any() else score))
    return ScheduleReport(float(pairs[k, 0]), float(pairs[k, 1]), float(pairs[k, 2]),
                          float(pairs[k, 3]), float(pairs[k, 4]), pairs, ok, score, worst,
                          _worst_cases(r, where, spec))


def _plant_name(spec: TuneSpec, j: int) -> str:
    """``nominal`` or the robust plant's factors (as :func:`robust_vehicles` orders them)."""
    if j == 0:
        return "nominal"
    w, c, b = spec.robust_plants[j - 1]
    return f"plant weight x{w:g} drag x{c:g} gauge x{b:g}"


def _worst_cases(r: np.ndarray, where, spec: TuneSpec) -> tuple[str, ...]:
    """For each candidate of ``r`` float[E, P, F, 4], where its largest ratio occurs (if it is
    above 1: worse than the fixed controller somewhere)."""
    out = []
    for c in range(r.shape[1]):
        if not np.nanmax(r[:, c]) > 1.0:
            out.append("no case worse than fixed")
            continue
        e, f, _ = np.unravel_index(np.nanargmax(r[:, c]), r[:, c].shape)
        s, plant, slope = where[e]
        out.append(f"{spec.scenarios[f].name} at friction {s:g}, {plant}, slope {slope:g} deg")
    return tuple(out)


def schedule_table(grid, fixed, width_heading: float, width_speed: float,
                   ramp: float = 0.0, heading_sides: int = 1, heading_gain: float = 0.0,
                   heading_damping: float = 0.0) -> np.ndarray:
    """The delta-gain table float[G, 8] of the schedule on the ANNFL's grid."""
    return schedule_deltas(np.asarray(grid, float), fixed, width_heading, width_speed, ramp,
                           heading_sides=heading_sides, heading_gain=heading_gain,
                           heading_damping=heading_damping)
