"""Rule blocks, rules and rule tables -> model objects, for :mod:`fuzzylang.resolve`.

A rule table expands row by row, left to right, into
``if <row variable> is <row term> and <column variable> is <column term> then <output> is
<cell>``, skipping ``-`` cells.  ``x is any`` (the hedge that ignores the term) resolves to
``Is(x, "", ("any",))``, as the FLL reader does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from fuzzylang import model as m
from fuzzylang import syntax as s
from fuzzylang.errors import did_you_mean

__all__ = ["Scope", "resolve_block"]

_ACTIVATION_SHAPES = {"first": "rules threshold", "last": "rules threshold",
                      "highest": "rules", "lowest": "rules", "threshold": "comparison value"}


@dataclass(frozen=True)
class Scope:
    """What rules can name: the resolver context and the variables by name."""

    ctx: Any  # fuzzylang.resolve._Context
    inputs: dict[str, m.InputVariable]
    outputs: dict[str, m.OutputVariable]
    #: variable name -> its term names, built on first use (a rule costs O(1), not O(terms)).
    term_names: dict[str, frozenset[str]] = field(default_factory=dict)

    def terms_of(self, variable) -> frozenset[str]:
        names = self.term_names.get(variable.name)
        if names is None:
            names = self.term_names[variable.name] = frozenset(t.name for t in variable.terms)
        return names

    def condition_variable(self, name: s.Name) -> m.InputVariable | m.OutputVariable:
        """A variable a rule condition may test (inputs; outputs too when not strict)."""
        if name.text in self.inputs:
            return self.inputs[name.text]
        if name.text in self.outputs:
            if not self.ctx.strict:
                return self.outputs[name.text]
            raise self.ctx.error(name.pos, f"'{name.text}' is an output; rule conditions test "
                                 f"inputs ({', '.join(self.inputs)})")
        raise self.ctx.error(name.pos, f"unknown input variable '{name.text}'"
                             f"{did_you_mean(name.text, self.inputs)}")

    def conclusion_variable(self, name: s.Name) -> m.OutputVariable:
        """A variable a rule may conclude on (outputs only)."""
        if name.text in self.outputs:
            return self.outputs[name.text]
        if name.text in self.inputs:
            raise self.ctx.error(name.pos, f"'{name.text}' is an input; a rule concludes on "
                                 f"outputs ({', '.join(self.outputs)})")
        raise self.ctx.error(name.pos, f"unknown output variable '{name.text}'"
                             f"{did_you_mean(name.text, self.outputs)}")

    def term(self, variable, word: s.Name) -> str:
        """The name of ``variable``'s term spelled ``word``; raises with a suggestion."""
        names = [t.name for t in variable.terms]
        if word.text in names:
            return word.text
        raise self.ctx.error(word.pos, f"unknown term '{word.text}' of variable "
                             f"'{variable.name}'{did_you_mean(word.text, names)}")

    def proposition(self, p: s.Proposition, *, conclusion: bool) -> m.Is:
        """``variable is [hedges] term`` -> :class:`~fuzzylang.model.Is`."""
        variable = (self.conclusion_variable(p.variable) if conclusion
                    else self.condition_variable(p.variable))
        *hedge_words, last = p.words
        terms = self.terms_of(variable)
        term = ""
        if last.text == "any" and "any" not in terms:
            if conclusion:
                raise self.ctx.error(last.pos, "'any' cannot appear in a conclusion")
            hedge_words.append(last)
        elif last.text in terms:
            term = last.text
        elif last.text in m.HEDGE_NAMES:
            raise self.ctx.error(last.pos, f"'{last.text}' is a hedge and needs a term after it "
                                 f"({p.variable.text} is {last.text} <term>)")
        else:
            term = self.term(variable, last)
        hedges = tuple(self._hedge(variable, w) for w in hedge_words)
        return m.Is(variable.name, term, hedges, pos=p.pos)

    def _hedge(self, variable, word: s.Name) -> str:
        if word.text in {t.name for t in variable.terms}:
            raise self.ctx.error(word.pos, f"'{word.text}' is a term of '{variable.name}'; "
                                 f"only hedges ({', '.join(m.HEDGE_NAMES)}) come before the term")
        return self.ctx.lookup(word, "hedge")


def resolve_block(scope: Scope, b: s.BlockDecl, kind: str, settings: dict) -> m.RuleBlock:
    """One ``rules`` section -> :class:`~fuzzylang.model.RuleBlock`."""
    ctx = scope.ctx
    name = b.name.text if b.name is not None else ""
    rules: list[m.Rule] = []
    for item in b.items:
        rules.extend(_table(scope, item) if isinstance(item, s.TableDecl) else [_rule(scope, item)])
    if not rules:
        label = f"rule block '{name}'" if name else "this rule block"
        raise ctx.error(b.pos, f"{label} has no rules")

    def operator(key: str, family: str, default: str | None) -> str | None:
        if key not in settings:
            return default
        return ctx.lookup(settings[key].value, family, allow_none=True)

    activation, activation_param = _activation(ctx, settings.get("activation"))
    description = settings["description"].value.value if "description" in settings else None
    return m.RuleBlock(
        rules=tuple(rules), name=name, conjunction=operator("and", "t-norm", "min"),
        disjunction=operator("or", "s-norm", "max"),
        implication=operator("implication", "t-norm", None if kind == "sugeno" else "min"),
        activation=activation, activation_param=activation_param, description=description,
        pos=b.pos)


def _expr(scope: Scope, e: s.Expr) -> m.Expr:
    if isinstance(e, s.Proposition):
        return scope.proposition(e, conclusion=False)
    return m.Connective(e.op, _expr(scope, e.left), _expr(scope, e.right), pos=e.pos)


def _rule(scope: Scope, r: s.RuleDecl) -> m.Rule:
    antecedent = _expr(scope, r.antecedent)
    consequents = tuple(scope.proposition(c, conclusion=True) for c in r.consequents)
    seen: set[str] = set()
    for c, decl in zip(consequents, r.consequents, strict=True):
        if c.variable in seen:
            raise scope.ctx.error(decl.pos, f"output '{c.variable}' is concluded twice in one rule")
        seen.add(c.variable)
    weight = 1.0
    if r.weight is not None:
        weight = r.weight.value
        if not 0.0 <= weight <= 1.0:
            raise scope.ctx.error(r.weight.pos,
                                  f"rule weight must be in [0, 1], got {r.weight.text}")
    return m.Rule(antecedent, consequents, weight, pos=r.pos)


def _unique_terms(scope: Scope, variable, words, what: str) -> list[str]:
    names: list[str] = []
    for w in words:
        term = scope.term(variable, w)
        if term in names:
            raise scope.ctx.error(w.pos, f"{what} '{term}' appears twice in the table")
        names.append(term)
    return names


def _table(scope: Scope, t: s.TableDecl) -> list[m.Rule]:
    ctx = scope.ctx
    output = scope.conclusion_variable(t.output)
    row_var = scope.condition_variable(t.row_variable)
    col_var = scope.condition_variable(t.column_variable)
    if row_var.name == col_var.name:
        raise ctx.error(t.column_variable.pos, "a rule table needs two different variables, "
                        f"got '{row_var.name}' twice")
    columns = _unique_terms(scope, col_var, t.columns, "column")
    _unique_terms(scope, row_var, [r.term for r in t.rows], "row")
    rules = []
    for row in t.rows:
        if len(row.cells) != len(columns):
            where = row.cells[len(columns)].pos if len(row.cells) > len(columns) else row.pos
            raise ctx.error(where, f"row '{row.term.text}' has {len(row.cells)} cells, but the "
                            f"table has {len(columns)} column{'s' * (len(columns) != 1)}")
        for col, cell, col_word in zip(columns, row.cells, t.columns, strict=True):
            if cell.term is None:
                continue
            antecedent = m.Connective(
                "and", m.Is(row_var.name, row.term.text, pos=row.term.pos),
                m.Is(col_var.name, col, pos=col_word.pos), pos=cell.pos)
            consequent = m.Is(output.name, scope.term(output, cell.term), pos=cell.pos)
            rules.append(m.Rule(antecedent, (consequent,), 1.0, pos=cell.pos))
    return rules


def _activation(ctx, st: s.Setting | None) -> tuple[str, tuple[str | float, ...]]:
    """``activation name [params]``, with fuzzylite's defaults for omitted parameters."""
    if st is None:
        return "general", ()
    name = ctx.lookup(st.value, "activation")
    args = st.args
    numbers = [a.value for a in args if isinstance(a, s.Number)]
    comparisons = [a.text for a in args if isinstance(a, s.Name)]
    shape = _ACTIVATION_SHAPES.get(name, "")
    usage = f"expected 'activation {name}{' ' + shape if shape else ''}'"
    where = args[0].pos if args else st.value.pos
    if name in ("first", "last"):
        if comparisons or len(numbers) not in (0, 2):
            raise ctx.error(where, usage)
        params: tuple = tuple(numbers) if numbers else (1.0, 0.0)
        _check_rule_count(ctx, where, params[0])
        return name, params
    if name in ("highest", "lowest"):
        if comparisons or len(numbers) > 1:
            raise ctx.error(where, usage)
        params = tuple(numbers) if numbers else (1.0,)
        _check_rule_count(ctx, where, params[0])
        return name, params
    if name == "threshold":
        if len(args) != 2 or not isinstance(args[0], s.Name) or not isinstance(args[1], s.Number):
            raise ctx.error(where, f"{usage} (e.g. 'activation threshold >= 0.5')")
        return name, (args[0].text, args[1].value)
    if args:
        raise ctx.error(where, f"activation {name} takes no parameters")
    return name, ()


def _check_rule_count(ctx, where: m.Pos, n: float) -> None:
    if not (math.isfinite(n) and n == int(n) and n >= 1):
        raise ctx.error(where, f"the number of rules must be a whole number >= 1, got {n:g}")
