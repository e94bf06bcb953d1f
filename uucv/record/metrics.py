"""The numbers of ``summary.json``, computed from a :class:`uucv.record.RunResult` alone.

Spacing is the oriented Y distance between each follower and its leader (eq. 3.1a, positive on
the follower's own side), compared with the desired spacing.  The side of each follower is
its side at the start (the mission's topology; the formation starts abreast).  Times in s,
lengths in ft.

After a vehicle loss (its rows NaN from then on) the metrics are those of the surviving
vehicles and of the links in force among them at the end (:func:`agents.guidance.relink`: a
follower of a lost vehicle follows its nearest surviving ancestor, at that many times the
spacing); the lost vehicles are listed apart (``lost_vehicles``) and ``metrics_over`` says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from agents.formation import MODE_DECENTRALIZED, build_forest
from agents.guidance import relink
from uucv.record.result import RunResult
from world import state as S
from world.geometry import wrap_angle

#: Half-width of the settling band around the desired spacing, ft (the reproduction target).
SETTLING_BAND_FT = 1.0
#: The first seconds left out of the leader's heading error (the target: "after the first 10 s").
HEADING_TRANSIENT_S = 10.0


def follower_sides(result: RunResult) -> tuple[np.ndarray, np.ndarray]:
    """(followers int[F], side float[F]): each follower's side of its leader at the start."""
    followers = np.flatnonzero(result.leaders >= 0)
    return followers, start_topology(result).side[followers]


def start_topology(result: RunResult) -> Any:
    """The run's ``agents.formation.Topology`` at the start: the mission's, which the record
    carries; for a result made by hand, the one of each vehicle's first recorded row (a
    vehicle never recorded stands at Y 0)."""
    if result.topology is not None:
        return result.topology
    y = result.states[:, :, S.Y]
    recorded = np.isfinite(y)
    y0 = np.where(recorded.any(axis=0), y[np.argmax(recorded, axis=0), np.arange(y.shape[1])],
                  0.0)
    return build_forest(result.leaders, y0, result.desired_spacing_ft)


@dataclass(frozen=True)
class SurvivingLinks:
    """The vehicles and links the metrics are taken over after a loss.

    Attributes:
        vehicles: int[M], the surviving vehicles.
        leaders: int[N], each vehicle's leader in force (-1: a root or a lost vehicle).
        followers: int[F], the surviving followers (vehicle order).
        side: float[F], each follower's side of its leader (+1 / -1).
        spacing_ft: float[F], each link's desired Y spacing, ft (a multiple of the spacing).
    """

    vehicles: np.ndarray
    leaders: np.ndarray
    followers: np.ndarray
    side: np.ndarray
    spacing_ft: np.ndarray


def lost_vehicles(result: RunResult) -> list[dict[str, Any]]:
    """Each vehicle lost during the run, in vehicle order: ``vehicle``, ``t`` (s, its
    ``vehicle_lost`` event's, else its first missing row's) and the event's ``reason``.

    A vehicle is lost when it has a ``vehicle_lost`` event or a missing (NaN) row."""
    found: dict[int, dict[str, Any]] = {}
    for event in result.events:
        if event.get("kind") == "vehicle_lost":
            v = int(event["vehicle"])
            found.setdefault(v, {"vehicle": v, "t": float(event["t"]),
                                 **({"reason": event["reason"]} if "reason" in event else {})})
    missing = ~np.isfinite(result.states[:, :, S.X])
    for v in np.flatnonzero(missing.any(axis=0)):
        found.setdefault(int(v), {"vehicle": int(v),
                                  "t": float(result.t[int(np.argmax(missing[:, v]))])})
    return [found[v] for v in sorted(found)]


def surviving_links(result: RunResult, lost: list[int]) -> SurvivingLinks:
    """The survivors of a run that lost the vehicles ``lost`` and the links among them
    (:func:`agents.guidance.relink` of the run's topology at the start,
    :func:`start_topology`)."""
    alive = np.ones(result.n_vehicles, dtype=bool)
    alive[lost] = False
    links = relink(start_topology(result), alive, result.desired_spacing_ft)
    followers = np.flatnonzero(links.leaders >= 0)
    return SurvivingLinks(np.flatnonzero(alive), links.leaders, followers,
                          links.side[followers], links.spacing_ft[followers])


def spacing_errors(result: RunResult, links: SurvivingLinks | None = None) -> np.ndarray:
    """float[T, F]: oriented Y spacing of each follower from its leader minus the desired, ft
    (with ``links``: of the surviving followers from their leaders in force)."""
    y = result.states[:, :, S.Y]
    if links is not None:
        spacing = links.side * (y[:, links.followers] - y[:, links.leaders[links.followers]])
        return spacing - links.spacing_ft
    followers, side = follower_sides(result)
    spacing = side * (y[:, followers] - y[:, result.leaders[followers]])
    return spacing - result.desired_spacing_ft


def switch_time_s(result: RunResult, vehicles: np.ndarray | None = None) -> float | None:
    """Time of the first guidance step in decentralized mode, s (None if it never switched);
    ``vehicles``: only those count (default every one)."""
    for event in result.events:
        if event.get("kind") == "mode_switch":
            return float(event["t"])
    mode = result.mode if vehicles is None else result.mode[:, vehicles]
    rows = np.flatnonzero(np.all(mode == MODE_DECENTRALIZED, axis=1))
    return float(result.t[rows[0]]) if rows.size else None


def mode_switches(result: RunResult, vehicles: np.ndarray | None = None) -> int:
    """Number of mode changes of the formation (the most of any vehicle; ``vehicles``: of
    those, default every one)."""
    mode = result.mode if vehicles is None else result.mode[:, vehicles]
    if len(result.t) < 2 or mode.shape[1] == 0:
        return 0
    return int(np.max(np.sum(np.diff(mode.astype(np.int64), axis=0) != 0, axis=0)))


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


def leader_heading_rms_deg(result: RunResult, skip_s: float = HEADING_TRANSIENT_S, *,
                           recorded_only: bool = False) -> float | None:
    """RMS of the leader's actual yaw minus its heading command after ``skip_s``, deg.

    ``recorded_only``: over the steps where a leader's yaw was recorded (after a loss: the
    group leader while it lived, then the vehicle promoted in its place)."""
    keep = result.fine_t >= skip_s
    if recorded_only:
        keep &= np.isfinite(result.fine_leader_yaw)
    if not keep.any():
        return None
    err = wrap_angle(result.fine_leader_yaw[keep] - result.fine_leader_heading_cmd[keep])
    return math.degrees(float(np.sqrt(np.mean(err**2))))


def nearest_pairs(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(i, j) int[N] each: every point's nearest other point (a KD-tree, n log n)."""
    from scipy.spatial import cKDTree

    _, nearest = cKDTree(points).query(points, k=2)
    return np.arange(points.shape[0]), nearest[:, 1]


def min_separation_ft(result: RunResult, vehicles: np.ndarray | None = None) -> float | None:
    """Smallest 3-D distance between any two vehicles (of ``vehicles``, default every one)
    over the recorded rows, ft.

    Each row's candidate pairs are every vehicle and its nearest neighbour (a KD-tree, so
    n log n in vehicles); their distances are computed as ``numpy.linalg.norm`` of the
    difference, so the value has the bits of the all-pairs minimum.
    """
    states = result.states if vehicles is None else result.states[:, vehicles]
    n = states.shape[1]
    if n < 2:
        return None
    p = states[:, :, [S.X, S.Y, S.Z]]
    if n <= 16:  # tiny formations: every pair (as the KD-tree would give)
        i, j = np.triu_indices(n, k=1)
        return float(np.min(np.linalg.norm(p[:, i] - p[:, j], axis=-1)))
    best = np.inf
    for row in p:
        if not np.isfinite(row).all():
            continue
        i, j = nearest_pairs(row)
        best = min(best, float(np.min(np.linalg.norm(row[i] - row[j], axis=-1))))
    return best if math.isfinite(best) else None


def collisions(result: RunResult, footprint_ft: float, vehicles: np.ndarray | None = None
               ) -> tuple[int, int]:
    """(pairs, vehicles): vehicle pairs (of ``vehicles``, default every one) whose centres
    came closer than ``footprint_ft`` (the vehicle width: their footprints then overlap
    whatever their headings) in any recorded row, and the vehicles involved.  A KD-tree per
    row: n log n in vehicles."""
    from scipy.spatial import cKDTree

    states = result.states if vehicles is None else result.states[:, vehicles]
    if states.shape[1] < 2 or footprint_ft <= 0:
        return 0, 0
    pairs: set[tuple[int, int]] = set()
    for row in states[:, :, [S.X, S.Y]]:
        if np.isfinite(row).all():
            pairs.update(cKDTree(row).query_pairs(footprint_ft, output_type="set"))
    close = {p for p in pairs if p[0] != p[1]}
    return len(close), len({v for p in close for v in p})


def vehicles_at_edge(result: RunResult) -> int:
    """Vehicles stopped at the field edge at the end of the run (a lost one has no row)."""
    return int(np.count_nonzero(result.states[-1, :, S.EDGE] > 0))


def group_of(leaders: np.ndarray) -> np.ndarray:
    """int[N], each vehicle's group (groups numbered by their leaders' index), linear time."""
    from agents.formation import build_forest

    y0 = np.arange(leaders.size, dtype=float)  # sides do not matter here
    topo = build_forest(leaders, y0, 1.0)
    return topo.group_of


def link_depths(leaders: np.ndarray) -> np.ndarray:
    """int[N], links from each vehicle up to its group leader (0 for the leaders)."""
    from agents.guidance import _depths

    return _depths(np.asarray(leaders, dtype=np.int64))


def group_switch_times_s(result: RunResult, vehicles: np.ndarray | None = None
                         ) -> list[float | None]:
    """Each group's switch to decentralized, s (None: that group never switched);
    ``vehicles``: only those count when the events do not say (default every one)."""
    n_groups = int(np.count_nonzero(result.leaders < 0))
    times: list[float | None] = [None] * n_groups
    for event in result.events:
        if event.get("kind") == "mode_switch":
            g = int(event.get("group", 0))
            if 0 <= g < n_groups and times[g] is None:
                times[g] = float(event["t"])
    if n_groups == 1 and times[0] is None:
        mode = result.mode if vehicles is None else result.mode[:, vehicles]
        rows = np.flatnonzero(np.all(mode == MODE_DECENTRALIZED, axis=1))
        times[0] = float(result.t[rows[0]]) if rows.size else None
    return times


def error_by_link(result: RunResult, last: np.ndarray, leaders: np.ndarray | None = None
                  ) -> dict[str, Any]:
    """The spacing error of every link down the chains (last half of the run), ft.

    ``spacing_error_rms_by_depth_ft[d - 1]``: RMS over the links d links from their group
    leader (both sides, every group); for a single group also ``link_spacing_error_rms_ft``,
    one value per follower in vehicle order, and ``link_depth`` of each.  ``leaders``: the
    links in force (default the mission's).
    """
    links = result.leaders if leaders is None else leaders
    followers = np.flatnonzero(links >= 0)
    if last.size == 0 or followers.size == 0:
        return {}
    depth = link_depths(links)[followers]
    rms_link = np.sqrt(np.mean(last**2, axis=0))
    by_depth = []
    for d in range(1, int(depth.max()) + 1):
        cols = depth == d
        by_depth.append(round(float(np.sqrt(np.mean(last[:, cols] ** 2))), 6))
    out: dict[str, Any] = {"spacing_error_rms_by_depth_ft": by_depth}
    if np.count_nonzero(result.leaders < 0) == 1:
        out["link_spacing_error_rms_ft"] = rms_link.round(6).tolist()
        out["link_depth"] = depth.tolist()
    return out


def inside_field(result: RunResult, size_ft: tuple[float, float],
                 vehicles: np.ndarray | None = None) -> bool:
    """True if no vehicle (of ``vehicles``, default every one) ever touched the boundary or
    left ``[0, size_x] x [0, size_y]``."""
    states = result.states if vehicles is None else result.states[:, vehicles]
    counted = None if vehicles is None else set(np.asarray(vehicles).tolist())
    x, y = states[:, :, S.X], states[:, :, S.Y]
    strictly = (x > 0) & (x < size_ft[0]) & (y > 0) & (y < size_ft[1])
    no_edge_events = not any(e.get("kind") == "boundary" and (
        counted is None or e.get("vehicle") in counted) for e in result.events)
    return bool(strictly.all() and no_edge_events and not states[:, :, S.EDGE].any())


def along_track_lag_ft(result: RunResult, links: SurvivingLinks | None = None) -> np.ndarray:
    """float[T, F]: how far each follower is behind its leader along fixed X, ft (with
    ``links``: each surviving follower behind its leader in force).

    The formation stands abreast along fixed Y and travels along +X (the paper's geometry), so
    the X offset between neighbours (Fig. 4.3's X distance) is the along-track offset.
    """
    x = result.states[:, :, S.X]
    if links is not None:
        return x[:, links.leaders[links.followers]] - x[:, links.followers]
    followers, _ = follower_sides(result)
    return x[:, result.leaders[followers]] - x[:, followers]


def summarize(result: RunResult, *, field_size_ft: tuple[float, float],
              footprint_ft: float = 0.0) -> dict[str, Any]:
    """The ``summary.json`` dictionary (the reproduction targets' keys plus
    ``along_track_drift_max_ft``, the swarm-scale metrics and the error down the chains).

    ``switch_time_s`` is when the whole formation is decentralized (the last group's switch);
    ``group_switch_times_s`` gives each group's.  ``footprint_ft``: two vehicle centres closer
    than this collide (0: not counted).  After a loss, the metrics are over the survivors and
    the links in force among them (:func:`surviving_links`), and three keys say so:
    ``lost_vehicles`` (:func:`lost_vehicles`), ``metrics_over`` and ``links`` (each surviving
    follower's ``[follower, leader, desired spacing ft]``); a run without a loss has none of
    them."""
    lost = lost_vehicles(result)
    links = surviving_links(result, [e["vehicle"] for e in lost]) if lost else None
    vehicles = None if links is None else links.vehicles
    errors = spacing_errors(result, links)
    half = result.t >= result.t[-1] / 2.0
    last = errors[half] if errors.size else errors
    lag = along_track_lag_ft(result, links)
    group_switch = group_switch_times_s(result, vehicles)
    formation_switch = (None if any(t is None for t in group_switch) else max(group_switch)
                        ) if len(group_switch) > 1 else switch_time_s(result, vehicles)
    pairs, colliding = collisions(result, footprint_ft, vehicles)
    desired = result.desired_spacing_ft if links is None else links.spacing_ft
    summary: dict[str, Any] = {
        "switch_time_s": formation_switch,
        "mode_switches": mode_switches(result, vehicles),
        "spacing_error_rms_ft": _rms(last),
        "spacing_error_max_ft": float(np.max(np.abs(last))) if last.size else None,
        "settling_time_s": settling_time_s(errors, result.t) if errors.size else None,
        "leader_heading_rms_deg": leader_heading_rms_deg(result, recorded_only=bool(lost)),
        "min_separation_ft": min_separation_ft(result, vehicles),
        "vehicles_inside_field": inside_field(result, field_size_ft, vehicles),
        "along_track_drift_max_ft": float(np.max(np.abs(lag - lag[0]))) if lag.size else None,
        "final_spacing_ft": (errors[-1] + desired).round(4).tolist(),
        "duration_s": float(result.t[-1]),
        "n_vehicles": result.n_vehicles,
        "n_groups": len(group_switch),
        "group_switch_times_s": group_switch,
        "collision_pairs": pairs,
        "vehicles_in_collisions": colliding,
        "vehicles_at_edge": vehicles_at_edge(result),
    }
    summary.update(error_by_link(result, last, None if links is None else links.leaders))
    if result.leader_data_age_s is not None:
        summary.update(link_metrics(result, half, None if links is None else links.leaders))
    if links is not None:
        summary["lost_vehicles"] = lost
        summary["metrics_over"] = "surviving vehicles"
        summary["links"] = [[int(f), int(links.leaders[f]), float(d)]
                            for f, d in zip(links.followers, links.spacing_ft, strict=True)]
    return summary


def link_metrics(result: RunResult, half: np.ndarray, leaders: np.ndarray | None = None
                 ) -> dict[str, Any]:
    """With an underwater link: the followers' heading error (each follower's yaw against
    its leader's, RMS over the last half, deg) and the age of the leader data they held (mean
    and largest over the decentralized rows, s)."""
    leaders = result.leaders if leaders is None else leaders
    followers = np.flatnonzero(leaders >= 0)
    yaw = result.states[:, :, S.YAW]
    error = wrap_angle(yaw[:, followers] - yaw[:, leaders[followers]])[half]
    error = error[np.isfinite(error)]
    ages = result.leader_data_age_s[:, followers]
    used = ages[(result.mode[:, followers] == MODE_DECENTRALIZED) & np.isfinite(ages)]
    return {
        "follower_heading_rms_deg": (float(np.degrees(np.sqrt(np.mean(error ** 2))))
                                     if error.size else None),
        "leader_data_age_mean_s": float(used.mean()) if used.size else None,
        "leader_data_age_max_s": float(used.max()) if used.size else None,
    }


def _rms(a: np.ndarray) -> float | None:
    return float(np.sqrt(np.mean(a**2))) if a.size else None


#: The paper mission's reproduction targets (docs/reproduction.md): name -> (summary key,
#: test on the value).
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
    """Which of the reproduction targets a summary meets."""
    return {name: bool(test(summary[key], summary)) for name, (key, test) in TARGETS.items()}
