"""A small reader for validated YAML mappings: typed fields with one-line errors.

:class:`Section` wraps one mapping of a mission document at a dotted path; each accessor
checks type and range and fails with ``file: dotted.field: problem``; :meth:`Section.done`
rejects unknown keys with the closest known one as a hint.
"""

from __future__ import annotations

import difflib
import math
import reprlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from uucv_common.errors import UucvError
from uucv_common.files import read_document

MISSING = object()


class MissionError(UucvError):
    """A mission file that cannot be used; the message is ``file: field: problem``."""


_SHORT = reprlib.Repr()  # keyword arguments need Python 3.12
_SHORT.maxlevel, _SHORT.maxdict, _SHORT.maxlist, _SHORT.maxtuple = 2, 3, 4, 4
_SHORT.maxstring = _SHORT.maxother = _SHORT.maxlong = 36


def describe(value: Any) -> str:
    """A short representation of a bad value for an error message (never renders it all)."""
    text = _SHORT.repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def as_float(value: Any) -> float | None:
    """A YAML number as a float (an integer beyond the float range as +/-inf), or None for
    anything else (a bool, a string, ...): never an OverflowError or a TypeError."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    try:
        return float(value)
    except OverflowError:  # an integer of more than 308 digits
        return math.inf if value > 0 else -math.inf


class Section:
    """One mapping of a mission document, at dotted path ``prefix`` in file ``path``."""

    def __init__(self, data: Any, path: Path | str, prefix: str = "") -> None:
        self.path = str(path)
        self.prefix = prefix
        if not isinstance(data, Mapping):
            self.fail("", f"expected a mapping, got {describe(data)}")
        self.data = data
        self.seen: set[str] = set()

    def field(self, key: str) -> str:
        """The dotted name of ``key`` in this section."""
        return f"{self.prefix}.{key}" if self.prefix else key

    def fail(self, key: str, message: str) -> None:
        """Raise a :class:`MissionError` about ``key`` (or the section itself if empty)."""
        name = self.field(key) if key else (self.prefix or "<top level>")
        raise MissionError(f"{self.path}: {name}: {message}")

    def raw(self, key: str, default: Any = MISSING) -> Any:
        """The value at ``key``; missing and no default -> error."""
        self.seen.add(key)
        if key in self.data:
            return self.data[key]
        if default is MISSING:
            self.fail(key, "required field is missing")
        return default

    def section(self, key: str, default: Any = MISSING) -> Section:
        """The sub-mapping at ``key`` (an empty one if missing and ``default`` is ``{}``)."""
        return Section(self.raw(key, default), self.path, self.field(key))

    def number(self, key: str, default: Any = MISSING, *, lo: float | None = None,
               hi: float | None = None, lo_open: bool = False) -> float:
        """A finite real number in [lo, hi] (``(lo, hi]`` with ``lo_open``)."""
        value = self.raw(key, default)
        return self.check_number(key, value, lo=lo, hi=hi, lo_open=lo_open)

    def check_number(self, key, value, *, lo=None, hi=None, lo_open=False) -> float:
        number = as_float(value)
        if number is None:
            self.fail(key, f"expected a number, got {describe(value)}")
        value = number
        if not math.isfinite(value):
            self.fail(key, f"expected a finite number, got {value}")
        if lo is not None and (value <= lo if lo_open else value < lo):
            self.fail(key, f"must be {'>' if lo_open else '>='} {lo:g}, got {value:g}")
        if hi is not None and value > hi:
            self.fail(key, f"must be <= {hi:g}, got {value:g}")
        return value

    def integer(self, key: str, default: Any = MISSING, *, lo: int | None = None,
                hi: int | None = None) -> int:
        """An integer in [lo, hi]."""
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"expected an integer, got {describe(value)}")
        if lo is not None and value < lo:
            self.fail(key, f"must be >= {lo}, got {describe(value)}")
        if hi is not None and value > hi:
            self.fail(key, f"must be <= {hi}, got {describe(value)}")
        return int(value)

    def boolean(self, key: str, default: Any = MISSING) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            self.fail(key, f"expected true or false, got {describe(value)}")
        return value

    def string(self, key: str, default: Any = MISSING) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str) or not value:
            self.fail(key, f"expected a non-empty string, got {describe(value)}")
        return value

    def numbers(self, key: str, default: Any = MISSING, *, length: int | None = None
                ) -> tuple[float, ...]:
        """A list of finite numbers (exactly ``length`` long if given)."""
        value = self.raw(key, default)
        if not isinstance(value, list | tuple):
            self.fail(key, f"expected a list of numbers, got {describe(value)}")
        if length is not None and len(value) != length:
            self.fail(key, f"expected {length} numbers, got {len(value)}")
        if not value:
            self.fail(key, "expected at least one number, got an empty list")
        return tuple(self.check_number(f"{key}[{i}]", v) for i, v in enumerate(value))

    def interval(self, key: str, default: Any = MISSING, *, lo: float | None = None,
                 strict: bool = True) -> tuple[float, float]:
        """A pair ``[a, b]`` with ``a < b`` (``a <= b`` if not ``strict``), both >= lo."""
        a, b = self.numbers(key, default, length=2)
        if lo is not None and a < lo:
            self.fail(key, f"lower bound must be >= {lo:g}, got {a:g}")
        if (a >= b) if strict else (a > b):
            self.fail(key, f"expected [low, high] with low {'<' if strict else '<='} high, "
                      f"got [{a:g}, {b:g}]")
        return a, b

    def file(self, key: str, base: Path, default: Any = MISSING, *, utf8: bool = False) -> Path:
        """A path to an existing file, relative paths resolved against ``base`` (a folder).

        ``utf8``: the file must also be readable UTF-8 text (checked here, so a reader that
        only expects text never meets a stray Latin-1 or UTF-16 byte).
        """
        value = self.string(key, default)
        path = Path(value)
        if not path.is_absolute():
            path = base / path
        try:
            found = path.is_file()
        except OSError as exc:  # e.g. a name component over 255 bytes (ENAMETOOLONG)
            self.fail(key, f"cannot use {path}: {exc.strerror or exc}")
        if not found:
            self.fail(key, f"file not found: {path}")
        if utf8:
            try:
                read_document(path).decode("utf-8")
            except OSError as exc:
                self.fail(key, f"cannot read {path}: {exc.strerror or exc}")
            except UnicodeDecodeError as exc:
                self.fail(key, f"{path} is not UTF-8 text (byte {exc.start}); save it as UTF-8")
            except ValueError as exc:  # beyond files.MAX_DOCUMENT_BYTES
                self.fail(key, f"{path}: {exc}")
        return path

    def require(self, key: str, ok: bool, message: str) -> None:
        """Fail with ``message`` about ``key`` unless ``ok``."""
        if not ok:
            self.fail(key, message)

    def done(self) -> None:
        """Reject keys that were never read (unknown fields), suggesting the closest known one."""
        for key in self.data:
            if key not in self.seen:
                hint = _closest(str(key), self.seen)
                extra = f" (did you mean '{hint}'?)" if hint else ""
                self.fail(str(key), "unknown field" + extra)


def _closest(key: str, known: set[str]) -> str | None:
    match = difflib.get_close_matches(key, sorted(known), n=1, cutoff=0.6)
    return match[0] if match else None
