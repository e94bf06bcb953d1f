"""``--viewer`` and ``--connect-viewer``: a viewer that cannot start or is not there stops
the run before it starts, with one line and exit 2 (nothing written); a viewer that drops
the stream later costs one line, and the recorded files are kept."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from tests.runtime.conftest import ROOT, uucv_env
from world.live import DISPLAY_VARIABLES, LiveRecording

RUN = ("--duration", "3", "--no-figures", "--quiet")


def _uucv(*args: str, **env: str) -> subprocess.CompletedProcess:
    """``uucv ARGS`` with no display variable set, then ``env``."""
    environ = {k: v for k, v in uucv_env().items() if k not in DISPLAY_VARIABLES}
    return subprocess.run([sys.executable, "-m", "uucv", *args], cwd=ROOT,
                          env={**environ, **env}, capture_output=True, text=True, timeout=120)


def _no_x_server() -> str:
    """A display name no X server serves on this machine."""
    n = next(n for n in range(90, 200) if not Path(f"/tmp/.X11-unix/X{n}").exists()
             and not Path(f"/tmp/.X{n}-lock").exists())
    return f":{n}"


@pytest.mark.parametrize("command", ["run", "world"])
def test_viewer_without_a_display_stops_before_the_run(tmp_path, command):
    out = tmp_path / "out"
    done = _uucv(command, "missions/paper.yaml", "--out", str(out), "--viewer", *RUN)
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        "uucv: --viewer: no display for the viewer's window (DISPLAY and WAYLAND_DISPLAY are "
        "unset); record with --rrd and open the file where there is one"]
    assert not out.exists()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 display names")
def test_viewer_that_cannot_open_its_window_stops_before_the_run(tmp_path):
    """A real rerun viewer, told to open its window on a display nobody serves: it exits,
    and its reason is the run's one line."""
    out, display = tmp_path / "out", _no_x_server()
    done = _uucv("run", "missions/paper.yaml", "--out", str(out), "--viewer", *RUN,
                 DISPLAY=display)
    assert done.returncode == 2
    (line,) = done.stderr.splitlines()
    assert line.startswith(f"uucv: --viewer: the rerun viewer could not start "
                           f"(DISPLAY={display}): ")
    assert "X server" in line
    assert not out.exists()


def test_connect_viewer_with_no_viewer_there_stops_before_the_run(tmp_path):
    with socket.socket() as s:  # a port nothing listens on (bound, never listening)
        s.bind(("127.0.0.1", 0))
        url = f"rerun+http://127.0.0.1:{s.getsockname()[1]}/proxy"
        out = tmp_path / "out"
        done = _uucv("world", "missions/paper.yaml", "--out", str(out), "--connect-viewer",
                     url, *RUN)
    assert done.returncode == 2
    assert done.stderr.splitlines() == [
        f"uucv: --connect-viewer: {url}: no viewer listens there (start one with "
        f"`rerun --bind 127.0.0.1 --port {url.split(':')[2].split('/')[0]}`)"]
    assert not out.exists()
    bad = _uucv("world", "missions/paper.yaml", "--out", str(out), "--connect-viewer",
                "http://example", *RUN)
    assert bad.returncode == 2 and bad.stderr.splitlines() == [
        "uucv: --connect-viewer: http://example: expected rerun+http://HOST:PORT/proxy"]


def test_a_viewer_that_drops_the_stream_costs_one_line_and_keeps_the_file(
        tmp_path, synthetic_result, capsys):
    """A listener that hangs up on every connection (a viewer gone mid-handshake): rerun's
    gRPC sink fails at the end; the .rrd is still written whole."""
    from rerun.chunk import RrdReader

    server = socket.create_server(("127.0.0.1", 0))
    stop = threading.Event()

    def hang_up() -> None:
        server.settimeout(0.1)
        while not stop.is_set():
            try:
                server.accept()[0].close()
            except OSError:
                pass

    thread = threading.Thread(target=hang_up, daemon=True)
    thread.start()
    url = f"rerun+http://127.0.0.1:{server.getsockname()[1]}/proxy"
    try:
        live = LiveRecording(rrd=tmp_path / "run.rrd", viewers=(url,))
        assert live.finish(synthetic_result(4)) == tmp_path / "run.rrd"
    finally:
        stop.set()
        thread.join(timeout=5)
        server.close()
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("uucv:")]
    assert len(lines) == 1
    assert lines[0].startswith(f"uucv: viewer {url}: the stream was not delivered (")
    assert lines[0].endswith("); the files are written")
    entities = {c.entity_path for c in RrdReader(tmp_path / "run.rrd").stream().to_chunks()}
    assert {"/world/terrain", "/world/vehicles/0"} <= entities
    assert sorted(os.listdir(tmp_path)) == ["run.rrd"]  # no partial file left beside it
