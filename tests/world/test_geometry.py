"""world.geometry.wrap_angle: the project's one wrap of angles, into (-pi, pi]."""

from __future__ import annotations

import numpy as np

from world.geometry import wrap_angle


def test_the_ends_of_the_range():
    """pi stays pi and -pi becomes pi, exactly: the range is (-pi, pi]."""
    got = wrap_angle(np.array([np.pi, -np.pi, 3 * np.pi, -3 * np.pi]))
    assert got.tolist() == [np.pi] * 4
    assert wrap_angle(np.array([np.nextafter(-np.pi, 0.0)]))[0] > -np.pi


def test_whole_turns_are_removed():
    got = wrap_angle(np.array([1.5 * np.pi, 2 * np.pi + 0.1, -0.3, -1.5 * np.pi, 0.0]))
    assert np.allclose(got, [-0.5 * np.pi, 0.1, -0.3, 0.5 * np.pi, 0.0], rtol=0, atol=1e-15)


def test_every_result_is_in_the_range():
    angles = np.random.default_rng(7).uniform(-50.0, 50.0, 10_000)
    got = wrap_angle(angles)
    assert np.all((got > -np.pi) & (got <= np.pi))
    assert np.allclose(np.cos(got), np.cos(angles), atol=1e-12)
    assert np.allclose(np.sin(got), np.sin(angles), atol=1e-12)
