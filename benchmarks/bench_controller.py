"""Fixed PID against PID + ANNFL on the real dynamics, and the controller's cost per step.

    .venv/bin/python benchmarks/bench_controller.py [--gains missions/gains/paper.yaml]

Prints two Markdown tables (recorded in docs/controller.md):

1. Step responses on world.dynamics (uniform friction, inclined planes driven straight up): a
   30 deg heading step after a 3 s cruise at 1 ft/s, and a 0 -> 1.5 ft/s speed step from rest,
   6 s each; IAE and overshoot, fixed vs adaptive, at friction multipliers 0.5 .. 1.5 and
   slopes from 0 to the steepest slope of missions/paper.yaml's terrain.
2. Time per vehicle-step of ``control_step`` for batches of 1, 100 and 10,000 vehicles, as a
   ratio to ``world.dynamics.step`` measured in the same run (the baseline).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from agents import design_model as dm
from agents.controller import ControllerConfig, control_step, init_controller
from world import state as S
from world.dynamics import step
from world.vehicle import VehicleParams

FRICTIONS = (0.5, 0.75, 1.0, 1.25, 1.5)


def steepest_paper_slope_deg() -> float:
    """Steepest slope of the terrain of missions/paper.yaml, degrees (36 if unavailable)."""
    try:
        from uucv.sim import build_fields
        from uucv_common.mission import load_mission

        fields = build_fields(load_mission(Path("missions/paper.yaml")))
    except Exception:  # noqa: BLE001 - the mission runner is another package
        return 36.0
    xs, ys = np.meshgrid(np.linspace(0, 500, 501), np.linspace(0, 300, 301), indexing="ij")
    _, hx, hy = fields.terrain.evaluate(xs.ravel(), ys.ravel(), 1)
    return float(np.rad2deg(np.arctan(np.hypot(hx, hy).max())))


def step_table(cfg: ControllerConfig, vehicle: VehicleParams, slopes) -> list[str]:
    fixed = cfg.with_mode(False)
    lines = ["| s | slope deg | heading IAE fixed | adaptive | heading OS % fixed | adaptive "
             "| speed IAE fixed | adaptive | speed OS % fixed | adaptive |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for s in FRICTIONS:
        for a in slopes:
            m = dm.real_step_metrics([(fixed, 1), (cfg, 1)], vehicle, s, np.deg2rad(a),
                                     dm.StepTest())
            f, d = m[0], m[1]
            lines.append(f"| {s:.2f} | {a:.1f} | {f[0]:.4f} | {d[0]:.4f} | {100 * f[1]:.2f} | "
                         f"{100 * d[1]:.2f} | {f[2]:.4f} | {d[2]:.4f} | {100 * f[3]:.2f} | "
                         f"{100 * d[3]:.2f} |")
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
    args = p.parse_args()
    cfg = ControllerConfig.from_files(args.gains)
    vehicle = VehicleParams()
    steepest = steepest_paper_slope_deg()
    slopes = (0.0, 18.0, steepest)
    print(f"steepest slope of missions/paper.yaml's terrain: {steepest:.1f} deg\n")
    print("\n".join(step_table(cfg, vehicle, slopes)))
    print()
    print("\n".join(timing_table(cfg, vehicle)))


if __name__ == "__main__":
    main()
