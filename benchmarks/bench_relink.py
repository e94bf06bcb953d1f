"""Re-linking after a loss (``agents.guidance.relink``) for long chains and swarms.

Usage: ``.venv/bin/python benchmarks/bench_relink.py [--sizes 100,1000,10000]``

For N vehicles in the paper's chain led from the middle (depth N / 2), with one follower
next to the leader lost and with the leader itself lost, times the re-link and, as the
baseline in the same run, the previous version (tests/oracles.py: each follower walked its
whole chain, vehicles x depth); both give the same links (checked).  Then the swarm missions'
forests (groups of 5) with one follower lost in one group (no baseline: it was single-group
only).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from previous import timed  # benchmarks/previous.py

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents import formation as F  # noqa: E402
from agents.guidance import relink  # noqa: E402
from tests.oracles import previous_relink  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100,1000,10000")
    args = parser.parse_args(argv)
    print("| N | lost | relink ms | previous ms | speed-up |")
    print("|---:|---|---:|---:|---:|")
    for n in (int(v) for v in args.sizes.split(",")):
        topo = F.build_topology(F.chain_leaders(n, n // 2), np.arange(n) * 24.0, 27.0)
        for what, lost in (("a follower", n // 2 + 1), ("the leader", n // 2)):
            alive = np.ones(n, dtype=bool)
            alive[lost] = False
            t_new, new = min(timed(relink, topo, alive, 27.0) for _ in range(3))
            t_old, old = timed(previous_relink, topo, alive, 27.0)
            if not (new.root == old[0] and np.array_equal(new.leaders, old[1])
                    and np.array_equal(new.spacing_ft, old[3])):
                raise SystemExit(f"N={n}: links differ")
            print(f"| {n:,} chain | {what} | {t_new * 1e3:.1f} | {t_old * 1e3:,.0f} | "
                  f"{t_old / t_new:,.0f}x |")
    print()
    print("| N (groups of 5) | lost | relink ms |")
    print("|---:|---|---:|")
    for n in (int(v) for v in args.sizes.split(",")):
        groups = n // 5
        leaders = np.concatenate([np.where(F.chain_leaders(5, 2) < 0, -1,
                                           F.chain_leaders(5, 2) + 5 * g) for g in range(groups)])
        y0 = (np.arange(5)[None, :] * 24.0 + np.arange(groups)[:, None] * 150.0).ravel()
        forest = F.build_forest(leaders, y0, 27.0)
        for what, lost in (("a follower", 3), ("a group leader", 2)):
            alive = np.ones(5 * groups, dtype=bool)
            alive[lost] = False
            t_new, _ = min(timed(relink, forest, alive, 27.0) for _ in range(3))
            print(f"| {5 * groups:,} | {what} | {t_new * 1e3:.1f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
