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
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from fuzzylang import model as m
from fuzzylang.errors import FuzzyError, did_you_mean

#: fuzzylite term class -> (canonical shape, number of parameters or None for variable).
FLL_TERMS: dict[str, tuple[str, int | None]] = {
    "Triangle": ("triangle", 3),
    "Trapezoid": ("trapezoid", 4),
    "Rectangle": ("rectangle", 2),
    "Gaussian": ("gaussian", 2),
    "GaussianProduct": ("gaussian2", 4),
    "Bell": ("bell", 3),
    "Sigmoid": ("sigmoid", 2),
    "SigmoidDifference": ("sigmoid_difference", 4),
    "SigmoidProduct": ("sigmoid_product", 4),
    "SShape": ("s_shape", 2),
    "ZShape": ("z_shape", 2),
    "PiShape": ("pi_shape", 4),
    "Ramp": ("ramp", 2),
    "Spike": ("spike", 2),
    "Cosine": ("cosine", 2),
    "Concave": ("concave", 2),
    "Arc": ("arc", 2),
    "SemiEllipse": ("semi_ellipse", 2),
    "Binary": ("binary", 2),
    "Discrete": ("discrete", None),
    "Constant": ("constant", 1),
    "Linear": ("linear", None),
    "Function": ("function", None),
}
SHAPE_TO_FLL = {shape: name for name, (shape, _) in FLL_TERMS.items()}
#: Shapes without a height in FLL.
_NO_HEIGHT = {"constant", "linear", "function"}
#: Shapes whose FLL parameter order is ``left rising falling right``.
_SIGMOID_PAIRS = {"sigmoid_difference", "sigmoid_product"}

FLL_TNORMS = {
    "Minimum": "min",
    "AlgebraicProduct": "product",
    "BoundedDifference": "bounded_difference",
    "DrasticProduct": "drastic_product",
    "EinsteinProduct": "einstein_product",
    "HamacherProduct": "hamacher_product",
    "NilpotentMinimum": "nilpotent_min",
}
FLL_SNORMS = {
    "Maximum": "max",
    "AlgebraicSum": "probabilistic_sum",
    "BoundedSum": "bounded_sum",
    "DrasticSum": "drastic_sum",
    "EinsteinSum": "einstein_sum",
    "HamacherSum": "hamacher_sum",
    "NilpotentMaximum": "nilpotent_max",
    "NormalizedSum": "normalized_sum",
    "UnboundedSum": "unbounded_sum",
}
FLL_DEFUZZIFIERS = {
    "Centroid": "centroid",
    "Bisector": "bisector",
    "MeanOfMaximum": "mean_of_maximum",
    "SmallestOfMaximum": "smallest_of_maximum",
    "LargestOfMaximum": "largest_of_maximum",
    "WeightedAverage": "weighted_average",
    "WeightedSum": "weighted_sum",
}
FLL_ACTIVATIONS = {name.capitalize(): name for name in m.ACTIVATION_NAMES}
#: fuzzylite's integration resolution (number of midpoint-rule divisions).
FUZZYLITE_RESOLUTION = 1000
INTEGRAL_DEFUZZIFIERS = frozenset(m.DEFUZZIFIER_NAMES[:5])
_SUGENO_SHAPES = frozenset({"constant", "linear", "function"})
_COMPARATORS = ("<", "<=", "==", "!=", ">=", ">")
_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_UUCV_TAG = re.compile(r'#\s*uucv:\s*(\w+)(?:=("[^"]*"|\S+))?')


# --------------------------------------------------------------------------- reading


@dataclass
class _Line:
    """One ``key: value`` line: its number, the value's column and the uucv comment tags."""

    key: str
    value: str
    line: int
    column: int
    key_column: int = 1
    tags: dict[str, str] = field(default_factory=dict)


@dataclass
class _Section:
    kind: str
    head: _Line
    lines: list[_Line] = field(default_factory=list)


class _Reader:
    """Turns FLL text into a System; remembers the text for error messages."""

    def __init__(self, text: str, source: str) -> None:
        self.text_lines = text.splitlines()
        self.source = source

    # ---- errors
    def fail(self, message: str, line: int, column: int) -> FuzzyError:
        src = self.text_lines[line - 1] if 0 < line <= len(self.text_lines) else None
        return FuzzyError(message, path=self.source, line=line, column=column, source_line=src)

    def at(self, item: _Line, message: str, offset: int = 0) -> FuzzyError:
        """An error at ``offset`` characters into the line's value."""
        return self.fail(message, item.line, item.column + offset)

    def at_key(self, item: _Line, message: str) -> FuzzyError:
        """An error at the line's key."""
        return self.fail(message, item.line, item.key_column)

    # ---- lexing
    def sections(self) -> list[_Section]:
        out: list[_Section] = []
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
            item = _Line(key.strip(), value.strip(), number, column, key_col, tags)
            if item.key in _SECTIONS:
                out.append(_Section(item.key, item))
            elif not out:
                raise self.fail(f"'{item.key}' outside a section; expected 'Engine:'", number, 1)
            else:
                out[-1].lines.append(item)
        return out

    # ---- values
    def number(self, item: _Line, token: str, offset: int = 0) -> float:
        try:
            value = float(token)
        except ValueError:
            raise self.at(item, f"expected a number, got '{token}'", offset) from None
        # The model's dataclasses compare floats inside tuples, where NaN equals only the
        # same object: use the one math.nan so equal files give equal systems.
        return math.nan if math.isnan(value) else value

    def boolean(self, item: _Line) -> bool:
        if item.value in ("true", "false"):
            return item.value == "true"
        raise self.at(item, f"expected 'true' or 'false' for '{item.key}', got '{item.value}'")

    def pick(self, item: _Line, table: dict[str, str], what: str, allow_none: bool) -> str | None:
        name = item.value.split()[0] if item.value else "none"
        if name == "none" and allow_none:
            return None
        if name not in table:
            raise self.at(item, f"unknown {what} '{name}'{_suggest(name, table)}")
        return table[name]

    def range_of(self, item: _Line) -> tuple[float, float]:
        parts = item.value.split()
        if len(parts) != 2:
            raise self.at(item, f"expected 'range: low high', got '{item.value}'")
        return self.number(item, parts[0]), self.number(item, parts[1])

    # ---- terms
    def term(self, item: _Line) -> m.Term:
        parts = item.value.split(maxsplit=2)
        if len(parts) < 2:
            raise self.at(item, "expected 'term: name Type parameters'")
        name, kind = identifier(parts[0]), parts[1]
        kind_at = item.value.index(kind, len(parts[0]))
        if kind not in FLL_TERMS:
            raise self.at(item, f"unknown term type '{kind}'{_suggest(kind, FLL_TERMS)}",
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
        elif count is not None and shape not in _NO_HEIGHT and len(values) == count + 1:
            height = values.pop()
        if count is not None and len(values) != count:
            extra = "" if shape in _NO_HEIGHT else f" (or {count + 1} with a height)"
            raise self.at(item, f"term '{name}': {kind} takes {count} parameters{extra}, "
                          f"got {len(values)}", offset)
        if shape in _SIGMOID_PAIRS:
            values = [values[0], values[1], values[3], values[2]]
        return m.Term(name, shape, tuple(values), height=height, pos=pos)

    # ---- sections
    def input_variable(self, sec: _Section) -> m.InputVariable:
        keys = ("enabled", "range", "lock-range", "term", "description")
        return m.InputVariable(**self.variable_fields(sec, keys))

    def output_variable(self, sec: _Section) -> m.OutputVariable:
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

    def variable_fields(self, sec: _Section, allowed: tuple[str, ...]) -> dict:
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

    def defuzzifier(self, item: _Line, terms: list[m.Term]) -> tuple[str | None, int | None]:
        name = self.pick(item, FLL_DEFUZZIFIERS, "defuzzifier", True)
        parts = item.value.split()
        if name in INTEGRAL_DEFUZZIFIERS:
            if len(parts) > 2:
                raise self.at(item, f"expected '{parts[0]} [resolution]'")
            if len(parts) == 2:
                if not parts[1].isdigit() or int(parts[1]) < 1:
                    raise self.at(item, f"resolution must be a positive integer, got '{parts[1]}'",
                                  len(parts[0]) + 1)
                return name, int(parts[1])
            return name, None if "exact" in item.tags else FUZZYLITE_RESOLUTION
        if name is not None and len(parts) > 1:
            self.check_weighted_type(item, parts, terms)
        return name, None

    def check_weighted_type(self, item: _Line, parts: list[str], terms: list[m.Term]) -> None:
        kinds = {"TakagiSugeno", "Tsukamoto", "Automatic"}
        if len(parts) != 2 or parts[1] not in kinds:
            raise self.at(item, f"expected '{parts[0]} [TakagiSugeno|Tsukamoto|Automatic]'")
        inferred = _weighted_kind(terms)
        if parts[1] != "Automatic" and inferred and parts[1] != inferred:
            raise self.at(item, f"{parts[0]} {parts[1]} over {inferred} terms is not supported "
                          "(uucv infers the type from the terms)", len(parts[0]) + 1)

    def rule_block(self, sec: _Section, variables: dict[str, tuple[bool, m.InputVariable]]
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
                f["rules"].append(_RuleParser(self, item, variables).rule())
            else:
                raise self.at_key(item, f"'{item.key}' is not a key of RuleBlock")
        f["rules"] = tuple(f["rules"])
        return m.RuleBlock(**f) if enabled else None

    def activation(self, item: _Line) -> tuple[str, tuple]:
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


def identifier(name: str) -> str:
    """A name as fuzzylite imports it: letters, digits and ``_`` only, not starting with a
    digit (``my-var`` -> ``myvar``, ``2nd`` -> ``_2nd``)."""
    name = "".join(ch for ch in name if ch.isalnum() or ch == "_") or "_"
    return f"_{name}" if name[0].isdigit() else name


#: Words an FLL rule reads as keywords or hedges, so no variable or term may be named so.
RESERVED = frozenset({"if", "then", "and", "or", "is", "with", *m.HEDGE_NAMES})


def _pad_linear(var, n_inputs: int, reader: _Reader):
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


def _suggest(name: str, names) -> str:
    return did_you_mean(name, names) if name else ""


_TOKEN = re.compile(r"\(|\)|[^\s()]+")


class _RuleParser:
    """Recursive descent over one FLL rule: ``if A then B [with w]``; ``and`` binds tighter."""

    def __init__(self, reader: _Reader, item: _Line, variables) -> None:
        self.reader, self.item, self.variables = reader, item, variables
        self.tokens = [(t.group(), t.start()) for t in _TOKEN.finditer(item.value)]
        self.i = 0

    def peek(self) -> str | None:
        return self.tokens[self.i][0] if self.i < len(self.tokens) else None

    def fail(self, message: str) -> FuzzyError:
        offset = self.tokens[self.i][1] if self.i < len(self.tokens) else len(self.item.value)
        return self.reader.at(self.item, message, offset)

    def expect(self, word: str) -> None:
        if self.peek() != word:
            raise self.fail(f"expected '{word}', got '{self.peek() or 'end of rule'}'")
        self.i += 1

    def pos(self) -> m.Pos:
        offset = self.tokens[self.i][1] if self.i < len(self.tokens) else len(self.item.value)
        return m.Pos(self.item.line, self.item.column + offset)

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
            weight = self.reader.number(self.item, self.peek(), self.tokens[self.i][1])
            self.i += 1
        if self.peek() is not None:
            raise self.fail(f"unexpected '{self.peek()}' after the rule")
        return m.Rule(antecedent, tuple(consequents), weight, pos=pos)

    def disjunction(self) -> m.Expr:
        left = self.conjunction()
        while self.peek() == "or":
            pos = self.pos()
            self.i += 1
            left = m.Connective("or", left, self.conjunction(), pos=pos)
        return left

    def conjunction(self) -> m.Expr:
        left = self.atom()
        while self.peek() == "and":
            pos = self.pos()
            self.i += 1
            left = m.Connective("and", left, self.atom(), pos=pos)
        return left

    def atom(self) -> m.Expr:
        if self.peek() == "(":
            self.i += 1
            inner = self.disjunction()
            self.expect(")")
            return inner
        return self.proposition(outputs_only=False)

    def proposition(self, *, outputs_only: bool) -> m.Is:
        pos, name = self.pos(), self.peek()
        entry = self.variables.get(name or "")
        if entry is None or (outputs_only and not entry[0]):
            pool = [n for n, (out, _) in self.variables.items() if out or not outputs_only]
            what = "output variable" if outputs_only else "variable"
            raise self.fail(f"unknown {what} '{name or 'end of rule'}'{_suggest(name or '', pool)}")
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
        terms = [t.name for t in variable.terms]
        if self.peek() not in terms:
            got = self.peek() or "end of rule"
            raise self.fail(f"unknown term '{got}' of variable '{variable.name}'"
                            f"{_suggest(got, terms)}")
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


def loads(text: str, source: str = "<string>") -> m.System:
    """Parse FLL text into a System; raises FuzzyError with ``source:line:column``."""
    return _Reader(text.removeprefix("\ufeff"), source).system()


def read(path: str | Path) -> m.System:
    """Read an ``.fll`` file into a System; raises FuzzyError (also for an unreadable file)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise FuzzyError(f"cannot read: {reason}", path=str(path)) from None
    return loads(text, source=str(path))


# --------------------------------------------------------------------------- writing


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
    if t.shape in _SIGMOID_PAIRS:
        params = [params[0], params[1], params[3], params[2]]
    if t.height != 1.0:
        if t.shape in _NO_HEIGHT:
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
    """Infix text of an antecedent; parentheses keep the tree (``and`` binds tighter, both
    operators are left-associative, as in fuzzylite)."""
    if isinstance(e, m.Is):
        return _prop(e)
    left, right = _expr(e.left), _expr(e.right)
    if isinstance(e.left, m.Connective) and e.left.op == "or" and e.op == "and":
        left = f"({left})"
    if isinstance(e.right, m.Connective) and (e.right.op == e.op or e.right.op == "or"):
        right = f"({right})"
    return f"{left} {e.op} {right}"


def _rule_lines(r: m.Rule, activation: str) -> list[str]:
    """One FLL rule, or (General activation) one per conclusion when fuzzylite's carried
    consequent hedges (see :func:`accumulate_hedges`) cannot express the model's."""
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
