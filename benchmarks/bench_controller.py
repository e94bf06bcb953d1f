"""Fixed PID against PID + ANNFL on a validation suite the tuner never sees, and the cost per step.

    .venv/bin/python benchmarks/bench_controller.py [--gains missions/gains/paper.yaml]
        [--detail docs/bench/controller_validation.md] [--skip-timing]

Prints Markdown tables (recorded in docs/controller.md; the per-case table goes to --detail):

1. Validation (world.dynamics, inclined planes driven straight up, uniform friction): step
   sizes, speeds, ramps and command profiles that are not in the tuning spec file, at friction
   multipliers off the design grid, on the nominal vehicle (exact sensors) and on two vehicles
   that differ from the controller's model (weight and mass +-10 %, hull drag +-30 %, track
   gauge +-5 %) with white sensor noise on speed (0.02 ft/s) and yaw rate (0.01 rad/s).  Per case
   the IAE ratio adaptive / fixed of each loop whose command changes, and the overshoot.
2. The friction estimate's bias and spread over the same runs.
3. Time per vehicle-step of ``control_step`` for batches of 1, 100 and 10,000 vehicles, as a
   ratio to ``world.dynamics.step`` measured in the same run (the baseline).
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

from agents import design_model as dm
from agents.controller import MU_HAT, ControllerConfig, control_step, init_controller
from agents.scenarios import Scenario
from world import state as S
from world.dynamics import step
from world.vehicle import VehicleParams

D = np.deg2rad
#: The validation scenarios: none of them is in missions/tune/paper.yaml.
VALIDATION = (
    Scenario("heading+10@1.0", heading_step=D(10.0), speed_from=1.0, speed_to=1.0),
    Scenario("heading+20@0.8", heading_step=D(20.0), speed_from=0.8, speed_to=0.8),
    Scenario("heading-45@1.5", heading_step=D(-45.0), speed_from=1.5, speed_to=1.5),
    Scenario("heading-90@1.0", heading_step=D(-90.0), speed_from=1.0, speed_to=1.0),
    Scenario("speed0-0.8", speed_from=0.0, speed_to=0.8),
    Scenario("speed0-1.0", speed_from=0.0, speed_to=1.0),
    Scenario("speed0.5-1.2", speed_from=0.5, speed_to=1.2),
    Scenario("speed2.0-1.0", speed_from=2.0, speed_to=1.0),
    Scenario("ramp heading+30/3s", heading_step=D(30.0), speed_from=1.0, speed_to=1.0, ramp=3.0),
    Scenario("ramp speed0-1.5/3s", speed_from=0.0, speed_to=1.5, ramp=3.0),
    Scenario("leader t0=60", kind="leader", speed_from=1.5, t0=60.0),
    Scenario("follower seed 21", kind="follower", heading_step=D(25.0), speed_from=0.5,
             speed_to=1.5, seed=21),
)
FRICTIONS = (0.55, 0.7, 0.9, 1.0, 1.1, 1.3, 1.45)
SLOPES_DEG = (0.0, 12.0, 25.0)
NOISE = (0.02, 0.01)
_NOMINAL = VehicleParams()
PLANTS = {
    "nominal": (_NOMINAL, None),
    "heavy": (dataclasses.replace(_NOMINAL, weight_lb=110.0, drag_coefficient=1.3,
                                  track_gauge_ft=1.6 * 1.05), NOISE),
    "light": (dataclasses.replace(_NOMINAL, weight_lb=90.0, drag_coefficient=0.7,
                                  track_gauge_ft=1.6 * 0.95), NOISE),
}
TEST = dm.DesignTest()


def validation_runs(cfg: ControllerConfig):
    """Every case: dict (plant, friction, slope) -> (metrics float[2, F, 4], mu_hat float[T])."""
    fixed = cfg.with_mode(False)
    out = {}
    for k, (plant, (vehicle, noise)) in enumerate(PLANTS.items()):
        for s in FRICTIONS:
            for a in SLOPES_DEG:
                nz = None if noise is None else (*noise, 1000 + k)
                m, mu = _run(fixed, cfg, vehicle, s, np.deg2rad(a), nz)
                out[plant, s, a] = (m, mu)
    return out


def _run(fixed, adaptive, vehicle, friction, slope, noise):
    """Metrics float[2, F, 4] (fixed, adaptive) and the adaptive rows' final-4-s mu_hat."""
    from agents.scenarios import command_histories

    fields = dm.plane_fields(friction, slope)
    nf = len(VALIDATION)
    steps = int(round((TEST.warmup + TEST.duration) / TEST.dt))
    t = np.arange(steps) * TEST.dt
    psi_c, u_c = command_histories(VALIDATION, t, TEST.warmup)
    _, st, ctrl = dm.run_closed_loop(
        [(fixed, nf), (adaptive, nf)], fields, vehicle,
        lambda tt: np.tile(psi_c[:, int(round(tt / TEST.dt))], 2),
        lambda tt: np.tile(u_c[:, int(round(tt / TEST.dt))], 2),
        duration=TEST.warmup + TEST.duration, dt=TEST.dt, noise=noise)
    after = t >= TEST.warmup - 1e-9
    heading = st[after, :, S.YAW].T.reshape(2, nf, -1)
    speed = st[after, :, S.U].T.reshape(2, nf, -1)
    m = dm.scenario_metrics(heading, speed, psi_c[:, after], u_c[:, after], VALIDATION, TEST.dt)
    return m, ctrl[-400:, nf:, MU_HAT]


def case_ratio(m: np.ndarray, relevant: np.ndarray) -> np.ndarray:
    """float[F]: the worst adaptive / fixed IAE ratio over each scenario's relevant loops."""
    ratio = m[1][:, [0, 2]] / np.maximum(m[0][:, [0, 2]], 1e-12)
    return np.where(relevant[:, [0, 2]], ratio, 0.0).max(axis=1)


def summary_tables(runs) -> list[str]:
    relevant = dm.relevant_metrics(VALIDATION)
    lines = []
    for plant in PLANTS:
        lines += [f"**{plant}** plant: worst IAE ratio adaptive / fixed over the slopes "
                  f"{', '.join(f'{a:g}' for a in SLOPES_DEG)} deg (and over both loops of a "
                  "profile); `OS` the largest overshoot %, fixed / adaptive.", "",
                  "| scenario | " + " | ".join(f"s = {s:g}" for s in FRICTIONS) + " | OS % |",
                  "|---|" + "---|" * (len(FRICTIONS) + 1)]
        for f, sc in enumerate(VALIDATION):
            cells = []
            os_f = os_a = 0.0
            for s in FRICTIONS:
                worst = max(case_ratio(runs[plant, s, a][0], relevant)[f] for a in SLOPES_DEG)
                cells.append(f"{worst:.3f}")
                for a in SLOPES_DEG:
                    m = runs[plant, s, a][0]
                    os_f = max(os_f, m[0, f, 1] + m[0, f, 3])
                    os_a = max(os_a, m[1, f, 1] + m[1, f, 3])
            osc = f"{100 * os_f:.2f} / {100 * os_a:.2f}" if sc.has_overshoot else "-"
            lines.append(f"| {sc.name} | " + " | ".join(cells) + f" | {osc} |")
        lines.append("")
    ratios = np.array([case_ratio(m, relevant) for (m, _) in runs.values()])
    worse = int((ratios > 1.0).sum())
    lines.append(f"{ratios.size} cases; adaptive worse than fixed (ratio > 1) in {worse}; "
                 f"largest ratio {ratios.max():.3f}.")
    for s in (FRICTIONS[0], FRICTIONS[-1]):
        r = np.array([case_ratio(m, relevant) for (p, fr, _), (m, _) in runs.items()
                      if fr == s])
        lines.append(f"At s = {s:g}: ratio {r.min():.3f} .. {r.max():.3f}, "
                     f"{int((r <= 0.8).sum())} of {r.size} cases <= 0.8.")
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


def estimator_table(runs) -> list[str]:
    """Bias of the mean estimate (and its spread) per plant and friction over every scenario
    and slope, then the worst single scenario's mean bias."""
    lines = ["| plant | " + " | ".join(f"s = {s:g}" for s in FRICTIONS) + " | worst scenario |",
             "|---|" + "---|" * (len(FRICTIONS) + 1)]
    for plant in PLANTS:
        cells, worst = [], (0.0, "")
        for s in FRICTIONS:
            mu = np.stack([runs[plant, s, a][1] for a in SLOPES_DEG])  # [slopes, T, F]
            cells.append(f"{100 * (mu.mean() / s - 1):+.1f} % (sd {100 * mu.std() / s:.1f})")
            per = mu.mean(axis=(0, 1)) / s - 1.0
            f = int(np.argmax(np.abs(per)))
            if abs(per[f]) > abs(worst[0]):
                worst = (per[f], f"{VALIDATION[f].name} at s = {s:g}")
        lines.append(f"| {plant} | " + " | ".join(cells)
                     + f" | {100 * worst[0]:+.1f} % ({worst[1]}) |")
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
    args = p.parse_args()
    cfg = ControllerConfig.from_files(args.gains)
    runs = validation_runs(cfg)
    print("\n".join(summary_tables(runs)))
    print("\nFriction estimate over the last 4 s of every run (bias of the mean, spread):\n")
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
