"""Attitude and the body-to-fixed rotation, paper eq. 2.5-2.10 and 2.18-2.19
(docs/paper.md#errata-in-section-2).

R = Rx(roll) Ry(pitch) Rz(yaw) maps body components to fixed ones (eq. 2.9).  Its third
column, the body e3 axis, is the surface normal N = (S2, -S1 C2, C1 C2) and does not depend
on yaw.  All functions are elementwise over arrays with a leading vehicle axis.
"""

from __future__ import annotations

import numpy as np


def unit_normal(hx: np.ndarray, hy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Upward unit normal of z = h(x, y) from its gradient (eq. 2.6-2.8 with f = h - z).

    Args:
        hx, hy: dh/dx, dh/dy (ft/ft).

    Returns:
        (N_X, N_Y, N_Z), N_Z > 0.
    """
    inv = 1.0 / np.sqrt(1.0 + hx * hx + hy * hy)
    return -hx * inv, -hy * inv, inv


def attitude_from_normal(
    nx: np.ndarray, ny: np.ndarray, nz: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Roll and pitch (rad) that put e3 on the normal: th2 = asin(N_X), th1 = atan2(-N_Y, N_Z).

    This replaces the paper's differential eq. 2.15/2.16 by their exact solution
    (docs/paper.md#errata-in-section-2).
    """
    return np.arctan2(-ny, nz), np.arcsin(np.clip(nx, -1.0, 1.0))


def attitude_from_gradient(hx: np.ndarray, hy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Roll and pitch (rad) of a vehicle resting on z = h(x, y) with gradient (hx, hy)."""
    return attitude_from_normal(*unit_normal(hx, hy))


def rotation_matrix(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """R = Rx(roll) Ry(pitch) Rz(yaw) of eq. 2.9 (errata applied), float[..., 3, 3].

    Columns are the body axes e1 (forward), e2 (left), e3 (normal) in fixed coordinates.
    """
    c1, s1 = np.cos(roll), np.sin(roll)
    c2, s2 = np.cos(pitch), np.sin(pitch)
    c3, s3 = np.cos(yaw), np.sin(yaw)
    rows = [
        [c2 * c3, -c2 * s3, s2],
        [s1 * s2 * c3 + c1 * s3, c1 * c3 - s1 * s2 * s3, -s1 * c2],
        [s1 * s3 - c1 * s2 * c3, c1 * s2 * s3 + s1 * c3, c1 * c2],
    ]
    return np.stack([np.stack(np.broadcast_arrays(*r), axis=-1) for r in rows], axis=-2)


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Angles, rad, wrapped into (-pi, pi]: pi stays pi, -pi becomes pi.  The one wrap of the
    project (the controller's heading error, the leader's heading error in the record)."""
    return np.pi - np.mod(np.pi - angle, 2.0 * np.pi)
