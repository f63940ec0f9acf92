"""analyse_scene's settings on multi-object scenes: occlusion and hemispheres, attraction, the area
threshold, weighting modes, clearance, phi."""

from __future__ import annotations

import math

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import BOX_TOP, box, merge


def by_id(regions):
    return {r.id: r for r in regions}


# --- a closed box with a shelf inside -------------------------------------------------------


def _walls():
    return box((0, 0, 0), (2, 2, 2), name="walls")


def _shelf():
    return box((0.05, 0.05, 0.95), (1.95, 1.95, 1.0), name="shelf")


@pytest.mark.parametrize("hemisphere", [None, "furniture", "scene"], ids=["default", "furniture", "scene"])
def test_shelf_inside_a_closed_box_is_dismissed_for_visibility(hemisphere):
    # Two objects: the shelf is hidden by the walls of the other object. With the "scene"
    # hemisphere every viewpoint lies outside the box; the "furniture" one (the default) must
    # also see the walls around the shelf as part of the same piece of furniture.
    kwargs = {} if hemisphere is None else {"hemisphere": hemisphere}
    result = cn.analyse_scene([_walls(), _shelf()], **kwargs)
    kept = by_id(result.regions)
    dropped = by_id(result.dropped)

    assert list(kept) == [("walls", BOX_TOP)], result.regions
    top = kept[("walls", BOX_TOP)]
    assert top.area == pytest.approx(4.0)
    assert top.centroid[2] == pytest.approx(2.0)
    assert top.visibility > 0.9

    assert list(dropped) == [("shelf", BOX_TOP)], result.dropped
    shelf = dropped[("shelf", BOX_TOP)]
    assert shelf.object_index == 1
    assert shelf.visibility < 0.1
    assert shelf.weight == 0.0
    assert shelf.drop_reason is not None and "visibility" in shelf.drop_reason


def test_a_room_shell_does_not_hide_the_furniture_inside_it():
    # An inward-facing room box much larger than the table is not part of the table's furniture.
    room = box((0, 0, 0), (10, 10, 3), name="room")
    room["loops"] = room["loops"].reshape(6, 4)[:, ::-1].ravel().copy()
    table = box((4, 4, 0), (5, 5, 0.7), name="table")
    kept = by_id(cn.analyse_scene([room, table]).regions)
    assert ("table", BOX_TOP) in kept
    assert kept[("table", BOX_TOP)].visibility > 0.9


def test_shelf_inside_a_closed_cabinet_object_is_dismissed():
    # The same geometry as one piece of furniture, with the default "furniture" hemisphere.
    cabinet = merge("cabinet", _walls(), _shelf())
    result = cn.analyse_scene([cabinet])
    (top,) = result.regions
    assert top.id == ("cabinet", BOX_TOP)
    (shelf,) = result.dropped
    assert shelf.id == ("cabinet", 6 + BOX_TOP)
    assert "visibility" in shelf.drop_reason


def test_a_scene_where_everything_is_dropped_warns():
    result = cn.analyse_scene([_walls(), _shelf()], hemisphere="scene", min_area=100.0)
    assert result.regions == []
    assert len(result.dropped) == 2
    assert result.warnings and any("no region" in w for w in result.warnings)
    with pytest.raises(ValueError, match="out of range"):
        result.sample_points(0, 1)


# --- attraction -------------------------------------------------------------------------------


def test_attraction_scales_weights():
    tables = [
        box((0, 0, 0), (1, 1, 0.7), name="table_a", attraction=1.0),
        box((5, 0, 0), (6, 1, 0.7), name="table_b", attraction=0.5),
    ]
    result = cn.analyse_scene(tables, visibility_use="dismiss")
    kept = by_id(result.regions)
    assert kept[("table_a", BOX_TOP)].weight == pytest.approx(1.0)
    assert kept[("table_b", BOX_TOP)].weight == pytest.approx(0.5)


def test_attraction_defaults_to_one_and_accepts_ints():
    tables = [
        box((0, 0, 0), (1, 1, 0.7), name="table_a"),
        box((5, 0, 0), (6, 1, 0.7), name="table_b", attraction=2),
    ]
    kept = by_id(cn.analyse_scene(tables, visibility_use="dismiss").regions)
    assert kept[("table_a", BOX_TOP)].weight == pytest.approx(1.0)
    assert kept[("table_b", BOX_TOP)].weight == pytest.approx(2.0)


@pytest.mark.parametrize("value", [np.float32(0.5), np.float64(0.5), np.int64(2)], ids=repr)
def test_numpy_scalar_attraction_is_accepted(value):
    tables = [
        box((0, 0, 0), (1, 1, 0.7), name="table_a"),
        box((5, 0, 0), (6, 1, 0.7), name="table_b", attraction=value),
    ]
    kept = by_id(cn.analyse_scene(tables, visibility_use="dismiss").regions)
    assert kept[("table_b", BOX_TOP)].weight == pytest.approx(float(value))


def test_zero_attraction_drops_the_region():
    result = cn.analyse_scene([box(name="cube", attraction=0.0)])
    assert result.regions == []
    (region,) = result.dropped
    assert "attraction" in region.drop_reason


# --- the area threshold ----------------------------------------------------------------------


@pytest.mark.parametrize("scene_scale", [1.0, 2.0, 0.1])
def test_min_area_times_scene_scale_squared_is_the_threshold(scene_scale):
    threshold = 0.25  # notional
    side = math.sqrt(threshold) * scene_scale  # a square of exactly the threshold area

    def square_box(name, factor):
        s = side * math.sqrt(factor)
        return box((0, 0, 0), (s, s, s), name=name)

    below = cn.analyse_scene([square_box("small", 1 - 1e-6)], min_area=threshold, scene_scale=scene_scale)
    above = cn.analyse_scene([square_box("large", 1 + 1e-6)], min_area=threshold, scene_scale=scene_scale)

    assert below.regions == []
    (dropped,) = below.dropped
    assert dropped.id == ("small", BOX_TOP)
    assert dropped.area < threshold * scene_scale**2
    assert "area" in dropped.drop_reason

    (kept,) = above.regions
    assert kept.id == ("large", BOX_TOP)
    assert kept.area > threshold * scene_scale**2
    assert kept.drop_reason is None


def test_min_area_zero_keeps_tiny_regions():
    result = cn.analyse_scene([box((0, 0, 0), (1e-3, 1e-3, 1e-3), name="crumb")], min_area=0.0)
    (region,) = result.regions
    assert region.area == pytest.approx(1e-6)


# --- visibility in weights, clearance --------------------------------------------------------


def _table_under_plate():
    return [
        box((0, 0, 0), (1, 1, 0.5), name="table"),
        box((-0.2, -1, 1.0), (0.6, 2, 1.05), name="plate"),
    ]


@pytest.mark.parametrize(
    "use, rays, weighted",
    [("dismiss", 64, False), ("weight", 16, True), ("auto", 16, False), ("auto", 64, True)],
)
def test_visibility_use_modes(use, rays, weighted):
    result = cn.analyse_scene(_table_under_plate(), visibility_use=use, visibility_rays=rays)
    kept = by_id(result.regions)
    table, plate = kept[("table", BOX_TOP)], kept[("plate", BOX_TOP)]
    largest = max(table.area, plate.area)
    assert 0.1 <= table.visibility < 1.0  # partly under the plate
    assert plate.visibility == pytest.approx(1.0)
    for r in (table, plate):
        expected = r.area / largest * (r.visibility if weighted else 1.0)
        assert r.weight == pytest.approx(expected, rel=1e-12)


def test_clearance_is_the_most_free_height_above_the_region():
    kept = by_id(cn.analyse_scene(_table_under_plate()).regions)
    # The plate covers 0.6 of the table's width: the rest is open (the job's region map keeps
    # the free height per cell).
    assert kept[("table", BOX_TOP)].clearance == float("inf")
    assert kept[("plate", BOX_TOP)].clearance == float("inf")
    # Over all of it, the plate's underside is 0.5 above the table top.
    covered = [box((0, 0, 0), (1, 1, 0.5), name="table"), box((-0.2, -1, 1.0), (1.2, 2, 1.05), name="plate")]
    assert by_id(cn.analyse_scene(covered).regions)[("table", BOX_TOP)].clearance == pytest.approx(0.5, abs=1e-4)


def test_visibility_threshold_one_keeps_only_fully_visible_regions():
    result = cn.analyse_scene(_table_under_plate(), visibility_threshold=1.0)
    assert [r.id for r in result.regions] == [("plate", BOX_TOP)]
    (table,) = result.dropped
    assert "visibility" in table.drop_reason


@pytest.mark.parametrize("hemisphere", ["local", "furniture", "scene"])
def test_every_hemisphere_mode_runs(hemisphere):
    kept = by_id(cn.analyse_scene(_table_under_plate(), hemisphere=hemisphere).regions)
    assert set(kept) == {("table", BOX_TOP), ("plate", BOX_TOP)}


def test_phi_selects_sloped_faces():
    # A quad tilted 20 degrees: a region for phi 30, none for phi 10.
    t = math.tan(math.radians(20))
    ramp = dict(
        name="ramp",
        vertices=np.array([[0, 0, 0], [1, 0, t], [1, 1, t], [0, 1, 0]], dtype=np.float64),
        loop_start=np.array([0]),
        loop_total=np.array([4]),
        loops=np.array([0, 1, 2, 3]),
    )
    (region,) = cn.analyse_scene([ramp], phi_degrees=30).regions
    assert math.degrees(math.acos(region.normal[2])) == pytest.approx(20)
    assert cn.analyse_scene([ramp], phi_degrees=10).regions == []
