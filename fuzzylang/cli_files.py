"""File input and output of ``uucv fuzzy``: whole files or none, one-line errors.

Writes go to a temporary name beside the target, are flushed to disk and renamed over it
(:func:`replacing`), so a full disk or a signal never leaves half a rule file or image;
standard input must be UTF-8; a conversion never writes onto its own input.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

from fuzzylang.errors import FuzzyError


class FuzzyCliError(FuzzyError):
    """A bad command-line input of ``uucv fuzzy`` (file, flag, CSV); the message starts with
    the file it is about."""

    def __init__(self, message: str) -> None:
        super().__init__(message, path=None)


def new_file_mode() -> int:
    """The permissions ``open(path, "w")`` gives a new file: 0o666 less the umask."""
    mask = os.umask(0o022)  # the only way to read the umask is to set it, then put it back
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def replacing(path: str, *, suffix: str = ".part") -> Iterator[str]:
    """A temporary file name in ``path``'s folder for the block to write; when the block ends
    normally the file is synced to disk, given the usual permissions and renamed onto ``path``.
    On any exception (OSError, KeyboardInterrupt, ...) it is removed and ``path`` is untouched.
    ``suffix`` ends the temporary name (matplotlib picks an image format from it)."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=target.parent)
    os.close(fd)
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(tmp, new_file_mode())  # mkstemp makes 0o600
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_text(path: str, text: str) -> None:
    """``text`` (UTF-8) to ``path`` through :func:`replacing`; a failure is one line naming
    ``path``."""
    try:
        with replacing(path) as tmp, open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        raise FuzzyCliError(f"{path}: cannot write: {exc.strerror or exc}") from None


@contextlib.contextmanager
def writing_stdout() -> Iterator[None]:
    """A block that writes to standard output, flushed at its end; a write error (a full
    disk under ``> out.csv``, ``> /dev/full``) is one line naming stdout.  What could not be
    written is dropped, so the interpreter's own flush at exit does not fail a second time.
    A closed pipe (``| head``) is left to the caller."""
    try:
        yield
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as exc:
        _drop_stdout()
        raise FuzzyCliError(f"stdout: cannot write: {exc.strerror or exc}") from None


def _drop_stdout() -> None:
    """Point file descriptor 1 at the null device: the text still buffered for it goes
    nowhere instead of raising again when the interpreter flushes it at exit."""
    with contextlib.suppress(OSError, ValueError):  # no descriptor (a test's capture)
        fd = sys.stdout.fileno()
        null = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(null, fd)
        finally:
            os.close(null)


def stdin_text() -> str:
    """Standard input as UTF-8 text; other bytes are a one-line error, not a traceback."""
    data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read()
    if isinstance(data, str):
        return data
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FuzzyCliError(f"<stdin>: CSV is not UTF-8 text (byte {exc.start}); save it as "
                            "UTF-8") from None


def same_file(a: str, b: str) -> bool:
    """Whether two paths name one file, however spelled (``./x``, symlinks, hard links)."""
    try:
        return os.path.samefile(a, b)
    except OSError:  # b does not exist (yet): compare the resolved spellings
        return Path(a).resolve() == Path(b).resolve()


def save_figure(fig, path: str) -> None:
    """The image through :func:`replacing`; a failure is one line naming ``path``."""
    from fuzzylang import plotting

    tmp = None
    try:
        with replacing(path, suffix=Path(path).suffix) as tmp:
            plotting.save(fig, tmp)
    except (FuzzyError, OSError) as exc:  # name the file the user asked for, not the temporary
        why = getattr(exc, "strerror", None) or str(exc)
        why = why.replace(tmp, path) if tmp else why
        raise FuzzyCliError(why if why.startswith(path) else f"{path}: cannot write: {why}"
                            ) from None
