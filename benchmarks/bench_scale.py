"""How the run scales with the number of vehicles (docs/benchmarks.md, scale).

Usage: ``.venv/bin/python benchmarks/bench_scale.py [--layout swarm|abreast]
[--sizes 5,100,1000,10000] [--sim-s 10] [--profile] [--hosts 2] [--threads 2]
[--kernel numba] [--per-vehicle 50,100,200 [--run-flag=--step-timeout --run-flag=600]]``

For each size N, a mission runs ``--sim-s`` simulated seconds through ``uucv.engine.run`` with the
fields built beforehand.  ``--layout swarm`` (the default) runs the shipped multi-group
missions: ``missions/paper.yaml`` for N = 5 and ``missions/swarm-N.yaml`` (N / 5 groups of the
paper's line) otherwise.  ``--layout abreast`` makes a mission from ``missions/paper.yaml`` with
N vehicles abreast in one chain (the leader in the middle, 24 ft apart, the field's Y size
grown to hold them).  It reports, measured in the same run:

- ``fields s``: building the terrain and friction fields (wall clock);
- ``real-time x``: simulated seconds per wall-clock second of the stepping loop alone
  (``uucv.engine.drive`` from ``initial_state`` with the record's ``recorder``, as
  ``uucv.engine.run`` does; not ``prepare``, which loads the controller, rule files and links
  once, nor the summary metrics at the end; a small warm-up mission runs first so that imports
  and caches are not counted);
- ``x per CPU s``: simulated seconds per CPU second of this process in the loop (what the
  wall clock would give on an otherwise idle core; the machine is shared);
- ``us / vehicle-step``: loop time over N x steps;
- ``vs N=first``: how the per-vehicle-step cost compares with the smallest N (the log-log
  growth: 1.0 means linear total cost);
- with ``--threads T``: ``T threads x``, the real-time factor with the control steps over T
  blocks of vehicles in a thread pool (``uucv sim --threads T``; the same bits);
- with ``--kernel numba``: every size is measured with the numpy kernel (the reference) and
  then the compiled one (``agents.kernels``), same fields, same process; ``numba / numpy`` is
  the ratio of their real-time factors (of the threaded ones too), and ``compile`` the
  numba start-up in a fresh interpreter: first run with an empty cache (compiling) and a
  second one that loads the cache;
- with ``--profile``: for the largest N (each kernel), the share of the loop spent in the dynamics
  (``world/``), the controller (``agents/controller.py`` and its helpers), fuzzy inference
  (``fuzzylang/``) and the formation guidance (``agents/formation.py``, ``uucv/sim.py``), and
  the functions with the most own time;
- with ``--hosts P`` (a comma-separated list allowed): the same missions through ``uucv run
  --processes P`` over Zenoh (world, board and P agent hosts on loopback): ``real-time x``
  between the launcher's progress lines of the first lock-step instant and of the last, timed
  here on arrival (start-up and the final metrics not counted; the run is stopped, by its
  launcher's PID, once the last instant is reached);
- with ``--per-vehicle N`` (a comma-separated list allowed): N vehicles abreast as N
  one-vehicle processes, the same measures, and how many agents reported ready, how many
  vehicles the world lost, whether the run reached its last instant, the threads and PSS of
  every process at the first instant and the load average before and after; ``--run-flag``
  (repeatable) adds a flag to those ``uucv run`` commands (``--step-timeout 600`` for slow
  periods; ``--kernel numba`` once the runtime takes it).
"""

from __future__ import annotations

import argparse
import cProfile
import json
import os
import pstats
import re
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from uucv import engine  # noqa: E402
from uucv.mission import load_mission  # noqa: E402
from uucv.record.collect import RunRecord  # noqa: E402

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


GROUPS = (("compiled period (controller and dynamics, numba)", ("agents/period_numba",)),
          ("dynamics", ("world/",)), ("controller", ("agents/controller", "agents/annfl",
                                                     "agents/estimator", "agents/plant")),
          ("fuzzy", ("fuzzylang/",)), ("guidance", ("agents/formation", "uucv/sim",
                                                   "agents/guidance", "agents/board")))


def stepping_loop(ctx, threads: int = 1) -> None:
    """The run's loop over the step functions and the record, as ``uucv.engine.run`` does it;
    ``threads`` > 1: each period's control steps over that many blocks of vehicles in a
    thread pool (``uucv.engine.run_period`` with a pool, as ``uucv sim --threads``)."""
    record = RunRecord(ctx.plan)
    with ThreadPoolExecutor(max(1, threads)) as pool:
        engine.drive(ctx, engine.initial_state(ctx), engine.recorder(record),
                     pool=pool if threads > 1 else None, parts=threads)


def profile_shares(ctx) -> tuple[dict[str, float], list[str]]:
    """Share of the stepping loop's own time (tottime) by part of the code, and the top
    functions by own time."""
    prof = cProfile.Profile()
    prof.enable()
    stepping_loop(ctx)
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
    top = sorted(stats.items(), key=lambda kv: -kv[1][2])[:12]
    lines = [f"{100 * v[2] / total:5.1f} % {v[1]:>8} calls  "
             f"{Path(f).parent.name}/{Path(f).name}:{line}({fn})"
             for (f, line, fn), v in top]
    return {k: v / total for k, v in shares.items()}, lines


def swarm_mission(n: int, sim_s: float, folder: Path):
    """The shipped mission of ``n`` vehicles (paper.yaml for 5), ``sim_s`` long."""
    path = ROOT / "missions" / ("paper.yaml" if n == 5 else f"swarm-{n}.yaml")
    if not path.exists():
        raise SystemExit(f"--sizes: no mission {path.name} for N = {n} (--layout abreast "
                         "makes any N)")
    return load_mission(path).with_overrides(duration_s=float(sim_s))


def measure(n: int, sim_s: float, folder: Path, threads: int = 1, layout: str = "swarm",
            kernels: tuple[str, ...] = ("numpy",)) -> list[dict]:
    """One row per kernel for ``n`` vehicles: the same fields, each kernel's own context."""
    make = swarm_mission if layout == "swarm" and n != 2 else abreast_mission
    mission = make(n, sim_s, folder)
    t0 = time.perf_counter()
    fields = engine.build_fields(mission)
    t_fields = time.perf_counter() - t0
    rows = []
    for kernel in kernels:
        t0 = time.perf_counter()
        ctx = engine.prepare(mission.with_overrides(kernel=kernel), fields=fields)
        t_prepare = time.perf_counter() - t0
        t0, c0 = time.perf_counter(), time.process_time()
        stepping_loop(ctx)
        t_run, t_cpu = time.perf_counter() - t0, time.process_time() - c0
        threaded = {}
        if threads > 1:
            t0 = time.perf_counter()
            stepping_loop(ctx, threads)
            threaded = {"threads": threads, "rtf_threads": sim_s / (time.perf_counter() - t0)}
        rows.append({**threaded, "n": n, "kernel": kernel, "fields_s": t_fields,
                     "prepare_s": t_prepare, "run_s": t_run, "rtf": sim_s / t_run,
                     "rtf_cpu": sim_s / t_cpu,
                     "us_per_vehicle_step": 1e6 * t_run / (n * mission.n_steps), "ctx": ctx})
    return rows


_COMPILE_SCRIPT = """
import sys, time
t0 = time.perf_counter()
sys.path.insert(0, {root!r})
import numpy as np
from agents.kernels import step_functions
from uucv import engine
from uucv.mission import load_mission
mission = load_mission({paper!r}).with_overrides(duration_s=0.02, kernel="numba")
ctx = engine.prepare(mission)
t1 = time.perf_counter()
state = engine.initial_state(ctx)
engine.run_period(state, ctx)
print(t1 - t0, time.perf_counter() - t1)
"""


def measure_compile() -> dict:
    """The numba kernels' start-up in fresh interpreters sharing an empty cache folder: the
    first compiles and writes the cache, the second loads it (s, to the first step done)."""
    script = _COMPILE_SCRIPT.format(root=str(ROOT), paper=str(ROOT / "missions/paper.yaml"))
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for name in ("compile_s", "cached_s"):
            done = subprocess.run([sys.executable, "-c", script], env=env, cwd=ROOT,
                                  capture_output=True, text=True, timeout=900, check=True)
            _, first_steps = (float(v) for v in done.stdout.split()[-2:])
            out[name] = first_steps
    return out


_PROGRESS = re.compile(r"step (\d+) / (\d+)\s+\(\s*([\d.]+) s elapsed\)")


def total_pss_mb(pids: list[int]) -> float:
    """Sum of the processes' proportional set sizes (shared pages split between them), MB."""
    total = 0.0
    for pid in pids:
        try:
            with open(f"/proc/{pid}/smaps_rollup", encoding="ascii") as fh:
                total += int(re.search(r"^Pss:\s+(\d+) kB", fh.read(), re.M).group(1)) / 1024
        except (OSError, AttributeError):
            pass
    return total


def measure_hosts(n: int, sim_s: float, processes: int, folder: Path,
                  timeout_s: float = 1800.0, run_flags: tuple[str, ...] = ()) -> dict:
    """``uucv run --processes`` on the abreast mission: RTF of its lock-step loop, and the
    total PSS of the launcher's processes at the first lock-step instant; also how many
    agents reported ready, how many vehicles the world lost, the threads of the run's
    processes at the first instant and the load average before and after."""
    mission = abreast_mission(n, sim_s, folder)
    out = folder / f"run_{n}_{processes}"
    cmd = [sys.executable, "-m", "uucv", "run", str(mission.path), "--out", str(out),
           "--no-figures", "--processes", str(processes), *run_flags]
    load_before = os.getloadavg()[0]
    ready = lost = 0
    threads = 0
    not_joined = ""
    proc = subprocess.Popen(cmd, cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                            text=True, env=dict(os.environ, RERUN_ANALYTICS="0"))
    first = last = None
    pids: list[int] = []
    pss = float("nan")
    t_start = time.perf_counter()
    try:
        for line in proc.stderr:
            if line.startswith("[launch] run "):
                pids = [int(p) for p in re.findall(r"\(pid (\d+)\)", line)]
            ready += " ready " in line and " after start" in line
            lost += "lost at t =" in line
            if "not joined after" in line:
                not_joined = line.strip()
            match = _PROGRESS.search(line)
            if match:
                # Our own clock at the line's arrival (the launcher's is to 0.1 s only).
                k, total, elapsed = int(match[1]), int(match[2]), time.perf_counter() - t_start
                if first is None:
                    first = (k, elapsed)
                    pss = total_pss_mb(pids + [proc.pid])
                    threads = total_threads(pids + [proc.pid])
                last = (k, elapsed)
                if k >= total:
                    break
            if time.perf_counter() - t_start > timeout_s:
                break
    finally:
        if proc.poll() is None:  # the summary metrics are not measured here: stop the run
            proc.send_signal(signal.SIGTERM)  # our own launcher; its children follow it
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    counts = {"ready": ready, "lost": lost, "threads": threads, "not_joined": not_joined,
              "load_before": load_before, "load_after": os.getloadavg()[0],
              "exit": proc.returncode,
              "reached_end": last is not None and last[0] >= mission.n_steps}
    if first is None or last is None or last[0] == first[0]:
        return {"n": n, "processes": processes, "rtf": float("nan"),
                "start_s": float("nan"), "pss_mb": pss, **counts}
    steps = last[0] - first[0]
    loop_s = last[1] - first[1]
    return {"n": n, "processes": processes, "rtf": steps * mission.dt_s / loop_s,
            "start_s": first[1], "us_per_vehicle_step": 1e6 * loop_s / (n * steps),
            "pss_mb": pss, **counts}


def total_threads(pids: list[int]) -> int:
    """Threads of the processes (``/proc/PID/task``)."""
    total = 0
    for pid in pids:
        try:
            total += len(os.listdir(f"/proc/{pid}/task"))
        except OSError:
            pass
    return total


def main(sizes: list[int], sim_s: float, profile: bool, hosts: list[int],
         per_vehicle: list[int] = (), threads: int = 1, layout: str = "swarm",
         kernels: tuple[str, ...] = ("numpy",),
         run_flags: tuple[str, ...] = ()) -> list[dict]:
    rows, host_rows, pv_rows = [], [], []
    compile_times = measure_compile() if "numba" in kernels else {}
    with tempfile.TemporaryDirectory() as tmp:
        measure(2, 1.0, Path(tmp), kernels=kernels)  # warm-up: imports, lazily built tables
        for n in sizes:
            for row in measure(n, sim_s, Path(tmp), threads, layout, kernels):
                rows.append(row)
                print(f"N={n} {row['kernel']}: {row['rtf']:.2f}x real time", file=sys.stderr)
        largest = [r for r in rows if r["n"] == sizes[-1]]
        profiles = [(r["kernel"], *profile_shares(r["ctx"])) for r in largest] if profile else []
        for n in sizes:
            for p in hosts:
                r = measure_hosts(n, sim_s, min(p, n), Path(tmp))
                host_rows.append(r)
                print(f"N={n}, {r['processes']} hosts: {r['rtf']:.2f}x real time",
                      file=sys.stderr)
        for n in per_vehicle:
            r = measure_hosts(n, sim_s, n, Path(tmp), run_flags=run_flags)
            pv_rows.append(r)
            print(f"N={n}, one process each: {r['ready']} ready, {r['lost']} lost, "
                  f"{r['rtf']:.2f}x real time, {r['pss_mb']:.0f} MB", file=sys.stderr)
    _print_table(rows, sim_s, layout, threads, kernels)
    if compile_times:
        print()
        print(f"numba start-up to the first period done (fresh interpreter, paper.yaml): "
              f"{compile_times['compile_s']:.1f} s compiling into an empty cache, "
              f"{compile_times['cached_s']:.2f} s from the cache")
    if host_rows:
        print()
        print("Through agent hosts over Zenoh (uucv run --processes P, loopback):")
        print()
        _print_runs(host_rows)
    if pv_rows:
        print()
        print("One process per vehicle (uucv run --processes N"
              + (f" {' '.join(run_flags)}" if run_flags else "") + "; PSS and threads of every "
              "process of the run, launcher included, at the first lock-step instant):")
        print()
        _print_per_vehicle(pv_rows)
    for kernel, shares, top in profiles:
        print()
        print(f"Profile of N={sizes[-1]:,}, kernel {kernel} (share of the loop's own time):")
        for name, share in shares.items():
            print(f"- {name}: {100 * share:.0f} %")
        print()
        print("Top functions by own time:")
        for line in top:
            print(f"    {line}")
    print(json.dumps([{k: v for k, v in r.items() if k != "ctx"} for r in rows] + host_rows
                     + pv_rows + ([compile_times] if compile_times else [])))
    return rows


def _print_table(rows: list[dict], sim_s: float, layout: str, threads: int,
                 kernels: tuple[str, ...]) -> None:
    where = ("missions/paper.yaml and swarm-N.yaml, groups of 5" if layout == "swarm" else
             "missions/paper.yaml abreast, one chain")
    print(f"In-process, {sim_s:g} simulated s per size, dt 0.01 s ({where})")
    print()
    head = ("| N | kernel | fields s | prepare s | real-time x | x per CPU s | "
            "us / vehicle-step | vs N={} |")
    cols = "|---:|---|---:|---:|---:|---:|---:|---:|"
    if threads > 1:
        head, cols = head + f" {threads} threads x |", cols + "---:|"
    if len(kernels) > 1:
        head += f" {kernels[-1]} / {kernels[0]} |" + (
            f" {kernels[-1]} / {kernels[0]}, {threads} threads |" if threads > 1 else "")
        cols += "---:|" * (2 if threads > 1 else 1)
    print(head.format(f"{rows[0]['n']}"))
    print(cols)
    base = {k: next(r["us_per_vehicle_step"] for r in rows if r["kernel"] == k) for k in kernels}
    ref = {r["n"]: r for r in rows if r["kernel"] == kernels[0]}
    for r in rows:
        line = (f"| {r['n']:,} | {r['kernel']} | {r['fields_s']:.2f} | {r['prepare_s']:.2f} | "
                f"{r['rtf']:.2f} | {r['rtf_cpu']:.2f} | {r['us_per_vehicle_step']:.2f} | "
                f"{r['us_per_vehicle_step'] / base[r['kernel']]:.3f} |")
        if threads > 1:
            line += f" {r['rtf_threads']:.2f} |"
        if len(kernels) > 1:
            line += f" {r['rtf'] / ref[r['n']]['rtf']:.2f} |"
            if threads > 1:
                line += f" {r['rtf_threads'] / ref[r['n']]['rtf_threads']:.2f} |"
        print(line)


def _print_runs(runs: list[dict]) -> None:
    print("| N | processes | real-time x | us / vehicle-step | to first instant s | PSS MB |")
    print("|---:|---:|---:|---:|---:|---:|")
    for r in runs:
        print(f"| {r['n']:,} | {r['processes']} | {r['rtf']:.2f} | "
              f"{r.get('us_per_vehicle_step', float('nan')):.2f} | {r['start_s']:.1f} | "
              f"{r['pss_mb']:.0f} |")


def _print_per_vehicle(runs: list[dict]) -> None:
    print("| N processes | agents ready | vehicles lost | reached the end | real-time x | "
          "to first instant s | total PSS MB | PSS MB / process | threads | load before / "
          "after |")
    print("|---:|---:|---:|:---:|---:|---:|---:|---:|---:|---:|")
    for r in runs:
        per = r["pss_mb"] / (r["n"] + 3)  # the agents, the world, the board, the launcher
        print(f"| {r['n']} | {r['ready']} | {r['lost']} | {'yes' if r['reached_end'] else 'no'}"
              f" | {r['rtf']:.2f} | {r['start_s']:.1f} | {r['pss_mb']:.0f} | {per:.1f} | "
              f"{r['threads']} | {r['load_before']:.1f} / {r['load_after']:.1f} |")
        if r["not_joined"]:
            print(f"|  | {r['not_joined']} |")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="5,100,1000,10000",
                        help="comma-separated vehicle counts (default: %(default)s)")
    parser.add_argument("--sim-s", type=float, default=10.0,
                        help="simulated seconds per size (default: %(default)s)")
    parser.add_argument("--profile", action="store_true", help="profile the largest size")
    parser.add_argument("--hosts", default="", metavar="P[,P...]",
                        help="also run each size through uucv run --processes P")
    parser.add_argument("--threads", type=int, default=1, metavar="T",
                        help="also step in-process over T blocks of vehicles in threads")
    parser.add_argument("--per-vehicle", default="", metavar="N[,N...]",
                        help="also run N vehicles as N processes (lock-step, PSS)")
    parser.add_argument("--kernel", choices=("numpy", "numba"), default="numpy",
                        help="numba: measure the numpy kernel and then the compiled one")
    parser.add_argument("--run-flag", action="append", default=[], metavar="FLAG",
                        help="an extra flag for `uucv run` in the --per-vehicle runs, passed on "
                             "to its processes if it takes it (repeatable; e.g. "
                             "--run-flag=--kernel --run-flag=numba)")
    parser.add_argument("--layout", choices=("swarm", "abreast"), default="swarm",
                        help="the shipped multi-group missions (uucv sim), or N abreast in one "
                             "chain; --hosts always runs N abreast (uucv run is single-group)")
    args = parser.parse_args()
    try:
        sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    except ValueError:
        parser.error(f"--sizes: expected comma-separated integers, got {args.sizes!r}")
    if not sizes or min(sizes) < 1:
        parser.error("--sizes: every size must be >= 1")
    try:
        hosts = [int(s) for s in args.hosts.split(",") if s.strip()]
        per_vehicle = [int(s) for s in args.per_vehicle.split(",") if s.strip()]
    except ValueError:
        parser.error("--hosts, --per-vehicle: expected comma-separated integers")
    main(sizes, args.sim_s, args.profile, hosts, per_vehicle, args.threads, args.layout,
         ("numpy", "numba") if args.kernel == "numba" else ("numpy",), tuple(args.run_flag))
