"""FLL rules: the parser of one ``rule:`` line and fuzzylite's carried consequent hedges.

A rule reads ``if A then B [with w]``; ``and`` binds tighter than ``or``, both are
left-associative, parentheses group.  :func:`accumulate_hedges` and :func:`split_hedges` convert
between fuzzylite's in-place consequent hedges and the model's explicit ones (the reader uses
the first, the writer the second).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import replace

from fuzzylang import model as m
from fuzzylang.errors import FuzzyError
from fuzzylang.fll_spec import suggest
from fuzzylang.limits import MAX_PAREN_DEPTH, MAX_RULE_DEPTH, depth_message, paren_message

_TOKEN = re.compile(r"\(|\)|[^\s()]+")

#: ``error(message, offset)``: the reader's FuzzyError at ``offset`` characters into the rule.
ErrorAt = Callable[[str, int], FuzzyError]


class RuleParser:
    """Recursive descent over one FLL rule: ``if A then B [with w]``; ``and`` binds tighter.

    ``text`` is the rule (the value of its ``rule:`` line), starting at ``line``:``column``;
    ``variables`` maps each name to (is output, variable); ``error`` builds the reader's
    positioned errors.  Chains are loops, parentheses recurse: both are bounded by
    :mod:`fuzzylang.limits`, so no rule reaches Python's recursion limit.
    """

    def __init__(self, text: str, *, line: int, column: int,
                 variables: Mapping[str, tuple[bool, m.InputVariable]], error: ErrorAt,
                 term_names: dict[str, frozenset[str]] | None = None) -> None:
        self.text, self.line, self.column = text, line, column
        self.variables, self.error = variables, error
        #: variable name -> its term names, shared by the rules of one file (O(1) lookups)
        self.names_cache = {} if term_names is None else term_names
        self.tokens = [(t.group(), t.start()) for t in _TOKEN.finditer(text)]
        self.i = 0
        self.parens = 0
        self.depth: dict[int, int] = {}  # id(connective) -> its depth

    def peek(self) -> str | None:
        return self.tokens[self.i][0] if self.i < len(self.tokens) else None

    def offset(self) -> int:
        """Characters from the rule's start to the current token (its end after the last)."""
        return self.tokens[self.i][1] if self.i < len(self.tokens) else len(self.text)

    def fail(self, message: str) -> FuzzyError:
        return self.error(message, self.offset())

    def expect(self, word: str) -> None:
        if self.peek() != word:
            raise self.fail(f"expected '{word}', got '{self.peek() or 'end of rule'}'")
        self.i += 1

    def pos(self) -> m.Pos:
        return m.Pos(self.line, self.column + self.offset())

    def rule(self) -> m.Rule:
        pos = self.pos()
        self.expect("if")
        antecedent = self.disjunction()
        self.expect("then")
        consequents = [self.proposition(outputs_only=True)]
        while self.peek() == "and":
            self.i += 1
            consequents.append(self.proposition(outputs_only=True))
        consequents = accumulate_hedges(consequents)
        weight = 1.0
        if self.peek() == "with":
            self.i += 1
            if self.peek() is None:
                raise self.fail("expected the rule weight after 'with'")
            weight = self.number(self.peek())
            self.i += 1
        if self.peek() is not None:
            raise self.fail(f"unexpected '{self.peek()}' after the rule")
        return m.Rule(antecedent, tuple(consequents), weight, pos=pos)

    def disjunction(self) -> m.Expr:
        return self.chain("or", self.conjunction)

    def conjunction(self) -> m.Expr:
        return self.chain("and", self.atom)

    def term_names(self, variable) -> frozenset[str]:
        names = self.names_cache.get(variable.name)
        if names is None:
            names = self.names_cache[variable.name] = frozenset(t.name for t in variable.terms)
        return names

    def number(self, token: str) -> float:
        try:
            value = float(token)
        except ValueError:
            raise self.fail(f"expected a number, got '{token}'") from None
        return math.nan if math.isnan(value) else value  # one NaN object (see fll_read)

    def chain(self, op: str, operand) -> m.Expr:
        """``operand (op operand)*`` as a left-associative tree of ``op`` connectives."""
        left = operand()
        while self.peek() == op:
            pos = self.pos()
            self.i += 1
            at = self.offset()
            right = operand()
            depth = 1 + max(self.depth.get(id(left), 0), self.depth.get(id(right), 0))
            if depth > MAX_RULE_DEPTH:
                raise self.error(depth_message(), at)
            left = m.Connective(op, left, right, pos=pos)
            self.depth[id(left)] = depth
        return left

    def atom(self) -> m.Expr:
        if self.peek() == "(":
            self.parens += 1
            if self.parens > MAX_PAREN_DEPTH:
                raise self.fail(paren_message())
            self.i += 1
            inner = self.disjunction()
            self.expect(")")
            self.parens -= 1
            return inner
        return self.proposition(outputs_only=False)

    def proposition(self, *, outputs_only: bool) -> m.Is:
        pos, name = self.pos(), self.peek()
        entry = self.variables.get(name or "")
        if entry is None or (outputs_only and not entry[0]):
            pool = [n for n, (out, _) in self.variables.items() if out or not outputs_only]
            what = "output variable" if outputs_only else "variable"
            raise self.fail(f"unknown {what} '{name or 'end of rule'}'{suggest(name or '', pool)}")
        variable = entry[1]
        self.i += 1
        self.expect("is")
        hedges: list[str] = []
        while self.peek() in m.HEDGE_NAMES:
            if self.peek() == "any" and outputs_only:
                raise self.fail("'any' cannot appear in a consequent")
            hedges.append(self.peek())
            self.i += 1
            if hedges[-1] == "any":  # fuzzylite: 'any' takes no term and ends the proposition
                return m.Is(variable.name, "", tuple(hedges), pos=pos)
        if self.peek() not in self.term_names(variable):
            got = self.peek() or "end of rule"
            terms = [t.name for t in variable.terms]
            raise self.fail(f"unknown term '{got}' of variable '{variable.name}'"
                            f"{suggest(got, terms)}")
        term = self.peek()
        self.i += 1
        return m.Is(variable.name, term, tuple(hedges), pos=pos)


def accumulate_hedges(consequents: list[m.Is]) -> list[m.Is]:
    """fuzzylite's consequent hedges, made explicit in the model.

    fuzzylite applies a consequent's hedges to the rule's activation degree *in place*, so the
    hedged degree carries on to the conclusions after it: in ``then a is very x and b is y``,
    ``b`` also gets ``very``.  The model states each conclusion's hedges in full, so conclusion
    ``i`` gets its own hedges followed by (inside) those of every conclusion before it.
    """
    out: list[m.Is] = []
    carried: tuple[str, ...] = ()
    for c in consequents:
        carried = c.hedges + carried
        out.append(replace(c, hedges=carried))
    return out


def split_hedges(consequents: tuple[m.Is, ...]) -> list[tuple[str, ...]] | None:
    """Inverse of :func:`accumulate_hedges`: each conclusion's own FLL hedges, or None when
    the model's hedges cannot be written as one fuzzylite rule."""
    own: list[tuple[str, ...]] = []
    carried: tuple[str, ...] = ()
    for c in consequents:
        n = len(c.hedges) - len(carried)
        if n < 0 or c.hedges[n:] != carried:
            return None
        own.append(c.hedges[:n])
        carried = c.hedges
    return own
