"""Region.sample_points: uniform on the region, deterministic per seed, never in a concave notch."""

from __future__ import annotations

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import polygons


def test_sample_points_lie_on_the_region(cube):
    result = cn.analyse_scene([cube])
    points = result.sample_points(0, 2000, seed=7)
    assert isinstance(points, np.ndarray)
    assert points.dtype == np.float64 and points.shape == (2000, 3)
    np.testing.assert_allclose(points[:, 2], 1.0, atol=1e-12)
    assert np.all(points[:, :2] >= -1e-12) and np.all(points[:, :2] <= 1 + 1e-12)
    # Uniform over the square: means near 1/2, both halves used.
    assert np.abs(points[:, :2].mean(axis=0) - 0.5).max() < 0.05
    assert (points[:, 0] < 0.5).any() and (points[:, 0] > 0.5).any()


def test_sample_points_is_deterministic_per_seed(cube):
    result = cn.analyse_scene([cube])
    a = result.sample_points(0, 100, seed=1)
    b = result.sample_points(0, 100, seed=1)
    c = result.sample_points(0, 100, seed=2)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    np.testing.assert_array_equal(result.sample_points(0, 10), result.sample_points(0, 10, seed=0))
    # The same seed on a fresh analysis of the same scene gives the same points.
    np.testing.assert_array_equal(cn.analyse_scene([cube]).sample_points(0, 100, seed=1), a)


def test_sample_points_count_zero_gives_empty_array(cube):
    points = cn.analyse_scene([cube]).sample_points(0, 0)
    assert points.shape == (0, 3) and points.dtype == np.float64


def test_sample_points_avoid_the_notch_of_a_concave_polygon():
    # An L-shaped hexagon: the square (1, 2) x (1, 2) is not part of it.
    lshape = polygons(
        "ell",
        [[0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]],
        [[0, 1, 2, 3, 4, 5]],
    )
    result = cn.analyse_scene([lshape])
    (region,) = result.regions
    assert region.area == pytest.approx(3.0)
    assert region.boundary_loops[0].shape == (6, 3)
    points = result.sample_points(0, 3000, seed=3)
    assert np.all(points[:, :2] >= -1e-12) and np.all(points[:, :2] <= 2 + 1e-12)
    in_notch = (points[:, 0] > 1 + 1e-9) & (points[:, 1] > 1 + 1e-9)
    assert not in_notch.any()
    # Each of the three unit squares gets about a third of the points.
    left_top = ((points[:, 0] < 1) & (points[:, 1] > 1)).mean()
    assert left_top == pytest.approx(1 / 3, abs=0.05)
