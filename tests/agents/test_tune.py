"""The SQP design tool: goal attainment on problems solved by hand, the design model's pieces,
per-point reporting, determinism, and `uucv tune --quick` end to end."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from agents import design_model as dm
from agents import tune as T
from agents.controller import ControllerConfig, PlantModel
from agents.gains import N_GAINS
from agents.refine import fixed_equivalent
from agents.scenarios import Scenario, commands
from agents.tune_spec import DEFAULT_SPEC, TuneSpec
from uucv.cli import main
from uucv_common.errors import UucvError


class _Toy:
    """J(y) = ((y0 - 1)^2 + y1^2, (y0 + 1)^2 + y1^2) with its exact Jacobian."""

    def values_and_jacobian(self, y):
        j = np.array([(y[0] - 1) ** 2 + y[1] ** 2, (y[0] + 1) ** 2 + y[1] ** 2])
        dj = np.array([[2 * (y[0] - 1), 2 * y[1]], [2 * (y[0] + 1), 2 * y[1]]])
        return j, dj


def test_goal_attainment_finds_the_balanced_point():
    # min gamma s.t. J_i <= 0 + 1 * gamma: the optimum balances both, y = (0, 0), gamma = 1
    res = T.goal_attainment(_Toy(), np.array([0.7, 0.3]), np.zeros(2), np.ones(2),
                            y_bounds=[(-2, 2), (-2, 2)])
    assert res.success
    assert res.x[:2] == pytest.approx([0.0, 0.0], abs=1e-5)
    assert res.x[2] == pytest.approx(1.0, abs=1e-6)


def test_goal_attainment_weights_move_the_trade_off():
    # weights (1, 3): (y-1)^2 = g, (y+1)^2 = 3 g -> y = 2 - sqrt(3), gamma = (1 - y)^2
    res = T.goal_attainment(_Toy(), np.array([0.0, 0.0]), np.zeros(2), np.array([1.0, 3.0]),
                            y_bounds=[(-2, 2), (-2, 2)])
    y = 2.0 - np.sqrt(3.0)
    assert res.x[0] == pytest.approx(y, abs=1e-5)
    assert res.x[2] == pytest.approx((1.0 - y) ** 2, abs=1e-5)


def test_hard_limits_are_respected():
    # J_0 <= 0.25 forces y0 >= 0.5
    res = T.goal_attainment(_Toy(), np.array([0.0, 0.0]), np.zeros(2), np.ones(2),
                            y_bounds=[(-2, 2), (-2, 2)], limits=(np.array([0]), np.array([0.25])))
    assert res.x[0] == pytest.approx(0.5, abs=1e-5)


def test_start_gains_place_the_poles():
    p = PlantModel()
    k = T.start_gains(p, (4.0, 3.0))
    # heading: Iz s^3 + Kd s^2 + Kp s + Ki = Iz (s + 4)^3; speed: m s^2 + Kp s + Ki = m (s + 3)^2
    assert np.allclose(np.roots([p.inertia, k[2], k[0], k[1]]), -4.0, atol=1e-4)
    assert np.allclose(np.roots([p.mass, k[3], k[4]]), -3.0, atol=1e-6)
    assert k[6:].tolist() == [1.0, 1.0]


def test_continuation_order_marches_outwards_from_nominal():
    grid = (0.5, 0.75, 1.0, 1.25, 1.5)
    assert T.continuation_order(grid) == [2, 3, 4, 1, 0]


def test_fixed_equivalent_deltas_reproduce_the_fixed_compensation():
    fixed = np.array([1, 2, 3, 4, 5, 6, 0.8, 0.9])
    for s in (0.5, 1.25):
        d = fixed_equivalent(fixed, s)
        assert np.all(d[:6] == 0)
        assert (fixed[6:] + d[6:]) * s == pytest.approx(fixed[6:] * 1.0)


def test_smooth_max_bounds_the_maximum():
    x = np.array([[-0.2, 0.03, 0.05, 0.01], [-1.0, -2.0, -0.5, -0.1]])
    m = dm.smooth_max(x, 0.002)
    assert np.all(m >= np.maximum(x.max(axis=1), 0.0))
    assert np.all(m <= np.maximum(x.max(axis=1), 0.0) + 0.002 * np.log(5) + 1e-15)


def test_design_model_objectives_respond_to_friction_as_expected():
    spec = TuneSpec()
    # no integral separation, no approach hold: the overshoot below is the integrator's windup
    # in the turn
    cfg = ControllerConfig(fixed_gains=T.start_gains(spec.plant, (4.0, 3.0)), plant=spec.plant,
                           adaptive=False, friction_compensation=False,
                           integral_band_heading=np.inf, integral_band_speed=np.inf,
                           integral_approach_rate=0.0)
    j = dm.evaluate(np.tile(cfg.fixed_gains, (2, 1)), np.array([0.5, 1.5]), spec.scenarios,
                    spec.test, cfg, smooth=False)
    names = spec.objective_names
    assert names[:4] == ("heading+30@1.0:iae_heading", "heading+30@1.0:overshoot_heading",
                         "speed0-1.5:iae_speed", "speed0-1.5:overshoot_speed")
    # without compensation, more turning friction damps the heading step (less overshoot) and
    # more rolling resistance slows the speed step from rest (more IAE)
    assert j[1, 1] < j[0, 1]
    assert j[1, 2] > j[0, 2]
    assert np.all(np.isfinite(j)) and np.all(j >= 0)


def test_a_failed_point_is_reported_not_hidden():
    spec = TuneSpec(maxiter=1, n_starts=1)
    fixed = T.start_gains(spec.plant, spec.start_bandwidth)
    goals = dm.evaluate(fixed, 1.0, spec.scenarios, spec.test,
                        ControllerConfig(fixed_gains=fixed, plant=spec.plant))[0]
    _, rep = T.design_point(spec, fixed, 1.5, goals, np.zeros(N_GAINS),
                            np.random.default_rng(0))
    assert not rep.success and rep.status == 9 and "Iteration limit" in rep.message
    assert rep.used in ("last_iterate", "fallback_zero")


def test_design_is_deterministic_for_a_seed():
    spec = TuneSpec(maxiter=8, n_starts=2, seed=3)
    fixed = T.start_gains(spec.plant, spec.start_bandwidth)
    goals = dm.evaluate(fixed, 1.0, spec.scenarios, spec.test,
                        ControllerConfig(fixed_gains=fixed, plant=spec.plant))[0]
    runs = [T.design_point(spec, fixed, 0.6, goals, np.zeros(N_GAINS),
                           np.random.default_rng(spec.seed))[0] for _ in range(2)]
    assert np.array_equal(runs[0], runs[1])


def test_uucv_tune_quick_writes_loadable_files(tmp_path, capsys):
    """The quick mode end to end (coarse grid; also the determinism of the written files is
    implied by the absence of dates: the text depends only on the computation)."""
    assert main(["tune", "--quick", "--out-dir", str(tmp_path), "--accept-unconverged"]) == 0
    out, err = capsys.readouterr()
    assert "[fixed 2/2]" in err and "[schedule 3/3]" in err  # progress on stderr
    assert "fixed PID at friction 1.0: status" in out  # the optimizer's report on stdout
    assert "compensation schedule" in out and "chosen: heading" in out
    gains = tmp_path / "gains/paper.yaml"
    text = gains.read_text()
    assert "command: uucv tune --quick --seed 0" in text
    assert not re.search(r"\d{4}-\d{2}-\d{2}|\d\d:\d\d:\d\d", text)  # no dates: deterministic
    cfg = ControllerConfig.from_files(gains)
    assert cfg.adaptive and cfg.fixed_gains.shape == (N_GAINS,)
    deltas = cfg.annfl(np.array([0.5, 1.0, 1.5]))
    assert deltas.shape == (3, N_GAINS) and np.all(np.isfinite(deltas))
    assert np.all(deltas[1] == 0.0)  # at nominal friction the adaptive controller is the fixed
    assert "scenarios:" in text and "follower" in text  # the family is recorded
    for name in ("status", "message", "width_heading", "width_speed", "ramp", "no_worse",
                 "worst_case"):
        assert f"{name}:" in text  # the optimizer's and the width selection's records
    assert text.count("no_worse:") == 2 * 2  # every candidate: off or no dead zone per loop
    # the fixed PID's integrators are fast enough to settle (the spec's settle rates)
    k = cfg.fixed_gains
    assert k[1] / k[0] >= 0.2 * (1 - 1e-9) and k[4] / k[3] >= 0.4 * (1 - 1e-9)


def test_uucv_tune_rejects_a_negative_seed(capsys):
    assert main(["tune", "--quick", "--seed", "-1"]) == 2
    assert "--seed" in capsys.readouterr().err


# --- the tuning spec file and its scenarios ---------------------------------------------------

def test_the_committed_spec_states_the_design_family():
    spec = TuneSpec.from_file()
    names = [s.name for s in spec.scenarios]
    assert {"heading-30@1.0", "speed1.5-0.5", "leader", "follower"} <= set(names)
    assert 1.0 in spec.grid and spec.verify_slopes_deg == (0.0, 18.0, 36.0)
    quick = TuneSpec.from_file(quick=True, seed=4)
    assert quick.grid == (0.5, 1.0, 1.5) and quick.seed == 4 and len(quick.scenarios) == 4


@pytest.mark.parametrize("edit, field", [
    (lambda t: t.replace("format: uucv-tune-spec/1", "format: x"), "format"),
    (lambda t: t.replace("heading_step_deg: 30,", "heading_step_deg: thirty,", 1),
     "scenarios[0].heading_step_deg"),
    (lambda t: t.replace("kind: leader", "kind: wanderer"), "scenarios[8].kind"),
    (lambda t: t.replace("[heading+30@1.0, speed0-1.5", "[nope, speed0-1.5"),
     "quick.scenarios[0]"),
    (lambda t: t.replace("grid: [0.5, 0.625, 0.75, 0.875, 1.0,", "grid: [0.5, 0.625,"), "grid"),
    (lambda t: t.replace("verify_slopes_deg: [0.0, 18.0", "verify_slope: [0.0, 18.0"),
     "verify_slope"),
])
def test_bad_spec_files_name_the_file_and_field(tmp_path, edit, field, capsys):
    bad = tmp_path / "spec.yaml"
    bad.write_text(edit(DEFAULT_SPEC.read_text()))
    with pytest.raises(UucvError) as err:
        TuneSpec.from_file(bad, quick=True)
    message = str(err.value)
    assert "\n" not in message and "spec.yaml" in message and field in message
    assert main(["tune", "--quick", "--spec", str(bad), "--out-dir", str(tmp_path)]) == 2
    assert field in capsys.readouterr().err


def test_scenario_commands():
    t = np.arange(0.0, 9.0, 0.5)
    step = Scenario("s", heading_step=0.5, speed_from=1.0, speed_to=2.0)
    psi, u = commands(step, t, 3.0)
    assert psi.tolist() == [0.0] * 6 + [0.5] * 12 and u.tolist() == [1.0] * 6 + [2.0] * 12
    ramp = Scenario("r", heading_step=0.5, speed_from=0.0, speed_to=1.0, ramp=2.0)
    psi, u = commands(ramp, np.array([2.0, 3.0, 4.0, 5.0, 6.0]), 3.0)
    assert psi.tolist() == [0.0, 0.0, 0.25, 0.5, 0.5] and u.tolist() == [0.0, 0.0, 0.5, 1.0, 1.0]
    follower = Scenario("f", kind="follower", heading_step=0.3, speed_from=1.0, speed_to=2.0,
                        seed=5)
    psi, u = commands(follower, t, 3.0)
    assert np.all(np.abs(psi) <= 0.3) and np.all((u >= 1.0) & (u <= 2.0))
    assert np.array_equal(commands(follower, t, 3.0)[0], psi)  # deterministic for its seed
    assert len(set(psi[6:].tolist())) == 6  # a new command every 1 s guidance period
    leader = Scenario("l", kind="leader", speed_from=1.5, t0=20.0)
    psi, u = commands(leader, t, 3.0)
    assert psi[0] == 0.0 and np.all(u == 1.5) and psi[-1] != 0.0


# --- the compensation schedule ---------------------------------------------------------------

def test_schedule_is_exactly_fixed_in_its_dead_zone_and_the_estimate_beyond_the_ramp():
    from agents.schedule import compensated_multiplier, ramp_in, schedule_deltas

    mu = np.array([0.5, 0.8, 0.85, 0.9, 1.0, 1.1, 1.149, 1.2, 1.5])
    g = compensated_multiplier(mu, 0.15, 0.1)
    # exactly nominal inside the half-width 0.15, the estimate itself beyond 0.15 + 0.1
    np.testing.assert_array_equal(g[[2, 3, 4, 5, 6]], 1.0)
    np.testing.assert_array_equal(g[[0, 8]], mu[[0, 8]])
    assert 0.8 < g[1] < 1.0 and 1.0 < g[7] < 1.2  # on the ramp: part of the change
    np.testing.assert_allclose(g[7], 1.0 + 0.2 * ramp_in(0.5))
    # C2 at both ends of the ramp: zero slope and curvature at 0, full slope at 1
    t = np.array([0.0, 1e-3, 0.999, 1.0])
    np.testing.assert_allclose(ramp_in(t), [0.0, 1e-8, 1.0 - 1e-8, 1.0], atol=2e-11)
    # no ramp: a step to the estimate; width 0: the estimate; inf: the fixed compensation
    np.testing.assert_array_equal(compensated_multiplier(mu, 0.15),
                                  np.where(np.abs(mu - 1.0) > 0.15, mu, 1.0))
    np.testing.assert_array_equal(compensated_multiplier(mu, 0.0), mu)
    np.testing.assert_array_equal(compensated_multiplier(mu, np.inf, 0.1), np.ones(mu.size))
    one = compensated_multiplier(mu, 0.15, 0.1, one_sided=True)
    assert np.all(one[:5] == 1.0) and np.array_equal(one[5:], g[5:])
    fixed = np.array([100.0, 10.0, 5.0, 30.0, 3.0, 0.1, 1.0, 1.0])
    d = schedule_deltas(mu, fixed, 0.15, 0.15, 0.1)
    assert np.all(d[:, :6] == 0.0) and np.all(d[4] == 0.0)  # no PID deltas; zero at nominal
    # absolute compensation gains: ff + d_ff is the schedule's g, exactly ff in the dead zone
    np.testing.assert_allclose(fixed[7] + d[:, 7], g, rtol=1e-12)
    np.testing.assert_allclose(fixed[6] + d[:, 6], one, rtol=1e-12)
    assert np.all(d[2:7, 7] == 0.0) and np.all(d[:7, 6] == 0.0)


def test_schedule_without_dead_zone_adapts_to_a_45_percent_friction_error():
    """The shipped spec has no dead zone: a friction 45 % off nominal is compensated in full
    (absolute compensation gains: ff + d_ff is the estimate itself), in the speed loop on both
    sides, in the heading loop above nominal (the spec's heading_sides: 1); a dead zone of 0.5
    would have hidden it."""
    from agents.schedule import schedule_deltas

    spec = TuneSpec.from_file()
    assert spec.deadzone_heading == (0.0,) and spec.deadzone_speed == (0.0,)
    assert spec.deadzone_ramp == (0.0,) and spec.heading_sides == 1
    fixed = np.array([100.0, 10.0, 5.0, 30.0, 3.0, 0.1, 1.0, 1.0])
    mu = np.array([0.55, 1.0, 1.45])
    d = schedule_deltas(mu, fixed, 0.0, 0.0, 0.0, heading_sides=2)
    np.testing.assert_allclose(fixed[6:] + d[:, 6:], np.stack([mu, mu], axis=-1), rtol=1e-12)
    assert np.all(d[:, :6] == 0.0) and np.all(d[1] == 0.0)
    hidden = schedule_deltas(mu, fixed, 0.5, 0.5, 0.0, heading_sides=2)
    assert np.all(hidden == 0.0)
    one = schedule_deltas(mu, fixed, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(fixed[6] + one[:, 6], [1.0, 1.0, 1.45], rtol=1e-12)


def test_schedule_raises_the_heading_pid_gains_below_nominal_only():
    """The heading PID deltas of the schedule: Kp and Ki times 1 + c (1 - s_hat), Kd times
    1 + c_d (1 - s_hat) below nominal friction (the estimate clipped to the ANNFL's range),
    exactly the fixed gains at and above nominal and wherever the heading loop is off; the
    speed PID gains never move."""
    from agents.schedule import OFF, heading_pid_scale, schedule_deltas

    fixed = np.array([100.0, 10.0, 5.0, 30.0, 3.0, 0.1, 1.0, 1.0])
    mu = np.array([0.4, 0.55, 0.8, 1.0, 1.45])
    np.testing.assert_allclose(heading_pid_scale(mu, 2.0), [2.0, 1.9, 1.4, 1.0, 1.0])
    d = schedule_deltas(mu, fixed, 0.0, 0.0, 0.0, heading_sides=2, heading_gain=2.0,
                        heading_damping=0.5)
    low = np.array([0.5, 0.45, 0.2, 0.0, 0.0])
    np.testing.assert_allclose(d[:, 0], 100.0 * 2.0 * low, atol=1e-12)
    np.testing.assert_allclose(d[:, 1], 10.0 * 2.0 * low, atol=1e-12)
    np.testing.assert_allclose(d[:, 2], 5.0 * 0.5 * low, atol=1e-12)
    assert np.all(d[3:, :3] == 0.0) and np.all(d[:, 3:6] == 0.0)
    np.testing.assert_allclose(fixed[6] + d[:, 6], mu, atol=1e-12)  # two-sided
    off = schedule_deltas(mu, fixed, OFF, 0.0, 0.0, heading_sides=2, heading_gain=2.0,
                          heading_damping=0.5)
    assert np.all(off[:, :3] == 0.0) and np.all(off[:, 6] == 0.0)
    # the default: no PID deltas
    assert np.all(schedule_deltas(mu, fixed, 0.0, 0.0, 0.0, heading_sides=2)[:, :6] == 0.0)


def test_spec_reads_the_heading_pid_slopes_and_rejects_negative_ones(tmp_path):
    """The schedule's heading PID slopes are spec candidates: every combination with the
    heading widths is a candidate of the selection (the shipped spec offers none: 0 only)."""
    from agents.schedule import OFF, _candidates

    assert TuneSpec.from_file().heading_gain_low == (0.0,)
    spec_file = tmp_path / "spec.yaml"
    spec_file.write_text(DEFAULT_SPEC.read_text().replace(
        "\nheading_sides: 1", "\nheading_sides: 2\nheading_gain_low: [2.0, 4.0]\n"
        "heading_damping_low: [0.5]", 1))
    spec = TuneSpec.from_file(spec_file)
    assert spec.heading_gain_low == (2.0, 4.0) and spec.heading_damping_low == (0.5,)
    c = _candidates(spec)
    assert c.shape == (6, 5)  # (off, off), then (off, 0), (2, off), (2, 0), (4, off), (4, 0)
    assert np.all(c[np.isinf(c[:, 0]), 3:] == 0.0)  # no PID slopes where the heading is off
    assert sorted(map(tuple, c[np.isfinite(c[:, 0]), 3:].tolist())) == [
        (2.0, 0.5), (2.0, 0.5), (4.0, 0.5), (4.0, 0.5)]
    assert np.isinf(c[0, :2]).all() and c[0, 0] == OFF
    for key in ("heading_gain_low", "heading_damping_low"):
        spec_file.write_text(DEFAULT_SPEC.read_text() + f"\n{key}: [-1.0]\n")
        with pytest.raises(UucvError) as err:
            TuneSpec.from_file(spec_file)
        assert "spec.yaml" in str(err.value) and key in str(err.value)


def test_settle_constraints_bound_the_integral_rates():
    spec = TuneSpec(settle_rate_heading=0.1, settle_rate_speed=0.4)
    k_ref = np.array([100.0, 5.0, 5.0, 100.0, 10.0, 0.1, 1.0, 1.0])
    a, b = T.settle_constraints(spec, k_ref)
    y = np.zeros(N_GAINS)
    assert np.all(a @ y < b)  # ki / kp = 0.05 and 0.1: too slow
    y[1], y[4] = np.log(2.0), np.log(4.0)  # ki / kp = 0.1 and 0.4: on the bounds
    np.testing.assert_allclose(a @ y, b, atol=1e-12)
    assert T.settle_constraints(TuneSpec(), k_ref) is None


def test_separation_floors_keep_the_largest_friction_error_inside_the_bands():
    """The proportional floors: at the farthest friction bound (0.5 or 1.5, half the nominal
    Coulomb force and moment uncompensated) the P-only steady error is 1 / m of the integral
    separation band, so the integrator that removes it starts."""
    spec = TuneSpec(separation_margin=1.0)
    cfg = ControllerConfig(fixed_gains=np.zeros(N_GAINS))
    floor_h, floor_u = T.separation_floors(spec)
    p = spec.plant
    assert 0.5 * p.mu_x0 * p.weight / floor_u == pytest.approx(cfg.integral_band_speed)
    assert 0.5 * p.mu_phi0 * p.turn_arm * p.weight / floor_h == pytest.approx(
        cfg.integral_band_heading)
    k_ref = np.array([100.0, 5.0, 5.0, 10.0, 10.0, 0.1, 1.0, 1.0])
    a, b = T.settle_constraints(dataclasses.replace(spec, settle_rate_speed=0.5), k_ref)
    assert len(b) == 3
    y = T._start_in_constraints(np.zeros(N_GAINS), (a, b))  # the start is feasible
    assert np.all(a @ y >= b - 1e-12)
    k = k_ref * np.exp(y)
    assert k[0] == pytest.approx(floor_h) and k[3] == pytest.approx(floor_u)
    assert k[4] / k[3] == pytest.approx(0.5)  # the rate holds on the raised kp


def test_spec_rejects_an_unknown_delta_design_and_negative_widths(tmp_path):
    for edit, field in (("deltas: compensation", "deltas: magic"),
                        ("deadzone_speed: [0.0]", "deadzone_speed: [-0.1]"),
                        ("deadzone_ramp: [0.0]", "deadzone_ramp: [-0.3]"),
                        ("\nheading_sides: 1", "\nheading_sides: 3"),
                        ("settle_rate_speed: 0.8", "settle_rate_speed: -0.4"),
                        ("separation_margin: 1.0", "separation_margin: -1")):
        bad = tmp_path / "spec.yaml"
        bad.write_text(DEFAULT_SPEC.read_text().replace(edit, field, 1))
        with pytest.raises(UucvError) as err:
            TuneSpec.from_file(bad)
        assert "spec.yaml" in str(err.value) and field.split(":")[0].strip() in str(err.value)
