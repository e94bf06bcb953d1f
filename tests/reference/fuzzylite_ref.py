"""Test-side helper for the pyfuzzylite reference engine (reached only through a subprocess).

pyfuzzylite 8 is GPL and pins numpy < 2, so it lives in its own interpreter (``.venv-ref``),
named by the environment variable ``UUCV_FUZZYLITE_PYTHON`` (default: ``.venv-ref/bin/python``
under the repository root).  :func:`evaluate` sends many engines in one call to
``fuzzylite_eval.py`` and returns their outputs as numpy arrays; :func:`examples_dir` finds the
example engines (``.fll`` + ``.fld``) inside the reference environment's site-packages.
"""

from __future__ import annotations

import functools
import json
import os
import subprocess
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[2]
EVAL_SCRIPT = Path(__file__).resolve().with_name("fuzzylite_eval.py")
ENV_VAR = "UUCV_FUZZYLITE_PYTHON"


class ReferenceUnavailable(RuntimeError):
    """The reference interpreter is missing or cannot import fuzzylite."""


def reference_python() -> Path:
    """The interpreter that has pyfuzzylite (``$UUCV_FUZZYLITE_PYTHON`` or ``.venv-ref``)."""
    configured = os.environ.get(ENV_VAR)
    path = Path(configured) if configured else REPO_ROOT / ".venv-ref" / "bin" / "python"
    return path if path.is_absolute() else REPO_ROOT / path


def _run(request: dict, timeout: float = 600.0) -> dict:
    python = reference_python()
    if not python.exists():
        raise ReferenceUnavailable(
            f"pyfuzzylite reference interpreter not found at {python} "
            f"(set {ENV_VAR} or run scripts/test.sh to create .venv-ref)")
    done = subprocess.run([str(python), str(EVAL_SCRIPT)], input=json.dumps(request),
                          capture_output=True, text=True, timeout=timeout, check=False)
    if done.returncode != 0:
        tail = done.stderr.strip().splitlines()[-1:] or ["no output"]
        raise ReferenceUnavailable(f"reference interpreter {python} failed: {tail[0]}")
    return json.loads(done.stdout)


@functools.cache
def examples_dir() -> Path:
    """pyfuzzylite's ``fuzzylite/examples`` folder in the reference environment."""
    return Path(_run({"examples": True})["examples"])


def check_available() -> str | None:
    """None when the reference engine works, else the reason it does not."""
    try:
        examples_dir()
    except (ReferenceUnavailable, OSError, subprocess.TimeoutExpired) as exc:
        return str(exc)
    return None


def evaluate(jobs: list[tuple[str, np.ndarray]]) -> list[np.ndarray | str]:
    """Evaluate ``(fll_text, inputs[N, n_in])`` jobs in one subprocess call.

    Returns, per job, float[N, n_out] outputs, or the reference engine's error message.
    """
    request = {"jobs": [{"fll": text, "inputs": np.asarray(x, float).tolist()}
                        for text, x in jobs]}
    results = _run(request)["results"]
    return [r["error"] if "error" in r else np.asarray(r["outputs"], dtype=float)
            for r in results]


def read_fld(path: Path) -> tuple[list[str], np.ndarray]:
    """A fuzzylite FLD table: header of variable names, then rows of numbers (``nan`` allowed)."""
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    names = lines[0].split()
    rows = np.array([[float(v) for v in ln.split()] for ln in lines[1:]], dtype=float)
    return names, rows.reshape(len(lines) - 1, len(names))
