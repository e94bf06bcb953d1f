"""The bit-identical speed changes of the swarm-scale work, each against its previous form.

Usage: ``.venv/bin/python benchmarks/bench_step_parts.py [--n 10000] [--repeat 200]``

- ``spline.evaluate`` (order 2, what the dynamics calls at every step): the Horner steps over
  the four coefficient rows at once, against the previous one-polynomial-at-a-time form (kept
  here as the reference);
- the ANNFL's table read (``agents.annfl``): ``np.take`` against fancy indexing;
- ``agents.vehicle_step.root_mask`` for one agent's row and one group leader (what a
  one-vehicle agent asks twice a period): all pairs compared, against ``np.isin``.

Each pair is checked to give the same bits, then timed (best of 5 blocks of ``--repeat``
calls) on ``--n`` points of the 10,000-abreast field.

``--one-row``: instead, where one vehicle's control step goes (what a one-vehicle agent process
pays 100 times per simulated second): ``agents.vehicle_step.control_period`` on one row of
``missions/paper.yaml``, best of 5 periods, with each part timed by a wrapper (its cost, about
0.3 us per call, is measured and taken off), and the Python and C calls per step.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from world import spline  # noqa: E402
from world.fields import build_field, random_terrain_spec  # noqa: E402


def previous_evaluate(coef, cell, t, s, hx, hy, order):
    """``world.spline.evaluate`` before the swarm-scale work (order 2 path)."""
    a = np.take(coef, cell, axis=1)
    b = [a[4 * i] + s * (a[4 * i + 1] + s * (a[4 * i + 2] + s * a[4 * i + 3])) for i in range(4)]
    f = b[0] + t * (b[1] + t * (b[2] + t * b[3]))
    bs = [a[4 * i + 1] + s * (2.0 * a[4 * i + 2] + s * (3.0 * a[4 * i + 3])) for i in range(4)]
    f_t = b[1] + t * (2.0 * b[2] + t * (3.0 * b[3]))
    f_s = bs[0] + t * (bs[1] + t * (bs[2] + t * bs[3]))
    bss = [2.0 * a[4 * i + 2] + s * (6.0 * a[4 * i + 3]) for i in range(4)]
    f_tt = 2.0 * b[2] + t * (6.0 * b[3])
    f_ts = bs[1] + t * (2.0 * bs[2] + t * (3.0 * bs[3]))
    f_ss = bss[0] + t * (bss[1] + t * (bss[2] + t * bss[3]))
    return f, f_t / hx, f_s / hy, f_tt / (hx * hx), f_ts / (hx * hy), f_ss / (hy * hy)


def best_of(fn, repeat: int) -> float:
    """Best mean time of one call over 5 blocks of ``repeat`` calls, s."""
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeat):
            fn()
        best = min(best, (time.perf_counter() - t0) / repeat)
    return best


def main(n: int, repeat: int) -> None:
    width = (n - 1) * 24.0 + 300.0
    field = build_field(random_terrain_spec(1, size_x_ft=500.0, size_y_ft=width))
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 500.0, n), rng.uniform(0, width, n)
    cell, t, s = spline.cell_coordinates(x, y, field._hx, field._hy, field._ncx, field._ncy)
    args = (field._coef, cell, t, s, field._hx, field._hy, 2)
    new, old = spline.evaluate(*args), previous_evaluate(*args)
    assert all(a.tobytes() == b.tobytes() for a, b in zip(new, old, strict=True)),\
        "spline bits differ"
    t_new = best_of(lambda: spline.evaluate(*args), repeat)
    t_old = best_of(lambda: previous_evaluate(*args), repeat)

    table = rng.normal(size=(1001, 8))
    upper = np.ascontiguousarray(table[1:])
    pos = rng.uniform(0, 1000, n)
    c = np.minimum(pos.astype(np.intp), 999)
    w = (pos - c)[:, None]

    def fancy():
        return table[c] * (1.0 - w) + table[c + 1] * w

    def take():
        return np.take(table, c, axis=0) * (1.0 - w) + np.take(upper, c, axis=0) * w

    assert fancy().tobytes() == take().tobytes(), "table bits differ"
    t_take, t_fancy = best_of(take, repeat), best_of(fancy, repeat)
    print(f"{n:,} points, best of 5 x {repeat} calls, same bits checked")
    print()
    print("| part | previous us | now us | speed-up |")
    print("|---|---:|---:|---:|")
    print(f"| spline.evaluate, order 2 | {1e6 * t_old:.0f} | {1e6 * t_new:.0f} | "
          f"{t_old / t_new:.2f}x |")
    print(f"| ANNFL table read | {1e6 * t_fancy:.0f} | {1e6 * t_take:.0f} | "
          f"{t_fancy / t_take:.2f}x |")
    t_isin, t_mask = root_mask_times(repeat)
    print(f"| root_mask, one row and one root | {1e6 * t_isin:.1f} | {1e6 * t_mask:.1f} | "
          f"{t_isin / t_mask:.2f}x |")


def root_mask_times(repeat: int) -> tuple[float, float]:
    """(np.isin, agents.vehicle_step.root_mask) on one row and one root, s per call; the
    same mask checked."""
    from agents.vehicle_step import root_mask

    ids, roots = np.array([4]), np.array([2, 4])
    assert np.array_equal(np.isin(ids, roots), root_mask(ids, roots)), "masks differ"
    return best_of(lambda: np.isin(ids, roots), repeat), best_of(lambda: root_mask(ids, roots),
                                                                 repeat)


#: (label, module, attribute) of the parts timed in a one-row step; nested parts are listed
#: after the part that contains them and are taken off its own time.
ONE_ROW_PARTS = (
    ("commands", "agents.vehicle_step", "commands_at"),
    ("controller", "agents.vehicle_step", "step_functions[0]"),
    ("  estimator (RLS)", "agents.controller", "_estimate"),
    ("  gain schedule (ANNFL)", "agents.controller", "scheduled_gains"),
    ("  control law (PID)", "agents.controller", "control_law"),
    ("  feedforward", "agents.controller", "feedforward"),
    ("  gravity, weight", "agents.controller", "gravity_in_body"),
    ("dynamics", "agents.vehicle_step", "step_functions[1]"),
    ("  spline evaluations (terrain 2, friction 1)", "world.fields", "Field.evaluate"),
    ("  friction field (with its spline)", "world.fields", "Field.value"),
    ("edge arrivals", "world.state", "edge_arrivals"),
)


def one_row_parts(repeat: int, kernel: str = "numpy") -> None:
    """Time the parts of a one-row control step (see the module docstring)."""
    import cProfile
    import importlib
    import pstats

    from agents import vehicle_step as vs
    from agents.guidance import Plan
    from uucv.engine import build_fields, controller_config, heading_rules, initial_rows
    from uucv.mission import load_mission

    mission = load_mission(ROOT / "missions/paper.yaml")
    fields = build_fields(mission)
    controller = controller_config(mission)
    config = vs.VehicleConfig(controller, heading_rules(mission), mission.vehicle, fields,
                              kernel=kernel)
    plan = Plan.from_mission(mission)
    root = plan.topology.leader
    rows = initial_rows(mission, np.array([root]), fields, controller)
    steps = plan.steps_per_guidance

    def period():
        return vs.control_period(rows, 0, steps, root, plan, config)

    whole = best_of(period, repeat) / steps
    spent: dict[str, float] = {label: 0.0 for label, *_ in ONE_ROW_PARTS}
    calls: dict[str, int] = {label: 0 for label, *_ in ONE_ROW_PARTS}
    undo = []

    def timer(f, label):
        def timed(*a, **k):
            t0 = time.perf_counter()
            try:
                return f(*a, **k)
            finally:
                spent[label] += time.perf_counter() - t0
                calls[label] += 1
        return timed

    kernel_parts = {}
    for label, module, attr in ONE_ROW_PARTS:
        owner = importlib.import_module(module)
        if attr.startswith("step_functions["):  # the kernel's pair, picked per period
            kernel_parts[int(attr[-2])] = label
            continue
        if "." in attr:
            cls_name, attr = attr.split(".")
            owner = getattr(owner, cls_name)
        original = getattr(owner, attr)
        setattr(owner, attr, timer(original, label))
        undo.append((owner, attr, original))
    pair = vs.step_functions(kernel)
    timed_pair = tuple(timer(f, kernel_parts[i]) for i, f in enumerate(pair))
    undo.append((vs, "step_functions", vs.step_functions))
    vs.step_functions = lambda name=kernel: timed_pair
    try:
        for v in spent:
            spent[v] = 0.0
        n_periods = max(5, repeat // 4)
        t0 = time.perf_counter()
        for _ in range(n_periods):
            period()
        wrapped = (time.perf_counter() - t0) / (n_periods * steps)
    finally:
        for owner, attr, original in reversed(undo):
            setattr(owner, attr, original)
    wrapper = best_of(lambda: (lambda: None)(), 10_000)  # a call, for scale
    per_step = {k: v / (n_periods * steps) for k, v in spent.items()}
    profile = cProfile.Profile()
    profile.runcall(period)
    n_calls = sum(v[1] for v in pstats.Stats(profile).stats.values()) / steps
    print(f"kernel {kernel}: one row of missions/paper.yaml, {steps} control steps per period; "
          f"best of 5 x "
          f"{repeat} periods: {1e6 * whole:.1f} us per step ({1e6 * wrapped:.1f} us with the "
          f"parts timed, {n_periods} periods); {n_calls:.0f} Python and C calls per step "
          f"(cProfile); a bare Python call {1e9 * wrapper:.0f} ns")
    print()
    print("| part | calls / step | us / step | share |")
    print("|---|---:|---:|---:|")
    for label, *_ in ONE_ROW_PARTS:
        print(f"| {label} | {calls[label] / (n_periods * steps):g} | "
              f"{1e6 * per_step[label]:.1f} | {100 * per_step[label] / wrapped:.0f} % |")
    top = sum(per_step[label] for label, *_ in ONE_ROW_PARTS if not label.startswith(" "))
    print(f"| the loop itself (records, lists) | | {1e6 * max(0.0, wrapped - top):.1f} | "
          f"{100 * max(0.0, wrapped - top) / wrapped:.0f} % |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000, help="points (default 10,000)")
    ap.add_argument("--repeat", type=int, default=200, help="calls per block (default 200)")
    ap.add_argument("--one-row", action="store_true",
                    help="where one vehicle's control step goes (one-vehicle agents)")
    ap.add_argument("--kernel", default="numpy", help="with --one-row: numpy or numba")
    a = ap.parse_args()
    if a.one_row:
        one_row_parts(a.repeat, a.kernel)
    else:
        main(a.n, a.repeat)
