"""Writers for a run's data files: ``trajectories.csv`` and ``summary.json``.

Both read a :class:`uucv.record.RunResult` only.  Numbers are written with 10 significant
digits (well below the simulation's own resolution); a missing metric is JSON ``null``.
Each file is written to a temporary name beside its final one and renamed when complete
(:func:`uucv_common.files.atomic_file`): a failure or a signal mid-write leaves the final
name untouched.
"""

from __future__ import annotations

import csv
import importlib
import json
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from agents.formation import MODE_NAMES
from uucv.record.result import RunResult
from uucv_common.files import atomic_file, staging_dir
from world import state as S

#: trajectories.csv columns: (header, state column or None for the extra ones).
TRAJECTORY_COLUMNS: tuple[tuple[str, int | None], ...] = (
    ("x_ft", S.X), ("y_ft", S.Y), ("z_ft", S.Z),
    ("roll_rad", S.ROLL), ("pitch_rad", S.PITCH), ("yaw_rad", S.YAW),
    ("u_ft_s", S.U), ("v_ft_s", S.V), ("r_rad_s", S.R),
)
HEADER: tuple[str, ...] = ("t_s", "id", *(name for name, _ in TRAJECTORY_COLUMNS),
                           "heading_cmd_rad", "speed_cmd_ft_s", "mode")
#: The column a run with an underwater link (``comms:``) adds last: the age of the leader
#: data each follower held, s (empty for a group leader or before its first message).
AGE_COLUMN = "leader_data_age_s"


def _num(value: float) -> str:
    return f"{value:.10g}"


def write_trajectories(result: RunResult, path: Path) -> Path:
    """One row per vehicle per recorded step: t, id, pose, body velocities, commands, mode
    (and, with an underwater link, the age of the leader data, :data:`AGE_COLUMN`)."""
    cols = [c for _, c in TRAJECTORY_COLUMNS]
    ages = result.leader_data_age_s
    with atomic_file(path, newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(HEADER if ages is None else (*HEADER, AGE_COLUMN))
        for i, t in enumerate(result.t):
            for k in range(result.n_vehicles):
                state = result.states[i, k, cols]
                row = [_num(t), k, *map(_num, state), _num(result.heading_cmd[i, k]),
                       _num(result.speed_cmd[i, k]), MODE_NAMES[int(result.mode[i, k])]]
                if ages is not None:
                    row.append(_num(ages[i, k]) if math.isfinite(ages[i, k]) else "")
                writer.writerow(row)
    return path


def _jsonable(value: Any) -> Any:
    """Plain JSON values: numpy scalars and arrays converted, NaN and inf as null."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_jsonable(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_summary(result: RunResult, path: Path) -> Path:
    """``summary.json``: the metrics of :mod:`uucv.record.metrics`, run information and the
    events."""
    doc = dict(result.summary)
    doc["events"] = list(result.events)
    text = json.dumps(_jsonable(doc), indent=2) + "\n"
    with atomic_file(path) as fh:
        fh.write(text)
    return path


def read_trajectories(path: Path) -> tuple[list[str], np.ndarray, list[str]]:
    """(header, numeric columns float[rows, 13] (14 with :data:`AGE_COLUMN`, empty cells
    NaN), mode names) of a trajectories.csv."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    mode = header.index("mode") if "mode" in header else len(header) - 1
    numbers = np.array([[float(v) if v else math.nan for j, v in enumerate(row) if j != mode]
                        for row in body]).reshape(len(body), -1)
    return header, numbers, [row[mode] for row in body]


#: The names of the files a run writes into its output folder (docs/outputs.md).
TRAJECTORIES_FILE = "trajectories.csv"
SUMMARY_FILE = "summary.json"
#: The paper's figures (``uucv.record.figures.FIGURE_NAMES``) and the long chains' one.
FIGURE_FILES = ("fig4_1_heading.png", "fig4_2_trajectories.png", "fig4_3_spacing.png")
CHAIN_FILE = "chain_error.png"
RECORDING_FILE = "recording.rrd"
#: What only a distributed run writes (``world.node``).
RUNTIME_FILE = "runtime.json"


def run_outputs(*, figures: bool, rrd: bool, runtime: bool = False) -> tuple[str, ...]:
    """Every file name a run with these options may write into its folder."""
    return (TRAJECTORIES_FILE, SUMMARY_FILE, *((RUNTIME_FILE,) if runtime else ()),
            *((*FIGURE_FILES, CHAIN_FILE) if figures else ()),
            *((RECORDING_FILE,) if rrd else ()))


def _optional(module: str, function: str):
    """``module.function``, or None with the reason when the module (or a library) is missing."""
    try:
        return getattr(importlib.import_module(module), function), None
    except ImportError as exc:
        return None, f"{module} unavailable ({exc})"


def write_extras(result, out: Path, *, figures: bool, rrd: bool, err: TextIO,
                 wrote: Callable[[list[Path]], None] = lambda paths: None) -> list[Path]:
    """Figures and recording; a missing module or plotting library is reported, not fatal.

    Both are written into a hidden staging folder inside ``out`` and renamed into place one
    by one when complete; ``wrote`` is told of each file as it lands (an output folder's
    manifest, :mod:`uucv.record.folder`).  An OSError names the final file.
    """
    written: list[Path] = []

    def commit(staged: Path) -> None:
        written.append(_commit(staged, out))
        wrote(written[-1:])

    with staging_dir(out) as stage:
        if figures:
            write_figures, why = _optional("uucv.record.figures", "write_figures")
            if write_figures is None:
                err.write(f"uucv: figures skipped: {why}; install the plot extra "
                          "(pip install -e '.[plot]')\n")
            else:
                for p in write_figures(result, stage):
                    commit(p)
                from uucv.record.figures_chain import write_chain_figure

                chain = write_chain_figure(result, stage)  # long chains only
                if chain is not None:
                    commit(chain)
        if rrd:
            write_recording, why = _optional("uucv.record.rerun", "write_recording")
            if write_recording is None:
                err.write(f"uucv: recording skipped: {why}\n")
            else:
                try:
                    write_recording(result, stage / RECORDING_FILE)
                except OSError as exc:
                    raise OSError(exc.errno, exc.strerror, str(out / RECORDING_FILE)) from None
                commit(stage / RECORDING_FILE)
    return written


def _commit(staged: Path, out: Path) -> Path:
    final = out / Path(staged).name
    os.replace(staged, final)
    return final
