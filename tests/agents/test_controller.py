"""The PID + ANNFL controller: its algebra by hand, its file format, and its behaviour on the
real dynamics of world.dynamics (step responses, windup, the formation's command pattern).

The tests that call ``control_step`` on states built here run on both kernels (the ``kernel``
fixture, ``agents.kernels.step_functions``); the behaviour tests run the closed loop of
``agents.design_model``, which steps the numpy reference."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from agents import design_model as dm
from agents.controller import (
    ACCEL,
    I_HEADING,
    I_SPEED,
    INFORMED,
    MU_HAT,
    PRIMED,
    U_PREV,
    WIDTH,
    ControllerConfig,
    PlantModel,
    allocate_tracks,
    control_law,
    init_controller,
)
from agents.gains import N_GAINS, GainsError
from agents.kernels import step_functions
from agents.scenarios import VALIDATION, Scenario
from agents.validation import PLANTS, case_ratio, pattern_errors, validation_run
from fuzzylang import FuzzyError
from uucv_common.errors import UucvError
from world import state as S
from world.vehicle import VehicleParams

ROOT = Path(__file__).resolve().parents[2]
GAINS_FILE = ROOT / "missions/gains/paper.yaml"
VEHICLE = VehicleParams()
FRICTIONS = (0.5, 0.75, 1.0, 1.25, 1.5)
# missions/paper.yaml's terrain is 29.1 deg at its steepest (benchmarks/bench_controller.py);
# seeds 1-10 of the same generator reach 28-42 deg: 36 deg covers the paper's terrain with margin
SLOPES_DEG = (0.0, 18.0, 36.0)


@pytest.fixture(scope="module")
def adaptive() -> ControllerConfig:
    return ControllerConfig.from_files(GAINS_FILE)


def _plain(gains=None, **kw) -> ControllerConfig:
    """A fixed controller with round gains and no integral separation (bands infinite)."""
    g = np.array([100.0, 50.0, 20.0, 20.0, 20.0, 0.0, 1.0, 1.0]) if gains is None else gains
    kw = {"integral_band_heading": np.inf, "integral_band_speed": np.inf} | kw
    return ControllerConfig(fixed_gains=g, plant=PlantModel(), adaptive=False, **kw)


# --- algebra ---------------------------------------------------------------------------------

def test_track_allocation_by_hand():
    # F = 20 lb, M = 8 lb ft, b = 1.6 ft: F_L = 10 - 5, F_R = 10 + 5
    assert allocate_tracks(np.array([20.0]), np.array([8.0]), 1.6).tolist() == [[5.0, 15.0]]


def _law(e_psi, e_u, integrals=(0.0, 0.0), cfg=None, yaw_rate=0.0, accel=0.0):
    cfg = cfg or _plain()
    gains = np.broadcast_to(cfg.fixed_gains, (1, N_GAINS))
    return control_law(np.array([integrals], float), np.array([e_psi]), np.array([yaw_rate]),
                       np.array([e_u]), np.array([accel]), gains, cfg, 0.01)


def test_saturation_gives_the_heading_priority():
    # M = 100 * 3 = 300 lb ft > b F_max = 120: clipped; nothing left for the surge force
    _, surge, moment = _law(3.0, 10.0)
    assert moment[0] == pytest.approx(120.0) and surge[0] == pytest.approx(0.0)
    # M = 100 * 0.6 = 60 lb ft: M / b = 37.5 lb per track, room for 2 (75 - 37.5) = 75 lb
    _, surge, moment = _law(0.6, 10.0)
    assert moment[0] == pytest.approx(60.0) and surge[0] == pytest.approx(75.0)
    forces = allocate_tracks(surge, moment, 1.6)
    assert np.all(np.abs(forces) <= 75.0 + 1e-12)


def test_integrators_freeze_while_saturated_in_the_error_direction():
    new, _, _ = _law(3.0, 10.0, integrals=(5.0, 5.0))
    assert new[0].tolist() == [5.0, 5.0]  # both outputs saturated, errors push further
    new, _, _ = _law(0.1, 0.1, integrals=(5.0, 5.0))
    # unsaturated: I += Ki e dt
    assert new[0] == pytest.approx([5.0 + 50.0 * 0.1 * 0.01, 5.0 + 20.0 * 0.1 * 0.01])


def test_integrators_hold_outside_their_band():
    """Integral separation: an error beyond the band (a step's transient) winds up nothing;
    inside it (a disturbance's error) the integrator acts."""
    cfg = _plain(integral_band_heading=0.05, integral_band_speed=0.15)
    new, _, _ = _law(0.1, 0.2, integrals=(5.0, 5.0), cfg=cfg)
    assert new[0].tolist() == [5.0, 5.0]
    new, _, _ = _law(0.04, 0.1, integrals=(5.0, 5.0), cfg=cfg)
    assert new[0] == pytest.approx([5.0 + 50.0 * 0.04 * 0.01, 5.0 + 20.0 * 0.1 * 0.01])


def test_integrators_hold_while_the_error_shrinks_fast():
    """An error the proportional action is taking away faster than the approach rate (a
    step's approach to the command: e de/dt < 0, |de/dt| > rate |e|) winds up nothing; the
    same error steady, growing, or shrinking slowly is integrated."""
    cfg = _plain(integral_approach_rate=2.0)
    wound = [5.0 + 50.0 * 0.02 * 0.01, 5.0 + 20.0 * 0.1 * 0.01]
    # de/dt = -r and -a (constant commands): shrinking at 5 / s > 2 / s
    new, _, _ = _law(0.02, 0.1, integrals=(5.0, 5.0), cfg=cfg, yaw_rate=0.1, accel=0.5)
    assert new[0].tolist() == [5.0, 5.0]
    for r, a in ((0.0, 0.0), (-0.1, -0.5), (0.01, 0.05)):  # steady, growing, slow (0.5 / s)
        new, _, _ = _law(0.02, 0.1, integrals=(5.0, 5.0), cfg=cfg, yaw_rate=r, accel=a)
        assert new[0] == pytest.approx(wound)
    # rate 0: the fast approach is integrated too
    new, _, _ = _law(0.02, 0.1, integrals=(5.0, 5.0), cfg=_plain(integral_approach_rate=0.0),
                     yaw_rate=0.1, accel=0.5)
    assert new[0] == pytest.approx(wound)


def test_integrators_hold_while_the_error_shrinks_fast_through_control_step(kernel):
    """The same on each kernel's step: the vehicle turning towards the commanded heading at
    0.1 rad/s and accelerating towards the commanded speed, both errors shrinking at 5 / s."""
    cfg = dataclasses.replace(_plain(integral_approach_rate=2.0), friction_compensation=False)
    control_step = step_functions(kernel)[0]
    for rate, held in ((2.0, True), (0.0, False)):
        c = dataclasses.replace(cfg, integral_approach_rate=rate)
        state = S.make_state(x=250.0, y=150.0, yaw=0.0, u=1.0, r=0.1,
                             fields=dm.plane_fields(1.0, 0.0))
        cst = init_controller(1, c)
        cst[0, I_HEADING], cst[0, I_SPEED] = 5.0, 5.0
        cst[0, PRIMED], cst[0, U_PREV], cst[0, ACCEL] = 1.0, 1.0, 1.0  # accel 0.83 ft/s^2
        new, _ = control_step(cst, state, np.array([0.02]), np.array([1.1]), c, 0.01)
        if held:
            assert new[0, [I_HEADING, I_SPEED]].tolist() == [5.0, 5.0]
        else:
            assert new[0, [I_HEADING, I_SPEED]] == pytest.approx(
                [5.0 + 50.0 * 0.02 * 0.01, 5.0 + 20.0 * 0.1 * 0.01])


def test_integrators_are_clamped():
    cfg = _plain(integral_limit_heading=1.0, integral_limit_speed=2.0)
    new, _, _ = _law(0.1, 0.1, integrals=(0.9999, 1.9999), cfg=cfg)
    assert new[0].tolist() == [1.0, 2.0]


def _stepped_law(kernel, e_psi, e_u, integrals=(0.0, 0.0), cfg=None):
    """:func:`_law` through the kernel's ``control_step``: one vehicle at rest on flat ground
    heading 0 with its integrals set, fixed gains, no friction compensation (so the PID law
    alone).  ``(integrals float[1, 2], surge float[1], moment float[1])``, the last two from
    the track forces."""
    cfg = dataclasses.replace(cfg or _plain(), friction_compensation=False)
    state = S.make_state(x=250.0, y=150.0, yaw=0.0, fields=dm.plane_fields(1.0, 0.0))
    cst = init_controller(1, cfg)
    cst[0, I_HEADING], cst[0, I_SPEED] = integrals
    control_step = step_functions(kernel)[0]
    new, forces = control_step(cst, state, np.array([e_psi]), np.array([e_u]), cfg, 0.01)
    f_l, f_r = forces[:, 0], forces[:, 1]
    return new[:, [I_HEADING, I_SPEED]], f_l + f_r, (f_r - f_l) * (cfg.plant.track_gauge / 2)


def test_the_law_by_hand_through_control_step(kernel):
    """The three tests above, on the step of each kernel (the compiled one has no separate
    control law to call)."""
    _, surge, moment = _stepped_law(kernel, 3.0, 10.0)
    assert moment[0] == pytest.approx(120.0) and surge[0] == pytest.approx(0.0)
    _, surge, moment = _stepped_law(kernel, 0.6, 10.0)
    assert moment[0] == pytest.approx(60.0) and surge[0] == pytest.approx(75.0)
    new, _, _ = _stepped_law(kernel, 3.0, 10.0, integrals=(5.0, 5.0))
    assert new[0].tolist() == [5.0, 5.0]
    new, _, _ = _stepped_law(kernel, 0.1, 0.1, integrals=(5.0, 5.0))
    assert new[0] == pytest.approx([5.0 + 50.0 * 0.1 * 0.01, 5.0 + 20.0 * 0.1 * 0.01])
    cfg = _plain(integral_limit_heading=1.0, integral_limit_speed=2.0)
    new, _, _ = _stepped_law(kernel, 0.1, 0.1, integrals=(0.9999, 1.9999), cfg=cfg)
    assert new[0].tolist() == [1.0, 2.0]
    cfg = _plain(integral_band_heading=0.05, integral_band_speed=0.15)
    new, _, _ = _stepped_law(kernel, 0.1, 0.2, integrals=(5.0, 5.0), cfg=cfg)
    assert new[0].tolist() == [5.0, 5.0]
    new, _, _ = _stepped_law(kernel, 0.04, 0.1, integrals=(5.0, 5.0), cfg=cfg)
    assert new[0] == pytest.approx([5.0 + 50.0 * 0.04 * 0.01, 5.0 + 20.0 * 0.1 * 0.01])


def test_batch_equals_single_rows(adaptive, kernel):
    control_step = step_functions(kernel)[0]
    fields = dm.plane_fields(0.8, np.deg2rad(10.0))
    n = 1000
    rng = np.random.default_rng(0)
    state = S.make_state(x=rng.uniform(50, 450, n), y=rng.uniform(50, 250, n),
                         yaw=rng.uniform(-3, 3, n), u=rng.uniform(0, 2, n),
                         r=rng.uniform(-0.5, 0.5, n), fields=fields)
    cst = init_controller(n, adaptive)
    cst[:, MU_HAT] = rng.uniform(0.5, 1.5, n)  # different friction estimates
    cst[:, INFORMED] = 1.0
    heading, speed = rng.uniform(-3, 3, n), rng.uniform(0.5, 2, n)
    batch_c, batch_f = control_step(cst, state, heading, speed, adaptive, 0.01)
    for k in range(n):
        c, f = control_step(cst[k:k + 1], state[k:k + 1], heading[k:k + 1], speed[k:k + 1],
                            adaptive, 0.01)
        np.testing.assert_array_equal(c, batch_c[k:k + 1])  # bit-identical: the distributed
        np.testing.assert_array_equal(f, batch_f[k:k + 1])  # run must reproduce the host run
    assert batch_c.shape == (n, WIDTH) and batch_f.shape == (n, 2)
    assert np.all(np.abs(batch_f) <= VEHICLE.max_track_force_lb + 1e-9)


# --- the gains file --------------------------------------------------------------------------

def test_committed_gains_load(adaptive):
    assert adaptive.adaptive and adaptive.annfl is not None
    assert adaptive.fixed_gains.shape == (N_GAINS,) and np.all(adaptive.fixed_gains >= 0)
    fixed = ControllerConfig.from_files(GAINS_FILE, adaptive=False)
    assert not fixed.adaptive
    assert np.array_equal(fixed.fixed_gains, adaptive.fixed_gains)


@pytest.mark.parametrize("edit, field", [
    (lambda t: t.replace("format: uucv-gains/1", "format: other"), "format"),
    (lambda t: t.replace("  kp_heading:", "  kp_headingX:"), "fixed_gains.kp_headingX"),
    (lambda t: t.replace("  ki_speed:", "  ki_speed: oops\n  unused:"), "fixed_gains"),
    (lambda t: t.replace("annfl: ../rules/annfl_paper.fz", "annfl: nowhere.fz"), "nowhere.fz"),
    (lambda t: t + "\n  : [unbalanced", "invalid YAML"),
])
def test_bad_gains_files_name_the_file_and_field(tmp_path, edit, field):
    (tmp_path / "rules").mkdir()
    (tmp_path / "rules/annfl_paper.fz").write_text(
        (ROOT / "missions/rules/annfl_paper.fz").read_text())
    (tmp_path / "gains").mkdir()
    bad = tmp_path / "gains/paper.yaml"
    bad.write_text(edit(GAINS_FILE.read_text()))
    with pytest.raises((UucvError, FuzzyError)) as err:  # the rule file's: a FuzzyError
        ControllerConfig.from_files(bad)
    message = str(err.value).splitlines()[0]
    assert field in message and ("paper.yaml" in message or "nowhere.fz" in message)


def test_missing_gains_file(tmp_path):
    with pytest.raises(GainsError, match="missing.yaml: cannot read"):
        ControllerConfig.from_files(tmp_path / "missing.yaml")


def test_friction_change_is_compensated_along_the_rotation_while_turning():
    from agents.controller import friction_direction

    cfg = ControllerConfig(fixed_gains=np.ones(8))
    r = np.array([0.0, 0.0, 0.5, 0.5, -0.5])
    pid = np.array([20.0, -20.0, -20.0, 20.0, 20.0])
    d = friction_direction(r, pid, cfg)
    # stuck: the PID's direction; turning: the rotation's, whatever the PID does (braking)
    np.testing.assert_allclose(d, [1.0, -1.0, 1.0, 1.0, -1.0], atol=1e-3)
    assert np.all(np.abs(friction_direction(np.linspace(-1, 1, 101), np.full(101, 3.0),
                                            cfg)) <= 1.0)


def test_fixed_mode_has_no_adaptive_compensation(adaptive):
    from agents.controller import feedforward

    mu = np.array([0.6, 1.0, 1.4])
    n_f = np.full(3, 100.0)
    gains = np.tile(adaptive.fixed_gains, (3, 1))
    fixed = feedforward(mu, n_f, np.zeros(3), np.ones(3), gains, adaptive.with_mode(False))
    assert fixed.extra_moment is None
    p = adaptive.plant
    turning = p.mu_phi0 * p.turn_arm * n_f
    # relative compensation gains: the fraction ff of the estimate, beyond the fixed part
    relative = dataclasses.replace(adaptive, compensation_gains="relative")
    ad = feedforward(mu, n_f, np.zeros(3), np.ones(3), gains, relative)
    np.testing.assert_allclose(ad.friction_moment, fixed.friction_moment)
    np.testing.assert_allclose(ad.extra_moment, (mu - 1.0) * gains[:, 6] * turning)
    # absolute (the shipped schedule): the estimate acts only through the gains, so the
    # fixed gains give exactly the fixed controller's terms; ff * mu gives the relative ones
    absolute = dataclasses.replace(adaptive, compensation_gains="absolute")
    assert adaptive.compensation_gains == "absolute"
    ab = feedforward(mu, n_f, np.zeros(3), np.ones(3), gains, absolute)
    assert np.all(ab.extra_moment == 0.0)
    np.testing.assert_array_equal(ab.surge_bias, fixed.surge_bias)
    scaled = gains.copy()
    scaled[:, 6:] *= mu[:, None]
    ab = feedforward(mu, n_f, np.zeros(3), np.ones(3), scaled, absolute)
    np.testing.assert_allclose(ab.extra_moment, ad.extra_moment)
    np.testing.assert_allclose(ab.surge_bias, ad.surge_bias)


# --- behaviour on the real dynamics ----------------------------------------------------------

STEP_SCENARIOS = (
    Scenario("heading+30@1.0", heading_step=np.deg2rad(30.0), speed_from=1.0, speed_to=1.0),
    Scenario("speed0-1.5", speed_from=0.0, speed_to=1.5),
)


@pytest.fixture(scope="module")
def step_table(adaptive):
    """metrics[friction, slope, controller (fixed, adaptive), scenario, METRIC_NAMES]."""
    fixed = adaptive.with_mode(False)
    return np.array([[dm.family_metrics([(fixed, 1), (adaptive, 1)], VEHICLE, s,
                                        np.deg2rad(a), STEP_SCENARIOS, dm.DesignTest())
                      for a in SLOPES_DEG] for s in FRICTIONS])


def _loop_iae(table):
    """float[..., 2]: heading IAE of the heading step, speed IAE of the speed step."""
    return np.stack([table[..., 0, 0], table[..., 1, 2]], axis=-1)


def test_adaptive_is_no_worse_than_fixed_anywhere(step_table):
    """No worse to within 1e-6 relative: at s = 1 the estimate is the truth only to its
    rounding, and the speed step from rest comes out 7e-8 worse (docs/controller.md)."""
    fixed, adaptive = _loop_iae(step_table[:, :, 0]), _loop_iae(step_table[:, :, 1])
    assert np.all(adaptive <= fixed * (1.0 + 1e-6))


def test_a_45_percent_friction_error_changes_the_gains(adaptive):
    """No dead zone: an estimate 45 % off nominal moves the speed loop's compensation gain to
    the estimate (absolute compensation gains) on either side, the heading loop's above
    nominal (one-sided: below, the fixed controller's nominal compensation is kept); the PID
    gains stay; at nominal nothing changes."""
    from agents.controller import scheduled_gains

    mu = np.array([0.55, 1.0, 1.45])
    g = scheduled_gains(mu, adaptive, np.ones(3, bool))
    np.testing.assert_allclose(g[:, 7], mu, atol=2e-3)
    np.testing.assert_allclose(g[:, 6], np.maximum(mu, 1.0), atol=2e-3)
    np.testing.assert_array_equal(g[:, :6], np.tile(adaptive.fixed_gains[:6], (3, 1)))
    assert adaptive.estimator.confidence == 0.0  # and no confidence gate in front of it


def test_both_controllers_settle_and_the_adaptive_one_does_not_overshoot(adaptive):
    """6 s after the design steps (+30 deg cruising at 1 ft/s, 0 -> 1.5 ft/s from rest) at
    friction 0.5, 1.0 and 1.5 on flat ground and on a 25 deg slope.  The goals: the fixed PID's
    speed error below 0.005 ft/s and heading error below 1 deg, the adaptive one's below
    0.005 ft/s and 0.25 deg, and the adaptive one overshooting by at most 1 %: all held
    (measured, docs/controller.md: fixed <= 0.002 ft/s and 0.03 deg, adaptive <= 0.001 ft/s,
    0.02 deg and 0.06 %; before the approach hold and the faster integrators the fixed speed
    error reached 0.018 ft/s and the adaptive heading error 0.34 deg)."""
    from agents.scenarios import HELD_OUT
    from agents.validation import NOMINAL, current_controllers, held_out_run

    design = HELD_OUT[:2]
    for s in (0.5, 1.0, 1.5):
        for slope in (0.0, 25.0):
            m = held_out_run(current_controllers(adaptive), NOMINAL, s, np.deg2rad(slope),
                             None, design)
            fixed_h, fixed_u, ad_h, ad_u = m[0, 0, 4], m[0, 1, 5], m[1, 0, 4], m[1, 1, 5]
            assert np.rad2deg(fixed_h) < 1.0, (s, slope, m[0])
            assert fixed_u < 0.005, (s, slope, m[0])
            assert ad_u < 0.005, (s, slope, m[1])
            assert np.rad2deg(ad_h) < 0.25, (s, slope, m[1])
            assert m[1, 0, 1] <= 0.01 and m[1, 1, 3] <= 0.01, (s, slope, m[1])


def test_adaptive_is_better_away_from_nominal(step_table):
    """The estimate compensated with no dead zone: at s = 1.5 both design steps improve on
    every slope (measured 0.86-0.89 heading, 0.45-0.50 speed); at s = 0.5 and 0.75 the speed
    step (0.47-0.72), while the heading loop, one-sided, is the fixed controller's.  (Less
    than with the previous gains, 0.64-0.69 / 0.30-0.36 / 0.25-0.48: the fixed controller's
    integrators now remove its friction error within the run.)"""
    fixed, adaptive = _loop_iae(step_table[:, :, 0]), _loop_iae(step_table[:, :, 1])
    assert np.all(adaptive[-1] <= np.array([0.9, 0.55]) * fixed[-1])
    assert np.all(adaptive[:2, :, 1] <= 0.75 * fixed[:2, :, 1])
    np.testing.assert_allclose(adaptive[:2, :, 0], fixed[:2, :, 0], rtol=1e-12)


def test_adaptive_is_no_worse_on_unseen_cases_of_a_mismatched_plant():
    """A slice of the validation suite (agents/validation.py, benchmarks/bench_controller.py
    prints all of it; none of it in the tuning spec): the light plant (weight -10 %, drag
    -30 %, gauge -5 %, sensor noise) at the friction extremes and at nominal, flat ground.
    Adaptive no worse than fixed on every turn and every step from rest; on the speed steps
    made while moving and the formation's command profiles within 5 % of fixed (measured: up
    to 1.012, 2.0 -> 1.0 ft/s at s = 0.55, and 1.048, the follower profile at s = 1.45: the
    hull drag 30 % below the model's is what a cruise cannot separate from friction, and the
    fixed controller's integrators now remove its own friction error within the run;
    docs/controller.md), and better on the speed-up while moving at the extremes (0.75-0.90)."""
    cfg = ControllerConfig.from_files(GAINS_FILE)
    relevant = dm.relevant_metrics(VALIDATION)
    vehicle, noise = PLANTS["light"]
    names = [sc.name for sc in VALIDATION]
    loose = [j for j, n in enumerate(names) if n in ("speed0.5-1.2", "speed2.0-1.0")
             or n.startswith(("leader", "follower"))]
    strict = [j for j in range(len(names)) if j not in loose]
    for s in (0.55, 1.0, 1.45):
        m, _ = validation_run(cfg.with_mode(False), cfg, vehicle, s, 0.0, (*noise, 1002))
        ratio = case_ratio(m, relevant)
        assert np.all(ratio[strict] <= 1.0 + 1e-9), (s, ratio)
        assert np.all(ratio[loose] <= 1.05), (s, ratio)
        if s != 1.0:
            assert ratio[names.index("speed0.5-1.2")] <= 0.92, (s, ratio)


def test_step_responses_are_sane(step_table):
    # 30 deg heading step: IAE below a 1 s lag (0.52 rad s), overshoot below 15 %;
    # 0 -> 1.5 ft/s from rest: IAE below a 0.5 s lag (0.75 ft), overshoot below 15 %
    assert np.all(step_table[..., 0, 0] < np.deg2rad(30.0))
    assert np.all(step_table[..., 0, 1] < 0.15)
    assert np.all(step_table[..., 1, 2] < 0.75)
    assert np.all(step_table[..., 1, 3] < 0.15)


@pytest.mark.parametrize("friction", [0.5, 1.5])
def test_large_saturated_heading_step_does_not_overshoot_wildly(adaptive, friction):
    """A 170 deg step saturates the tracks for most of the turn; anti-windup keeps the
    overshoot under 5 deg and the heading inside +-2 deg of the command from 4.5 s after the
    step (measured, docs/controller.md: no overshoot; inside 2 deg after 0.81-0.93 s)."""
    target = np.deg2rad(170.0)
    for cfg in (adaptive, adaptive.with_mode(False)):
        t, st, cs = dm.run_closed_loop([(cfg, 1)], dm.plane_fields(friction, 0.0), VEHICLE,
                                       lambda t: target if t >= 1.0 else 0.0, lambda t: 1.0,
                                       duration=7.0, dt=0.01)
        err = st[:, 0, S.YAW] - target
        after = t > 1.0
        assert err[after].max() < np.deg2rad(5.0)
        assert np.all(np.abs(err[t > 5.5]) < np.deg2rad(2.0))
        # the tracks did saturate, and the integrator stayed inside its clamp
        assert np.abs(cs[:, 0, I_HEADING]).max() <= cfg.integral_limit_heading


@pytest.mark.parametrize("friction", [0.5, 1.0, 1.5])
def test_formation_command_pattern_is_tracked(adaptive, friction):
    """Heading changes of up to 30 deg and speeds 0.5-2 ft/s at a 1 s guidance period: at the
    end of each period the heading is within 2.5 deg RMS (5 deg max) and the speed within
    0.05 ft/s RMS of the command.  Measured (docs/controller.md): 0.14-0.38 deg RMS, 0.56 deg
    max, 0.001 ft/s RMS (benchmarks/bench_controller_tracking.py prints the same runs)."""
    heading_rms, heading_max, speed_rms = pattern_errors(adaptive, friction)
    assert heading_rms < 2.5 and heading_max < 5.0
    assert speed_rms < 0.05


# --- structure --------------------------------------------------------------------------------

def test_gains_module_does_not_import_the_controller():
    import subprocess
    import sys

    code = ("import sys, agents.gains; "
            "print('agents.controller' in sys.modules, 'agents.plant' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, check=True).stdout.split()
    assert out == ["False", "True"]


def test_plant_model_is_derived_from_the_vehicle_parameters():
    assert PlantModel() == PlantModel.from_vehicle(VehicleParams())
    heavy = VehicleParams(weight_lb=110.0, length_ft=2.5)
    p = PlantModel.from_vehicle(heavy)
    assert p.mass == heavy.mass_slug and p.inertia == heavy.iz_slug_ft2
    assert p.turn_arm == heavy.turn_arm_ft and p.yaw_drag == heavy.yaw_drag_lb_ft_s2
