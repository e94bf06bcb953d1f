"""Sweep throughput: runs per second of ``missions/paper.yaml`` stepped one at a time vs as
one batch over the vehicle axis (``uucv sweep --batch N``), measured in the same run.

Usage: ``.venv/bin/python benchmarks/bench_sweep.py [--duration 30] [--alone 3]
[--batches 8,32,64]``

Each figure is wall-clock runs per second of ``uucv.sweep.run_specs`` (mission load, fields,
stepping and the summary of every run), seeds 1, 2, ...; the batched rows are checked equal to
the rows alone for the seeds both measured.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uucv import sweep  # noqa: E402

PAPER = str(ROOT / "missions" / "paper.yaml")


def runs_per_s(specs, batch: int, duration: float) -> tuple[float, list[dict]]:
    t0 = time.perf_counter()
    rows = []
    for part in sweep.chunks(specs, batch):
        rows += sweep.run_specs(PAPER, part, duration) if batch > 1 else [
            sweep.run_one(PAPER, part[0], duration)]
    return len(specs) / (time.perf_counter() - t0), rows


def main(duration: float, alone: int, batches: list[int]) -> None:
    sweep.run_one(PAPER, sweep.SweepPoint(99), 1.0)  # warm-up: imports, caches
    base, base_rows = runs_per_s([sweep.SweepPoint(s) for s in range(1, alone + 1)], 1, duration)
    print(f"paper.yaml, {duration:g} simulated s per run, this machine (2 cores, shared)")
    print()
    print("| runs stepped together | runs | runs / s | vs one at a time |")
    print("|---:|---:|---:|---:|")
    print(f"| 1 (one at a time) | {alone} | {base:.3f} | 1.0 |")
    for b in batches:
        rate, rows = runs_per_s([sweep.SweepPoint(s) for s in range(1, b + 1)], b, duration)
        assert rows[:alone] == base_rows, "batched rows differ from the rows alone"
        print(f"| {b} | {b} | {rate:.3f} | {rate / base:.1f} |")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=30.0,
                        help="simulated seconds per run (default: %(default)s)")
    parser.add_argument("--alone", type=int, default=3,
                        help="runs measured one at a time (default: %(default)s)")
    parser.add_argument("--batches", default="8,32,64",
                        help="batch sizes to measure (default: %(default)s)")
    args = parser.parse_args()
    main(args.duration, args.alone, [int(b) for b in args.batches.split(",") if b.strip()])
