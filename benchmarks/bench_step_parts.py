"""The bit-identical speed changes of issue 11, each against its previous form in the same run.

Usage: ``.venv/bin/python benchmarks/bench_step_parts.py [--n 10000] [--repeat 200]``

- ``spline.evaluate`` (order 2, what the dynamics calls at every step): the Horner steps over
  the four coefficient rows at once, against the previous one-polynomial-at-a-time form (kept
  here as the reference);
- the ANNFL's table read (``agents.annfl``): ``np.take`` against fancy indexing.

Each pair is checked to give the same bits, then timed (best of 5 blocks of ``--repeat``
calls) on ``--n`` points of the 10,000-abreast field.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from world import spline  # noqa: E402
from world.fields import build_field, random_terrain_spec  # noqa: E402


def previous_evaluate(coef, cell, t, s, hx, hy, order):
    """``world.spline.evaluate`` before issue 11 (order 2 path)."""
    a = np.take(coef, cell, axis=1)
    b = [a[4 * i] + s * (a[4 * i + 1] + s * (a[4 * i + 2] + s * a[4 * i + 3])) for i in range(4)]
    f = b[0] + t * (b[1] + t * (b[2] + t * b[3]))
    bs = [a[4 * i + 1] + s * (2.0 * a[4 * i + 2] + s * (3.0 * a[4 * i + 3])) for i in range(4)]
    f_t = b[1] + t * (2.0 * b[2] + t * (3.0 * b[3]))
    f_s = bs[0] + t * (bs[1] + t * (bs[2] + t * bs[3]))
    bss = [2.0 * a[4 * i + 2] + s * (6.0 * a[4 * i + 3]) for i in range(4)]
    f_tt = 2.0 * b[2] + t * (6.0 * b[3])
    f_ts = bs[1] + t * (2.0 * bs[2] + t * (3.0 * bs[3]))
    f_ss = bss[0] + t * (bss[1] + t * (bss[2] + t * bss[3]))
    return f, f_t / hx, f_s / hy, f_tt / (hx * hx), f_ts / (hx * hy), f_ss / (hy * hy)


def best_of(fn, repeat: int) -> float:
    """Best mean time of one call over 5 blocks of ``repeat`` calls, s."""
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeat):
            fn()
        best = min(best, (time.perf_counter() - t0) / repeat)
    return best


def main(n: int, repeat: int) -> None:
    width = (n - 1) * 24.0 + 300.0
    field = build_field(random_terrain_spec(1, size_x_ft=500.0, size_y_ft=width))
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 500.0, n), rng.uniform(0, width, n)
    cell, t, s = spline.cell_coordinates(x, y, field._hx, field._hy, field._ncx, field._ncy)
    args = (field._coef, cell, t, s, field._hx, field._hy, 2)
    new, old = spline.evaluate(*args), previous_evaluate(*args)
    assert all(a.tobytes() == b.tobytes() for a, b in zip(new, old, strict=True)),\
        "spline bits differ"
    t_new = best_of(lambda: spline.evaluate(*args), repeat)
    t_old = best_of(lambda: previous_evaluate(*args), repeat)

    table = rng.normal(size=(1001, 8))
    upper = np.ascontiguousarray(table[1:])
    pos = rng.uniform(0, 1000, n)
    c = np.minimum(pos.astype(np.intp), 999)
    w = (pos - c)[:, None]

    def fancy():
        return table[c] * (1.0 - w) + table[c + 1] * w

    def take():
        return np.take(table, c, axis=0) * (1.0 - w) + np.take(upper, c, axis=0) * w

    assert fancy().tobytes() == take().tobytes(), "table bits differ"
    t_take, t_fancy = best_of(take, repeat), best_of(fancy, repeat)
    print(f"{n:,} points, best of 5 x {repeat} calls, same bits checked")
    print()
    print("| part | previous us | now us | speed-up |")
    print("|---|---:|---:|---:|")
    print(f"| spline.evaluate, order 2 | {1e6 * t_old:.0f} | {1e6 * t_new:.0f} | "
          f"{t_old / t_new:.2f}x |")
    print(f"| ANNFL table read | {1e6 * t_fancy:.0f} | {1e6 * t_take:.0f} | "
          f"{t_fancy / t_take:.2f}x |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000, help="points (default 10,000)")
    ap.add_argument("--repeat", type=int, default=200, help="calls per block (default 200)")
    a = ap.parse_args()
    main(a.n, a.repeat)
