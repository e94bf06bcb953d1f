"""Vehicle-steps per second of ``world.dynamics.step`` (field queries included).

Usage: ``.venv/bin/python benchmarks/bench_dynamics.py [--steps 200] [--repeats 5]``

For each batch size N (1, 100, 10,000) on the paper's field (500 x 300 ft random terrain,
random friction), steps N vehicles with random track forces at dt = 0.01 s and reports the
best of several repeats.  Ratios are against a baseline measured in the same run:
``real time`` = vehicle-steps/s divided by the N * 100 steps/s that real time needs at
dt = 0.01 s, and ``vs numpy op`` = step time over the time of one ``np.sin`` on N values
(the cost floor of a numpy-vectorized step, so the ratio says roughly how many elementwise
passes one step makes).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

import numpy as np

from world import state as S
from world.dynamics import step
from world.fields import Fields, build_field, random_friction_spec, random_terrain_spec
from world.vehicle import VehicleParams

DT = 0.01


def best_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bench(n: int, fields: Fields, params: VehicleParams, steps: int, repeats: int):
    rng = np.random.default_rng(n)
    st0 = S.make_state(x=rng.uniform(100, 400, n), y=rng.uniform(80, 220, n),
                       yaw=rng.uniform(-np.pi, np.pi, n), fields=fields)
    forces = rng.uniform(-params.max_track_force_lb, params.max_track_force_lb, (n, 2))

    def run():
        st = st0
        for _ in range(steps):
            st = step(st, forces, fields, params, DT)

    def multiply_pass():
        a, b = st0[:, S.X].copy(), st0[:, S.Y].copy()
        for _ in range(steps):
            np.multiply(a, b)

    t_step = best_time(run, repeats) / steps
    t_mul = best_time(multiply_pass, repeats) / steps
    rate = n / t_step
    return rate, rate / (n / DT), t_step / t_mul, t_step


_AGENT_START = """
import json, sys
from world import state as S
from world.dynamics import step
from world.fields import Fields, FieldSpec, build_field
from world.vehicle import VehicleParams
d = json.loads(sys.argv[1])
fields = Fields(build_field(FieldSpec.from_dict(d["terrain"])),
                build_field(FieldSpec.from_dict(d["friction"])))
st = S.make_state(x=250.0, y=150.0, yaw=0.0, fields=fields)
step(st, [[10.0, 10.0]], fields, VehicleParams(), 0.01)
"""


def cold_start(fields: Fields, repeats: int) -> tuple[float, float]:
    """(s to start a process that rebuilds the fields from JSON and steps once,
    s to start a process that only imports numpy), best of ``repeats``."""
    arg = json.dumps({"terrain": fields.terrain.spec.to_dict(),
                      "friction": fields.friction.spec.to_dict()})

    def agent():
        subprocess.run([sys.executable, "-c", _AGENT_START, arg], check=True)

    def baseline():
        subprocess.run([sys.executable, "-c", "import numpy"], check=True)

    return best_time(agent, repeats), best_time(baseline, repeats)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 100, 10_000])
    args = parser.parse_args()
    fields = Fields(build_field(random_terrain_spec(1)), build_field(random_friction_spec(2)))
    params = VehicleParams()
    print(f"{'N':>7} | {'vehicle-steps/s':>15} | {'ms/step':>8} | {'x real time':>11} | "
          f"{'x multiply':>11}")
    print(f"{'-' * 7}-+-{'-' * 15}-+-{'-' * 8}-+-{'-' * 11}-+-{'-' * 11}")
    for n in args.sizes:
        rate, realtime, vs_op, t_step = bench(n, fields, params, args.steps, args.repeats)
        print(f"{n:>7} | {rate:>15,.0f} | {t_step * 1e3:>8.3f} | {realtime:>11.1f} | "
              f"{vs_op:>11.0f}")
    agent, baseline = cold_start(fields, args.repeats)
    print(f"\nagent cold start (import world, rebuild both fields from JSON, one step): "
          f"{agent * 1e3:.0f} ms = {agent / baseline:.2f} x `python -c 'import numpy'` "
          f"({baseline * 1e3:.0f} ms)")


if __name__ == "__main__":
    main()
