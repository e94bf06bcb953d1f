"""Static and sampled checks of a fuzzy system, the warnings of ``uucv fuzzy check``.

* :func:`unused_terms`: terms no rule mentions (and variables no rule mentions);
* :func:`duplicate_rules`: rules with the same antecedent (up to the order of ``and``/``or``
  operands) and the same conclusion for a variable, and contradicting ones that conclude
  different terms of the same output variable;
* :func:`uncovered_regions`: points of a grid over the input space where no rule fires for an
  output.  It runs the compiled engine on the grid over :func:`firing_system`, whose outputs
  are the sums of their activation degrees, NaN where no rule gives them any;
* :func:`nonfinite_outputs`: grid points where rules fire but the output is NaN or infinite
  (a term or a range that overflows: ``spike(0.5, 1e-300)``, a range of +-1e308).

:func:`check` runs them all.  Every function is pure: a System in, a list of warnings out.
The cost is linear in the number of rules: the grid shrinks when the rules would make
``points x rules`` exceed :data:`GRID_WORK` (never below :data:`MIN_GRID_POINTS`; the
warning says the grid's size), and the engine is fed rows in blocks of at most
:data:`BLOCK_WORK` / rules, so memory does not grow with ``points x rules`` either.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace

import numpy as np

from fuzzylang import model as m

#: Default number of grid points over the whole input space for :func:`uncovered_regions`.
GRID_POINTS = 20_000
#: Most rule evaluations (grid points x rules) a sampled check may do.
GRID_WORK = 20_000_000
#: Fewest grid points a sampled check uses, however many rules there are.
MIN_GRID_POINTS = 400
#: Most (rows x rules) handed to the engine at once (its activations are rows x rules floats,
#: 128 MB at this bound; fewer, larger blocks save the engine's per-rule overhead per call).
BLOCK_WORK = 16_000_000


@dataclass(frozen=True)
class CheckWarning:
    """One finding: a short ``kind`` tag, a one-line message and where it points."""

    kind: str
    message: str
    pos: m.Pos | None = None

    def format(self, source: str | None) -> str:
        """``file:line:column: warning: message`` (the position only when known)."""
        where = source or "<system>"
        if self.pos is not None:
            where += f":{self.pos.line}:{self.pos.column}"
        return f"{where}: warning: {self.message}"


# --------------------------------------------------------------------------- unused terms


def _propositions(expr: m.Expr):
    if isinstance(expr, m.Is):
        yield expr
    else:
        yield from _propositions(expr.left)
        yield from _propositions(expr.right)


def _used(system: m.System) -> set[tuple[str, str]]:
    used: set[tuple[str, str]] = set()
    for rule in system.rules:
        for p in itertools.chain(_propositions(rule.antecedent), rule.consequents):
            used.add((p.variable, p.term))
            used.add((p.variable, ""))
    return used


def unused_terms(system: m.System) -> list[CheckWarning]:
    """Variables and terms that no rule mentions."""
    used, out = _used(system), []
    for kind, variables in (("input", system.inputs), ("output", system.outputs)):
        for v in variables:
            if (v.name, "") not in used:
                out.append(CheckWarning("unused-variable",
                                        f"{kind} variable '{v.name}' is used by no rule", v.pos))
                continue
            for t in v.terms:
                if (v.name, t.name) not in used:
                    out.append(CheckWarning(
                        "unused-term", f"term '{t.name}' of {kind} '{v.name}' is used by no rule",
                        t.pos or v.pos))
    return out


# --------------------------------------------------------------------------- duplicates


def canonical(expr: m.Expr):
    """A hashable form of an antecedent that ignores positions and operand order."""
    if isinstance(expr, m.Is):
        return ("is", expr.variable, expr.hedges, expr.term)
    operands: list = []

    def flatten(e: m.Expr) -> None:
        if isinstance(e, m.Connective) and e.op == expr.op:
            flatten(e.left)
            flatten(e.right)
        else:
            operands.append(canonical(e))

    flatten(expr)
    return (expr.op, tuple(sorted(operands, key=repr)))


def _line(rule: m.Rule) -> str:
    return f"line {rule.pos.line}" if rule.pos else "an earlier rule"


def duplicate_rules(system: m.System) -> list[CheckWarning]:
    """Rules repeating an earlier rule's antecedent for the same output variable."""
    seen: dict[tuple, tuple[m.Rule, m.Is]] = {}
    out = []
    for rule in system.rules:
        key_base = canonical(rule.antecedent)
        for c in rule.consequents:
            key = (key_base, c.variable)
            if key not in seen:
                seen[key] = (rule, c)
                continue
            first, fc = seen[key]
            if (fc.term, fc.hedges) == (c.term, c.hedges):
                out.append(CheckWarning(
                    "duplicate-rule", f"rule repeats {_line(first)} ('{c.variable} is "
                    f"{c.term}' under the same conditions)", rule.pos))
            else:
                out.append(CheckWarning(
                    "contradicting-rules", f"rule contradicts {_line(first)}: same conditions, "
                    f"'{c.variable}' is '{c.term}' here but '{fc.term}' there", rule.pos))
    return out


# --------------------------------------------------------------------------- coverage


def input_grid(system: m.System, points: int = GRID_POINTS) -> tuple[np.ndarray, list[np.ndarray]]:
    """A regular grid over the input universes: (x[N, n_in], per-input axes).

    About ``points`` points in all, at least 2 and at most 201 per input, range edges included.
    """
    n_in = len(system.inputs)
    per = int(min(201, max(2, math.floor(points ** (1.0 / max(n_in, 1))))))
    axes = [np.linspace(v.lo, v.hi, per) for v in system.inputs]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in mesh], axis=1), axes


def firing_system(system: m.System) -> m.System:
    """The system with every output turned into the sum of its rules' activation degrees.

    Each output term becomes ``constant(1)`` under ``weighted_sum`` with no default, so the
    engine returns the sum of the (grouped) activation degrees, and NaN exactly where no rule
    gives the output any activation: defaults, lock-range, formulas (``sin(x)/x`` at 0) and
    defuzzifiers can neither hide nor fake an uncovered point.
    """
    outputs = tuple(replace(v, terms=tuple(m.Term(t.name, "constant", (1.0,)) for t in v.terms),
                            aggregation=None, defuzzifier="weighted_sum", resolution=None,
                            default=math.nan, lock_previous=False, lock_range=False)
                    for v in system.outputs)
    return replace(system, kind="sugeno", outputs=outputs)


def _region(x: np.ndarray, dead: np.ndarray, names: tuple[str, ...]) -> str:
    """Where the dead points are: intervals for one input, else their bounding box."""
    if len(names) == 1:
        idx = np.flatnonzero(dead)
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        parts = [f"[{x[r[0], 0]:.4g}, {x[r[-1], 0]:.4g}]" for r in runs[:3]]
        more = f" and {len(runs) - 3} more" if len(runs) > 3 else ""
        return f"{names[0]} in {' and '.join(parts)}{more}"
    lo, hi = x[dead].min(axis=0), x[dead].max(axis=0)
    box = ", ".join(f"{n} in [{a:.4g}, {b:.4g}]" for n, a, b in zip(names, lo, hi, strict=True))
    return f"within {box}"


def grid_points(system: m.System, points: int = GRID_POINTS) -> int:
    """Points of the sampled checks' grid: ``points``, fewer when there are many rules."""
    n_rules = max(1, len(system.rules))
    return int(max(MIN_GRID_POINTS, min(points, GRID_WORK // n_rules)))


def infer_in_blocks(system: m.System, x: np.ndarray, engine=None) -> np.ndarray:
    """``fuzzylang.infer`` of ``system`` (or its compiled ``engine``) on the rows of x, a
    bounded number of rows at a time."""
    import fuzzylang  # the engine, imported late: fuzzylang/__init__ imports this package

    engine = fuzzylang.compile(system) if engine is None else engine
    rows = max(16, BLOCK_WORK // max(1, len(system.rules)))
    return np.concatenate([fuzzylang.infer(engine, x[i:i + rows])
                           for i in range(0, len(x), rows)]) if len(x) else np.empty((0, 0))


def _example(system: m.System, x: np.ndarray, mask: np.ndarray) -> str:
    return ", ".join(f"{n}={val:.4g}" for n, val in
                     zip(system.input_names, x[np.argmax(mask)], strict=True))


def uncovered_regions(system: m.System, points: int = GRID_POINTS, *,
                      firing: np.ndarray | None = None, x: np.ndarray | None = None
                      ) -> list[CheckWarning]:
    """For each output, the grid points where no rule gives it any activation.

    ``x`` and ``firing`` (the :func:`firing_system`'s outputs on it) may be given by a caller
    that already computed them.
    """
    if not system.inputs or not system.outputs:
        return []
    if x is None:
        x, _ = input_grid(system, grid_points(system, points))
    if firing is None:
        firing = infer_in_blocks(firing_system(system), x)
    out = []
    for k, v in enumerate(system.outputs):
        dead = np.isnan(firing[:, k])
        if not dead.any():
            continue
        out.append(CheckWarning(
            "no-rule-fires", f"no rule fires for output '{v.name}' on {dead.mean():.1%} of an "
            f"input grid of {len(x)} points ({_region(x, dead, system.input_names)}), "
            f"e.g. at {_example(system, x, dead)}", v.pos))
    return out


def nonfinite_outputs(system: m.System, x: np.ndarray, firing: np.ndarray, engine=None
                      ) -> list[CheckWarning]:
    """For each output, the grid points where rules fire but the output is NaN or infinite.

    ``engine``: the system already compiled (saves compiling it again)."""
    if not system.inputs or not system.outputs or not len(x):
        return []
    with np.errstate(all="ignore"):
        y = infer_in_blocks(system, x, engine)
    out = []
    for k, v in enumerate(system.outputs):
        bad = ~np.isnan(firing[:, k]) & ~np.isfinite(y[:, k])
        if not bad.any():
            continue
        kind = "infinite" if np.isinf(y[bad, k]).all() else "NaN"
        out.append(CheckWarning(
            "nonfinite-output", f"output '{v.name}' is {kind} on {bad.mean():.1%} of an input "
            f"grid of {len(x)} points although rules fire there, e.g. at "
            f"{_example(system, x, bad)}: a term or the range overflows or divides by about 0 "
            "(check very small widths and very large bounds)", v.pos))
    return out


def check(system: m.System, points: int = GRID_POINTS, *, engine=None) -> list[CheckWarning]:
    """All warnings for a system, in a stable order (``engine``: the system compiled)."""
    found = unused_terms(system) + duplicate_rules(system)
    if not system.inputs or not system.outputs:
        return found
    x, _ = input_grid(system, grid_points(system, points))
    with np.errstate(all="ignore"):  # NaN and overflow are what the checks report
        firing = infer_in_blocks(firing_system(system), x)
    return (found + uncovered_regions(system, points, firing=firing, x=x)
            + nonfinite_outputs(system, x, firing, engine))
