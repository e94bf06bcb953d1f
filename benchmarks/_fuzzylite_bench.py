"""The pyfuzzylite side of the fuzzy benchmark and reference tests (run by .venv-ref/bin/python).

pyfuzzylite is GPL and pins numpy < 2, so uucv never imports it: this script runs in the
reference environment, in a subprocess, and talks through files.

    python _fuzzylite_bench.py eval  ENGINE.fll INPUTS.npy OUTPUTS.npy [--rows-per-call R]
    python _fuzzylite_bench.py bench ENGINE.fll INPUTS.npy [--single K] [--batches 10,100]

``eval`` writes fuzzylite's outputs for every input row (vectorized calls of R rows).
``bench`` prints one JSON object: ``single_s`` (seconds per single-point call, rows varied per
call) and ``batch_s`` {batch size: seconds per call of that many rows}.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import fuzzylite as fl
import numpy as np


def load(path: str) -> fl.Engine:
    return fl.FllImporter().from_file(path)


def evaluate(engine: fl.Engine, x: np.ndarray) -> np.ndarray:
    """Outputs float[N, n_out] for inputs x[N, n_in] in one vectorized call."""
    engine.input_values = x
    engine.process()
    return np.asarray(engine.output_values, dtype=float).reshape(len(x), -1)


def evaluate_one(engine: fl.Engine, row: np.ndarray) -> list[float]:
    for variable, value in zip(engine.input_variables, row, strict=True):
        variable.value = float(value)
    engine.process()
    return [float(np.asarray(v.value).reshape(-1)[-1]) for v in engine.output_variables]


def bench(engine: fl.Engine, x: np.ndarray, single: int, batches: list[int]) -> dict:
    evaluate_one(engine, x[0])
    start = time.perf_counter()
    for row in x[:single]:
        evaluate_one(engine, row)
    single_s = (time.perf_counter() - start) / max(1, min(single, len(x)))
    batch_s = {}
    for size in batches:
        rows = x[:size]
        best = float("inf")
        for _ in range(3):
            start = time.perf_counter()
            evaluate(engine, rows)
            best = min(best, time.perf_counter() - start)
        batch_s[str(size)] = best
    return {"single_s": single_s, "batch_s": batch_s}


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="mode", required=True)
    ev = sub.add_parser("eval")
    ev.add_argument("engine")
    ev.add_argument("inputs")
    ev.add_argument("outputs")
    ev.add_argument("--rows-per-call", type=int, default=256)
    be = sub.add_parser("bench")
    be.add_argument("engine")
    be.add_argument("inputs")
    be.add_argument("--single", type=int, default=200)
    be.add_argument("--batches", default="10,100,1000")
    args = parser.parse_args(argv)
    engine = load(args.engine)
    x = np.load(args.inputs)
    if args.mode == "eval":
        step = max(1, args.rows_per_call)
        y = np.concatenate([evaluate(engine, x[i : i + step]) for i in range(0, len(x), step)])
        np.save(args.outputs, y)
    else:
        sizes = [int(s) for s in args.batches.split(",") if s]
        print(json.dumps(bench(engine, x, args.single, sizes)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
