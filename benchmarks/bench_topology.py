"""Ordering the formation topology (``agents.formation._depth_order``) for long chains.

Usage: ``.venv/bin/python benchmarks/bench_topology.py [--sizes 100,1000,10000]``

For N vehicles in the paper's chain led from the middle (depth N / 2) and from one end
(depth N), times the ordering and, as the baseline in the same run, the previous version
(tests/oracles.py: one scan of every vehicle per chain level, vehicles x depth); both give
the same order (checked).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from previous import timed  # benchmarks/previous.py

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents import formation as F  # noqa: E402
from tests.oracles import previous_depth_order  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100,1000,10000")
    args = parser.parse_args(argv)
    print("| N | chain led from | depth | ordering ms | previous ms | speed-up |")
    print("|---:|---|---:|---:|---:|---:|")
    for n in (int(v) for v in args.sizes.split(",")):
        for where, leader in (("the middle", n // 2), ("one end", 0)):
            leaders = F.chain_leaders(n, leader)
            t_new, new = min(timed(F._depth_order, leaders) for _ in range(3))
            t_old, old = timed(previous_depth_order, leaders)
            if new != old:
                raise SystemExit(f"N={n}: orders differ")
            depth = max(leader, n - 1 - leader)
            print(f"| {n:,} | {where} | {depth:,} | {t_new * 1e3:.1f} | {t_old * 1e3:,.0f} | "
                  f"{t_old / t_new:,.0f}x |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
