"""What every participant of a formation knows in common: the plan and who follows whom.

Pure data and functions shared by the central board (:mod:`agents.board_step`) and each
vehicle's own step (:mod:`agents.vehicle_step`):

* :class:`Plan`: the mission's formation settings, the group leader's heading polynomial and
  the control step, i.e. everything a vehicle needs to take over as group leader;
* :class:`Links`: the formation's leader-follower links after vehicles were lost.  With every
  vehicle alive they are the mission's topology; a lost vehicle's followers re-link to the
  nearest vehicle still alive up the chain (the desired spacing scaled by the number of links
  skipped), and a lost group leader hands the plan to its nearest follower (:func:`relink`).

Units: ft, s, rad.  Arrays have a leading vehicle axis ``N`` (all vehicles of the mission).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from agents import formation as F


@dataclass(frozen=True)
class Plan:
    """The formation's plan, known to the board and to every vehicle.

    Attributes:
        params: formation settings (spacing, speeds, guidance period).
        heading_coefficients: the group leader's heading polynomial C0..Cn, rad / s^i.
        dt: the control step, s.
        steps_per_guidance: control steps per guidance period.
        steps_per_output: control steps per recorded row.
        n_steps: control steps of the whole run.
        topology: the mission's leader-follower topology (at the start positions; a forest
            of ``G`` groups for a multi-group mission).
        group_coefficients: each group's heading polynomial (empty: every group follows
            ``heading_coefficients``); group g follows ``group_coefficients[g]``.
        vehicle_size_ft: the vehicles' hull (length, width, height), ft: two centres closer
            than the width collide, and the rerun recording draws its boxes.
    """

    params: F.FormationParams
    heading_coefficients: tuple[float, ...]
    dt: float
    steps_per_guidance: int
    steps_per_output: int
    n_steps: int
    topology: F.Topology
    group_coefficients: tuple[tuple[float, ...], ...] = ()
    vehicle_size_ft: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @classmethod
    def from_mission(cls, mission) -> Plan:
        """The plan of a ``uucv.mission.Mission``."""
        return cls(mission.formation.params, tuple(mission.heading_coefficients), mission.dt_s,
                   mission.steps_per_guidance, mission.steps_per_output, mission.n_steps,
                   mission.topology(), tuple(mission.group_plans()),
                   (float(mission.vehicle.length_ft), float(mission.vehicle.width_ft),
                    float(mission.vehicle.height_ft)))

    @property
    def vehicle_width_ft(self) -> float:
        return self.vehicle_size_ft[1]

    @property
    def n_vehicles(self) -> int:
        return int(self.topology.leaders.size)

    @property
    def n_groups(self) -> int:
        return self.topology.n_groups

    def leader_command(self, k: int) -> float:
        """The (first) group leader's heading command at control step ``k``, rad."""
        coefficients = self.group_coefficients[0] if self.group_coefficients else (
            self.heading_coefficients)
        return float(F.leader_heading(k * self.dt, coefficients))

    def group_commands(self, k: int) -> np.ndarray:
        """float[G], each group leader's heading command at control step ``k``, rad.

        Each distinct polynomial is evaluated once, as :meth:`leader_command` does, so a
        group's command has the same bits as the group's mission alone.
        """
        if not self.group_coefficients:
            return np.full(self.n_groups, self.leader_command(k))
        distinct, which = self._distinct_plans
        t = k * self.dt
        return np.array([float(F.leader_heading(t, c)) for c in distinct])[which]

    @functools.cached_property
    def _distinct_plans(self) -> tuple[tuple[tuple[float, ...], ...], np.ndarray]:
        """(the distinct group polynomials, int[G] which one each group follows)."""
        distinct = tuple(dict.fromkeys(self.group_coefficients))
        index = {c: i for i, c in enumerate(distinct)}
        return distinct, np.array([index[c] for c in self.group_coefficients], dtype=np.intp)

    def root_commands(self, roots: np.ndarray, k: int) -> np.ndarray:
        """float[len(roots)], the heading command of each vehicle following a plan, rad
        (a promoted vehicle follows its own group's plan)."""
        roots = np.asarray(roots, dtype=np.int64)
        if self.n_groups == 1:
            return np.full(roots.size, self.leader_command(k))
        return self.group_commands(k)[self.topology.group_of[roots]]

    def root_commands_over(self, roots: np.ndarray, k0: int, n_steps: int) -> np.ndarray:
        """float[n_steps, len(roots)], :meth:`root_commands` at the control steps ``k0`` to
        ``k0 + n_steps - 1``: each polynomial evaluated once over the steps' times, with the
        same bits as step by step (elementwise IEEE arithmetic; ``k * dt`` as a Python float)."""
        roots = np.asarray(roots, dtype=np.int64)
        t = np.arange(k0, k0 + n_steps, dtype=np.int64) * self.dt
        if self.n_groups == 1 or not self.group_coefficients:
            coefficients = self.group_coefficients[0] if self.group_coefficients else (
                self.heading_coefficients)
            heading = np.asarray(F.leader_heading(t, coefficients), dtype=float)
            return np.repeat(heading[:, None], roots.size, axis=1)
        distinct, which = self._distinct_plans
        by_plan = np.stack([np.asarray(F.leader_heading(t, c), dtype=float) for c in distinct],
                           axis=1).reshape(n_steps, len(distinct))
        return by_plan[:, which[self.topology.group_of[roots]]]

    def is_guidance_step(self, k: int) -> bool:
        return k % self.steps_per_guidance == 0


@dataclass(frozen=True)
class Links:
    """The leader-follower links in force.

    Attributes:
        root: the (first) group leader (the vehicle that follows the plan).
        leaders: int[N], each vehicle's leader; -1 for the roots and for lost vehicles.
        side: float[N], +1 on the +Y side of its leader, -1 on the -Y side, 0 for no leader.
        spacing_ft: float[N], the desired Y spacing from its leader, ft (0 for no leader).
        alive: bool[N], vehicles still in the formation.
        roots: int[G], every group's vehicle that follows the plan (None: ``[root]``).
    """

    root: int
    leaders: np.ndarray
    side: np.ndarray
    spacing_ft: np.ndarray
    alive: np.ndarray
    roots: np.ndarray | None = None

    @property
    def all_roots(self) -> np.ndarray:
        """int[G], the vehicle following each group's plan."""
        return np.array([self.root], dtype=np.int64) if self.roots is None else self.roots

    @property
    def followers(self) -> np.ndarray:
        """int[F], the alive vehicles that follow a leader."""
        return np.flatnonzero(self.leaders >= 0)


def _depths(leaders: np.ndarray) -> np.ndarray:
    """int[N], number of links from each vehicle up to the group leader (linear time)."""
    n = leaders.size
    depth = np.full(n, -1, dtype=np.int64)
    for start in range(n):
        path = []
        k = start
        while k >= 0 and depth[k] < 0:
            path.append(k)
            k = int(leaders[k])
        base = -1 if k < 0 else int(depth[k])
        for offset, v in enumerate(reversed(path), start=1):
            depth[v] = base + offset
    return depth


def promoted_roots(topo: F.Topology, alive: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """int[G], the vehicle following each group's plan: the group leader while it is alive,
    else the alive vehicle of the group nearest to it (fewest links, then smallest |offset|,
    then index); the (lost) group leader when none of the group is alive.  ``depth``:
    :func:`_depths` of the topology.  Linear in the number of vehicles."""
    roots = topo.group_roots.astype(np.int64, copy=True)
    lost = np.flatnonzero(~alive[roots])
    if lost.size == 0:
        return roots
    group = topo.group_of
    candidates = np.flatnonzero(alive & np.isin(group, lost))
    if candidates.size == 0:
        return roots
    # Sort the candidates by (group, depth, |offset|, index); each group's first one wins.
    order = np.lexsort((candidates, np.abs(topo.target_offset_ft[candidates]),
                        depth[candidates], group[candidates]))
    ranked = candidates[order]
    first = np.ones(ranked.size, dtype=bool)
    first[1:] = group[ranked[1:]] != group[ranked[:-1]]
    winners = ranked[first]
    roots[group[winners]] = winners
    return roots


def relink(topo: F.Topology, alive: np.ndarray, desired_spacing_ft: float) -> Links:
    """The links in force when only the ``alive`` vehicles (bool[N]) remain.

    Each alive follower follows its nearest alive ancestor, or its group's promoted root when
    none is left (:func:`promoted_roots`: every group re-links on its own); its side is where
    it stands relative to that leader in the mission's formation and its desired spacing is
    ``desired_spacing_ft`` times the links between them.  With every vehicle alive the result
    is the mission's topology exactly (same side values, spacing ``1 * desired``).

    Linear in the number of vehicles: one pass in depth order finds every vehicle's nearest
    alive ancestor, and the links to a promoted root are counted by one walk of its group's
    tree from it.
    """
    alive = np.asarray(alive, dtype=bool)
    parent = topo.leaders.astype(np.int64)
    depth = _depths(parent)
    roots = promoted_roots(topo, alive, depth)
    n = alive.size
    nearest = _nearest_alive_ancestors(parent, alive)
    is_root = np.zeros(n, dtype=bool)
    is_root[roots] = True
    followers = np.flatnonzero(alive & ~is_root)
    lead = nearest[followers]
    orphans = lead < 0  # every ancestor lost: follow the group's promoted root
    lead[orphans] = roots[topo.group_of[followers[orphans]]]
    hops = depth[followers] - depth[lead]
    if orphans.any():
        hops[orphans] = _tree_distances(parent, roots, followers[orphans], topo.group_of)
    own = lead == parent[followers]
    offset = topo.target_offset_ft
    leaders = np.full(n, -1, dtype=np.int64)
    side = np.zeros(n)
    spacing = np.zeros(n)
    leaders[followers] = lead
    side[followers] = np.where(own, topo.side[followers],
                               np.sign(offset[followers] - offset[lead]))
    spacing[followers] = desired_spacing_ft * np.where(own, 1, hops)
    return Links(int(roots[0]), leaders, side, spacing, alive,
                 None if topo.roots is None else roots)


def _nearest_alive_ancestors(parent: np.ndarray, alive: np.ndarray) -> np.ndarray:
    """int[N], each vehicle's nearest alive vehicle strictly up its chain (-1: none), in one
    pass over a depth order (each vehicle after its leader)."""
    n = parent.size
    up = [-1] * n  # nearest alive at or above each vehicle
    near = [-1] * n
    lead = parent.tolist()
    flags = alive.tolist()
    for k in F._depth_order(parent, forest=True):
        p = lead[k]
        above = -1 if p < 0 else up[p]
        near[k] = above
        up[k] = k if flags[k] else above
    return np.array(near, dtype=np.int64)


def _tree_distances(parent: np.ndarray, roots: np.ndarray, targets: np.ndarray,
                    group: np.ndarray) -> np.ndarray:
    """int[len(targets)], the links between each target and its group's root (``roots``)
    in the mission's tree: one breadth-first walk from each root needed (linear)."""
    children: dict[int, list[int]] = {}
    lead = parent.tolist()
    for k, p in enumerate(lead):
        if p >= 0:
            children.setdefault(p, []).append(k)
    out = np.empty(targets.size, dtype=np.int64)
    wanted = group[targets]
    for g in np.unique(wanted):
        start = int(roots[g])
        dist = {start: 0}
        frontier = [start]
        while frontier:
            nxt = []
            for v in frontier:
                for w in [*children.get(v, ()), lead[v]]:
                    if w >= 0 and w not in dist:
                        dist[w] = dist[v] + 1
                        nxt.append(w)
            frontier = nxt
        rows = np.flatnonzero(wanted == g)
        out[rows] = [dist[int(t)] for t in targets[rows]]
    return out


def mission_links(topo: F.Topology, desired_spacing_ft: float) -> Links:
    """The links with every vehicle alive (the mission's own topology), in linear time.

    Equal to ``relink`` with every vehicle alive (each follower follows its own leader, on
    its own side, at the desired spacing); for several groups, every group's leader is a root.
    """
    leaders = topo.leaders.astype(np.int64, copy=True)
    follows = leaders >= 0
    side = np.where(follows, topo.side, 0.0)
    spacing = np.where(follows, desired_spacing_ft, 0.0)
    alive = np.ones(leaders.size, dtype=bool)
    roots = None if topo.roots is None else topo.roots.copy()
    return Links(int(topo.leader), leaders, side, spacing, alive, roots)


def vehicles_to_watch(leaders: np.ndarray, group_leader, ids) -> np.ndarray:
    """Sorted ids of the vehicles whose states ``ids`` may have to follow, hosted elsewhere.

    Each vehicle may follow any vehicle up its chain (after losses) or, once its group
    leader is lost, the group leader's promoted direct follower.  ``group_leader``: the
    group leader (one id) or the leaders of the groups of ``ids`` (int[G]).  Linear in the
    mission's size: a chain is walked up only until it meets a vehicle already seen.
    """
    leaders = np.asarray(leaders)
    mine = set(int(i) for i in ids)
    seen: set[int] = set()
    for v in mine:
        k = int(leaders[v])
        while k >= 0 and k not in seen:
            seen.add(k)
            k = int(leaders[k])
    roots = np.atleast_1d(np.asarray(group_leader, dtype=np.int64))
    seen.update(int(v) for v in roots)
    seen.update(int(v) for v in np.flatnonzero(np.isin(leaders, roots)))
    return np.array(sorted(seen - mine), dtype=np.int64)


#: Groups of up to this many vehicles are watched whole (any of them may be promoted).
WHOLE_GROUP_WATCH = 16


def small_group_members(group_of: np.ndarray, ids) -> np.ndarray:
    """Sorted ids of every vehicle in the groups of ``ids`` that have at most
    :data:`WHOLE_GROUP_WATCH` vehicles, ``ids`` excluded: after several losses near a group
    leader its plan may pass to any of them (a swarm's 5-vehicle groups cost 4 keys each)."""
    group_of = np.asarray(group_of)
    sizes = np.bincount(group_of)
    mine = np.unique(group_of[np.asarray(ids, dtype=np.int64)])
    small = mine[sizes[mine] <= WHOLE_GROUP_WATCH]
    members = np.flatnonzero(np.isin(group_of, small))
    return np.setdiff1d(members, ids)


def links_for(plan, alive: np.ndarray, cache: dict):
    """The links in force for the alive flags ``alive`` (bool[N]), computed once per pattern:
    :func:`agents.guidance.mission_links` while every vehicle is alive, else
    :func:`agents.guidance.relink` (the same links; the former is the cheap one)."""
    from agents.guidance import mission_links, relink

    key = np.asarray(alive, dtype=bool).tobytes()
    if key not in cache:
        spacing = plan.params.desired_spacing_ft
        cache[key] = (mission_links(plan.topology, spacing) if np.all(alive)
                      else relink(plan.topology, alive, spacing))
    return cache[key]
