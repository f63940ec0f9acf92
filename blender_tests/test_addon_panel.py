"""The panel explains itself: region rows named by height and object with weight and visibility,
dismissed rows greyed with their reason as the tooltip, the selected region outlined in the
viewport, the preview recoloured when a row is switched, the tag target named, class paths picked
from the library, and every setting with a tooltip and a unit where it has one."""

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import operators, panels, preview  # noqa: E402
from clutter_panel.core import colors  # noqa: E402
from clutter_panel.core import settings as core_settings  # noqa: E402
from clutter_panel.core.settings import Settings  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


class Recorder:
    """A layout that records what is drawn, with the active flag of the layout it is drawn in."""

    def __init__(self, log, active=True):
        self.log, self.active, self.enabled, self.alert = log, active, True, False
        self.scale_y = 1.0
        self.use_property_split = self.use_property_decorate = False

    def _sub(self, *a, **k):
        return Recorder(self.log, self.active)

    row = column = box = split = _sub

    def separator(self, **k):
        pass

    def label(self, text="", icon="NONE", **k):
        self.log.append(("label", text, icon, self.active))

    def prop(self, data, name, text=None, icon="NONE", **k):
        self.log.append(("prop", name, text, self.active))

    def prop_enum(self, data, name, value, **k):
        self.log.append(("prop_enum", name, value, self.active))

    def operator(self, idname, text="", icon="NONE", **k):
        props = type("OpProps", (), {})()
        self.log.append(("operator", idname, text, icon, self.active, props))
        return props

    def template_list(self, *a, **k):
        self.log.append(("list", a[3]))


def found_regions():
    helpers.build_demo(count=20)
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    return bpy.context.scene.clutter


def draw_row(props, index):
    log = []
    panels.CLUTTER_UL_regions.draw_item(None, bpy.context, Recorder(log), props, props.regions[index], 0,
                                        props, "region_index", index)
    return log


def test_rows_are_named_by_height_and_object_with_weight_and_visibility():
    props = found_regions()
    shelves = sorted((r for r in props.regions if r.object_name == "bookcase"), key=lambda r: r.height)
    assert len(shelves) >= 3 and [r.level for r in shelves] == list(range(1, len(shelves) + 1))
    assert all(r.levels == len(shelves) for r in shelves)
    assert panels.region_name(shelves[1]) == f"bookcase \u00b7 shelf 2 \u00b7 {shelves[1].height:.2f} m"
    assert panels.region_name(shelves[-1]).startswith("bookcase \u00b7 top \u00b7")
    # Heights are above the floor: the desk top stands about 0.75 m up.
    desk = [r for r in props.regions if r.object_name == "desk" and not r.dropped]
    assert desk and 0.6 < max(r.height for r in desk) < 0.9
    i = next(i for i, r in enumerate(props.regions) if not r.dropped)
    log = draw_row(props, i)
    row = props.regions[i]
    name = next(x for x in log if x[0] == "operator")
    assert name[1] == "clutter.region_select"
    assert name[2] == panels.region_short_name(row, panels.row_width(bpy.context))
    assert name[2].startswith(row.object_name)
    assert name[4] is True  # drawn active
    assert name[3] in panels.WEIGHT_ICONS  # the weight's colour chip
    assert ("label", f"{row.visibility:.0%}", "NONE", True) in log
    assert ("prop", "enabled", "", True) in log


def test_dismissed_rows_are_greyed_with_their_reason_as_tooltip():
    props = found_regions()
    i = next(i for i, r in enumerate(props.regions) if r.dropped)
    row = props.regions[i]
    log = draw_row(props, i)
    name = next(x for x in log if x[0] == "operator")
    assert name[4] is False and name[3] == panels.DISMISSED_ICON
    assert not any(x[0] == "prop" and x[1] == "enabled" for x in log)  # no ticked box
    assert ("label", "", "X", True) in log
    tip = operators.CLUTTER_OT_region_select.description(bpy.context, _Index(i))
    assert tip == f"Dismissed: {row.drop_reason}"
    kept = next(j for j, r in enumerate(props.regions) if not r.dropped)
    tip = operators.CLUTTER_OT_region_select.description(bpy.context, _Index(kept))
    assert "m\u00b2" in tip and "weight" in tip and "outline" in tip


class _Index:
    def __init__(self, index):
        self.index = index


def test_a_switched_off_row_is_greyed_and_the_preview_recoloured():
    props = found_regions()
    i = next(i for i, r in enumerate(props.regions) if not r.dropped)
    mesh = bpy.data.objects[preview.OBJECT_NAME].data

    def colours_of(row):
        rows = np.empty(len(mesh.polygons), dtype=np.int32)
        mesh.attributes[preview.INDEX_ATTRIBUTE].data.foreach_get("value", rows)
        rgba = np.empty(len(mesh.loops) * 4, dtype=np.float32)
        mesh.color_attributes[preview.COLOR_ATTRIBUTE].data.foreach_get("color", rgba)
        starts = np.empty(len(mesh.polygons), dtype=np.int32)
        mesh.polygons.foreach_get("loop_start", starts)
        return rgba.reshape(-1, 4)[starts[rows == row]]

    assert not np.allclose(colours_of(i), colors.DISMISSED)
    props.regions[i].enabled = False  # the row's checkbox
    assert np.allclose(colours_of(i), colors.DISMISSED)
    slots = [mesh.materials[k].name for k in {p.material_index for p in mesh.polygons}]
    assert preview.MATERIAL_PREFIX + "dismissed" in slots
    log = draw_row(props, i)
    assert ("prop", "enabled", "", True) in log  # it can be switched on again
    assert next(x for x in log if x[0] == "operator")[4] is False
    props.regions[i].enabled = True
    assert not np.allclose(colours_of(i), colors.DISMISSED)


def test_selecting_a_row_outlines_its_region_in_the_viewport():
    props = found_regions()
    i = next(i for i, r in enumerate(props.regions) if r.object_name == "bookcase")
    assert bpy.ops.clutter.region_select(index=i) == {"FINISHED"}
    assert props.region_index == i
    hl = preview.collection().objects[preview.HIGHLIGHT_NAME]
    assert hl.show_in_front and hl.hide_render and hl.get(preview.MARK)
    src = bpy.data.objects[preview.OBJECT_NAME].data
    rows = np.empty(len(src.polygons), dtype=np.int32)
    src.attributes[preview.INDEX_ATTRIBUTE].data.foreach_get("value", rows)
    assert len(hl.data.polygons) == int((rows == i).sum()) > 0
    assert hl.data.materials[0].diffuse_color[:] == pytest.approx(preview.HIGHLIGHT_COLOUR)
    # The highlight sits over that region: inside the bookcase's bounds.
    book = bpy.data.objects["bookcase"]
    corners = np.array([book.matrix_world @ v.co for v in book.data.vertices])
    z = np.array([v.co.z for v in hl.data.vertices])
    assert corners[:, 2].min() <= z.min() and z.max() <= corners[:, 2].max() + 0.01
    j = next(j for j, r in enumerate(props.regions) if r.object_name == "desk")
    props.region_index = j  # another row: one highlight, now on the desk
    assert [o.name for o in preview.collection().objects].count(preview.HIGHLIGHT_NAME) == 1
    assert len(preview.collection().objects[preview.HIGHLIGHT_NAME].data.polygons) == int((rows == j).sum())


def draw_panel(cls):
    log = []
    cls.draw(type("P", (), {"layout": Recorder(log)})(), bpy.context)
    return log


def test_tags_name_their_target_and_skip_empties():
    helpers.build_demo(count=5)
    desks = bpy.data.collections["Desk"]
    layer = bpy.context.view_layer.layer_collection.children["Furniture"].children["Desk"]
    bpy.context.view_layer.active_layer_collection = layer
    empty = bpy.data.objects.new("RootNode", None)
    desks.objects.link(empty)
    bpy.context.view_layer.objects.active = empty
    log = draw_panel(panels.CLUTTER_PT_tags)
    labels = [x[1] for x in log if x[0] == "label"]
    assert "Tags of collection: Desk" in labels
    assert not any("RootNode" in t for t in labels)  # an empty has no regions to tag
    bpy.context.view_layer.objects.active = bpy.data.objects["desk"]
    labels = [x[1] for x in draw_panel(panels.CLUTTER_PT_tags) if x[0] == "label"]
    assert "Override of object: desk" in labels
    # The add-on's own collections are no tag targets.
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    prev = bpy.context.view_layer.layer_collection.children[preview.COLLECTION_NAME]
    bpy.context.view_layer.active_layer_collection = prev
    labels = [x[1] for x in draw_panel(panels.CLUTTER_PT_tags) if x[0] == "label"]
    assert not any(preview.COLLECTION_NAME in t for t in labels)


def test_class_paths_are_picked_from_the_library():
    helpers.build_demo(count=5)
    props = bpy.context.scene.clutter
    row = props.default_composition.add()
    from clutter_panel import gathering, properties

    paths = gathering.library_class_paths(props)
    assert "stationery/books" in paths and "" not in paths
    choices = properties._class_path_items(row, bpy.context)
    assert [c[0] for c in choices] == [properties.WHOLE] + paths
    row.class_choice = "stationery/books"
    assert row.class_path == "stationery/books" and row.class_choice == "stationery/books"
    log = []
    panels.CLUTTER_UL_composition.draw_item(None, bpy.context, Recorder(log), props, row, 0, props, "", 0)
    assert ("prop", "class_choice", "", True) in log
    row.class_path = "no/such/class"  # typed, or from an older library: shown as text, flagged
    log = []
    panels.CLUTTER_UL_composition.draw_item(None, bpy.context, Recorder(log), props, row, 0, props, "", 0)
    assert ("prop", "class_path", "", True) in log


def test_every_setting_has_its_label_and_a_tooltip_with_its_unit():
    rna = bpy.types.Scene.bl_rna.properties["clutter"].fixed_type.properties
    for name, label in Settings.LABELS.items():
        assert rna[name].name == label, name
        assert rna[name].description == Settings.HELP[name], name
        assert len(rna[name].description) > 30, name
    for spec in core_settings.schema():  # the core's bounds, an open one just inside (32-bit floats)
        for name in core_settings.fields_of(spec):
            if spec["min"] is not None:
                assert rna[name].hard_min == pytest.approx(spec["min"], abs=1e-6), name
                assert (rna[name].hard_min > spec["min"]) == spec["min_open"], name
            if spec["max"] is not None:
                assert rna[name].hard_max == pytest.approx(spec["max"], rel=1e-6), name
                assert (rna[name].hard_max < spec["max"]) == spec["max_open"], name
    for name, unit in (("volume", "m\u00b3"), ("min_area", "m\u00b2"), ("phi_degrees", "degrees"),
                       ("min_height_above_floor", "in m")):
        assert unit in rna[name].description, name
    for name in ("library_collection", "furniture_collection", "output_collection", "library_folder"):
        desc = rna[name].description
        assert desc and not desc.startswith(rna[name].name + ":"), name
    tag = bpy.types.Collection.bl_rna.properties["clutter_tag"].fixed_type.properties
    assert tag["composition_index"].description and tag["attraction"].name == "Attraction"


def test_the_demo_button_is_where_a_new_user_looks():
    log = draw_panel(panels.CLUTTER_PT_main)
    first_op = next(x for x in log if x[0] == "operator")
    assert first_op[1] == "clutter.build_demo"  # before anything else is asked of them
    helpers.build_demo(count=5)
    assert not any(x[0] == "operator" and x[1] == "clutter.build_demo" for x in draw_panel(panels.CLUTTER_PT_main))
    assert any(x[0] == "operator" and x[1] == "clutter.build_demo" for x in draw_panel(panels.CLUTTER_PT_advanced))
    assert "DEFAULT_CLOSED" in panels.CLUTTER_PT_advanced.bl_options


LONG_NAMES = {"bookcase": "painted_wooden_bookcase_with_five_shelves_01", "desk": "painted_wooden_writing_desk_02",
              "chest_of_drawers": "painted_wooden_cabinet_with_drawers_03"}


def test_rows_are_told_apart_at_the_default_width_on_long_names():
    helpers.build_demo(count=20)
    for old, new in LONG_NAMES.items():
        bpy.data.objects[old].name = new  # as real assets are named
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    props = bpy.context.scene.clutter
    width = panels.row_width(bpy.context)  # no region drawing: the default sidebar's width
    assert width == panels.SIDEBAR_PX - panels.ROW_FIXED_PX
    names = {}
    for i, row in enumerate(props.regions):
        text = next(x for x in draw_row(props, i) if x[0] == "operator")[2]
        assert panels.text_width(text) <= width, text
        assert text[:3] == row.object_name[:3], text
        names.setdefault(text, []).append(row.object_name)
    assert all(len(objects) == 1 for objects in names.values()), names  # no two rows read the same
    shelves = sorted((r for r in props.regions if r.object_name == LONG_NAMES["bookcase"]), key=lambda r: r.level)
    assert panels.region_short_name(shelves[-1], width).endswith(" top")
    assert panels.region_short_name(shelves[1], width).endswith(" 2")
    assert panels.shorten(LONG_NAMES["desk"], 12) == "painte\u2026sk_02"  # both ends kept
    # The box below names the selected row in full, wrapped rather than cut.
    props.region_index = props.regions[:].index(shelves[1])
    box = [x for x in draw_panel(panels.CLUTTER_PT_regions) if x[0] == "label"]
    first = next(i for i, x in enumerate(box) if x[2] == "RESTRICT_SELECT_OFF")
    lines = [box[first][1]] + [x[1] for x in box[first + 1:] if x[2] == "BLANK1"]
    assert all(panels.text_width(line) <= 115 for line in lines), lines  # the box's width, with its icon
    assert "".join(lines).replace(" ", "") == panels.region_name(shelves[1]).replace(" ", "")
