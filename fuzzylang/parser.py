"""Text -> syntax tree: lark's LALR parser over ``grammar.lark``, errors as :class:`FuzzyError`.

``parse(text, source)`` returns a :class:`fuzzylang.syntax.Document`.  Every lark error
(unexpected character, unexpected token, unexpected end of file) becomes one
:class:`FuzzyError` with ``source:line:column``, the source line, a caret, and what the parser
expected there, in words rather than lark's terminal names.  Rules nested deeper than
:mod:`fuzzylang.limits` allows are refused at the offending operand or parenthesis.

Building the LALR tables from the grammar takes 50-65 ms, so the built parser is cached on
disk (:mod:`fuzzylang.parser_cache`); a missing, stale, corrupt or unwritable cache only
means building it again.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import re
from pathlib import Path

from lark import Lark, Token, UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.exceptions import VisitError
from lark.lexer import PatternStr

from fuzzylang import parser_cache
from fuzzylang.errors import FuzzyError, did_you_mean
from fuzzylang.limits import MAX_PAREN_DEPTH, depth_message, paren_message
from fuzzylang.syntax import Document, RuleTooDeep, ToSyntax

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


#: lark options of the parser (part of the cache key).
LARK_OPTIONS = {"parser": "lalr", "propagate_positions": True, "maybe_placeholders": True}


def build_lark(*, cache_dir: Path | None | str = "default") -> Lark:
    """The parser of ``grammar.lark``, loaded from the cache in ``cache_dir`` when a valid
    entry is there, else built (and stored there when possible).  ``None``: no cache."""
    grammar = GRAMMAR_PATH.read_text(encoding="utf-8")
    if cache_dir == "default":
        cache_dir = parser_cache.default_dir()
    return parser_cache.load_or_build(grammar, LARK_OPTIONS, cache_dir)


@functools.lru_cache(maxsize=1)
def _lark() -> Lark:
    """The parser, built once per process (lark's LALR tables are immutable once built)."""
    return build_lark()


@functools.lru_cache(maxsize=1)
def _literal_terminals() -> dict[str, str]:
    """Terminal name -> its literal text, for string terminals (keywords and punctuation)."""
    return {t.name: t.pattern.value for t in _lark().terminals if isinstance(t.pattern, PatternStr)}


def parse(text: str, source: str = "<string>") -> Document:
    """Parse .fz ``text`` (from file ``source``) into a syntax tree; raises FuzzyError."""
    if text.startswith("\ufeff"):
        text = text[1:]
    _check_parentheses(text, source)
    try:
        with _gc_paused():
            tree = _lark().parse(text + "\n")
            return ToSyntax().transform(tree)
    except UnexpectedInput as exc:
        raise _translate(exc, text, source) from None
    except VisitError as exc:
        if isinstance(exc.orig_exc, RuleTooDeep):
            pos = exc.orig_exc.pos
            raise _error(depth_message(), source, text, pos.line, pos.column) from None
        message = f"internal error building the syntax tree: {exc.orig_exc}"  # pragma: no cover
        raise FuzzyError(message, path=source) from exc  # pragma: no cover


@contextlib.contextmanager
def _gc_paused():
    """Pause the cyclic garbage collector while building the trees: they hold no cycles,
    and its passes over a heap of millions of new nodes cost a quarter of a big file's load."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


#: What can hold a parenthesis that is not one: strings, back-quoted names, comments.
_PAREN_SCAN = re.compile(r'"(?:[^"\\\n]|\\.)*"|`[^`\n]+`|#[^\n]*|[()]')


def _check_parentheses(text: str, source: str) -> None:
    """Parentheses nested deeper than MAX_PAREN_DEPTH: an error at the first one too deep."""
    if text.count("(") <= MAX_PAREN_DEPTH:
        return
    depth = 0
    for match in _PAREN_SCAN.finditer(text):
        token = match.group()
        if token == "(":
            depth += 1
            if depth > MAX_PAREN_DEPTH:
                line = text.count("\n", 0, match.start()) + 1
                column = match.start() - (text.rfind("\n", 0, match.start()) + 1) + 1
                raise _error(paren_message(), source, text, line, column)
        elif token == ")":
            depth = max(0, depth - 1)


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
