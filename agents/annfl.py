"""The ANNFL: a zero-order Takagi-Sugeno system from the friction estimate to delta-gains.

A zero-order Sugeno system with gaussian input terms, product/weighted-average inference and
constant consequents is a normalized radial-basis-function network::

    d_K(mu) = sum_j w_j(mu) c_j / sum_j w_j(mu),   w_j(mu) = exp(-(mu - m_j)^2 / (2 sigma^2))

(the "adaptive neural network" reading of the paper's ANNFL).  The centres ``m_j`` are spread
evenly over the known friction bounds; the consequents ``c_j`` of every output are fitted by
linear least squares to the SQP gain table (the gains found at each grid multiplier), which the
normalized basis makes a linear problem.  The system is built as a :class:`fuzzylang.model.System`
so the tuner writes it with ``fuzzylang.dumps`` and the controller loads it like any rule file.
"""

from __future__ import annotations

import numpy as np

from fuzzylang import model as fm

#: Name of the single input variable (the estimated friction multiplier).
INPUT_NAME = "mu_hat"


def term_centres(bounds: tuple[float, float], n_terms: int) -> tuple[np.ndarray, float]:
    """Evenly spread gaussian centres over ``bounds`` and their common sigma (dimensionless)."""
    centres = np.linspace(bounds[0], bounds[1], n_terms)
    spacing = (bounds[1] - bounds[0]) / max(n_terms - 1, 1)
    return centres, 0.6 * spacing


def basis(mu: np.ndarray, centres: np.ndarray, sigma: float) -> np.ndarray:
    """Normalized gaussian memberships float[N, n_terms] (each row sums to 1)."""
    w = np.exp(-0.5 * ((np.asarray(mu, float)[:, None] - centres[None, :]) / sigma) ** 2)
    return w / w.sum(axis=1, keepdims=True)


def fit_consequents(
    grid_mu: np.ndarray, table: np.ndarray, centres: np.ndarray, sigma: float
) -> np.ndarray:
    """Least-squares consequents float[n_terms, n_out] reproducing ``table[G, n_out]``."""
    phi = basis(grid_mu, centres, sigma)
    coef, *_ = np.linalg.lstsq(phi, np.asarray(table, float), rcond=None)
    return coef


def _term_name(j: int) -> str:
    return f"c{j + 1}"


def build_system(
    grid_mu, table, output_names: tuple[str, ...], *, bounds=(0.5, 1.5), n_terms: int = 5,
    description: str | None = None,
) -> fm.System:
    """The ANNFL rule base fitted to an SQP gain table.

    Args:
        grid_mu: float[G] friction multipliers of the table rows.
        table: float[G, n_out] delta-gains found at each multiplier (units of each gain).
        output_names: names of the ``n_out`` outputs (e.g. ``d_kp_heading``).
        bounds: the known friction bounds (the input's universe).
        n_terms: number of gaussian input terms (at most G).
    """
    grid_mu = np.asarray(grid_mu, float)
    n_terms = int(min(n_terms, grid_mu.size))
    centres, sigma = term_centres(bounds, n_terms)
    coef = fit_consequents(grid_mu, table, centres, sigma)
    in_terms = tuple(
        fm.Term(f"m{j + 1}", "gaussian", (round(float(c), 12), round(sigma, 12)))
        for j, c in enumerate(centres)
    )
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


def evaluate(system: fm.System, mu) -> np.ndarray:
    """Direct evaluation of an ANNFL system built by :func:`build_system`, float[N, n_out].

    This is the closed form of the Sugeno weighted average for gaussian inputs and constant
    consequents (used by the tuner and as the test oracle for ``fuzzylang.infer``).
    """
    var = system.inputs[0]
    mu = np.clip(np.asarray(mu, float).reshape(-1), var.lo, var.hi)
    index = {t.name: k for k, t in enumerate(var.terms)}
    mean = np.array([t.params[0] for t in var.terms])
    sigma = np.array([t.params[1] for t in var.terms])
    w = np.exp(-0.5 * ((mu[:, None] - mean[None, :]) / sigma[None, :]) ** 2)
    out = np.zeros((mu.size, len(system.outputs)))
    for k, ov in enumerate(system.outputs):
        consts = {t.name: t.params[0] for t in ov.terms}
        num = np.zeros(mu.size)
        den = np.zeros(mu.size)
        for rule in system.rules:
            j = index[rule.antecedent.term]
            for c in rule.consequents:
                if c.variable == ov.name:
                    num += rule.weight * w[:, j] * consts[c.term]
                    den += rule.weight * w[:, j]
        out[:, k] = np.where(den > 0.0, num / np.where(den > 0.0, den, 1.0), ov.default)
    return out


def delta_gain_function(system: fm.System, output_names: tuple[str, ...]):
    """A vectorized ``mu_hat[N] -> delta_gains[N, n_out]`` through fuzzylang's engine.

    Outputs are returned in ``output_names`` order whatever their order in the file.
    """
    import fuzzylang

    engine = fuzzylang.compile(system)
    names = tuple(engine.output_names)
    order = [names.index(n) for n in output_names]
    col = list(engine.input_names).index(INPUT_NAME)
    n_in = len(engine.input_names)

    def delta_gains(mu_hat: np.ndarray) -> np.ndarray:
        x = np.zeros((mu_hat.shape[0], n_in))
        x[:, col] = mu_hat
        return np.asarray(fuzzylang.infer(engine, x))[:, order]

    return delta_gains
