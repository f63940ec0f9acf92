"""Round trips through analyse_scene: regions, arrays, sampling, input dtypes, determinism."""

from __future__ import annotations

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import BOX_TOP, box, box_triangles, grid, polygons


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


# --- sample_points ---------------------------------------------------------------------------


def test_sample_points_lie_on_the_region():
    result = analyse_cube()
    points = result.sample_points(0, 2000, seed=7)
    assert isinstance(points, np.ndarray)
    assert points.dtype == np.float64 and points.shape == (2000, 3)
    np.testing.assert_allclose(points[:, 2], 1.0, atol=1e-12)
    assert np.all(points[:, :2] >= -1e-12) and np.all(points[:, :2] <= 1 + 1e-12)
    # Uniform over the square: means near 1/2, both halves used.
    assert np.abs(points[:, :2].mean(axis=0) - 0.5).max() < 0.05
    assert (points[:, 0] < 0.5).any() and (points[:, 0] > 0.5).any()


def test_sample_points_is_deterministic_per_seed():
    result = analyse_cube()
    a = result.sample_points(0, 100, seed=1)
    b = result.sample_points(0, 100, seed=1)
    c = result.sample_points(0, 100, seed=2)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    np.testing.assert_array_equal(result.sample_points(0, 10), result.sample_points(0, 10, seed=0))
    # The same seed on a fresh analysis of the same scene gives the same points.
    np.testing.assert_array_equal(analyse_cube().sample_points(0, 100, seed=1), a)


def test_sample_points_count_zero_gives_empty_array():
    points = analyse_cube().sample_points(0, 0)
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


# --- accepted input types ------------------------------------------------------------------


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_float32_and_float64_vertices(dtype):
    obj = box(name="cube")
    obj["vertices"] = obj["vertices"].astype(dtype)
    (region,) = cn.analyse_scene([obj]).regions
    assert region.id == ("cube", BOX_TOP)
    assert region.area == pytest.approx(1.0)
    np.testing.assert_allclose(region.normal, [0, 0, 1], atol=1e-12)


@pytest.mark.parametrize("dtype", [np.int32, np.int64, np.uint32, np.uint64, np.int16, np.uint8])
def test_integer_index_dtypes(dtype):
    obj = box(name="cube", triangles=box_triangles().astype(dtype))
    for key in ("loop_start", "loop_total", "loops"):
        obj[key] = obj[key].astype(dtype)
    (region,) = cn.analyse_scene([obj]).regions
    assert region.id == ("cube", BOX_TOP)
    assert region.area == pytest.approx(1.0)


def test_plain_python_lists_are_accepted():
    obj = box(name="cube")
    for key in ("vertices", "loop_start", "loop_total", "loops"):
        obj[key] = obj[key].tolist()
    (region,) = cn.analyse_scene([obj]).regions
    assert region.id == ("cube", BOX_TOP)


def test_non_contiguous_and_byteswapped_arrays():
    obj = box(name="cube")
    wide = np.zeros((8, 5))
    wide[:, 1:4] = obj["vertices"]
    obj["vertices"] = wide[:, 1:4]  # a strided view
    assert not obj["vertices"].flags.c_contiguous
    obj["loops"] = np.repeat(obj["loops"], 2)[::2]
    obj["loop_total"] = obj["loop_total"].astype(">i8")  # big-endian
    obj["loop_start"] = np.asfortranarray(obj["loop_start"].astype(np.int32))
    (region,) = cn.analyse_scene([obj]).regions
    assert region.id == ("cube", BOX_TOP)
    assert region.area == pytest.approx(1.0)


@pytest.mark.parametrize("triangles", ["omitted", "none", "given"])
def test_triangles_may_be_given_or_omitted(triangles):
    obj = box(name="cube")
    if triangles == "none":
        obj["triangles"] = None
    elif triangles == "given":
        obj["triangles"] = box_triangles()
    (region,) = cn.analyse_scene([obj]).regions
    assert region.id == ("cube", BOX_TOP)
    assert region.area == pytest.approx(1.0)
    assert region.visibility == pytest.approx(1.0)


def test_given_triangles_are_what_the_rays_hit():
    # A plate hovering over a table hides part of it when its own quads are traced, but not
    # when its triangles are given as a single degenerate triangle.
    table = box((0, 0, 0), (1, 1, 0.5), name="table")
    plate = box((-0.2, -1, 1.0), (0.6, 2, 1.05), name="plate")
    hidden = cn.analyse_scene([table, plate], visibility_rays=64)
    see_through = dict(plate, triangles=np.array([[0, 0, 0]]))
    clear = cn.analyse_scene([table, see_through], visibility_rays=64)
    assert hidden.regions[0].id == clear.regions[0].id == ("table", BOX_TOP)
    assert hidden.regions[0].visibility < 0.95
    assert clear.regions[0].visibility == pytest.approx(1.0)
    assert clear.regions[0].clearance == float("inf")


def test_mapping_objects_other_than_dict_are_accepted():
    from types import MappingProxyType

    (region,) = cn.analyse_scene([MappingProxyType(box(name="cube"))]).regions
    assert region.id == ("cube", BOX_TOP)


def test_objects_may_be_a_tuple():
    (region,) = cn.analyse_scene((box(name="cube"),)).regions
    assert region.id == ("cube", BOX_TOP)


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
