"""``formation._depth_order`` (linear) orders every topology as the original quadratic version."""

from __future__ import annotations

import numpy as np
import pytest

from agents import formation as F
from tests.oracles import previous_depth_order as quadratic_depth_order


def random_tree(n: int, rng: np.random.Generator, shape: str) -> np.ndarray:
    """int[n] leaders of a random tree: vehicles join in a random order, each led by one that
    joined before (``chain``: the last one, ``star``: the first, ``random``: any, ``bushy``:
    one of the last three)."""
    joined = rng.permutation(n)
    leaders = np.full(n, -1, dtype=np.int64)
    for i in range(1, n):
        j = {"chain": i - 1, "star": 0, "random": int(rng.integers(0, i)),
             "bushy": int(rng.integers(max(0, i - 3), i))}[shape]
        leaders[joined[i]] = joined[j]
    return leaders


def outcome(fn, leaders):
    try:
        return fn(leaders)
    except ValueError as exc:
        return ("ValueError", str(exc))


@pytest.mark.parametrize("shape", ["chain", "star", "random", "bushy"])
def test_same_order_as_the_quadratic_version_on_random_trees(shape):
    rng = np.random.default_rng(["chain", "star", "random", "bushy"].index(shape))
    for n in [1, 2, 3, 5, 9, 17, 60, 250]:
        for _ in range(6):
            leaders = random_tree(n, rng, shape)
            assert F._depth_order(leaders) == quadratic_depth_order(leaders)


def test_paper_chains_and_the_chain_leader_order():
    for n in (1, 2, 5, 9, 51):
        for leader in {0, n // 2, n - 1}:
            leaders = F.chain_leaders(n, leader)
            order = F._depth_order(leaders)
            assert order == quadratic_depth_order(leaders)
            assert order[0] == leader and sorted(order) == list(range(n))


def test_broken_topologies_fail_the_same_way():
    rng = np.random.default_rng(5)
    cases = [np.array([1, 2, 0]), np.array([-1, 2, 1]), np.array([-1, 0, 5]),
             np.array([-1, 1]), np.array([-1, -2, 0]), np.array([-1, 0, 3, 2, 1])]
    for _ in range(200):  # random trees with one link rewired: cycles, detached parts, self
        leaders = random_tree(int(rng.integers(2, 30)), rng, "random")
        k = int(rng.integers(0, leaders.size))
        leaders[k] = int(rng.integers(-1, leaders.size + 1))
        cases.append(leaders)
    for leaders in cases:
        if np.count_nonzero(leaders == -1) == 0:
            continue  # build_topology rejects these before ordering
        assert outcome(F._depth_order, leaders) == outcome(quadratic_depth_order, leaders)


def test_every_vehicle_comes_after_its_leader_in_a_long_chain():
    leaders = F.chain_leaders(20_001, 10_000)  # linear: a long chain is quick
    order = F._depth_order(leaders)
    position = np.empty(leaders.size, dtype=int)
    position[order] = np.arange(leaders.size)
    followers = np.flatnonzero(leaders >= 0)
    assert (position[leaders[followers]] < position[followers]).all()
