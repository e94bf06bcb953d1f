"""Fixed PID against PID + ANNFL on a validation suite the tuner never sees, and the cost per step.

    .venv/bin/python benchmarks/bench_controller.py [--gains missions/gains/paper.yaml]
        [--detail docs/bench/controller_validation.md] [--skip-timing] [--quick]
        [--plants nominal,heavy,light]

Prints Markdown tables (recorded in docs/controller.md; the per-case table goes to --detail):

1. Validation (world.dynamics, inclined planes driven straight up, uniform friction): step
   sizes, speeds, ramps and command profiles that are not in the tuning spec file, at friction
   multipliers off the design grid, on the nominal vehicle (exact sensors) and on two vehicles
   that differ from the controller's model (weight and mass +-10 %, hull drag +-30 %, track
   gauge +-5 %) with white sensor noise on speed (0.02 ft/s) and yaw rate (0.01 rad/s).  Per case
   the IAE ratio adaptive / fixed of each loop whose command changes, and the overshoot; the
   verdict counts ratios above 1 and, separately, above 1 + 1e-12 (beyond the rounding of the
   IAE sums).
2. The friction estimate over the same runs: its bias where the data identifies it (speed
   changes made while moving separate friction from hull drag; turns identify it through the
   yaw balance), on speed steps from rest (only their short transient can), on a straight
   cruise (where only their sum is identifiable), the bias of that sum, and the estimate's
   jitter under the sensor noise.
3. Time per vehicle-step of ``control_step`` for batches of 1, 100 and 10,000 vehicles, as a
   ratio to ``world.dynamics.step`` measured in the same run (the baseline).

The suite's scenarios, plants, runs and ratio are agents/validation.py's (tests/agents/
test_controller.py asserts bounds on a slice of the same runs); this script runs them over the
friction and slope grid below.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from agents import design_model as dm
from agents.controller import ControllerConfig, control_step, init_controller
from agents.scenarios import VALIDATION
from agents.validation import NOMINAL, PLANTS, case_ratio, validation_run
from world import state as S
from world.dynamics import step
from world.vehicle import VehicleParams

#: The grid of the validation runs: friction multipliers (off the design grid, and 1.0) and
#: plane slopes, deg.
FRICTIONS = (0.55, 0.7, 0.9, 1.0, 1.1, 1.3, 1.45)
SLOPES_DEG = (0.0, 12.0, 25.0)


def validation_runs(cfg: ControllerConfig, plants=None, frictions=FRICTIONS, slopes=SLOPES_DEG):
    """Every case: dict (plant, friction, slope) -> (metrics float[2, F, 4], estimate dict)."""
    fixed = cfg.with_mode(False)
    out = {}
    for k, (plant, (vehicle, noise)) in enumerate(PLANTS.items()):
        if plants is not None and plant not in plants:
            continue
        for s in frictions:
            for a in slopes:
                nz = None if noise is None else (*noise, 1000 + k)
                out[plant, s, a] = validation_run(fixed, cfg, vehicle, s, np.deg2rad(a), nz)
    return out


def _axes(runs):
    """(plants, frictions, slopes) present in ``runs``, in order."""
    keys = list(runs)
    return tuple(list(dict.fromkeys(k[i] for k in keys)) for i in range(3))


def summary_tables(runs) -> list[str]:
    relevant = dm.relevant_metrics(VALIDATION)
    plants, frictions, slopes = _axes(runs)
    lines = []
    for plant in plants:
        noisy = PLANTS[plant][1] is not None
        lines += [f"**{plant}** plant: worst IAE ratio adaptive / fixed over the slopes "
                  f"{', '.join(f'{a:g}' for a in slopes)} deg (and over both loops of a "
                  "profile); `OS` the largest overshoot %, fixed at s = 1 / fixed anywhere / "
                  "adaptive anywhere" + (" (with sensor noise: mostly the noise's jitter)"
                                         if noisy else "") + ".", "",
                  "| scenario | " + " | ".join(f"s = {s:g}" for s in frictions) + " | OS % |",
                  "|---|" + "---|" * (len(frictions) + 1)]
        for f, sc in enumerate(VALIDATION):
            cells = []
            os_n = os_f = os_a = 0.0
            for s in frictions:
                worst = max(case_ratio(runs[plant, s, a][0], relevant)[f] for a in slopes)
                cells.append(f"{worst:.3f}")
                for a in slopes:
                    m = runs[plant, s, a][0]
                    os_f = max(os_f, m[0, f, 1] + m[0, f, 3])
                    os_a = max(os_a, m[1, f, 1] + m[1, f, 3])
                    if s == 1.0:
                        os_n = max(os_n, m[0, f, 1] + m[0, f, 3])
            osc = (f"{100 * os_n:.2f} / {100 * os_f:.2f} / {100 * os_a:.2f}"
                   if sc.has_overshoot else "-")
            lines.append(f"| {sc.name} | " + " | ".join(cells) + f" | {osc} |")
        lines.append("")
    lines += verdict_lines(runs)
    return lines


#: Relative IAE difference below which two runs count as equal: the floating-point rounding
#: of the 600-term IAE sums when the trajectories differ only in their last bits.
ROUNDING = 1e-12


def verdict_lines(runs) -> list[str]:
    """Counts: cases worse than fixed, the extremes, the overshoot on the nominal plant."""
    relevant = dm.relevant_metrics(VALIDATION)
    _, frictions, _ = _axes(runs)
    ratios = np.array([case_ratio(m, relevant) for (m, _) in runs.values()])
    worse = int((ratios > 1.0).sum())
    lines = [f"{ratios.size} cases; adaptive worse than fixed (ratio > 1) in {worse} "
             f"({int((ratios > 1.0 + ROUNDING).sum())} by more than the rounding of the IAE "
             f"sums, {ROUNDING:.0e}; {int((ratios > 1.001).sum())} by more than 0.1 %, "
             f"{int((ratios > 1.01).sum())} by more than 1 %); largest ratio "
             f"{ratios.max():.3f} (1 {ratios.max() - 1.0:+.1e})."]
    for s in (frictions[0], frictions[-1]):
        r = np.array([case_ratio(m, relevant) for (p, fr, _), (m, _) in runs.items()
                      if fr == s])
        lines.append(f"At s = {s:g}: ratio {r.min():.3f} .. {r.max():.3f}, "
                     f"{int((r <= 0.8).sum())} of {r.size} cases <= 0.8.")
    os_a = [m[1][:, [1, 3]].max() for (p, _, _), (m, _) in runs.items() if p == "nominal"]
    os_n = [m[0][:, [1, 3]].max() for (p, fr, _), (m, _) in runs.items()
            if p == "nominal" and fr == 1.0]
    if os_a:
        lines.append(f"Nominal plant: largest overshoot adaptive {100 * max(os_a):.2f} % "
                     f"(any friction), fixed at s = 1 {100 * max(os_n, default=0.0):.2f} %.")
    return lines


def detail_table(runs) -> list[str]:
    relevant = dm.relevant_metrics(VALIDATION)
    lines = ["| plant | s | slope deg | scenario | heading IAE fixed | adaptive | speed IAE "
             "fixed | adaptive | ratio | OS % fixed | adaptive |", "|" + "---|" * 11]
    for (plant, s, a), (m, _) in runs.items():
        ratio = case_ratio(m, relevant)
        for f, sc in enumerate(VALIDATION):
            fx, ad = m[0, f], m[1, f]
            lines.append(f"| {plant} | {s:g} | {a:g} | {sc.name} | {fx[0]:.4f} | {ad[0]:.4f} | "
                         f"{fx[2]:.4f} | {ad[2]:.4f} | {ratio[f]:.3f} | "
                         f"{100 * (fx[1] + fx[3]):.2f} | {100 * (ad[1] + ad[3]):.2f} |")
    return lines


#: Scenario groups of the estimator table: what the data of each can identify.  A speed change
#: made while moving separates rolling resistance from hull drag; one from rest has only its
#: 0.1-0.3 s transient (or a ramp) to do it with, then a cruise at one speed.
MOVING_CHANGES = tuple(f for f, sc in enumerate(VALIDATION)
                       if sc.accelerates and sc.speed_from > 0.0)
FROM_REST = tuple(f for f, sc in enumerate(VALIDATION)
                  if sc.accelerates and sc.speed_from == 0.0)
TURNS = tuple(f for f, sc in enumerate(VALIDATION) if sc.kind == "step" and sc.turns)
CRUISE = tuple(f for f, sc in enumerate(VALIDATION) if sc.kind == "leader")


def _bias(mu, friction, group):
    """(mean bias, worst scenario's bias) of s_hat over ``group``'s scenarios, fraction."""
    per = mu[..., list(group)].mean(axis=(0, 1)) / friction - 1.0
    return per.mean(), per[int(np.argmax(np.abs(per)))]


def _resistance_bias(runs, plant, s, slopes):
    """Worst relative error of the estimated rolling resistance plus hull drag at the
    speed driven over the last 4 s, over every scenario and slope: the combination a cruise
    identifies, ``s_hat mu_x0 N_f + k_hat c_u u |u|`` against the plant's true one."""
    vehicle = PLANTS[plant][0]
    c_model, c_true = NOMINAL.surge_drag_lb_s2_ft2, vehicle.surge_drag_lb_s2_ft2
    worst = 0.0
    for a in slopes:
        est = runs[plant, s, a][1]
        n_f = vehicle.weight_lb * np.cos(np.deg2rad(a))
        u = est["u"]
        quad = u * np.abs(u)
        hat = est["mu"] * NOMINAL.mu_x0 * n_f + est["drag"] * c_model * quad
        true = s * vehicle.mu_x0 * n_f + c_true * quad
        per = (hat.mean(axis=0) / true.mean(axis=0)) - 1.0
        k = int(np.argmax(np.abs(per)))
        worst = per[k] if abs(per[k]) > abs(worst) else worst
    return worst


def estimator_table(runs) -> list[str]:
    """Bias of the friction estimate by what the scenario's data identifies, the bias of the
    identifiable combination (resistance at the driven speed), and the estimate's jitter."""
    plants, frictions, slopes = _axes(runs)
    lines = ["| plant | s | s bias: speed changes while moving (worst) | s bias: speed steps "
             "from rest (worst) | s bias: turns at one speed (worst) | s bias: straight cruise "
             "| resistance bias, worst | jitter sd of s_hat |",
             "|---|---|---|---|---|---|---|---|"]
    for plant in plants:
        for s in frictions:
            mu = np.stack([runs[plant, s, a][1]["mu"] for a in slopes])  # [slopes, T, F]
            mv, fr, tu, cr = (_bias(mu, s, g) for g in (MOVING_CHANGES, FROM_REST, TURNS,
                                                        CRUISE))
            jitter = mu.std(axis=1).mean() / s
            res = _resistance_bias(runs, plant, s, slopes)
            lines.append(f"| {plant} | {s:g} | {100 * mv[0]:+.1f} % ({100 * mv[1]:+.1f}) | "
                         f"{100 * fr[0]:+.1f} % ({100 * fr[1]:+.1f}) | "
                         f"{100 * tu[0]:+.1f} % ({100 * tu[1]:+.1f}) | {100 * cr[0]:+.1f} % | "
                         f"{100 * res:+.1f} % | {100 * jitter:.2f} % |")
    return lines


def _per_step(fn, repeats: int) -> float:
    fn()
    t0 = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - t0) / repeats


def timing_table(cfg: ControllerConfig, vehicle: VehicleParams) -> list[str]:
    fields = dm.plane_fields(1.0, np.deg2rad(10.0))
    lines = ["| vehicles | world.step us/vehicle-step | control_step us/vehicle-step | ratio |",
             "|---|---|---|---|"]
    for n in (1, 100, 10_000):
        rng = np.random.default_rng(0)
        state = S.make_state(x=rng.uniform(10, 490, n), y=rng.uniform(10, 290, n),
                             yaw=rng.uniform(-3, 3, n), u=1.0, fields=fields)
        cst = init_controller(n, cfg)
        forces = np.ones((n, 2))
        heading, speed = rng.uniform(-3, 3, n), np.full(n, 1.5)
        repeats = max(20, 20_000 // n)
        t_world = _per_step(lambda: step(state, forces, fields, vehicle, 0.01), repeats)  # noqa: B023
        t_ctrl = _per_step(lambda: control_step(cst, state, heading, speed, cfg, 0.01),  # noqa: B023
                           repeats)
        lines.append(f"| {n} | {1e6 * t_world / n:.3f} | {1e6 * t_ctrl / n:.3f} | "
                     f"{t_ctrl / t_world:.2f} |")
    return lines


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gains", type=Path, default=Path("missions/gains/paper.yaml"))
    p.add_argument("--detail", type=Path, default=None,
                   help="write the per-case table (Markdown) to this file")
    p.add_argument("--skip-timing", action="store_true")
    p.add_argument("--quick", action="store_true",
                   help="a subset while iterating: s = 0.55, 1.0, 1.45 on flat ground")
    p.add_argument("--plants", default=",".join(PLANTS), help="comma-separated subset")
    args = p.parse_args()
    cfg = ControllerConfig.from_files(args.gains)
    plants = [x for x in args.plants.split(",") if x]
    unknown = [x for x in plants if x not in PLANTS]
    if unknown:
        p.error(f"--plants: unknown plant {unknown[0]!r} (known: {', '.join(PLANTS)})")
    frictions, slopes = ((0.55, 1.0, 1.45), (0.0,)) if args.quick else (FRICTIONS, SLOPES_DEG)
    runs = validation_runs(cfg, plants, frictions, slopes)
    print("\n".join(summary_tables(runs)))
    print("\nFriction estimate over the last 4 s of every run:\n")
    print("\n".join(estimator_table(runs)))
    if args.detail is not None:
        args.detail.write_text("# Controller validation, every case\n\nWritten by "
                               "`benchmarks/bench_controller.py --detail` (see "
                               "docs/controller.md).\n\n" + "\n".join(detail_table(runs)) + "\n")
    if not args.skip_timing:
        print()
        print("\n".join(timing_table(cfg, VehicleParams())))


if __name__ == "__main__":
    main()
