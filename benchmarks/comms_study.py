"""The underwater link study of docs/comms.md: how the paper's formation degrades with the loss,
the latency and the broadcast period of its leader data, held or dead-reckoned.

    nice -n 10 .venv/bin/python benchmarks/comms_study.py [--seeds 1-20] [--duration S]
        [--jobs N] [--batch N] [--only loss,latency,...] [--work DIR] [--docs DIR]

Runs the ``uucv sweep`` of each part of the study (:data:`STUDY`) into ``--work``
(default results/comms-study/PART; a sweep started again there skips the runs it already has,
and runs again every run whose mission or gains changed), then writes into ``--docs`` (default
docs/comms/) each part's table (``degradation_PART.csv``, the sweep's degradation.csv), its
figure (``degradation_PART.png``) and ``study.md``: every part's table in Markdown with the
commands, the gains' commit, how many seeds of each cell meet the paper's spacing targets and
the largest loss, latency and broadcast period each predictor tolerates.  These files are the
only source of the study's numbers in docs/comms.md: rerun this after a change of the
controller or its gains.

A part's runs differ only in their seeds at each swept value, so the sweep steps them as one
batch over the vehicle axis (``--batch``, default the seed count); ``--jobs`` batches run at
once.  Each part's wall time and load average go to stderr.
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uucv import sweep  # noqa: E402
from uucv.cli import main as uucv_main  # noqa: E402
from uucv.record.metrics import TARGETS  # noqa: E402

PREDICTORS = "comms.predictor=hold,dead_reckoning"


@dataclass(frozen=True)
class Part:
    """One sweep of the study: ``name``, its mission, its ``--set`` arguments and what it is."""

    name: str
    mission: str
    sets: tuple[str, ...]
    title: str


STUDY = (
    Part("perfect", "missions/paper.yaml", (),
         "The reference: the paper's perfect link (no `comms:` section)"),
    Part("loss", "missions/paper.yaml", ("comms.loss=0,0.1,0.2,0.3,0.5", PREDICTORS),
         "Loss (no latency but the sound's travel: every message arrives one guidance period "
         "late, or never)"),
    Part("latency", "missions/paper.yaml", ("comms.latency_s=0,1,2,4,8", PREDICTORS),
         "Latency (no loss; the data's age is the latency rounded up to the next guidance "
         "instant)"),
    Part("update", "missions/paper.yaml", ("comms.update_period_s=1,3,6", PREDICTORS),
         "Broadcast period (no loss, no latency but the sound's travel)"),
    Part("acoustic", "missions/paper-acoustic.yaml", (PREDICTORS,),
         "The shipped acoustic mission (5 s TDMA cycles, 10 % loss rising with range, 0.5 s "
         "latency, silence after 20 s)"),
)

#: The paper's spacing targets (uucv.record.metrics.TARGETS) a tolerated link keeps in every run.
SPACING_TARGETS = ("last-half RMS <= 0.5 ft", "last-half max <= 1.5 ft")

#: Columns of the Markdown tables: (metric of degradation.csv, heading).
COLUMNS = (("switch_time_s", "switch (s)"),
           ("spacing_error_rms_ft", "spacing RMS (ft)"),
           ("spacing_error_max_ft", "spacing max (ft)"),
           ("settling_time_s", "settled (s)"),
           ("follower_heading_rms_deg", "heading RMS (deg)"),
           ("leader_data_age_mean_s", "data age (s)"),
           ("min_separation_ft", "closest (ft)"))


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", default="1-20", help="seeds of every cell (default 1-20)")
    p.add_argument("--duration", type=float, help="replace the missions' duration, s "
                   "(default: theirs, 240 s)")
    p.add_argument("--jobs", type=int, default=2, help="local worker processes (default 2)")
    p.add_argument("--batch", type=int, help="runs per batch (default: the seed count)")
    p.add_argument("--only", help="comma-separated parts to run (default all: "
                   + ",".join(part.name for part in STUDY) + ")")
    p.add_argument("--work", type=Path, default=ROOT / "results" / "comms-study",
                   help="the sweeps' folders (default results/comms-study)")
    p.add_argument("--docs", type=Path, default=ROOT / "docs" / "comms",
                   help="where the tables and figures go (default docs/comms)")
    return p.parse_args(argv)


def sweep_command(part: Part, args, out: Path) -> list[str]:
    """The ``uucv sweep`` arguments of ``part`` into ``out``."""
    command = ["sweep", part.mission, "--seeds", args.seeds, "--out", str(out),
               "--jobs", str(args.jobs), "--batch", str(args.batch)]
    for value in part.sets:
        command += ["--set", value]
    if args.duration is not None:
        command += ["--duration", f"{args.duration:g}"]
    return command


def shown(command: list[str]) -> str:
    """The command as docs/comms.md quotes it (no local folders or worker counts)."""
    words, skip = ["uucv"], False
    for word in command:
        if skip:
            skip = False
            continue
        if word in ("--out", "--jobs", "--batch"):
            skip = True
            continue
        words.append(word)
    return " ".join(words) + " --out DIR"


def results_of(part: Part, args, out: Path) -> list[dict]:
    """The rows of ``part``'s runs in ``out``/results.csv: those of its mission as it is now
    (rows of an earlier mission or gains, which a sweep keeps in the file, are left out)."""
    specs = [sweep.SweepPoint(seed, point) for point in sweep.parse_override_grid(list(part.sets))
             for seed in sweep.parse_seeds(args.seeds)]
    wanted = set(sweep.spec_keys(part.mission, specs, args.duration))
    with open(out / sweep.RESULTS_FILE, newline="", encoding="utf-8") as fh:
        return [row for row in csv.DictReader(fh) if sweep.row_key(row) in wanted]


def swept_keys(part: Part) -> list[str]:
    return [s.split("=", 1)[0] for s in part.sets]


def meets_spacing_targets(row: dict) -> bool:
    """The run meets the paper's spacing targets (RMS and max over the last half)."""
    if row.get("status") != "ok":
        return False
    for name in SPACING_TARGETS:
        key, test = TARGETS[name]
        cell = str(row.get(key, "")).strip()
        if not cell or not test(float(cell), row):
            return False
    return True


def cell_rows(rows: list[dict], keys: list[str], point: dict) -> list[dict]:
    import json

    return [r for r in rows
            if all(json.loads(r.get("overrides") or "{}").get(k) == point[k] for k in keys)]


def number(text) -> str:
    if text in ("", None):
        return "-"
    value = float(text)
    return f"{value:.3g}"


def ordered_table(part: Part, rows: list[dict]) -> list[dict]:
    """The degradation table of ``rows`` (``uucv.sweep.degradation_table``), its rows in the
    order of the swept values as ``part`` gives them (not the order the runs finished in)."""
    keys = swept_keys(part)
    order = [dict(point) for point in sweep.parse_override_grid(list(part.sets))]
    return sorted(sweep.degradation_table(rows, keys),
                  key=lambda r: next((i for i, p in enumerate(order)
                                      if all(p[k] == r[k] for k in keys)), len(order)))


def table_markdown(part: Part, rows: list[dict]) -> tuple[str, list[dict]]:
    """The Markdown table of ``part`` (median over the seeds, the quartiles in brackets) and
    its degradation rows, each with ``targets_met`` (runs meeting the spacing targets)."""
    keys = swept_keys(part)
    table = ordered_table(part, rows)
    head = [*keys, "runs ok", "spacing targets met", *(h for _, h in COLUMNS)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in table:
        members = cell_rows(rows, keys, row)
        row["targets_met"] = sum(meets_spacing_targets(r) for r in members)
        cells = [str(row[k]) for k in keys]
        cells += [f"{row['ok']}/{row['runs']}", f"{row['targets_met']}/{row['runs']}"]
        for metric, _ in COLUMNS:
            if f"{metric}_median" not in row or row.get(f"{metric}_n") == 0:
                cells.append("-")
                continue
            cell = (f"{number(row[f'{metric}_median'])} "
                    f"({number(row[f'{metric}_q25'])}-{number(row[f'{metric}_q75'])})")
            if row[f"{metric}_n"] < row["ok"]:  # e.g. runs that never settled
                cell += f" of {row[f'{metric}_n']} runs"
            cells.append(cell)
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines), table


def tolerance(part: Part, table: list[dict]) -> list[str]:
    """Per predictor: the largest swept value up to which every run meets the spacing
    targets (the values below it included)."""
    keys = swept_keys(part)
    if len(keys) != 2 or keys[1] != "comms.predictor":
        return []
    key = keys[0]
    out = []
    for predictor in ("hold", "dead_reckoning"):
        cells = sorted((r for r in table if r["comms.predictor"] == predictor),
                       key=lambda r: float(r[key]))
        tolerated = None
        for r in cells:
            if r["targets_met"] != r["runs"]:
                break
            tolerated = r[key]
        first_bad = next((r for r in cells if r["targets_met"] != r["runs"]), None)
        said = (f"not even at {key} = {cells[0][key]}" if tolerated is None
                else f"up to {key} = {tolerated}" + ("" if first_bad else " (the largest swept)"))
        worse = ("" if first_bad is None else
                 f"; at {first_bad[key]}, {first_bad['targets_met']}/{first_bad['runs']} runs do")
        out.append(f"- `{predictor}`: every run keeps the spacing targets {said}{worse}.")
    return out


def write_degradation(part: Part, rows: list[dict], docs: Path) -> None:
    """``degradation_PART.csv`` and (but for the acoustic mission's two cells, which its
    table says) ``degradation_PART.png`` in ``docs``, from ``rows``."""
    from uucv import sweep_figure

    keys = swept_keys(part)
    table = ordered_table(part, rows)
    sweep.write_degradation(docs / f"degradation_{part.name}.csv", table)
    if part.name != "acoustic":
        sweep_figure.write_degradation(rows, table, keys, docs / f"degradation_{part.name}.png")


def git(*words: str) -> str:
    try:
        return subprocess.run(["git", "-C", str(ROOT), *words], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    seeds = sweep.parse_seeds(args.seeds)
    args.batch = args.batch or len(seeds)
    wanted = set(args.only.split(",")) if args.only else {p.name for p in STUDY}
    unknown = wanted - {p.name for p in STUDY}
    if unknown:
        print(f"comms_study: --only: unknown parts {sorted(unknown)}", file=sys.stderr)
        return 2
    args.docs.mkdir(parents=True, exist_ok=True)
    sections = []
    for part in STUDY:
        out = args.work / part.name
        command = sweep_command(part, args, out)
        if part.name in wanted:
            load = os.getloadavg()[0]
            start = time.perf_counter()
            print(f"comms_study: {part.name}: uucv {' '.join(command)}", file=sys.stderr)
            code = uucv_main(command)
            print(f"comms_study: {part.name}: {time.perf_counter() - start:.0f} s wall, "
                  f"load average {load:.1f} at the start, {os.getloadavg()[0]:.1f} at the end",
                  file=sys.stderr)
            if code not in (0, 1):
                return code
        if not (out / sweep.RESULTS_FILE).exists():
            continue  # a part not run now nor before: no section
        rows = results_of(part, args, out)
        if not rows:
            continue
        text, table = table_markdown(part, rows)
        if part.sets:
            write_degradation(part, rows, args.docs)
        section = [f"## {part.title}", "", "```", shown(command), "```", "", text]
        said = tolerance(part, table)
        if said:
            section += ["", "The spacing targets (last-half RMS <= 0.5 ft and max <= 1.5 ft "
                        "in every seed):", "", *said]
        if (args.docs / f"degradation_{part.name}.png").exists() and part.sets:
            section += ["", f"![{part.name}](degradation_{part.name}.png)"]
        sections.append("\n".join(section))
    gains = git("log", "-1", "--format=%h (%cs)", "--", "missions/gains")
    head = [
        "# The underwater link study (generated by benchmarks/comms_study.py)",
        "",
        "Do not edit: rerun `nice -n 10 .venv/bin/python benchmarks/comms_study.py` "
        "(docs/comms.md says what the study shows).",
        "",
        f"- Seeds {args.seeds} in every cell, "
        + ("the missions' full duration (240 s; metrics over the last half)"
           if args.duration is None else f"{args.duration:g} s runs") + ".",
        f"- Written at commit {git('rev-parse', '--short', 'HEAD')}"
        + (" (with uncommitted changes)" if git("status", "--porcelain", "--", "agents", "uucv",
                                                 "world", "missions") else "")
        + f"; the gains (missions/gains) last changed in {gains}. A run already in the "
        "sweep's folder with the same mission, gains and rules is taken as it is.",
        "- Cells: the median over the seeds (the quartiles in brackets); \"spacing targets "
        "met\": the runs whose last-half spacing error RMS is at most 0.5 ft and maximum at "
        "most 1.5 ft (the paper's reproduction targets, docs/reproduction.md); \"data age\": "
        "the mean age of the leader data the followers held; \"settled\": when the spacing error "
        "entered 27 +/- 1 ft for good, \"of N runs\" when only N did; \"closest\": the "
        "closest approach of two vehicles.",
    ]
    (args.docs / "study.md").write_text("\n".join(head) + "\n\n" + "\n\n".join(sections) + "\n",
                                        encoding="utf-8")
    print(f"comms_study: wrote {args.docs / 'study.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
