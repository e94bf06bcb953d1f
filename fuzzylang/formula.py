"""A small, safe evaluator for fuzzylite ``Function`` formulas (no ``eval``).

Grammar (loosest binding first, as fuzzylite's precedence table)::

    expr    := and ('or' and)*
    and     := sum ('and' sum)*
    sum     := product (('+' | '-') product)*
    product := signed (('*' | '/' | '%') signed)*
    signed  := ('-' | '+' | '.-' | '.+') signed | power
    power   := prefix (('^' | '**') signed)?          (right-associative)
    prefix  := ('!' | '~') prefix | atom
    atom    := number | name '(' expr (',' expr)* ')' | name | '(' expr ')'

Names are the constants ``pi`` and ``e``, the variable ``x`` and the variables the caller allows
(a system's input and output names).  :func:`compile_formula` returns a function of a mapping
``{name: array}`` that evaluates with numpy, so a formula broadcasts like any other term.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping

import numpy as np

from fuzzylang.errors import FuzzyError


class FormulaError(FuzzyError):
    """A malformed or unsafe formula; the message names the formula, not a file (the resolver
    adds the file and position of the term)."""

    def __init__(self, message: str) -> None:
        super().__init__(message, path=None)


def _eq(a, b):
    return (np.asarray(a) == b).astype(float)


FUNCTIONS: dict[str, tuple[int, Callable]] = {
    "gt": (2, lambda a, b: np.greater(a, b).astype(float)),
    "ge": (2, lambda a, b: np.greater_equal(a, b).astype(float)),
    "eq": (2, _eq),
    "neq": (2, lambda a, b: 1.0 - _eq(a, b)),
    "le": (2, lambda a, b: np.less_equal(a, b).astype(float)),
    "lt": (2, lambda a, b: np.less(a, b).astype(float)),
    "min": (2, np.minimum),
    "max": (2, np.maximum),
    "pow": (2, np.float_power),
    "atan2": (2, np.arctan2),
    "fmod": (2, np.fmod),
    "acos": (1, np.arccos),
    "asin": (1, np.arcsin),
    "atan": (1, np.arctan),
    "ceil": (1, np.ceil),
    "cos": (1, np.cos),
    "cosh": (1, np.cosh),
    "exp": (1, np.exp),
    "abs": (1, np.fabs),
    "fabs": (1, np.fabs),
    "floor": (1, np.floor),
    "log": (1, np.log),
    "log10": (1, np.log10),
    "log1p": (1, np.log1p),
    "round": (1, np.round),
    "sin": (1, np.sin),
    "sinh": (1, np.sinh),
    "sqrt": (1, np.sqrt),
    "tan": (1, np.tan),
    "tanh": (1, np.tanh),
    "acosh": (1, np.arccosh),
    "asinh": (1, np.arcsinh),
    "atanh": (1, np.arctanh),
    "not": (1, lambda a: np.logical_not(a).astype(float)),
}
CONSTANTS = {"pi": math.pi, "e": math.e}
_BINARY = {
    "+": np.add,
    "-": np.subtract,
    "*": np.multiply,
    "/": np.true_divide,
    "%": np.remainder,
    "^": np.float_power,
    "**": np.float_power,
    "and": lambda a, b: np.logical_and(a, b).astype(float),
    "or": lambda a, b: np.logical_or(a, b).astype(float),
}
_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op>\*\*|\.-|\.\+|[-+*/%^!~(),]))"
)


def _tokenize(text: str) -> list[str]:
    tokens, pos = [], 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise FormulaError(f"formula {text!r}: unexpected character {text[pos:].strip()[0]!r}")
        tokens.append(m.group(m.lastgroup))
        pos = m.end()
    return tokens


class _Parser:
    def __init__(self, text: str, variables: frozenset[str]):
        self.text, self.tokens, self.i, self.variables = text, _tokenize(text), 0, variables

    def fail(self, what: str):
        got = self.tokens[self.i] if self.i < len(self.tokens) else "end of formula"
        raise FormulaError(f"formula {self.text!r}: expected {what}, got {got!r}")

    def peek(self):
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self, token: str | None = None):
        tok = self.peek()
        if tok is None or (token is not None and tok != token):
            self.fail(repr(token) if token else "more input")
        self.i += 1
        return tok

    def parse(self):
        node = self.binary_level(0)
        if self.peek() is not None:
            self.fail("an operator or the end of the formula")
        return node

    _LEVELS = (("or",), ("and",), ("+", "-"), ("*", "/", "%"))

    def binary_level(self, level: int):
        if level == len(self._LEVELS):
            return self.signed()
        node = self.binary_level(level + 1)
        while self.peek() in self._LEVELS[level]:
            fn = _BINARY[self.take()]
            right = self.binary_level(level + 1)
            node = _apply2(fn, node, right)
        return node

    def signed(self):
        if self.peek() in ("-", ".-"):
            self.take()
            inner = self.signed()
            return lambda env: np.negative(inner(env))
        if self.peek() in ("+", ".+"):
            self.take()
            return self.signed()
        return self.power()

    def power(self):
        base = self.prefix()
        if self.peek() in ("^", "**"):
            self.take()
            return _apply2(np.float_power, base, self.signed())
        return base

    def prefix(self):
        if self.peek() == "!":
            self.take()
            inner = self.prefix()
            return lambda env: np.logical_not(inner(env)).astype(float)
        if self.peek() == "~":
            self.take()
            inner = self.prefix()
            return lambda env: np.negative(inner(env))
        return self.atom()

    def atom(self):
        tok = self.peek()
        if tok is None:
            self.fail("a number, a name or '('")
        if tok == "(":
            self.take()
            node = self.binary_level(0)
            self.take(")")
            return node
        if tok[0].isdigit() or tok[0] == ".":
            self.take()
            value = float(tok)
            return lambda env: value
        if tok[0].isalpha() or tok[0] == "_":
            self.take()
            return self.named(tok)
        return self.fail("a number, a name or '('")

    def named(self, name: str):
        if self.peek() == "(" and name in FUNCTIONS:
            arity, fn = FUNCTIONS[name]
            self.take("(")
            args = [self.binary_level(0)]
            while self.peek() == ",":
                self.take()
                args.append(self.binary_level(0))
            self.take(")")
            if len(args) != arity:
                raise FormulaError(
                    f"formula {self.text!r}: {name}() takes {arity} argument(s), got {len(args)}"
                )
            if arity == 1:
                (a,) = args
                return lambda env: fn(a(env))
            return _apply2(fn, *args)
        if name in CONSTANTS:
            if self.peek() == "(":  # fuzzylite writes pi as a nullary function
                self.take("(")
                self.take(")")
            value = CONSTANTS[name]
            return lambda env: value
        if name == "x" or name in self.variables:
            return lambda env: env[name]
        raise FormulaError(f"formula {self.text!r}: unknown name {name!r}")


def _apply2(fn, left, right):
    return lambda env: fn(left(env), right(env))


def compile_formula(text: str, variables: Iterable[str] = ()) -> Callable[[Mapping], np.ndarray]:
    """Parse ``text`` once; the result evaluates it on a mapping of variable name -> array."""
    evaluate = _Parser(text, frozenset(variables)).parse()

    def run(env: Mapping):
        with np.errstate(all="ignore"):
            return np.asarray(evaluate(env), dtype=float)

    return run


def formula_names(text: str) -> set[str]:
    """The variable names a formula mentions (for dependency checks)."""
    names = {t for t in _tokenize(text) if t[0].isalpha() or t[0] == "_"}
    return names - set(FUNCTIONS) - set(CONSTANTS) - {"and", "or"}
