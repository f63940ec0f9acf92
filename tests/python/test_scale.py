"""Units and places are the user's: the same desk in millimetres, centimetres or metres (with
scene_scale to match), or 1e6 m from the origin, gets the same clutter, up to scale and offset,
within 1e-4 of the desk's size; and Find Regions answers in the scene's units, as Augment does."""

from __future__ import annotations

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import box

LIBRARY = [
    {"path": "books"},
    {"path": "books/novel", "item": True, "size": (0.15, 0.22, 0.03), "centre_offset": (0, 0, 0.015)},
    {"path": "mugs"},
    {"path": "mugs/mug", "item": True, "size": (0.09, 0.09, 0.1), "centre_offset": (0, 0, 0.05)},
]
DESK_SIZE = 1.2  # m, its longest side
SETTINGS = {"population": (6, 8), "generations": (4, 6), "visibility_rays": 8}


def desk(scale, offset):
    d = box((0.0, 0.0, 0.7), (1.2, 0.6, 0.75), name="desk")
    d["vertices"] = d["vertices"] * scale + np.array([offset, offset, 0.0])
    return d


def placements(scale, offset):
    result = cn.place_clutter([desk(scale, offset)], LIBRARY, count=10, seed=3, scene_scale=scale, **SETTINGS)
    shift = np.array([offset, offset, 0.0])
    return [(p.item_path, (np.asarray(p.position) - shift) / scale, np.asarray(p.rotation),
             np.asarray(p.matrix)[:3, :3] / scale, (np.asarray(p.matrix)[:3, 3] - shift) / scale, p.scale / scale)
            for p in result.placed]


@pytest.fixture(scope="module")
def reference():
    placed = placements(1.0, 0.0)
    assert len(placed) == 10
    return placed


@pytest.mark.parametrize("scale, offset", [
    (0.001, 0.0),
    (0.01, 0.0),
    (100.0, 0.0),
    (1000.0, 0.0),
    (1.0, 1e6),
    (1.0, -1e6),
    (100.0, 1e6),
], ids=["0.001", "0.01", "centimetres-as-100", "millimetres-as-1000", "offset 1e6", "offset -1e6",
        "centimetres at 1e6"])
def test_the_same_clutter_up_to_scale_and_offset(reference, scale, offset):
    moved = placements(scale, offset)
    assert [p[0] for p in moved] == [p[0] for p in reference]
    error = max(np.max(np.abs(a[1] - b[1])) for a, b in zip(moved, reference))
    assert error < 1e-4 * DESK_SIZE, f"poses differ by {error:.2e} m (notional)"
    # The same turn (a quaternion and its negation are one turn) and the same matrix.
    for a, b in zip(moved, reference):
        assert min(np.max(np.abs(a[2] - b[2])), np.max(np.abs(a[2] + b[2]))) < 1e-4
        assert np.max(np.abs(a[3] - b[3])) < 1e-4
        assert np.max(np.abs(a[4] - b[4])) < 1e-4 * DESK_SIZE
        assert a[5] == pytest.approx(b[5], rel=1e-12)  # world size over library size, per scene unit


@pytest.mark.parametrize("scale, offset", [(100.0, 0.0), (0.001, 1e3)])
def test_find_regions_answers_in_the_scenes_units(scale, offset):
    metres = cn.analyse_scene([desk(1.0, 0.0)], seed=1, visibility_rays=8)
    scene = cn.analyse_scene([desk(scale, offset)], seed=1, scene_scale=scale, visibility_rays=8)
    shift = np.array([offset, offset, 0.0])
    assert [r.id for r in scene.regions] == [r.id for r in metres.regions] == [("desk", 1)]
    a, b = metres.regions[0], scene.regions[0]
    assert b.area == pytest.approx(a.area * scale ** 2, rel=1e-9)
    assert b.weight == pytest.approx(a.weight, rel=1e-9)
    np.testing.assert_allclose((b.centroid - shift) / scale, a.centroid, atol=1e-9)
    np.testing.assert_allclose((b.bounds_max - shift) / scale, a.bounds_max, atol=1e-9)
    np.testing.assert_allclose((b.boundary_loops[0] - shift) / scale, a.boundary_loops[0], atol=1e-9)
    assert b.plane_offset == pytest.approx(float(np.dot(b.normal, b.centroid)), abs=1e-9 * scale)
    assert b.plane_offset == pytest.approx(a.plane_offset * scale + float(np.dot(b.normal, shift)), abs=1e-9 * scale)
    assert scene.floor_level == pytest.approx(metres.floor_level * scale, abs=1e-9 * scale)
    points = (scene.sample_points(0, 200, seed=2) - shift) / scale
    assert points[:, 0].min() >= -1e-6 and points[:, 0].max() <= 1.2 + 1e-6
    assert points[:, 1].min() >= -1e-6 and points[:, 1].max() <= 0.6 + 1e-6
    np.testing.assert_allclose(points[:, 2], 0.75, atol=1e-6)
