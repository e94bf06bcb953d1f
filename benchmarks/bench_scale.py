"""How the in-process run scales with the number of vehicles (issue 11's scale table).

Usage: ``.venv/bin/python benchmarks/bench_scale.py [--layout swarm|abreast]
[--sizes 5,100,1000,10000] [--sim-s 10] [--profile]``

For each size N, a mission runs ``--sim-s`` simulated seconds through ``uucv.sim.run`` with the
fields built beforehand.  ``--layout swarm`` (the default) runs the shipped multi-group
missions: ``missions/paper.yaml`` for N = 5 and ``missions/swarm-N.yaml`` (N / 5 groups of the
paper's line) otherwise.  ``--layout abreast`` makes a mission from ``missions/paper.yaml`` with
N vehicles abreast in one chain (the leader in the middle, 24 ft apart, the field's Y size
grown to hold them).  It reports, measured in the same run:

- ``fields s``: building the terrain and friction fields (wall clock);
- ``real-time x``: simulated seconds per wall-clock second of the stepping loop (the run minus
  ``uucv.sim.prepare``, which loads the controller and rule files once; a small warm-up mission
  runs first so that imports and caches are not counted);
- ``us / vehicle-step``: loop time over N x steps;
- ``vs N=first``: how the per-vehicle-step cost compares with the smallest N (the log-log
  growth: 1.0 means linear total cost);
- with ``--profile``: for the largest N, the share of the loop spent in the dynamics
  (``world/``), the controller (``agents/controller.py`` and its helpers), fuzzy inference
  (``fuzzylang/``) and the formation guidance (``agents/formation.py``, ``uucv/sim.py``).
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uucv import sim  # noqa: E402
from uucv_common.mission import load_mission  # noqa: E402

SPACING_FT = 24.0
MARGIN_FT = 150.0


def abreast_mission(n: int, sim_s: float, folder: Path):
    """``paper.yaml`` with ``n`` vehicles abreast (one chain), ``sim_s`` long."""
    data = yaml.safe_load((ROOT / "missions/paper.yaml").read_text(encoding="utf-8"))
    width_ft = (n - 1) * SPACING_FT + 2 * MARGIN_FT
    data["name"] = f"abreast_{n}"
    data["duration_s"] = float(sim_s)
    data["field"]["size_ft"] = [500.0, width_ft]
    for key in ("gains", "annfl"):
        data["controller"][key] = str(ROOT / "missions" / data["controller"][key])
    form = data["formation"]
    form.update(count=n, leader=n // 2, initial_spacing_ft=SPACING_FT,
                rules=str(ROOT / "missions" / form["rules"]))
    form["start"] = {"x_ft": 50.0, "y_ft": MARGIN_FT + (n // 2) * SPACING_FT,
                     "heading_rad": 0.0}
    path = folder / f"abreast_{n}.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return load_mission(path)


GROUPS = (("dynamics", ("world/",)), ("controller", ("agents/controller", "agents/annfl",
                                                     "agents/estimator", "agents/plant")),
          ("fuzzy", ("fuzzylang/",)), ("guidance", ("agents/formation", "uucv/sim",
                                                   "agents/guidance", "agents/board")))


def profile_shares(mission, fields) -> dict[str, float]:
    """Share of the stepping loop's own time (tottime) by part of the code."""
    prof = cProfile.Profile()
    prof.enable()
    sim.run(mission, fields=fields)
    prof.disable()
    stats = pstats.Stats(prof).stats  # {(file, line, fn): (cc, nc, tottime, cumtime, callers)}
    total = sum(v[2] for v in stats.values())
    shares = {name: 0.0 for name, _ in GROUPS}
    shares["numpy calls, other"] = 0.0
    for (filename, _, _), (_, _, tottime, _, _) in stats.items():
        path = filename.replace("\\", "/")
        for name, needles in GROUPS:
            if any(n in path for n in needles):
                shares[name] += tottime
                break
        else:
            shares["numpy calls, other"] += tottime
    return {k: v / total for k, v in shares.items()}


def swarm_mission(n: int, sim_s: float, folder: Path):
    """The shipped mission of ``n`` vehicles (paper.yaml for 5), ``sim_s`` long."""
    path = ROOT / "missions" / ("paper.yaml" if n == 5 else f"swarm-{n}.yaml")
    if not path.exists():
        raise SystemExit(f"--sizes: no mission {path.name} for N = {n} (--layout abreast "
                         "makes any N)")
    return load_mission(path).with_overrides(duration_s=float(sim_s))


def measure(n: int, sim_s: float, folder: Path, layout: str = "swarm") -> dict:
    make = swarm_mission if layout == "swarm" and n != 2 else abreast_mission
    mission = make(n, sim_s, folder)
    t0 = time.perf_counter()
    fields = sim.build_fields(mission)
    t_fields = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim.prepare(mission, fields=fields)
    t_prepare = time.perf_counter() - t0
    t0 = time.perf_counter()
    sim.run(mission, fields=fields)
    t_run = time.perf_counter() - t0 - t_prepare  # the stepping loop and its recording
    return {"n": n, "fields_s": t_fields, "prepare_s": t_prepare, "run_s": t_run,
            "rtf": sim_s / t_run,
            "us_per_vehicle_step": 1e6 * t_run / (n * mission.n_steps),
            "mission": mission, "fields": fields}


def main(sizes: list[int], sim_s: float, profile: bool, layout: str = "swarm") -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        measure(2, 1.0, Path(tmp))  # warm-up: imports, lazily built tables
        for n in sizes:
            row = measure(n, sim_s, Path(tmp), layout)
            rows.append(row)
            print(f"N={n}: {row['rtf']:.2f}x real time", file=sys.stderr)
        shares = profile_shares(rows[-1]["mission"], rows[-1]["fields"]) if profile else None
    base = rows[0]["us_per_vehicle_step"]
    where = ("missions/paper.yaml and swarm-N.yaml, groups of 5" if layout == "swarm" else
             "missions/paper.yaml abreast, one chain")
    print(f"In-process, {sim_s:g} simulated s per size, dt 0.01 s ({where})")
    print()
    print(f"| N | fields s | real-time x | us / vehicle-step | vs N={rows[0]['n']} |")
    print("|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['n']:,} | {r['fields_s']:.2f} | {r['rtf']:.2f} | "
              f"{r['us_per_vehicle_step']:.2f} | {r['us_per_vehicle_step'] / base:.3f} |")
    if shares:
        print()
        print(f"Profile of N={rows[-1]['n']:,} (share of the run's own time):")
        for name, share in shares.items():
            print(f"- {name}: {100 * share:.0f} %")
    print(json.dumps([{k: v for k, v in r.items() if k not in ("mission", "fields")}
                      for r in rows]))
    return rows


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="5,100,1000,10000",
                        help="comma-separated vehicle counts (default: %(default)s)")
    parser.add_argument("--sim-s", type=float, default=10.0,
                        help="simulated seconds per size (default: %(default)s)")
    parser.add_argument("--profile", action="store_true", help="profile the largest size")
    parser.add_argument("--layout", choices=("swarm", "abreast"), default="swarm",
                        help="the shipped multi-group missions, or N abreast in one chain")
    args = parser.parse_args()
    try:
        sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    except ValueError:
        parser.error(f"--sizes: expected comma-separated integers, got {args.sizes!r}")
    if not sizes or min(sizes) < 1:
        parser.error("--sizes: every size must be >= 1")
    main(sizes, args.sim_s, args.profile, args.layout)
