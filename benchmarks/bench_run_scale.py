"""``uucv run`` of the swarm missions through agent hosts, against ``uucv sim`` in the same run.

Usage: ``.venv/bin/python benchmarks/bench_run_scale.py MISSION [--duration S]
[--processes N] [--kernel numpy|numba] [--no-sim]``

Runs ``uucv run MISSION --processes N`` (and, unless ``--no-sim``, ``uucv sim`` of the same
mission and duration just before, as the baseline) and prints one Markdown row: vehicles,
simulated seconds, start-up (launch to the first lock-step instant, the launcher's
"step 0" line), the stepping's real-time factor (simulated seconds over the wall time from
the first to the last step), the whole command's wall time, the peak total PSS of every
process of the run (``/proc/PID/smaps_rollup``, sampled every 0.5 s), the sim's wall time and
real-time factor, whether the two ``trajectories.csv`` and ``summary.json`` are the same bytes,
and the load average at the start (the machine may be shared).
"""

from __future__ import annotations

import argparse
import filecmp
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")


def _pss_kb(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/smaps_rollup", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Pss:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def _session_pids(sid: int) -> list[int]:
    """The processes of session ``sid`` (the launcher and every process it started)."""
    pids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                if os.getsid(int(entry)) == sid:
                    pids.append(int(entry))
            except OSError:
                pass
    return pids


def run_once(mission: str, duration: float | None, processes: int, out: Path,
             extra: list[str]) -> dict:
    args = [sys.executable, "-m", "uucv", "run", mission, "--out", str(out), "--no-figures",
            "--processes", str(processes), *extra]
    if duration is not None:
        args += ["--duration", f"{duration:g}"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, cwd=ROOT, env=ENV, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    peak = [0]
    stop = threading.Event()

    def sample() -> None:
        while not stop.wait(0.5):
            peak[0] = max(peak[0], sum(_pss_kb(p) for p in _session_pids(proc.pid)))

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    first = last = None
    lines = []
    for line in proc.stderr:
        lines.append(line)
        if re.search(r"step \d+ /", line):
            now = time.perf_counter() - t0
            first = now if first is None else first
            last = now
    code = proc.wait()
    stop.set()
    sampler.join()
    wall = time.perf_counter() - t0
    if code != 0:
        raise SystemExit(f"uucv run exited with {code}:\n{''.join(lines[-20:])}")
    return {"start_s": first, "step_wall_s": (last or wall) - (first or 0.0), "wall_s": wall,
            "peak_pss_mb": peak[0] / 1024}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mission")
    parser.add_argument("--duration", type=float)
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--kernel", choices=("numpy", "numba"))
    parser.add_argument("--threads", type=int, default=1,
                        help="threads of each agent process (uucv run --threads)")
    parser.add_argument("--no-sim", action="store_true")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from uucv.mission import load_mission

    mission = load_mission(args.mission).with_overrides(duration_s=args.duration)
    with open("/proc/loadavg", encoding="ascii") as fh:
        load = fh.read().split()[0]
    with tempfile.TemporaryDirectory() as tmp:
        sim_s = None
        extra = ["--kernel", args.kernel] if args.kernel else []
        if not args.no_sim:
            cmd = [sys.executable, "-m", "uucv", "sim", args.mission, "--out", f"{tmp}/sim",
                   "--quiet", "--no-figures"]
            cmd += ["--duration", f"{args.duration:g}"] if args.duration else []
            cmd += extra
            t0 = time.perf_counter()
            subprocess.run(cmd, cwd=ROOT, env=ENV, check=True, capture_output=True)
            sim_s = time.perf_counter() - t0
        r = run_once(args.mission, args.duration, args.processes, Path(tmp) / "run",
                     [*extra, "--threads", str(args.threads)])
        same = "-" if sim_s is None else str(all(
            filecmp.cmp(f"{tmp}/sim/{name}", f"{tmp}/run/{name}", shallow=False)
            for name in ("trajectories.csv", "summary.json")))
    t = mission.duration_s
    sim = "-" if sim_s is None else f"{sim_s:.1f} s ({t / sim_s:.2f}x)"
    print(f"kernel: {mission.kernel if args.kernel is None else args.kernel}")
    print("| mission | vehicles | simulated s | processes | threads each | start-up s "
          "| run RTF (stepping) | run wall s | peak PSS MB | sim wall (RTF) | same bytes | load |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---:|")
    print(f"| {mission.name} | {mission.n_vehicles:,} | {t:g} | {args.processes} + 2 | "
          f"{args.threads} | "
          f"{r['start_s']:.1f} | {t / r['step_wall_s']:.2f} | {r['wall_s']:.1f} | "
          f"{r['peak_pss_mb']:.0f} | {sim} | {same} | {load} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
