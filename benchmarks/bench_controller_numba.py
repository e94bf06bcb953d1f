"""The compiled controller step against the numpy reference, per vehicle-step, in the same run.

Usage: ``.venv/bin/python benchmarks/bench_controller_numba.py [--gains missions/gains/paper.yaml]
[--sizes 1,100,10000] [--blocks 5]``

For each batch size the vehicles drive 1 s on a rough random terrain under the numpy
controller and ``world.dynamics`` first (so the estimator is informed, rows slide, some tracks
saturate: a mission's mix of branches), then both ``agents.controller.control_step`` (the
baseline) and ``agents.controller_numba.control_step`` are timed on that state (best of
``--blocks`` blocks, in wall time and in this process's CPU time, which moves less with the
machine's load), after checking that they agree to 4 ulps of each column's scale.  The
compiled step is also timed on two threads, each stepping half the rows (the kernel releases
the GIL), as an agent host's thread pool does.  Prints a Markdown table (docs/benchmarks.md).
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from agents import controller as ref  # noqa: E402
from agents import controller_numba as cn  # noqa: E402
from world import state as S  # noqa: E402
from world.dynamics import step as world_step  # noqa: E402
from world.fields import Fields, build_field, flat_spec, random_terrain_spec  # noqa: E402
from world.vehicle import VehicleParams  # noqa: E402

DT = 0.01


def warm_rows(cfg, n: int):
    """``(cst, state, heading, speed)`` of ``n`` vehicles after 1 s of closed loop."""
    width = max(300.0, 0.1 * n)
    fields = Fields(terrain=build_field(random_terrain_spec(2, size_x_ft=500.0, size_y_ft=width)),
                    friction=build_field(flat_spec(value=0.8)))
    rng = np.random.default_rng(0)
    state = S.make_state(x=rng.uniform(60, 440, n), y=rng.uniform(60, width - 60, n),
                         yaw=rng.uniform(-3, 3, n), u=rng.uniform(0.0, 1.0, n), fields=fields)
    heading = state[:, S.YAW] + rng.uniform(-1.5, 1.5, n)
    speed = rng.uniform(0.3, 2.0, n)
    cst = ref.init_controller(n, cfg)
    vehicle = VehicleParams()
    for _ in range(100):
        cst, forces = ref.control_step(cst, state, heading, speed, cfg, DT)
        state = world_step(state, forces, fields, vehicle, DT)
    return cst, state, heading, speed


def best_of(fn, blocks: int, clock=time.perf_counter, block_s: float = 0.2) -> float:
    """Best mean time of one call over ``blocks`` blocks of about ``block_s`` seconds, s
    (``clock``: wall time, or ``time.process_time`` for this process's CPU time)."""
    t0 = time.perf_counter()
    fn()
    repeat = max(3, int(block_s / max(time.perf_counter() - t0, 1e-7)))
    best = float("inf")
    for _ in range(blocks):
        t0 = clock()
        for _ in range(repeat):
            fn()
        best = min(best, (clock() - t0) / repeat)
    return best


def check_agreement(cfg, rows) -> float:
    """Largest difference numba - numpy of one step, in ulps of each column's scale."""
    worst = 0.0
    for want, got in zip(ref.control_step(*rows, cfg, DT), cn.control_step(*rows, cfg, DT),
                         strict=True):
        scale = np.maximum(np.abs(want).max(axis=0), 1.0) * np.finfo(float).eps
        worst = max(worst, float((np.abs(got - want) / scale).max()))
    if worst > 4.0:
        raise SystemExit(f"numba and numpy differ by {worst:.1f} ulps")
    return worst


def two_threads(pool, cfg, rows):
    """The compiled step on two halves of the rows at once (results concatenated)."""
    half = rows[0].shape[0] // 2
    parts = [tuple(a[:half] for a in rows), tuple(a[half:] for a in rows)]
    done = [pool.submit(cn.control_step, *p, cfg, DT) for p in parts]
    (c0, f0), (c1, f1) = (d.result() for d in done)
    return np.concatenate([c0, c1]), np.concatenate([f0, f1])


def main(gains: Path, sizes: list[int], blocks: int) -> None:
    cfg = ref.ControllerConfig.from_files(gains)
    t0 = time.perf_counter()
    cn.control_step(*warm_rows(cfg, 1), cfg, DT)
    first_call = time.perf_counter() - t0
    lines = ["| vehicles | numpy us/vehicle-step | numba us/vehicle-step | speed-up | "
             "speed-up in CPU time | numba 2 threads us/vehicle-step | speed-up |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    worst = 0.0
    with ThreadPoolExecutor(2) as pool:
        for n in sizes:
            rows = warm_rows(cfg, n)
            worst = max(worst, check_agreement(cfg, rows))
            steps = (lambda: ref.control_step(*rows, cfg, DT),  # noqa: B023
                     lambda: cn.control_step(*rows, cfg, DT))  # noqa: B023
            t_np, t_nb = (best_of(f, blocks) for f in steps)
            c_np, c_nb = (best_of(f, blocks, time.process_time) for f in steps)
            cell = "| |"
            if n >= 100:
                t_2 = best_of(lambda: two_threads(pool, cfg, rows), blocks)  # noqa: B023
                cell = f"| {1e6 * t_2 / n:.3f} | {t_np / t_2:.1f}x |"
            lines.append(f"| {n:,} | {1e6 * t_np / n:.3f} | {1e6 * t_nb / n:.3f} | "
                         f"{t_np / t_nb:.1f}x | {c_np / c_nb:.1f}x " + cell)
    print(f"{gains.name}, adaptive; best of {blocks} blocks; numba agrees with numpy to "
          f"{worst:.1f} ulps; first call (compile or cache load) {first_call:.1f} s")
    print()
    print("\n".join(lines))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gains", type=Path, default=ROOT / "missions/gains/paper.yaml")
    ap.add_argument("--sizes", default="1,100,10000", help="batch sizes (default 1,100,10000)")
    ap.add_argument("--blocks", type=int, default=5, help="timed blocks (default 5)")
    a = ap.parse_args()
    main(a.gains, [int(s) for s in a.sizes.split(",")], a.blocks)
