"""File input and output of ``uucv fuzzy``: whole files or none, one-line errors.

Writes go through a temporary name beside the target and a rename
(:mod:`uucv_common.files`), so a full disk or a signal never leaves half a rule file or image;
standard input must be UTF-8; a conversion never writes onto its own input.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from pathlib import Path

from uucv_common.errors import UucvError


class FuzzyCliError(UucvError):
    """A bad command-line input of ``uucv fuzzy`` (file, flag, CSV)."""


def write_text(path: str, text: str) -> None:
    """``text`` to ``path`` through a temporary file; a failure is one line naming ``path``."""
    from uucv_common.files import write_text_atomic

    try:
        write_text_atomic(path, text)
    except OSError as exc:
        raise FuzzyCliError(f"{path}: cannot write: {exc.strerror or exc}") from None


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
    """The image through a temporary file beside ``path``, renamed when complete."""
    from fuzzylang import plotting
    from uucv_common.files import default_mode

    target = Path(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix,
                                   dir=target.parent if str(target.parent) else ".")
    except OSError as exc:
        raise FuzzyCliError(f"{path}: cannot write: {exc.strerror or exc}") from None
    os.close(fd)
    try:
        plotting.save(fig, tmp)
        os.chmod(tmp, default_mode())
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, UucvError | OSError):  # name the file the user asked for
            why = getattr(exc, "strerror", None) or str(exc).replace(tmp, path)
            raise FuzzyCliError(why if why.startswith(path) else f"{path}: cannot write: {why}"
                                ) from None
        raise
