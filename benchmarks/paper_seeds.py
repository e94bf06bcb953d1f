"""Run the paper's mission on seeds 1..20 and print the reproduction targets as a table.

    .venv/bin/python benchmarks/paper_seeds.py [--mission missions/paper.yaml] [--seeds 1-20]
        [--duration S] [--jobs N] [--trim] [--dy-scale FT]

Each row is one seed (terrain and friction spawned from it); the last column says whether every
target holds.  Speed is reported as simulated seconds per wall-clock second, measured here.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uucv import engine  # noqa: E402
from uucv.mission import load_mission  # noqa: E402
from uucv.record import metrics  # noqa: E402

COLUMNS = (
    ("seed", "seed", "{}"),
    ("switch_time_s", "switch s", "{:.0f}"),
    ("mode_switches", "switches", "{}"),
    ("settling_time_s", "settled s", "{:.0f}"),
    ("spacing_error_rms_ft", "RMS ft", "{:.3f}"),
    ("spacing_error_max_ft", "max ft", "{:.3f}"),
    ("leader_heading_rms_deg", "heading RMS deg", "{:.2f}"),
    ("min_separation_ft", "min sep ft", "{:.1f}"),
    ("along_track_drift_max_ft", "X drift ft", "{:.1f}"),
    ("vehicles_inside_field", "inside", "{}"),
)


def parse_seeds(text: str) -> list[int]:
    seeds: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        seeds += list(range(int(lo), int(hi or lo) + 1))
    return seeds


def one_seed(mission_path: str, seed: int, duration: float | None, trim: bool,
             dy_scale: float | None) -> dict:
    mission = load_mission(mission_path).with_overrides(seed=seed, duration_s=duration)
    f = mission.formation
    params = dataclasses.replace(f.params, trim_enabled=trim or f.params.trim_enabled)
    if dy_scale is not None:
        params = dataclasses.replace(params, dy_scale_ft=dy_scale)
    mission = dataclasses.replace(mission, formation=dataclasses.replace(f, params=params))
    start = time.perf_counter()
    result = engine.run(mission)
    wall = time.perf_counter() - start
    row = dict(result.summary)
    row["wall_s"] = wall
    row["targets"] = metrics.targets_met(row)
    return row


def cell(fmt: str, value) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "NO"
    return fmt.format(value)


def table(rows: list[dict]) -> list[str]:
    head = [label for _, label, _ in COLUMNS] + ["all targets"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [cell(fmt, row.get(key)) for key, _, fmt in COLUMNS]
        failed = [name for name, ok in row["targets"].items() if not ok]
        cells.append("yes" if not failed else "NO: " + "; ".join(failed))
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mission", default=str(ROOT / "missions" / "paper.yaml"))
    p.add_argument("--seeds", default="1-20", help="e.g. 1-20 or 1,4,9")
    p.add_argument("--duration", type=float, help="override the mission's duration, s")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.add_argument("--trim", action="store_true", help="turn the along-track trim on")
    p.add_argument("--dy-scale", type=float, metavar="FT", help="override formation.dy_scale_ft")
    args = p.parse_args(argv)
    seeds = parse_seeds(args.seeds)
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(one_seed, [args.mission] * len(seeds), seeds,
                             [args.duration] * len(seeds), [args.trim] * len(seeds),
                             [args.dy_scale] * len(seeds)))
    wall = time.perf_counter() - start
    print("\n".join(table(rows)))
    passed = sum(all(r["targets"].values()) for r in rows)
    sim_s = sum(r["duration_s"] for r in rows)
    run_wall = sum(r["wall_s"] for r in rows)
    print(f"\n{passed}/{len(rows)} seeds meet every target.  {len(rows)} runs of "
          f"{rows[0]['duration_s']:g} s simulated in {wall:.0f} s wall with {args.jobs} job(s): "
          f"{sim_s / run_wall:.1f} simulated s per wall s per run.")
    return 0 if passed == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
