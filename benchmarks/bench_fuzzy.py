"""Benchmark: the paper's 45-rule heading system in uucv and in other fuzzy engines, one run.

    .venv/bin/python benchmarks/bench_fuzzy.py [--quick]

Runs single-threaded (BLAS/OpenMP thread counts set to 1 before numpy loads; ``--pin`` also
pins the process to one CPU, which on a shared machine mostly adds contention).  Engines, all
on the same inputs, varied per call:

- uucv: ``fuzzylang.infer`` at several batch sizes and ``fuzzylang.infer_one`` (exact mode),
  and the same engine on fuzzylite's 1,000-division grid (what the closed form saves);
- naive numpy: a straightforward vectorized implementation sampling the output on a
  2,000-point grid (the baseline of the ratio columns);
- pyfuzzylite 8 (``.venv-ref``, in a subprocess: benchmarks/_fuzzylite_bench.py), single calls
  and its vectorized batch API, at its default 1,000 divisions;
- scikit-fuzzy ``ControlSystemSimulation`` (2,001-point output universe) and simpful
  (its default 1,000 subdivisions), single calls only, few samples (they are slow).

Accuracy is the max |difference| from a 10^5-division midpoint-rule reference (uucv's grid
path at resolution 100,000, itself checked against fuzzylite in tests/fuzzylang/test_engine.py).
Timings are the best of a few repeats; ratios are against the naive baseline of the same run.

``--against REV`` instead compares uucv's own numbers with those of another revision of this
repository (``git archive REV``), both measured in the same run, alternating, in fresh
interpreters: batched throughput, single-point latency, and the share of rows where the
batched result differs from ``infer_one`` in any bit (``--clock cpu``: thread CPU time).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import fuzzylang  # noqa: E402
from fuzzylang import engine, fll  # noqa: E402
from fuzzylang import model as M  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "missions/rules/formation_heading.fz"
REF_PYTHON = Path(os.environ.get("UUCV_FUZZYLITE_PYTHON", ROOT / ".venv-ref/bin/python"))
NAIVE_POINTS = 2000


def inputs(system: M.System, n: int, seed: int = 1) -> np.ndarray:
    """Uniform random points over the input universes (a new one for every call)."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(v.lo, v.hi, n) for v in system.inputs])


def best_time(fn, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def single_latency(call, x: np.ndarray, repeats: int = 3) -> float:
    """Seconds per single-point call, averaged over the rows of x, best of ``repeats``."""
    rows = [row for row in x]

    def loop():
        for row in rows:
            call(row)

    return best_time(loop, repeats) / len(rows)


# --- the naive baseline -------------------------------------------------------------------------


def _trapezoids(var) -> np.ndarray:
    """float[4, K]: every triangle/trapezoid term of ``var`` as trapezoid corners."""
    return np.array([t.params if t.shape == "trapezoid" else
                     (t.params[0], t.params[1], t.params[1], t.params[2]) for t in var.terms]).T


def _naive_membership(corners, x):
    """All terms of one input at once, float[N, K] (plain formula, shoulders handled)."""
    a, b, c, d = corners
    x = x[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        rising = np.where(b > a, (x - a) / (b - a), (x >= a) * 1.0)
        falling = np.where(d > c, (d - x) / (d - c), (x <= d) * 1.0)
    return np.clip(np.minimum(rising, falling), 0.0, 1.0)


class Naive:
    """Straightforward numpy Mamdani (min/max/centroid) on a 2,000-point output grid."""

    def __init__(self, system: M.System):
        self.system = system
        out = system.outputs[0]
        self.grid = out.lo + (np.arange(NAIVE_POINTS) + 0.5) * (out.hi - out.lo) / NAIVE_POINTS
        means, sigmas = np.array([t.params for t in out.terms]).T
        self.g = np.exp(-((self.grid - means[:, None]) ** 2) / (2 * sigmas[:, None] ** 2))
        self.corners = [_trapezoids(v) for v in system.inputs]
        names = [[t.name for t in v.terms] for v in system.inputs]
        out_names = [t.name for t in out.terms]
        self.idx = np.array([[names[i].index(p.term) for i, p in
                              enumerate((r.antecedent.left, r.antecedent.right))]
                             for r in system.rules])
        cons = [out_names.index(r.consequents[0].term) for r in system.rules]
        self.onehot = np.eye(len(out_names))[cons]  # [R, K]: rule r concludes term k

    def __call__(self, x: np.ndarray) -> np.ndarray:
        mu0 = _naive_membership(self.corners[0], x[:, 0])
        mu1 = _naive_membership(self.corners[1], x[:, 1])
        fire = np.minimum(mu0[:, self.idx[:, 0]], mu1[:, self.idx[:, 1]])  # [N, R]
        w = (fire[:, :, None] * self.onehot).max(axis=1)  # [N, K]: max over each term's rules
        agg = np.zeros((len(x), len(self.grid)))  # [N, P]
        for k, g in enumerate(self.g):
            np.maximum(agg, np.minimum(w[:, k, None], g), out=agg)
        return (agg @ self.grid / agg.sum(axis=1))[:, None]


# --- the other libraries ------------------------------------------------------------------------


def fuzzylite_run(system, x_single, x_batch, x_acc, batches, tmp: Path) -> dict:
    if not REF_PYTHON.exists():
        return {"error": f"{REF_PYTHON} missing"}
    fll_path = tmp / "heading.fll"
    fll_path.write_text(fll.dumps(system))
    script = str(ROOT / "benchmarks/_fuzzylite_bench.py")
    np.save(tmp / "xs.npy", np.vstack([x_single, x_batch]))
    np.save(tmp / "xa.npy", x_acc)
    out = subprocess.run([str(REF_PYTHON), script, "bench", str(fll_path), str(tmp / "xs.npy"),
                          "--single", str(len(x_single)), "--batches",
                          ",".join(map(str, batches))],
                         check=True, capture_output=True, text=True, timeout=600)
    result = json.loads(out.stdout)
    subprocess.run([str(REF_PYTHON), script, "eval", str(fll_path), str(tmp / "xa.npy"),
                    str(tmp / "ya.npy")], check=True, timeout=600)
    result["y_acc"] = np.load(tmp / "ya.npy")
    return result


def skfuzzy_sim(system: M.System):
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    def universe(v, n):
        return np.linspace(v.lo, v.hi, n)

    shapes = {"triangle": fuzz.trimf, "trapezoid": fuzz.trapmf,
              "gaussian": lambda u, p: fuzz.gaussmf(u, p[0], p[1])}
    ants = {}
    for v in system.inputs:
        a = ctrl.Antecedent(universe(v, int(round((v.hi - v.lo) / 0.01)) + 1), v.name)
        for t in v.terms:
            a[t.name] = shapes[t.shape](a.universe, list(t.params))
        ants[v.name] = a
    o = system.outputs[0]
    con = ctrl.Consequent(universe(o, 2001), o.name, defuzzify_method="centroid")
    for t in o.terms:
        con[t.name] = shapes[t.shape](con.universe, list(t.params))
    rules = [ctrl.Rule(ants[r.antecedent.left.variable][r.antecedent.left.term]
                       & ants[r.antecedent.right.variable][r.antecedent.right.term],
                       con[r.consequents[0].term]) for r in system.rules]
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))
    names = [v.name for v in system.inputs]

    def call(row):
        for name, value in zip(names, row, strict=True):
            sim.input[name] = float(value)
        sim.compute()
        return sim.output[o.name]

    return call


def simpful_sim(system: M.System):
    import simpful as sf

    fs = sf.FuzzySystem(show_banner=False, verbose=False)
    mf = {"triangle": sf.Triangular_MF, "trapezoid": sf.Trapezoidal_MF,
          "gaussian": sf.Gaussian_MF}
    for v in system.inputs + system.outputs:
        sets = [sf.FuzzySet(function=mf[t.shape](*t.params), term=t.name) for t in v.terms]
        fs.add_linguistic_variable(v.name, sf.LinguisticVariable(sets, universe_of_discourse=[
            v.lo, v.hi]))
    fs.add_rules([
        f"IF ({r.antecedent.left.variable} IS {r.antecedent.left.term}) AND "
        f"({r.antecedent.right.variable} IS {r.antecedent.right.term}) THEN "
        f"({r.consequents[0].variable} IS {r.consequents[0].term})" for r in system.rules
    ], verbose=False)
    names, out = [v.name for v in system.inputs], system.outputs[0].name

    def call(row):
        for name, value in zip(names, row, strict=True):
            fs.set_variable(name, float(value), verbose=False)
        return fs.Mamdani_inference([out], ignore_warnings=True)[out]

    return call


# --- against another revision ------------------------------------------------------------------

_AGAINST_CHILD = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])  # this tree's packages, not the installed ones
import numpy as np
import fuzzylang
from fuzzylang import engine

compiled = engine.compile(fuzzylang.load(sys.argv[2]))
rng = np.random.default_rng(3)
x = np.column_stack([rng.uniform(v.lo, v.hi, 10_000) for v in compiled.system.inputs])


clock = time.thread_time if sys.argv[3] == "cpu" else time.perf_counter


def best(fn, repeats):
    times = []
    for _ in range(repeats):
        start = clock()
        fn()
        times.append(clock() - start)
    return min(times)


rows = list(x[:2000])
batch = engine.infer(compiled, x)
one = np.array([engine.infer_one(compiled, row) for row in rows])
differ = np.mean((batch[:2000].view(np.int64) != one.view(np.int64)).any(axis=1))
print(json.dumps({
    "module": fuzzylang.__file__,
    "batch": {n: n / best(lambda n=n: engine.infer(compiled, x[:n]), 20)
              for n in (100, 1000, 10_000)},
    "single_us": best(lambda: [engine.infer_one(compiled, r) for r in rows], 3) / 2000 * 1e6,
    "differ": float(differ),
}))
"""


def against(rev: str, rounds: int, clock: str) -> int:
    """Print uucv's numbers at ``rev`` and in the working tree, measured alternately
    (``clock``: "wall" or "cpu", the thread's CPU time, less disturbed on a shared machine)."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True,
                             check=True).stdout
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        trees = {rev: tmp, "working tree": str(ROOT)}
        runs: dict[str, list[dict]] = {name: [] for name in trees}
        for _ in range(rounds):
            for name, tree in trees.items():
                out = subprocess.run([sys.executable, "-c", _AGAINST_CHILD, tree, str(RULES),
                                      clock],
                                     check=True, capture_output=True, text=True, timeout=600)
                runs[name].append(json.loads(out.stdout))
    sizes = list(runs[rev][0]["batch"])
    print("| uucv | " + " | ".join(f"batch {int(n):,} (inferences/s)" for n in sizes)
          + " | single call (us) | rows where infer != infer_one |")
    print("|---|" + "---:|" * (len(sizes) + 2))
    best = {}
    for name, results in runs.items():
        tp = {n: max(r["batch"][n] for r in results) for n in sizes}
        single = min(r["single_us"] for r in results)
        best[name] = (tp, single)
        print(f"| {name} | " + " | ".join(f"{tp[n]:,.0f}" for n in sizes)
              + f" | {single:.1f} | {100 * results[0]['differ']:.1f} % |")
    (tp0, s0), (tp1, s1) = best[rev], best["working tree"]
    print(f"| ratio working tree / {rev} | " + " | ".join(f"{tp1[n] / tp0[n]:.2f}x"
                                                        for n in sizes)
          + f" | {s1 / s0:.2f}x | |")
    return 0


# --- the run ------------------------------------------------------------------------------------


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer samples (about 20 s)")
    parser.add_argument("--pin", action="store_true", help="pin the run to one CPU")
    parser.add_argument("--against", metavar="REV", help="compare uucv with git revision REV")
    parser.add_argument("--rounds", type=int, default=3, help="alternations for --against")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="--against: wall time or the thread's CPU time")
    args = parser.parse_args(argv)
    if args.pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"load average before the run: {os.getloadavg()[0]:.2f}", file=sys.stderr)
    if args.against:
        return against(args.against, args.rounds, args.clock)
    q = args.quick
    system = fuzzylang.load(RULES)
    compiled = engine.compile(system)
    reference = engine.compile(system, resolution=100_000)
    x_acc = inputs(system, 60 if q else 200, seed=2)
    y_ref = engine.infer(reference, x_acc)[:, 0]
    rows, acc = {}, {}

    def err(y, n=None):
        n = len(y) if n is None else n
        return float(np.nanmax(np.abs(np.asarray(y, dtype=float).reshape(-1) - y_ref[:n])))

    sizes = [1, 10, 100, 1000, 10_000] + ([] if q else [100_000])
    x_big = inputs(system, max(sizes), seed=3)
    x_one = inputs(system, 1000 if q else 5000, seed=4)
    naive = Naive(system)
    batch_tp = {"uucv": {}, "naive numpy (2,000 pts)": {}}
    for n in sizes:
        reps = 3 if n >= 10_000 else 5
        batch_tp["uucv"][n] = n / best_time(lambda n=n: engine.infer(compiled, x_big[:n]), reps)
        if n <= 10_000:
            batch_tp["naive numpy (2,000 pts)"][n] = n / best_time(
                lambda n=n: naive(x_big[:n]), reps if n < 10_000 else 1)
    rows["uucv"] = single_latency(lambda r: engine.infer_one(compiled, r), x_one)
    acc["uucv"] = err(engine.infer(compiled, x_acc)[:, 0])
    grid_name = "uucv, fuzzylite's grid (1,000 divisions)"  # the algorithm's share of the gain
    grid = engine.compile(system, resolution=1000)
    batch_tp[grid_name] = {n: n / best_time(lambda n=n: engine.infer(grid, x_big[:n]), 3)
                           for n in (1000, 10_000)}
    rows[grid_name] = single_latency(lambda r: engine.infer_one(grid, r), x_one[:200])
    acc[grid_name] = err(engine.infer(grid, x_acc)[:, 0])
    rows["naive numpy (2,000 pts)"] = single_latency(lambda r: naive(r[None, :]), x_one[:1000])
    acc["naive numpy (2,000 pts)"] = err(naive(x_acc)[:, 0])

    fl_batches = [10, 100, 1000]
    with tempfile.TemporaryDirectory() as tmp:
        fl = fuzzylite_run(system, x_one[: 50 if q else 200], x_big[:1000], x_acc, fl_batches,
                           Path(tmp))
    if "error" not in fl:
        rows["pyfuzzylite 8.0.6"] = fl["single_s"]
        batch_tp["pyfuzzylite 8.0.6"] = {int(k): int(k) / v for k, v in fl["batch_s"].items()}
        acc["pyfuzzylite 8.0.6"] = err(fl["y_acc"][:, 0])
    for name, make, n_calls in (("scikit-fuzzy 0.5", skfuzzy_sim, 10 if q else 40),
                                ("simpful", simpful_sim, 3 if q else 8)):
        try:
            call = make(system)
        except ImportError as exc:
            print(f"{name}: not available ({exc})", file=sys.stderr)
            continue
        rows[name] = single_latency(call, x_acc[:n_calls], repeats=1)
        acc[name] = err([call(r) for r in x_acc[:n_calls]], n_calls)
        batch_tp[name] = {1: 1.0 / rows[name]}
    print_table(rows, batch_tp, acc, sizes)
    return 0


def print_table(single, batch_tp, acc, sizes) -> None:
    base = "naive numpy (2,000 pts)"
    base_single, base_tp = single[base], max(batch_tp[base].values())
    print("| engine | single call (us) | best batch (inferences/s) | at batch | "
          "max abs diff vs 1e5-division reference | single vs naive | batch vs naive |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name in single:
        tp = batch_tp.get(name, {})
        best_n = max(tp, key=tp.get) if tp else 1
        best = tp.get(best_n, 1.0 / single[name])
        print(f"| {name} | {single[name] * 1e6:,.1f} | {best:,.0f} | {best_n:,} | "
              f"{acc[name]:.1e} | {base_single / single[name]:.2f}x | {best / base_tp:.2f}x |")
    print()
    print("uucv throughput by batch size (inferences/s): " + ", ".join(
        f"{n:,}: {batch_tp['uucv'][n]:,.0f}" for n in sizes))
    print("naive numpy by batch size (inferences/s): " + ", ".join(
        f"{n:,}: {v:,.0f}" for n, v in batch_tp[base].items()))


if __name__ == "__main__":
    sys.exit(main())
