"""Every bad input raises ValueError naming what is wrong, and never crashes the process."""

from __future__ import annotations

import math

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import box

NAME = "cube"


def cube(**changes):
    obj = box(name=NAME)
    obj.update(changes)
    return obj


def without(key):
    obj = box(name=NAME)
    del obj[key]
    return obj


def loops_with(old, new, dtype=np.int64):
    loops = box()["loops"].astype(dtype)
    loops[loops == old] = new
    return loops


def vertices_with(value, dtype=np.float64):
    v = box()["vertices"].astype(dtype)
    v[1, 2] = value
    return v


V = box()["vertices"]

# (id, objects, regex the ValueError message must match)
BAD_OBJECTS = [
    # vertices: shape
    ("vertices (n, 2)", [cube(vertices=V[:, :2].copy())], r"vertices must have shape \(n, 3\), got \(8, 2\)"),
    ("vertices (n, 4)", [cube(vertices=np.zeros((8, 4)))], r"vertices must have shape \(n, 3\)"),
    ("vertices 1-D", [cube(vertices=V.ravel())], r"vertices must have shape \(n, 3\), got \(24,\)"),
    ("vertices 3-D", [cube(vertices=V.reshape(2, 4, 3))], r"vertices must have shape"),
    ("vertices scalar", [cube(vertices=1.0)], r"vertices must have shape"),
    # vertices: dtype
    ("vertices int64", [cube(vertices=V.astype(np.int64))], r"vertices must be an array of floats.*int64"),
    ("vertices int32", [cube(vertices=V.astype(np.int32))], r"vertices must be an array of floats"),
    ("vertices bool", [cube(vertices=V.astype(bool))], r"vertices must be an array of floats"),
    ("vertices str", [cube(vertices=V.astype(str))], r"vertices must be an array of floats"),
    ("vertices bytes", [cube(vertices=V.astype(bytes))], r"vertices must be an array of floats"),
    ("vertices object", [cube(vertices=V.astype(object))], r"vertices must be an array of floats.*object"),
    ("vertices complex", [cube(vertices=V.astype(complex))], r"vertices must be an array of floats.*complex"),
    ("vertices None", [cube(vertices=None)], r"vertices"),
    ("vertices ragged", [cube(vertices=[[0.0, 0.0, 0.0], [1.0, 1.0]])], r"vertices"),
    ("vertices of strings", [cube(vertices=[["a", "b", "c"]] * 8)], r"vertices must be an array of floats"),
    # vertices: values
    ("vertex NaN", [cube(vertices=vertices_with(np.nan))], r"vertex 1 has a NaN or infinite"),
    ("vertex +Inf", [cube(vertices=vertices_with(np.inf))], r"vertex 1 has a NaN or infinite"),
    ("vertex -Inf", [cube(vertices=vertices_with(-np.inf))], r"vertex 1 has a NaN or infinite"),
    ("vertex NaN float32", [cube(vertices=vertices_with(np.nan, np.float32))], r"vertex 1 has a NaN or infinite"),
    # index arrays: dtype and shape
    ("loops float", [cube(loops=box()["loops"].astype(float))], r"loops must be an array of integers.*float64"),
    ("loops str", [cube(loops=box()["loops"].astype(str))], r"loops must be an array of integers"),
    ("loops object", [cube(loops=box()["loops"].astype(object))], r"loops must be an array of integers"),
    ("loops 2-D", [cube(loops=box()["loops"].reshape(6, 4))], r"loops must have shape \(n,\)"),
    ("loop_start float", [cube(loop_start=box()["loop_start"].astype(float))],
     r"loop_start must be an array of integers"),
    ("loop_total complex", [cube(loop_total=box()["loop_total"].astype(complex))],
     r"loop_total must be an array of integers"),
    # index arrays: values
    ("loops out of range", [cube(loops=loops_with(7, 8))], r"loop \d+ refers to vertex 8 but there are 8 vertices"),
    ("loops far out of range", [cube(loops=loops_with(7, 2**31))], r"loop \d+ refers to vertex 2147483648"),
    ("loops 2**32-1", [cube(loops=loops_with(7, 2**32 - 1, np.uint32))], r"loops.*(out of range|4294967295)"),
    ("loops 2**40", [cube(loops=loops_with(7, 2**40))], r"loops holds index 1099511627776, out of range"),
    ("loops uint64 max", [cube(loops=loops_with(7, 2**64 - 1, np.uint64))], r"loops holds index .*out of range"),
    ("loops negative", [cube(loops=loops_with(7, -1))], r"loops holds index -1, out of range"),
    ("loop_start negative", [cube(loop_start=np.array([0, 4, 8, 12, 16, -20]))], r"loop_start holds index -20"),
    ("loop_total negative", [cube(loop_total=np.array([4, 4, 4, 4, 4, -4]))], r"loop_total holds index -4"),
    ("loop_start/loop_total lengths", [cube(loop_total=np.full(5, 4))],
     r"loop_start has 6 entries but loop_total has 5"),
    ("loop_start shorter", [cube(loop_start=np.arange(0, 20, 4))], r"loop_start has 5 entries but loop_total has 6"),
    ("polygon of 2 corners", [cube(loop_total=np.array([4, 4, 4, 4, 4, 2]))], r"polygon 5 has 2 corners; at least 3"),
    ("polygon of 0 corners", [cube(loop_total=np.array([0, 4, 4, 4, 4, 4]))], r"polygon 0 has 0 corners"),
    ("loops beyond the end", [cube(loop_start=np.array([0, 4, 8, 12, 16, 21]))],
     r"polygon 5 refers to loops beyond the 24"),
    ("loop_total beyond the end", [cube(loop_total=np.array([4, 4, 4, 4, 4, 5]))], r"polygon 5 refers to loops beyond"),
    ("huge loop_start", [cube(loop_start=np.array([0, 4, 8, 12, 16, 2**32 - 2]))], r"polygon 5 refers to loops beyond"),
    ("huge loop_total", [cube(loop_total=np.array([4, 4, 4, 4, 4, 2**32 - 2]))], r"polygon 5 refers to loops beyond"),
    ("loops too short", [cube(loops=box()["loops"][:20])], r"polygon 5 refers to loops beyond the 20"),
    # triangles
    ("triangles out of range", [cube(triangles=np.array([[0, 1, 2], [0, 1, 8]]))],
     r"triangle 1 refers to vertex 8 but there are 8"),
    ("triangles negative", [cube(triangles=np.array([[0, 1, -2]]))], r"triangles holds index -2, out of range"),
    ("triangles (n, 4)", [cube(triangles=np.array([[0, 1, 2, 3]]))],
     r"triangles must have shape \(n, 3\), got \(1, 4\)"),
    ("triangles 1-D", [cube(triangles=np.array([0, 1, 2]))], r"triangles must have shape \(n, 3\), got \(3,\)"),
    ("triangles float", [cube(triangles=np.array([[0.0, 1.0, 2.0]]))], r"triangles must be an array of integers"),
    # empty meshes
    (
        "empty mesh",
        [
            dict(
                name=NAME,
                vertices=np.zeros((0, 3)),
                loop_start=np.zeros(0, np.int64),
                loop_total=np.zeros(0, np.int64),
                loops=np.zeros(0, np.int64),
            )
        ],
        r"mesh has no (vertices|polygons)",
    ),
    ("no vertices", [cube(vertices=np.zeros((0, 3)))], r"mesh has no vertices"),
    (
        "no polygons",
        [cube(loop_start=np.zeros(0, np.int64), loop_total=np.zeros(0, np.int64), loops=np.zeros(0, np.int64))],
        r"mesh has no polygons",
    ),
    # keys
    ("missing vertices", [without("vertices")], r"missing 'vertices'"),
    ("missing loop_start", [without("loop_start")], r"missing 'loop_start'"),
    ("missing loop_total", [without("loop_total")], r"missing 'loop_total'"),
    ("missing loops", [without("loops")], r"missing 'loops'"),
    ("missing name", [without("name")], r"objects\[0\] needs a 'name' string"),
    ("unknown key", [cube(colour="red")], r"unknown key 'colour'"),
    ("misspelt key", [cube(atraction=1.0)], r"unknown key 'atraction'"),
    ("name int", [cube(name=3)], r"objects\[0\] needs a 'name' string"),
    ("name None", [cube(name=None)], r"'name' string"),
    ("name bytes", [cube(name=b"cube")], r"'name' string"),
    ("second object bad name", [box(name="a"), box(name=7)], r"objects\[1\] needs a 'name'"),
    ("duplicate names", [box(name="cube"), box((2, 0, 0), (3, 1, 1), name="cube")], r"'cube' is used twice"),
    # attraction
    ("negative attraction", [cube(attraction=-0.5)], r"attraction must be finite and >= 0"),
    ("NaN attraction", [cube(attraction=math.nan)], r"attraction must be finite"),
    ("Inf attraction", [cube(attraction=math.inf)], r"attraction must be finite"),
    ("string attraction", [cube(attraction="1")], r"attraction must be a number"),
    ("None attraction", [cube(attraction=None)], r"attraction must be a number"),
    # objects themselves
    ("no objects", [], r"the scene has no objects"),
    ("object not a mapping", [5], r"objects\[0\] must be a mapping"),
    ("object None", [None], r"objects\[0\] must be a mapping"),
    ("object a list", [[1, 2, 3]], r"objects\[0\] must be a mapping"),
]

NOT_ABOUT_ONE_OBJECT = {
    "missing name", "name int", "name None", "name bytes", "second object bad name", "duplicate names",
    "no objects", "object not a mapping", "object None", "object a list",
}


@pytest.mark.parametrize(
    "objects, pattern, names_object",
    [(objects, pattern, case not in NOT_ABOUT_ONE_OBJECT) for case, objects, pattern in BAD_OBJECTS],
    ids=[c[0] for c in BAD_OBJECTS],
)
def test_bad_objects_raise_value_error(objects, pattern, names_object):
    with pytest.raises(ValueError, match=pattern) as info:
        cn.analyse_scene(objects)
    if names_object:
        # A problem inside one object names that object.
        assert str(info.value).startswith(f"object '{NAME}': ")


@pytest.mark.parametrize(
    "objects",
    [{"cube": box()}, box(), "cube", 5, None, 1.5, iter([box()])],
    ids=["dict of objects", "one object dict", "str", "int", "None", "float", "iterator"],
)
def test_objects_not_a_sequence(objects):
    with pytest.raises(ValueError, match=r"objects must be a sequence"):
        cn.analyse_scene(objects)


def test_bytes_are_not_an_object_list():
    # bytes is a sequence (of ints), so the complaint may be about its items.
    with pytest.raises(ValueError, match=r"objects( must be a sequence|\[0\] must be a mapping)"):
        cn.analyse_scene(b"cube")


BAD_SETTINGS = [
    (dict(phi_degrees=0), r"phi_degrees"),
    (dict(phi_degrees=90), r"phi_degrees"),
    (dict(phi_degrees=-5), r"phi_degrees"),
    (dict(phi_degrees=120), r"phi_degrees"),
    (dict(phi_degrees=math.nan), r"phi_degrees"),
    (dict(phi_degrees=math.inf), r"phi_degrees"),
    (dict(visibility_use="sometimes"), r"visibility_use must be 'auto', 'dismiss' or 'weight', got 'sometimes'"),
    (dict(visibility_use=""), r"visibility_use"),
    (dict(visibility_use="Dismiss"), r"visibility_use"),
    (dict(hemisphere="sphere"), r"hemisphere must be 'local', 'furniture' or 'scene', got 'sphere'"),
    (dict(hemisphere="FURNITURE"), r"hemisphere"),
    (dict(scene_scale=-1.0), r"scene_scale"),
    (dict(scene_scale=0.0), r"scene_scale"),
    (dict(scene_scale=math.nan), r"scene_scale"),
    (dict(scene_scale=math.inf), r"scene_scale"),
    (dict(visibility_threshold=-0.01), r"visibility_threshold"),
    (dict(visibility_threshold=1.01), r"visibility_threshold"),
    (dict(visibility_threshold=math.nan), r"visibility_threshold"),
    (dict(min_area=-1.0), r"min_area"),
    (dict(min_area=math.nan), r"min_area"),
    (dict(min_area=math.inf), r"min_area"),
    (dict(visibility_rays=-1), r"visibility_rays"),
    (dict(visibility_rays=10**9), r"visibility_rays"),
    (dict(clearance_rays=-1), r"clearance_rays"),
    (dict(weld_tolerance=-1e-6), r"weld_tolerance"),
    (dict(weld_tolerance=math.nan), r"weld_tolerance"),
    (dict(weld_tolerance=0.5), r"weld_tolerance"),
    (dict(threads=-1), r"threads"),
    (dict(threads=5000), r"threads"),
    (dict(min_height_above_floor=-0.1), r"min_height_above_floor"),
    (dict(min_height_above_floor=math.nan), r"min_height_above_floor"),
    (dict(min_height_above_floor=math.inf), r"min_height_above_floor"),
]


@pytest.mark.parametrize("settings, pattern", BAD_SETTINGS, ids=[repr(s) for s, _ in BAD_SETTINGS])
def test_bad_settings_raise_value_error(settings, pattern):
    with pytest.raises(ValueError, match=pattern):
        cn.analyse_scene([box(name=NAME)], **settings)


@pytest.mark.parametrize(
    "settings, pattern",
    [
        (dict(visibility_use=None), "visibility_use"),
        (dict(phi_degrees="10"), "phi_degrees must be a number"),
        (dict(visibility_rays=1.5), "visibility_rays must be a whole number"),
        (dict(threads=1.5), "threads must be a whole number"),
        (dict(hemisphere=3), "hemisphere"),
        (dict(floor_regions=1), "floor_regions must be True or False"),
        (dict(floor_regions="yes"), "floor_regions"),
        (dict(min_height_above_floor="0.1"), "min_height_above_floor must be a number"),
        (dict(no_such_setting=1), "unknown setting 'no_such_setting'"),
    ],
    ids=repr,
)
def test_wrongly_typed_settings_raise_value_error(settings, pattern):
    with pytest.raises(ValueError, match=pattern):
        cn.analyse_scene([box(name=NAME)], **settings)


@pytest.mark.parametrize(
    "settings, pattern",
    [(dict(seed=-1), r"seed must be a whole number in \[0, 2147483647\], got -1"),
     (dict(context="ctx"), r"context must be a clutter_native.Context or None, got 'ctx'")],
    ids=repr,
)
def test_wrongly_typed_keywords_raise_value_error_naming_them(settings, pattern):
    # Checked by the module, not pybind11's conversion, whose TypeError lists the whole signature.
    with pytest.raises(ValueError, match=pattern):
        cn.analyse_scene([box(name=NAME)], **settings)


def test_settings_are_keyword_only():
    with pytest.raises(TypeError):
        cn.analyse_scene([box(name=NAME)], 10.0)


# --- allocation -------------------------------------------------------------------------------

BAD_ALLOCATIONS = [
    ([1.0, -1.0], 3, r"weight 1 is -1.*finite and >= 0"),
    ([np.nan, 1.0], 3, r"weight 0 is nan"),
    ([1.0, np.inf], 3, r"weight 1 is inf"),
    ([-np.inf], 3, r"weight 0 is -inf"),
    ([0.0, 0.0], 3, r"sum to 0"),
    ([], 3, r"sum to 0"),
    (["a", "b"], 3, r"weights must be an array of real numbers"),
    ([1 + 1j], 3, r"weights must be an array of real numbers"),
    (np.array([1, 2], dtype=object), 3, r"weights must be an array of real numbers"),
    ([[1.0, 2.0]], 3, r"weights must be 1-dimensional"),
    (1.0, 3, r"weights must be 1-dimensional"),
]


@pytest.mark.parametrize("weights, total, pattern", BAD_ALLOCATIONS, ids=[p for _, _, p in BAD_ALLOCATIONS])
def test_allocate_counts_bad_weights(weights, total, pattern):
    with pytest.raises(ValueError, match=pattern):
        cn.allocate_counts(weights, total)


@pytest.mark.parametrize("weights, total, pattern", BAD_ALLOCATIONS, ids=[p for _, _, p in BAD_ALLOCATIONS])
def test_allocate_volume_bad_weights(weights, total, pattern):
    with pytest.raises(ValueError, match=pattern):
        cn.allocate_volume(weights, float(total))


@pytest.mark.parametrize("total", [-1, -(2**62)])
def test_allocate_counts_negative_total(total):
    with pytest.raises(ValueError, match=r"total to allocate is negative"):
        cn.allocate_counts([1.0, 2.0], total)


@pytest.mark.parametrize("total", [-1.0, -1e-300, math.nan, math.inf])
def test_allocate_volume_bad_total(total):
    with pytest.raises(ValueError, match=r"volume to allocate must be finite and >= 0"):
        cn.allocate_volume([1.0, 2.0], total)


# --- sample_points --------------------------------------------------------------------------


@pytest.mark.parametrize("region", [1, 2, -1, 10**6])
def test_sample_points_region_out_of_range(region):
    result = cn.analyse_scene([box(name=NAME)])
    with pytest.raises(ValueError, match=rf"region {region} is out of range: there are 1 kept regions"):
        result.sample_points(region, 10)


def test_sample_points_negative_count():
    result = cn.analyse_scene([box(name=NAME)])
    with pytest.raises(ValueError, match=r"count"):
        result.sample_points(0, -1)


def test_sample_points_with_no_kept_regions():
    result = cn.analyse_scene([box(name=NAME)], min_area=10.0)
    assert result.regions == []
    with pytest.raises(ValueError, match=r"region 0 is out of range: there are 0 kept regions"):
        result.sample_points(0, 1)


# --- and afterwards ---------------------------------------------------------------------------


def test_module_still_works_after_all_the_errors():
    # Run last in this file: every error above was raised cleanly and left no broken state.
    for _, objects, _ in BAD_OBJECTS:
        with pytest.raises(ValueError):
            cn.analyse_scene(objects)
    result = cn.analyse_scene([box(name=NAME)], context=cn.Context())
    assert [r.id for r in result.regions] == [(NAME, 1)]
    assert cn.allocate_counts([1, 1, 1], 10).sum() == 10
