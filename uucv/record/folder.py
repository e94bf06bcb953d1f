"""An output folder (``--out``) that uucv writes into: a lock, a manifest and the checks.

Every command that writes a folder of results (``uucv sim``, ``uucv run`` / ``uucv world``,
``uucv sweep``) goes through :func:`output_folder`:

- the folder is locked (``fcntl.flock`` on ``.uucv-lock`` in it) for the whole run: a second
  run into the same folder is refused with one line naming the first one's pid;
- no output may land on an input of the run (the mission file, its rule files, gains, ANNFL,
  a tuner's spec): that is refused, even with ``--force``;
- a file this run would write that exists and that no manifest names (the user's own, or one
  of an uucv older than the manifest) is refused unless ``--force`` is given;
- at the end, the files named by the earlier run's manifest that this run did not write again
  are removed, every replaced or removed file is reported (one line each), and the manifest
  ``.uucv-outputs.json`` is written (atomically) with the names this run wrote.

Nothing the manifest does not name is ever removed.  docs/outputs.md says the same for users.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import tempfile
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from uucv_common.errors import UucvError
from uucv_common.files import write_text_atomic

#: The list of files the last uucv run wrote into the folder (JSON).
MANIFEST = ".uucv-outputs.json"
#: The lock file, present while a run holds the folder.
LOCK = ".uucv-lock"


class FolderError(UucvError):
    """The output folder cannot be used (missing, busy, or a name collides)."""


def prepare_dir(path: str | Path, flag: str = "--out") -> tuple[Path, bool]:
    """The folder ``path``, created if missing and checked writable: (folder, created here)."""
    if not str(path).strip():
        raise FolderError(f"{flag}: empty folder name (use {flag} . for the current folder)")
    out = Path(path)
    try:  # a name the system refuses (a component over 255 bytes: ENAMETOOLONG) raises here
        exists, folder = out.exists(), out.is_dir()
    except OSError as exc:
        raise FolderError(f"{flag}: cannot use {out}: {exc.strerror or exc}") from None
    if exists and not folder:
        raise FolderError(f"{flag}: {out} exists and is not a folder")
    created = not exists
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FolderError(f"{flag}: cannot create {out}: {exc.strerror or exc}") from None
    try:  # fail now, not after a long run
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        remove_if_empty(out, created)
        raise FolderError(f"{flag}: cannot write into {out}: {exc.strerror or exc}") from None
    return out, created


def remove_if_empty(out: Path, created: bool) -> None:
    """Remove the folder this run created when nothing was left in it."""
    if created:
        with contextlib.suppress(OSError):
            out.rmdir()


def read_manifest(out: Path) -> frozenset[str]:
    """The file names the manifest in ``out`` lists (empty when there is none or it is not
    one uucv wrote: an unreadable manifest names nothing, so nothing is removed)."""
    try:
        doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
        names = doc["files"]
    except (OSError, ValueError, TypeError, KeyError):
        return frozenset()
    if not isinstance(names, list):
        return frozenset()
    return frozenset(n for n in names if isinstance(n, str) and _plain_name(n))


def _plain_name(name: str) -> bool:
    """A file name directly in the folder (a manifest never reaches outside it)."""
    return name not in ("", ".", "..", MANIFEST, LOCK) and "/" not in name and "\0" not in name


def write_manifest(out: Path, names: Iterable[str], command: str) -> None:
    doc = {"written_by": f"uucv {command}", "files": sorted(set(names))}
    write_text_atomic(out / MANIFEST, json.dumps(doc, indent=2) + "\n")


def same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def input_named(target: Path, inputs: Iterable[Path]) -> Path | None:
    """The input that ``target`` is (the same file, through any path or link), or None."""
    return next((p for p in inputs if same_file(target, p)), None)


def check_not_input(target: Path, inputs: Iterable[Path], flag: str) -> None:
    """Refuse to write ``target`` when it is one of the run's input files."""
    hit = input_named(target, inputs)
    if hit is not None:
        same = "" if Path(os.path.abspath(hit)) == Path(os.path.abspath(target)) else \
            f" (the same file as {hit})"
        raise FolderError(f"{flag}: {target} is an input of this run{same}; uucv will not "
                          "write over it: choose another output")


class FolderLock:
    """``flock`` on ``out/.uucv-lock`` (held until :meth:`release`); the file holds the pid."""

    def __init__(self, out: Path, flag: str) -> None:
        self.path = out / LOCK
        for _ in range(20):  # the file may be removed by the run that held it: open again
            fd = self._open(flag)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                pid = _read_pid(fd)
                os.close(fd)
                if exc.errno not in (errno.EAGAIN, errno.EACCES):
                    raise FolderError(f"{flag}: cannot lock {self.path}: "
                                      f"{exc.strerror or exc}") from None
                who = f"pid {pid}" if pid else "pid unknown"
                raise FolderError(f"{flag}: {out} is in use by another uucv run ({who}); "
                                  "wait for it to finish or choose another folder") from None
            if self._still_ours(fd):
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode())
                self.fd: int | None = fd
                return
            os.close(fd)
        raise FolderError(f"{flag}: cannot lock {self.path}: it keeps changing")

    def _open(self, flag: str) -> int:
        try:
            return os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise FolderError(f"{flag}: cannot create {self.path}: "
                              f"{exc.strerror or exc}") from None

    def _still_ours(self, fd: int) -> bool:
        try:
            return os.stat(self.path).st_ino == os.fstat(fd).st_ino
        except OSError:
            return False

    def release(self) -> None:
        if self.fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path)  # still locked: a waiting run sees the file change
        os.close(self.fd)
        self.fd = None


def _read_pid(fd: int) -> int | None:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


@dataclass
class OutputFolder:
    """A locked output folder during a run (made by :func:`output_folder`)."""

    path: Path
    command: str
    inputs: tuple[Path, ...]
    #: The names the earlier run's manifest lists.
    earlier: frozenset[str]
    #: The names this run may write that existed when it started.
    existed: frozenset[str]
    written: list[str] = field(default_factory=list)
    finished: bool = False

    def wrote(self, paths: Iterable[Path]) -> None:
        """Note files this run wrote into the folder (others are ignored)."""
        for p in paths:
            p = Path(p)
            if p.parent.resolve() == self.path.resolve() and p.name not in self.written:
                self.written.append(p.name)

    def finish(self, err: TextIO, *, continued: Iterable[str] = ()) -> None:
        """The run wrote everything: report what it replaced, remove the earlier run's files it
        did not write again, write the manifest.  ``continued``: outputs this run took up and
        extended (a sweep's results table), not reported as replaced."""
        mine = set(self.written)
        for name in self.written:
            if name in self.existed and name not in continued:
                how = ("from an earlier uucv run" if name in self.earlier else
                       "not written by uucv; --force")
                err.write(f"uucv: replaced {self.path / name}: {how}\n")
        for name in sorted(self.earlier - mine):
            stale = self.path / name
            if not stale.is_file() or stale.is_symlink() or input_named(stale, self.inputs):
                continue
            try:
                stale.unlink()
            except OSError as exc:
                mine.add(name)  # still ours: the next run tries again
                err.write(f"uucv: warning: {stale} is from an earlier run and could not be "
                          f"removed: {exc.strerror or exc}\n")
            else:
                err.write(f"uucv: removed {stale}: from an earlier uucv run, not written by "
                          "this one\n")
        write_manifest(self.path, mine, self.command)
        self.finished = True

    def close_unfinished(self) -> None:
        """The run stopped before :meth:`finish`: the manifest keeps naming every file of this
        or the earlier run that is still there, so none becomes "the user's"."""
        names = {n for n in (*self.earlier, *self.written) if (self.path / n).is_file()}
        if names:
            write_manifest(self.path, names, self.command)
        else:
            with contextlib.suppress(OSError):
                (self.path / MANIFEST).unlink()


def check_names(out: Path, outputs: Iterable[str], inputs: tuple[Path, ...], *,
                earlier: frozenset[str], force: bool, flag: str) -> frozenset[str]:
    """Refuse outputs that would land on an input, or on a file no manifest names (unless
    ``force``); returns the output names that exist now."""
    existed = set()
    for name in outputs:
        target = out / name
        if not (target.exists() or target.is_symlink()):
            continue
        check_not_input(target, inputs, flag)
        if not target.is_file() or target.is_symlink():
            raise FolderError(f"{flag}: {target} exists and is not a plain file; uucv will "
                              "not replace it: move it away or choose another folder")
        if name not in earlier and not force:
            raise FolderError(f"{flag}: {target} exists and no uucv run wrote it (no {MANIFEST} "
                              "names it): move it away, choose another folder, or pass --force "
                              "to replace it")
        existed.add(name)
    return frozenset(existed)


@contextlib.contextmanager
def output_folder(path: str | Path, *, command: str, outputs: Iterable[str],
                  inputs: Iterable[Path] = (), force: bool = False, flag: str = "--out"
                  ) -> Iterator[OutputFolder]:
    """The folder ``path`` prepared, locked and checked for a run that may write the file
    names ``outputs``; see the module's docstring.  Call :meth:`OutputFolder.finish` when
    everything is written; on leaving without it the manifest names what is there."""
    out, created = prepare_dir(path, flag)
    try:
        lock = FolderLock(out, flag)
    except FolderError:
        remove_if_empty(out, created)
        raise
    try:
        inputs = tuple(Path(p) for p in inputs)
        outputs = tuple(dict.fromkeys(outputs))
        earlier = read_manifest(out)
        folder = OutputFolder(out, command, inputs, earlier,
                              check_names(out, outputs, inputs, earlier=earlier, force=force,
                                          flag=flag))
        # Claim the names now (those not there yet): a run killed before its end still leaves
        # a manifest naming every file it may have written.
        claimed = earlier | {n for n in outputs if n not in folder.existed}
        write_manifest(out, claimed, command)
        try:
            yield folder
        finally:
            if not folder.finished:
                folder.close_unfinished()
    finally:
        lock.release()
        remove_if_empty(out, created)


def probe(path: str | Path, *, outputs: Iterable[str], inputs: Iterable[Path] = (),
          force: bool = False, flag: str = "--out") -> Path:
    """The checks of :func:`output_folder` (folder, lock, names) without writing anything, for
    a launcher whose child process writes the folder; returns the folder."""
    out, created = prepare_dir(path, flag)
    try:
        lock = FolderLock(out, flag)
        try:
            check_names(out, tuple(outputs), tuple(Path(p) for p in inputs),
                        earlier=read_manifest(out), force=force, flag=flag)
        finally:
            lock.release()
    except FolderError:
        remove_if_empty(out, created)
        raise
    return out
