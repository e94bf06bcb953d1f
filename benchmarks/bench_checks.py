"""How ``uucv fuzzy check``'s work grows with the number of rules (it must stay linear).

    .venv/bin/python benchmarks/bench_checks.py [--max-rules 160000] [--against SRC]

Generates table-like .fz files of n = 2,500 ... max rules (two inputs of sqrt(n) triangles
each, every pair a rule), then, each in a fresh process, times parse + resolve, compile and
:func:`fuzzylang.checks.check` and reads the process's peak memory.  It prints the check's time
per rule relative to the smallest file (near 1: linear; a quadratic check doubles it with every
doubling of n).  ``--against SRC`` runs the same in a source tree SRC (e.g. ``git archive`` of
another revision unpacked in /tmp) in the same run, as the baseline.  Timings are of this
machine and this run only.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path


def table_system(n_rules: int) -> str:
    """A Mamdani system of two inputs with k triangles each and k*k rules (k = sqrt(n))."""
    k = max(2, math.isqrt(n_rules))
    lines = ["system big", "    kind mamdani"]
    for var in ("x", "y"):
        lines.append(f"input {var} in [0, {k + 1}]")
        lines += [f"    t{i} = triangle({i}, {i + 1}, {i + 2})" for i in range(k)]
    lines.append(f"output z in [0, {k + 1}]")
    lines += [f"    t{i} = triangle({i}, {i + 1}, {i + 2})" for i in range(k)]
    lines.append("rules")
    lines += [f"    if x is t{i} and y is t{j} then z is t{(i + j) % k}"
              for i in range(k) for j in range(k)]
    return "\n".join(lines) + "\n"


def measure(n_rules: int) -> dict[str, float]:
    import fuzzylang
    from fuzzylang import checks

    text = table_system(n_rules)
    t0 = time.perf_counter()
    system = fuzzylang.loads(text, source="<bench>")
    t1 = time.perf_counter()
    fuzzylang.compile(system)
    t2 = time.perf_counter()
    warnings = checks.check(system)
    t3 = time.perf_counter()
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux
    return {"rules": len(system.rules), "load_s": t1 - t0, "compile_s": t2 - t1,
            "check_s": t3 - t2, "warnings": len(warnings), "peak_mb": peak_mb}


def measure_in_child(n_rules: int, src: Path | None) -> dict[str, float]:
    """:func:`measure` in a fresh interpreter (peak memory per size), in ``src`` if given."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    out = subprocess.run([sys.executable, __file__, "--one", str(n_rules)], env=env,
                         cwd=src or Path.cwd(), capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-rules", type=int, default=40_000)
    parser.add_argument("--against", type=Path, help="baseline source tree, measured too")
    parser.add_argument("--one", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(measure(args.one)))
        return
    sizes, n = [], 2_500
    while n <= args.max_rules:
        sizes.append(n)
        n *= 4
    trees = [("this", None)] + ([("baseline", args.against.resolve())] if args.against else [])
    print(f"{'tree':>8} {'rules':>8} {'load s':>8} {'compile s':>10} {'check s':>8} "
          f"{'check us/rule':>14} {'ratio':>6} {'peak MB':>8}")
    for name, src in trees:
        base = None
        for size in sizes:
            r = measure_in_child(size, src)
            per_rule = r["check_s"] / r["rules"]
            base = base or per_rule
            print(f"{name:>8} {r['rules']:>8} {r['load_s']:>8.2f} {r['compile_s']:>10.2f} "
                  f"{r['check_s']:>8.2f} {1e6 * per_rule:>14.1f} {per_rule / base:>6.2f} "
                  f"{r['peak_mb']:>8.0f}", flush=True)


if __name__ == "__main__":
    main()
