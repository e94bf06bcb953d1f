"""Leader-follower formation guidance (paper section 3): pure functions over the vehicle axis.

Geometry (docs/paper.md#topology-choices): the vehicles stand side by side along the fixed Y
axis and move along +X.
The group leader receives a heading command (a polynomial of time, :func:`leader_heading`) and a
constant speed.  Every other vehicle follows one *leader* (its neighbour towards the group
leader) on one *side* of it: ``side = +1`` when the follower is on the +Y side of its leader,
``-1`` on the -Y side, ``0`` for the group leader.

Two trajectory-generation modes:

* centralized (eq. 3.1-3.5): the central board computes, for every vehicle, the lateral
  correction ``dL`` still to make and a heading/speed pair so that all vehicles arrive together;
  it switches to decentralized once every ``|dL| < 3 V_nom dt_g`` (Step 3);
* decentralized (eq. 3.6-3.7): each follower compares its own navigation data with its leader's
  at the guidance period ``dt_g``, evaluates the Mamdani heading system of Table 3.1 (a
  ``fuzzylang`` engine) on ``(dY, RtY)`` and turns the output into a heading command relative to
  its leader's actual heading, at speed ``V_nom``.

Units: ft, s, rad; headings are measured from +X towards +Y.  Arrays have a leading vehicle axis
``N`` (all vehicles) or ``F`` (the followers being evaluated).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Domain of the normalized lateral error dY (Table 3.1's first input).
DY_DOMAIN = (-1.2, 1.2)
#: Domain of the error ratio RtY = dY(t-1)/dY(t) (second input).
RT_DOMAIN = (-1.35, 3.0)
#: RtY when the error did not change and both errors are zero ("Same").
RT_SAME = 1.0


#: The formation's modes (the board's, each group's and each vehicle's; trajectories.csv
#: writes their names).
MODE_CENTRALIZED = 0
MODE_DECENTRALIZED = 1
MODE_NAMES = {MODE_CENTRALIZED: "centralized", MODE_DECENTRALIZED: "decentralized"}

@dataclass(frozen=True)
class FormationParams:
    """Formation settings (from the mission's ``formation:`` mapping).

    Attributes:
        desired_spacing_ft: Lc, the desired neighbour spacing along fixed Y, ft.
        v_nom: V_nom, speed of every vehicle in decentralized mode, ft/s.
        v_max: V_max, the fastest a vehicle is commanded, ft/s.
        v_min: V_min, the slowest a vehicle is commanded, ft/s.
        guidance_period_s: dt_g, the period at which navigation data are compared, s.
        dy_scale_ft: the lateral error that maps to dY = 1 (default 3 V_nom dt_g), ft.
        trim_enabled: the along-track speed trim (an extension, off for the paper).
        trim_gain_per_s: speed added per foot of along-track lag, 1/s.
    """

    desired_spacing_ft: float
    v_nom: float
    v_max: float
    v_min: float
    guidance_period_s: float
    dy_scale_ft: float | None = None
    trim_enabled: bool = False
    trim_gain_per_s: float = 0.2

    @property
    def switch_threshold_ft(self) -> float:
        """Step 3's switching threshold ``3 V_nom dt_g``, ft."""
        return 3.0 * self.v_nom * self.guidance_period_s

    @property
    def dy_scale(self) -> float:
        """The lateral error (ft) that normalizes to dY = 1."""
        if self.dy_scale_ft is not None:
            return self.dy_scale_ft
        return 3.0 * self.v_nom * self.guidance_period_s

    @property
    def lh0_ft(self) -> float:
        """Step 1's ``Lh_0 = V_max dt_g``: the along-track leg of one guidance period, ft."""
        return self.v_max * self.guidance_period_s


@dataclass(frozen=True)
class Topology:
    """Who leads whom.

    Attributes:
        leader: index of the group leader.
        leaders: int[N], index of each vehicle's leader (-1 for the group leader).
        side: float[N], +1 if the vehicle is on the +Y side of its leader, -1 on the -Y side,
            0 for the group leader.
        target_offset_ft: float[N], each vehicle's desired Y offset from the group leader, ft
            (multiples of the desired spacing).
    """

    leader: int
    leaders: np.ndarray
    side: np.ndarray
    target_offset_ft: np.ndarray
    #: int[N], each vehicle's group (None: one group, every vehicle in group 0).
    group: np.ndarray | None = None
    #: int[G], each group's leader, in group order (None: the one ``leader``).
    roots: np.ndarray | None = None

    @property
    def followers(self) -> np.ndarray:
        """int[F], indices of every vehicle except the group leaders."""
        return np.flatnonzero(self.leaders >= 0)

    @property
    def group_of(self) -> np.ndarray:
        """int[N], each vehicle's group index (all 0 for one group)."""
        if self.group is None:
            return np.zeros(self.leaders.size, dtype=np.int64)
        return self.group

    @property
    def group_roots(self) -> np.ndarray:
        """int[G], the leader of each group."""
        if self.roots is None:
            return np.array([self.leader], dtype=np.int64)
        return self.roots

    @property
    def n_groups(self) -> int:
        return int(self.group_roots.size)


def leader_heading(t: np.ndarray | float, coefficients: np.ndarray) -> np.ndarray:
    """The group leader's heading command ``theta(t) = sum_i C_i t^i``, rad.

    ``coefficients`` are in ascending order (C0, C1, ..., C6), rad / s^i; ``t`` in s.
    """
    return np.polynomial.polynomial.polyval(np.asarray(t, dtype=float), coefficients)


def chain_leaders(n: int, leader: int) -> np.ndarray:
    """The paper's chains: the group leader leads its neighbours, each leads the next outwards.

    Vehicles are indexed in order of increasing Y.  Returns int[N] (-1 for the group leader).
    """
    idx = np.arange(n)
    leaders = np.where(idx < leader, idx + 1, idx - 1)
    leaders[leader] = -1
    return leaders


def build_topology(
    leaders: np.ndarray, y0: np.ndarray, desired_spacing_ft: float
) -> Topology:
    """A :class:`Topology` from each vehicle's leader and the start positions.

    Each follower's side is the sign of its start Y minus its leader's.  ``leaders`` must form a
    tree rooted at the single vehicle whose leader is -1 (checked: ``ValueError`` otherwise).
    """
    leaders = np.asarray(leaders, dtype=np.int64)
    y0 = np.asarray(y0, dtype=float)
    roots = np.flatnonzero(leaders < 0)
    if roots.size != 1:
        raise ValueError(f"exactly one vehicle must have leader -1, found {roots.size}")
    side, offset, _ = _sides_and_offsets(leaders, y0, desired_spacing_ft, _depth_order(leaders))
    return Topology(int(roots[0]), leaders, side, offset)


def build_forest(leaders: np.ndarray, y0: np.ndarray, desired_spacing_ft: float) -> Topology:
    """A :class:`Topology` of several groups: every vehicle with leader -1 leads a tree.

    Groups are numbered in the order of their leaders' indices; each vehicle's target offset
    is measured from its own group leader.  With one root it equals :func:`build_topology`.
    Linear in the number of vehicles.  ``ValueError`` on a cycle or a bad leader index.
    """
    leaders = np.asarray(leaders, dtype=np.int64)
    y0 = np.asarray(y0, dtype=float)
    roots = np.flatnonzero(leaders < 0)
    if roots.size == 0:
        raise ValueError("no vehicle has leader -1 (a group leader)")
    order = _depth_order(leaders, forest=True)
    side, offset, group = _sides_and_offsets(leaders, y0, desired_spacing_ft, order)
    if roots.size == 1:
        return Topology(int(roots[0]), leaders, side, offset)
    return Topology(int(roots[0]), leaders, side, offset, group, roots)


def _sides_and_offsets(leaders, y0, desired_spacing_ft, order):
    """(side float[N], target offset float[N] ft, group int[N]) along a depth order."""
    side = np.zeros(leaders.shape, dtype=float)
    offset = np.zeros(leaders.shape, dtype=float)
    group = np.zeros(leaders.shape, dtype=np.int64)
    group[leaders < 0] = np.arange(int(np.count_nonzero(leaders < 0)))
    lead = leaders.tolist()
    for k in order:
        parent = lead[k]
        if parent < 0:
            continue
        dy = y0[k] - y0[parent]
        if dy == 0.0:
            raise ValueError(f"vehicle {k} starts at the same Y as its leader {parent}")
        side[k] = np.sign(dy)
        offset[k] = offset[parent] + side[k] * desired_spacing_ft
        group[k] = group[parent]
    return side, offset, group


def _depth_order(leaders: np.ndarray, *, forest: bool = False) -> list[int]:
    """Vehicle indices, group leader first, each after its own leader (``ValueError`` on cycles).

    Breadth first: the vehicles one link from the group leader, then two links, ..., each
    level in index order.  Linear in the number of vehicles (a children list per vehicle,
    then one pass per level and one bucketing pass).  With ``forest``, every vehicle with
    leader -1 starts a tree (the group leaders first, in index order).
    """
    n = leaders.size
    lead = [int(v) for v in leaders.tolist()]
    for k, leader in enumerate(lead):
        if not -1 <= leader < n or leader == k:
            raise ValueError(f"vehicle {k}: leader {leader} is not another vehicle")
    if -1 not in lead:
        raise ValueError("no vehicle has leader -1 (the group leader)")
    level = [k for k, leader in enumerate(lead) if leader < 0] if forest else [lead.index(-1)]
    children: list[list[int]] = [[] for _ in range(n)]
    for k, leader in enumerate(lead):
        if leader >= 0:
            children[leader].append(k)
    depth = [-1] * n
    for root in level:
        depth[root] = 0
    levels = 1
    while level:
        level = [c for p in level for c in children[p]]
        for c in level:
            depth[c] = levels
        levels += bool(level)
    if min(depth) < 0:
        raise ValueError("the leaders do not form a tree (a cycle or a detached vehicle)")
    buckets: list[list[int]] = [[] for _ in range(levels)]
    for k in range(n):
        buckets[depth[k]].append(k)
    return [k for bucket in buckets for k in bucket]


# --- centralized mode (eq. 3.1-3.5) -------------------------------------------------------------


def lateral_corrections(y: np.ndarray, topo: Topology) -> np.ndarray:
    """Eq. 3.1-3.2: ``dL_k = SL_k(t_f) - SL_k(t_i)``, each vehicle's Y correction still to make, ft.

    ``SL_k`` is measured from the group leader, so the leader's correction is 0.
    ``y``: float[N], ft.
    """
    y = np.asarray(y, dtype=float)
    return topo.target_offset_ft - (y - y[topo.leader])


def centralized_commands(
    dl: np.ndarray, heading_ref: float, params: FormationParams
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 3.3-3.5: heading and speed of every vehicle in centralized mode.

    ``Lh_k = sqrt(dL_k^2 + Lh_0^2)``, ``V_k = V_max Lh_k / Lh_n`` with ``Lh_n = max_k Lh_k``, and
    ``sin(theta_k) = dL_k / Lh_k``: every vehicle advances ``V_max Lh_0 / Lh_n`` along track and
    the one with farthest to go runs at V_max, so all arrive together.  Headings are offsets from
    the leader's commanded heading ``heading_ref`` (rad); speeds are clipped to [V_min, V_max].

    Returns (heading float[N] rad, speed float[N] ft/s).
    """
    lh = np.hypot(dl, params.lh0_ft)
    speed = np.clip(params.v_max * lh / lh.max(), params.v_min, params.v_max)
    heading = heading_ref + np.arcsin(dl / lh)
    return heading, speed


def should_switch(dl: np.ndarray, params: FormationParams) -> bool:
    """Step 3: switch to decentralized once every ``|dL_k| < 3 V_nom dt_g``."""
    return bool(np.all(np.abs(dl) < params.switch_threshold_ft))


# --- decentralized mode (eq. 3.6-3.7) -----------------------------------------------------------


def mutual_distance(y_follower: np.ndarray, y_leader: np.ndarray, side: np.ndarray) -> np.ndarray:
    """Eq. 3.1a, oriented: ``L_k = side_k (Y_k - Y_leader)``, positive when on its own side, ft."""
    return side * (np.asarray(y_follower, float) - np.asarray(y_leader, float))


def spacing_error(
    y_follower: np.ndarray, y_leader: np.ndarray, side: np.ndarray, desired_spacing_ft: float
) -> np.ndarray:
    """Eq. 3.6: ``dY = Lc - L_k``, ft (positive: too close to the leader)."""
    return desired_spacing_ft - mutual_distance(y_follower, y_leader, side)


def error_ratio(dy_prev: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Eq. 3.7: ``RtY = dY(t-1) / dY(t)``, clipped to :data:`RT_DOMAIN`.

    Where ``dY(t) = 0`` the ratio is its limit: +inf (clipped to 3, "very decreased") if the
    previous error was not zero, :data:`RT_SAME` if both are zero.  Negative values mean the
    error changed sign ("very increased").
    """
    dy_prev = np.asarray(dy_prev, float)
    dy = np.asarray(dy, float)
    zero = dy == 0.0
    ratio = np.divide(dy_prev, dy, out=np.zeros_like(dy), where=~zero)
    limit = np.where(dy_prev == 0.0, RT_SAME, RT_DOMAIN[1])
    return np.clip(np.where(zero, limit, ratio), *RT_DOMAIN)


def fuzzy_inputs(dy: np.ndarray, dy_prev: np.ndarray, params: FormationParams) -> np.ndarray:
    """The heading system's inputs, float[F, 2]: (dY / dy_scale clipped to [-1.2, 1.2], RtY)."""
    dy_n = np.clip(np.asarray(dy, float) / params.dy_scale, *DY_DOMAIN)
    return np.column_stack([dy_n, error_ratio(dy_prev, dy)])


def follower_heading(
    fuzzy_out: np.ndarray, leader_yaw: np.ndarray, side: np.ndarray
) -> np.ndarray:
    """Heading command from the fuzzy output (normalized by pi/2), rad.

    Table 3.1 as printed is right for a follower on the -Y side (a positive output turns it
    towards +Y, towards its leader, when it is too far away); a +Y-side follower mirrors it.
    A NaN output (no rule fired) is taken as a zero offset.
    """
    offset = np.nan_to_num(np.asarray(fuzzy_out, float), nan=0.0) * (np.pi / 2)
    return np.asarray(leader_yaw, float) - side * offset


def along_track_lag(follower_x: np.ndarray, leader_x: np.ndarray) -> np.ndarray:
    """How far each follower is behind its leader along fixed X (the formation's track), ft.

    The paper's formation stands abreast along fixed Y and travels along +X, holding only the
    Y spacing; the X offset (Fig. 4.3's X distance) is what drifts.  It starts at 0.
    """
    return np.asarray(leader_x, float) - np.asarray(follower_x, float)


def trimmed_speed(
    lag_ft: np.ndarray, heading: np.ndarray, leader_yaw: np.ndarray, params: FormationParams
) -> np.ndarray:
    """Extension (not in the paper): follower speed that holds the X offset, ft/s.

    ``V = (V_nom cos(psi_leader) + gain * lag) / cos(psi_follower)`` clipped to
    [V_min, V_max]: the follower's X velocity matches its leader's plus a correction of the
    lag.  The follower's cosine is floored at 0.5 so a sharp lateral manoeuvre does not ask
    for V_max.
    """
    along = params.v_nom * np.cos(leader_yaw) + params.trim_gain_per_s * np.asarray(lag_ft, float)
    return np.clip(along / np.maximum(np.cos(heading), 0.5), params.v_min, params.v_max)


def decentralized_commands(
    follower_pose: np.ndarray,
    leader_pose: np.ndarray,
    side: np.ndarray,
    dy_prev: np.ndarray,
    fuzzy_heading,
    params: FormationParams,
    *,
    spacing_ft: float | np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One guidance step of eq. 3.6-3.7 for F followers, each from its own and its leader's data.

    Args:
        follower_pose, leader_pose: float[F, 3], (X ft, Y ft, yaw rad) from navigation.
        side: float[F], +1/-1 (see :class:`Topology`).
        dy_prev: float[F], each follower's dY at the previous guidance step, ft.
        fuzzy_heading: callable float[F, 2] -> float[F], the Table 3.1 system (normalized out).
        params: the formation settings.
        spacing_ft: the desired spacing, ft: one for all, or float[F] (a re-linked follower's
            is a multiple of the formation's); None: ``params.desired_spacing_ft``.

    Returns (heading float[F] rad, speed float[F] ft/s, dY float[F] ft for the next step).
    """
    spacing = params.desired_spacing_ft if spacing_ft is None else spacing_ft
    dy = spacing_error(follower_pose[:, 1], leader_pose[:, 1], side, spacing)
    out = fuzzy_heading(fuzzy_inputs(dy, dy_prev, params))
    heading = follower_heading(out, leader_pose[:, 2], side)
    if params.trim_enabled:
        lag = along_track_lag(follower_pose[:, 0], leader_pose[:, 0])
        speed = trimmed_speed(lag, heading, leader_pose[:, 2], params)
    else:
        speed = np.full(dy.shape, params.v_nom)
    return heading, speed, dy
