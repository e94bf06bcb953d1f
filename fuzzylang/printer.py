"""``dumps(System) -> str``: print a system as .fz text that reads back equal.

``fuzzylang.loads(dumps(system)) == system`` for every system the resolver accepts (use
``strict=False`` for systems it accepts only then).  Every operator setting is written out,
so the file does not depend on kind-dependent defaults.  Numbers are printed with ``repr``
(the shortest text that reads back as the same float).  A rule block whose rules are exactly
a row-by-row walk of a two-input grid (``if A is a and B is b then O is o``, weight 1, no
hedges) is printed as a rule table; any other block one rule per line.  Names that are not
plain identifiers, or that are keywords, are back-quoted.
"""

from __future__ import annotations

import math
import re

from fuzzylang import model as m
from fuzzylang.errors import FuzzyError
from fuzzylang.resolve_terms import check_term_params

__all__ = ["dumps", "needs_lenient", "KEYWORDS"]

#: Words the grammar uses as keywords; names spelled like them are back-quoted.
KEYWORDS = frozenset(
    "system kind description lenient input output in unit lock range previous aggregation "
    "defuzzifier "
    "resolution default height rules and or implication activation if then is with table"
    .split())

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_INDENT = "    "


def dumps(system: m.System) -> str:
    """The .fz text of ``system``; raises FuzzyError for names that cannot be written."""
    parts = [_system(system)]
    parts += [_variable(v, "input") for v in system.inputs]
    parts += [_variable(v, "output") for v in system.outputs]
    parts += [_block(b, system) for b in system.blocks]
    return "\n\n".join("\n".join(p) for p in parts) + "\n"


def _name(name: str) -> str:
    if _IDENT.match(name) and name not in KEYWORDS:
        return name
    if not name or "`" in name or "\n" in name or "\r" in name:
        raise FuzzyError(f"cannot write the name {name!r} in .fz (empty, or holds a back-quote "
                         "or a line break)", path="<dumps>")
    return f"`{name}`"


def _num(x: float) -> str:
    return repr(float(x))


def _str(text: str) -> str:
    body = (text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
            .replace("\r", "\\r").replace("\t", "\\t"))
    return f'"{body}"'


def _op(name: str | None) -> str:
    return "none" if name is None else name


def _system(system: m.System) -> list[str]:
    lines = [f"system {_name(system.name)}", f"{_INDENT}kind {system.kind}"]
    if system.description is not None:
        lines.append(f"{_INDENT}description {_str(system.description)}")
    if needs_lenient(system):
        lines.append(f"{_INDENT}lenient")
    return lines


def needs_lenient(system: m.System) -> bool:
    """Whether ``system`` passes only fuzzylite's looser checks (see fuzzylang.resolve)."""
    n_inputs = len(system.inputs)
    for v in system.inputs + system.outputs:
        if v.lo == v.hi or not v.terms:
            return True
        for t in v.terms:
            if t.shape == "function":
                continue
            loose = check_term_params(t.shape, t.params, v.lo, v.hi, n_inputs=n_inputs,
                                      strict=False)
            if loose is None and check_term_params(t.shape, t.params, v.lo, v.hi,
                                                   n_inputs=n_inputs, strict=True):
                return True
    outputs = set(system.output_names)
    return any(_mentions(r.antecedent, outputs) for r in system.rules)


def _mentions(e: m.Expr, names: set[str]) -> bool:
    if isinstance(e, m.Is):
        return e.variable in names
    return _mentions(e.left, names) or _mentions(e.right, names)


def _variable(v: m.InputVariable | m.OutputVariable, role: str) -> list[str]:
    unit = f" unit {_str(v.unit)}" if v.unit is not None else ""
    lines = [f"{role} {_name(v.name)} in [{_num(v.lo)}, {_num(v.hi)}]{unit}"]
    if v.description is not None:
        lines.append(f"{_INDENT}description {_str(v.description)}")
    if isinstance(v, m.OutputVariable):
        lines.append(f"{_INDENT}aggregation {_op(v.aggregation)}")
        resolution = f" resolution {v.resolution}" if v.resolution is not None else ""
        lines.append(f"{_INDENT}defuzzifier {v.defuzzifier}{resolution}")
        if not math.isnan(v.default):
            lines.append(f"{_INDENT}default {_num(v.default)}")
        if v.lock_previous:
            lines.append(f"{_INDENT}lock previous")
    if v.lock_range:
        lines.append(f"{_INDENT}lock range")
    width = max((len(_name(t.name)) for t in v.terms), default=0)
    lines += [f"{_INDENT}{_name(t.name).ljust(width)} = {_term(t)}" for t in v.terms]
    return lines


def _term(t: m.Term) -> str:
    if t.shape == "function":
        args = _str(t.formula or "")
    elif t.shape == "discrete":
        p = t.params
        args = ", ".join(f"({_num(p[i])}, {_num(p[i + 1])})" for i in range(0, len(p) - 1, 2))
    else:
        args = ", ".join(_num(p) for p in t.params)
    height = f" height {_num(t.height)}" if t.height != 1.0 else ""
    return f"{t.shape}({args}){height}"


def _block(b: m.RuleBlock, system: m.System) -> list[str]:
    lines = ["rules" + (f" {_name(b.name)}" if b.name else "")]
    if b.description is not None:
        lines.append(f"{_INDENT}description {_str(b.description)}")
    lines.append(f"{_INDENT}and {_op(b.conjunction)}")
    lines.append(f"{_INDENT}or {_op(b.disjunction)}")
    lines.append(f"{_INDENT}implication {_op(b.implication)}")
    params = "".join(f" {p}" if isinstance(p, str) else f" {_num(p)}" for p in b.activation_param)
    lines.append(f"{_INDENT}activation {b.activation}{params}")
    table = _table(b, system)
    if table is not None:
        return lines + table
    return lines + [f"{_INDENT}{_rule(r)}" for r in b.rules]


def _rule(r: m.Rule) -> str:
    then = " and ".join(_prop(c) for c in r.consequents)
    weight = f" with {_num(r.weight)}" if r.weight != 1.0 else ""
    return f"if {_expr(r.antecedent)} then {then}{weight}"


def _prop(p: m.Is) -> str:
    words = list(p.hedges) + ([_name(p.term)] if p.term else [])
    return f"{_name(p.variable)} is {' '.join(words)}"


def _expr(e: m.Expr) -> str:
    return m.infix(e, _prop)


# ---- rule tables ------------------------------------------------------------------------

def _grid_cell(r: m.Rule) -> tuple[str, str, str, str, str, str] | None:
    """(row var, row term, column var, column term, output, output term) of a plain rule."""
    a, cons = r.antecedent, r.consequents
    if r.weight != 1.0 or len(cons) != 1 or cons[0].hedges or not cons[0].term:
        return None
    if not (isinstance(a, m.Connective) and a.op == "and"):
        return None
    left, right = a.left, a.right
    if not (isinstance(left, m.Is) and isinstance(right, m.Is)):
        return None
    if left.hedges or right.hedges or not left.term or not right.term:
        return None
    if left.variable == right.variable:
        return None
    return left.variable, left.term, right.variable, right.term, cons[0].variable, cons[0].term


def _table(b: m.RuleBlock, system: m.System) -> list[str] | None:
    """The block as a rule table, or None when its rules are not a row-major grid walk."""
    cells = [_grid_cell(r) for r in b.rules]
    if len(cells) < 4 or any(c is None for c in cells):
        return None
    row_var, col_var, out = cells[0][0], cells[0][2], cells[0][4]
    if any((c[0], c[2], c[4]) != (row_var, col_var, out) for c in cells):
        return None
    variables = {v.name: v for v in system.inputs + system.outputs}
    if row_var not in variables or col_var not in variables:
        return None
    rows = [t.name for t in variables[row_var].terms if any(c[1] == t.name for c in cells)]
    cols = [t.name for t in variables[col_var].terms if any(c[3] == t.name for c in cells)]
    grid = {(c[1], c[3]): c[5] for c in cells}
    walk = [(r, c) for r in rows for c in cols if (r, c) in grid]
    if len(rows) < 2 or len(cols) < 2 or walk != [(c[1], c[3]) for c in cells]:
        return None
    table = [[f"{_name(row_var)} \\ {_name(col_var)}"] + [_name(c) for c in cols]]
    table += [[_name(r)] + [_name(grid[r, c]) if (r, c) in grid else "-" for c in cols]
              for r in rows]
    widths = [max(len(row[i]) for row in table) for i in range(len(table[0]))]
    body = [_INDENT * 2 + "  ".join(w.ljust(n) for w, n in zip(row, widths, strict=True)).rstrip()
            for row in table]
    return [f"{_INDENT}table {_name(out)}"] + body
