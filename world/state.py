"""The vehicle state array: one row per vehicle, one column per quantity.

``state[:, X]`` etc.  Units: ft, rad, ft/s, rad/s, lb.  Yaw is measured from +X towards +Y
and is continuous (not wrapped to (-pi, pi]), so its rate is always ``d yaw / dt``; wrap
heading errors where you compare headings.

Columns:
    X, Y, Z        position in the fixed frame, ft (Z = h(X, Y), on the surface)
    ROLL, PITCH    th1, th2 of eq. 2.9, rad, set from the surface normal (e3 = N)
    YAW            th3, rad
    U, V, R        body surge and sway speed (ft/s) along e1, e2 and yaw rate about e3 (rad/s)
    NORMAL_FORCE   N_f of the last step, lb (eq. 2.3; at rest W N_Z)
    EDGE           1.0 if the last step stopped the vehicle at the field boundary, else 0.0
"""

from __future__ import annotations

import numpy as np

from world.geometry import attitude_from_gradient

X, Y, Z, ROLL, PITCH, YAW, U, V, R, NORMAL_FORCE, EDGE = range(11)
WIDTH = 11
NAMES: tuple[str, ...] = ("x", "y", "z", "roll", "pitch", "yaw", "u", "v", "r",
                          "normal_force", "edge")


def make_state(*, x, y, yaw, fields, u=0.0, v=0.0, r=0.0, weight_lb: float = 100.0) -> np.ndarray:
    """Vehicles placed on the terrain with their attitude from the surface normal.

    Args:
        x, y: positions, ft (arrays or scalars, broadcast together with the others).
        yaw: headings, rad, from +X towards +Y.
        fields: a ``world.fields.Fields`` (only the terrain is read).
        u, v, r: initial body velocities, ft/s and rad/s.
        weight_lb: W, used only to fill NORMAL_FORCE with its at-rest value W N_Z.

    Returns:
        float64[N, WIDTH].  Raises ``world.errors.WorldError`` for a point outside the field.
    """
    from world.errors import WorldError

    cols = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, dtype=np.float64))
                                 for a in (x, y, yaw, u, v, r)))
    x, y, yaw, u, v, r = (np.ascontiguousarray(c).ravel() for c in cols)
    terrain = fields.terrain
    inside = terrain.contains(x, y)
    if not inside.all():
        k = int(np.flatnonzero(~inside)[0])
        raise WorldError(f"make_state: vehicle {k}: position ({x[k]}, {y[k]}) ft is outside the "
                         f"field {terrain.x_range} x {terrain.y_range}")
    z, hx, hy = terrain.evaluate(x, y, 1)
    roll, pitch = attitude_from_gradient(hx, hy)
    state = np.zeros((x.size, WIDTH))
    for col, val in ((X, x), (Y, y), (Z, z), (ROLL, roll), (PITCH, pitch), (YAW, yaw),
                     (U, u), (V, v), (R, r)):
        state[:, col] = val
    state[:, NORMAL_FORCE] = weight_lb / np.sqrt(1.0 + hx * hx + hy * hy)
    return state


def edge_mask(state: np.ndarray) -> np.ndarray:
    """bool[N]: vehicles that the last step stopped at the field boundary."""
    return state[:, EDGE] != 0.0


def edge_arrivals(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """bool[N]: vehicles that reached the boundary on the step from ``previous`` to ``current``
    (the rising edge of EDGE: one event per arrival, not one per step spent pushing)."""
    return edge_mask(current) & ~edge_mask(previous)
