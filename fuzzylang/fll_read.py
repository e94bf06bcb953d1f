"""The FLL reader: FLL text -> :class:`fuzzylang.model.System` with fuzzylite's semantics.

See :mod:`fuzzylang.fll` (the public facade) for the mapping and fuzzylite's defaults it
applies; rule lines are parsed by :mod:`fuzzylang.fll_rules`.  Errors raise
:class:`fuzzylang.errors.FuzzyError` with ``file:line:column``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from fuzzylang import model as m
from fuzzylang.errors import FuzzyError
from fuzzylang.fll_rules import RuleParser
from fuzzylang.fll_spec import (
    FLL_ACTIVATIONS,
    FLL_DEFUZZIFIERS,
    FLL_SNORMS,
    FLL_TERMS,
    FLL_TNORMS,
    FUZZYLITE_RESOLUTION,
    INTEGRAL_DEFUZZIFIERS,
    NO_HEIGHT,
    SIGMOID_PAIRS,
    identifier,
    suggest,
    swap_sigmoid_pair,
)
from fuzzylang.limits import MAX_RESOLUTION, resolution_message
from fuzzylang.resolve_terms import sigma_problem

_SUGENO_SHAPES = frozenset({"constant", "linear", "function"})
_COMPARATORS = ("<", "<=", "==", "!=", ">=", ">")
_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_UUCV_TAG = re.compile(r'#\s*uucv:\s*(\w+)(?:=("[^"]*"|\S+))?')


@dataclass
class Line:
    """One ``key: value`` line: its number, the value's column and the uucv comment tags."""

    key: str
    value: str
    line: int
    column: int
    key_column: int = 1
    tags: dict[str, str] = field(default_factory=dict)


@dataclass
class Section:
    """One section: its kind, its head line (``kind: name``) and the lines under it."""

    kind: str
    head: Line
    lines: list[Line] = field(default_factory=list)


class Reader:
    """Turns FLL text into a System; remembers the text for error messages."""

    def __init__(self, text: str, source: str) -> None:
        self.text_lines = text.splitlines()
        self.source = source
        self.term_names: dict[str, frozenset[str]] = {}  # shared by every rule's parser

    # ---- errors
    def fail(self, message: str, line: int, column: int) -> FuzzyError:
        src = self.text_lines[line - 1] if 0 < line <= len(self.text_lines) else None
        return FuzzyError(message, path=self.source, line=line, column=column, source_line=src)

    def at(self, item: Line, message: str, offset: int = 0) -> FuzzyError:
        """An error at ``offset`` characters into the line's value."""
        return self.fail(message, item.line, item.column + offset)

    def at_key(self, item: Line, message: str) -> FuzzyError:
        """An error at the line's key."""
        return self.fail(message, item.line, item.key_column)

    # ---- lexing
    def sections(self) -> list[Section]:
        out: list[Section] = []
        for number, raw in enumerate(self.text_lines, start=1):
            body, _, comment = raw.partition("#")
            if not body.strip():
                continue
            key, sep, value = body.partition(":")
            if not sep:
                col = len(body) - len(body.lstrip()) + 1
                raise self.fail("expected 'key: value'", number, col)
            column = len(key) + 2 + (len(value) - len(value.lstrip()))
            tags = {t: (v or "").strip('"') for t, v in _UUCV_TAG.findall("#" + comment)
                    } if comment else {}
            key_col = len(key) - len(key.lstrip()) + 1
            item = Line(key.strip(), value.strip(), number, column, key_col, tags)
            if item.key in _SECTIONS:
                out.append(Section(item.key, item))
            elif not out:
                raise self.fail(f"'{item.key}' outside a section; expected 'Engine:'", number, 1)
            else:
                out[-1].lines.append(item)
        return out

    # ---- values
    def number(self, item: Line, token: str, offset: int = 0) -> float:
        try:
            value = float(token)
        except ValueError:
            raise self.at(item, f"expected a number, got '{token}'", offset) from None
        # The model's dataclasses compare floats inside tuples, where NaN equals only the
        # same object: use the one math.nan so equal files give equal systems.
        return math.nan if math.isnan(value) else value

    def boolean(self, item: Line) -> bool:
        if item.value in ("true", "false"):
            return item.value == "true"
        raise self.at(item, f"expected 'true' or 'false' for '{item.key}', got '{item.value}'")

    def pick(self, item: Line, table: dict[str, str], what: str, allow_none: bool) -> str | None:
        name = item.value.split()[0] if item.value else "none"
        if name == "none" and allow_none:
            return None
        if name not in table:
            raise self.at(item, f"unknown {what} '{name}'{suggest(name, table)}")
        return table[name]

    def range_of(self, item: Line) -> tuple[float, float]:
        parts = item.value.split()
        if len(parts) != 2:
            raise self.at(item, f"expected 'range: low high', got '{item.value}'")
        return self.number(item, parts[0]), self.number(item, parts[1])

    # ---- terms
    def term(self, item: Line) -> m.Term:
        parts = item.value.split(maxsplit=2)
        if len(parts) < 2:
            raise self.at(item, "expected 'term: name Type parameters'")
        name, kind = identifier(parts[0]), parts[1]
        kind_at = item.value.index(kind, len(parts[0]))
        if kind not in FLL_TERMS:
            raise self.at(item, f"unknown term type '{kind}'{suggest(kind, FLL_TERMS)}",
                          kind_at)
        shape, count = FLL_TERMS[kind]
        rest = parts[2] if len(parts) > 2 else ""
        pos = m.Pos(item.line, item.column)
        if shape == "function":
            if not rest:
                raise self.at(item, f"term '{name}': Function needs a formula")
            return m.Term(name, shape, (), formula=rest, pos=pos)
        tokens = list(re.finditer(r"\S+", item.value[kind_at + len(kind):]))
        offset = kind_at + len(kind) + (tokens[0].start() if tokens else 0)
        values = [self.number(item, t.group(), kind_at + len(kind) + t.start()) for t in tokens]
        height = 1.0
        if shape == "discrete":
            if len(values) % 2:
                height = values.pop()
            if len(values) < 2:
                raise self.at(item, f"term '{name}': Discrete needs x y pairs", offset)
        elif count is not None and shape not in NO_HEIGHT and len(values) == count + 1:
            height = values.pop()
        if count is not None and len(values) != count:
            extra = "" if shape in NO_HEIGHT else f" (or {count + 1} with a height)"
            raise self.at(item, f"term '{name}': {kind} takes {count} parameters{extra}, "
                          f"got {len(values)}", offset)
        problem = sigma_problem(shape, values)
        if problem is not None:
            index, message = problem
            raise self.at(item, f"term '{name}': {message}",
                          kind_at + len(kind) + tokens[index].start())
        if shape in SIGMOID_PAIRS:
            values = swap_sigmoid_pair(values)
        return m.Term(name, shape, tuple(values), height=height, pos=pos)

    # ---- sections
    def input_variable(self, sec: Section) -> m.InputVariable:
        keys = ("enabled", "range", "lock-range", "term", "description")
        return m.InputVariable(**self.variable_fields(sec, keys))

    def output_variable(self, sec: Section) -> m.OutputVariable:
        keys = ("enabled", "range", "lock-range", "term", "description", "aggregation",
                "defuzzifier", "default", "lock-previous")
        f = self.variable_fields(sec, keys)
        f.update(aggregation=None, defuzzifier=None, resolution=None, default=math.nan,
                 lock_previous=False)
        for item in sec.lines:
            if item.key == "aggregation":
                f["aggregation"] = self.pick(item, FLL_SNORMS, "aggregation s-norm", True)
            elif item.key == "default":
                f["default"] = self.number(item, item.value)
            elif item.key == "lock-previous":
                f["lock_previous"] = self.boolean(item)
            elif item.key == "defuzzifier":
                f["defuzzifier"], f["resolution"] = self.defuzzifier(item, f["terms"])
        if f["defuzzifier"] is None:
            raise self.at(sec.head, f"output variable '{f['name']}' has no defuzzifier")
        return m.OutputVariable(**f)

    def variable_fields(self, sec: Section, allowed: tuple[str, ...]) -> dict:
        f: dict = {"name": identifier(sec.head.value), "lo": math.nan, "hi": math.nan, "terms": [],
                   "unit": sec.head.tags.get("unit") or None, "lock_range": False,
                   "pos": m.Pos(sec.head.line, sec.head.column)}
        if not f["name"]:
            raise self.at(sec.head, f"{sec.kind} needs a name")
        has_range = False
        for item in sec.lines:
            if item.key not in allowed:
                raise self.at_key(item, f"'{item.key}' is not a key of {sec.kind}")
            if item.key == "enabled" and not self.boolean(item):
                raise self.at(item, f"variable '{f['name']}' is disabled; uucv does not support "
                              "disabled variables (remove it or enable it)")
            elif item.key == "range":
                f["lo"], f["hi"] = self.range_of(item)
                has_range = True
            elif item.key == "lock-range":
                f["lock_range"] = self.boolean(item)
            elif item.key == "description":
                f["description"] = item.value
            elif item.key == "term":
                f["terms"].append(self.term(item))
        if not has_range:
            raise self.at(sec.head, f"variable '{f['name']}' has no 'range: low high'")
        f["terms"] = _last_of_each_name(f["terms"])
        return f

    def defuzzifier(self, item: Line, terms: list[m.Term]) -> tuple[str | None, int | None]:
        name = self.pick(item, FLL_DEFUZZIFIERS, "defuzzifier", True)
        parts = item.value.split()
        if name in INTEGRAL_DEFUZZIFIERS:
            if len(parts) > 2:
                raise self.at(item, f"expected '{parts[0]} [resolution]'")
            if len(parts) == 2:
                if not parts[1].isdigit() or (len(parts[1]) < 12 and int(parts[1]) < 1):
                    raise self.at(item, f"resolution must be a positive integer, got '{parts[1]}'",
                                  len(parts[0]) + 1)
                if len(parts[1]) >= 12 or int(parts[1]) > MAX_RESOLUTION:
                    raise self.at(item, resolution_message(parts[1]), len(parts[0]) + 1)
                return name, int(parts[1])
            return name, None if "exact" in item.tags else FUZZYLITE_RESOLUTION
        if name is not None and len(parts) > 1:
            self.check_weighted_type(item, parts, terms)
        return name, None

    def check_weighted_type(self, item: Line, parts: list[str], terms: list[m.Term]) -> None:
        kinds = {"TakagiSugeno", "Tsukamoto", "Automatic"}
        if len(parts) != 2 or parts[1] not in kinds:
            raise self.at(item, f"expected '{parts[0]} [TakagiSugeno|Tsukamoto|Automatic]'")
        inferred = _weighted_kind(terms)
        if parts[1] != "Automatic" and inferred and parts[1] != inferred:
            raise self.at(item, f"{parts[0]} {parts[1]} over {inferred} terms is not supported "
                          "(uucv infers the type from the terms)", len(parts[0]) + 1)

    def rule_block(self, sec: Section, variables: dict[str, tuple[bool, m.InputVariable]]
                   ) -> m.RuleBlock | None:
        f: dict = {"name": sec.head.value, "conjunction": None, "disjunction": None,
                   "implication": None, "activation": "general", "activation_param": (),
                   "rules": [], "pos": m.Pos(sec.head.line, sec.head.column)}
        enabled = True
        for item in sec.lines:
            if item.key == "enabled":
                enabled = self.boolean(item)
            elif item.key == "description":
                f["description"] = item.value
            elif item.key in ("conjunction", "implication"):
                f[item.key] = self.pick(item, FLL_TNORMS, "t-norm", True)
            elif item.key == "disjunction":
                f[item.key] = self.pick(item, FLL_SNORMS, "s-norm", True)
            elif item.key == "activation":
                f["activation"], f["activation_param"] = self.activation(item)
            elif item.key == "rule":
                f["rules"].append(self.rule(item, variables))
            else:
                raise self.at_key(item, f"'{item.key}' is not a key of RuleBlock")
        f["rules"] = tuple(f["rules"])
        return m.RuleBlock(**f) if enabled else None

    def rule(self, item: Line, variables) -> m.Rule:
        def error(message: str, offset: int) -> FuzzyError:
            return self.at(item, message, offset)

        return RuleParser(item.value, line=item.line, column=item.column, variables=variables,
                          error=error, term_names=self.term_names).rule()

    def activation(self, item: Line) -> tuple[str, tuple]:
        name = self.pick(item, FLL_ACTIVATIONS, "activation", True) or "general"
        params = item.value.split()[1:]
        off = len(item.value.split()[0]) + 1 if item.value else 0
        if name in ("first", "last"):
            if len(params) not in (0, 2):
                raise self.at(item, f"expected '{item.value.split()[0]} rules threshold'", off)
            values = params or ["1", "0.0"]
            return name, (self.number(item, values[0], off), self.number(item, values[1], off))
        if name in ("highest", "lowest"):
            if len(params) > 1:
                raise self.at(item, f"expected '{item.value.split()[0]} [rules]'", off)
            return name, (self.number(item, params[0] if params else "1", off),)
        if name == "threshold":
            values = params or [">", "0.0"]
            if len(values) != 2 or values[0] not in _COMPARATORS:
                raise self.at(item, "expected 'Threshold comparator value' "
                              "(e.g. 'Threshold >= 0.5')", off)
            return name, (values[0], self.number(item, values[1], off))
        if params:
            raise self.at(item, f"activation '{item.value.split()[0]}' takes no parameters", off)
        return name, ()

    def system(self) -> m.System:
        secs = self.sections()
        if not secs or secs[0].kind != "Engine":
            raise self.fail("expected 'Engine: name' first", 1, 1)
        engine, name, description = secs[0], secs[0].head.value, None
        for item in engine.lines:
            if item.key != "description":
                raise self.at_key(item, f"'{item.key}' is not a key of Engine")
            description = item.value
        inputs, outputs, pending = [], [], []
        for sec in secs[1:]:
            if sec.kind == "Engine":
                raise self.at_key(sec.head, "a second 'Engine:' section")
            if sec.kind == "InputVariable":
                inputs.append(self.input_variable(sec))
            elif sec.kind == "OutputVariable":
                outputs.append(self.output_variable(sec))
            else:
                pending.append(sec)
        inputs = [_pad_linear(v, len(inputs), self) for v in inputs]
        outputs = [_pad_linear(v, len(inputs), self) for v in outputs]
        variables = {v.name: (False, v) for v in inputs} | {v.name: (True, v) for v in outputs}
        blocks = [b for b in (self.rule_block(s, variables) for s in pending) if b is not None]
        return m.System(name=name, kind=_kind(outputs), inputs=tuple(inputs),
                        outputs=tuple(outputs), blocks=tuple(blocks), description=description,
                        source=self.source)


def _last_of_each_name(terms: list[m.Term]) -> tuple[m.Term, ...]:
    """fuzzylite looks terms up in a name -> term dict, so of several terms with one name
    only the last is ever used (MATLAB exports such as juggler.fll do this); keep that one."""
    last = {t.name: i for i, t in enumerate(terms)}
    return tuple(t for i, t in enumerate(terms) if last[t.name] == i)


def _pad_linear(var, n_inputs: int, reader: Reader):
    """Append fuzzylite's implicit ``k = 0`` to Linear terms given one coefficient per input."""
    terms = []
    for t in var.terms:
        if t.shape == "linear":
            if len(t.params) == n_inputs:
                t = replace(t, params=t.params + (0.0,))
            elif len(t.params) != n_inputs + 1:
                raise reader.fail(f"term '{t.name}': Linear needs {n_inputs} coefficients "
                                  f"(+1 constant), got {len(t.params)}", t.pos.line, t.pos.column)
        terms.append(t)
    return replace(var, terms=tuple(terms))


def _weighted_kind(terms) -> str | None:
    """'TakagiSugeno', 'Tsukamoto', or None when the terms mix both (or there are none)."""
    kinds = {"TakagiSugeno" if t.shape in _SUGENO_SHAPES else "Tsukamoto" for t in terms}
    return kinds.pop() if len(kinds) == 1 else None


def _kind(outputs) -> m.SystemKind:
    kinds = set()
    for v in outputs:
        if v.defuzzifier in INTEGRAL_DEFUZZIFIERS:
            kinds.add("mamdani")
        else:
            kinds.add("sugeno" if _weighted_kind(v.terms) == "TakagiSugeno" else "tsukamoto")
    return kinds.pop() if len(kinds) == 1 else ("hybrid" if kinds else "mamdani")


def loads(text: str, source: str = "<string>") -> m.System:
    """Parse FLL text into a System; raises FuzzyError with ``source:line:column``."""
    return Reader(text.removeprefix("\ufeff"), source).system()


def read(path: str | Path) -> m.System:
    """Read an ``.fll`` file into a System; raises FuzzyError (also for an unreadable file)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise FuzzyError(f"cannot read: {reason}", path=str(path)) from None
    return loads(text, source=str(path))
