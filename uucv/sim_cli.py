"""``uucv sim MISSION --out DIR``: run a mission in one process and write its results.

Writes ``trajectories.csv`` and ``summary.json`` first (so nothing computed is lost), then the
paper's figures (``uucv.figures``) and, with ``--rrd``, the rerun recording
(``uucv.recording``).  A progress bar goes to stderr; the summary to stdout.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
from pathlib import Path
from typing import TextIO

from uucv_common.errors import UucvError

#: Summary keys printed after a run: (key, label, unit).
SHOWN: tuple[tuple[str, str, str], ...] = (
    ("switch_time_s", "switch to decentralized", "s"),
    ("settling_time_s", "spacing settled (+/-1 ft)", "s"),
    ("spacing_error_rms_ft", "spacing error RMS, last half", "ft"),
    ("spacing_error_max_ft", "spacing error max, last half", "ft"),
    ("leader_heading_rms_deg", "leader heading RMS error", "deg"),
    ("min_separation_ft", "closest approach", "ft"),
    ("along_track_drift_max_ft", "along-track drift max", "ft"),
    ("vehicles_inside_field", "inside the field", ""),
)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "sim", help="run a mission in one process (the reference run)",
        description="Run a mission in one process and write trajectories.csv, summary.json, "
                    "the paper's figures and, with --rrd, the rerun recording.rrd to --out.")
    p.add_argument("mission", help="mission YAML file (e.g. missions/paper.yaml)")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output folder (created if missing)")
    p.add_argument("--seed", type=int, metavar="N",
                   help="replace the mission's seed (terrain and friction)")
    p.add_argument("--duration", type=float, metavar="S", help="replace the duration, s")
    p.add_argument("--rrd", action="store_true", help="also write the rerun recording.rrd")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sim)


class ProgressBar:
    """A one-line progress bar on a terminal; a line per 10 % otherwise."""

    def __init__(self, stream: TextIO, dt: float, width: int = 30) -> None:
        self.stream, self.dt, self.width = stream, dt, width
        self.tty = stream.isatty()
        self.start = time.monotonic()
        self.last_decile = -1

    def __call__(self, k: int, total: int) -> None:
        frac = k / total if total else 1.0
        text = (f"sim {self._bar(frac)} {100 * frac:3.0f}%  t = {k * self.dt:6.1f} / "
                f"{total * self.dt:.0f} s  ({time.monotonic() - self.start:4.1f} s elapsed)")
        if self.tty:
            self.stream.write("\r" + text + ("\n" if k >= total else ""))
        elif int(10 * frac) > self.last_decile:
            self.last_decile = int(10 * frac)
            self.stream.write(text + "\n")
        self.stream.flush()

    def _bar(self, frac: float) -> str:
        done = int(round(self.width * frac))
        return "[" + "#" * done + "." * (self.width - done) + "]"


def _output_dir(path: str) -> Path:
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UucvError(f"--out: {out} exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UucvError(f"--out: cannot create {out}: {exc.strerror}") from None
    return out


def _optional(module: str, function: str):
    """``module.function``, or None with the reason when the module (or a library) is missing."""
    try:
        return getattr(importlib.import_module(module), function), None
    except ImportError as exc:
        return None, f"{module} unavailable ({exc})"


def write_extras(result, out: Path, *, figures: bool, rrd: bool, err: TextIO) -> list[Path]:
    """Figures and recording; a missing module or plotting library is reported, not fatal."""
    written: list[Path] = []
    if figures:
        write_figures, why = _optional("uucv.figures", "write_figures")
        if write_figures is None:
            err.write(f"uucv: figures skipped: {why}; install the plot extra "
                      "(pip install -e '.[plot]')\n")
        else:
            written += list(write_figures(result, out))
    if rrd:
        write_recording, why = _optional("uucv.recording", "write_recording")
        if write_recording is None:
            err.write(f"uucv: recording skipped: {why}\n")
        else:
            path = out / "recording.rrd"
            write_recording(result, path)
            written.append(path)
    return written


def format_summary(summary: dict) -> list[str]:
    """The headline numbers of a run, one per line."""
    lines = []
    for key, label, unit in SHOWN:
        value = summary.get(key)
        text = "n/a" if value is None else (f"{value:.3f}" if isinstance(value, float)
                                            else str(value).lower())
        lines.append(f"  {label:<30} {text} {unit}".rstrip())
    return lines


def cmd_sim(args: argparse.Namespace, *, out_stream: TextIO | None = None,
            err_stream: TextIO | None = None) -> int:
    from uucv import output, sim
    from uucv_common.mission import load_mission

    out_stream = out_stream or sys.stdout
    err_stream = err_stream or sys.stderr
    mission = load_mission(args.mission).with_overrides(seed=args.seed, duration_s=args.duration)
    out = _output_dir(args.out)
    progress = None if args.quiet else ProgressBar(err_stream, mission.dt_s)
    result = sim.run(mission, progress=progress)
    files = [output.write_trajectories(result, out / "trajectories.csv"),
             output.write_summary(result, out / "summary.json")]
    files += write_extras(result, out, figures=not args.no_figures, rrd=args.rrd, err=err_stream)
    print(f"{mission.name}: seed {mission.seed}, {mission.duration_s:g} s, "
          f"{result.n_vehicles} vehicles", file=out_stream)
    for line in format_summary(result.summary):
        print(line, file=out_stream)
    print(f"wrote {len(files)} files to {out}/: " + ", ".join(p.name for p in files),
          file=out_stream)
    if result.summary.get("interrupted"):
        print(f"uucv: interrupted at t = {result.t[-1]:g} s; partial results written",
              file=err_stream)
        return 130
    return 0
