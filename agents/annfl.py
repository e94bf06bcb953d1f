"""The ANNFL: a zero-order Takagi-Sugeno system from the friction estimate to delta-gains.

A zero-order Sugeno system with constant consequents and weighted-average defuzzification is a
normalized basis-function network (the "adaptive neural network" reading of the paper's ANNFL)::

    d_K(mu) = sum_j w_j(mu) c_j / sum_j w_j(mu)

Its input terms are a hat partition of the known friction bounds: triangles peaked at evenly
spread centres ``m_j`` between their neighbours' peaks, ramps at both ends.  The memberships
sum to one everywhere, so ``d_K`` interpolates the consequents piecewise-linearly and never
leaks a far point's gains into a region the tuner did not design for (gaussian terms do, and
the real-dynamics check showed it: high-friction gains are harmful at low friction).  The
consequents ``c_j`` of every output are fitted by linear least squares to the SQP gain table,
exactly when there is one term per grid point.  The system is built as a
:class:`fuzzylang.model.System` so the tuner writes it with ``fuzzylang.dumps`` and the
controller loads it like any rule file.
"""

from __future__ import annotations

import hashlib
import marshal
import os
import sys
from pathlib import Path

import numpy as np

from fuzzylang import model as fm
from uucv_common import disk_cache
from uucv_common.disk_cache import file_stamp

#: Name of the single input variable (the estimated friction multiplier).
INPUT_NAME = "mu_hat"


def term_centres(bounds: tuple[float, float], n_terms: int) -> np.ndarray:
    """Evenly spread term peaks over ``bounds`` (dimensionless), float[n_terms]."""
    return np.linspace(bounds[0], bounds[1], n_terms)


def hat_memberships(mu: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Memberships float[N, n_terms] of the hat partition peaked at ``centres``.

    Inner terms are triangles between their neighbours' peaks, the outer ones ramps (full
    membership beyond the end peaks); every row sums to 1, so the weighted average needs no
    normalization and interpolates the consequents piecewise-linearly.
    """
    mu = np.clip(np.asarray(mu, float).reshape(-1), centres[0], centres[-1])
    return np.stack([np.interp(mu, centres, np.eye(centres.size)[j])
                     for j in range(centres.size)], axis=-1)


def fit_consequents(grid_mu: np.ndarray, table: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Least-squares consequents float[n_terms, n_out] reproducing ``table[G, n_out]``.

    With one term per grid point the fit is exact (the basis is the identity there).
    """
    phi = hat_memberships(grid_mu, centres)
    coef, *_ = np.linalg.lstsq(phi, np.asarray(table, float), rcond=None)
    return coef


def _input_terms(centres: np.ndarray) -> tuple[fm.Term, ...]:
    """Ramps at both ends, triangles between: the hat partition as fuzzylang terms."""
    c = [round(float(v), 12) for v in centres]
    terms = [fm.Term("m1", "ramp", (c[1], c[0]))]
    terms += [fm.Term(f"m{j + 1}", "triangle", (c[j - 1], c[j], c[j + 1]))
              for j in range(1, len(c) - 1)]
    terms.append(fm.Term(f"m{len(c)}", "ramp", (c[-2], c[-1])))
    return tuple(terms)


def _term_name(j: int) -> str:
    return f"c{j + 1}"


def build_system(
    grid_mu, table, output_names: tuple[str, ...], *, bounds=(0.5, 1.5),
    n_terms: int | None = None, description: str | None = None,
) -> fm.System:
    """The ANNFL rule base fitted to an SQP gain table.

    Args:
        grid_mu: float[G] friction multipliers of the table rows.
        table: float[G, n_out] delta-gains found at each multiplier (units of each gain).
        output_names: names of the ``n_out`` outputs (e.g. ``d_kp_heading``).
        bounds: the known friction bounds (the input's universe).
        n_terms: number of input terms, 2..G (None: one per grid point, an exact fit).
    """
    grid_mu = np.asarray(grid_mu, float)
    n_terms = grid_mu.size if n_terms is None else int(min(max(n_terms, 2), grid_mu.size))
    centres = term_centres(bounds, n_terms)
    coef = fit_consequents(grid_mu, table, centres)
    in_terms = _input_terms(centres)
    mu_var = fm.InputVariable(INPUT_NAME, float(bounds[0]), float(bounds[1]), in_terms,
                              description="estimated friction multiplier", lock_range=True)
    outputs = tuple(_output(name, coef[:, k]) for k, name in enumerate(output_names))
    rules = tuple(
        fm.Rule(fm.Is(INPUT_NAME, f"m{j + 1}"),
                tuple(fm.Is(name, _term_name(j)) for name in output_names))
        for j in range(n_terms)
    )
    block = fm.RuleBlock(rules, name="gains", conjunction=None, disjunction=None,
                         implication=None, activation="general")
    return fm.System("annfl", "sugeno", (mu_var,), outputs, (block,), description=description)


def _output(name: str, values: np.ndarray) -> fm.OutputVariable:
    """A Sugeno output with one constant term per rule and a range that holds them all."""
    values = np.round(np.asarray(values, float), 9)
    lo, hi = float(values.min()), float(values.max())
    pad = max(1.0, 0.1 * (hi - lo))
    terms = tuple(fm.Term(_term_name(j), "constant", (float(v),)) for j, v in enumerate(values))
    return fm.OutputVariable(
        name, float(np.floor(lo - pad)), float(np.ceil(hi + pad)), terms, aggregation=None,
        defuzzifier="weighted_average", default=0.0,
    )


def _membership(term: fm.Term, x: np.ndarray) -> np.ndarray:
    """Membership of the two shapes :func:`build_system` writes (triangle, ramp)."""
    if term.shape == "triangle":
        a, b, c = term.params
        return np.maximum(np.minimum((x - a) / (b - a), (c - x) / (c - b)), 0.0)
    if term.shape == "ramp":
        start, end = term.params
        return np.clip((x - start) / (end - start), 0.0, 1.0)
    raise ValueError(f"ANNFL term {term.name!r}: shape {term.shape!r} is not triangle or ramp")


def evaluate(system: fm.System, mu) -> np.ndarray:
    """Direct evaluation of an ANNFL system built by :func:`build_system`, float[N, n_out].

    The Sugeno weighted average written out for triangle/ramp inputs and constant consequents
    (used by the tuner and as the test oracle for ``fuzzylang.infer``).
    """
    var = system.inputs[0]
    mu = np.clip(np.asarray(mu, float).reshape(-1), var.lo, var.hi)
    w = {t.name: _membership(t, mu) for t in var.terms}
    out = np.zeros((mu.size, len(system.outputs)))
    for k, ov in enumerate(system.outputs):
        consts = {t.name: t.params[0] for t in ov.terms}
        num = np.zeros(mu.size)
        den = np.zeros(mu.size)
        for rule in system.rules:
            for c in rule.consequents:
                if c.variable == ov.name:
                    num += rule.weight * w[rule.antecedent.term] * consts[c.term]
                    den += rule.weight * w[rule.antecedent.term]
        out[:, k] = np.where(den > 0.0, num / np.where(den > 0.0, den, 1.0), ov.default)
    return out


def delta_gain_function(system: fm.System, output_names: tuple[str, ...], *,
                        check_points: int = 257):
    """A vectorized ``mu_hat[N] -> delta_gains[N, n_out]`` through fuzzylang's engine.

    Outputs are returned in ``output_names`` order whatever their order in the file.  The rule
    base is evaluated with ``fuzzylang.infer`` once, at load time, on a grid holding 1001 even
    points and every term breakpoint of the input; at run time the function interpolates that
    table linearly.  For a hat-partition ANNFL (what the tuner writes) this is exact, since
    the system is piecewise linear between breakpoints, and it is 30x faster than running the
    engine for 10,000 vehicles every step.  If ``check_points`` random points show any
    difference above 1e-9 (a hand-edited file with curved terms), every call runs
    ``fuzzylang.infer`` instead.
    """
    import fuzzylang

    engine = fuzzylang.compile(system)
    names = tuple(engine.output_names)
    order = [names.index(n) for n in output_names]
    col = list(engine.input_names).index(INPUT_NAME)
    n_in = len(engine.input_names)
    var = system.inputs[[v.name for v in system.inputs].index(INPUT_NAME)]

    def direct(mu_hat: np.ndarray) -> np.ndarray:
        x = np.zeros((mu_hat.shape[0], n_in))
        x[:, col] = mu_hat
        return np.asarray(fuzzylang.infer(engine, x))[:, order]

    n_cells = 1000
    knots = np.linspace(var.lo, var.hi, n_cells + 1)
    tabulated = _tabulated(direct(knots), var.lo, var.hi)
    probe = np.random.default_rng(0).uniform(var.lo, var.hi, check_points)
    exact = direct(probe)
    if np.all(np.abs(tabulated(probe) - exact) <= 1e-9 * (1.0 + np.abs(exact))):
        return tabulated
    return direct


def _tabulated(table: np.ndarray, lo: float, hi: float):
    """``mu_hat[N] -> delta_gains[N, n_out]``, linear between the rows of ``table`` (the
    system at ``len(table)`` even knots from ``lo`` to ``hi``); its ``table``, ``lo``,
    ``hi`` and ``scale`` are what a compiled controller (agents.controller_numba) needs to
    read the same table."""
    n_cells = table.shape[0] - 1
    scale = n_cells / (hi - lo)
    upper = np.ascontiguousarray(table[1:])  # upper[c] == table[c + 1]

    def tabulated(mu_hat: np.ndarray) -> np.ndarray:
        pos = (np.clip(mu_hat, lo, hi) - lo) * scale
        cell = np.minimum(pos.astype(np.intp), n_cells - 1)
        w = (pos - cell)[:, None]
        # np.take: the same rows as table[cell] without fancy indexing's overhead.
        return np.take(table, cell, axis=0) * (1.0 - w) + np.take(upper, cell, axis=0) * w

    tabulated.table, tabulated.lo, tabulated.hi, tabulated.scale = table, lo, hi, scale
    return tabulated


def load_delta_gains(path, output_names: tuple[str, ...], *, error=ValueError):
    """Load an ANNFL rule file and return its delta-gain function (see
    :func:`delta_gain_function`); ``error`` is raised, naming the file, for a missing input or
    output.  fuzzylang's own errors (``fuzzylang.FuzzyError``: syntax, unknown names) pass
    through.  A file tabulated before comes from the on-disk cache (its table's bytes,
    :func:`cached_table`): an agent's start neither loads nor runs the rule base then."""
    import fuzzylang

    key = table_key(path, output_names)
    cached = cached_table(key) if key is not None else None
    if cached is not None:
        return cached
    system = fuzzylang.load(str(path))
    if INPUT_NAME not in system.input_names:
        raise error(f"{path}: input {INPUT_NAME!r}: missing")
    missing = [n for n in output_names if n not in system.output_names]
    if missing:
        raise error(f"{path}: output {missing[0]!r}: missing")
    function = delta_gain_function(system, output_names)
    if key is not None and hasattr(function, "table"):
        table = np.ascontiguousarray(function.table, dtype="<f8")
        disk_cache.put(TABLE_KIND, key, marshal.dumps(
            (float(function.lo), float(function.hi), table.shape, table.tobytes())))
    return function


#: The kind of the ANNFL tables' entries in :mod:`uucv_common.disk_cache`.
TABLE_KIND = "annfl"


def table_key(path, output_names: tuple[str, ...]) -> str | None:
    """Hex digest naming the table of rule file ``path`` for ``output_names``: the file's
    bytes, the versions of Python and numpy, and the name, size and modification time of
    this module and of fuzzylang's files (an edited engine makes another table); None when
    the caches are off or the file cannot be read (its error then comes from loading it)."""
    import fuzzylang

    if disk_cache.cache_dir() is None:
        return None
    try:
        data = Path(path).read_bytes()
    except OSError:
        return None
    engine = Path(fuzzylang.__file__).parent
    try:
        sources = sorted(e.path for e in os.scandir(engine) if e.name.endswith((".py", ".lark")))
    except OSError:
        return None
    stamp = "\n".join([sys.version.split()[0], np.__version__, file_stamp(__file__),
                       ",".join(output_names), *map(file_stamp, sources)])
    h = hashlib.sha256(stamp.encode("utf-8", "surrogatepass"))
    h.update(b"\n")
    h.update(data)
    return h.hexdigest()


def cached_table(key: str):
    """The tabulated delta-gain function stored for ``key``, or None."""
    payload = disk_cache.get(TABLE_KIND, key)
    if payload is None:
        return None
    try:
        lo, hi, shape, raw = marshal.loads(payload)
        table = np.frombuffer(raw, dtype="<f8").reshape(shape).astype(float)
    except (EOFError, ValueError, TypeError):  # a bad entry only costs a load
        return None
    return _tabulated(table, lo, hi)
