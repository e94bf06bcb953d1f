"""``loads(dumps(system)) == system`` for rule files, generated systems, fuzzylite examples."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzylang
from fuzzylang import model as m

ROOT = Path(__file__).resolve().parents[2]
RULE_FILES = sorted((ROOT / "missions" / "rules").glob("*.fz"))


@pytest.mark.parametrize("path", RULE_FILES, ids=lambda p: p.name)
def test_rule_files_round_trip(path):
    system = fuzzylang.load(path)
    text = fuzzylang.dumps(system)
    assert fuzzylang.loads(text) == system
    assert fuzzylang.dumps(fuzzylang.loads(text)) == text


def test_paper_block_prints_as_a_table():
    text = fuzzylang.dumps(fuzzylang.load(ROOT / "missions" / "rules" / "formation_heading.fz"))
    lines = text.splitlines()
    i = lines.index("    table dTheta")
    assert lines[i + 1].split() == ["dY", "\\", "RtY", "VInc", "Inc", "Same", "Dec", "VDec"]
    assert lines[i + 2].split() == ["NVL", "ZrH", "PVLH", "PVLH", "PLH", "PMH"]
    assert len(lines) == i + 11 and not any(line.lstrip().startswith("if ") for line in lines)


def test_a_grid_with_holes_prints_dashes_and_other_blocks_print_rules():
    tri = (0.0, 0.5, 1.0)
    x = m.InputVariable("x", 0, 1, (m.Term("A", "triangle", tri), m.Term("B", "triangle", tri)))
    z = m.InputVariable("z", 0, 1, tuple(m.Term(n, "triangle", tri) for n in "CDE"))
    y = m.OutputVariable("y", 0, 1, (m.Term("L", "triangle", tri), m.Term("H", "triangle", tri)))

    def cell(a, c, out="L"):
        return m.Rule(m.Connective("and", m.Is("x", a), m.Is("z", c)), (m.Is("y", out),))

    walk_back = m.RuleBlock((cell("A", "C"), cell("A", "D"), cell("B", "D"), cell("B", "C")),
                            name="back")
    holes = m.RuleBlock((cell("A", "C"), cell("A", "D"), cell("A", "E", "H"), cell("B", "D"),
                         cell("B", "E")), name="holes")
    s = m.System("s", "mamdani", (x, z), (y,), (walk_back, holes))
    text = fuzzylang.dumps(s)
    assert fuzzylang.loads(text) == s
    lines = [line.split() for line in text.splitlines()]
    assert lines.count(["if", "x", "is", "A", "and", "z", "is", "C", "then", "y", "is", "L"]) == 1
    assert text.count("table y") == 1
    assert lines[-3:] == [["x", "\\", "z", "C", "D", "E"], ["A", "L", "L", "H"],
                          ["B", "-", "L", "L"]]


# ---- generated systems ----------------------------------------------------------------------

NAMES = st.sampled_from(["A", "b2", "_low", "Very", "is", "range", "any_x", "x y", "très", "NVL"])
TEXT = st.text(max_size=12)
FRACTIONS = st.lists(st.floats(0, 1), min_size=4, max_size=4).map(sorted)


def _points(lo, hi, u, n):
    """``n`` non-decreasing points of [lo, hi] whose first and last differ."""
    u = list(u[:n])
    if u[0] == u[-1]:
        u[0], u[-1] = 0.0, 1.0
    pts = [min(max(lo + f * (hi - lo), lo), hi) for f in u]
    if pts[0] == pts[-1]:
        pts[0], pts[-1] = lo, hi
    return tuple(pts)


@st.composite
def membership(draw, lo, hi, shapes):
    shape = draw(st.sampled_from(shapes))
    u = draw(FRACTIONS)
    pos = draw(st.floats(0.01, 1e3))
    sign = draw(st.sampled_from([-1.0, 1.0]))
    mid = lo + u[1] * (hi - lo)
    p = _points(lo, hi, u, 4)
    params = {
        "triangle": _points(lo, hi, u, 3), "trapezoid": p, "rectangle": (p[0], p[3]),
        "s_shape": (p[0], p[3]), "z_shape": (p[0], p[3]), "pi_shape": p,
        "semi_ellipse": (p[0], p[3]), "ramp": (p[3], p[0]) if sign < 0 else (p[0], p[3]),
        "arc": (p[0], p[3]), "concave": (p[0], p[3]), "gaussian": (mid, pos),
        "gaussian2": (p[1], pos, p[2], pos / 2), "bell": (mid, pos, sign * 2.5),
        "sigmoid": (mid, sign * pos), "sigmoid_difference": (p[1], pos, p[2], pos),
        "sigmoid_product": (p[1], pos, p[2], -pos), "spike": (mid, pos), "cosine": (mid, pos),
        "binary": (mid, sign * math.inf), "constant": (mid,),
        "discrete": (p[0], 0.0, p[1], u[2], p[3], 1.0),
    }
    height = draw(st.sampled_from([1.0, 0.5, 0.125]))
    if shape == "function":
        return m.Term("_", "function", (), height, formula=draw(st.sampled_from(
            ["x", "max(0, 1 - abs(x))", "\tx ^ 2\t"])))
    return m.Term("_", shape, params[shape], height)


@st.composite
def variable(draw, cls, shapes, **extra):
    lo = draw(st.floats(-1e3, 1e3))
    hi = lo + draw(st.floats(0.5, 1e3))
    names = draw(st.lists(NAMES, min_size=1, max_size=4, unique=True))
    terms = tuple(m.Term(n, t.shape, t.params, t.height, t.formula)
                  for n, t in zip(names, draw(st.lists(membership(lo, hi, shapes),
                                                       min_size=len(names),
                                                       max_size=len(names))), strict=True))
    unit = draw(st.none() | TEXT)
    desc = draw(st.none() | TEXT)
    return cls("_", lo, hi, terms, unit=unit, description=desc,
               lock_range=draw(st.booleans()), **extra)


MAMDANI_SHAPES = sorted(set(m.TERM_SHAPES) - {"constant", "linear"})
TSUKAMOTO_SHAPES = ["ramp", "sigmoid", "s_shape", "z_shape", "concave"]


@st.composite
def output(draw, kind, n_inputs):
    if kind == "hybrid":
        kind = draw(st.sampled_from(["mamdani", "sugeno"]))
    if kind == "mamdani":
        v = draw(variable(m.OutputVariable, MAMDANI_SHAPES,
                          defuzzifier=draw(st.sampled_from(m.DEFUZZIFIER_NAMES[:5])),
                          resolution=draw(st.none() | st.integers(2, 10_000)),
                          aggregation=draw(st.sampled_from(m.SNORM_NAMES + (None,)))))
    else:
        shapes = TSUKAMOTO_SHAPES if kind == "tsukamoto" else ["constant", "function"]
        v = draw(variable(m.OutputVariable, shapes,
                          defuzzifier=draw(st.sampled_from(m.DEFUZZIFIER_NAMES[5:])),
                          aggregation=draw(st.sampled_from(("max", None)))))
        if kind == "sugeno" and draw(st.booleans()):
            coeffs = tuple(draw(st.lists(st.floats(-10, 10), min_size=n_inputs + 1,
                                         max_size=n_inputs + 1)))
            v = m.OutputVariable(v.name, v.lo, v.hi, v.terms[:-1] + (
                m.Term(v.terms[-1].name, "linear", coeffs),), aggregation=v.aggregation,
                defuzzifier=v.defuzzifier, unit=v.unit, lock_range=v.lock_range)
    default = draw(st.sampled_from([math.nan, 0.0, -1.5, math.inf]))
    return m.OutputVariable(v.name, v.lo, v.hi, v.terms, aggregation=v.aggregation,
                            defuzzifier=v.defuzzifier, resolution=v.resolution,
                            default=default, lock_previous=draw(st.booleans()),
                            lock_range=v.lock_range, unit=v.unit, description=v.description)


HEDGES = st.lists(st.sampled_from([h for h in m.HEDGE_NAMES if h != "any"]), max_size=2)


@st.composite
def proposition(draw, variables, *, condition):
    v = draw(st.sampled_from(variables))
    if condition and draw(st.integers(0, 9)) == 0:
        return m.Is(v.name, "", ("any",))
    return m.Is(v.name, draw(st.sampled_from([t.name for t in v.terms])), tuple(draw(HEDGES)))


def expression(inputs):
    return st.recursive(
        proposition(inputs, condition=True),
        lambda sub: st.builds(m.Connective, st.sampled_from(["and", "or"]), sub, sub),
        max_leaves=5)


@st.composite
def rule(draw, inputs, outputs):
    outs = draw(st.lists(st.sampled_from(outputs), min_size=1, max_size=len(outputs),
                         unique_by=lambda v: v.name))
    consequents = tuple(draw(proposition([o], condition=False)) for o in outs)
    weight = draw(st.sampled_from([1.0, 0.5, 0.0, 0.3333333333333333]))
    return m.Rule(draw(expression(inputs)), consequents, weight)


ACTIVATIONS = st.sampled_from([
    ("general", ()), ("proportional", ()), ("first", (1.0, 0.0)), ("last", (2.0, 0.25)),
    ("highest", (3.0,)), ("lowest", (1.0,)), ("threshold", (">=", 0.5)), ("threshold", ("!=", 0.0)),
])


@st.composite
def systems(draw):
    kind = draw(st.sampled_from(["mamdani", "sugeno", "tsukamoto", "hybrid"]))
    n_in, n_out = draw(st.integers(1, 3)), draw(st.integers(1, 2))
    names = draw(st.lists(NAMES, min_size=n_in + n_out, max_size=n_in + n_out, unique=True))
    inputs = tuple(_named(draw(variable(m.InputVariable, MAMDANI_SHAPES)), n)
                   for n in names[:n_in])
    outputs = tuple(_named(draw(output(kind, n_in)), n) for n in names[n_in:])
    blocks = []
    for name in draw(st.lists(NAMES | st.just(""), min_size=1, max_size=2, unique=True)):
        activation, param = draw(ACTIVATIONS)
        blocks.append(m.RuleBlock(
            tuple(draw(st.lists(rule(inputs, outputs), min_size=1, max_size=4))), name=name,
            conjunction=draw(st.sampled_from(m.TNORM_NAMES + (None,))),
            disjunction=draw(st.sampled_from(m.SNORM_NAMES + (None,))),
            implication=draw(st.sampled_from(m.TNORM_NAMES + (None,))),
            activation=activation, activation_param=param, description=draw(st.none() | TEXT)))
    return m.System(draw(NAMES), kind, inputs, outputs, tuple(blocks),
                    description=draw(st.none() | TEXT))


def _named(v, name):
    fields = {f: getattr(v, f) for f in v.__dataclass_fields__ if f not in ("name", "pos")}
    return type(v)(name, **fields)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(systems())
def test_generated_systems_round_trip(system):
    text = fuzzylang.dumps(system)
    back = fuzzylang.loads(text)
    assert back == system
    assert fuzzylang.dumps(back) == text


# ---- fuzzylite's examples ---------------------------------------------------------------

def test_every_fuzzylite_example_round_trips_through_fz(fuzzylite_ref):
    from fuzzylang import fll

    files = sorted(fuzzylite_ref.examples_dir().rglob("*.fll"))
    assert len(files) == 61
    for path in files:
        system = fll.read(path)
        back = fuzzylang.loads(fuzzylang.dumps(system), f"{path.name}.fz")
        assert back == system, path.name
