"""fuzzylang: a small language for fuzzy inference systems, and a fast exact engine.

    system = fuzzylang.load("missions/rules/formation_heading.fz")
    text = fuzzylang.dumps(system)           # prints it back; loads(text) == system
    engine = fuzzylang.compile(system)
    y = fuzzylang.infer(engine, x)           # x: float[N, n_in] -> float[N, n_out]

Stages: text --parser--> syntax tree --resolve--> ``fuzzylang.model.System`` --compile-->
arrays --infer--> outputs.  Every front-end error is a :class:`FuzzyError`.  The language is
described in docs/fuzzylang.md.
"""

from __future__ import annotations

from pathlib import Path

from fuzzylang.errors import FuzzyError
from fuzzylang.model import (
    ACTIVATION_NAMES,
    DEFUZZIFIER_NAMES,
    HEDGE_NAMES,
    SNORM_NAMES,
    TERM_SHAPES,
    TNORM_NAMES,
    Connective,
    InputVariable,
    Is,
    OutputVariable,
    Pos,
    Rule,
    RuleBlock,
    System,
    Term,
)
from fuzzylang.printer import dumps

__all__ = [
    "load", "loads", "dumps", "FuzzyError",
    "compile", "infer", "infer_one", "CompiledSystem",
    "System", "InputVariable", "OutputVariable", "Term", "Rule", "RuleBlock", "Is",
    "Connective", "Pos", "TERM_SHAPES", "TNORM_NAMES", "SNORM_NAMES", "HEDGE_NAMES",
    "DEFUZZIFIER_NAMES", "ACTIVATION_NAMES",
]

#: Names re-exported from fuzzylang.engine, imported on first use.
_ENGINE_NAMES = ("compile", "infer", "infer_one", "CompiledSystem")


def loads(text: str, source: str = "<string>", *, strict: bool = True) -> System:
    """Parse and resolve .fz ``text``; ``source`` names it in errors.  Raises FuzzyError.

    ``strict=False`` accepts what fuzzylite allows but a hand-written file rarely means (term
    points outside the variable's range, outputs tested in rule conditions).
    """
    from fuzzylang.parser import parse
    from fuzzylang.resolve import resolve

    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        return resolve(parse(text, source), text, source, strict=strict)
    except RecursionError:
        raise FuzzyError("rule nested too deeply", path=source) from None


def load(path: str | Path, *, strict: bool = True) -> System:
    """Read and resolve a .fz file; raises FuzzyError (also when it cannot be read)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise FuzzyError(f"not UTF-8 text (byte {exc.start})", path=str(path)) from None
    except OSError as exc:
        raise FuzzyError(f"cannot read: {exc.strerror or exc}", path=str(path)) from None
    return loads(text, source=str(path), strict=strict)


def __getattr__(name: str):
    if name in _ENGINE_NAMES:
        from fuzzylang import engine

        return getattr(engine, name)
    raise AttributeError(f"module 'fuzzylang' has no attribute '{name}'")
