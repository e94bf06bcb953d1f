"""The compiled controller step (agents.controller_numba) against the numpy reference.

Two levels of agreement:

* with numpy's ``sin``, ``cos`` and ``tanh`` replaced by the C library's (what numba calls),
  every output is the same bits: the kernel does the reference's arithmetic in the reference's
  order, so all that differs is which implementation of the transcendental functions runs;
* with numpy as it is, the results agree to a few ulps (``ULPS``, relative to each column's
  magnitude): numpy 2.4's vectorized ``tanh`` differs from libm's by up to 3 ulp on x86-64, and
  a 1-ulp difference in ``tanh(pid / softness)`` moves the moment by friction x 1 ulp, which
  the PID sums and the track allocation pass on relative to the column's scale.
"""

from __future__ import annotations

import dataclasses
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("numba")

import agents.controller as ref  # noqa: E402
from agents import controller_numba as cn  # noqa: E402
from agents import estimator  # noqa: E402
from agents.controller import (
    ACCEL,
    DRIVE_R,
    DRIVE_U,
    I_HEADING,
    I_SPEED,
    INFO,
    INFORMED,
    MU_HAT,
    PRIMED,
    R_PREV,
    SURGE_F,
    THETA,
    U_PREV,
    WIDTH,
    YAW_F,
    ControllerConfig,
    PlantModel,
    init_controller,
)
from world import state as S  # noqa: E402
from world.dynamics import step as world_step  # noqa: E402
from world.fields import Fields, build_field, flat_spec, random_terrain_spec  # noqa: E402
from world.vehicle import VehicleParams  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
GAINS_FILES = sorted((ROOT / "missions/gains").glob("*.yaml"))
#: Agreement with the unpatched numpy reference, in ulps of each column's magnitude.
ULPS = 4
DT = 0.01


class _LibmNumpy:
    """numpy, except ``sin``, ``cos`` and ``tanh`` computed one value at a time by libm."""

    def __getattr__(self, name):
        return getattr(np, name)

    @staticmethod
    def _libm(fn):
        ufunc = np.frompyfunc(fn, 1, 1)
        return staticmethod(lambda x: ufunc(np.asarray(x, float)).astype(float))

    sin, cos, tanh = _libm(math.sin), _libm(math.cos), _libm(math.tanh)


@pytest.fixture
def libm_reference(monkeypatch):
    """The numpy reference with libm's transcendental functions."""
    monkeypatch.setattr(ref, "np", _LibmNumpy())
    monkeypatch.setattr(estimator, "np", _LibmNumpy())


@pytest.fixture(scope="module")
def paper() -> ControllerConfig:
    return ControllerConfig.from_files(GAINS_FILES[0])


def _smooth_annfl(mu):
    """A delta-gain function without a table (forces the numpy-deltas path)."""
    x = np.asarray(mu, float)[:, None] - 1.0
    return np.sin(3.0 * x) * np.array([40.0, 20.0, 4.0, 10.0, 8.0, 0.05, 0.3, 0.2])


def _configs(paper: ControllerConfig) -> dict[str, ControllerConfig]:
    """Every branch: tabulated ANNFL, numpy deltas, no ANNFL, fixed mode, no compensation,
    a plant and limits different from the defaults."""
    out = {}
    for path in GAINS_FILES:
        cfg = ControllerConfig.from_files(path)
        for adaptive in (True, False):
            for comp in (True, False):
                out[f"{path.name} adaptive={adaptive} comp={comp}"] = dataclasses.replace(
                    cfg, adaptive=adaptive, friction_compensation=comp)
    out["numpy deltas"] = dataclasses.replace(paper, annfl=_smooth_annfl)
    out["numpy deltas, no compensation"] = dataclasses.replace(
        paper, annfl=_smooth_annfl, friction_compensation=False)
    out["adaptive, no ANNFL"] = dataclasses.replace(paper, annfl=None)
    out["other plant and limits"] = dataclasses.replace(
        paper, plant=dataclasses.replace(PlantModel(), weight=120.0, track_gauge=1.4,
                                         track_force_limit=60.0, surge_drag=2.5),
        integral_limit_heading=20.0, integral_limit_speed=30.0, accel_filter_tau=0.1,
        compensation_softness_moment=2.0, compensation_softness_speed=0.2,
        estimator=dataclasses.replace(
            paper.estimator, forgetting=0.98, gauge_uncertainty=0.1, bounds=(0.6, 1.4),
            drag_bounds=(0.5, 2.0), mass_bounds=(0.8, 1.5), min_speed=0.1, min_yaw_rate=0.05,
            surge_noise=2.0, yaw_noise=0.5, filter_tau=0.1, initial=0.9))
    return out


def _random_rows(cfg: ControllerConfig, n: int, seed: int):
    """``(cst, state, heading_cmd, speed_cmd)``: fresh and primed rows, informed or not, on
    slopes up to 40 deg, with commands far enough off to saturate the tracks."""
    rng = np.random.default_rng(seed)
    state = np.zeros((n, S.WIDTH))
    state[:, S.X], state[:, S.Y] = rng.uniform(0, 500, n), rng.uniform(0, 300, n)
    state[:, S.ROLL], state[:, S.PITCH] = rng.uniform(-0.7, 0.7, (2, n))
    state[:, S.YAW] = rng.uniform(-12.0, 12.0, n)
    state[:, S.U] = rng.choice([-1.0, 1.0], n) * rng.uniform(0.0, 2.5, n)
    state[:, S.V] = rng.normal(0.0, 0.1, n)
    state[:, S.R] = rng.choice([-1.0, 1.0], n) * rng.uniform(0.0, 1.0, n)
    tilt = np.cos(state[:, S.ROLL]) * np.cos(state[:, S.PITCH])
    state[:, S.NORMAL_FORCE] = cfg.plant.weight * tilt * rng.uniform(0.8, 1.2, n)
    crest = rng.random(n) < 0.1  # almost unloaded: the nominal weight is used
    state[crest, S.NORMAL_FORCE] = rng.uniform(-1.0, 5.0, crest.sum())
    stopped = rng.random(n) < 0.1
    state[stopped, S.U] = state[stopped, S.R] = 0.0

    cst = init_controller(n, cfg)
    primed = rng.random(n) < 0.8
    cst[:, PRIMED] = primed
    cst[:, INFORMED] = primed & (rng.random(n) < 0.7)
    cst[:, I_HEADING] = rng.uniform(-1.2, 1.2, n) * cfg.integral_limit_heading
    cst[:, I_SPEED] = rng.uniform(-1.2, 1.2, n) * cfg.integral_limit_speed
    cst[:, THETA] = rng.uniform([0.4, 0.2, 0.4], [1.6, 3.2, 2.1], (n, 3))
    phi = rng.normal(0.0, 3.0, (n, 3))  # information: prior + a few measurements (SPD)
    cst[:, INFO] += np.stack([phi[:, i] * phi[:, j] for i, j in
                              ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))], axis=-1)
    # previous speeds mostly of the same sign as now (the axis slides), some crossing zero
    same = rng.random((n, 2)) < 0.8
    cst[:, U_PREV] = np.where(same[:, 0], state[:, S.U] * rng.uniform(0.9, 1.1, n),
                              rng.normal(0.0, 0.3, n))
    cst[:, R_PREV] = np.where(same[:, 1], state[:, S.R] * rng.uniform(0.9, 1.1, n),
                              rng.normal(0.0, 0.1, n))
    cst[:, ACCEL] = rng.normal(0.0, 1.0, n)
    cst[:, DRIVE_U], cst[:, DRIVE_R] = rng.normal(0.0, 40.0, n), rng.normal(0.0, 40.0, n)
    cst[:, SURGE_F] = rng.normal(0.0, 20.0, (n, 4))
    cst[:, YAW_F] = rng.normal(0.0, 20.0, (n, 4))
    cst[~primed, 2:] = init_controller(int((~primed).sum()), cfg)[:, 2:]
    heading = state[:, S.YAW] + rng.normal(0.0, 1.0, n) * rng.choice([0.05, 1.5], n)
    heading[rng.random(n) < 0.2] += 6 * np.pi  # far from the wrapped angle
    speed = rng.uniform(-2.0, 3.0, n)
    return cst, state, heading, speed


def _assert_close(got, want, ulps=ULPS):
    """Within ``ulps`` of each column's magnitude (largest |value| in that column, >= 1)."""
    scale = np.maximum(np.abs(want).max(axis=0), 1.0)
    err = np.abs(got - want) / (scale * np.finfo(float).eps)
    assert np.isfinite(got).all() and float(err.max()) <= ulps, float(err.max())


@pytest.mark.usefixtures("libm_reference")
def test_same_bits_as_the_reference_with_libm_functions(paper):
    for name, cfg in _configs(paper).items():
        cst, state, heading, speed = _random_rows(cfg, 400, seed=len(name))
        want_c, want_f = ref.control_step(cst, state, heading, speed, cfg, DT)
        got_c, got_f = cn.control_step(cst, state, heading, speed, cfg, DT)
        assert got_c.tobytes() == want_c.tobytes(), name
        assert got_f.tobytes() == want_f.tobytes(), name


@pytest.mark.usefixtures("libm_reference")
def test_a_zero_divisor_gives_what_numpy_gives(paper):
    """No softness (division by zero: tanh(+-inf), 0 / 0) and a singular information matrix:
    inf and NaN as in numpy (error_model numpy), never ZeroDivisionError."""
    cfg = dataclasses.replace(paper, compensation_softness_moment=0.0,
                              compensation_softness_speed=0.0)
    cst, state, heading, speed = _random_rows(cfg, 200, seed=4)
    speed[::3] = 0.0
    for c in (cfg, cfg.with_mode(False)):
        if not c.adaptive:  # a NaN estimate would make numpy's ANNFL table read raise
            cst[::5, INFO] = 0.0
        with np.errstate(all="ignore"):
            want = ref.control_step(cst, state, heading, speed, c, DT)
        got = cn.control_step(cst, state, heading, speed, c, DT)
        assert np.isnan(want[1]).any()
        for g, w in zip(got, want, strict=True):
            np.testing.assert_array_equal(g, w)
    assert np.isnan(want[0][::5, MU_HAT]).any()


def test_a_nan_estimate_gives_nan_forces_not_a_table_read_outside(paper):
    """numpy's tabulated ANNFL raises IndexError on a NaN estimate; the kernel gives NaN."""
    cst, state, heading, speed = _random_rows(paper, 20, seed=4)
    cst[:, INFO], cst[:, PRIMED], cst[:, INFORMED] = 0.0, 1.0, 1.0
    with np.errstate(all="ignore"):
        new, forces = cn.control_step(cst, state, heading, speed, paper, DT)
    bad = np.isnan(new[:, MU_HAT])
    assert bad.any() and np.isnan(forces[bad]).all()


def test_within_a_few_ulps_of_the_numpy_reference(paper):
    for name, cfg in _configs(paper).items():
        cst, state, heading, speed = _random_rows(cfg, 400, seed=len(name))
        want_c, want_f = ref.control_step(cst, state, heading, speed, cfg, DT)
        got_c, got_f = cn.control_step(cst, state, heading, speed, cfg, DT)
        _assert_close(got_c, want_c)
        _assert_close(got_f, want_f)


def test_the_rows_cover_every_branch(paper):
    """The random rows do reach saturation, both integrator states, sliding and sticking."""
    cst, state, heading, speed = _random_rows(paper, 400, seed=1)
    new, forces = cn.control_step(cst, state, heading, speed, paper, DT)
    limit = paper.plant.track_force_limit
    assert np.isclose(np.abs(forces), limit).any(axis=1).mean() > 0.3   # saturated
    assert (np.abs(forces) < limit - 1e-6).all(axis=1).mean() > 0.05    # not saturated
    informed = new[:, INFORMED] > 0.5
    assert informed.mean() > 0.5 and (~informed).mean() > 0.05
    moved = (new[:, MU_HAT] != cst[:, MU_HAT]) & (cst[:, PRIMED] > 0.5)
    assert moved.mean() > 0.3 and (~moved).mean() > 0.1                 # updated and held
    frozen = new[:, I_HEADING] == np.clip(cst[:, I_HEADING], -60.0, 60.0)
    assert frozen.mean() > 0.05 and (~frozen).mean() > 0.1
    # the approach hold among them: inside the band, shrinking faster than the rate
    e = (heading - state[:, S.YAW] + np.pi) % (2 * np.pi) - np.pi
    r = state[:, S.R]
    approach = ((np.abs(e) < paper.integral_band_heading) & (e * r > 0)
                & (np.abs(r) > paper.integral_approach_rate * np.abs(e)))
    assert (frozen & approach).any()


def test_a_row_gives_the_same_bits_alone_in_any_batch_and_order(paper):
    cfg = dataclasses.replace(paper)  # a fresh config object: packed anew
    cst, state, heading, speed = _random_rows(cfg, 300, seed=7)
    batch_c, batch_f = cn.control_step(cst, state, heading, speed, cfg, DT)
    order = np.random.default_rng(3).permutation(300)
    perm_c, perm_f = cn.control_step(cst[order], state[order], heading[order], speed[order],
                                     cfg, DT)
    assert perm_c.tobytes() == batch_c[order].tobytes()
    assert perm_f.tobytes() == batch_f[order].tobytes()
    for k in range(0, 300, 7):
        c, f = cn.control_step(cst[k:k + 1], state[k:k + 1], heading[k], speed[k], cfg, DT)
        assert c.tobytes() == batch_c[k:k + 1].tobytes()
        assert f.tobytes() == batch_f[k:k + 1].tobytes()
    # strided views in, and a 20,000-row batch holding these rows
    big = np.arange(20_000) % 300
    wide = np.zeros((300, S.WIDTH + 3))
    wide[:, :S.WIDTH] = state
    c, f = cn.control_step(cst[big], wide[big][:, :S.WIDTH], heading[big], speed[big], cfg, DT)
    assert c[:300].tobytes() == batch_c.tobytes() and f[-300:].tobytes() == \
        batch_f[big[-300:]].tobytes()


def test_threads_on_blocks_of_rows_give_the_bits_of_one_call(paper):
    """The kernel runs without the GIL: two threads stepping halves at once, same bits."""
    cst, state, heading, speed = _random_rows(paper, 2000, seed=9)
    one = cn.control_step(cst, state, heading, speed, paper, DT)
    with ThreadPoolExecutor(2) as pool:
        for _ in range(3):
            parts = [pool.submit(cn.control_step, cst[s], state[s], heading[s], speed[s],
                                 paper, DT) for s in (slice(0, 1000), slice(1000, None))]
            (c0, f0), (c1, f1) = (p.result() for p in parts)
            assert np.concatenate([c0, c1]).tobytes() == one[0].tobytes()
            assert np.concatenate([f0, f1]).tobytes() == one[1].tobytes()


def test_scalar_and_per_row_commands(paper):
    cst, state, _, _ = _random_rows(paper, 50, seed=11)
    per_row = cn.control_step(cst, state, np.full(50, 0.3), np.full(50, 1.25), paper, DT)
    for heading, speed in ((0.3, 1.25), (np.float64(0.3), 1.25), (np.array(0.3), [1.25])):
        got = cn.control_step(cst, state, heading, speed, paper, DT)
        assert all(a.tobytes() == b.tobytes() for a, b in zip(got, per_row, strict=True))
    assert cn.control_step(cst, state, 0, 1, paper, DT)[0].shape == (50, WIDTH)


def test_the_config_is_packed_once_per_object(paper):
    cfg = dataclasses.replace(paper, integral_limit_speed=10.0)
    assert cn.packed(cfg) is cn.packed(cfg)
    assert cn.packed(cfg).params[cn.P_LIMIT_U] == 10.0
    assert cn.packed(cfg).delta_mode == cn.DELTA_TABLE
    assert cn.packed(dataclasses.replace(cfg, annfl=_smooth_annfl)).delta_mode == cn.DELTA_GIVEN
    assert cn.packed(cfg.with_mode(False)).delta_mode == cn.DELTA_NONE
    key = id(cfg)
    del cfg
    assert key not in cn._PACKED


def test_bad_shapes_are_refused(paper):
    cst, state, heading, speed = _random_rows(paper, 5, seed=2)
    with pytest.raises(ValueError, match="expected float"):
        cn.control_step(cst[:4], state, heading, speed, paper, DT)


def _closed_loop(step_fn, cfg, fields, n: int, seconds: float):
    """States float[T, n, S.WIDTH] of ``n`` vehicles driven by ``step_fn`` on the dynamics."""
    rng = np.random.default_rng(5)
    state = S.make_state(x=rng.uniform(60, 440, n), y=rng.uniform(60, 240, n),
                         yaw=rng.uniform(-3, 3, n), u=rng.uniform(0.0, 1.0, n), fields=fields)
    cst = init_controller(n, cfg)
    heading0, speed = state[:, S.YAW] + rng.uniform(-1.5, 1.5, n), rng.uniform(0.3, 2.0, n)
    vehicle = VehicleParams()
    out = []
    for k in range(int(round(seconds / DT))):
        heading = heading0 + 0.5 * np.sin(0.5 * k * DT)  # a command that keeps moving
        cst, forces = step_fn(cst, state, heading, speed, cfg, DT)
        state = world_step(state, forces, fields, vehicle, DT)
        out.append(state)
    return np.array(out), cst


@pytest.mark.parametrize("adaptive", [True, False])
def test_closed_loop_stays_with_the_numpy_run(paper, adaptive):
    """Four seconds on a rough random terrain at friction 0.7: the estimator converges, the
    tracks saturate on the turns; positions agree to 1e-9 ft, speeds to 1e-9 ft/s."""
    cfg = paper.with_mode(adaptive)
    fields = Fields(terrain=build_field(random_terrain_spec(3, size_x_ft=500.0, size_y_ft=300.0)),
                    friction=build_field(flat_spec(value=0.7)))
    want, want_c = _closed_loop(ref.control_step, cfg, fields, 12, 4.0)
    got, got_c = _closed_loop(cn.control_step, cfg, fields, 12, 4.0)
    assert np.abs(want[-1, :, S.U] - want[0, :, S.U]).max() > 0.2  # it did move
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    np.testing.assert_allclose(got_c[:, MU_HAT], want_c[:, MU_HAT], rtol=0, atol=1e-9)
    if adaptive:
        assert np.abs(want_c[:, MU_HAT] - 0.7).max() < 0.05  # converged from the prior 1.0



def test_the_numba_kernel_uses_the_compiled_controller():
    from agents import kernels
    from world import dynamics_numba

    assert kernels.step_functions("numba") == (cn.control_step, dynamics_numba.step)
