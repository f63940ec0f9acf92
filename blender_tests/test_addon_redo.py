"""Redo what is selected: the selected clutter items (or one region's) are placed again on their
own regions, as their own library items, while every other item keeps its matrix bit for bit;
the new ones neither cut into nor float over anything, the user's settings are kept, the panel
says what happened, and one undo brings the old items back."""

import struct

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import panels, redo, scene_state, writing  # noqa: E402
from test_addon_panel import draw_panel  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


def matrix_bytes(obj):
    return struct.pack("16f", *[x for row in obj.matrix_world for x in row])


def augmented(count=24, seed=3):
    parts = helpers.build_demo(count=count, seed=seed)
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    return parts, helpers.clutter_objects()


def free_standing(items):
    """Items nothing else rests on (redoing one that carries others leaves them floating)."""
    return [o for o in items if not redo.rested_on([x for x in items if x is not o], [o])]


def select_only(objs):
    for o in bpy.context.view_layer.objects:
        o.select_set(o in objs)
    bpy.context.view_layer.objects.active = objs[0] if objs else None


def test_redo_of_selected_items_leaves_the_others_bit_identical():
    parts, items = augmented()
    chosen = free_standing(items)[:3]
    assert len(chosen) == 3
    others = {o.name: matrix_bytes(o) for o in items if o not in chosen}
    before = {(o[writing.ITEM_PROP], o["clutter_region"]) for o in chosen}
    old = {o.name: matrix_bytes(o) for o in chosen}
    select_only(chosen)
    settings = scene_state.settings_hash()
    assert bpy.ops.clutter.redo(scope="SELECTED") == {"FINISHED"}
    after = helpers.clutter_objects()
    assert {o.name: matrix_bytes(o) for o in after if o.name in others} == others
    new = [o for o in after if o.name not in others]
    assert len(new) == 3, bpy.context.scene.clutter.last_summary
    # Their own items on their own regions, somewhere new.
    assert {(o[writing.ITEM_PROP], o["clutter_region"]) for o in new} == before
    assert all(old.get(o.name) != matrix_bytes(o) for o in new)
    furniture = list(parts["furniture"].all_objects)
    assert helpers.overlaps(new, furniture + [o for o in after if o not in new]) == []
    assert helpers.floating(new, furniture + [o for o in after if o not in new]) == []
    # The selection is the new items (they replaced the selected ones); nothing else changed.
    assert sorted(o.name for o in bpy.context.selected_objects) == sorted(o.name for o in new)
    assert bpy.context.scene.clutter.last_summary.startswith("Re-placed 3 of 3 items")
    assert scene_state.settings_hash() == settings


def test_redo_of_a_region_replaces_only_its_items_and_a_second_redo_moves_them_again():
    _, items = augmented()
    props = bpy.context.scene.clutter
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    key_of = lambda r: f"{r.object_name}:{r.first_polygon}"  # noqa: E731
    counts = {}
    for o in items:
        counts[o["clutter_region"]] = counts.get(o["clutter_region"], 0) + 1

    def carries_others(key):
        ours = [x for x in items if x["clutter_region"] == key]
        return bool(redo.rested_on([x for x in items if x not in ours], ours))

    props.region_index = next(i for i, r in enumerate(props.regions)
                              if not r.dropped and counts.get(key_of(r), 0) >= 2 and not carries_others(key_of(r)))
    key = key_of(props.regions[props.region_index])
    others = {o.name: matrix_bytes(o) for o in items if o["clutter_region"] != key}
    assert bpy.ops.clutter.redo(scope="REGION") == {"FINISHED"}
    first = {o.name: matrix_bytes(o) for o in helpers.clutter_objects() if o.name not in others}
    assert {o.name: matrix_bytes(o) for o in helpers.clutter_objects() if o.name in others} == others
    assert len(first) == counts[key]
    # All on their own region: a region that only the call's own draw of rays kept took one before.
    assert {o["clutter_region"] for o in helpers.clutter_objects() if o.name not in others} == {key}
    assert bpy.ops.clutter.redo(scope="REGION") == {"FINISHED"}
    second = {o.name: matrix_bytes(o) for o in helpers.clutter_objects() if o.name not in others}
    assert sorted(second.values()) != sorted(first.values())  # a new draw each time


def test_redo_is_one_undo_step():
    _, items = augmented(count=12)
    chosen = free_standing(items)[:2]
    win = bpy.context.window_manager.windows[0]
    area = [a for a in win.screen.areas if a.type == "VIEW_3D"][0]
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        select_only(chosen)
        bpy.ops.ed.undo_push(message="before redo")
        before = {o.name: matrix_bytes(o) for o in helpers.clutter_objects()}
        assert "UNDO" in bpy.types.CLUTTER_OT_redo.bl_options
        assert bpy.ops.clutter.redo("EXEC_DEFAULT", scope="SELECTED") == {"FINISHED"}
        bpy.ops.ed.undo_push(message="Redo")  # as Blender pushes after an UNDO operator (see test_augment)
        assert {o.name: matrix_bytes(o) for o in helpers.clutter_objects()} != before
        bpy.ops.ed.undo()
    assert {o.name: matrix_bytes(o) for o in helpers.clutter_objects()} == before


def test_nothing_selected_or_no_library_is_refused_and_nothing_changes():
    _, items = augmented(count=8)
    before = helpers.scene_hash()
    select_only([])
    with pytest.raises(RuntimeError, match="nothing to redo.*Nothing was changed"):
        bpy.ops.clutter.redo(scope="SELECTED")
    select_only(items[:1])
    bpy.context.scene.clutter.library_collection = None
    with pytest.raises(RuntimeError, match="no library collection is set.*Nothing was changed"):
        bpy.ops.clutter.redo(scope="SELECTED")
    assert helpers.scene_hash() == before


def test_an_item_that_carries_others_is_reported():
    _, items = augmented(count=40, seed=1)
    carriers = [o for o in items if redo.rested_on([x for x in items if x is not o], [o])]
    assert carriers, "no pile at this seed: pick one that makes one"
    select_only(carriers[:1])
    assert bpy.ops.clutter.redo(scope="SELECTED") == {"FINISHED"}
    assert "rested on them and may now float" in bpy.context.scene.clutter.last_summary


def test_the_panel_offers_redo_of_the_selection_and_of_a_region():
    helpers.build_demo(count=5)
    log = draw_panel(panels.CLUTTER_PT_main)
    buttons = [(e[2], e[5].scope) for e in log if e[0] == "operator" and e[1] == "clutter.redo"]
    assert buttons == [("Redo", "SELECTED"), ("Redo Region", "REGION")]
    sources = [e[2] for e in log if e[0] == "prop_enum" and e[1] == "library_source"]
    assert sources == ["COLLECTION", "FOLDER", "CATALOG"]


def test_an_item_whose_region_is_gone_is_left_as_it_was_and_said_so():
    _, items = augmented(count=12)
    chosen = free_standing(items)[:2]
    gone, kept_item = chosen
    name, polygon = gone["clutter_region"].rsplit(":", 1)
    if kept_item["clutter_region"] == gone["clutter_region"]:
        kept_item = next(o for o in free_standing(items) if o["clutter_region"] != gone["clutter_region"])
    from clutter_panel.properties import find_override
    find_override(bpy.data.objects[name], int(polygon), create=True).enabled = False  # the user turns it off
    before = matrix_bytes(gone)
    select_only([gone, kept_item])
    assert bpy.ops.clutter.redo(scope="SELECTED") == {"FINISHED"}
    summary = bpy.context.scene.clutter.last_summary
    assert summary.startswith("Re-placed 1 of 1 items") and "1 left as they were" in summary, summary
    assert f"{gone.name}: its region {name}:{polygon} is no region now" in summary
    assert matrix_bytes(bpy.data.objects[gone.name]) == before
