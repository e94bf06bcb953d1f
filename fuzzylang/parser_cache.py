"""An on-disk cache of the built lark parser, safe for read-only folders and parallel starts.

lark's own ``cache=`` option writes the cache file in place, so a process starting while
another writes it can read half a file.  Here an entry is one file::

    b"uucv-lark-cache 1\\n" + key (64 hex) + b"\\n" + sha256 of payload (64 hex) + b"\\n" + payload

where ``key`` hashes the grammar text, the lark options, lark's version and Python's, and the
payload is ``Lark.save``'s pickle.  It is written to a temporary file in the same folder and
renamed into place (atomic on POSIX and Windows), so a reader sees either no entry or a
whole one; the payload's digest is checked before it is unpickled.  A missing, stale,
corrupt or unreadable entry, or a folder that cannot be written, only means building the
parser again (never an error or a message).

The default folder is ``__pycache__`` beside this module (the trust of the code itself, as
for ``.pyc`` files); the environment variable ``UUCV_PARSER_CACHE`` names another folder, or
disables the cache when set to ``off``.
"""

from __future__ import annotations

import hashlib
import io
import sys
from pathlib import Path
from typing import Any

import lark
from lark import Lark

from fuzzylang.cache_file import cache_folder, read_payload, write_entry

MAGIC = b"uucv-lark-cache 1\n"


def default_dir() -> Path | None:
    """The cache folder: ``$UUCV_PARSER_CACHE``, ``None`` when it is ``off``, else
    ``fuzzylang/__pycache__``."""
    return cache_folder(Path(__file__).with_name("__pycache__"))


def cache_key(grammar: str, options: dict[str, Any]) -> str:
    """Hex digest naming one grammar built with one set of options by one lark and Python."""
    text = "\n".join([grammar, repr(sorted(options.items())), lark.__version__,
                      sys.version.split()[0]])
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def entry_path(cache_dir: Path, key: str) -> Path:
    return Path(cache_dir) / f"fuzzylang-grammar-{key[:16]}.lark-cache"


def load_or_build(grammar: str, options: dict[str, Any], cache_dir: Path | None) -> Lark:
    """The parser from a valid cache entry, else built from ``grammar`` (and stored)."""
    if cache_dir is None:
        return Lark(grammar, **options)
    key = cache_key(grammar, options)
    path = entry_path(cache_dir, key)
    parser = _load(path, key)
    if parser is not None:
        return parser
    parser = Lark(grammar, **options)
    _store(parser, path, key)
    return parser


def _load(path: Path, key: str) -> Lark | None:
    """The cached parser, or None for anything but a whole, matching entry."""
    payload = read_payload(path, MAGIC, key)
    if payload is None:
        return None
    try:
        return Lark.load(io.BytesIO(payload))
    except Exception:  # noqa: BLE001 - a bad entry only costs a rebuild
        return None


def _store(parser: Lark, path: Path, key: str) -> None:
    """Write the entry atomically; any failure (read-only folder, full disk) is ignored."""
    buffer = io.BytesIO()
    try:
        parser.save(buffer)
    except Exception:  # noqa: BLE001 - a parser lark cannot save is simply not cached
        return
    write_entry(path, MAGIC, key, buffer.getvalue())
