"""The syntax tree of a .fz file: frozen dataclasses that remember where they came from.

``fuzzylang.parser`` turns text into a lark tree and :class:`ToSyntax` turns that tree into a
:class:`Document`.  Nothing here knows what a name means: ``fuzzylang.resolve`` checks names,
numbers and operators and builds the ``fuzzylang.model`` objects.  Every node carries a
:class:`~fuzzylang.model.Pos` so that resolution errors point at the offending text.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from lark import Token
from lark.exceptions import GrammarError, VisitError
from lark.visitors import Transformer_NonRecursive

from fuzzylang.limits import MAX_RULE_DEPTH
from fuzzylang.model import Pos

__all__ = [
    "Name", "Number", "Text", "Point", "Setting", "TermDecl", "VariableDecl", "Proposition",
    "Connective", "RuleDecl", "Cell", "TableRow", "TableDecl", "BlockDecl", "SystemDecl",
    "Document", "ToSyntax",
]


@dataclass(frozen=True)
class Name:
    """An identifier or back-quoted name (quotes removed)."""

    text: str
    pos: Pos


@dataclass(frozen=True)
class Number:
    """A numeric literal; ``text`` is the spelling in the file."""

    value: float
    text: str
    pos: Pos


@dataclass(frozen=True)
class Text:
    """A double-quoted string literal, escapes decoded."""

    value: str
    pos: Pos


@dataclass(frozen=True)
class Point:
    """``(x, y)``, a point of a discrete term."""

    x: Number
    y: Number
    pos: Pos


Arg = Number | Point | Text
SettingValue = Name | Number | Text


@dataclass(frozen=True)
class Setting:
    """A ``key value [args]`` line: ``kind mamdani``, ``defuzzifier centroid resolution 500``.

    ``key`` is the keyword (``kind``, ``description``, ``lock``, ``aggregation``,
    ``defuzzifier``, ``default``, ``and``, ``or``, ``implication``, ``activation``).
    ``args`` holds ``defuzzifier``'s resolution or ``activation``'s parameters
    (numbers, and comparisons as :class:`Name`).
    """

    key: str
    value: SettingValue
    args: tuple[Number | Name, ...]
    pos: Pos


@dataclass(frozen=True)
class TermDecl:
    """``NAME = shape(args) [height h]``."""

    name: Name
    shape: Name
    args: tuple[Arg, ...]
    height: Number | None
    pos: Pos


@dataclass(frozen=True)
class VariableDecl:
    """An ``input`` or ``output`` section."""

    role: Literal["input", "output"]
    name: Name
    lo: Number
    hi: Number
    unit: Text | None
    settings: tuple[Setting, ...]
    terms: tuple[TermDecl, ...]
    pos: Pos


@dataclass(frozen=True)
class Proposition:
    """``variable is word...``: the last word is the term, the others hedges."""

    variable: Name
    words: tuple[Name, ...]
    pos: Pos


@dataclass(frozen=True)
class Connective:
    """``left and right`` / ``left or right``."""

    op: Literal["and", "or"]
    left: Expr
    right: Expr
    pos: Pos
    #: Connectives on the longest path from here down to a proposition (1 for ``a and b``).
    depth: int = field(default=1, compare=False)


Expr = Proposition | Connective


@dataclass(frozen=True)
class RuleDecl:
    """``if antecedent then consequent [and consequent]... [with weight]``."""

    antecedent: Expr
    consequents: tuple[Proposition, ...]
    weight: Number | None
    pos: Pos


@dataclass(frozen=True)
class Cell:
    """One cell of a rule table: an output term, or None for ``-`` (no rule)."""

    term: Name | None
    pos: Pos


@dataclass(frozen=True)
class TableRow:
    """``row_term cell...``."""

    term: Name
    cells: tuple[Cell, ...]
    pos: Pos


@dataclass(frozen=True)
class TableDecl:
    """A rule table: ``if <row variable> is <row> and <column variable> is <column>
    then <output> is <cell>``."""

    output: Name
    row_variable: Name
    column_variable: Name
    columns: tuple[Name, ...]
    rows: tuple[TableRow, ...]
    pos: Pos


@dataclass(frozen=True)
class BlockDecl:
    """A ``rules [name]`` section: operator settings, rules and tables in file order."""

    name: Name | None
    settings: tuple[Setting, ...]
    items: tuple[RuleDecl | TableDecl, ...]
    pos: Pos


@dataclass(frozen=True)
class SystemDecl:
    """The ``system NAME`` section."""

    name: Name
    settings: tuple[Setting, ...]
    pos: Pos


@dataclass(frozen=True)
class Document:
    """A parsed file: the system header, then its sections in file order."""

    system: SystemDecl
    sections: tuple[VariableDecl | BlockDecl, ...]


# ---- tree -> dataclasses ----------------------------------------------------------------

def token_pos(token: Token) -> Pos:
    """The position of a lark token."""
    return Pos(token.line, token.column, token.end_line, token.end_column)


def _meta_pos(meta) -> Pos:
    # Statements end with their newline token, so only the start is meaningful.
    return Pos(meta.line, meta.column)


_ESCAPES = {"n": "\n", "r": "\r", "t": "\t", '"': '"', "\\": "\\"}


def unescape(body: str) -> str:
    """Decode the escapes of a string literal's body (``\\"``, ``\\\\``, ``\\n``, ``\\t``)."""
    out, i = [], 0
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body):
            nxt = body[i + 1]
            out.append(_ESCAPES.get(nxt, "\\" + nxt))
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


def _name(token: Token) -> Name:
    text = str(token)
    if token.type == "QNAME":
        text = text[1:-1]
    return Name(text, token_pos(token))


def _number(token: Token) -> Number:
    return Number(float(str(token)), str(token), token_pos(token))


class RuleTooDeep(Exception):
    """An antecedent deeper than :data:`fuzzylang.limits.MAX_RULE_DEPTH`; ``pos`` is the
    operand where the limit is passed (``fuzzylang.parser`` turns it into a FuzzyError)."""

    def __init__(self, pos: Pos) -> None:
        super().__init__(pos)
        self.pos = pos


def _connective(op: str, meta, left: Expr, right: Expr) -> Connective:
    depth = 1 + max(getattr(left, "depth", 0), getattr(right, "depth", 0))
    if depth > MAX_RULE_DEPTH:
        raise RuleTooDeep(right.pos if getattr(left, "depth", 0) >= getattr(right, "depth", 0)
                          else left.pos)
    return Connective(op, left, right, _meta_pos(meta), depth)


class ToSyntax(Transformer_NonRecursive):
    """Builds the :class:`Document` from lark's parse tree (method names = grammar rules).

    Non-recursive, so a long ``and`` chain (a deep left-nested tree) reaches the depth check
    of :func:`_connective` instead of Python's recursion limit.  Rule methods take
    ``(meta, children)``; they are called directly rather than through ``lark.v_args``,
    whose wrapper is rebuilt at every node (a third of the time of a large file).
    """

    def _call_userfunc(self, tree, new_children=None):
        children = new_children if new_children is not None else tree.children
        method = getattr(type(self), tree.data, None)
        if method is None:
            return self.__default__(tree.data, children, tree.meta)
        try:
            return method(self, tree.meta, children)
        except GrammarError:
            raise
        except Exception as exc:
            raise VisitError(tree.data, tree, exc) from exc

    # tokens
    def NAME(self, token):
        return _name(token)

    QNAME = NAME

    def NUMBER(self, token):
        return _number(token)

    def STRING(self, token):
        return Text(unescape(str(token)[1:-1]), token_pos(token))

    def COMPARE(self, token):
        return Name(str(token), token_pos(token))

    def LOCK_WHAT(self, token):
        return Name(str(token), token_pos(token))

    # shared pieces
    def string(self, meta, children):
        return children[0]

    def universe(self, meta, children):
        return tuple(children)

    def unit(self, meta, children):
        return children[0]

    def height(self, meta, children):
        return ("height", children[0])

    def resolution(self, meta, children):
        return children[0]

    def weight(self, meta, children):
        return ("weight", children[0])

    def point(self, meta, children):
        return Point(children[0], children[1], _meta_pos(meta))

    # settings
    def _setting(key):
        def build(self, meta, children):
            value, *args = children
            return Setting(key, value, tuple(args), _meta_pos(meta))

        return build

    kind_stmt = _setting("kind")
    description_stmt = _setting("description")
    lock_stmt = _setting("lock")
    aggregation_stmt = _setting("aggregation")
    default_stmt = _setting("default")
    and_stmt = _setting("and")
    or_stmt = _setting("or")
    implication_stmt = _setting("implication")
    activation_stmt = _setting("activation")

    def lenient_stmt(self, meta, children):
        pos = _meta_pos(meta)
        return Setting("lenient", Name("lenient", pos), (), pos)

    def defuzzifier_stmt(self, meta, children):
        value, *rest = children
        args = tuple(r for r in rest if r is not None)
        return Setting("defuzzifier", value, args, _meta_pos(meta))

    del _setting

    # sections
    def system_section(self, meta, children):
        name, *settings = children
        return SystemDecl(name, tuple(settings), _meta_pos(meta))

    def term_def(self, meta, children):
        name, shape, *rest = children
        height = None
        if rest and isinstance(rest[-1], tuple):
            height = rest.pop()[1]
        args = tuple(a for a in rest if a is not None)
        return TermDecl(name, shape, args, height, _meta_pos(meta))

    def _variable(role):
        def build(self, meta, children):
            name, (lo, hi), *rest = children
            unit = rest.pop(0) if rest and isinstance(rest[0], Text) else None
            settings = tuple(r for r in rest if isinstance(r, Setting))
            terms = tuple(r for r in rest if isinstance(r, TermDecl))
            return VariableDecl(role, name, lo, hi, unit, settings, terms, _meta_pos(meta))

        return build

    input_section = _variable("input")
    output_section = _variable("output")
    del _variable

    def rules_section(self, meta, children):
        name = children[0] if children and isinstance(children[0], Name) else None
        rest = children[1:] if name is not None else children
        settings = tuple(r for r in rest if isinstance(r, Setting))
        items = tuple(r for r in rest if isinstance(r, (RuleDecl, TableDecl)))
        return BlockDecl(name, settings, items, _meta_pos(meta))

    # rules
    def proposition(self, meta, children):
        variable, *words = children
        return Proposition(variable, tuple(words), _meta_pos(meta))

    def and_op(self, meta, children):
        return _connective("and", meta, children[0], children[1])

    def or_op(self, meta, children):
        return _connective("or", meta, children[0], children[1])

    def rule(self, meta, children):
        weight = None
        if isinstance(children[-1], tuple):
            weight = children.pop()[1]
        antecedent, *consequents = children
        return RuleDecl(antecedent, tuple(consequents), weight, _meta_pos(meta))

    # tables
    def table_header(self, meta, children):
        return tuple(children)

    def table_row(self, meta, children):
        term, *cells = children
        built = tuple(
            Cell(c, c.pos) if isinstance(c, Name) else Cell(None, token_pos(c)) for c in cells
        )
        return TableRow(term, built, _meta_pos(meta))

    def table(self, meta, children):
        output, (row_var, col_var, *columns), *rows = children
        return TableDecl(output, row_var, col_var, tuple(columns), tuple(rows), _meta_pos(meta))

    def start(self, meta, children):
        system, *sections = children
        return Document(system, tuple(sections))


__all__ += ["Arg", "Expr", "token_pos", "unescape"]
