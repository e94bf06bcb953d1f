"""Syntax tree -> :class:`fuzzylang.model.System`: names to objects, every semantic error here.

The resolver maps the DSL's spellings (and friendly aliases such as ``prod``, ``probor``,
``lukasiewicz``, ``trimf``, ``cog``, fuzzylite's CamelCase names) onto the model's canonical
names, expands rule tables into rules, fills the documented defaults, and checks everything
the grammar cannot: duplicate names, term parameters, ranges, rules naming unknown variables
or terms, the system kind against its output terms and defuzzifiers, empty systems.

``strict=True`` (the default) also rejects what fuzzylite tolerates but is almost always a
mistake in a hand-written file: term points outside their variable's range, outputs used in
rule conditions (fuzzylite's chaining), variables without terms and one-point ranges
``[a, a]``.  ``strict=False``, or a ``lenient`` line in the file's ``system`` section,
accepts them, for files converted from fuzzylite (all 61 of pyfuzzylite's examples load that
way; ``fuzzylang.dumps`` writes ``lenient`` when a system needs it).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

from fuzzylang import model as m
from fuzzylang import syntax as s
from fuzzylang.errors import FuzzyError, did_you_mean
from fuzzylang.formula import FormulaError, compile_formula
from fuzzylang.limits import MAX_RESOLUTION, resolution_message
from fuzzylang.resolve_rules import Scope, resolve_block
from fuzzylang.resolve_terms import check_term_params

__all__ = ["resolve", "canonical_key", "ALIASES"]

KINDS = ("mamdani", "sugeno", "tsukamoto", "hybrid")
INTEGRAL = frozenset(m.DEFUZZIFIER_NAMES[:5])
WEIGHTED = frozenset(m.DEFUZZIFIER_NAMES[5:])
SUGENO_SHAPES = frozenset({"constant", "linear", "function"})
MONOTONIC_SHAPES = frozenset({"ramp", "sigmoid", "s_shape", "z_shape", "concave", "function"})

#: Friendly spellings (after :func:`canonical_key`) -> canonical names, per name family.
ALIASES: dict[str, dict[str, str]] = {
    "kind": {"takagi_sugeno": "sugeno", "tsk": "sugeno"},
    "t-norm": {
        "minimum": "min", "prod": "product", "algebraic_product": "product",
        "lukasiewicz": "bounded_difference", "bounded": "bounded_difference",
        "bdif": "bounded_difference", "drastic": "drastic_product",
        "einstein": "einstein_product", "hamacher": "hamacher_product",
        "nilpotent": "nilpotent_min", "nilpotent_minimum": "nilpotent_min",
    },
    "s-norm": {
        "maximum": "max", "probor": "probabilistic_sum", "algebraic_sum": "probabilistic_sum",
        "asum": "probabilistic_sum", "lukasiewicz": "bounded_sum", "bounded": "bounded_sum",
        "bsum": "bounded_sum", "drastic": "drastic_sum", "einstein": "einstein_sum",
        "hamacher": "hamacher_sum", "nilpotent": "nilpotent_max",
        "nilpotent_maximum": "nilpotent_max", "nsum": "normalized_sum", "sum": "unbounded_sum",
    },
    "defuzzifier": {
        "cog": "centroid", "center_of_gravity": "centroid", "coa": "bisector",
        "mom": "mean_of_maximum", "som": "smallest_of_maximum", "lom": "largest_of_maximum",
        "lm": "smallest_of_maximum", "rm": "largest_of_maximum", "wtaver": "weighted_average",
        "cogs": "weighted_average", "wtsum": "weighted_sum",
    },
    "shape": {
        "trimf": "triangle", "triangular": "triangle", "trapmf": "trapezoid",
        "trapezoidal": "trapezoid", "rectangular": "rectangle", "gaussmf": "gaussian",
        "gauss2mf": "gaussian2", "gaussian_product": "gaussian2", "gbellmf": "bell",
        "generalized_bell": "bell", "sigmf": "sigmoid", "dsigmf": "sigmoid_difference",
        "psigmf": "sigmoid_product", "smf": "s_shape", "zmf": "z_shape", "pimf": "pi_shape",
    },
    "hedge": {}, "activation": {},
}

_CANONICAL = {
    "kind": KINDS, "t-norm": m.TNORM_NAMES, "s-norm": m.SNORM_NAMES,
    "defuzzifier": m.DEFUZZIFIER_NAMES, "shape": tuple(m.TERM_SHAPES),
    "hedge": m.HEDGE_NAMES, "activation": m.ACTIVATION_NAMES,
}
_OTHER_FAMILY = {"t-norm": "s-norm", "s-norm": "t-norm"}


def canonical_key(word: str) -> str:
    """The lookup key of a spelling: ``AlgebraicProduct`` -> ``algebraic_product``,
    ``SShape`` -> ``s_shape``, ``COG`` -> ``cog``."""
    word = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", word)
    word = re.sub(r"(?<=[A-Z])(?=[A-Z][a-z])", "_", word)
    return word.replace("-", "_").lower()


@dataclass(frozen=True)
class _Context:
    """Where the text came from, to turn a position into a FuzzyError."""

    source: str
    lines: tuple[str, ...]
    strict: bool
    variable_names: tuple[str, ...] = ()

    def error(self, pos: m.Pos | None, message: str) -> FuzzyError:
        if pos is None:
            return FuzzyError(message, path=self.source)
        line = self.lines[pos.line - 1].rstrip("\r") if 0 < pos.line <= len(self.lines) else ""
        return FuzzyError(message, path=self.source, line=pos.line, column=pos.column,
                          source_line=line)

    def lookup(self, word: s.Name, family: str, *, allow_none: bool = False) -> str | None:
        """The canonical name ``word`` spells in ``family``; raises with a suggestion."""
        key = canonical_key(word.text)
        if allow_none and key == "none":
            return None
        names, aliases = _CANONICAL[family], ALIASES[family]
        if key in names:
            return key
        if key in aliases:
            return aliases[key]
        other = _OTHER_FAMILY.get(family)
        if other and (key in _CANONICAL[other] or key in ALIASES[other]):
            raise self.error(word.pos, f"'{word.text}' is {_article(other)}, not "
                             f"{_article(family)}; "
                             f"{family}s are {', '.join(names)}")
        pool = list(names) + list(aliases) + (["none"] if allow_none else [])
        raise self.error(word.pos, f"unknown {family} '{word.text}'{did_you_mean(word.text, pool)}")


def _article(family: str) -> str:
    return f"an {family}" if family[0] in "aeios" else f"a {family}"


def resolve(doc: s.Document, text: str, source: str = "<string>", *, strict: bool = True
            ) -> m.System:
    """Build the :class:`~fuzzylang.model.System` a parsed document describes; raises FuzzyError."""
    variables = [sec for sec in doc.sections if isinstance(sec, s.VariableDecl)]
    ctx = _Context(source, tuple(text.split("\n")), strict, tuple(v.name.text for v in variables))
    settings = _settings(ctx, doc.system.settings, {"kind", "description", "lenient"}, "system")
    if "lenient" in settings:
        ctx = replace(ctx, strict=False)
    kind = ctx.lookup(settings["kind"].value, "kind") if "kind" in settings else "mamdani"
    _check_unique(ctx, [v.name for v in variables], "variable")
    inputs = tuple(_input(ctx, v) for v in variables if v.role == "input")
    outputs = tuple(_output(ctx, v, kind, len(inputs)) for v in variables if v.role == "output")
    blocks_syn = [sec for sec in doc.sections if isinstance(sec, s.BlockDecl)]
    _check_unique(ctx, [b.name for b in blocks_syn if b.name is not None], "rule block")
    system_pos = doc.system.pos
    if not inputs:
        raise ctx.error(system_pos, "the system has no inputs (add an 'input' section)")
    if not outputs:
        raise ctx.error(system_pos, "the system has no outputs (add an 'output' section)")
    if not blocks_syn:
        raise ctx.error(system_pos, "the system has no rules (add a 'rules' section)")
    scope = Scope(ctx, {v.name: v for v in inputs}, {v.name: v for v in outputs})
    blocks = tuple(_block(scope, b, kind) for b in blocks_syn)
    description = _text(settings.get("description"))
    return m.System(name=doc.system.name.text, kind=kind, inputs=inputs, outputs=outputs,
                    blocks=blocks, description=description, source=source)


def _block(scope: Scope, b: s.BlockDecl, kind: str) -> m.RuleBlock:
    where = f"rule block '{b.name.text}'" if b.name is not None else "a rule block"
    allowed = {"and", "or", "implication", "activation", "description"}
    return resolve_block(scope, b, kind, _settings(scope.ctx, b.settings, allowed, where))


# ---- settings -------------------------------------------------------------------------------

def _settings(ctx: _Context, settings, allowed: set[str], where: str) -> dict[str, s.Setting]:
    """The settings by key; rejects keys not allowed here and keys given twice."""
    found: dict[str, s.Setting] = {}
    for st in settings:
        if st.key not in allowed:
            raise ctx.error(st.pos, f"'{st.key}' cannot be set in {where}")
        key = st.key if st.key != "lock" else f"lock {st.value.text}"
        if key in found:
            raise ctx.error(st.pos, f"'{key}' is set twice in {where} (first on line "
                            f"{found[key].pos.line})")
        found[key] = st
    return found


def _text(setting: s.Setting | None) -> str | None:
    return None if setting is None else setting.value.value


def _check_unique(ctx: _Context, names: list[s.Name], what: str, where: str = "") -> None:
    seen: dict[str, s.Name] = {}
    for n in names:
        if n.text in seen:
            raise ctx.error(n.pos, f"duplicate {what} '{n.text}'{where} (first on line "
                            f"{seen[n.text].pos.line})")
        seen[n.text] = n


# ---- variables and terms ----------------------------------------------------------------

def _universe(ctx: _Context, v: s.VariableDecl) -> tuple[float, float]:
    lo, hi = v.lo.value, v.hi.value
    for bound in (v.lo, v.hi):
        if not math.isfinite(bound.value):
            raise ctx.error(bound.pos, f"the range of '{v.name.text}' must be finite, got "
                            f"{bound.text}")
    if lo > hi or (lo == hi and ctx.strict):
        raise ctx.error(v.lo.pos, f"the range of '{v.name.text}' is empty: [{v.lo.text}, "
                        f"{v.hi.text}] needs lo < hi")
    return lo, hi


def _terms(ctx: _Context, v: s.VariableDecl, lo: float, hi: float, n_inputs: int
           ) -> tuple[m.Term, ...]:
    _check_unique(ctx, [t.name for t in v.terms], "term", f" in '{v.name.text}'")
    if not v.terms and ctx.strict:
        raise ctx.error(v.pos, f"variable '{v.name.text}' has no terms")
    return tuple(_term(ctx, t, v.name.text, lo, hi, n_inputs) for t in v.terms)


def _term(ctx: _Context, t: s.TermDecl, variable: str, lo: float, hi: float, n_inputs: int
          ) -> m.Term:
    shape = ctx.lookup(t.shape, "shape")
    formula = None
    if shape == "function":
        if len(t.args) != 1 or not isinstance(t.args[0], s.Text):
            raise ctx.error(t.shape.pos, 'function takes one formula string, e.g. '
                            'function("exp(-x^2)")')
        formula, params = t.args[0].value, ()
        _check_formula(ctx, t.args[0])
    else:
        params = _numeric_args(ctx, t, shape)
    problem = check_term_params(shape, params, lo, hi, n_inputs=n_inputs, strict=ctx.strict)
    if problem is not None:
        index, message = problem
        where = _param_pos(t, shape, index)
        raise ctx.error(where, f"term '{t.name.text}' of '{variable}': {message}")
    height = 1.0
    if t.height is not None:
        height = t.height.value
        if not 0.0 < height <= 1.0:
            raise ctx.error(t.height.pos, f"term '{t.name.text}': height must be in (0, 1], "
                            f"got {t.height.text}")
    return m.Term(t.name.text, shape, params, height, formula, pos=t.name.pos)


def _check_formula(ctx: _Context, text: s.Text) -> None:
    """A function term's formula must parse, naming only ``x`` and the system's variables."""
    if not text.value.strip():
        raise ctx.error(text.pos, "the formula of a function term is empty")
    try:
        compile_formula(text.value, ("x",) + ctx.variable_names)
    except FormulaError as exc:
        raise ctx.error(text.pos, str(exc)) from None
    except (ValueError, ArithmeticError) as exc:  # formula.py lets a few of these through
        raise ctx.error(text.pos, f"formula {text.value!r}: {exc}") from None


def _numeric_args(ctx: _Context, t: s.TermDecl, shape: str) -> tuple[float, ...]:
    values: list[float] = []
    for arg in t.args:
        if isinstance(arg, s.Text):
            raise ctx.error(arg.pos, f"{shape} takes numbers, not a string (only function "
                            "terms take a formula)")
        if isinstance(arg, s.Point) != (shape == "discrete"):
            message = ("discrete takes points (x, y), e.g. discrete((0, 0), (1, 1))"
                       if shape == "discrete" else f"{shape} takes numbers, not points")
            raise ctx.error(arg.pos, message)
        values.extend((arg.x.value, arg.y.value) if isinstance(arg, s.Point) else (arg.value,))
    return tuple(values)


def _param_pos(t: s.TermDecl, shape: str, index: int | None) -> m.Pos:
    """Position of parameter ``index`` (the shape name when None or past the end)."""
    if index is None:
        return t.shape.pos
    if shape == "discrete":
        index //= 2
    return t.args[index].pos if 0 <= index < len(t.args) else t.shape.pos


def _input(ctx: _Context, v: s.VariableDecl) -> m.InputVariable:
    st = _settings(ctx, v.settings, {"description", "lock"}, f"input '{v.name.text}'")
    if "lock previous" in st:
        raise ctx.error(st["lock previous"].pos, "'lock previous' applies to outputs only")
    lo, hi = _universe(ctx, v)
    terms = _terms(ctx, v, lo, hi, 0)
    for t, decl in zip(terms, v.terms, strict=True):
        if t.shape in ("constant", "linear"):
            raise ctx.error(decl.shape.pos, f"{t.shape} terms are Sugeno consequents; an input "
                            "needs a membership function")
    return m.InputVariable(v.name.text, lo, hi, terms, unit=_text_or_none(v.unit),
                           description=_text(st.get("description")),
                           lock_range="lock range" in st, pos=v.name.pos)


def _text_or_none(t: s.Text | None) -> str | None:
    return None if t is None else t.value


def _output(ctx: _Context, v: s.VariableDecl, kind: str, n_inputs: int) -> m.OutputVariable:
    allowed = {"description", "lock", "aggregation", "defuzzifier", "default"}
    st = _settings(ctx, v.settings, allowed, f"output '{v.name.text}'")
    lo, hi = _universe(ctx, v)
    terms = _terms(ctx, v, lo, hi, n_inputs)
    sugeno_terms = all(t.shape in SUGENO_SHAPES for t in terms)
    defuzzifier, resolution = _defuzzifier(ctx, st.get("defuzzifier"), kind, sugeno_terms)
    defuzz_pos = st["defuzzifier"].value.pos if "defuzzifier" in st else v.pos
    _check_output_kind(ctx, v, terms, kind, defuzzifier, defuzz_pos)
    if "aggregation" in st:
        aggregation = ctx.lookup(st["aggregation"].value, "s-norm", allow_none=True)
    else:
        aggregation = "max" if defuzzifier in INTEGRAL else None
    default = st["default"].value.value if "default" in st else math.nan
    if math.isnan(default):
        default = math.nan  # the one NaN object, so that systems compare equal
    return m.OutputVariable(
        v.name.text, lo, hi, terms, aggregation=aggregation, defuzzifier=defuzzifier,
        resolution=resolution, default=default, lock_previous="lock previous" in st,
        lock_range="lock range" in st, unit=_text_or_none(v.unit),
        description=_text(st.get("description")), pos=v.name.pos)


def _defuzzifier(ctx: _Context, st: s.Setting | None, kind: str, sugeno_terms: bool
                 ) -> tuple[str, int | None]:
    if st is None:
        weighted = kind in ("sugeno", "tsukamoto") or (kind == "hybrid" and sugeno_terms)
        return ("weighted_average" if weighted else "centroid"), None
    name = ctx.lookup(st.value, "defuzzifier")
    if not st.args:
        return name, None
    res = st.args[0]
    if name not in INTEGRAL:
        raise ctx.error(res.pos, f"{name} takes no resolution (only integrating defuzzifiers do)")
    if not (math.isfinite(res.value) and res.value == int(res.value) and res.value >= 2):
        raise ctx.error(res.pos, f"resolution must be a whole number >= 2, got {res.text}")
    if res.value > MAX_RESOLUTION:
        raise ctx.error(res.pos, resolution_message(res.text))
    return name, int(res.value)


def _check_output_kind(ctx: _Context, v: s.VariableDecl, terms, kind: str, defuzz: str,
                       defuzz_pos: m.Pos) -> None:
    """The output's terms and defuzzifier must fit the system kind."""
    name = v.name.text
    if kind == "mamdani" and defuzz in WEIGHTED:
        raise ctx.error(defuzz_pos, f"output '{name}': {defuzz} is for sugeno or tsukamoto "
                        "systems; a Mamdani output integrates (centroid, bisector, ...)")
    if kind in ("sugeno", "tsukamoto") and defuzz in INTEGRAL:
        raise ctx.error(defuzz_pos, f"output '{name}': a {kind} output is defuzzified by "
                        f"weighted_average or weighted_sum, not {defuzz}")
    for t, decl in zip(terms, v.terms, strict=True):
        sugeno = t.shape in SUGENO_SHAPES and t.shape != "function"
        if defuzz in INTEGRAL and sugeno:
            raise ctx.error(decl.shape.pos, f"{t.shape} terms are Sugeno consequents; output "
                            f"'{name}' is defuzzified by {defuzz} (use kind sugeno or hybrid)")
        if kind == "sugeno" and t.shape not in SUGENO_SHAPES:
            raise ctx.error(decl.shape.pos, f"a Sugeno output takes constant, linear or function "
                            f"terms; '{t.name}' of '{name}' is a {t.shape}")
        if kind == "tsukamoto" and t.shape not in MONOTONIC_SHAPES:
            raise ctx.error(decl.shape.pos, f"a Tsukamoto output takes monotonic terms (ramp, "
                            f"sigmoid, s_shape, z_shape, concave); '{t.name}' is a {t.shape}")
