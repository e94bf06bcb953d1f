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

__all__ = [
    "load", "loads", "dumps", "FuzzyError",
    "compile", "infer", "infer_one", "CompiledSystem",
    "System", "InputVariable", "OutputVariable", "Term", "Rule", "RuleBlock", "Is",
    "Connective", "Pos", "TERM_SHAPES", "TNORM_NAMES", "SNORM_NAMES", "HEDGE_NAMES",
    "DEFUZZIFIER_NAMES", "ACTIVATION_NAMES",
]

#: Names re-exported from fuzzylang.engine, imported on first use.
_ENGINE_NAMES = ("compile", "infer", "infer_one", "CompiledSystem")
#: ``dumps`` comes from fuzzylang.printer, imported on first use (a process that only loads
#: and runs rule files never prints them).
_PRINTER_NAMES = ("dumps",)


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
    """Read and resolve a .fz file; raises FuzzyError (also when it cannot be read).

    A file read before comes from :mod:`fuzzylang.system_cache` (the same system, without
    importing lark or parsing)."""
    from fuzzylang import system_cache

    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise FuzzyError(f"not UTF-8 text (byte {exc.start})", path=str(path)) from None
    except OSError as exc:
        raise FuzzyError(f"cannot read: {exc.strerror or exc}", path=str(path)) from None
    cached = system_cache.get(text, str(path), strict)
    if cached is not None:
        return cached
    system = loads(text, source=str(path), strict=strict)
    system_cache.put(text, strict, system)
    return system


def __getattr__(name: str):
    if name in _ENGINE_NAMES:
        from fuzzylang import engine

        return getattr(engine, name)
    if name in _PRINTER_NAMES:
        from fuzzylang import printer

        return getattr(printer, name)
    raise AttributeError(f"module 'fuzzylang' has no attribute '{name}'")
