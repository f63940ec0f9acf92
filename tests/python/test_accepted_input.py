"""The input forms analyse_scene accepts: float and integer dtypes, lists, strided and byteswapped
arrays, given or omitted triangles, any mapping or sequence. (What it refuses: test_invalid_input.py.)"""

from __future__ import annotations

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import BOX_TOP, box, box_triangles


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
