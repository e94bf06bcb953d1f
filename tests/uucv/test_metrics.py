"""summary.json metrics on hand-built records whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.formation import MODE_CENTRALIZED, MODE_DECENTRALIZED
from uucv.record import metrics as M
from uucv.record.result import RunResult
from world import state as S


def record(y: np.ndarray, *, x=None, yaw=None, mode=None, events=(), fine_cmd=None,
           fine_yaw=None, t=None) -> RunResult:
    """A RunResult for a 5-vehicle chain led by vehicle 2 from Y positions float[T, 5]."""
    y = np.asarray(y, float)
    n_t, n = y.shape
    states = np.zeros((n_t, n, S.WIDTH))
    states[..., S.X] = 50.0 if x is None else x
    states[..., S.Y] = y
    states[..., S.YAW] = 0.0 if yaw is None else yaw
    t = np.arange(n_t, dtype=float) if t is None else t
    fine_t = np.arange(0.0, t[-1], 0.5)
    return RunResult(
        t=t, states=states, heading_cmd=np.zeros((n_t, n)), speed_cmd=np.full((n_t, n), 1.5),
        mode=np.full((n_t, n), MODE_DECENTRALIZED, np.int8) if mode is None else mode,
        leader=2, leaders=np.array([1, 2, -1, 2, 3]), desired_spacing_ft=27.0,
        fine_t=fine_t, fine_leader_heading_cmd=np.zeros_like(fine_t) if fine_cmd is None
        else fine_cmd(fine_t), fine_leader_yaw=np.zeros_like(fine_t) if fine_yaw is None
        else fine_yaw(fine_t), fields=None, events=list(events))


def abreast(spacing: np.ndarray) -> np.ndarray:
    """Y of 5 vehicles centred on 150 ft with the given spacing per row."""
    return 150.0 + np.asarray(spacing, float)[:, None] * (np.arange(5) - 2)


def test_spacing_errors_are_oriented_per_follower():
    res = record(abreast([24.0, 27.0, 28.0]))
    err = M.spacing_errors(res)
    assert err.shape == (3, 4)
    np.testing.assert_allclose(err, [[-3.0] * 4, [0.0] * 4, [1.0] * 4])
    # A follower that crosses to the wrong side of its leader shows a large negative error.
    y = abreast([27.0, 27.0])
    y[1, 0] = y[1, 1] + 1.0
    assert M.spacing_errors(record(y))[1, 0] == pytest.approx(-28.0)


@pytest.mark.parametrize(
    ("errors", "expected"),
    [([3.0, 0.5, 1.5, 0.2, 0.1], 3.0), ([0.1, 0.2, -0.3], 0.0), ([0.1, 0.2, 2.0], None),
     ([-1.0, 1.0, 1.0], 0.0), ([1.01, 1.0], 1.0)],
)
def test_settling_time(errors, expected):
    e = np.asarray(errors)[:, None]
    assert M.settling_time_s(e, np.arange(len(errors), dtype=float)) == expected


def test_switch_time_from_events_or_modes():
    mode = np.full((4, 5), MODE_CENTRALIZED, np.int8)
    mode[2:] = MODE_DECENTRALIZED
    res = record(abreast([24.0] * 4), mode=mode)
    assert M.switch_time_s(res) == 2.0
    res = record(abreast([24.0] * 4), mode=mode, events=[{"t": 1.5, "kind": "mode_switch"}])
    assert M.switch_time_s(res) == 1.5
    assert M.mode_switches(res) == 1
    never = record(abreast([24.0] * 4), mode=np.zeros((4, 5), np.int8))
    assert M.switch_time_s(never) is None and M.mode_switches(never) == 0
    flip = np.array([[0], [1], [0], [1]], np.int8).repeat(5, axis=1)
    assert M.mode_switches(record(abreast([24.0] * 4), mode=flip)) == 3


def test_leader_heading_rms_skips_the_first_ten_seconds_and_wraps():
    def yaw(t):
        return np.where(t < 10.0, 1.0, 0.01 + 2 * np.pi) + 0.3 * t

    res = record(abreast([27.0] * 31), fine_cmd=lambda t: 0.3 * t, fine_yaw=yaw)
    assert M.leader_heading_rms_deg(res) == pytest.approx(math.degrees(0.01), rel=1e-9)


def test_min_separation_is_three_d():
    y = abreast([27.0, 27.0])
    res = record(y)
    res.states[1, 1, S.Y] = res.states[1, 0, S.Y] + 3.0
    res.states[1, 1, S.Z] = 4.0
    assert M.min_separation_ft(res) == pytest.approx(5.0)


def test_inside_field():
    res = record(abreast([27.0, 27.0]))
    assert M.inside_field(res, (500.0, 300.0))
    assert not M.inside_field(res, (500.0, 200.0))  # the outmost are at Y 204 ft
    res.states[1, 0, S.EDGE] = 1.0
    assert not M.inside_field(res, (500.0, 300.0))
    res = record(abreast([27.0, 27.0]), events=[{"t": 1.0, "kind": "boundary", "vehicle": 0}])
    assert not M.inside_field(res, (500.0, 300.0))


def test_along_track_drift():
    t = np.arange(11, dtype=float)
    x = 50.0 + 1.5 * t[:, None] - np.array([0.1, 0.0, 0.0, 0.0, 0.05])[None, :] * t[:, None]
    res = record(abreast([27.0] * 11), x=x, t=t)
    lag = M.along_track_lag_ft(res)
    np.testing.assert_allclose(lag[:, 0], 0.1 * t)  # vehicle 0 falls behind its leader 1
    np.testing.assert_allclose(lag[:, 3], 0.05 * t)  # vehicle 4 behind its leader 3
    assert M.summarize(res, field_size_ft=(500.0, 300.0))["along_track_drift_max_ft"] == (
        pytest.approx(1.0))


def test_summary_over_the_last_half_and_targets():
    spacing = np.concatenate([np.linspace(24.0, 27.0, 11), np.full(10, 27.0)])
    spacing[-3] = 27.4
    res = record(abreast(spacing))
    s = M.summarize(res, field_size_ft=(500.0, 300.0))
    assert s["spacing_error_max_ft"] == pytest.approx(0.4)
    # Last half: rows with t >= 10, 11 rows, one of them off by 0.4 ft.
    assert s["spacing_error_rms_ft"] == pytest.approx(math.sqrt(0.4**2 / 11))
    assert s["settling_time_s"] == 7.0  # linspace row 7 is 26.1 ft, the first within 1 ft
    assert s["vehicles_inside_field"] is True
    assert s["final_spacing_ft"] == [27.0] * 4
    met = M.targets_met(s | {"switch_time_s": 3.0, "mode_switches": 1})
    assert all(met.values())
    met = M.targets_met(s | {"switch_time_s": 3.0, "mode_switches": 2})
    assert not met["one switch within 20 s"]


def lose(res: RunResult, vehicle: int, t_lost: float, reason: str = "its process exited"
         ) -> RunResult:
    """``res`` with ``vehicle`` lost at ``t_lost`` as a run records it: NaN rows and mode 0
    (centralized) from then on, and its ``vehicle_lost`` event."""
    gone = res.t >= t_lost
    res.states[gone, vehicle] = np.nan
    res.heading_cmd[gone, vehicle] = np.nan
    res.speed_cmd[gone, vehicle] = np.nan
    res.mode[gone, vehicle] = MODE_CENTRALIZED
    res.events.append({"t": t_lost, "kind": "vehicle_lost", "vehicle": vehicle,
                       "reason": reason})
    return res


def switched_at(t_switch: float, n_t: int) -> tuple[np.ndarray, list[dict]]:
    mode = np.full((n_t, 5), MODE_CENTRALIZED, np.int8)
    mode[int(t_switch):] = MODE_DECENTRALIZED
    return mode, [{"t": t_switch, "kind": "mode_switch", "from": "centralized",
                   "to": "decentralized"}]


def test_a_lost_follower_leaves_the_metrics_of_the_survivors_and_their_links():
    # Vehicle 3 (leader 2, followed by 4) is lost at 5 s; 4 then follows 2, 54 ft out,
    # and ends 0.5 ft wide of it.  Every survivor stays inside the field.
    mode, events = switched_at(2.0, 11)
    y = abreast([27.0] * 11)
    y[-1, 4] += 0.5
    res = lose(record(y, mode=mode, events=events), 3, 5.0)
    s = M.summarize(res, field_size_ft=(500.0, 300.0))
    assert s["mode_switches"] == 1  # the lost vehicle's missing rows are no switch back
    assert s["switch_time_s"] == 2.0
    assert s["vehicles_inside_field"] is True
    assert s["lost_vehicles"] == [{"vehicle": 3, "t": 5.0, "reason": "its process exited"}]
    assert s["metrics_over"] == "surviving vehicles"
    assert s["links"] == [[0, 1, 27.0], [1, 2, 27.0], [4, 2, 54.0]]
    assert s["final_spacing_ft"] == [27.0, 27.0, 54.5]
    # Last half: rows 5..10 (6 rows) of 3 links, one error of 0.5 ft.
    assert s["spacing_error_rms_ft"] == pytest.approx(math.sqrt(0.5**2 / 18))
    assert s["spacing_error_max_ft"] == pytest.approx(0.5)
    assert s["settling_time_s"] == 0.0
    assert s["min_separation_ft"] == pytest.approx(27.0)
    assert s["along_track_drift_max_ft"] == 0.0
    assert s["link_spacing_error_rms_ft"] == [0.0, 0.0, pytest.approx(math.sqrt(0.25 / 6))]
    assert s["link_depth"] == [2, 1, 1]
    assert M.targets_met(s | {"settling_time_s": 0.0})["inside the field"]


def test_a_lost_leader_leaves_the_heading_error_of_the_vehicle_promoted():
    # The group leader 2 is lost at 5 s: vehicle 1 (one link, first by index) flies the plan,
    # 3 follows it two spacings out; the leader's yaw is missing for a while (12-14 s).
    def yaw(t):
        return np.where((t >= 12.0) & (t < 14.0), np.nan, 0.01)

    mode, events = switched_at(2.0, 21)
    res = lose(record(abreast([27.0] * 21), mode=mode, events=events, fine_yaw=yaw), 2, 5.0)
    s = M.summarize(res, field_size_ft=(500.0, 300.0))
    assert s["leader_heading_rms_deg"] == pytest.approx(math.degrees(0.01))
    assert s["links"] == [[0, 1, 27.0], [3, 1, 54.0], [4, 3, 27.0]]
    assert s["spacing_error_rms_ft"] == 0.0 and s["settling_time_s"] == 0.0
    assert s["mode_switches"] == 1 and s["vehicles_inside_field"] is True
    assert [e["vehicle"] for e in s["lost_vehicles"]] == [2]


def test_a_run_without_a_loss_has_no_loss_keys():
    s = M.summarize(record(abreast([27.0] * 5)), field_size_ft=(500.0, 300.0))
    assert not {"lost_vehicles", "metrics_over", "links"} & s.keys()
