"""The cost of ``--secure`` (TLS with mutual authentication and the router's access control)
against the same ``uucv run`` without it, measured in the same run.

Usage: ``.venv/bin/python benchmarks/bench_tls.py [--repeats 3] [--paper-duration 60]
[--swarm-duration 20] [--no-swarm]``

For the paper's mission (one process per vehicle) and swarm-1000 (two agent hosts), runs
``uucv run`` alternately without and with ``--secure DIR`` (a keystore made once by ``uucv
keys`` beforehand, so key generation is not timed; ``uucv run --secure`` without DIR adds it,
a few ms per certificate), and reports the median wall time and CPU time (user + system of
every process of the run) of each, their ratio, and the load average before and after each
run.  Both modes must write the same ``trajectories.csv``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")


def _load() -> float:
    with open("/proc/loadavg", encoding="ascii") as fh:
        return float(fh.read().split()[0])


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _uucv(*args: str) -> None:
    done = subprocess.run([sys.executable, "-m", "uucv", *args], cwd=ROOT, env=ENV,
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"uucv {' '.join(args)} failed:\n{done.stderr}")


def one_run(mission: str, duration: float, out: Path, extra: list[str]) -> dict:
    load, cpu, t0 = _load(), _cpu(), time.perf_counter()
    _uucv("run", mission, "--duration", f"{duration:g}", "--out", str(out), "--quiet",
          "--no-figures", "--force", *extra)
    return {"wall_s": time.perf_counter() - t0, "cpu_s": _cpu() - cpu, "load_before": load,
            "load_after": _load()}


def bench(mission: str, duration: float, repeats: int, extra: list[str]) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-tls-") as tmp:
        keys = Path(tmp) / "keys"
        _uucv("keys", mission, "--out", str(keys), *extra_keys(mission, extra))
        runs: dict[str, list[dict]] = {"plain": [], "secure": []}
        outs = {"plain": Path(tmp) / "plain", "secure": Path(tmp) / "secure"}
        for _ in range(repeats):
            for mode in ("plain", "secure"):  # alternated: the load drifts for both
                flags = extra + (["--secure", str(keys)] if mode == "secure" else [])
                runs[mode].append(one_run(mission, duration, outs[mode], flags))
        same = ((outs["plain"] / "trajectories.csv").read_bytes()
                == (outs["secure"] / "trajectories.csv").read_bytes())
    med = {mode: {k: statistics.median(r[k] for r in rs) for k in ("wall_s", "cpu_s")}
           for mode, rs in runs.items()}
    loads = [r[k] for rs in runs.values() for r in rs for k in ("load_before", "load_after")]
    return {"mission": mission, "duration_s": duration, "repeats": repeats, "flags": extra,
            "median": med, "wall_ratio": med["secure"]["wall_s"] / med["plain"]["wall_s"],
            "cpu_ratio": med["secure"]["cpu_s"] / med["plain"]["cpu_s"],
            "load_min": min(loads), "load_max": max(loads), "same_bytes": same, "runs": runs}


def extra_keys(mission: str, extra: list[str]) -> list[str]:
    """``uucv keys --agents`` for the agent hosts ``--processes N`` makes."""
    if "--processes" not in extra:
        return []
    from uucv.mission import load_mission
    from uucv.runtime.spec import format_ids, split_ids

    n = int(extra[extra.index("--processes") + 1])
    blocks = split_ids(load_mission(ROOT / mission).n_vehicles, n)
    return [arg for b in blocks for arg in ("--agents", format_ids(b))]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--paper-duration", type=float, default=60.0)
    p.add_argument("--swarm-duration", type=float, default=20.0)
    p.add_argument("--no-swarm", action="store_true")
    args = p.parse_args()
    results = [bench("missions/paper.yaml", args.paper_duration, args.repeats, [])]
    if not args.no_swarm:
        results.append(bench("missions/swarm-1000.yaml", args.swarm_duration, args.repeats,
                             ["--processes", "2"]))
    for r in results:
        m = r["median"]
        print(f"{r['mission']} {r['duration_s']:g} s {' '.join(r['flags'])}: plain "
              f"{m['plain']['wall_s']:.2f} s wall / {m['plain']['cpu_s']:.2f} s CPU, secure "
              f"{m['secure']['wall_s']:.2f} s / {m['secure']['cpu_s']:.2f} s: wall x"
              f"{r['wall_ratio']:.3f}, CPU x{r['cpu_ratio']:.3f}; load "
              f"{r['load_min']:.1f}-{r['load_max']:.1f}; same bytes: {r['same_bytes']}")
    print(json.dumps(results, indent=1), file=sys.stderr)


if __name__ == "__main__":
    main()
