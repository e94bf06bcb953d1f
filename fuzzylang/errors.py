"""The error everything in fuzzylang raises for bad input: :class:`FuzzyError`.

fuzzylang imports nothing of the project around it, so this is its own base class (an
``Exception``, not a ``ValueError``, so that no ``except ValueError`` meant for a number
parse swallows it); a caller that turns user errors into one-line messages catches it beside
its own base class.  Its subclasses are the engine's, the formula parser's and the command
line's errors.

``str(error)`` is ``path:line:column: message`` followed by the offending source line and a
caret line under the column, the shape compilers use.  A source line longer than
:data:`SHOWN_WIDTH` characters is shown as a window around the column (``...`` marks the cut),
so a hostile 100,000-character line gives three short lines.  Errors without a position (a
file that cannot be read, a model the printer cannot write) are just ``path: message``, and
those about no file (``path=None``: a formula on its own, a message that already starts with
the file) are just ``message``.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["FuzzyError", "did_you_mean"]

#: Longest source line shown in full under an error; longer ones are cut around the column.
SHOWN_WIDTH = 400


class FuzzyError(Exception):
    """A malformed rule file, an invalid fuzzy system or another bad input to fuzzylang.

    Attributes:
        path: the file (or ``<string>``) the text came from, or None when the message names
            no file or names it itself.
        line, column: 1-based position of the problem, or None when there is none.
        message: the bare message, without position or source line.
        source_line: the text of the offending line, or None.
    """

    def __init__(
        self,
        message: str,
        *,
        path: str | None = "<string>",
        line: int | None = None,
        column: int | None = None,
        source_line: str | None = None,
    ) -> None:
        self.path = path
        self.line = line
        self.column = column
        self.message = message
        self.source_line = source_line
        super().__init__(self._render())

    @property
    def short(self) -> str:
        """The first line, ``path:line:column: message``, for one-line contexts."""
        if self.line is None:
            return self.message if self.path is None else f"{self.path}: {self.message}"
        return f"{self.path or '<string>'}:{self.line}:{self.column or 1}: {self.message}"

    def _render(self) -> str:
        if self.line is None or self.source_line is None:
            return self.short
        shown, column = shown_window(self.source_line, self.column or 1)
        return f"{self.short}\n{shown}\n{caret_line(shown, column)}"

    def __str__(self) -> str:
        return self._render()

    def __reduce__(self):  # keep the class and the keyword-only fields through pickling
        return (_rebuild, (type(self), self.message, self.path, self.line, self.column,
                           self.source_line))


def _rebuild(cls, message, path, line, column, source_line) -> FuzzyError:
    error = cls.__new__(cls)  # subclasses may take other arguments: set the fields directly
    FuzzyError.__init__(error, message, path=path, line=line, column=column,
                        source_line=source_line)
    return error


def shown_window(source_line: str, column: int, width: int = SHOWN_WIDTH) -> tuple[str, int]:
    """(the part of ``source_line`` to show, the column within it): all of it when it is at
    most ``width`` long, else ``width`` characters around ``column`` with ``...`` at the cuts."""
    if len(source_line) <= width:
        return source_line, column
    start = max(0, min(column - 1 - width // 2, len(source_line) - width))
    text = source_line[start:start + width]
    head = "..." if start > 0 else ""
    tail = "..." if start + width < len(source_line) else ""
    return head + text + tail, column - start + len(head)


def caret_line(source_line: str, column: int) -> str:
    """A line with ``^`` under 1-based ``column`` of ``source_line`` (tabs kept for alignment)."""
    prefix = source_line[: max(column - 1, 0)]
    return "".join("\t" if ch == "\t" else " " for ch in prefix) + "^"


def did_you_mean(word: str, candidates: Iterable[str]) -> str:
    """``"; did you mean 'X'?"`` for the closest candidate, or ``""`` when none is close."""
    import difflib  # only on an error path: not at every process start

    pool = list(dict.fromkeys(candidates))
    for c in pool:
        if c.lower() == word.lower():
            return f"; did you mean '{c}'?"
    close = difflib.get_close_matches(word, pool, n=1, cutoff=0.6)
    if not close:
        lowered = {c.lower(): c for c in pool}
        matches = difflib.get_close_matches(word.lower(), lowered, n=1, cutoff=0.6)
        close = [lowered[m] for m in matches]
    return f"; did you mean '{close[0]}'?" if close else ""
