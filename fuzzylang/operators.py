"""Fuzzy operators: t-norms, s-norms and hedges, vectorized over numpy arrays.

Each is one small function of membership degrees in [0, 1] (dimensionless); the registries
:data:`TNORMS`, :data:`SNORMS` and :data:`HEDGES` map the canonical names of
``fuzzylang.model`` onto them.  Definitions (including the tie cases such as the drastic
product at exactly 1 and Hamacher at 0) follow fuzzylite 8.  NaN propagates through every
operator, so NaN inputs reach the defuzzifier as NaN (fuzzylite then counts them as 0).
"""

from __future__ import annotations

import numpy as np

# --- t-norms (conjunction, implication) --------------------------------------------------------


def t_min(a, b):
    return np.minimum(a, b)


def t_product(a, b):
    return a * b


def t_bounded_difference(a, b):
    return np.maximum(0.0, a + b - 1.0)


def t_drastic_product(a, b):
    return np.where(np.maximum(a, b) == 1.0, np.minimum(a, b), 0.0)


def t_einstein_product(a, b):
    return (a * b) / (2.0 - (a + b - a * b))


def t_hamacher_product(a, b):
    with np.errstate(all="ignore"):
        return np.where(a + b != 0.0, np.divide(a * b, a + b - a * b), 0.0)


def t_nilpotent_min(a, b):
    return np.where(a + b > 1.0, np.minimum(a, b), 0.0)


# --- s-norms (disjunction, aggregation) --------------------------------------------------------


def s_max(a, b):
    return np.maximum(a, b)


def s_probabilistic_sum(a, b):
    return a + b - a * b


def s_bounded_sum(a, b):
    return np.minimum(1.0, a + b)


def s_drastic_sum(a, b):
    return np.where(np.minimum(a, b) == 0.0, np.maximum(a, b), 1.0)


def s_einstein_sum(a, b):
    return (a + b) / (1.0 + a * b)


def s_hamacher_sum(a, b):
    with np.errstate(all="ignore"):
        return np.where(a * b != 1.0, np.divide(a + b - 2.0 * a * b, 1.0 - a * b), 1.0)


def s_nilpotent_max(a, b):
    return np.where(a + b < 1.0, np.maximum(a, b), 1.0)


def s_normalized_sum(a, b):
    return (a + b) / np.maximum(1.0, a + b)


def s_unbounded_sum(a, b):
    return a + b


# --- hedges -----------------------------------------------------------------------------------


def h_very(x):
    return np.square(x)


def h_somewhat(x):
    return np.sqrt(x)


def h_extremely(x):
    return np.where(x <= 0.5, 2.0 * np.square(x), 1.0 - 2.0 * np.square(1.0 - x))


def h_seldom(x):
    return np.where(x <= 0.5, np.sqrt(0.5 * x), 1.0 - np.sqrt(0.5 * (1.0 - x)))


def h_not(x):
    return 1.0 - x


def h_any(x):
    return np.ones_like(x)


def _registry(prefix: str) -> dict:
    return {
        name[len(prefix) :]: fn for name, fn in globals().items() if name.startswith(prefix)
    }


#: t-norm name -> f(a, b).
TNORMS = _registry("t_")
#: s-norm name -> f(a, b).
SNORMS = _registry("s_")
#: hedge name -> f(x).
HEDGES = _registry("h_")


def apply_hedges(hedges: tuple[str, ...], degree):
    """Apply ``hedges`` (outermost first, as in ``model.Is``) to ``degree``: innermost first."""
    for name in reversed(hedges):
        degree = HEDGES[name](degree)
    return degree
