"""The FLL writer: :class:`fuzzylang.model.System` -> FLL text that fuzzylite 8 reads.

A variable's unit and exact integration travel in ``# uucv:`` comments (see
:mod:`fuzzylang.fll`).  What fuzzylite cannot express raises
:class:`fuzzylang.errors.FuzzyError` (``cannot write FLL: ...``).
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

from fuzzylang import model as m
from fuzzylang.errors import FuzzyError
from fuzzylang.fll_rules import split_hedges
from fuzzylang.fll_spec import (
    FLL_ACTIVATIONS,
    FLL_DEFUZZIFIERS,
    FLL_SNORMS,
    FLL_TNORMS,
    INTEGRAL_DEFUZZIFIERS,
    NO_HEIGHT,
    RESERVED,
    SHAPE_TO_FLL,
    SIGMOID_PAIRS,
    identifier,
    swap_sigmoid_pair,
)


def _num(x: float) -> str:
    """Shortest text that reads back as the same float (``0.5``, ``1e-05``, ``nan``)."""
    return repr(float(x))


def _invert(table: dict[str, str]) -> dict[str, str]:
    return {v: k for k, v in table.items()}


_TNORM_FLL, _SNORM_FLL = _invert(FLL_TNORMS), _invert(FLL_SNORMS)
_DEFUZZ_FLL, _ACTIVATION_FLL = _invert(FLL_DEFUZZIFIERS), _invert(FLL_ACTIVATIONS)


def _write_error(message: str) -> FuzzyError:
    return FuzzyError(f"cannot write FLL: {message}", path="<fll>")


def _norm(name: str | None, table: dict[str, str]) -> str:
    if name is None:
        return "none"
    if name not in table:
        raise _write_error(f"operator '{name}' has no fuzzylite equivalent")
    return table[name]


def _term_line(t: m.Term) -> str:
    if t.shape not in SHAPE_TO_FLL:
        raise _write_error(f"term '{t.name}': shape '{t.shape}' has no fuzzylite equivalent")
    kind = SHAPE_TO_FLL[t.shape]
    if t.shape == "function":
        return f"  term: {t.name} Function {t.formula}"
    params = list(t.params)
    if t.shape in SIGMOID_PAIRS:
        params = swap_sigmoid_pair(params)
    if t.height != 1.0:
        if t.shape in NO_HEIGHT:
            raise _write_error(f"term '{t.name}': fuzzylite's {kind} has no height")
        params.append(t.height)
    return f"  term: {t.name} {kind} {' '.join(_num(p) for p in params)}"


def _variable_lines(v, kind: str) -> list[str]:
    unit = ""
    if v.unit and '"' not in v.unit and "\n" not in v.unit:
        text = f'"{v.unit}"' if re.search(r"\s", v.unit) else v.unit
        unit = f"  # uucv: unit={text}"
    lines = [f"{kind}: {v.name}{unit}"]
    if v.description:
        lines.append(f"  description: {v.description}")
    lines += ["  enabled: true", f"  range: {_num(v.lo)} {_num(v.hi)}",
              f"  lock-range: {str(v.lock_range).lower()}"]
    if isinstance(v, m.OutputVariable):
        lines.append(f"  aggregation: {_norm(v.aggregation, _SNORM_FLL)}")
        defuzz = _DEFUZZ_FLL.get(v.defuzzifier)
        if defuzz is None:
            raise _write_error(f"defuzzifier '{v.defuzzifier}' has no fuzzylite equivalent")
        if v.defuzzifier in INTEGRAL_DEFUZZIFIERS:
            defuzz += f" {v.resolution}" if v.resolution is not None else "  # uucv: exact"
        lines += [f"  defuzzifier: {defuzz}", f"  default: {_num(v.default)}",
                  f"  lock-previous: {str(v.lock_previous).lower()}"]
    return lines + [_term_line(t) for t in v.terms]


def _prop(p: m.Is) -> str:
    words = [p.variable, "is", *p.hedges] + ([p.term] if p.term else [])
    return " ".join(words)


def _expr(e: m.Expr) -> str:
    return m.infix(e, _prop)


def _rule_lines(r: m.Rule, activation: str) -> list[str]:
    """One FLL rule, or (General activation) one per conclusion when fuzzylite's carried
    consequent hedges (see :func:`fuzzylang.fll_rules.accumulate_hedges`) cannot express the
    model's."""
    weight = f" with {_num(r.weight)}" if r.weight != 1.0 else ""
    head = f"  rule: if {_expr(r.antecedent)} then "
    # Conclusions are independent, so fewer hedges first may make them expressible.
    ordered = tuple(sorted(r.consequents, key=lambda c: len(c.hedges)))
    own = split_hedges(ordered)
    if own is not None:
        props = [_prop(replace(c, hedges=h)) for c, h in zip(ordered, own, strict=True)]
        return [head + " and ".join(props) + weight]
    if activation != "general":
        where = f" at line {r.pos.line}" if r.pos else ""
        raise _write_error(f"rule{where}: fuzzylite carries a conclusion's hedges on to the "
                           "next conclusions; write one conclusion per rule")
    return [head + _prop(c) + weight for c in r.consequents]


def _activation(b: m.RuleBlock) -> str:
    name = _ACTIVATION_FLL.get(b.activation)
    if name is None:
        raise _write_error(f"activation '{b.activation}' has no fuzzylite equivalent")
    params = list(b.activation_param)
    if b.activation in ("first", "last", "highest", "lowest") and params:
        params[0] = int(params[0])
    return " ".join([name] + [p if isinstance(p, str) else (str(p) if isinstance(p, int)
                                                           else _num(p)) for p in params])


def _block_lines(b: m.RuleBlock) -> list[str]:
    lines = [f"RuleBlock: {b.name}".rstrip()]
    if b.description:
        lines.append(f"  description: {b.description}")
    lines += ["  enabled: true", f"  conjunction: {_norm(b.conjunction, _TNORM_FLL)}",
              f"  disjunction: {_norm(b.disjunction, _SNORM_FLL)}",
              f"  implication: {_norm(b.implication, _TNORM_FLL)}",
              f"  activation: {_activation(b)}"]
    return lines + [line for r in b.rules for line in _rule_lines(r, b.activation)]


def _check_names(system: m.System) -> None:
    for v in (*system.inputs, *system.outputs):
        for name in (v.name, *(t.name for t in v.terms)):
            if identifier(name) != name or name in RESERVED:
                raise _write_error(f"'{name}' (in variable '{v.name}') is not a name FLL can "
                                   "use: letters, digits and _, and not a keyword or hedge")


def dumps(system: m.System) -> str:
    """Write a System as FLL text that fuzzylite 8 and :func:`loads` read back."""
    _check_names(system)
    lines = [f"Engine: {system.name}"]
    if system.description:
        lines.append(f"  description: {system.description}")
    for v in system.inputs:
        lines += _variable_lines(v, "InputVariable")
    for v in system.outputs:
        lines += _variable_lines(v, "OutputVariable")
    for b in system.blocks:
        lines += _block_lines(b)
    return "\n".join(lines) + "\n"


def write(system: m.System, path: str | Path) -> None:
    """Write a System to an ``.fll`` file."""
    Path(path).write_text(dumps(system), encoding="utf-8")
