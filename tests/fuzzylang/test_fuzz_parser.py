"""Fuzzing the front end: every input either loads or raises FuzzyError, never anything else.

Inputs are mutations of the real rule files (characters and tokens deleted, inserted, swapped,
duplicated), token soups over the language's vocabulary, and arbitrary text.  A file that
loads must also print back to an equal system, and every error must have the documented shape.
"""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzylang
from fuzzylang.errors import shown_window

ROOT = Path(__file__).resolve().parents[2]
RULE_FILES = sorted((ROOT / "missions" / "rules").glob("*.fz"))
SOURCES = [p.read_text(encoding="utf-8") for p in RULE_FILES]
TOKEN = re.compile(r"\s+|[A-Za-z_][A-Za-z0-9_]*|[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|\"[^\"\n]*\"|.")
SPECIAL = list("()[],=\\-`\"#\n\t ><!.:;{}$@^~'") + ["\r\n", "\ufeff", "\x00", "é", "1e999"]
VOCABULARY = [
    "system", "kind", "mamdani", "sugeno", "description", '"text"', "input", "output", "in",
    "[", "]", ",", "unit", "lock", "range", "previous", "=", "triangle", "gaussian", "linear",
    "discrete", "function", '"x"', "(", ")", "height", "aggregation", "max", "defuzzifier",
    "centroid", "resolution", "default", "rules", "and", "or", "implication", "activation",
    "threshold", ">=", "if", "then", "is", "very", "not", "any", "with", "table", "\\", "-",
    "x", "y", "A", "B", "0", "1", "0.5", "-1", "nan", "inf", "`q q`", "#", "\n", "\n    ",
]
SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def check(text: str) -> None:
    """The property: a System that round-trips, or a well-formed FuzzyError."""
    try:
        system = fuzzylang.loads(text, "fuzz.fz", strict=False)
    except fuzzylang.FuzzyError as err:
        lines = str(err).split("\n")
        assert lines[0] == err.short and err.short.startswith("fuzz.fz:")
        assert err.message and "\n" not in err.message
        if err.line is not None:
            assert err.short.startswith(f"fuzz.fz:{err.line}:{err.column}: ")
            assert len(lines) == 3 and lines[2].endswith("^")
            # A line longer than SHOWN_WIDTH is shown as a window around the column.
            shown, column = shown_window(err.source_line, err.column)
            assert lines[1] == shown and len(lines[2]) == column
        return
    assert fuzzylang.loads(fuzzylang.dumps(system), strict=False) == system


def _mutate(text: str, ops: list[tuple[int, int, int, int]]) -> str:
    for kind, i, j, k in ops:
        tokens = TOKEN.findall(text)
        n = len(tokens)
        if kind == 0:  # delete a character
            text = text[: i % (len(text) + 1)] + text[i % (len(text) + 1) + 1:]
        elif kind == 1:  # insert a special character
            at = i % (len(text) + 1)
            text = text[:at] + SPECIAL[k % len(SPECIAL)] + text[at:]
        elif kind == 2:  # swap two characters
            chars = list(text)
            a, b = i % len(chars), j % len(chars)
            chars[a], chars[b] = chars[b], chars[a]
            text = "".join(chars)
        elif kind == 3:  # delete a token
            del tokens[i % n]
            text = "".join(tokens)
        elif kind == 4:  # duplicate a token somewhere else
            tokens.insert(j % (n + 1), tokens[i % n])
            text = "".join(tokens)
        elif kind == 5:  # swap two tokens
            a, b = i % n, j % n
            tokens[a], tokens[b] = tokens[b], tokens[a]
            text = "".join(tokens)
        else:  # replace a token with a vocabulary word
            tokens[i % n] = VOCABULARY[k % len(VOCABULARY)]
            text = "".join(tokens)
    return text


OPS = st.lists(st.tuples(st.integers(0, 6), st.integers(0, 10**6), st.integers(0, 10**6),
                         st.integers(0, 10**3)), min_size=1, max_size=4)


def test_there_are_rule_files_to_mutate():
    assert SOURCES and all(fuzzylang.loads(s) for s in SOURCES)


@SETTINGS
@given(st.sampled_from(SOURCES), OPS)
def test_mutated_rule_files(source, ops):
    check(_mutate(source, ops))


@SETTINGS
@given(st.lists(st.sampled_from(VOCABULARY), max_size=40))
def test_token_soup(words):
    check("system s\n" + " ".join(words))


@SETTINGS
@given(st.text(max_size=60))
def test_arbitrary_text(text):
    check(text)
    check("system s\ninput x in [0, 1]\n    A = triangle(0, 0.5, 1)\n" + text)


FORMULA_PARTS = st.sampled_from(list("x()+-*/^%!~.,019e ") + [
    "sin", "max", "pi", "and", "or", "**", ".-", ".+", "y", "gt", "1e999", "nan", "x_"])
FUNCTION_SYSTEM = ('system s\ninput x in [0, 1]\n    A = function("{}")\noutput y in [0, 1]\n'
                   "    L = triangle(0, 0.5, 1)\nrules\n    if x is A then y is L\n")


@SETTINGS
@given(st.lists(FORMULA_PARTS, max_size=12))
def test_function_formulas(parts):
    check(FUNCTION_SYSTEM.format("".join(parts)))
