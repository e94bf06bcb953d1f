"""The entry format shared by fuzzylang's on-disk caches (the lark parser, resolved systems).

An entry is one file::

    magic + key (64 hex) + b"\\n" + sha256 of payload (64 hex) + b"\\n" + payload

written to a temporary file in the same folder and renamed into place, so a reader sees
either no entry or a whole one; the payload's digest is checked before anyone unpickles it.
Standard library only (the resolved-systems cache must not import lark).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from pathlib import Path

#: The environment variable of every on-disk cache: a folder, or ``off`` (also ``0``, ``no``,
#: empty) to switch the caches off.
ENV = "UUCV_PARSER_CACHE"


def cache_folder(default: Path) -> Path | None:
    """The folder of a cache's entries: ``$UUCV_PARSER_CACHE``, None when it switches the
    caches off, else ``default`` (the cache's package's ``__pycache__``)."""
    value = os.environ.get(ENV)
    if value is not None:
        return None if value.strip().lower() in ("", "off", "0", "no") else Path(value)
    return default


def read_payload(path: Path, magic: bytes, key: str) -> bytes | None:
    """The payload of a whole entry of ``key``; None when missing, unreadable, of another
    key or format, truncated or corrupt."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    header = len(magic) + 2 * 65
    if len(data) <= header or not data.startswith(magic):
        return None
    stored_key = data[len(magic):len(magic) + 64].decode("ascii", "replace")
    digest = data[len(magic) + 65:len(magic) + 129].decode("ascii", "replace")
    payload = data[header:]
    if stored_key != key or hashlib.sha256(payload).hexdigest() != digest:
        return None
    return payload


def write_entry(path: Path, magic: bytes, key: str, payload: bytes) -> bool:
    """Store the entry atomically; False (and nothing left behind) when the folder cannot be
    written (read-only, full disk)."""
    blob = (magic + key.encode("ascii") + b"\n" + hashlib.sha256(payload).hexdigest().encode()
            + b"\n" + payload)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(blob)
        os.replace(tmp, path)
        tmp = None
        return True
    except OSError:
        return False
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
