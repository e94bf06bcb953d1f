"""Files written whole or not at all: a temporary name beside the final one, then a rename.

:func:`atomic_file` is used by every writer of the shells (``uucv sim``'s outputs, ``uucv
tune``), so a full disk, a write error or a signal mid-write never leaves a truncated file
under a final name.  ``uucv fuzzy`` writes the same way with its own helper
(``fuzzylang.cli_files.replacing``): fuzzylang imports nothing of the project.

Documents are read with a bound (:func:`read_document`): a mission, gains or tuning spec
file named as ``/dev/zero`` or a pipe that never ends is refused after
:data:`MAX_DOCUMENT_BYTES`, not read until memory runs out.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

#: Largest YAML document uucv reads (a mission, a gains file, a tuning spec), bytes; the
#: largest shipped one is a few tens of kB.
MAX_DOCUMENT_BYTES = 16 * 1024**2


def read_document(path: str | Path, what: str = "file") -> bytes:
    """The bytes of the document ``path``, when they are at most :data:`MAX_DOCUMENT_BYTES`
    (a device or a pipe is read that far, then refused).

    Raises OSError when unreadable, ValueError (a message naming ``what``, not the path) when
    larger.
    """
    with open(path, "rb") as fh:
        data = fh.read(MAX_DOCUMENT_BYTES + 1)
    if len(data) > MAX_DOCUMENT_BYTES:
        raise ValueError(f"{what} is larger than {MAX_DOCUMENT_BYTES // 1024**2} MiB (is it a "
                         "device or an endless stream?)")
    return data


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def default_mode() -> int:
    """The permissions a plain ``open(path, "w")`` would give a new file (0o666 & ~umask)."""
    return 0o666 & ~_umask()


@contextlib.contextmanager
def atomic_file(path: Path, *, newline: str | None = None) -> Iterator[IO[str]]:
    """A text file open for writing at a temporary name, renamed to ``path`` on success.

    On any exception (OSError, KeyboardInterrupt, ...) the temporary file is deleted and
    ``path`` is left as it was.  The data are flushed to disk before the rename.
    """
    with _atomic(Path(path), "w", encoding="utf-8", newline=newline) as fh:
        yield fh


@contextlib.contextmanager
def atomic_binary_file(path: Path) -> Iterator[IO[bytes]]:
    """:func:`atomic_file` for bytes."""
    with _atomic(Path(path), "wb") as fh:
        yield fh


def temporary_beside(path: Path) -> Path:
    """A new, empty, hidden file beside ``path`` (``.NAME.XXXX.part``) for a writer that
    takes a file name; the caller renames it to ``path`` or removes it."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        os.chmod(tmp, default_mode())  # mkstemp makes 0600; give the usual permissions
    except OSError:
        os.unlink(tmp)
        raise
    return Path(tmp)


@contextlib.contextmanager
def _atomic(path: Path, mode: str, **how) -> Iterator[IO]:
    tmp = temporary_beside(path)
    try:
        with open(tmp, mode, **how) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def staging_dir(out: Path) -> Iterator[Path]:
    """A hidden temporary folder inside ``out`` for writers that take a folder; removed
    (with whatever is left in it) on exit."""
    stage = Path(tempfile.mkdtemp(prefix=".uucv-staging-", dir=out))
    try:
        yield stage
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` through :func:`atomic_file`."""
    with atomic_file(Path(path)) as fh:
        fh.write(text)
    return Path(path)
