"""Field building time for 5 to 10,000 vehicles abreast.

Usage: ``.venv/bin/python benchmarks/bench_fields.py [--legacy-max 10000] [--repeats 3]``

For each N, the field a mission of N vehicles abreast 24 ft apart needs, 500 x (24 N + 176) ft
(240,176 ft for 10,000), is built the way ``uucv sim`` and the world process build it:
``random_terrain_spec`` (100 ft knots, heights mapped to exactly 0-30 ft, which needs the
spline's extremes), ``random_friction_spec`` (50 ft knots), both ``build_field`` and an agent's
rebuild from the JSON description (``Fields.from_dict``).  Baseline in the same run: the
previous extremes search (tests/oracles.py: every dense sample through ``Field.height`` on a
meshgrid, then a full stable sort), timed on the same raw field for N up to ``--legacy-max``;
both give the same bits (checked here too).  Best of ``--repeats``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.oracles import legacy_spline_extremes  # noqa: E402
from world.fields import (  # noqa: E402
    Fields,
    FieldSpec,
    _as_knots,
    _grid_counts,
    build_field,
    random_friction_spec,
    random_terrain_spec,
    spline_extremes,
)


def best_time(fn, repeats: int):
    best, value = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def measure(n: int, repeats: int, legacy: bool) -> dict:
    sx, sy = 500.0, 24.0 * n + 176.0
    t_terrain, terrain = best_time(lambda: random_terrain_spec(1, size_x_ft=sx, size_y_ft=sy),
                                   repeats)
    t_friction, friction = best_time(lambda: random_friction_spec(2, size_x_ft=sx,
                                                                   size_y_ft=sy), repeats)
    t_build, fields = best_time(lambda: Fields(build_field(terrain), build_field(friction)),
                                repeats)
    text = json.dumps(fields.to_dict())
    t_rebuild, _ = best_time(lambda: Fields.from_dict(json.loads(text)), repeats)
    nx, ny = _grid_counts(sx, sy, 100.0)
    raw = build_field(FieldSpec(sx, sy, _as_knots(
        np.random.default_rng(1).uniform(0.0, 1.0, size=(nx, ny)))))
    t_new, new = best_time(lambda: spline_extremes(raw), repeats)
    row = {"n": n, "size": f"{sx:,.0f} x {sy:,.0f}", "knots": nx * ny + friction.shape[0]
           * friction.shape[1], "terrain": t_terrain, "friction": t_friction,
           "build": t_build, "rebuild": t_rebuild, "extremes": t_new, "legacy": None}
    if legacy:
        t_old, old = best_time(lambda: legacy_spline_extremes(raw), 1)
        if old != new:
            raise SystemExit(f"N={n}: extremes differ from the previous search: {old} != {new}")
        row["legacy"] = t_old
    return row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="5,100,1000,10000")
    parser.add_argument("--legacy-max", type=int, default=10_000,
                        help="largest N that also runs the previous search (about 1 GB, 12 s "
                             "at 10,000)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    print(f"load average before the run: {os.getloadavg()[0]:.2f}")
    print("| N abreast | field ft | knots (terrain + friction) | terrain spec s | friction spec "
          "s | build both s | rebuild from JSON s | total s | us per knot | extremes s | "
          "previous extremes s | speed-up |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in (int(v) for v in args.sizes.split(",")):
        r = measure(n, args.repeats, n <= args.legacy_max)
        total = r["terrain"] + r["friction"] + r["build"]
        old = "-" if r["legacy"] is None else f"{r['legacy']:.3f}"
        ratio = "-" if r["legacy"] is None else f"{r['legacy'] / r['extremes']:.1f}x"
        print(f"| {n:,} | {r['size']} | {r['knots']:,} | {r['terrain']:.3f} | "
              f"{r['friction']:.3f} | {r['build']:.3f} | {r['rebuild']:.3f} | {total:.3f} | "
              f"{total / r['knots'] * 1e6:.1f} | {r['extremes']:.3f} | {old} | {ratio} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
