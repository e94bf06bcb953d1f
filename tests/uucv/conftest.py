"""Shared test data of tests/uucv: a realistic synthetic run for the figures and the recording.

Five vehicles side by side along Y, moving along +X at 1.5 ft/s under the paper's polynomial
heading, their lateral spacing converging from 24 to 27 ft, over a random 0-30 ft world.fields
terrain on 500 x 300 ft.  The fixtures return the factories, so tests choose the run's size.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED
from uucv.record.result import RunResult
from world import state as S
from world.fields import Fields, build_field, random_friction_spec, random_terrain_spec

#: The paper's heading polynomial (docs/paper.md#scenario-parameters), rad, t in s: C0..C6.
HEADING_POLY = (0.0, 0.0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, 1.93572e-13)


@functools.cache
def _paper_fields(seed: int = 3) -> Fields:
    """The paper's field: 500 x 300 ft, heights exactly 0-30 ft, friction 0.5-1.5 (built once:
    fitting the height range takes a second; Fields are read-only)."""
    return Fields(terrain=build_field(random_terrain_spec(seed)),
                  friction=build_field(random_friction_spec(seed)))


def _synthetic_result(n_steps: int = 241, *, n_vehicles: int = 5, dt: float = 1.0,
                     t_switch: float = 9.0, fine_per_step: int = 10) -> RunResult:
    """A realistic run: leader in the middle, spacing 24 -> 27 ft (the outer pairs settle
    later), a small along-track drift, attitudes from the seabed normal."""
    t = np.arange(n_steps) * dt
    heading = np.polynomial.polynomial.polyval(t, HEADING_POLY)
    lag = np.concatenate([[0.0], heading[:-1]])  # actual yaw lags the command by one step
    x_leader = 50.0 + np.concatenate([[0.0], np.cumsum(1.5 * dt * np.cos(lag[1:]))])
    y_leader = 150.0 + np.concatenate([[0.0], np.cumsum(1.5 * dt * np.sin(lag[1:]))])
    side = np.arange(n_vehicles) - n_vehicles // 2
    tau = 6.0 + 1.5 * np.abs(side)  # the outer vehicles settle later, s
    wobble = 0.15 * np.sin(t[:, None] / 9.0 + side[None, :])  # ft, a residual weave
    offset = np.cumsum(27.0 - 3.0 * np.exp(-t[:, None] / tau[None, :]) + wobble, axis=1)
    offset -= offset[:, [n_vehicles // 2]]  # lateral offset from the leader, ft
    fields = _paper_fields()
    states = np.zeros((n_steps, n_vehicles, S.WIDTH))
    x = x_leader[:, None] + 0.02 * np.outer(t, side) * (1.0 + 0.3 * np.cos(side))  # X drift
    y = y_leader[:, None] + offset
    normal = fields.terrain.normal(x, y)
    states[:, :, S.X], states[:, :, S.Y] = x, y
    states[:, :, S.Z] = fields.terrain.height(x, y)
    # docs/paper.md#errata-in-section-2: th2 = asin(N_X)
    states[:, :, S.PITCH] = np.arcsin(normal[..., 0])
    states[:, :, S.ROLL] = np.arctan2(-normal[..., 1], normal[..., 2])  # th1 = atan2(-N_Y, N_Z)
    states[:, :, S.YAW] = lag[:, None]
    mode = np.where(t[:, None] < t_switch, MODE_CENTRALIZED, MODE_DECENTRALIZED)
    mode = np.broadcast_to(mode, (n_steps, n_vehicles)).astype(np.int8)
    fine_t = np.arange((n_steps - 1) * fine_per_step + 1) * (dt / fine_per_step)
    fine_cmd = np.polynomial.polynomial.polyval(fine_t, HEADING_POLY)
    fine_yaw = fine_cmd - 0.02 * np.exp(-fine_t / 3.0) + 0.004 * np.sin(fine_t)
    leader = n_vehicles // 2
    leaders = np.where(side < 0, np.arange(n_vehicles) + 1, np.arange(n_vehicles) - 1)
    leaders[leader] = -1
    return RunResult(
        t=t, states=states, heading_cmd=np.broadcast_to(heading[:, None], mode.shape).copy(),
        speed_cmd=np.full(mode.shape, 1.5), mode=mode, leader=leader, leaders=leaders,
        desired_spacing_ft=27.0, fine_t=fine_t, fine_leader_heading_cmd=fine_cmd,
        fine_leader_yaw=fine_yaw, fields=fields,
        events=[{"t": t_switch, "kind": "mode_switch", "from": "centralized",
                 "to": "decentralized"}],
    )



@pytest.fixture(scope="session")
def paper_fields():
    """Factory of the paper's field (cached): ``paper_fields(seed=3) -> Fields``."""
    return _paper_fields


@pytest.fixture(scope="session")
def synthetic_result():
    """Factory of the synthetic run: ``synthetic_result(n_steps=241, ...) -> RunResult``."""
    return _synthetic_result
