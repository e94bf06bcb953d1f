"""Fixed PID against PID + ANNFL on the formation's command pattern and a large heading step.

    .venv/bin/python benchmarks/bench_controller_tracking.py [--gains missions/gains/paper.yaml]

Prints the two tables of docs/controller.md "Design-family check" (flat ground, nominal
vehicle, uniform friction s = 0.5, 1.0, 1.5):

1. The formation's command pattern: a new heading (a random walk of steps up to 30 deg) and
   speed (0.5-2 ft/s) every 1 s for 20 s; the heading and speed errors at the end of each
   period (what the guidance sees), RMS and largest.
2. A 170 deg heading step at 1 ft/s (the tracks saturate for most of the turn): the overshoot
   and the time after the step from which the heading stays inside +-2 deg of the command.

The same runs as tests/agents/test_controller.py's ``test_formation_command_pattern_is_tracked``
(both call ``agents.validation.pattern_errors``) and
``test_large_saturated_heading_step_does_not_overshoot_wildly``, which assert bounds.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from agents import design_model as dm
from agents.controller import ControllerConfig
from agents.validation import pattern_errors
from world import state as S
from world.vehicle import VehicleParams

FRICTIONS = (0.5, 1.0, 1.5)
VEHICLE = VehicleParams()


def large_step(cfg: ControllerConfig, friction: float):
    """(overshoot deg, s after the step from which the heading stays within 2 deg)."""
    target = np.deg2rad(170.0)
    t, st, _ = dm.run_closed_loop([(cfg, 1)], dm.plane_fields(friction, 0.0), VEHICLE,
                                  lambda t: target if t >= 1.0 else 0.0, lambda t: 1.0,
                                  duration=7.0, dt=0.01)
    err = np.rad2deg(st[:, 0, S.YAW] - target)
    outside = np.flatnonzero(np.abs(err) >= 2.0)
    settled = t[outside[-1]] - 1.0 if outside.size else 0.0
    return max(err[t > 1.0].max(), 0.0), settled


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--gains", type=Path, default=Path("missions/gains/paper.yaml"))
    args = p.parse_args()
    adaptive = ControllerConfig.from_files(args.gains)
    both = (adaptive.with_mode(False), adaptive)
    print("| s | heading RMS deg fixed | adaptive | heading max deg fixed | adaptive | "
          "speed RMS ft/s fixed | adaptive |")
    print("|---|---|---|---|---|---|---|")
    for s in FRICTIONS:
        (rf, mf, uf), (ra, ma, ua) = (pattern_errors(c, s) for c in both)
        print(f"| {s:g} | {rf:.2f} | {ra:.2f} | {mf:.2f} | {ma:.2f} | {uf:.3f} | {ua:.3f} |")
    print("\n| s | 170 deg step: overshoot deg fixed | adaptive | inside 2 deg after s fixed | "
          "adaptive |")
    print("|---|---|---|---|---|")
    for s in FRICTIONS:
        (of, tf), (oa, ta) = (large_step(c, s) for c in both)
        print(f"| {s:g} | {of:.2f} | {oa:.2f} | {tf:.2f} | {ta:.2f} |")


if __name__ == "__main__":
    main()
