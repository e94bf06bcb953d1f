"""``agents.guidance.relink`` (linear, per group) gives the links of the earlier chain-walking
version (tests/oracles.py) on random trees and random losses, every group on its own."""

from __future__ import annotations

import numpy as np
import pytest

from agents import formation as F
from agents.guidance import mission_links, relink
from tests.agents.test_formation_order import random_tree
from tests.oracles import previous_relink


def random_topology(n: int, rng: np.random.Generator, shape: str) -> F.Topology:
    """A tree with distinct start Y for every vehicle (so sides and offsets are defined)."""
    return F.build_topology(random_tree(n, rng, shape), random_y0(n, rng), 27.0)


def random_y0(n: int, rng: np.random.Generator) -> np.ndarray:
    return rng.permutation(n).astype(float) * 3.0


def random_alive(n: int, rng: np.random.Generator) -> np.ndarray:
    alive = rng.random(n) > rng.choice([0.05, 0.3, 0.7])
    if not alive.any():
        alive[rng.integers(n)] = True
    return alive


def same_links(links, expected) -> None:
    root, leaders, side, spacing = expected
    assert links.root == root
    np.testing.assert_array_equal(links.leaders, leaders)
    np.testing.assert_array_equal(links.side, side)
    np.testing.assert_array_equal(links.spacing_ft, spacing)


@pytest.mark.parametrize("shape", ["chain", "star", "random", "bushy"])
def test_same_links_as_the_previous_version_on_random_trees(shape):
    rng = np.random.default_rng(["chain", "star", "random", "bushy"].index(shape) + 11)
    for n in [1, 2, 3, 5, 9, 17, 60, 200]:
        for _ in range(8):
            topo = random_topology(n, rng, shape)
            alive = random_alive(n, rng)
            same_links(relink(topo, alive, 27.0), previous_relink(topo, alive, 27.0))


def test_paper_chain_with_the_leader_and_its_neighbours_lost():
    topo = F.build_topology(F.chain_leaders(9, 4), np.arange(9) * 24.0, 27.0)
    for lost in ([4], [4, 3], [4, 3, 5], [3, 5], [0, 8], [4, 3, 5, 2]):
        alive = np.ones(9, dtype=bool)
        alive[lost] = False
        same_links(relink(topo, alive, 27.0), previous_relink(topo, alive, 27.0))


def _forest(rng, n_groups: int, size: int, shape: str) -> tuple[F.Topology, list]:
    """``n_groups`` random trees of ``size`` side by side (group g: ids g*size ..), and each
    group's own topology."""
    leaders, y0, own = [], [], []
    for g in range(n_groups):
        tree, y = random_tree(size, rng, shape), random_y0(size, rng)
        own.append(F.build_topology(tree, y, 27.0))
        leaders.append(np.where(tree < 0, -1, tree + g * size))
        y0.append(y + g * 10_000.0)
    return F.build_forest(np.concatenate(leaders), np.concatenate(y0), 27.0), own


@pytest.mark.parametrize("shape", ["chain", "random", "bushy"])
def test_each_group_relinks_on_its_own(shape):
    """A forest's links are every group's links alone (shifted by its first id): a loss in
    one group changes nothing in the others, and a lost group leader is replaced by a vehicle
    of its own group."""
    rng = np.random.default_rng(["chain", "random", "bushy"].index(shape) + 31)
    for _ in range(6):
        n_groups, size = int(rng.integers(2, 5)), int(rng.integers(2, 12))
        forest, own = _forest(rng, n_groups, size, shape)
        alive = np.concatenate([random_alive(size, rng) for _ in range(n_groups)])
        links = relink(forest, alive, 27.0)
        assert links.roots is not None and links.roots.size == n_groups
        for g, topo in enumerate(own):
            part = slice(g * size, (g + 1) * size)
            root, leaders, side, spacing = previous_relink(topo, alive[part], 27.0)
            assert links.roots[g] == root + g * size
            np.testing.assert_array_equal(links.leaders[part],
                                          np.where(leaders < 0, -1, leaders + g * size))
            np.testing.assert_array_equal(links.side[part], side)
            np.testing.assert_array_equal(links.spacing_ft[part], spacing)


def test_a_group_lost_entirely_leaves_the_others_as_they_were():
    rng = np.random.default_rng(5)
    forest, _ = _forest(rng, 3, 5, "chain")
    alive = np.ones(15, dtype=bool)
    alive[5:10] = False
    links = relink(forest, alive, 27.0)
    full = mission_links(forest, 27.0)
    keep = np.r_[0:5, 10:15]
    np.testing.assert_array_equal(links.leaders[keep], full.leaders[keep])
    np.testing.assert_array_equal(links.spacing_ft[keep], full.spacing_ft[keep])
    assert (links.leaders[5:10] == -1).all()
    assert links.roots[0] == forest.roots[0] and links.roots[2] == forest.roots[2]


def test_with_everyone_alive_relink_is_the_mission_links():
    rng = np.random.default_rng(8)
    forest, _ = _forest(rng, 4, 7, "random")
    alive = np.ones(28, dtype=bool)
    links, full = relink(forest, alive, 27.0), mission_links(forest, 27.0)
    np.testing.assert_array_equal(links.leaders, full.leaders)
    np.testing.assert_array_equal(links.side, full.side)
    np.testing.assert_array_equal(links.spacing_ft, full.spacing_ft)
    np.testing.assert_array_equal(links.roots, full.roots)
