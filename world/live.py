"""The world's rerun recording, logged live as the run goes (a process module: imports rerun).

The same parts, through the same functions, as ``uucv sim --rrd``
(``uucv.record.rerun``): the layout and the static scene with the first row, then at every
lock-step instant the record's rows completed since the last (each vehicle's box, marker and
track, the spacing series), and at the end the rest of the rows, the whole paths, the
leader's heading and the events; so the saved ``.rrd`` holds what ``uucv sim --rrd``
writes.  Sinks: a file (``--rrd FILE``) and viewers (``--viewer``: one spawned on 127.0.0.1
and a free port, checked before the run; ``--connect-viewer URL``), in any combination.
The file is streamed into a hidden temporary name beside it and renamed at the end: a run
that fails, records nothing or is killed never leaves a file under the final name (nor
replaces one there); its folder must exist (it is never created).
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.parse
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from uucv.record.collect import RunRecord
from uucv.record.rerun import (
    RecordingError,
    StepLog,
    log_end,
    log_rows,
    log_start,
    scene_at_start,
    scene_of,
)
from uucv.record.result import RunResult
from uucv_common.files import temporary_beside
from uucv_common.ports import accepts, free_port

#: How long a spawned viewer may take to open its port, s.
VIEWER_START_S = 20.0
#: How long a spawned viewer must stay up once its port is open, s: it opens its window
#: just after, and exits at once when it cannot (no X server, no Wayland compositor).
VIEWER_SETTLE_S = 1.0
#: The environment variables of a display a viewer's window can open on (Linux).
DISPLAY_VARIABLES = ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET")
_ANSI = re.compile(r"\x1b\[[0-9;]*m")


def check_display(environ: Mapping[str, str] = os.environ) -> None:
    """A one-line :class:`RecordingError` when a viewer's window has nowhere to open (Linux
    without DISPLAY or WAYLAND_DISPLAY); elsewhere the windowing system is always there."""
    if sys.platform.startswith("linux") and not any(environ.get(v) for v in DISPLAY_VARIABLES):
        raise RecordingError("--viewer: no display for the viewer's window (DISPLAY and "
                             "WAYLAND_DISPLAY are unset); record with --rrd and open the file "
                             "where there is one")


def rerun_executable() -> str:
    """The ``rerun`` viewer beside this interpreter, else on PATH."""
    exe = Path(sys.executable).with_name("rerun")
    found = str(exe) if exe.exists() else shutil.which("rerun")
    if found is None:
        raise RecordingError("--viewer: no rerun executable found (pip install rerun-sdk)")
    return found


def spawn_viewer(*, start_s: float = VIEWER_START_S, settle_s: float = VIEWER_SETTLE_S) -> str:
    """Start a rerun viewer on 127.0.0.1 (``rr.spawn`` binds every interface) and a free
    port, and return the URL to stream to once it is up; the viewer outlives the run.

    Raises a one-line :class:`RecordingError` when it cannot start: no display, no
    executable, the viewer exited (its own error given), or no port open within
    ``start_s`` s (the viewer is then stopped).
    """
    check_display()
    exe, port = rerun_executable(), free_port()
    log = tempfile.TemporaryFile()  # what the viewer says, read only if it fails
    proc = subprocess.Popen([exe, "--port", str(port), "--bind", "127.0.0.1"],
                            stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                            start_new_session=True)
    deadline, up_since = time.monotonic() + start_s, None
    while proc.poll() is None:
        now = time.monotonic()
        if up_since is None and accepts("127.0.0.1", port, timeout_s=0.2):
            up_since = now
        if up_since is not None and now - up_since >= settle_s:
            log.close()
            return f"rerun+http://127.0.0.1:{port}/proxy"
        if now > deadline:  # the viewer's whole session: the rerun script and its binary
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            raise RecordingError(f"--viewer: the rerun viewer did not open port {port} "
                                 f"within {start_s:g} s")
        time.sleep(0.05)
    shown = ", ".join(f"{v}={os.environ[v]}" for v in DISPLAY_VARIABLES if os.environ.get(v))
    raise RecordingError(f"--viewer: the rerun viewer could not start ({shown}): "
                         f"{viewer_error(log, proc.returncode)}")


def viewer_error(log: Any, code: int) -> str:
    """The reason a viewer gave for exiting: its last ``Error:`` line (else its last line,
    else its exit status), colours removed."""
    log.seek(0)
    lines = [_ANSI.sub("", line).strip() for line in
             log.read().decode("utf-8", "replace").splitlines()]
    lines = [line for line in lines if line]
    errors = [line.removeprefix("Error:").strip() for line in lines if line.startswith("Error:")]
    last = (errors or lines or [f"exit status {code}"])[-1]
    if " os error at " in last:  # winit's "...: os error at SOURCE:LINE: what went wrong"
        last = last.rsplit(": ", 1)[-1]
    return last


def check_viewer_url(url: str, flag: str = "--connect-viewer") -> str:
    """``url`` (``rerun+http://HOST:PORT/proxy``) if a viewer listens there, else a one-line
    :class:`RecordingError` naming ``flag``."""
    parts = urllib.parse.urlsplit(url)
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in ("rerun", "rerun+http", "rerun+https") or not parts.hostname \
            or port is None:
        raise RecordingError(f"{flag}: {url}: expected rerun+http://HOST:PORT/proxy")
    if not accepts(parts.hostname, port):
        raise RecordingError(f"{flag}: {url}: no viewer listens there (start one with "
                             f"`rerun --bind 127.0.0.1 --port {port}`)")
    return url


class LiveRecording:
    """A rerun stream with the chosen sinks attached."""

    def __init__(self, *, rrd: Path | None = None, viewers: Sequence[str] = ()) -> None:
        import rerun as rr

        self.rr = rr
        self.rec = rr.RecordingStream("uucv")
        self.rec.set_log_time_enabled(False)  # simulation time only
        sinks: list[Any] = []
        self.partial: Path | None = None
        if rrd is not None:
            try:  # fail here, clearly, rather than in rerun's writer thread
                self.partial = temporary_beside(Path(rrd))
            except OSError as exc:
                raise RecordingError(f"--rrd: {rrd}: cannot write: {exc.strerror}") from None
            sinks.append(rr.FileSink(str(self.partial)))
        sinks += [rr.GrpcSink(url) for url in viewers]
        self.viewers = tuple(viewers)
        self.rrd = rrd
        self.rec.set_sinks(*sinks)  # the layout goes with the first row (it frames the start)
        self.steps: StepLog | None = None
        self.logged = 0  # rows of the record logged so far

    def rows(self, record: RunRecord, fields: Any) -> None:
        """Log the rows of ``record`` complete so far (those before its last instant
        collected, ``record.steps_done``) not logged yet; the layout and the static scene
        (``fields``) with the first."""
        steps = sorted(k for k in record.rows if k < record.steps_done)[self.logged:]
        if not steps:
            return
        if self.steps is None:
            scene = scene_at_start(record.plan, fields, record.rows[steps[0]]["state"])
            self.steps = log_start(self.rr, self.rec, scene, fields)
        for k in steps:
            row = record.rows[k]
            self.steps.log(k * record.plan.dt, row["state"], row["mode"])
        self.logged += len(steps)

    def finish(self, result: RunResult) -> Path | None:
        """Log the rest of the record (the rows not logged yet, the whole paths, the leader's
        heading, the events) and close the sinks; returns the ``.rrd`` path if any.  A
        viewer that did not take the stream (gone before it connected) is one line on
        stderr: the file and the run's other files are still written."""
        try:
            if self.steps is None:
                self.steps = log_start(self.rr, self.rec, scene_of(result), result.fields)
            log_rows(self.steps, result, self.logged)
            log_end(self.rr, self.rec, result)
            self.rec.flush()
        except RuntimeError as exc:  # rerun's gRPC sink failed: the viewer, not the file
            if not self.viewers:
                raise
            print(f"uucv: viewer {' '.join(self.viewers)}: the stream was not delivered "
                  f"({_ANSI.sub('', str(exc)).splitlines()[0]}); the files are written",
                  file=sys.stderr, flush=True)
        self.rec.disconnect()
        if self.partial is None:
            return None
        os.replace(self.partial, self.rrd)
        self.partial = None
        return self.rrd

    def discard(self) -> None:
        """Close the sinks; a recording not finished is removed (the final name untouched)."""
        if self.partial is None:
            return
        with contextlib.suppress(Exception):
            self.rec.disconnect()
        with contextlib.suppress(OSError):
            self.partial.unlink()
        self.partial = None
