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


PAPER_ANNFL = ROOT / "missions" / "rules" / "annfl_paper.fz"


def _bits(f, mu: np.ndarray) -> bytes:
    return np.asarray(f(mu)).tobytes()


def test_a_rule_file_tabulated_before_is_the_same_table_from_the_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("UUCV_PARSER_CACHE", str(tmp_path / "cache"))
    rules = tmp_path / "annfl.fz"
    rules.write_bytes(PAPER_ANNFL.read_bytes())
    first = annfl.load_delta_gains(rules, DELTA_NAMES)
    assert list((tmp_path / "cache").glob("uucv-annfl-*.cache"))

    def no_loading(*args, **kwargs):
        raise AssertionError("the rule file was loaded again")

    with monkeypatch.context() as m:
        m.setattr(fuzzylang, "load", no_loading)
        again = annfl.load_delta_gains(rules, DELTA_NAMES)
    mu = np.random.default_rng(3).uniform(0.2, 1.8, 2000)
    assert _bits(again, mu) == _bits(first, mu)
    assert again.table.tobytes() == first.table.tobytes()
    assert (again.lo, again.hi, again.scale) == (first.lo, first.hi, first.scale)
    assert again.table.flags.c_contiguous and again.table.flags.writeable
    # Another order of outputs, or an edited file, is another table.
    reordered = annfl.load_delta_gains(rules, DELTA_NAMES[::-1])
    assert _bits(reordered, mu) == np.asarray(first(mu))[:, ::-1].tobytes()
    rules.write_text(rules.read_text().replace("description", "description edited", 1))
    assert annfl.table_key(rules, DELTA_NAMES) != annfl.table_key(PAPER_ANNFL, DELTA_NAMES)


def test_a_corrupt_table_entry_means_tabulating_again(tmp_path, monkeypatch):
    monkeypatch.setenv("UUCV_PARSER_CACHE", str(tmp_path / "cache"))
    first = annfl.load_delta_gains(PAPER_ANNFL, DELTA_NAMES)
    (entry,) = (tmp_path / "cache").glob("uucv-annfl-*.cache")
    entry.write_bytes(entry.read_bytes()[:-8] + b"garbage!")
    again = annfl.load_delta_gains(PAPER_ANNFL, DELTA_NAMES)
    mu = np.linspace(0.0, 2.0, 301)
    assert _bits(again, mu) == _bits(first, mu)


def test_a_file_missing_an_output_is_an_error_every_time(tmp_path, monkeypatch, system):
    monkeypatch.setenv("UUCV_PARSER_CACHE", str(tmp_path / "cache"))
    rules = tmp_path / "annfl.fz"
    rules.write_text(fuzzylang.dumps(system))
    for _ in range(2):
        with pytest.raises(ValueError, match="output 'd_extra': missing"):
            annfl.load_delta_gains(rules, (*DELTA_NAMES, "d_extra"))
    assert not list((tmp_path / "cache").glob("uucv-annfl-*.cache"))
