"""An on-disk cache of resolved rule files, so a process that only loads known files never
imports lark nor parses (an agent's start: about a quarter of it was lark and parsing).

:func:`fuzzylang.load` looks an entry up by the SHA-256 of the file's text, the ``strict``
flag, Python's version and fuzzylang's own files (name, size and modification time of every
``.py`` and ``.lark`` file: an edited parser invalidates every entry, like a ``.pyc``).
An entry is one file::

    b"uucv-system-cache 1\\n" + key (64 hex) + b"\\n" + sha256 of payload (64 hex) + b"\\n"
    + payload

where the payload is the pickled :class:`fuzzylang.model.System` (its ``source`` is set again
from the path on each load, so one entry serves a file wherever it lies).  Only files that
resolved without error are stored, so errors and their positions always come from the parser.
It is written to a temporary file and renamed into place, and its digest is checked before
it is unpickled; the newest :data:`MAX_ENTRIES` entries are kept.  It shares the folder and
the switch of the lark parser's cache (:mod:`fuzzylang.parser_cache`:
``fuzzylang/__pycache__``, ``UUCV_PARSER_CACHE=off``); a missing, stale, corrupt or
unwritable entry only means parsing again.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import io
import math
import os
import pickle
import sys
from pathlib import Path

from fuzzylang.cache_file import cache_folder, read_payload, write_entry
from fuzzylang.model import System

MAGIC = b"uucv-system-cache 1\n"
#: At most this many entries are kept (the oldest go when a new one is stored): live rule
#: editing stores one per saved version.
MAX_ENTRIES = 64
_HERE = Path(__file__).parent


def cache_dir() -> Path | None:
    """The folder of the entries (that of the parser cache), or None when disabled."""
    return cache_folder(_HERE / "__pycache__")


def _front_end_stamp() -> str:
    """Python's version and the name, size and mtime of fuzzylang's source files."""
    parts = [sys.version.split()[0]]
    try:
        entries = sorted((e for e in os.scandir(_HERE) if e.name.endswith((".py", ".lark"))),
                         key=lambda e: e.name)
        for e in entries:
            st = e.stat()
            parts.append(f"{e.name}:{st.st_size}:{st.st_mtime_ns}")
    except OSError:
        parts.append("unreadable")
    return "\n".join(parts)


def cache_key(text: str, strict: bool) -> str:
    """Hex digest naming one text resolved with one ``strict`` by this front end."""
    h = hashlib.sha256(_front_end_stamp().encode("utf-8"))
    h.update(b"\nstrict\n" if strict else b"\nlenient\n")
    h.update(text.encode("utf-8", "surrogatepass"))
    return h.hexdigest()


class _Pickler(pickle.Pickler):
    """Stores the one ``math.nan`` object by reference: systems compare equal through it
    (a NaN equals only itself), so a loaded system must hold that very object again."""

    def persistent_id(self, obj):
        return "math.nan" if obj is math.nan else None


class _Unpickler(pickle.Unpickler):
    def persistent_load(self, pid):
        if pid == "math.nan":
            return math.nan
        raise pickle.UnpicklingError(f"unknown reference {pid!r}")


def _entry(folder: Path, key: str) -> Path:
    return folder / f"fuzzylang-system-{key[:24]}.cache"


def get(text: str, source: str, strict: bool) -> System | None:
    """The cached system of ``text`` (its ``source`` set to ``source``), or None."""
    folder = cache_dir()
    if folder is None:
        return None
    key = cache_key(text, strict)
    payload = read_payload(_entry(folder, key), MAGIC, key)
    if payload is None:
        return None
    try:
        system = _Unpickler(io.BytesIO(payload)).load()
    except Exception:  # noqa: BLE001 - a bad entry only costs a parse
        return None
    if not isinstance(system, System):
        return None
    return dataclasses.replace(system, source=source)


def put(text: str, strict: bool, system: System) -> None:
    """Store ``system`` for ``text``; any failure (read-only folder, full disk) is ignored."""
    folder = cache_dir()
    if folder is None:
        return
    key = cache_key(text, strict)
    buffer = io.BytesIO()
    try:
        _Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(
            dataclasses.replace(system, source=None))
    except Exception:  # noqa: BLE001 - a system that cannot be pickled is simply not cached
        return
    if write_entry(_entry(folder, key), MAGIC, key, buffer.getvalue()):
        _trim(folder)


def _trim(folder: Path) -> None:
    """Remove the oldest entries beyond :data:`MAX_ENTRIES`."""
    found = []
    for e in os.scandir(folder):
        if e.name.startswith("fuzzylang-system-") and e.name.endswith(".cache"):
            with contextlib.suppress(OSError):
                found.append((e.stat().st_mtime_ns, e.path))
    for _, old in sorted(found)[:max(0, len(found) - MAX_ENTRIES)]:
        with contextlib.suppress(OSError):
            os.unlink(old)
