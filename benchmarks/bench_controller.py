"""Fixed PID against PID + ANNFL on a held-out suite the tuner never sees, beside an earlier
commit's controller run in the same process on the same cases; and the cost per step.

    .venv/bin/python benchmarks/bench_controller.py [--gains missions/gains/paper.yaml]
        [--reference 78e0304 ...] [--quick] [--skip-fields] [--skip-timing]
        [--detail docs/bench/controller_validation.md]

Prints Markdown tables (recorded in docs/controller.md; the per-case table goes to --detail):

1. The held-out step suite (agents/validation.py ``held_out_run``, scenarios
   ``agents.scenarios.HELD_OUT``): the tuner's two design steps and steps nobody designed for
   (turns of 10-170 deg, speed steps from rest and while moving) at friction multipliers 0.55,
   0.8, 1.2, 1.45 (and 0.5, 1.0, 1.5 on the nominal plant, for the settling goals) on planes of
   0 and 25 deg, on the nominal vehicle, the nominal vehicle with sensor noise and two
   mismatched vehicles (mass +-10 %, hull drag +-20 %, gauge +-5 %, with noise).
2. The friction estimate on random friction fields over random terrain (three seeds, 90 s at
   1.5 ft/s with gentle turns): RMS error against the friction under the vehicle.
3. Per controller version (the current code and each ``--reference`` commit, loaded by
   benchmarks/reference_controller.py from ``git show``): the issue's comparison rows and the
   goals (IAE ratio adaptive / fixed per case, overshoot, errors 6 s after the step).
4. Time per vehicle-step of ``control_step`` for batches of 1, 100 and 10,000 vehicles, as a
   ratio to ``world.dynamics.step`` measured in the same run (the baseline).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from reference_controller import load_reference  # noqa: E402

from agents import design_model as dm  # noqa: E402
from agents.controller import ControllerConfig, control_step, init_controller  # noqa: E402
from agents.scenarios import HELD_OUT  # noqa: E402
from agents.validation import (  # noqa: E402
    FIELD_SEEDS,
    HELD_OUT_FRICTIONS,
    HELD_OUT_SLOPES_DEG,
    MISMATCH,
    Controller,
    current_controllers,
    field_run,
    held_out_run,
)
from world import state as S  # noqa: E402
from world.dynamics import step  # noqa: E402
from world.vehicle import VehicleParams  # noqa: E402

#: Extra frictions of the nominal plant: the settling goals hold over all of 0.5-1.5.
SETTLE_FRICTIONS = (0.5, 1.0, 1.5)
#: The two design steps (their index in HELD_OUT) and the speed / heading steps.
DESIGN_HEADING, DESIGN_SPEED = 0, 1
TURNS = tuple(f for f, sc in enumerate(HELD_OUT) if sc.heading_step != 0.0)
SPEED_STEPS = tuple(f for f, sc in enumerate(HELD_OUT) if sc.speed_to != sc.speed_from)
FROM_REST = tuple(f for f in SPEED_STEPS if HELD_OUT[f].speed_from == 0.0)
#: An IAE ratio above this counts as worse than fixed (the goal's 1 + 1e-9).
WORSE = 1.0 + 1e-9


def versions(cfg, references):
    """[(label, [fixed, adaptive] Controllers)]: the current code, then each reference."""
    out = [("now", current_controllers(cfg))]
    for commit in references:
        ref = load_reference(commit)
        out.append((commit, [Controller(f"{commit} fixed", ref.init_controller,
                                        ref.control_step, ref.fixed, ref.mu_column),
                             Controller(f"{commit} adaptive", ref.init_controller,
                                        ref.control_step, ref.adaptive, ref.mu_column)]))
    return out


def suite_runs(controllers, quick: bool):
    """dict (plant, friction, slope) -> float[G, F, 6] of :func:`held_out_run`."""
    out = {}
    for k, (plant, (vehicle, noise)) in enumerate(MISMATCH.items()):
        if quick and plant != "nominal":
            continue
        frictions = HELD_OUT_FRICTIONS
        if plant == "nominal":
            frictions = tuple(sorted(set(frictions) | set(SETTLE_FRICTIONS)))
        if quick:
            frictions = (0.55, 1.0, 1.45)
        for s in frictions:
            for a in (HELD_OUT_SLOPES_DEG[:1] if quick else HELD_OUT_SLOPES_DEG):
                nz = None if noise is None else (*noise, 2000 + k)
                out[plant, s, a] = held_out_run(controllers, vehicle, s, np.deg2rad(a), nz)
    return out


def field_runs(controllers, quick: bool):
    """dict (plant, seed) -> :func:`field_run`'s tuple."""
    out = {}
    for k, plant in enumerate(("nominal", "heavy", "light")):
        vehicle, noise = MISMATCH[plant]
        for seed in FIELD_SEEDS[:1] if quick else FIELD_SEEDS:
            nz = None if noise is None else (*noise, 3000 + k)
            out[plant, seed] = field_run(controllers, vehicle, seed, nz)
    return out


def _span(values, fmt="{:.3f}") -> str:
    values = np.asarray(values, float).ravel()
    if values.size == 0:
        return "-"
    lo, hi = values.min(), values.max()
    return fmt.format(lo) if fmt.format(lo) == fmt.format(hi) else \
        f"{fmt.format(lo)}-{fmt.format(hi)}"


def _estimate_rms(fields, plant, g, used: bool = False) -> float:
    """RMS error of controller ``g``'s estimate (``used``: the estimate as its control law
    uses it) after the first 10 s, over the seeds."""
    err = [mu[used][1000:, g] - true[1000:, g] for (p, _), (mu, true, _, _) in fields.items()
           if p == plant]
    return float(np.sqrt(np.mean(np.concatenate(err) ** 2))) if err else float("nan")


def version_rows(runs, fields, g_fixed, g_adapt) -> dict[str, str]:
    """The issue's comparison rows for one version (fixed and adaptive at rows g_fixed,
    g_adapt of the runs)."""
    nominal = {k[1:]: m for k, m in runs.items() if k[0] == "nominal"
               and k[1] in HELD_OUT_FRICTIONS}
    same = sum(int(m[g_fixed, f, c] == m[g_adapt, f, c]) for m in nominal.values()
               for f, c in ((DESIGN_HEADING, 0), (DESIGN_SPEED, 2)))
    at = {s: [m for (fr, _), m in nominal.items() if fr == s] for s in HELD_OUT_FRICTIONS}
    rows = {
        "adaptive = fixed to the bit (design steps, both loops, nominal plant)":
            f"{same} of {2 * len(nominal)}",
        "friction estimate RMS error, random fields (nominal / heavy / light)":
            " / ".join(f"{_estimate_rms(fields, p, g_adapt):.3f}"
                       for p in ("nominal", "heavy", "light")),
        "the same, the estimate the control law uses":
            " / ".join(f"{_estimate_rms(fields, p, g_adapt, True):.3f}"
                       for p in ("nominal", "heavy", "light")),
        "adaptive heading IAE at s = 1.45, design step (rad s)":
            _span([m[g_adapt, DESIGN_HEADING, 0] for m in at.get(1.45, [])]),
        "adaptive speed IAE at s = 0.55 / 1.45, design step (ft)":
            " / ".join(_span([m[g_adapt, DESIGN_SPEED, 2] for m in at.get(s, [])])
                       for s in (0.55, 1.45)),
        "adaptive overshoot at s = 0.55, heading / speed (%)":
            " / ".join(_span([100 * m[g_adapt, f, c] for m in at.get(0.55, [])], "{:.2f}")
                       for f, c in ((DESIGN_HEADING, 1), (DESIGN_SPEED, 3))),
    }
    settle = [m for (p, _, _), m in runs.items() if p == "nominal"]
    for label, g in (("fixed", g_fixed), ("adaptive", g_adapt)):
        rows[f"speed error 6 s after the design step, {label} (ft/s), s = 0.5-1.5"] = _span(
            [m[g, DESIGN_SPEED, 5] for m in settle], "{:.4f}")
        rows[f"speed error 6 s after any speed step, {label} (ft/s), worst"] = (
            f"{max(m[g, list(SPEED_STEPS), 5].max() for m in settle):.4f}")
        rows[f"heading error 6 s after any turn, {label} (deg), worst"] = (
            f"{np.rad2deg(max(m[g, list(TURNS), 4].max() for m in settle)):.3f}")
    rows["heading error 6 s after the design step at s >= 1.2, adaptive (deg)"] = _span(
        [np.rad2deg(m[g_adapt, DESIGN_HEADING, 4]) for (p, s, _), m in runs.items()
         if p == "nominal" and s >= 1.2])
    return rows


def goal_rows(runs, fields, g_fixed, g_adapt) -> dict[str, str]:
    """The goals for one version: IAE ratios per case, overshoot, settling."""
    relevant = dm.relevant_metrics(HELD_OUT)[:, [0, 2]]
    ratios, extremes, rest = [], [], []
    for (_, s, _), m in runs.items():
        iae_f, iae_a = m[g_fixed][:, [0, 2]], m[g_adapt][:, [0, 2]]
        r = np.where(relevant, iae_a / np.maximum(iae_f, 1e-12), 0.0).max(axis=1)
        ratios.append(r)
        if s in (0.55, 1.45):
            extremes.append(r)
            rest.append(r[list(FROM_REST)])
    ratios, extremes, rest = (np.concatenate(x) for x in (ratios, extremes, rest))
    nominal = [m for (p, _, _), m in runs.items() if p == "nominal"]
    os_a = max(m[g_adapt][:, [1, 3]].max() for m in nominal)
    os_f = max(m[g_fixed][:, [1, 3]].max() for m in nominal)
    field_ratio = [h[g_adapt] / max(h[g_fixed], 1e-12) for (_, _, h, _) in fields.values()]
    return {
        "cases; worse than fixed (ratio > 1 + 1e-9); largest ratio":
            f"{ratios.size}; {int((ratios > WORSE).sum())}; {ratios.max():.4f}",
        "at s = 0.55 and 1.45: cases with ratio <= 0.8 (from rest among them)":
            f"{int((extremes <= 0.8).sum())} of {extremes.size} "
            f"({100 * (extremes <= 0.8).mean():.0f} %; {int((rest <= 0.8).sum())} of "
            f"{rest.size})",
        "largest overshoot on the nominal plant, any friction, adaptive / fixed (%)":
            f"{100 * os_a:.2f} / {100 * os_f:.2f}",
        "random fields: heading IAE ratio adaptive / fixed": _span(field_ratio),
    }


def comparison_table(title, per_version) -> list[str]:
    labels = list(per_version)
    rows = list(per_version[labels[0]])
    lines = [f"| {title} | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for row in rows:
        lines.append(f"| {row} | " + " | ".join(per_version[v][row] for v in labels) + " |")
    return lines


def ratio_table(runs, g_fixed, g_adapt) -> list[str]:
    """Worst IAE ratio adaptive / fixed per scenario and friction (over plants and slopes)."""
    relevant = dm.relevant_metrics(HELD_OUT)[:, [0, 2]]
    frictions = sorted({k[1] for k in runs})
    lines = ["| scenario | " + " | ".join(f"s = {s:g}" for s in frictions) +
             " | OS % adaptive, worst (nominal) |", "|---|" + "---|" * (len(frictions) + 1)]
    for f, sc in enumerate(HELD_OUT):
        cells = []
        for s in frictions:
            r = [np.max(np.where(relevant[f], m[g_adapt, f, [0, 2]] /
                                 np.maximum(m[g_fixed, f, [0, 2]], 1e-12), 0.0))
                 for (_, fr, _), m in runs.items() if fr == s]
            cells.append(f"{max(r):.3f}")
        os_a = max(m[g_adapt, f, [1, 3]].max() for (p, _, _), m in runs.items()
                   if p == "nominal")
        lines.append(f"| {sc.name} | " + " | ".join(cells) + f" | {100 * os_a:.2f} |")
    return lines


def detail_table(runs, names) -> list[str]:
    lines = ["| plant | s | slope deg | scenario | controller | heading IAE | OS % | speed IAE "
             "| OS % | heading error at 6 s, deg | speed error at 6 s, ft/s |",
             "|" + "---|" * 11]
    for (plant, s, a), m in runs.items():
        for f, sc in enumerate(HELD_OUT):
            for g, name in enumerate(names):
                x = m[g, f]
                lines.append(f"| {plant} | {s:g} | {a:g} | {sc.name} | {name} | {x[0]:.4f} | "
                             f"{100 * x[1]:.2f} | {x[2]:.4f} | {100 * x[3]:.2f} | "
                             f"{np.rad2deg(x[4]):.3f} | {x[5]:.4f} |")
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
    p.add_argument("--reference", action="append", default=None,
                   help="an earlier commit whose controller runs beside (default 78e0304; "
                        "repeat for more)")
    p.add_argument("--detail", type=Path, default=None,
                   help="write the per-case table (Markdown) to this file")
    p.add_argument("--skip-timing", action="store_true")
    p.add_argument("--skip-fields", action="store_true")
    p.add_argument("--quick", action="store_true",
                   help="a subset while iterating: nominal plant, s = 0.55, 1.0, 1.45, flat, "
                        "one field seed")
    args = p.parse_args()
    cfg = ControllerConfig.from_files(args.gains)
    t0 = time.perf_counter()
    groups = versions(cfg, args.reference or ["78e0304"])
    controllers = [c for _, pair in groups for c in pair]
    runs = suite_runs(controllers, args.quick)
    fields = {} if args.skip_fields else field_runs(controllers, args.quick)
    print(f"load average {os.getloadavg()[0]:.2f} (1 min) after the runs, "
          f"{time.perf_counter() - t0:.0f} s\n")
    rows, goals = {}, {}
    for k, (label, _) in enumerate(groups):
        rows[label] = version_rows(runs, fields, 2 * k, 2 * k + 1)
        goals[label] = goal_rows(runs, fields, 2 * k, 2 * k + 1)
    print("\n".join(comparison_table("held-out suite", rows)))
    print()
    print("\n".join(comparison_table("goals", goals)))
    for k, (label, _) in enumerate(groups):
        print(f"\nWorst IAE ratio adaptive / fixed per scenario ({label}; over the plants "
              "and slopes):\n")
        print("\n".join(ratio_table(runs, 2 * k, 2 * k + 1)))
    if args.detail is not None:
        args.detail.write_text("# Controller validation, every case\n\nWritten by "
                               "`benchmarks/bench_controller.py --detail` (see "
                               "docs/controller.md).\n\n" +
                               "\n".join(detail_table(runs, [c.name for c in controllers])) +
                               "\n")
    if not args.skip_timing:
        print()
        print("\n".join(timing_table(cfg, VehicleParams())))


if __name__ == "__main__":
    main()
