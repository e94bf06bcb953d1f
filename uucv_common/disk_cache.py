"""On-disk cache entries for what a process start would otherwise recompute (an agent's YAML
documents, its ANNFL table), safe for read-only folders and parallel starts.

An entry of kind ``K`` is one file ``uucv-K-<key>.cache`` in :mod:`fuzzylang.cache_file`'s
format (written to a temporary file and renamed into place, its payload's digest checked
before anyone reads it), its key a hex digest the caller makes of everything the payload
depends on (:func:`file_stamp` of the code that made it).  The entries live in
``uucv_common/__pycache__``; the switch of the rule parser's caches (``UUCV_PARSER_CACHE``:
another folder, or ``off``) applies here too.  A missing, stale, corrupt or unwritable entry
only means computing again; the newest :data:`MAX_ENTRIES` of each kind are kept.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

from fuzzylang.cache_file import cache_folder, read_payload, write_entry

#: At most this many entries of each kind are kept (the oldest go when a new one is stored).
MAX_ENTRIES = 64
_HERE = Path(__file__).parent


def cache_dir() -> Path | None:
    """The folder of the entries, or None when the caches are switched off."""
    return cache_folder(_HERE / "__pycache__")


def file_stamp(path: str | os.PathLike | None) -> str:
    """``path``'s name, size and modification time (an edited file: another stamp)."""
    try:
        st = os.stat(path) if path is not None else None
    except OSError:
        st = None
    return f"{path}:{st.st_size}:{st.st_mtime_ns}" if st is not None else f"{path}:none"


def _magic(kind: str) -> bytes:
    return f"uucv-{kind}-cache 1\n".encode("ascii")


def _entry(folder: Path, kind: str, key: str) -> Path:
    return folder / f"uucv-{kind}-{key[:24]}.cache"


def get(kind: str, key: str) -> bytes | None:
    """The payload stored for ``key`` (64 hex digits), or None."""
    folder = cache_dir()
    if folder is None:
        return None
    return read_payload(_entry(folder, kind, key), _magic(kind), key)


def put(kind: str, key: str, payload: bytes) -> None:
    """Store ``payload`` for ``key``; any failure (read-only folder, full disk) is ignored."""
    folder = cache_dir()
    if folder is not None and write_entry(_entry(folder, kind, key), _magic(kind), key,
                                          payload):
        _trim(folder, kind)


def _trim(folder: Path, kind: str) -> None:
    """Remove the oldest entries of ``kind`` beyond :data:`MAX_ENTRIES`."""
    found = []
    prefix = f"uucv-{kind}-"
    with contextlib.suppress(OSError):
        for e in os.scandir(folder):
            if e.name.startswith(prefix) and e.name.endswith(".cache"):
                with contextlib.suppress(OSError):
                    found.append((e.stat().st_mtime_ns, e.path))
    for _, old in sorted(found)[:max(0, len(found) - MAX_ENTRIES)]:
        with contextlib.suppress(OSError):
            os.unlink(old)
