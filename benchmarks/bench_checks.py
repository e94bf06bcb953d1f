"""How ``uucv fuzzy check``'s work grows with the number of rules (issue 9: checks linear).

    .venv/bin/python benchmarks/bench_checks.py [--max-rules 160000]

Generates table-like .fz files of n = 2,500 ... max rules (two inputs of sqrt(n) triangles
each, every pair a rule), then times parse + resolve, compile and :func:`fuzzylang.checks.check`
on each and prints the time per rule relative to the smallest file (a ratio near 1 means linear;
a quadratic check doubles it with every doubling of n).  Timings are of this machine and this
run only.
"""

from __future__ import annotations

import argparse
import math
import time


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
    return {"rules": len(system.rules), "load_s": t1 - t0, "compile_s": t2 - t1,
            "check_s": t3 - t2, "warnings": len(warnings)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--max-rules", type=int, default=40_000)
    args = parser.parse_args()
    sizes, n = [], 2_500
    while n <= args.max_rules:
        sizes.append(n)
        n *= 4
    base = None
    print(f"{'rules':>8} {'load s':>8} {'compile s':>10} {'check s':>8} {'check us/rule':>14} "
          f"{'ratio':>6}")
    for size in sizes:
        r = measure(size)
        per_rule = r["check_s"] / r["rules"]
        base = base or per_rule
        print(f"{r['rules']:>8} {r['load_s']:>8.2f} {r['compile_s']:>10.2f} {r['check_s']:>8.2f} "
              f"{1e6 * per_rule:>14.1f} {per_rule / base:>6.2f}")


if __name__ == "__main__":
    main()
