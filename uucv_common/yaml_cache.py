"""YAML documents read strictly once, then from an on-disk cache without importing PyYAML.

An agent process reads the mission file and its gains file (a 33 KB document) at every
start; :func:`cached_load_yaml` gives what :func:`uucv_common.strict_yaml.load_yaml` gives,
from a cache entry (:mod:`uucv_common.disk_cache`, kind ``yaml``) when the same text was read
before by the same reader.  An entry is looked up by the SHA-256 of the text, Python's
version, and the name, size and modification time of the reader's files (``strict_yaml.py``,
this module, PyYAML's package): an edited reader or another PyYAML invalidates every entry,
like a ``.pyc``.  The payload is the document in :mod:`marshal`'s format (plain dicts, lists,
strings and numbers; a document with other values, such as YAML timestamps, is not stored).
Only documents that were read without error are stored, so every error, with its line and
column, comes from the reader itself.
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

from uucv_common import disk_cache
from uucv_common.disk_cache import file_stamp

#: The kind of this module's entries in :mod:`uucv_common.disk_cache`.
KIND = "yaml"
_HERE = Path(__file__).parent


def reader_stamp() -> str:
    """Python's version and the files of the reader (this module, ``strict_yaml.py``,
    PyYAML's package, found without importing it)."""
    spec = importlib.util.find_spec("yaml")
    parts = [sys.version.split()[0], file_stamp(_HERE / "strict_yaml.py"), file_stamp(__file__),
             file_stamp(spec.origin if spec is not None else None)]
    if spec is not None and spec.submodule_search_locations:
        folder = Path(next(iter(spec.submodule_search_locations)))
        with contextlib.suppress(OSError):
            parts += [file_stamp(e.path)
                      for e in sorted(os.scandir(folder), key=lambda e: e.name)
                      if e.name.endswith((".py", ".so"))]
    return "\n".join(parts)


def cache_key(text: str) -> str:
    """Hex digest naming one text read by this reader."""
    h = hashlib.sha256(reader_stamp().encode("utf-8", "surrogatepass"))
    h.update(b"\n")
    h.update(text.encode("utf-8", "surrogatepass"))
    return h.hexdigest()


def cached_load_yaml(text: str, source: str) -> Any:
    """:func:`uucv_common.strict_yaml.load_yaml` of ``text`` (its errors name ``source``),
    from the cache when this text was read before."""
    key = cache_key(text) if disk_cache.cache_dir() is not None else None
    if key is not None:
        payload = disk_cache.get(KIND, key)
        if payload is not None:
            try:
                return marshal.loads(payload)
            except (EOFError, ValueError, TypeError):  # a bad entry only costs a read
                pass
    from uucv_common.strict_yaml import load_yaml

    document = load_yaml(text, source)
    if key is not None:
        with contextlib.suppress(ValueError):  # a datetime, ...: not stored
            disk_cache.put(KIND, key, marshal.dumps(document))
    return document
