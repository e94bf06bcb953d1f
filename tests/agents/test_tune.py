"""The SQP design tool: goal attainment on problems solved by hand, the design model's pieces,
per-point reporting, determinism, and `uucv tune --quick` end to end."""

from __future__ import annotations

import re

import numpy as np
import pytest

from agents import design_model as dm
from agents import tune as T
from agents.controller import N_GAINS, ControllerConfig, PlantModel
from uucv.cli import main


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
        d = T.fixed_equivalent(fixed, s)
        assert np.all(d[:6] == 0)
        assert (fixed[6:] + d[6:]) * s == pytest.approx(fixed[6:] * 1.0)


def test_smooth_max_bounds_the_maximum():
    x = np.array([[-0.2, 0.03, 0.05, 0.01], [-1.0, -2.0, -0.5, -0.1]])
    m = dm.smooth_max(x, 0.002)
    assert np.all(m >= np.maximum(x.max(axis=1), 0.0))
    assert np.all(m <= np.maximum(x.max(axis=1), 0.0) + 0.002 * np.log(5) + 1e-15)


def test_design_model_objectives_respond_to_friction_as_expected():
    spec = T.TuneSpec()
    cfg = ControllerConfig(fixed_gains=T.start_gains(spec.plant, (4.0, 3.0)), plant=spec.plant,
                           adaptive=False, friction_compensation=False)
    j = dm.evaluate(np.tile(cfg.fixed_gains, (2, 1)), np.array([0.5, 1.5]), spec.test, cfg,
                    smooth=False)
    # without compensation, more turning friction damps the heading step (less overshoot) and
    # more rolling resistance slows the speed step from rest (more IAE)
    assert j[1, 1] < j[0, 1]
    assert j[1, 3] > j[0, 3]
    assert np.all(np.isfinite(j)) and np.all(j >= 0)


def test_a_failed_point_is_reported_not_hidden():
    spec = T.TuneSpec(maxiter=1, n_starts=1)
    fixed = T.start_gains(spec.plant, spec.start_bandwidth)
    goals = dm.evaluate(fixed, 1.0, spec.test, ControllerConfig(fixed_gains=fixed,
                                                                plant=spec.plant))[0]
    _, rep = T.design_point(spec, fixed, 1.5, goals, np.zeros(N_GAINS),
                            np.random.default_rng(0))
    assert not rep.success and rep.status == 9 and "Iteration limit" in rep.message
    assert rep.used in ("last_iterate", "fallback_zero")


def test_design_is_deterministic_for_a_seed():
    spec = T.TuneSpec(maxiter=8, n_starts=2, seed=3)
    fixed = T.start_gains(spec.plant, spec.start_bandwidth)
    goals = dm.evaluate(fixed, 1.0, spec.test, ControllerConfig(fixed_gains=fixed,
                                                                plant=spec.plant))[0]
    runs = [T.design_point(spec, fixed, 0.6, goals, np.zeros(N_GAINS),
                           np.random.default_rng(spec.seed))[0] for _ in range(2)]
    assert np.array_equal(runs[0], runs[1])


def test_uucv_tune_quick_writes_loadable_files(tmp_path, capsys):
    """The quick mode end to end (coarse grid; also the determinism of the written files is
    implied by the absence of dates: the text depends only on the computation)."""
    assert main(["tune", "--quick", "--out-dir", str(tmp_path), "--accept-unconverged"]) == 0
    out, err = capsys.readouterr()
    assert "[delta 3/3]" in err and "[verify 3/3]" in err  # progress on stderr
    assert "grid points failed to converge" in out  # per-point report on stdout
    gains = tmp_path / "gains/paper.yaml"
    text = gains.read_text()
    assert "command: uucv tune --quick --seed 0" in text
    assert not re.search(r"\d{4}-\d{2}-\d{2}|\d\d:\d\d:\d\d", text)  # no dates: deterministic
    cfg = ControllerConfig.from_files(gains)
    assert cfg.adaptive and cfg.fixed_gains.shape == (N_GAINS,)
    deltas = cfg.annfl(np.array([0.5, 1.0, 1.5]))
    assert deltas.shape == (3, N_GAINS) and np.all(np.isfinite(deltas))
    for name in ("status", "message", "used", "real_dynamics_scale"):
        assert text.count(f"{name}:") >= 3  # one record per grid point


def test_uucv_tune_rejects_a_negative_seed(capsys):
    assert main(["tune", "--quick", "--seed", "-1"]) == 2
    assert "--seed" in capsys.readouterr().err
