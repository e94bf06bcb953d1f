"""The numbers behind the figures, pure numpy (no matplotlib): positions, neighbour pairs and
their offsets, the leader's heading error, the field's extent and terrain grid, the error down a
chain.  Shared by :mod:`uucv.record.figures` and :mod:`uucv.record.rerun` (which imports them from
``uucv.record.figures``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from uucv.record import metrics
from uucv.record.result import RunResult
from world import state as S
from world.geometry import wrap_angle

#: Half-width of the spacing tolerance band drawn on the Y panel, ft.
SPACING_BAND_FT = 1.0
#: Terrain grid used for contours, ft between samples.
TERRAIN_STEP_FT = 2.5


def positions(result: RunResult) -> np.ndarray:
    """float[T, N, 3]: X, Y, Z of every vehicle at every guidance step, ft."""
    return result.states[:, :, [S.X, S.Y, S.Z]]


def neighbour_order(result: RunResult) -> np.ndarray:
    """int[N]: vehicle indices sorted by initial Y (ties keep index order)."""
    return np.argsort(positions(result)[0, :, 1], kind="stable")


def neighbour_pairs(result: RunResult) -> np.ndarray:
    """int[P, 2], P = N - 1: (lower-Y vehicle, upper-Y vehicle), adjacent in initial-Y order."""
    return pairs_in_y_order(positions(result)[0, :, 1])


def pairs_in_y_order(y0: np.ndarray) -> np.ndarray:
    """int[P, 2]: :func:`neighbour_pairs` of vehicles starting at ``y0`` (float[N], ft)."""
    order = np.argsort(y0, kind="stable")
    return np.stack([order[:-1], order[1:]], axis=1)


def neighbour_offsets(result: RunResult) -> np.ndarray:
    """float[T, P, 4]: dX, dY, dZ (upper minus lower neighbour) and 3-D distance, ft."""
    pos = positions(result)
    pairs = neighbour_pairs(result)
    d = pos[:, pairs[:, 1], :] - pos[:, pairs[:, 0], :]
    return np.concatenate([d, np.linalg.norm(d, axis=-1, keepdims=True)], axis=-1)


def switch_time(result: RunResult) -> float | None:
    """Time of the centralized -> decentralized switch, s, as in ``summary.json``
    (``uucv.record.metrics.switch_time_s``: the mode-switch event, else the first step at which
    every
    vehicle is decentralized; None if the run never switched)."""
    return metrics.switch_time_s(result)


def leader_heading(result: RunResult) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t s, command rad, error rad) of the leader's heading; the error is actual yaw minus
    command, wrapped into [-pi, pi).  Sampled at every control step (``fine_*``); a result
    without control-step samples falls back to the guidance steps."""
    if len(result.fine_t):
        t, cmd, yaw = result.fine_t, result.fine_leader_heading_cmd, result.fine_leader_yaw
    else:
        t = result.t
        cmd = result.heading_cmd[:, result.leader]
        yaw = result.states[:, result.leader, S.YAW]
    t, cmd, yaw = (np.asarray(a, dtype=float) for a in (t, cmd, yaw))
    return t, cmd, wrap_angle(yaw - cmd)


def field_extent(fields: Any, pos: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    """((x_min, x_max), (y_min, y_max)) of the field, ft: the terrain's ``x_range`` and
    ``y_range``, or the bounding box of the tracks ``pos`` (float[T, N, 3]) without fields."""
    if fields is not None:
        (x0, x1), (y0, y1) = fields.terrain.x_range, fields.terrain.y_range
        return (float(x0), float(x1)), (float(y0), float(y1))
    x, y = pos[..., 0], pos[..., 1]
    return (float(x.min()), float(x.max())), (float(y.min()), float(y.max()))


def terrain_height(fields: Any, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Seabed height Z at (x, y), ft, from ``fields.terrain.height`` (vectorized)."""
    return np.asarray(fields.terrain.height(x, y), dtype=float)


def terrain_grid(
    fields: Any, x_range: Sequence[float], y_range: Sequence[float], *, step_ft: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Meshgrid X, Y and height Z over the field, sampled about every ``step_ft`` ft."""
    nx = max(2, int(round((x_range[1] - x_range[0]) / step_ft)) + 1)
    ny = max(2, int(round((y_range[1] - y_range[0]) / step_ft)) + 1)
    gx, gy = np.meshgrid(np.linspace(*x_range, nx), np.linspace(*y_range, ny))
    return gx, gy, terrain_height(fields, gx, gy)


def vehicle_label(result: RunResult, k: int) -> str:
    """Legend label of vehicle ``k``: 'vehicle k', with '(leader)' for the group leader."""
    return f"vehicle {k} (leader)" if k == result.leader else f"vehicle {k}"


def chain_errors(result: RunResult) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(depth int[F], side float[F], errors float[T, F], last-half mask bool[T]) of every link.

    A link's depth is the number of links from its follower up to the group leader.
    """
    followers, side = metrics.follower_sides(result)
    depth = metrics.link_depths(result.leaders)[followers]
    return depth, side, metrics.spacing_errors(result), result.t >= result.t[-1] / 2.0
