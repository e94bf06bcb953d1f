"""The distributed runtime's costs, each against a baseline measured in the same run.

Usage: ``.venv/bin/python benchmarks/bench_runtime.py [--duration 60] [--periods 50]``

1. The paper mission: ``uucv run`` wall time over ``uucv sim`` wall time (same mission and
   duration, both as commands from a cold start), and the time from launch to the first
   lock-step instant (the launcher's "step 0" line).
2. One agent: its start to "ready" (subscribed, fields fetched, rules compiled, token
   declared) and to its first step, as it logs them, started alone while the world, the
   board and the other agents wait for it; its PSS (``/proc/PID/smaps_rollup``) mid-run.
   The same figures for the agents of ``uucv run``, which all start at once.
3. One agent's start, repeated and alternated with baselines in the same run
   (``--start-repeats N``): the interpreter alone, ``import numpy, zenoh`` (the floor this code
   cannot go under), the agent of this tree, the same agent without bytecode caches (what an
   environment with ``PYTHONDONTWRITEBYTECODE=1`` pays: every module of the repository
   compiled at each start), and with ``--baseline-rev REV`` the agent of another commit
   (``git archive``, run from a temporary folder); ``--phases`` adds where this tree's agent
   spends its start (imports, mission, gains and rules, bus).
4. Messaging: the cost of one lock-step period for N = 5, 100 and 1,000 vehicles, each sending
   one state message (encode, put, callback, strict decode, mailbox) beside raw zenoh
   put/subscribe of the same number of same-size payloads (callback only), on a loopback
   router in this process; and (``--decoding-only``) one state message's decoding and
   filing, the fast path against the one-check-at-a-time path, in wall and CPU time.
5. ``--mission-only``: figure 1 alone for each ``--kernel``, of this tree and of
   ``--baseline-rev REV``, alternated over ``--rounds N``.
6. ``--table``: the distributed runtime's goals in one run, each figure beside a baseline
   measured in the same run (``uucv sim``, the in-process loop, the numpy kernel, ``import
   numpy, zenoh``, raw zenoh) with the load average before and after it, and the profile of
   where an in-process period of the swarm goes.  ``--duration`` (the paper mission),
   ``--per-vehicle N``, ``--swarm N`` and ``--swarm-s S`` size it down on a shared machine.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, RERUN_ANALYTICS="0", PYTHONUNBUFFERED="1")


def _load() -> str:
    with open("/proc/loadavg", encoding="ascii") as fh:
        return fh.read().split()[0]


def bench_mission(duration: float, *, root: Path = ROOT, kernel: str | None = None) -> dict:
    """Wall time of uucv sim and uucv run, launch-to-first-step, agents' start and PSS, of
    the tree ``root`` with ``kernel`` (None: the mission's)."""
    with tempfile.TemporaryDirectory() as tmp:
        common = ["missions/paper.yaml", "--duration", f"{duration:g}", "--no-figures"]
        common += [] if kernel is None else ["--kernel", kernel]
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "uucv", "sim", *common, "--quiet", "--out",
                        f"{tmp}/sim"], cwd=root, env=ENV, check=True, capture_output=True)
        sim_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        proc = subprocess.Popen([sys.executable, "-m", "uucv", "run", *common, "--out",
                                 f"{tmp}/run"], cwd=root, env=ENV, stderr=subprocess.PIPE,
                                text=True)
        first_step, pss, lines = None, [], []
        for line in proc.stderr:
            lines.append(line)
            if first_step is None and "step 0 /" in line:
                first_step = time.perf_counter() - t0
            if "[launch] run " in line:
                pids = [int(p) for p in re.findall(r"agent \d+ \(pid (\d+)\)", line)]
                threading.Timer(max(2.0, 0.5 * sim_s), _sample_pss, (pids, pss)).start()
        proc.wait()
        run_s = time.perf_counter() - t0
        if proc.returncode != 0:
            raise SystemExit("".join(lines))
        same = Path(f"{tmp}/sim/trajectories.csv").read_bytes() == \
            Path(f"{tmp}/run/trajectories.csv").read_bytes()
    starts = [(float(a), float(b)) for a, b in re.findall(
        r"ready ([0-9.]+) s after start, first step ([0-9.]+) s", "".join(lines))]
    return {"duration_s": duration, "sim_wall_s": sim_s, "run_wall_s": run_s,
            "run_over_sim": run_s / sim_s, "launch_to_first_step_s": first_step,
            "agent_ready_s": [a for a, _ in starts], "agent_first_step_s": [b for _, b in starts],
            "agent_pss_mb": pss, "byte_identical": same}


def bench_mission_kernels(duration: float, kernels: list[str], baseline_rev: str | None,
                          rounds: int) -> list[dict]:
    """:func:`bench_mission` for each kernel, of this tree and of ``baseline_rev`` (``git
    archive``), alternated over ``rounds``; one row per tree and kernel, the median of its
    ratios, with the load average before and after the row's runs."""
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this tree": ROOT}
        if baseline_rev:
            base = Path(tmp) / "baseline"
            base.mkdir()
            archive = subprocess.run(["git", "archive", baseline_rev], cwd=ROOT, check=True,
                                     capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
            trees[baseline_rev] = base
        for root in trees.values():  # warm: numba's cache of each tree, bytecode, rules
            for kernel in kernels:
                subprocess.run([sys.executable, "-m", "uucv", "sim", "missions/paper.yaml",
                                "--duration", "1", "--kernel", kernel, "--no-figures",
                                "--quiet", "--out", f"{tmp}/warm"], cwd=root, env=ENV,
                               check=True, capture_output=True)
        runs: dict[tuple[str, str], list[dict]] = {}
        for _ in range(rounds):
            for kernel in kernels:
                for name, root in trees.items():
                    before = _loads()
                    m = bench_mission(duration, root=root, kernel=kernel)
                    runs.setdefault((name, kernel), []).append({**m, "load": f"{before} -> "
                                                                f"{_loads()}"})
    return [{"tree": name, "kernel": kernel, "duration_s": duration,
             "sim_wall_s": float(np.median([m["sim_wall_s"] for m in ms])),
             "run_wall_s": float(np.median([m["run_wall_s"] for m in ms])),
             "run_over_sim": float(np.median([m["run_over_sim"] for m in ms])),
             "byte_identical": all(m["byte_identical"] for m in ms),
             "loads": [m["load"] for m in ms]} for (name, kernel), ms in runs.items()]


def _print_mission_kernels(rows: list[dict]) -> None:
    print(f"\npaper.yaml, {rows[0]['duration_s']:g} s, `uucv run` against `uucv sim` of the "
          "same tree and kernel (median of the rounds)")
    print("\n| tree | kernel | uucv sim s | uucv run s | run / sim | run == sim | load before "
          "-> after |")
    print("|---|---|---:|---:|---:|---|---|")
    for r in rows:
        print(f"| {r['tree']} | {r['kernel']} | {r['sim_wall_s']:.1f} | {r['run_wall_s']:.1f} "
              f"| {r['run_over_sim']:.2f} | {'yes' if r['byte_identical'] else 'NO'} "
              f"| {'; '.join(r['loads'])} |")


def bench_one_agent(settle_s: float = 8.0, *, root: Path = ROOT, env: dict | None = None,
                    duration_s: float = 20.0, python_args: tuple[str, ...] = ("-m", "uucv")
                    ) -> dict:
    """One agent started alone, once the world, the board and the other agents wait for it:
    its start to ready and to first step (as it logs them) and its PSS at its first step.  ``root``:
    the tree to run (this one, or a baseline's); ``python_args``: how the measured agent is
    started (``-c PHASES`` for the phase breakdown)."""
    from uucv_common.ports import free_port

    env = ENV if env is None else env
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    common = ["missions/paper.yaml", "--duration", f"{duration_s:g}", "--run", "bench-one"]
    with tempfile.TemporaryDirectory() as tmp:
        def start(*args, how=("-m", "uucv")):
            return subprocess.Popen([sys.executable, *how, *args], cwd=root, env=env,
                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                    text=True)

        others = [start("world", *common, "--out", tmp, "--quiet", "--no-figures", "--listen",
                        endpoint), start("board", *common, "--connect", endpoint)]
        others += [start("agent", *common, "--id", str(k), "--connect", endpoint)
                   for k in range(4)]
        time.sleep(settle_s)
        last = start("agent", *common, "--id", "4", "--connect", endpoint, how=python_args)
        pss: list[float] = []
        lines = []
        for line in last.stderr:  # its PSS sampled as it logs its first step
            lines.append(line)
            if "first step" in line and not pss:
                _sample_pss([last.pid], pss)
        last.wait(timeout=300)
        err = "".join(lines)
        for p in others:
            p.communicate(timeout=60)
    match = re.search(r"ready ([0-9.]+) s after start, first step ([0-9.]+) s", err)
    if match is None:
        raise SystemExit(f"the measured agent did not report its start:\n{err}")
    phases = re.search(r"^PHASES (.*)$", err, re.M)
    return {"ready_s": float(match.group(1)), "first_step_s": float(match.group(2)),
            "pss_mb": pss[0] if pss else None,
            "phases": dict(kv.split("=") for kv in phases.group(1).split()) if phases else None}


#: Run as ``python -c PHASES agent ...``: the agent, with the time (s since this code began)
#: at which each import finished and the duration of each start step, printed on one line.
PHASES = """
import sys, time
_t0 = time.perf_counter()
T = []
def _mark(name):
    T.append((name, time.perf_counter() - _t0))
import numpy
_mark("import_numpy")
import zenoh
_mark("import_zenoh")
import uucv.cli as cli
_mark("import_uucv.cli")
from agents import node as P
_mark("import_agents.process")
from uucv import runtime_cli as R
from uucv.runtime import bus
def _timed(owner, name, label):
    f = getattr(owner, name)
    def g(*a, **k):
        s = time.perf_counter(); r = f(*a, **k)
        T.append((label, time.perf_counter() - s)); return r
    setattr(owner, name, g)
for owner, name, label in ((R, "_spec", "mission"), (bus, "open_session", "zenoh_open"),
                           (bus, "query_fields", "query_fields"),
                           (P, "controller_config", "gains_and_annfl"),
                           (P.HostedRules, "load", "heading_rules")):
    _timed(owner, name, label)
_log_start = P.Agent._log_start
def _first(self):
    _mark("first_step")
    _log_start(self)
    print("PHASES " + " ".join(f"{n}={v:.4f}" for n, v in T), file=sys.stderr, flush=True)
P.Agent._log_start = _first
sys.argv = ["uucv", *sys.argv[1:]]
sys.exit(cli.main())
"""


def _wall(argv: list[str], env: dict) -> float:
    t0 = time.perf_counter()
    subprocess.run(argv, cwd=ROOT, env=env, check=True, capture_output=True)
    return time.perf_counter() - t0


def bench_agent_start(repeats: int, baseline_rev: str | None, *, phases: bool) -> dict:
    """Medians of one agent's start (to its first step) and of the floors, alternated."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cached = {k: v for k, v in ENV.items() if k != "PYTHONDONTWRITEBYTECODE"}
        cached["PYTHONPYCACHEPREFIX"] = str(tmp / "pyc")
        compiled = {k: v for k, v in ENV.items() if k != "PYTHONPYCACHEPREFIX"}
        compiled["PYTHONDONTWRITEBYTECODE"] = "1"
        variants: dict[str, Any] = {
            "python -c pass": lambda: _wall([sys.executable, "-c", "pass"], cached),
            "import numpy, zenoh": lambda: _wall(
                [sys.executable, "-c", "import numpy, zenoh"], cached),
            "agent (this tree)": lambda: bench_one_agent(
                5.0, env=cached, duration_s=2.0)["first_step_s"],
            "agent, no bytecode cache": lambda: bench_one_agent(
                5.0, env=compiled, duration_s=2.0)["first_step_s"],
        }
        if baseline_rev:
            base = tmp / "baseline"
            base.mkdir()
            archive = subprocess.run(["git", "archive", baseline_rev], cwd=ROOT, check=True,
                                     capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", str(base)], input=archive, check=True)
            variants[f"agent ({baseline_rev})"] = lambda: bench_one_agent(
                5.0, root=base, env=cached, duration_s=2.0)["first_step_s"]
        for measure in variants.values():  # warm: bytecode, parser and rule caches
            measure()
        times: dict[str, list[float]] = {name: [] for name in variants}
        for _ in range(repeats):
            for name, measure in variants.items():
                times[name].append(measure())
        breakdown = None
        if phases:
            breakdown = bench_one_agent(5.0, env=cached, duration_s=2.0,
                                        python_args=("-c", PHASES))["phases"]
    return {"repeats": repeats, "median_s": {k: float(np.median(v)) for k, v in times.items()},
            "all_s": times, "phases": breakdown}


def _sample_pss(pids: list[int], into: list[float]) -> None:
    for pid in pids:
        try:
            with open(f"/proc/{pid}/smaps_rollup", encoding="ascii") as fh:
                kb = int(re.search(r"^Pss:\s+(\d+) kB", fh.read(), re.M).group(1))
            into.append(kb / 1024.0)
        except (OSError, AttributeError):
            pass


def decoding_cases() -> dict[str, tuple[Any, bytes]]:
    """Three state messages of the paper's mission at the instant 200 of a period of 100
    steps (``Expect``, payload): without a trace row, with one, and the group leader's
    (one row, 100 yaw samples, a boundary arrival)."""
    from uucv.runtime import wire as W

    expect = W.Expect(W.run_key("bench"), 5, (500.0, 300.0), 24000)
    row = np.array([100.0, 150.0, 3.0, 0.01, -0.02, 0.1, 1.5, 0.01, 0.001, 95.0, 0.0])
    none_i, none_f = np.zeros(0, np.int64), np.zeros(0)

    def msg(rows: int, yaw: bool) -> bytes:
        return W.encode_state(expect.run, W.StateMsg(
            3, 200, 100, row, 0.1, 1.5, 1, np.arange(rows, dtype=np.int64) + 100,
            np.tile(row, (rows, 1)), np.full(rows, 0.1), np.full(rows, 1.5),
            np.ones(rows, np.int8), np.linspace(0.0, 0.1, 100) if yaw else none_f,
            np.array([150]) if yaw else none_i))

    return {"no trace row": (expect, msg(0, False)), "one trace row": (expect, msg(1, False)),
            "group leader": (expect, msg(1, True))}


def bench_decoding(repeats: int = 5, calls: int = 20000) -> list[dict]:
    """Per state message, us (best of ``repeats`` loops of ``calls``; wall and CPU time):
    ``decode_state`` (the fast path), ``decode_state_checked`` (the one-check-at-a-time
    path, which every message took before the fast one), and decoding and filing as a
    subscriber callback does it (the key's vehicle id, the decode, the mailbox)."""
    return [_decoding_row(name, expect, payload, repeats, calls)
            for name, (expect, payload) in decoding_cases().items()]


def _decoding_row(name: str, expect, payload: bytes, repeats: int, calls: int) -> dict:
    from uucv.runtime import bus
    from uucv.runtime import wire as W

    keys = bus.Keys("bench")
    key = keys.state(3)
    box = bus.Mailbox(W.RejectCounter())

    def file_one() -> None:
        box.items.clear()
        box.receive(key, lambda: bus.state_entry(keys, key, payload, expect, (200, 300)))

    variants = {
        "decode": lambda: W.decode_state(payload, expect, sender=3, steps=(200, 300)),
        "checked": lambda: W.decode_state_checked(payload, expect, sender=3, steps=(200, 300)),
        "decode_and_file": file_one}
    row: dict[str, Any] = {"message": name, "bytes": len(payload)}
    for label, fn in variants.items():
        wall = cpu = float("inf")
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.thread_time()
            for _ in range(calls):
                fn()
            wall = min(wall, (time.perf_counter() - t0) / calls)
            cpu = min(cpu, (time.thread_time() - c0) / calls)
        row[f"{label}_us"], row[f"{label}_cpu_us"] = 1e6 * wall, 1e6 * cpu
    row["speedup"] = row["checked_us"] / row["decode_us"]
    return row


def _print_decoding(rows: list[dict]) -> None:
    print("\n| state message | bytes | decode us (CPU) | checked path us (CPU) | speed-up "
          "| decode and file us (CPU) | goal <= 5 us |")
    print("|---|---:|---:|---:|---:|---:|---|")
    for r in rows:
        print(f"| {r['message']} | {r['bytes']} | {r['decode_us']:.2f} "
              f"({r['decode_cpu_us']:.2f}) | {r['checked_us']:.2f} ({r['checked_cpu_us']:.2f}) "
              f"| {r['speedup']:.1f}x | {r['decode_and_file_us']:.2f} "
              f"({r['decode_and_file_cpu_us']:.2f}) | "
              f"{'met' if r['decode_and_file_cpu_us'] <= 5.0 else 'not met'} (CPU) |")


def bench_messaging(sizes: list[int], periods: int) -> list[dict]:
    """Per-period cost of N state messages: ours (codec + mailbox) vs raw zenoh."""
    import zenoh

    from uucv.runtime import bus
    from uucv.runtime import wire as W
    from uucv_common.ports import free_port

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    router = bus.open_session(bus.Connection(listen=(endpoint,)).zenoh_config())
    pub_s = bus.open_session(bus.Connection(connect=(endpoint,)).zenoh_config())
    sub_s = bus.open_session(bus.Connection(connect=(endpoint,)).zenoh_config())
    rows = []
    try:
        for n in sizes:
            expect = W.Expect(W.run_key("bench"), n, (500.0, 300.0), 10**6)
            row = np.array([100.0, 150.0, 3.0, 0.0, 0.0, 0.1, 1.5, 0.0, 0.0, 95.0, 0.0])
            payloads = [W.encode_state(expect.run, W.row_report(
                v, 0, 0, 0, row, 0.1, 1.5, 1, None, -1, {})) for v in range(n)]
            ours = _period_cost(pub_s, sub_s, n, periods, payloads, expect, decode=True)
            raw = _period_cost(pub_s, sub_s, n, periods, payloads, expect, decode=False)
            rows.append({"n": n, "bytes": len(payloads[0]), "ours_ms": 1e3 * ours,
                         "raw_ms": 1e3 * raw, "ratio": ours / raw})
    finally:
        for s in (pub_s, sub_s, router):
            s.close()
    del zenoh
    return rows


def _period_cost(pub_s, sub_s, n, periods, payloads, expect, *, decode: bool) -> float:
    """Median wall time of one period: N puts (one key each) until all N were received."""
    from uucv.runtime import bus
    from uucv.runtime import wire as W

    got = [0]
    done = threading.Event()
    box = bus.Mailbox(W.RejectCounter())
    step = [0]

    def raw_cb(sample):
        sample.payload.to_bytes()
        got[0] += 1
        if got[0] == n:
            done.set()

    def our_cb(sample):
        key, payload = str(sample.key_expr), sample.payload.to_bytes()

        def dec():
            sender = int(key.rsplit("/", 1)[1])
            msg = W.decode_state(payload, expect, sender=sender, steps=(0, 0))
            return ("state", msg.sender, step[0], msg)

        box.receive(key, dec)
        got[0] += 1
        if got[0] == n:
            done.set()

    tag = "ours" if decode else "raw"
    sub = sub_s.declare_subscriber(f"bench/{tag}/*", our_cb if decode else raw_cb)
    pubs = [bus.publisher(pub_s, f"bench/{tag}/{v}") for v in range(n)]
    time.sleep(0.3)  # the declaration reaches the router before the first put
    times = []
    for p in range(periods):
        got[0], step[0] = 0, p
        done.clear()
        t0 = time.perf_counter()
        for v in range(n):
            pubs[v].put(payloads[v])
        if not done.wait(30):
            raise SystemExit(f"{tag}: only {got[0]} of {n} messages arrived")
        times.append(time.perf_counter() - t0)
        box.drop_before(p + 1)
    for pub in pubs:
        pub.undeclare()
    sub.undeclare()
    return float(np.median(times))


def _loads() -> str:
    return " ".join(f"{v:.1f}" for v in os.getloadavg())


#: The order of the goals' table (the issue's order), whatever order they are measured in.
TABLE_ORDER = ("mission", "per_vehicle", "swarm_sim", "swarm_hosts", "agent", "messaging")
#: The per-vehicle row's ``--step-timeout``, s: hundreds of interpreters on two cores take
#: longer than the default 30 s to reach an instant, and a run that loses its vehicles to the
#: timeout measures nothing (its rate is that of a run without them).
PER_VEHICLE_STEP_TIMEOUT_S = 600.0


def settle(below: float, max_wait_s: float) -> str:
    """Wait until the 1-minute load average is below ``below`` or ``max_wait_s`` has passed
    (bounded), so that a row is not measured in the wake of the one before; what the wait
    came to, for the row's note."""
    t0 = time.monotonic()
    while os.getloadavg()[0] >= below and time.monotonic() - t0 < max_wait_s:
        time.sleep(2.0)
    waited = time.monotonic() - t0
    settled = os.getloadavg()[0] < below
    return f"{'settled' if settled else 'not settled'} after {waited:.0f} s"


def bench_table(*, paper_s: float, per_vehicle: int, swarm: int, swarm_s: float,
                periods: int, settle_below: float = 2.5, settle_max_s: float = 180.0) -> dict:
    """The six figures of the distributed runtime's goals, each beside its in-process (or
    floor) baseline measured in this run, with the load average around each, and the
    profile of where an in-process period goes for the swarm (numba kernel).

    Before each row the load is let settle (:func:`settle`: the 1-minute load average below
    ``settle_below``, waiting at most ``settle_max_s``); the row of hundreds of one-vehicle
    processes, which leaves the load at 100+ for minutes, is measured last.  The table is
    printed in the goals' order (:data:`TABLE_ORDER`)."""
    import bench_run_scale
    import bench_scale

    figures: dict[str, dict] = {}

    def figure(key: str, name: str, measured: str, baseline: str, ratio: float | None,
               goal: str, met: bool | None, before: str) -> None:
        figures[key] = {"figure": name, "measured": measured, "baseline": baseline,
                        "ratio": ratio, "goal": goal, "met": met,
                        "load": f"{before} -> {_loads()}"}
        print(f"{name}: {measured} (baseline {baseline}), load {figures[key]['load']}",
              file=sys.stderr)

    def settled() -> str:
        wait = settle(settle_below, settle_max_s)
        return f"{_loads()} ({wait})"

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        before = settled()
        m = bench_mission(paper_s)
        figure("mission", f"`uucv run` / `uucv sim` wall time, paper.yaml {paper_s:g} s",
               f"{m['run_wall_s']:.1f} s", f"uucv sim {m['sim_wall_s']:.1f} s",
               m["run_over_sim"], "<= 1.3", m["run_over_sim"] <= 1.3 and m["byte_identical"],
               before)
        before = settled()
        from uucv.engine import usable_cores

        cores = usable_cores()
        kernels = bench_scale.measure(swarm, swarm_s, tmp, threads=cores,
                                      kernels=("numpy", "numba"))
        numpy_row, numba_row = kernels
        sim_threads = numba_row.get("rtf_threads", numba_row["rtf"])  # uucv sim's default
        figure("swarm_sim", f"swarm-{swarm} in one process (`uucv sim` loop, numba, "
               f"{cores} threads as `uucv sim` steps it), real-time x",
               f"{sim_threads:.2f}x (1 thread {numba_row['rtf']:.2f}x)",
               f"numpy kernel {numpy_row['rtf']:.2f}x", sim_threads / numpy_row["rtf"],
               ">= 6x quiet at 10,000", _at_size(sim_threads >= 6.0, swarm, 10000), before)
        shares, top = bench_scale.profile_shares(numba_row["ctx"])
        before = settled()
        mission = str(ROOT / "missions" / f"swarm-{swarm}.yaml")
        hosts = bench_run_scale.run_once(mission, swarm_s, 2, tmp / "hosts", [])
        hosts_rtf = swarm_s / hosts["step_wall_s"]
        sim_rtf = sim_threads if "numba" in Path(mission).read_text() else \
            numpy_row["rtf"]
        figure("swarm_hosts", f"swarm-{swarm} through `uucv run --processes 2`, real-time x "
               "(start-up)", f"{hosts_rtf:.2f}x (start-up {hosts['start_s']:.1f} s)",
               f"in-process {sim_rtf:.2f}x", hosts_rtf / sim_rtf,
               ">= 1.5x, start-up <= 3 s at 10,000",
               _at_size(hosts_rtf >= 1.5 and hosts["start_s"] <= 3.0, swarm, 10000), before)
        before = settled()
        floor = float(np.median([_wall([sys.executable, "-c", "import numpy, zenoh"], ENV)
                                 for _ in range(3)]))
        one = bench_one_agent(5.0, duration_s=2.0)
        figure("agent", "one agent, fresh interpreter, to its first step (PSS)",
               f"{one['first_step_s']:.3f} s ({one['pss_mb']:.1f} MB)",
               f"`import numpy, zenoh` {floor:.3f} s", one["first_step_s"] / floor,
               "<= 0.3 s, <= 40 MB", one["first_step_s"] <= 0.3 and (one["pss_mb"] or 99) <= 40,
               before)
        before = settled()
        messaging = bench_messaging([5, 100, 1000], periods)
        worst = max(r["ratio"] for r in messaging)
        figure("messaging", "our messaging vs raw zenoh, same messages (worst of 5, 100, "
               "1,000)", " / ".join(f"{r['ratio']:.2f}x" for r in messaging), "raw zenoh",
               worst, "<= 1.5x", worst <= 1.5, before)
        before = settled()
        decoding = bench_decoding()
        before = settled()
        inproc = bench_scale.measure(per_vehicle, swarm_s, tmp, layout="abreast")[0]
        pv = bench_scale.measure_hosts(
            per_vehicle, swarm_s, per_vehicle, tmp,
            run_flags=("--step-timeout", f"{PER_VEHICLE_STEP_TIMEOUT_S:g}"))
        complete = pv["lost"] == 0 and pv["reached_end"]
        figure("per_vehicle", f"{per_vehicle} one-vehicle processes in lock-step, real-time x",
               f"{pv['rtf']:.2f}x ({pv['ready']} ready, {pv['lost']} loss lines, "
               f"{'reached the end' if pv['reached_end'] else 'did not reach the end'}; "
               f"{pv['start_s']:.0f} s to the first instant)",
               f"in-process {inproc['rtf']:.2f}x", pv["rtf"] / inproc["rtf"],
               ">= 1x at 200", _at_size(pv["rtf"] >= 1.0 and complete, per_vehicle, 200),
               before)
    return {"figures": [figures[key] for key in TABLE_ORDER],
            "profile": {"shares": shares, "top": top},
            "decoding": decoding, "messaging": messaging}


def _at_size(met: bool, size: int, goal_size: int) -> bool | None:
    """Whether a goal set at ``goal_size`` vehicles is met; None (not measured) when the
    run was sized down below it."""
    return met if size >= goal_size else None


def _print_table(table: dict) -> None:
    print("\n| figure | measured | baseline (same run) | ratio | goal | met | load before -> "
          "after |")
    print("|---|---:|---:|---:|---|---|---|")
    for f in table["figures"]:
        ratio = "" if f["ratio"] is None else f"{f['ratio']:.2f}"
        met = {True: "yes", False: "no", None: "not at this size"}[f["met"]]
        print(f"| {f['figure']} | {f['measured']} | {f['baseline']} | {ratio} | {f['goal']} "
              f"| {met} | {f['load']} |")
    print("\nwhere an in-process period goes (swarm, numba kernel, share of own time):",
          ", ".join(f"{k} {100 * v:.0f} %" for k, v in table["profile"]["shares"].items()))
    for line in table["profile"]["top"][:8]:
        print("    " + line)
    _print_decoding(table["decoding"])
    _print_messaging(table["messaging"])


#: The packages of the project, whose import time :func:`bench_imports` sums apart.
OWN_PACKAGES = ("agents", "fuzzylang", "uucv", "uucv_common", "world")


def bench_imports(repeats: int = 3) -> dict:
    """What an agent's imports cost (``python -X importtime`` of ``uucv.cli`` and
    ``agents.node`` in a fresh interpreter, best of ``repeats``): every module's own time, the
    project's modules' share, and the project's dearest modules, ms."""
    best: dict | None = None
    for _ in range(repeats):
        err = subprocess.run([sys.executable, "-X", "importtime", "-c",
                              "import uucv.cli; from agents import node"], cwd=ROOT, env=ENV,
                             capture_output=True, text=True, check=True).stderr
        own: dict[str, float] = {}
        total = 0.0
        for line in err.splitlines():
            fields = line.removeprefix("import time:").split("|")
            if len(fields) != 3 or not fields[0].strip().isdigit():
                continue
            ms, name = int(fields[0]) / 1000, fields[2].strip()
            total += ms
            if name.split(".")[0] in OWN_PACKAGES:
                own[name] = ms
        row = {"total_ms": total, "own_ms": sum(own.values()),
               "top": sorted(own.items(), key=lambda kv: -kv[1])[:8]}
        if best is None or row["total_ms"] < best["total_ms"]:
            best = row
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0, help="mission seconds (paper)")
    ap.add_argument("--periods", type=int, default=50, help="lock-step periods per size")
    ap.add_argument("--json", action="store_true", help="print JSON only")
    ap.add_argument("--messaging-only", action="store_true", help="only the messaging table")
    ap.add_argument("--start-only", action="store_true", help="only the agent-start table")
    ap.add_argument("--start-repeats", type=int, default=5, metavar="N",
                    help="repeats of each agent-start variant (alternated)")
    ap.add_argument("--baseline-rev", metavar="REV",
                    help="also time the agent of this git revision (e.g. main)")
    ap.add_argument("--phases", action="store_true", help="where the agent's start goes")
    ap.add_argument("--mission-only", action="store_true",
                    help="only run / sim on the paper mission, per --kernel (and "
                    "--baseline-rev), alternated over --rounds")
    ap.add_argument("--kernel", action="append", choices=("numpy", "numba"),
                    help="--mission-only: a kernel to measure (repeatable; default both)")
    ap.add_argument("--rounds", type=int, default=1, metavar="N",
                    help="--mission-only: rounds of the alternated runs")
    ap.add_argument("--table", action="store_true",
                    help="the goals' table: every figure beside its baseline, one run")
    ap.add_argument("--imports-only", action="store_true",
                    help="only what an agent's imports cost (python -X importtime)")
    ap.add_argument("--decoding-only", action="store_true",
                    help="only the state message's decoding and filing cost")
    ap.add_argument("--per-vehicle", type=int, default=200, metavar="N",
                    help="--table: one-vehicle processes in lock-step (default 200)")
    ap.add_argument("--swarm", type=int, default=10000, choices=(100, 1000, 10000),
                    help="--table: the swarm mission (default swarm-10000)")
    ap.add_argument("--swarm-s", type=float, default=10.0, metavar="S",
                    help="--table: simulated seconds of the swarm and per-vehicle runs")
    ap.add_argument("--settle-below", type=float, default=2.5, metavar="L",
                    help="--table: before each row, wait for the 1-minute load average to "
                    "fall below L (default 2.5) ...")
    ap.add_argument("--settle-max-s", type=float, default=180.0, metavar="S",
                    help="... waiting at most S seconds (default 180)")
    args = ap.parse_args()
    load = _load()
    if args.imports_only:
        print(f"load average before: {_loads()}")
        r = bench_imports()
        print(f"an agent's imports: {r['total_ms']:.0f} ms of modules' own time, the "
              f"project's {r['own_ms']:.0f} ms; dearest: " + ", ".join(
                  f"{name} {ms:.1f}" for name, ms in r["top"]))
        print(f"load average after: {_loads()}")
        return
    if args.decoding_only:
        print(f"load average before: {_loads()}")
        _print_decoding(bench_decoding())
        print(f"load average after: {_loads()}")
        return
    if args.mission_only:
        rows = bench_mission_kernels(args.duration, args.kernel or ["numpy", "numba"],
                                     args.baseline_rev, args.rounds)
        print(json.dumps(rows, indent=2) if args.json else "", end="")
        if not args.json:
            _print_mission_kernels(rows)
        return
    if args.table:
        table = bench_table(paper_s=args.duration, per_vehicle=args.per_vehicle,
                            swarm=args.swarm, swarm_s=args.swarm_s, periods=args.periods,
                            settle_below=args.settle_below, settle_max_s=args.settle_max_s)
        if args.json:
            print(json.dumps(table, indent=2, default=str))
        else:
            _print_table(table)
        return
    if args.start_only:
        start = bench_agent_start(args.start_repeats, args.baseline_rev, phases=args.phases)
        if args.json:
            print(json.dumps({"load_before": load, "agent_start": start}, indent=2))
        else:
            print(f"load average before: {load}, after: {_load()}")
            _print_start(start)
        return
    messaging = bench_messaging([5, 100, 1000], args.periods)
    if args.messaging_only:
        print(f"load average before: {load}")
        _print_messaging(messaging)
        return
    mission = bench_mission(args.duration)
    one = bench_one_agent()
    doc = {"load_before": load, "mission": mission, "one_agent": one, "messaging": messaging}
    if args.json:
        print(json.dumps(doc, indent=2))
        return
    print(f"load average before: {load}")
    m = mission
    print(f"paper mission, {m['duration_s']:g} s: uucv sim {m['sim_wall_s']:.2f} s, uucv run "
          f"{m['run_wall_s']:.2f} s, ratio {m['run_over_sim']:.2f} (goal <= 1.5); "
          f"byte-identical: {m['byte_identical']}")
    print(f"launch to first step: {m['launch_to_first_step_s']:.2f} s")
    if m["agent_ready_s"]:
        print(f"in uucv run (7 processes starting at once): agents ready after median "
              f"{np.median(m['agent_ready_s']):.3f} s; PSS median "
              f"{np.median(m['agent_pss_mb']):.1f} MB")
    print(f"one agent started alone: ready {one['ready_s']:.3f} s, first step "
          f"{one['first_step_s']:.3f} s after its start (goal <= 0.3 s); PSS "
          f"{one['pss_mb']:.1f} MB (goal <= 40 MB)")
    _print_messaging(messaging)


def _print_start(start: dict) -> None:
    med = start["median_s"]
    floor = med["import numpy, zenoh"]
    print(f"\none agent, start to its first step: median of {start['repeats']} alternated "
          "runs; ratios against `import numpy, zenoh` and against this tree's agent")
    print("\n| start | median s | / numpy+zenoh | / this tree's agent |")
    print("|---|---:|---:|---:|")
    ours = med["agent (this tree)"]
    for name, value in med.items():
        print(f"| {name} | {value:.3f} | {value / floor:.2f} | {value / ours:.2f} |")
    if start["phases"]:
        print("\nphases (s):", ", ".join(f"{k} {float(v):.3f}"
                                       for k, v in start["phases"].items()))


def _print_messaging(messaging: list[dict]) -> None:
    print("\n| vehicles | message bytes | ours ms/period | raw zenoh ms/period | ours / raw |")
    print("|---:|---:|---:|---:|---:|")
    for r in messaging:
        print(f"| {r['n']:,} | {r['bytes']} | {r['ours_ms']:.3f} | {r['raw_ms']:.3f} | "
              f"{r['ratio']:.2f} |")


if __name__ == "__main__":
    main()
