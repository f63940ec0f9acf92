"""Find Regions: on the demo scene and on real furniture models; the preview; overrides; Augment's weights."""

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import gathering, preview  # noqa: E402
from clutter_panel.core import colors  # noqa: E402
from clutter_panel.properties import find_override  # noqa: E402


pytestmark = pytest.mark.usefixtures("addon_enabled")


def rows_by(props, name):
    return [r for r in props.regions if r.object_name == name]


def preview_face_colours():
    obj = bpy.data.objects[preview.OBJECT_NAME]
    me = obj.data
    col = me.color_attributes[preview.COLOR_ATTRIBUTE]
    rgba = np.empty(len(col.data) * 4, dtype=np.float32)
    col.data.foreach_get("color", rgba)
    rgba = rgba.reshape(-1, 4)
    idx = np.empty(len(me.polygons), dtype=np.int32)
    me.attributes[preview.INDEX_ATTRIBUTE].data.foreach_get("value", idx)
    starts = np.empty(len(me.polygons), dtype=np.int32)
    me.polygons.foreach_get("loop_start", starts)
    return idx, rgba[starts]


def test_find_regions_on_demo_scene():
    # The lowest drawer's bottom lies 6 cm up: keep low surfaces, so that visibility judges it.
    helpers.build_demo(visibility_rays=64, min_height_above_floor=0.0)
    furniture = list(bpy.data.collections["Furniture"].all_objects)
    before = helpers.scene_hash(set(furniture))
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    assert helpers.scene_hash(set(furniture)) == before  # furniture is never modified
    props = bpy.context.scene.clutter
    kept = [r for r in props.regions if not r.dropped]
    names = {r.object_name for r in kept}
    assert {"desk", "bookcase", "coffee_table", "sofa", "chest_of_drawers"} <= names
    assert not {"floor", "wall_back", "wall_left"} & {r.object_name for r in props.regions}
    desk = max(rows_by(props, "desk"), key=lambda r: r.area)
    assert desk.area == pytest.approx(1.4 * 0.7, rel=0.02) and not desk.dropped
    # Drawer bottoms are inside the closed carcass: dismissed for visibility.
    for i in (1, 2, 3):
        bottoms = [r for r in rows_by(props, f"chest_drawer_{i}") if r.area > 0.2]
        assert len(bottoms) == 1 and bottoms[0].dropped and "visib" in bottoms[0].drop_reason
    # The bookcase's open shelves are kept, with their limited clearance.
    shelves = [r for r in rows_by(props, "bookcase") if r.area > 0.2 and not r.dropped]
    assert len(shelves) == 5
    assert sorted(r.clearance for r in shelves)[0] == pytest.approx(0.38, abs=0.02)

    # The preview: one face per region polygon, coloured green (best) to red, grey when dismissed.
    idx, face_rgba = preview_face_colours()
    assert set(idx) == set(range(len(props.regions)))
    best = max(range(len(props.regions)), key=lambda i: props.regions[i].weight)
    assert tuple(face_rgba[idx == best][0]) == pytest.approx(colors.weight_color(1.0))
    for i, r in enumerate(props.regions):
        if r.dropped:
            assert tuple(face_rgba[idx == i][0]) == pytest.approx(colors.DISMISSED)
    # It shows in solid mode and, when the CLI asks (preview.set_rendered), in renders: material
    # colours per bucket, and a colour attribute. F12 renders leave it out.
    obj = bpy.data.objects[preview.OBJECT_NAME]
    assert obj.data.color_attributes.active_color.name == preview.COLOR_ATTRIBUTE
    assert all(m.name.startswith(preview.MATERIAL_PREFIX) for m in obj.data.materials)
    assert obj.hide_render
    # And it is never furniture.
    furn, _ = gathering.gather_furniture(bpy.context.scene, bpy.context.view_layer, props)
    assert obj not in furn
    # Hiding it removes it all.
    bpy.ops.clutter.clear_regions()
    assert preview.OBJECT_NAME not in bpy.data.objects
    assert not [m for m in bpy.data.materials if m.name.startswith(preview.MATERIAL_PREFIX)]


def test_region_overrides_survive_a_rerun():
    helpers.build_demo(visibility_rays=64)
    bpy.ops.clutter.find_regions()
    props = bpy.context.scene.clutter
    i = max(range(len(props.regions)), key=lambda k: props.regions[k].area if props.regions[k].object_name == "desk"
            else -1)
    row = props.regions[i]
    key = (row.object_name, row.first_polygon)
    row.enabled = False
    desk = bpy.data.objects["desk"]
    o = find_override(desk, key[1])
    assert o is not None and not o.enabled  # stored on the furniture object, by the region's stable id
    o.weight_scale = 0.5
    o.use_composition = True
    c = o.composition.add()
    c.class_path, c.weight = "stationery/pens", 1.0
    props.phi_degrees = 5.0  # re-run with other settings
    bpy.ops.clutter.find_regions()
    rows = [r for r in props.regions if (r.object_name, r.first_polygon) == key]
    assert len(rows) == 1 and not rows[0].enabled
    idx, face_rgba = preview_face_colours()
    j = list(props.regions).index(rows[0])
    assert tuple(face_rgba[idx == j][0]) == pytest.approx(colors.DISMISSED)  # marked as switched off
    tags = gathering.gather_tags(bpy.context.scene, props, [desk])
    assert {"object": "desk", "polygon": key[1], "enabled": False, "weight_scale": 0.5,
            "composition": {"stationery/pens": 1.0}} in tags["regions"]
    # Re-enable from the list; the override object stays, switched on.
    rows[0].enabled = True
    assert find_override(desk, key[1]).enabled


def test_find_regions_reports_missing_furniture():
    helpers.setup_addon()
    with pytest.raises(RuntimeError, match="no furniture"):  # self.report ERROR from a script
        bpy.ops.clutter.find_regions()


def test_find_regions_on_real_furniture(assets_dir):
    furniture = helpers.import_furniture(
        assets_dir, {"office_desk": (0, 0, 0), "medieval_bookcase": (2.0, 0, 0), "chest_of_drawers_01": (4.0, 0, 0)})
    props = bpy.context.scene.clutter
    props.furniture_collection = furniture
    props.visibility_rays = 64
    bpy.context.view_layer.update()
    before = helpers.scene_hash(set(furniture.all_objects))
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    assert helpers.scene_hash(set(furniture.all_objects)) == before
    kept = [r for r in props.regions if not r.dropped]
    desk_top = [r for r in kept if r.object_name == "office_desk" and r.area > 1.0]
    assert len(desk_top) == 1
    shelves = [r for r in kept if r.object_name == "medieval_bookcase" and r.area > 0.2]
    assert len(shelves) == 4
    chest_top = [r for r in kept if r.object_name == "chest_of_drawers_01" and r.area > 0.3]
    assert len(chest_top) == 1
    for d in ("drawer_01", "drawer_02", "drawer_03"):
        assert not [r for r in kept if r.object_name == d and r.area > 0.1], d
        assert [r for r in props.regions if r.object_name == d and r.dropped and "visib" in r.drop_reason]
    assert preview.OBJECT_NAME in bpy.data.objects


def test_find_regions_shows_the_weights_augment_uses():
    # A tagged collection of F_A = 2 and region overrides: the panel's list must show the weights
    # the core allocates by, not a Python copy of the arithmetic (F_A once, overrides once).
    helpers.build_demo(count=4, visibility_rays=64)
    props = bpy.context.scene.clutter
    bpy.data.collections["Desk"].clutter_tag.attraction = 2.0
    bpy.ops.clutter.find_regions()
    # Polygon numbers, not rows: Find Regions rebuilds the list.
    shelves = [r.first_polygon for r in sorted((r for r in props.regions if r.object_name == "bookcase"
                                                and not r.dropped), key=lambda r: -r.area)]
    find_override(bpy.data.objects["bookcase"], shelves[0], create=True).weight_scale = 0.5
    find_override(bpy.data.objects["bookcase"], shelves[1], create=True).enabled = False
    bpy.ops.clutter.find_regions()
    shown = {(r.object_name, r.first_polygon): r.weight for r in props.regions if not r.dropped}
    shown_dropped = {(r.object_name, r.first_polygon) for r in props.regions if r.dropped}
    job = helpers.run_job()
    assert job.error is None
    analysis = job.result.analysis
    used = {r.id: r.weight for r in analysis.regions}
    assert shown == pytest.approx(used, rel=1e-6)  # the list holds single-precision floats
    # The obstacles' (walls', floor's) dropped regions are not listed; every other one is.
    _, obstacles = gathering.gather_furniture(bpy.context.scene, bpy.context.view_layer, props)
    assert shown_dropped == {r.id for r in analysis.dropped if r.object_name not in {o.name for o in obstacles}}
    assert ("bookcase", shelves[1]) in shown_dropped
    # F_A = 2 doubles the desk top's weight once against an F_A of 1.
    desk_top = max((r for r in analysis.regions if r.object_name == "desk"), key=lambda r: r.area)
    bpy.data.collections["Desk"].clutter_tag.attraction = 1.0
    bpy.ops.clutter.find_regions()
    single = next(r.weight for r in props.regions if (r.object_name, r.first_polygon) == desk_top.id)
    assert desk_top.weight == pytest.approx(2 * single, rel=1e-6)


def test_a_collection_tag_composition_warning_is_given_once():
    helpers.build_demo(count=2)
    chest = bpy.data.collections["Chest of Drawers"]
    assert len(chest.all_objects) > 1  # a carcass and its drawers share the tag
    for row in chest.clutter_tag.composition:
        row.weight *= 2
    job = helpers.run_job()
    assert job.error is None
    job.finish()
    normalised = [w for w in job.warnings if "normalised" in w]
    assert len(normalised) == 1, job.warnings
    assert "collection 'Chest of Drawers'" in normalised[0]
