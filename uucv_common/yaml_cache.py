"""YAML documents read strictly once, then from an on-disk cache without importing PyYAML.

An agent process reads the mission file and its gains file (a 33 KB document) at every
start; :func:`cached_load_yaml` gives what :func:`uucv_common.strict_yaml.load_yaml` gives,
from a cache entry when the same text was read before by the same reader.  An entry is
looked up by the SHA-256 of the text, Python's version, and the name, size and modification
time of the reader's files (``strict_yaml.py``, this module, PyYAML's package): an edited
reader or another PyYAML invalidates every entry, like a ``.pyc``.  The payload is the
document in :mod:`marshal`'s format (plain dicts, lists, strings and numbers only; a document
with other values, such as YAML timestamps, is not stored), written in
:mod:`fuzzylang.cache_file`'s entry format (atomic, its digest checked before it is read).
Only documents that were read without error are stored, so every error, with its line and
column, comes from the reader itself.

The entries live in ``uucv_common/__pycache__``; the switch of the rule parser's caches
(``UUCV_PARSER_CACHE``: another folder, or ``off``) applies here too.  A missing, stale,
corrupt or unwritable entry only means reading the text again.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import marshal
import os
import sys
from pathlib import Path
from typing import Any

from fuzzylang.cache_file import read_payload, write_entry

MAGIC = b"uucv-yaml-cache 1\n"
#: The on-disk caches' switch (``fuzzylang.parser_cache.ENV``; not imported: it imports lark).
ENV = "UUCV_PARSER_CACHE"
#: At most this many entries are kept (the oldest go when a new one is stored).
MAX_ENTRIES = 64
_HERE = Path(__file__).parent
_PREFIX = "uucv-yaml-"


def cache_dir() -> Path | None:
    """The folder of the entries, or None when the caches are switched off."""
    value = os.environ.get(ENV)
    if value is not None:
        return None if value.strip().lower() in ("", "off", "0", "no") else Path(value)
    return _HERE / "__pycache__"


def _stamp(path: str | os.PathLike | None) -> str:
    try:
        st = os.stat(path) if path is not None else None
    except OSError:
        st = None
    return f"{path}:{st.st_size}:{st.st_mtime_ns}" if st is not None else f"{path}:none"


def reader_stamp() -> str:
    """Python's version and the files of the reader (this module, ``strict_yaml.py``,
    PyYAML's package, found without importing it)."""
    spec = importlib.util.find_spec("yaml")
    parts = [sys.version.split()[0], _stamp(_HERE / "strict_yaml.py"), _stamp(__file__),
             _stamp(spec.origin if spec is not None else None)]
    if spec is not None and spec.submodule_search_locations:
        folder = Path(next(iter(spec.submodule_search_locations)))
        with contextlib.suppress(OSError):
            parts += [_stamp(e.path) for e in sorted(os.scandir(folder), key=lambda e: e.name)
                      if e.name.endswith((".py", ".so"))]
    return "\n".join(parts)


def cache_key(text: str) -> str:
    """Hex digest naming one text read by this reader."""
    h = hashlib.sha256(reader_stamp().encode("utf-8", "surrogatepass"))
    h.update(b"\n")
    h.update(text.encode("utf-8", "surrogatepass"))
    return h.hexdigest()


def _entry(folder: Path, key: str) -> Path:
    return folder / f"{_PREFIX}{key[:24]}.cache"


def cached_load_yaml(text: str, source: str) -> Any:
    """:func:`uucv_common.strict_yaml.load_yaml` of ``text`` (its errors name ``source``),
    from the cache when this text was read before."""
    folder = cache_dir()
    key = cache_key(text) if folder is not None else ""
    if folder is not None:
        payload = read_payload(_entry(folder, key), MAGIC, key)
        if payload is not None:
            try:
                return marshal.loads(payload)
            except (EOFError, ValueError, TypeError):  # a bad entry only costs a read
                pass
    from uucv_common.strict_yaml import load_yaml

    document = load_yaml(text, source)
    if folder is not None:
        _store(folder, key, document)
    return document


def _store(folder: Path, key: str, document: Any) -> None:
    """Store ``document``; a value marshal cannot write, or any failure to write, is
    ignored."""
    try:
        payload = marshal.dumps(document)
    except ValueError:  # a datetime, a set, ...: not stored
        return
    if write_entry(_entry(folder, key), MAGIC, key, payload):
        _trim(folder)


def _trim(folder: Path) -> None:
    """Remove the oldest entries beyond :data:`MAX_ENTRIES`."""
    found = []
    with contextlib.suppress(OSError):
        for e in os.scandir(folder):
            if e.name.startswith(_PREFIX) and e.name.endswith(".cache"):
                with contextlib.suppress(OSError):
                    found.append((e.stat().st_mtime_ns, e.path))
    for _, old in sorted(found)[:max(0, len(found) - MAX_ENTRIES)]:
        with contextlib.suppress(OSError):
            os.unlink(old)
