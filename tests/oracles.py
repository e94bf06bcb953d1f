"""The earlier, simpler implementations the current code must agree with: the tests' oracles.

Each was the code before a faster version replaced it; the tests check that the current code
gives the same results on random inputs, and the benchmarks time the current code against these
in the same run (benchmarks may import this module; tests import no benchmark code).
"""

from __future__ import annotations

import numpy as np

from agents.guidance import _depths


def legacy_spline_extremes(field, samples_per_cell=24, candidates=8, levels=48):
    """The spline extremes search before the linear one: a meshgrid of every sample, a full
    stable sort (bench_fields.py's baseline, test_field_build.py's oracle)."""
    nx, ny = field.spec.shape
    (x0, x1), (y0, y1) = field.x_range, field.y_range
    gx, gy = np.meshgrid(np.linspace(x0, x1, (nx - 1) * samples_per_cell + 1),
                         np.linspace(y0, y1, (ny - 1) * samples_per_cell + 1), indexing="ij")
    gx, gy = gx.ravel(), gy.ravel()
    z = field.height(gx, gy)
    offsets = np.linspace(-1.0, 1.0, 9)
    ox, oy = (o.ravel() for o in np.meshgrid(offsets, offsets, indexing="ij"))
    result = []
    for sign in (1.0, -1.0):
        best = np.argsort(sign * z, kind="stable")[:candidates]
        px, py = gx[best], gy[best]
        half_x = (x1 - x0) / (nx - 1) / samples_per_cell
        half_y = (y1 - y0) / (ny - 1) / samples_per_cell
        for _ in range(levels):
            qx = np.clip(px[:, None] + half_x * ox, x0, x1)
            qy = np.clip(py[:, None] + half_y * oy, y0, y1)
            k = np.argmin(sign * field.height(qx, qy), axis=1)
            rows = np.arange(px.size)
            px, py = qx[rows, k], qy[rows, k]
            half_x, half_y = 0.5 * half_x, 0.5 * half_y
        values = np.concatenate([sign * field.height(px, py), sign * z[best]])
        result.append(sign * float(values.min()))
    return result[0], result[1]


def previous_depth_order(leaders: np.ndarray) -> list[int]:
    """``agents.formation._depth_order`` before the linear one: one scan of every vehicle per
    chain level (bench_topology.py's baseline, test_formation_order.py's oracle)."""
    n = leaders.size
    for k in range(n):
        if not -1 <= leaders[k] < n or leaders[k] == k:
            raise ValueError(f"vehicle {k}: leader {int(leaders[k])} is not another vehicle")
    order = [int(np.flatnonzero(leaders < 0)[0])]
    placed = set(order)
    while len(order) < n:
        ready = [k for k in range(n) if k not in placed and int(leaders[k]) in placed]
        if not ready:
            raise ValueError("the leaders do not form a tree (a cycle or a detached vehicle)")
        order.extend(ready)
        placed.update(ready)
    return order


def previous_relink(topo, alive: np.ndarray, desired_spacing_ft: float):
    """``agents.guidance.relink`` before the linear one (single group): each follower walks its
    whole chain for its nearest alive ancestor, and the links to a re-linked leader are
    counted by intersecting two chains, vehicles x depth (bench_relink.py's baseline,
    tests/runtime/test_relink.py's oracle).  Returns (root, leaders, side, spacing)."""

    def ancestors(k, leaders):
        chain = []
        k = int(leaders[k])
        while k >= 0:
            chain.append(k)
            k = int(leaders[k])
        return chain

    def hops(a, b, leaders):
        up_a = {v: i for i, v in enumerate([a, *ancestors(a, leaders)])}
        for j, v in enumerate([b, *ancestors(b, leaders)]):
            if v in up_a:
                return up_a[v] + j
        raise ValueError(f"vehicles {a} and {b} are not in one tree")

    alive = np.asarray(alive, dtype=bool)
    if alive[topo.leader]:
        root = topo.leader
    else:
        depth = _depths(topo.leaders)
        keys = [(int(depth[k]), abs(float(topo.target_offset_ft[k])), int(k))
                for k in np.flatnonzero(alive)]
        root = min(keys)[2]
    n = alive.size
    leaders = np.full(n, -1, dtype=np.int64)
    side = np.zeros(n)
    spacing = np.zeros(n)
    offset = topo.target_offset_ft
    for k in np.flatnonzero(alive):
        if k == root:
            continue
        lead = next((a for a in ancestors(int(k), topo.leaders) if alive[a]), root)
        leaders[k] = lead
        if lead == topo.leaders[k]:
            side[k] = topo.side[k]
            spacing[k] = desired_spacing_ft
        else:
            side[k] = np.sign(offset[k] - offset[lead])
            spacing[k] = desired_spacing_ft * hops(int(k), int(lead), topo.leaders)
    return int(root), leaders, side, spacing
