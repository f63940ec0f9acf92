"""The regions analyse_scene finds: their fields and arrays, boundary loops, welding, order and determinism."""

from __future__ import annotations

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import BOX_TOP, box, grid, polygons


def analyse_cube(**kw):
    return cn.analyse_scene([box(name="cube", **kw)])


# --- the unit cube ---------------------------------------------------------------------------


def test_unit_cube_gives_one_kept_top_region():
    result = analyse_cube()
    assert isinstance(result, cn.SceneAnalysis)
    assert len(result.regions) == 1
    assert result.dropped == []
    assert result.warnings == []
    assert result.seed == 0

    region = result.regions[0]
    assert isinstance(region, cn.Region)
    assert region.id == ("cube", BOX_TOP)
    assert isinstance(region.id, tuple)
    assert region.object_index == 0
    assert region.object_name == "cube"
    assert region.first_polygon == BOX_TOP
    assert region.area == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(region.normal, [0.0, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(region.centroid, [0.5, 0.5, 1.0], atol=1e-12)
    assert region.plane_offset == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(region.bounds_min, [0.0, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(region.bounds_max, [1.0, 1.0, 1.0], atol=1e-12)
    np.testing.assert_array_equal(region.polygons, [BOX_TOP])
    assert region.drop_reason is None
    # Nothing above the cube: fully visible, unbounded clearance, the only (largest) region.
    assert region.visibility == pytest.approx(1.0)
    assert region.clearance == float("inf")
    assert region.weight == pytest.approx(1.0)
    assert "cube" in repr(region)


def test_region_arrays_have_documented_dtypes_and_shapes():
    region = analyse_cube().regions[0]
    assert isinstance(region.polygons, np.ndarray)
    assert region.polygons.dtype == np.int64 and region.polygons.shape == (1,)
    for name in ("normal", "centroid", "bounds_min", "bounds_max"):
        value = getattr(region, name)
        assert isinstance(value, np.ndarray), name
        assert value.dtype == np.float64 and value.shape == (3,), name
    for name in ("area", "plane_offset", "visibility", "clearance", "weight"):
        assert isinstance(getattr(region, name), float), name
    loops = region.boundary_loops
    assert isinstance(loops, list) and len(loops) == 1
    for loop in loops:
        assert isinstance(loop, np.ndarray)
        assert loop.dtype == np.float64 and loop.ndim == 2 and loop.shape[1] == 3


def test_unit_cube_boundary_is_one_loop_of_four_corners():
    (loop,) = analyse_cube().regions[0].boundary_loops
    assert loop.shape == (4, 3)
    np.testing.assert_allclose(loop[:, 2], 1.0)
    corners = {tuple(p) for p in np.round(loop[:, :2], 12)}
    assert corners == {(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)}
    # Consecutive points are joined by the square's edges (a closed walk, no diagonals).
    steps = np.linalg.norm(np.roll(loop, -1, axis=0) - loop, axis=1)
    np.testing.assert_allclose(steps, 1.0, atol=1e-12)


def test_region_with_a_hole_lists_outer_loop_first():
    # 3 x 3 grid with the middle cell missing: a square annulus.
    result = cn.analyse_scene([grid(3, name="ring", skip=[(1, 1)])])
    (region,) = result.regions
    assert region.area == pytest.approx(8.0 / 9.0)
    assert len(region.polygons) == 8
    outer, hole = region.boundary_loops
    assert outer.shape == (12, 3)
    assert hole.shape == (4, 3)
    assert outer[:, 0].min() == pytest.approx(0.0) and outer[:, 0].max() == pytest.approx(1.0)
    assert hole[:, 0].min() == pytest.approx(1 / 3) and hole[:, 0].max() == pytest.approx(2 / 3)


def test_split_seam_vertices_are_welded_into_one_region():
    # Two unit quads side by side whose shared edge uses duplicated vertices (a UV seam).
    vertices = [
        [0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
        [1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0],
    ]
    obj = polygons("seam", vertices, [[0, 1, 2, 3], [4, 5, 6, 7]])
    (region,) = cn.analyse_scene([obj]).regions
    np.testing.assert_array_equal(region.polygons, [0, 1])
    assert region.area == pytest.approx(2.0)
    assert len(region.boundary_loops) == 1 and len(region.boundary_loops[0]) == 6


# --- determinism ------------------------------------------------------------------------------


def _occluded_scene():
    return [
        box((0, 0, 0), (1, 1, 0.5), name="table"),
        box((-0.2, -1, 1.0), (0.6, 2, 1.05), name="plate"),
        box((2, 0, 0), (3, 1, 1), name="stool"),
        grid(6, name="rug", z=0.01, size=0.4),
    ]


def _summary(result):
    def rows(regions):
        return [
            (
                r.id,
                r.polygons.tolist(),
                r.area,
                r.normal.tolist(),
                r.centroid.tolist(),
                r.visibility,
                r.clearance,
                r.weight,
                r.drop_reason,
                [loop.tolist() for loop in r.boundary_loops],
            )
            for r in regions
        ]

    return rows(result.regions), rows(result.dropped), list(result.warnings)


@pytest.mark.parametrize("rays", [16, 64])
def test_analyse_scene_is_deterministic(rays):
    kwargs = dict(visibility_rays=rays, clearance_rays=8, seed=12345, hemisphere="furniture")
    first = cn.analyse_scene(_occluded_scene(), **kwargs)
    again = cn.analyse_scene(_occluded_scene(), **kwargs)
    assert _summary(first) == _summary(again)
    assert first.seed == 12345
    # Something is partly hidden, so the comparison is not between trivial values.
    assert any(0 < r.visibility < 1 for r in first.regions)
    for i in range(len(first.regions)):
        np.testing.assert_array_equal(first.sample_points(i, 50, seed=9), again.sample_points(i, 50, seed=9))


def test_regions_are_ordered_by_object_then_first_polygon():
    result = cn.analyse_scene(_occluded_scene())
    keys = [(r.object_index, r.first_polygon) for r in result.regions]
    assert keys == sorted(keys)
    names = [o["name"] for o in _occluded_scene()]
    for r in result.regions + result.dropped:
        assert r.object_name == names[r.object_index]
        assert r.first_polygon == r.polygons.min()
