"""The central command control board's step (paper section 3, Steps 1-3): pure.

At every guidance instant the board reads the navigation data (X, Y, yaw) of the vehicles
still in the formation and, in centralized mode, computes every vehicle's lateral correction
(eq. 3.1-3.2) and its heading and speed (eq. 3.3-3.5); once every correction is small enough
(Step 3) it switches the whole formation to decentralized mode for good, and from then on its
command only says so: each follower steers itself (:mod:`agents.vehicle_step`).

The board also tells each follower its spacing error dY at the instant (eq. 3.6), which the
follower keeps as dY(t-1) for its first decentralized step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from agents import formation as F
from agents.guidance import MODE_CENTRALIZED, MODE_DECENTRALIZED, Links, Plan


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
