"""Text -> syntax tree: lark's LALR parser over ``grammar.lark``, errors as :class:`FuzzyError`.

``parse(text, source)`` returns a :class:`fuzzylang.syntax.Document`.  Every lark error
(unexpected character, unexpected token, unexpected end of file) becomes one
:class:`FuzzyError` with ``source:line:column``, the source line, a caret, and what the parser
expected there, in words rather than lark's terminal names.
"""

from __future__ import annotations

import functools
from pathlib import Path

from lark import Lark, Token, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.exceptions import VisitError
from lark.lexer import PatternStr

from fuzzylang.errors import FuzzyError, did_you_mean
from fuzzylang.syntax import Document, ToSyntax

__all__ = ["parse", "GRAMMAR_PATH"]

#: The grammar file, next to this module.
GRAMMAR_PATH = Path(__file__).with_name("grammar.lark")

#: How the pattern (non-literal) terminals read in an error message.
_TERMINAL_WORDS = {
    "NAME": "a name",
    "QNAME": "a name",
    "NUMBER": "a number",
    "STRING": 'a "quoted string"',
    "COMPARE": "a comparison (>=, >, <=, <, ==, !=)",
    "LOCK_WHAT": "'range' or 'previous'",
    "_NL": "the end of the line",
    "$END": "the end of the file",
}

#: Words for the kinds of token the parser may have met.
_FOUND_WORDS = {
    "_NL": "end of line",
    "$END": "end of file",
    "NUMBER": "number",
    "STRING": "string",
    "NAME": "name",
    "QNAME": "name",
}


@functools.lru_cache(maxsize=1)
def _lark() -> Lark:
    """The parser, built once (lark's LALR tables are immutable once built)."""
    return Lark(
        GRAMMAR_PATH.read_text(encoding="utf-8"),
        parser="lalr",
        propagate_positions=True,
        maybe_placeholders=True,
    )


@functools.lru_cache(maxsize=1)
def _literal_terminals() -> dict[str, str]:
    """Terminal name -> its literal text, for string terminals (keywords and punctuation)."""
    return {t.name: t.pattern.value for t in _lark().terminals if isinstance(t.pattern, PatternStr)}


def parse(text: str, source: str = "<string>") -> Document:
    """Parse .fz ``text`` (from file ``source``) into a syntax tree; raises FuzzyError."""
    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        tree = _lark().parse(text + "\n")
        return ToSyntax().transform(tree)
    except UnexpectedInput as exc:
        raise _translate(exc, text, source) from None
    except VisitError as exc:  # pragma: no cover - the transformer raises nothing by design
        message = f"internal error building the syntax tree: {exc.orig_exc}"
        raise FuzzyError(message, path=source) from exc
    except RecursionError:
        raise FuzzyError("expression nested too deeply", path=source, line=1, column=1,
                         source_line=_line(text, 1)) from None


def _line(text: str, line: int) -> str:
    lines = text.split("\n")
    return lines[line - 1].rstrip("\r") if 0 < line <= len(lines) else ""


def _accepted(exc: UnexpectedInput) -> set[str]:
    """The terminals the parser would really accept here (the lexer's set is wider)."""
    parser = getattr(exc, "interactive_parser", None)
    if parser is None:
        return set()
    try:
        return set(parser.accepts())
    except Exception:  # noqa: BLE001 - only a nicer message is at stake
        return set()


def _end_of(text: str) -> tuple[int, int]:
    """Line and column just past the last character of the last non-empty line."""
    lines = text.rstrip("\n").split("\n")
    return len(lines), len(lines[-1].rstrip("\r")) + 1


def _describe_expected(names: set[str] | frozenset[str]) -> str:
    literals = _literal_terminals()
    words: list[str] = []
    for name in sorted(names, key=lambda n: (n not in literals, n)):
        if name in literals:
            word = f"'{literals[name]}'"
        else:
            word = _TERMINAL_WORDS.get(name, name.lower())
        if word not in words:
            words.append(word)
    if not words:
        return ""
    if len(words) > 16:
        words = words[:15] + [f"{len(words) - 15} more"]
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _describe_found(token: Token) -> str:
    kind = token.type
    if kind in ("_NL", "$END"):
        return _FOUND_WORDS[kind]
    if kind in _FOUND_WORDS:
        return f"{_FOUND_WORDS[kind]} {str(token)!r}"
    return repr(str(token))


def _translate(exc: UnexpectedInput, text: str, source: str) -> FuzzyError:
    line, column = exc.line, exc.column
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        found = _describe_found(token)
        if token.type == "$END" or not isinstance(line, int) or line < 1:
            line, column = _end_of(text)
        elif token.type == "_NL":
            column = len(_line(text, line)) + 1
        names = _accepted(exc) or exc.expected
        expected = _describe_expected(names)
        message = f"unexpected {found}"
        if token.type == "NAME":
            literals = _literal_terminals()
            words = [literals[n] for n in names if n in literals and literals[n].isalpha()]
            hint = did_you_mean(str(token), words)
            if hint:
                return _error(f"{message}{hint} (expected {expected})", source, text, line, column)
    elif isinstance(exc, UnexpectedCharacters):
        char = exc.char
        message = f"unexpected character {char!r}"
        expected = _describe_expected(_accepted(exc) or exc.allowed or set())
    else:  # UnexpectedEOF
        line, column = _end_of(text)
        message = "unexpected end of file"
        expected = _describe_expected(set(getattr(exc, "expected", ()) or ()))
    if expected:
        message += f"; expected {expected}"
    return _error(message, source, text, line, column)


def _error(message: str, source: str, text: str, line: int, column: int) -> FuzzyError:
    return FuzzyError(message, path=source, line=line, column=column, source_line=_line(text, line))
