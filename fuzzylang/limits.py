"""Bounds on what a rule file may ask for, shared by the .fz and FLL readers.

Each bound is checked where the text is read, so a hostile or mistaken file gets a positioned
one-line error instead of a ``RecursionError`` or an allocation that cannot succeed.
"""

from __future__ import annotations

#: Deepest rule antecedent: connectives (``and``/``or``) on one path from the rule's top to a
#: proposition.  A flat chain of n operands is n - 1 deep; the paper's rules are 1 deep.
MAX_RULE_DEPTH = 200
#: Deepest nesting of parentheses in one rule.
MAX_PAREN_DEPTH = 50
#: Largest integration resolution of a defuzzifier (divisions of the output range): each
#: evaluated point needs a few arrays of this many floats.  fuzzylite's default is 1,000.
MAX_RESOLUTION = 100_000
#: Narrowest and widest standard deviation of a gaussian term (``gaussian``, ``gaussian2``).
#: The membership is computed as fuzzylite does, exp(-(x - mean)^2 / (2 sigma^2)): below about
#: 1e-154 the denominator underflows to 0 and the term is 0/0 = NaN at its own mean; above about
#: 1e154 it overflows and a far point gives inf/inf.  The bounds keep well inside both.
MIN_SIGMA = 1e-150
MAX_SIGMA = 1e150


def depth_message(depth_limit: int = MAX_RULE_DEPTH) -> str:
    """The error for an antecedent deeper than the limit."""
    return (f"rule too deep: more than {depth_limit} 'and'/'or' on one path (a chain of at "
            f"most {depth_limit + 1} conditions); split it into several rules")


def paren_message(limit: int = MAX_PAREN_DEPTH) -> str:
    """The error for parentheses nested deeper than the limit."""
    return f"parentheses nested more than {limit} deep"


def resolution_message(value: str, limit: int = MAX_RESOLUTION) -> str:
    """The error for a resolution above the limit."""
    return (f"resolution {value} is more than {limit:,} divisions (each evaluated point would "
            f"need arrays that large); use at most {limit:,}, or none for the exact integral "
            "where the terms allow it")
