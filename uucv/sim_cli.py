"""``uucv sim MISSION --out DIR``: run a mission in one process and write its results.

Writes ``trajectories.csv`` and ``summary.json`` first (so nothing computed is lost), then the
paper's figures (``uucv.record.figures``) and, with ``--rrd``, the rerun recording
(``uucv.record.rerun``).  A progress bar goes to stderr; the summary to stdout.

Every file is written under a temporary name and renamed when complete
(:mod:`uucv.record.files`), so a full disk, a write error or a signal never leaves a truncated file
under a final name.  The folder is held through :mod:`uucv.record.folder` (docs/outputs.md):
locked for the run; a file of an earlier uucv run that this one does not write again
(figures after ``--no-figures``, ``recording.rrd`` without ``--rrd``) is removed, and each
replacement and removal is reported; an input of the run, or a file no uucv run wrote
(without ``--force``), is never written over.  SIGTERM is handled like Ctrl-C: what was computed is
written, marked interrupted, and the exit status is 128 + the signal (130, 143).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TextIO

from fuzzylang.errors import FuzzyError
from uucv.record import folder as out_folder
from uucv.record.files import SUMMARY_FILE, TRAJECTORIES_FILE, run_outputs, write_extras
from uucv_common.errors import UucvError
from uucv_common.interrupts import interrupted_by, interrupted_status, sigterm_as_interrupt
from uucv_common.progress import ProgressLine, fraction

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
    add_kernel_flag(p)
    p.add_argument("--threads", type=int, metavar="N",
                   help="step the vehicles in N threads (the same results; default: every "
                        "core for the numba kernel from 2,000 vehicles on, else 1)")
    p.add_argument("--rrd", action="store_true", help="also write the rerun recording.rrd")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    add_force_flag(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sim)


def add_force_flag(p: argparse.ArgumentParser) -> None:
    """``--force``: replace output files in --out that no uucv run wrote (docs/outputs.md)."""
    p.add_argument("--force", action="store_true",
                   help="replace files in --out with an output's name that no uucv run wrote "
                        "(never the run's own inputs)")


def add_kernel_flag(p: argparse.ArgumentParser) -> None:
    """``--kernel numpy|numba``: replace the mission's step kernel (``agents.kernels``)."""
    p.add_argument("--kernel", choices=("numpy", "numba"),
                   help="replace the mission's step kernel (numpy: the reference; numba: "
                        "compiled loops, the fast extra)")


def step_progress(stream: TextIO, dt: float, label: str = "sim"):
    """The run's progress as ``progress(k, total)`` (``uucv.engine.StepProgress``) on one
    :class:`uucv_common.progress.ProgressLine`: simulated time of ``dt`` s steps."""
    line = ProgressLine(stream, label)

    def show(k: int, total: int) -> None:
        f = fraction(k, total)
        line.show(f, f"{100 * f:3.0f}%  t = {k * dt:6.1f} / {total * dt:.0f} s  "
                     f"({line.elapsed_s:4.1f} s elapsed)")

    return show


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
    from uucv.mission import load_mission

    out_stream = out_stream or sys.stdout
    err_stream = err_stream or sys.stderr
    phase = ["run"]
    with sigterm_as_interrupt() as caught:
        try:
            mission = load_mission(args.mission).with_overrides(
                seed=args.seed, duration_s=args.duration, kernel=getattr(args, "kernel", None))
            if getattr(args, "kernel", None):
                from agents.kernels import check_kernel

                check_kernel(args.kernel)
            threads = getattr(args, "threads", None)
            if threads is not None and threads < 1:
                raise UucvError(f"--threads: expected an integer >= 1, got {threads}")
            outputs = run_outputs(figures=not args.no_figures, rrd=args.rrd)
            with out_folder.output_folder(args.out, command="sim", outputs=outputs,
                                          inputs=mission.input_files,
                                          force=getattr(args, "force", False)) as folder:
                return _run_and_write(args, mission, folder, out_stream, err_stream, caught,
                                      phase)
        except KeyboardInterrupt:
            name = "terminated" if caught else "interrupted"
            what = ("while writing the results: the files already written are complete, the "
                    "one being written was discarded" if phase[0] == "write" else
                    "before anything was computed; nothing written")
            print(f"uucv: {name} {what}", file=err_stream)
            return interrupted_status(caught)


def _run_and_write(args, mission, folder, out_stream: TextIO, err_stream: TextIO,
                   caught: list[int], phase: list[str]) -> int:
    from uucv import engine

    progress = None if args.quiet else step_progress(err_stream, mission.dt_s)
    try:
        engine.warm_up(mission, log=None if args.quiet else (
            lambda line: print(f"sim: {line}", file=err_stream, flush=True)))
        result = engine.run(mission, progress=progress, threads=getattr(args, "threads", None))
    except (UucvError, FuzzyError) as exc:  # a rule file's error comes from fuzzylang
        text = str(exc)
        raise UucvError(text if text.startswith(str(mission.path)) else
                        f"{mission.path}: the run failed: {text}") from None
    if result.summary.get("interrupted"):
        result.summary["interrupted_by"] = interrupted_by(caught)
    phase[0] = "write"
    out = folder.path
    files = _write_all(result, folder, args, err_stream)
    print(f"{mission.name}: seed {mission.seed}, {mission.duration_s:g} s, "
          f"{result.n_vehicles} vehicles", file=out_stream)
    for line in format_summary(result.summary):
        print(line, file=out_stream)
    print(f"wrote {len(files)} files to {out}/: " + ", ".join(p.name for p in files),
          file=out_stream)
    if result.summary.get("interrupted"):
        name = "terminated" if caught else "interrupted"
        print(f"uucv: {name} at t = {result.t[-1]:g} s; partial results written",
              file=err_stream)
        return interrupted_status(caught)
    return 0


def _write_all(result, folder, args, err_stream: TextIO) -> list[Path]:
    """Every output file, each complete under its final name or absent; then the earlier
    run's files this one did not write again are removed (:mod:`uucv.record.folder`)."""
    from uucv.record import files as record_files

    out: Path = folder.path
    try:
        files = [record_files.write_trajectories(result, out / TRAJECTORIES_FILE)]
        folder.wrote(files)
        files.append(record_files.write_summary(result, out / SUMMARY_FILE))
        folder.wrote(files)
        files += write_extras(result, out, figures=not args.no_figures, rrd=args.rrd,
                              err=err_stream, wrote=folder.wrote)
    except OSError as exc:
        where = getattr(exc, "filename", None) or out
        raise UucvError(f"--out: cannot write {where}: {exc.strerror or exc}; the files "
                        "written completely before it are kept") from None
    folder.finish(err_stream)
    return files
