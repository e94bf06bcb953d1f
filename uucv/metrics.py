"""The numbers of ``summary.json``, computed from a :class:`uucv.result.SimResult` alone.

Spacing is the oriented Y distance between each follower and its leader (eq. 3.1a, positive on
the follower's own side), compared with the desired spacing.  The side of each follower is
taken from the first recorded row (the formation starts abreast).  Times in s, lengths in ft.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from uucv.result import MODE_DECENTRALIZED, SimResult
from world import state as S

#: Half-width of the settling band around the desired spacing, ft (issue 5).
SETTLING_BAND_FT = 1.0
#: The first seconds left out of the leader's heading error (issue 5: "after the first 10 s").
HEADING_TRANSIENT_S = 10.0


def follower_sides(result: SimResult) -> tuple[np.ndarray, np.ndarray]:
    """(followers int[F], side float[F]): each follower's side of its leader at the start."""
    followers = np.flatnonzero(result.leaders >= 0)
    y0 = result.states[0, :, S.Y]
    return followers, np.sign(y0[followers] - y0[result.leaders[followers]])


def spacing_errors(result: SimResult) -> np.ndarray:
    """float[T, F]: oriented Y spacing of each follower from its leader minus the desired, ft."""
    followers, side = follower_sides(result)
    y = result.states[:, :, S.Y]
    spacing = side * (y[:, followers] - y[:, result.leaders[followers]])
    return spacing - result.desired_spacing_ft


def switch_time_s(result: SimResult) -> float | None:
    """Time of the first guidance step in decentralized mode, s (None if it never switched)."""
    for event in result.events:
        if event.get("kind") == "mode_switch":
            return float(event["t"])
    rows = np.flatnonzero(np.all(result.mode == MODE_DECENTRALIZED, axis=1))
    return float(result.t[rows[0]]) if rows.size else None


def mode_switches(result: SimResult) -> int:
    """Number of mode changes of the formation (the most of any vehicle)."""
    if len(result.t) < 2:
        return 0
    return int(np.max(np.sum(np.diff(result.mode.astype(np.int64), axis=0) != 0, axis=0)))


def settling_time_s(errors: np.ndarray, t: np.ndarray, band: float = SETTLING_BAND_FT
                    ) -> float | None:
    """First time after which every spacing error stays within +/- ``band`` ft, s.

    None if the errors are outside the band at the last recorded row.
    """
    inside = np.all(np.abs(errors) <= band, axis=1)
    if inside.size == 0 or not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    return float(t[0] if outside.size == 0 else t[outside[-1] + 1])


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles wrapped into [-pi, pi), rad."""
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def leader_heading_rms_deg(result: SimResult, skip_s: float = HEADING_TRANSIENT_S
                           ) -> float | None:
    """RMS of the leader's actual yaw minus its heading command after ``skip_s``, deg."""
    keep = result.fine_t >= skip_s
    if not keep.any():
        return None
    err = wrap_angle(result.fine_leader_yaw[keep] - result.fine_leader_heading_cmd[keep])
    return math.degrees(float(np.sqrt(np.mean(err**2))))


def min_separation_ft(result: SimResult) -> float | None:
    """Smallest 3-D distance between any two vehicles over the recorded rows, ft."""
    n = result.n_vehicles
    if n < 2:
        return None
    p = result.states[:, :, [S.X, S.Y, S.Z]]
    i, j = np.triu_indices(n, k=1)
    return float(np.min(np.linalg.norm(p[:, i] - p[:, j], axis=-1)))


def inside_field(result: SimResult, size_ft: tuple[float, float]) -> bool:
    """True if no vehicle ever touched the boundary or left ``[0, size_x] x [0, size_y]``."""
    x, y = result.states[:, :, S.X], result.states[:, :, S.Y]
    strictly = (x > 0) & (x < size_ft[0]) & (y > 0) & (y < size_ft[1])
    no_edge_events = not any(e.get("kind") == "boundary" for e in result.events)
    return bool(strictly.all() and no_edge_events and not result.states[:, :, S.EDGE].any())


def along_track_lag_ft(result: SimResult) -> np.ndarray:
    """float[T, F]: how far each follower is behind its leader along fixed X, ft.

    The formation stands abreast along fixed Y and travels along +X (the paper's geometry), so
    the X offset between neighbours (Fig. 4.3's X distance) is the along-track offset.
    """
    followers, _ = follower_sides(result)
    x = result.states[:, :, S.X]
    return x[:, result.leaders[followers]] - x[:, followers]


def summarize(result: SimResult, *, field_size_ft: tuple[float, float]) -> dict[str, Any]:
    """The ``summary.json`` dictionary (issue 5's keys plus ``along_track_drift_max_ft``)."""
    errors = spacing_errors(result)
    half = result.t >= result.t[-1] / 2.0
    last = errors[half] if errors.size else errors
    lag = along_track_lag_ft(result)
    summary: dict[str, Any] = {
        "switch_time_s": switch_time_s(result),
        "mode_switches": mode_switches(result),
        "spacing_error_rms_ft": _rms(last),
        "spacing_error_max_ft": float(np.max(np.abs(last))) if last.size else None,
        "settling_time_s": settling_time_s(errors, result.t) if errors.size else None,
        "leader_heading_rms_deg": leader_heading_rms_deg(result),
        "min_separation_ft": min_separation_ft(result),
        "vehicles_inside_field": inside_field(result, field_size_ft),
        "along_track_drift_max_ft": float(np.max(np.abs(lag - lag[0]))) if lag.size else None,
        "final_spacing_ft": (errors[-1] + result.desired_spacing_ft).round(4).tolist(),
        "duration_s": float(result.t[-1]),
        "n_vehicles": result.n_vehicles,
    }
    return summary


def _rms(a: np.ndarray) -> float | None:
    return float(np.sqrt(np.mean(a**2))) if a.size else None


#: Issue 5's targets: name -> (summary key, test on the value).
TARGETS: dict[str, tuple[str, Any]] = {
    "one switch within 20 s": (
        "switch_time_s", lambda v, s: v is not None and v <= 20.0 and s["mode_switches"] == 1),
    "settled (+/-1 ft) by 60 s": ("settling_time_s", lambda v, s: v is not None and v <= 60.0),
    "last-half RMS <= 0.5 ft": ("spacing_error_rms_ft", lambda v, s: v is not None and v <= 0.5),
    "last-half max <= 1.5 ft": ("spacing_error_max_ft", lambda v, s: v is not None and v <= 1.5),
    "leader heading RMS <= 2 deg": (
        "leader_heading_rms_deg", lambda v, s: v is not None and v <= 2.0),
    "inside the field": ("vehicles_inside_field", lambda v, s: v is True),
}


def targets_met(summary: dict[str, Any]) -> dict[str, bool]:
    """Which of issue 5's targets a summary meets."""
    return {name: bool(test(summary[key], summary)) for name, (key, test) in TARGETS.items()}
