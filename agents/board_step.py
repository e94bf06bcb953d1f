"""The central command control board's step (paper section 3, Steps 1-3): pure.

At every guidance instant the board reads the navigation data (X, Y, yaw) of the vehicles
still in the formation and, in centralized mode, computes every vehicle's lateral correction
(eq. 3.1-3.2) and its heading and speed (eq. 3.3-3.5); once every correction is small enough
(Step 3) it switches the whole formation to decentralized mode for good, and from then on its
command only says so: each follower steers itself (:mod:`agents.vehicle_step`).

The board also tells each follower its spacing error dY at the instant (eq. 3.6), which the
follower keeps as dY(t-1) for its first decentralized step.

A multi-group mission (a forest of leader-follower groups) runs the same steps for every
group on its own: each group's corrections are measured from its own leader, its speeds
normalized by its own farthest vehicle, and it switches to decentralized mode when its own
corrections are small (``BoardCommand.modes``, one mode per group).  A group's numbers have
the bits of its mission alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from agents import formation as F
from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED
from agents.guidance import Links, Plan


@dataclass(frozen=True)
class BoardCommand:
    """The board's command at one guidance instant, for every vehicle of the mission.

    Attributes:
        mode: :data:`MODE_CENTRALIZED` or :data:`MODE_DECENTRALIZED` (the whole formation).
        heading: float[N], commanded heading, rad (centralized mode; 0 otherwise).
        speed: float[N], commanded speed, ft/s (centralized mode; 0 otherwise).
        dy: float[N], each follower's spacing error dY at the instant, ft (centralized mode;
            0 for the group leader, lost vehicles and in decentralized mode).
    """

    mode: int
    heading: np.ndarray
    speed: np.ndarray
    dy: np.ndarray
    #: int8[G], each group's mode (multi-group missions; None: ``mode`` for every vehicle).
    modes: np.ndarray | None = None

    def vehicle_modes(self, groups: np.ndarray) -> np.ndarray:
        """int[M], the mode of vehicles in groups ``groups`` (int[M])."""
        if self.modes is None:
            return np.full(np.shape(groups), self.mode, dtype=np.int64)
        return self.modes[groups].astype(np.int64)


def decentralized_command(n: int) -> BoardCommand:
    """The board's command once the formation is decentralized (nothing but the mode)."""
    zeros = np.zeros(n)
    return BoardCommand(MODE_DECENTRALIZED, zeros, zeros.copy(), zeros.copy())


def board_step(mode: int, nav: np.ndarray, links: Links, k: int, plan: Plan) -> BoardCommand:
    """The board's command at guidance step ``k`` from the vehicles' navigation data.

    Args:
        mode: the formation's mode before this instant.
        nav: float[N, 3], (X ft, Y ft, yaw rad) of every vehicle (rows of lost vehicles are
            not read).
        links: the links in force (:func:`agents.guidance.relink`).
        k: the control step index of the guidance instant.
        plan: the formation's plan.
    """
    if np.ndim(mode) > 0 or plan.n_groups > 1:
        return board_step_groups(mode, nav, links, k, plan)
    n = nav.shape[0]
    if mode == MODE_DECENTRALIZED:
        return decentralized_command(n)
    alive = np.flatnonzero(links.alive)
    y = nav[:, 1]
    offset = plan.topology.target_offset_ft - plan.topology.target_offset_ft[links.root]
    dl = offset[alive] - (y[alive] - y[links.root])  # eq. 3.1-3.2, the vehicles alive
    if F.should_switch(dl, plan.params):
        return decentralized_command(n)
    heading_alive, speed_alive = F.centralized_commands(dl, plan.leader_command(k), plan.params)
    heading, speed, dy = np.zeros(n), np.zeros(n), np.zeros(n)
    heading[alive], speed[alive] = heading_alive, speed_alive
    f = links.followers
    dy[f] = F.spacing_error(y[f], y[links.leaders[f]], links.side[f], links.spacing_ft[f])
    return BoardCommand(MODE_CENTRALIZED, heading, speed, dy)


def initial_modes(plan: Plan) -> int | np.ndarray:
    """The board's mode before the first instant: one int, or int8[G] for several groups."""
    if plan.n_groups == 1:
        return MODE_CENTRALIZED
    return np.full(plan.n_groups, MODE_CENTRALIZED, dtype=np.int8)


def board_step_groups(modes, nav: np.ndarray, links: Links, k: int, plan: Plan) -> BoardCommand:
    """:func:`board_step` for every group at once; ``modes``: int8[G] (or one int for all).

    Returns the command with ``modes`` (each group's mode after this instant) and ``mode``
    decentralized once every group is.
    """
    n_groups = plan.n_groups
    modes = np.broadcast_to(np.asarray(modes, dtype=np.int8), (n_groups,)).copy()
    topo = plan.topology
    group = topo.group_of
    roots = links.all_roots
    y = nav[:, 1]
    central = np.flatnonzero(links.alive & (modes[group] == MODE_CENTRALIZED))
    g = group[central]
    root = roots[g]
    offset = topo.target_offset_ft[central] - topo.target_offset_ft[root]
    dl = offset - (y[central] - y[root])  # eq. 3.1-3.2, per group
    far = ~(np.abs(dl) < plan.params.switch_threshold_ft)
    still = np.bincount(g, weights=far, minlength=n_groups) > 0
    switching = np.zeros(n_groups, dtype=bool)
    switching[g] = ~still[g]
    modes[switching] = MODE_DECENTRALIZED
    n = nav.shape[0]
    heading, speed, dy = np.zeros(n), np.zeros(n), np.zeros(n)
    keep = still[g]
    if keep.any():
        rows, gk = central[keep], g[keep]
        h, v = _group_commands(dl[keep], gk, plan.group_commands(k), n_groups, plan.params)
        heading[rows], speed[rows] = h, v
        f = links.followers
        f = f[modes[group[f]] == MODE_CENTRALIZED]
        dy[f] = F.spacing_error(y[f], y[links.leaders[f]], links.side[f], links.spacing_ft[f])
    overall = MODE_DECENTRALIZED if np.all(modes == MODE_DECENTRALIZED) else MODE_CENTRALIZED
    return BoardCommand(overall, heading, speed, dy, modes)


def _group_commands(dl, g, heading_ref, n_groups, params: F.FormationParams):
    """Eq. 3.3-3.5 per group (as ``formation.centralized_commands``, Lh_n per group)."""
    lh = np.hypot(dl, params.lh0_ft)
    lh_n = np.full(n_groups, -np.inf)
    np.maximum.at(lh_n, g, lh)
    speed = np.clip(params.v_max * lh / lh_n[g], params.v_min, params.v_max)
    heading = heading_ref[g] + np.arcsin(dl / lh)
    return heading, speed
