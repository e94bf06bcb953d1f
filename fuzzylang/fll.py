"""Read and write fuzzylite's FuzzyLite Language (FLL) as :class:`fuzzylang.model.System`.

FLL is line based: ``Engine:``, ``InputVariable:``, ``OutputVariable:`` and ``RuleBlock:`` open
sections, every other line is ``key: value`` inside the current section, and ``#`` starts a
comment.  This module maps fuzzylite's spellings onto the model's canonical names
(``Triangle`` -> ``triangle``, ``AlgebraicProduct`` -> ``product``, ``Centroid 1000`` ->
``centroid`` at resolution 1000, ``none`` -> None, ...).

An imported engine keeps fuzzylite's semantics, so it reproduces fuzzylite's outputs:

* integral defuzzifiers get fuzzylite's resolution (1,000 divisions unless the file names one),
  which the engine integrates with the midpoint rule, as fuzzylite does;
* keys missing from a section take fuzzylite's defaults (``none`` for operators, ``nan``
  default, unlocked ranges), not the model's defaults;
* ``Linear`` terms with one coefficient per input get the constant ``k = 0`` appended;
* ``SigmoidDifference``/``SigmoidProduct`` parameters (``left rising falling right``) are
  reordered into the model's ``left rising right falling``;
* a disabled rule block is dropped (fuzzylite never fires it).

The writer emits FLL that fuzzylite 8 reads.  Two things FLL cannot say travel in structured
comments that only this reader looks at: a variable's unit (``# uucv: unit=ft``) and exact
integration (``defuzzifier: Centroid  # uucv: exact``; fuzzylite itself then uses 1,000
divisions).  Errors raise :class:`fuzzylang.errors.FuzzyError` with ``file:line:column``.

This module is the public facade: the vocabulary is in :mod:`fuzzylang.fll_spec`, the reader
in :mod:`fuzzylang.fll_read` (rule lines: :mod:`fuzzylang.fll_rules`), the writer in
:mod:`fuzzylang.fll_write`.
"""

from __future__ import annotations

from fuzzylang.fll_read import loads, read
from fuzzylang.fll_rules import accumulate_hedges, split_hedges
from fuzzylang.fll_spec import (
    FLL_ACTIVATIONS,
    FLL_DEFUZZIFIERS,
    FLL_SNORMS,
    FLL_TERMS,
    FLL_TNORMS,
    FUZZYLITE_RESOLUTION,
    INTEGRAL_DEFUZZIFIERS,
    RESERVED,
    SHAPE_TO_FLL,
    identifier,
)
from fuzzylang.fll_write import dumps, write

__all__ = [
    "FLL_ACTIVATIONS",
    "FLL_DEFUZZIFIERS",
    "FLL_SNORMS",
    "FLL_TERMS",
    "FLL_TNORMS",
    "FUZZYLITE_RESOLUTION",
    "INTEGRAL_DEFUZZIFIERS",
    "RESERVED",
    "SHAPE_TO_FLL",
    "accumulate_hedges",
    "dumps",
    "identifier",
    "loads",
    "read",
    "split_hedges",
    "write",
]
