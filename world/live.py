"""The world's rerun recording, logged live as the run goes (a process module: imports rerun).

At every lock-step instant the vehicles' positions go to ``world/live`` (one point per
vehicle, labelled with its id, on the ``time`` timeline); at the end the whole record goes to
the same stream with ``uucv.record.rerun.write_recording`` (terrain, boxes, tracks, the paper's
plots, events), so the saved ``.rrd`` holds the same entities as ``uucv sim --rrd`` plus the
live points.  Sinks: a file (``--rrd FILE``), a spawned viewer (``--viewer``, bound to
127.0.0.1) or a running viewer (``--connect-viewer URL``), in any combination.
The file is streamed into a hidden temporary name beside it and renamed at the end: a run
that fails, records nothing or is killed never leaves a file under the final name (nor
replaces one there); its folder must exist (it is never created).
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Any

import numpy as np

from uucv.record.rerun import TIMELINE, RecordingError, default_blueprint
from uucv_common.files import temporary_beside
from world import state as S

#: Port of a viewer spawned with ``--viewer``.
VIEWER_PORT = 9876


def spawn_viewer(port: int = VIEWER_PORT) -> str:
    """Start a rerun viewer bound to 127.0.0.1 only (``rr.spawn`` binds every interface) and
    return the URL to stream to; the viewer outlives the run."""
    import shutil
    import subprocess
    import sys

    exe = Path(sys.executable).with_name("rerun")
    exe = str(exe) if exe.exists() else shutil.which("rerun")
    if exe is None:
        raise RecordingError("--viewer: no rerun executable found (pip install rerun-sdk)")
    subprocess.Popen([exe, "--port", str(port), "--bind", "127.0.0.1"],
                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                     stderr=subprocess.DEVNULL, start_new_session=True)
    return f"rerun+http://127.0.0.1:{port}/proxy"


class LiveRecording:
    """A rerun stream with the chosen sinks attached."""

    def __init__(self, *, rrd: Path | None = None, viewer: bool = False,
                 connect_viewer: str | None = None) -> None:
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
        if viewer:
            sinks.append(rr.GrpcSink(spawn_viewer()))
        if connect_viewer:
            sinks.append(rr.GrpcSink(connect_viewer))
        self.rrd = rrd
        self.rec.set_sinks(*sinks, default_blueprint=default_blueprint())

    def instant(self, t: float, ids: np.ndarray, states: np.ndarray) -> None:
        """The vehicles ``ids`` at time ``t`` s (their state rows, ``world.state``)."""
        self.rec.set_time(TIMELINE, duration=float(t))
        self.rec.log("world/live", self.rr.Points3D(
            states[:, [S.X, S.Y, S.Z]], labels=[str(int(k)) for k in ids], radii=0.8))

    def finish(self, result) -> Path | None:
        """Log the whole record and close the sinks; returns the ``.rrd`` path if any."""
        from uucv.record.rerun import write_recording

        write_recording(result, None, recording=self.rec)
        self.rec.flush()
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
