"""Evaluate FLL engines with pyfuzzylite (the GPL reference engine) and print JSON.

Run ONLY by the reference interpreter (``.venv-ref/bin/python``, pyfuzzylite 8 on numpy 1.26),
never imported by uucv.  Protocol, one call for many engines:

    stdin:  {"jobs": [{"fll": "<FLL text>", "inputs": [[x11, x12, ...], ...]}, ...]}
            or {"examples": true} to ask where pyfuzzylite's example engines are
    stdout: {"results": [{"outputs": [[y11, ...], ...], "names": [...]} |
                         {"error": "<message>"}, ...]}
            or {"examples": "<directory>"}

Each job's rows are evaluated as one batch, in row order, so ``lock-previous`` carries the last
valid output from one row to the next, as in fuzzylite's FLD tables.  NaN travels as JSON's
non-standard ``NaN``, which Python's json module reads and writes.
"""

from __future__ import annotations

import json
import os
import sys


def _outputs(engine, n: int):
    import numpy as np

    return np.column_stack([np.atleast_1d(v.value) * np.ones(n) for v in engine.output_variables])


def evaluate(fll: str, inputs: list[list[float]]) -> dict:
    """Outputs of one engine for input rows (row-major, declaration order).

    General activation is evaluated as one vectorized batch; fuzzylite's other activation
    methods accept only one point at a time, so those engines are evaluated row by row
    (``lock-previous`` carries over between rows either way).
    """
    import fuzzylite as fl
    import numpy as np

    engine = fl.FllImporter().from_string(fll)
    x = np.asarray(inputs, dtype=float).reshape(len(inputs), len(engine.input_variables))
    general = all(isinstance(b.activation, fl.General) for b in engine.rule_blocks)
    if general:
        engine.input_values = x
        engine.process()
        y = _outputs(engine, len(x))
    else:
        rows = []
        for row in x:
            for variable, value in zip(engine.input_variables, row, strict=True):
                variable.value = float(value)
            engine.process()
            rows.append(_outputs(engine, 1)[0])
        y = np.array(rows).reshape(len(x), len(engine.output_variables))
    return {"outputs": y.tolist(), "names": [v.name for v in engine.output_variables]}


def main() -> int:
    request = json.load(sys.stdin)
    if request.get("examples"):
        import fuzzylite

        json.dump({"examples": os.path.join(os.path.dirname(fuzzylite.__file__), "examples")},
                  sys.stdout)
        return 0
    results = []
    for job in request["jobs"]:
        try:
            results.append(evaluate(job["fll"], job["inputs"]))
        except Exception as exc:  # report per job; the caller decides
            results.append({"error": f"{type(exc).__name__}: {exc}"})
    json.dump({"results": results}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
