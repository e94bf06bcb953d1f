"""The ANNFL rule base: exact fit, piecewise-linear interpolation, fuzzylang round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzylang
from agents import annfl
from agents.gains import DELTA_NAMES, N_GAINS

ROOT = Path(__file__).resolve().parents[2]
GRID = np.linspace(0.5, 1.5, 5)
TABLE = np.random.default_rng(7).normal(size=(5, N_GAINS)) * 10.0


@pytest.fixture(scope="module")
def system():
    return annfl.build_system(GRID, TABLE, DELTA_NAMES, description="test table")


def test_memberships_are_a_partition_of_unity():
    mu = np.linspace(0.3, 1.7, 141)
    w = annfl.hat_memberships(mu, annfl.term_centres((0.5, 1.5), 5))
    assert np.allclose(w.sum(axis=1), 1.0, atol=1e-15)
    assert np.all(w >= 0.0)


def test_fit_is_exact_at_the_grid_points(system):
    assert np.allclose(annfl.evaluate(system, GRID), TABLE, atol=1e-8)  # 9-decimal file values


def test_interpolates_linearly_between_grid_points(system):
    mid = 0.5 * (GRID[1:] + GRID[:-1])
    assert np.allclose(annfl.evaluate(system, mid), 0.5 * (TABLE[1:] + TABLE[:-1]), atol=1e-8)


def test_input_outside_the_bounds_is_clipped(system):
    out = annfl.evaluate(system, [0.1, 2.0])
    assert np.allclose(out, TABLE[[0, -1]], atol=1e-8)


def test_fewer_terms_give_the_least_squares_fit():
    linear = 3.0 * GRID[:, None] - 1.0 + np.zeros((1, 2))
    s = annfl.build_system(GRID, linear, ("a", "b"), n_terms=2)
    assert len(s.inputs[0].terms) == 2
    assert np.allclose(annfl.evaluate(s, GRID), linear, atol=1e-8)  # a line fits exactly


def test_is_a_zero_order_sugeno_system_as_specified(system):
    assert system.kind == "sugeno"
    assert system.input_names == (annfl.INPUT_NAME,)
    assert system.output_names == DELTA_NAMES
    for out in system.outputs:
        assert out.defuzzifier == "weighted_average" and out.aggregation is None
        assert all(t.shape == "constant" for t in out.terms)
    assert system.blocks[0].implication is None


def test_round_trips_through_the_dsl_and_fuzzylang_agrees(system):
    text = fuzzylang.dumps(system)
    again = fuzzylang.loads(text)
    assert again == system
    mu = np.linspace(0.4, 1.6, 61)
    engine = fuzzylang.compile(again)
    assert np.allclose(fuzzylang.infer(engine, mu[:, None]), annfl.evaluate(system, mu),
                       atol=1e-12)
    f = annfl.delta_gain_function(again, DELTA_NAMES[::-1])
    assert np.allclose(f(mu), annfl.evaluate(system, mu)[:, ::-1], atol=1e-12)


def test_run_time_table_is_exact_for_the_hat_partition(system):
    f = annfl.delta_gain_function(system, DELTA_NAMES)
    assert f.__name__ == "tabulated"
    mu = np.random.default_rng(1).uniform(0.3, 1.7, 5000)
    assert np.allclose(f(mu), annfl.evaluate(system, mu), rtol=1e-12, atol=1e-9)


def test_curved_terms_fall_back_to_the_engine(system):
    import dataclasses

    var = system.inputs[0]
    curved = dataclasses.replace(var, terms=tuple(
        fuzzylang.Term(t.name, "gaussian", (0.5 + 0.25 * k, 0.2))
        for k, t in enumerate(var.terms)))
    s = dataclasses.replace(system, inputs=(curved,))
    f = annfl.delta_gain_function(s, DELTA_NAMES)
    assert f.__name__ == "direct"
    mu = np.linspace(0.5, 1.5, 7)
    engine = fuzzylang.compile(s)
    assert np.allclose(f(mu), fuzzylang.infer(engine, mu[:, None]), atol=1e-12)


def test_committed_rule_base_loads_with_the_controller_outputs():
    system = fuzzylang.load(ROOT / "missions/rules/annfl_paper.fz")
    assert system.kind == "sugeno"
    assert set(DELTA_NAMES) <= set(system.output_names)
    values = annfl.evaluate(system, np.linspace(0.5, 1.5, 11))
    assert np.all(np.isfinite(values))
