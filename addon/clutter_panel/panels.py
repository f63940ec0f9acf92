"""The N-panel: View3D > Sidebar > Clutter."""

from __future__ import annotations

from typing import Optional

import bpy

from . import gathering, native, preview, properties, regions, scene_io
from .core import capacity as core_capacity
from .core import settings as core_settings
from .core import variation as core_variation

WARNINGS_SHOWN = 3  # the last run's warnings in the panel; all of them are in the Info editor


class ClutterPanelMixin:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Clutter"


def module_problem():
    """The message to show when the native module cannot be loaded, else None."""
    try:
        native.load()
    except ImportError as exc:
        return str(exc)
    return None


def region_name(row) -> str:
    """A region row's name: its object, which of the object's regions it is, and its height."""
    if row.levels <= 1:
        where = ""
    elif row.level == row.levels:
        where = " \u00b7 top"
    else:
        where = f" \u00b7 shelf {row.level}"
    return f"{row.object_name}{where} \u00b7 {row.height:.2f} m"


# The region list's row at UI scale 1, in pixels: what the sidebar's tabs and margins, the list's
# scroll bar, the row's checkbox, colour chip and visibility column take (measured on screenshots of
# the default sidebar), the sidebar's width when no region is drawing (tests), and the UI font's size.
ROW_FIXED_PX, SIDEBAR_PX, FONT_PX = 162, 229, 11
VISIBILITY_UNITS = 1.6  # the visibility column's width in UI units, enough for "100%"


def row_width(context) -> float:
    """The pixels a region row's name has at UI scale 1 in the sidebar as it is now."""
    region = getattr(context, "region", None)
    scale = context.preferences.system.ui_scale or 1.0  # 0 in background mode
    width = region.width / scale if region is not None and region.type == "UI" else SIDEBAR_PX
    return max(width - ROW_FIXED_PX, 40.0)


def text_width(text: str) -> float:
    """``text``'s width in the UI font at scale 1, in pixels."""
    import blf

    blf.size(0, FONT_PX)
    return blf.dimensions(0, text)[0]


def shorten(text: str, chars: int) -> str:
    """``text`` in at most ``chars`` characters, its middle cut: asset names differ at both ends
    (painted_wooden_cabinet_01, _02)."""
    if len(text) <= chars:
        return text
    head = chars // 2
    return text[:head] + "\u2026" + text[len(text) - (chars - 1 - head):]


def region_short_name(row, width: float = 1e9) -> str:
    """A region row's name in the list, in ``width`` pixels: its object, shortened in the middle, then
    which of the object's regions it is (what tells an object's shelves apart); the height and the
    full name are in the box below."""
    level = "" if row.levels <= 1 else (" top" if row.level == row.levels else f" {row.level}")
    chars = len(row.object_name)
    while chars > 3 and text_width(shorten(row.object_name, chars) + level) > width:
        chars -= 1
    return shorten(row.object_name, chars) + level


def region_visibility(row) -> str:
    """A row's visibility as the list shows it: the share of its rays that saw it."""
    return "\u2013" if row.visibility < 0 else f"{row.visibility:.0%}"


# The legend's and the rows' colour chips, red (least weight) to green (most), as in the preview.
WEIGHT_ICONS = ("SEQUENCE_COLOR_01", "SEQUENCE_COLOR_02", "SEQUENCE_COLOR_03", "SEQUENCE_COLOR_04")
DISMISSED_ICON = "SEQUENCE_COLOR_09"


def weight_icon(row, max_weight: float) -> str:
    """The colour chip of a row: its weight's share of the largest, or grey when it is off."""
    if row.dropped or not row.enabled:
        return DISMISSED_ICON
    t = row.weight / max_weight if max_weight > 0 else 0.0
    return WEIGHT_ICONS[min(int(t * len(WEIGHT_ICONS)), len(WEIGHT_ICONS) - 1)]


def switched_off(row) -> bool:
    """A region the user turned off (its checkbox can turn it on again), not one the analysis dropped."""
    return not row.enabled or row.drop_reason.endswith("by a region override")


class CLUTTER_UL_composition(bpy.types.UIList):
    """Class shares: a class of the library (picked from its classes) and its share."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        known = gathering.library_class_paths(context.scene.clutter)
        if known and (not item.class_path or item.class_path in known):
            row.prop(item, "class_choice", text="")
        else:  # no library to pick from yet, or a path it does not have: the text, flagged
            sub = row.row(align=True)
            sub.alert = bool(known) and bool(item.class_path)
            sub.prop(item, "class_path", text="", icon="OUTLINER_COLLECTION")
        row.prop(item, "weight", text="")


class CLUTTER_UL_regions(bpy.types.UIList):
    """The regions of the last Find Regions: name, weight (the colour chip, as in the viewport) and
    visibility; dismissed rows greyed, their reason in the name's tooltip."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        if item.dropped and not switched_off(item):
            row.label(text="", icon="X")  # dismissed by the analysis: no switch to offer
        else:
            row.prop(item, "enabled", text="")
        max_w = max((r.weight for r in data.regions if not r.dropped), default=1.0)
        sub = row.row(align=True)
        sub.active = item.enabled and not item.dropped
        sub.operator("clutter.region_select", text=region_short_name(item, row_width(context)), emboss=False,
                     icon=weight_icon(item, max_w)).index = index
        vis = sub.row(align=True)
        vis.ui_units_x = VISIBILITY_UNITS  # a fixed column: "100%" is never cut to "1..."
        vis.alignment = "RIGHT"
        vis.label(text=region_visibility(item))


def _composition_list(layout, data, prop, index_prop, target, list_id):
    row = layout.row()
    row.template_list("CLUTTER_UL_composition", list_id, data, prop, data, index_prop, rows=2)
    col = row.column(align=True)
    col.operator("clutter.composition_add", icon="ADD", text="").target = target
    col.operator("clutter.composition_remove", icon="REMOVE", text="").target = target


def _labels(layout, text, icon="NONE", width=24):
    """Wrapped lines of ``text``, the first with ``icon``: the sidebar cuts long labels."""
    for i, line in enumerate(_wrap(text, width)):
        layout.label(text=line, icon=icon if i == 0 else "BLANK1")


def _library_set(props) -> bool:
    if props.library_source == "CATALOG":
        return bool(props.asset_library or props.asset_catalog)
    return props.library_collection is not None if props.library_source == "COLLECTION" else bool(props.library_folder)


LIBRARY_HINTS = {
    "COLLECTION": "New here? Try the demo:",  # what a new user sees first: the demo sets a library
    "FOLDER": "Pick a folder of models below: its sub-folders are the classes",
    "CATALOG": "Pick an asset library and a catalog below (empty: this file's own assets)",
}


def library_hint(props) -> Optional[str]:
    """What the top of the panel suggests while the chosen source names no library, else None."""
    return None if _library_set(props) else LIBRARY_HINTS[props.library_source]


class CLUTTER_PT_main(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Clutter"
    bl_idname = "CLUTTER_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        problem = module_problem()
        if problem:
            box = layout.box()
            box.alert = True
            box.label(text="Native module not loaded:", icon="ERROR")
            for line in _wrap(problem, 24):
                box.label(text=line)
        hint = library_hint(props)
        if hint is not None:
            box = layout.box()
            _labels(box, hint, "INFO")
            if props.library_source == "COLLECTION":
                box.operator("clutter.build_demo", icon="HOME")

        # Collection wider than the others, so that its name is not cut at the default width.
        split = layout.split(factor=0.4, align=True)
        split.prop_enum(props, "library_source", "COLLECTION")
        row = split.row(align=True)
        row.prop_enum(props, "library_source", "FOLDER")
        row.prop_enum(props, "library_source", "CATALOG")
        col = layout.column()
        col.use_property_split = True
        col.use_property_decorate = False
        if props.library_source == "COLLECTION":
            col.prop(props, "library_collection")
        elif props.library_source == "FOLDER":
            col.prop(props, "library_folder")
        else:
            col.prop(props, "asset_library")
            col.prop(props, "asset_catalog_choice")
        col.prop(props, "furniture_collection")
        col.prop(props, "output_collection")

        col = layout.column(align=True)
        col.row(align=True).prop(props, "amount_mode", expand=True)
        col.prop(props, "count" if props.amount_mode == "COUNT" else "volume")
        _draw_settings(col, props, "run")

        col = layout.column(align=True)
        col.enabled = problem is None and not props.running
        col.scale_y = 1.3
        row = col.row(align=True)
        row.operator("clutter.find_regions", icon="VIEWZOOM")
        row.operator("clutter.clear_regions", icon="HIDE_ON", text="")
        row = col.row(align=True)
        row.operator("clutter.augment", icon="PLAY")
        row.operator("clutter.clear", icon="TRASH", text="")
        row = col.row(align=True)
        row.scale_y = 1 / 1.3
        row.operator("clutter.redo", icon="FILE_REFRESH", text="Redo").scope = "SELECTED"
        row.operator("clutter.redo", text="Redo Region").scope = "REGION"
        if props.running:
            # Blender adds ": 18%" to the text: the stage alone, or the label reads "18% (0.18".
            layout.prop(props, "progress_percent", text=props.status or "Running", slider=True)
            layout.label(text="Esc cancels; undo waits", icon="CANCEL")
        if props.last_summary:
            _labels(layout, props.last_summary, "INFO")
        warnings = props.last_warnings.splitlines()
        for w in warnings[:WARNINGS_SHOWN]:
            _labels(layout, w, "ERROR")
        if len(warnings) > WARNINGS_SHOWN:
            layout.label(text=f"and {len(warnings) - WARNINGS_SHOWN} more (Info editor)", icon="BLANK1")
        if props.region_summary:
            _labels(layout, props.region_summary, "SNAP_FACE")
        if props.amount_mode == "COUNT" and not props.running:
            shortfall = core_capacity.shortfall(props.count, regions.known_capacity(props))
            if shortfall:
                _labels(layout, shortfall, "ERROR")


class CLUTTER_PT_regions(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Regions"
    bl_parent_id = "CLUTTER_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        if not len(props.regions):
            _labels(layout, "Find Regions lists the surfaces that can take clutter here.", "INFO")
            return
        row = layout.row(align=True)  # the preview's colours
        row.label(text="most", icon=WEIGHT_ICONS[-1])
        row.label(text="least", icon=WEIGHT_ICONS[0])
        row.label(text="off", icon=DISMISSED_ICON)
        layout.template_list("CLUTTER_UL_regions", "", props, "regions", props, "region_index", rows=5)
        if not (0 <= props.region_index < len(props.regions)):
            return
        item = props.regions[props.region_index]
        box = layout.box()
        _labels(box, region_name(item), "RESTRICT_SELECT_OFF")  # wrapped: a long object name is not cut
        if item.dropped:
            _labels(box, f"Dismissed: {item.drop_reason}", "ERROR")
        clear = "free" if item.clearance > 1e30 else ("\u2013" if item.clearance < 0 else f"{item.clearance:.2f} m")
        col = box.column(align=True)
        col.label(text=f"Area {item.area:.3f} m\u00b2")
        col.label(text=f"Weight {item.weight:.2f}, seen {region_visibility(item)}")
        col.label(text=f"Clearance {clear}")
        from .properties import find_override
        o = find_override(bpy.data.objects.get(item.object_name), item.first_polygon)
        if o is not None:
            box.prop(o, "weight_scale")
            box.prop(o, "use_composition")
            if o.use_composition:
                _composition_list(box, o, "composition", "composition_index", "REGION", "region")
            box.operator("clutter.region_override_clear", icon="LOOP_BACK")
        else:
            box.operator("clutter.composition_add", text="Own Composition", icon="ADD").target = "REGION"


def tag_collection(context):
    """The collection the Tags section edits (the Outliner's active one), or None for the scene's
    own collection and the add-on's collections."""
    coll = context.collection
    if coll is None or coll == context.scene.collection or gathering.internal_collection(coll):
        return None
    return coll


def tag_object(context):
    """The object whose tag override the Tags section edits: the active object, if it is furniture
    (a mesh or other geometry), else None (an empty such as a glTF RootNode has no regions)."""
    obj = context.active_object
    if obj is None or obj.type not in scene_io.MESH_LIKE_TYPES or obj.get(preview.MARK):
        return None
    return obj


class CLUTTER_PT_tags(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Tags"
    bl_parent_id = "CLUTTER_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        layout.label(text="Untagged furniture gets:")
        _composition_list(layout, props, "default_composition", "default_composition_index", "DEFAULT", "default")
        coll = tag_collection(context)
        box = layout.box()
        if coll is None:
            _labels(box, "Select a collection in the Outliner to tag it.", "OUTLINER_COLLECTION")
        else:
            box.label(text=f"Tags of collection: {coll.name}", icon="OUTLINER_COLLECTION")
            box.prop(coll.clutter_tag, "use", text="Tag This Collection")
            if coll.clutter_tag.use:
                _tag_editor(box, coll.clutter_tag, "COLLECTION")
        obj = tag_object(context)
        if obj is not None:
            box = layout.box()
            box.label(text=f"Override of object: {obj.name}", icon="OBJECT_DATA")
            box.prop(obj.clutter_tag, "use", text="Override Its Tag")
            if obj.clutter_tag.use:
                _tag_editor(box, obj.clutter_tag, "OBJECT")


def _tag_editor(layout, tag, target):
    _composition_list(layout, tag, "composition", "composition_index", target, target.lower())
    col = layout.column(align=True)
    col.prop(tag, "attraction")
    col.prop(tag, "neatness")


class CLUTTER_PT_variation(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Variation"
    bl_parent_id = "CLUTTER_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        layout.prop(props, "variation_class")
        coll = gathering.class_collection(props, properties.variation_path(props))
        if coll is None:
            _labels(layout, "No library yet: pick a library collection, or run a folder once.", "INFO")
            return
        editable = props.library_source == "COLLECTION"
        col = layout.column(align=True)
        for key in core_variation.RANGE_KEYS:
            row = col.row(align=True)
            if key in coll.keys():
                sub = row.row(align=True)
                sub.enabled = editable
                sub.prop(coll, f'["{key}"]', text=core_variation.LABELS[key])
                if editable:
                    op = row.operator("clutter.variation_set", text="", icon="X")
                    op.key, op.remove = key, True
            elif editable:
                op = row.operator("clutter.variation_set", text=f"Vary {core_variation.LABELS[key]}", icon="ADD")
                op.key, op.remove = key, False
            else:
                row.label(text=f"{core_variation.LABELS[key]}: not set on this class")
        if not editable:
            _labels(layout, "A folder's ranges are in its clutter.json; a catalog's are custom properties of its "
                            "assets.", "INFO")


class CLUTTER_PT_advanced(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Advanced"
    bl_parent_id = "CLUTTER_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        for section in ("surfaces", "placement"):
            layout.label(text=section.title())
            _draw_settings(layout.column(align=True), props, section)
        if _library_set(props):
            layout.operator("clutter.build_demo", icon="HOME")


def _draw_settings(layout, props, section):
    """The settings of the core's schema in ``section``, in its order: a choice as a row of buttons
    under its label, a range's minimum and maximum side by side."""
    for spec in properties.SCHEMA:
        if spec["section"] != section:
            continue
        fields = core_settings.fields_of(spec)
        if spec["type"] == "choice":
            layout.label(text=spec["label"])
            layout.row().prop(props, spec["name"], expand=True)
        elif spec["type"] == "range":
            row = layout.row(align=True)
            row.prop(props, fields[0], text=spec["label"][:3] + ". Min")
            row.prop(props, fields[1], text="Max")
        else:
            layout.prop(props, spec["name"])


def _wrap(text, width):
    """Lines of at most ``width`` characters, broken at spaces, and inside words longer than a line."""
    part = width * 3 // 4  # a long name, of underscores and wide letters, is cut shorter than a line
    words = []
    for w in text.split():
        words += [w] if len(w) <= width else [w[i:i + part] for i in range(0, len(w), part)]
    lines, line = [], ""
    for w in words:
        if len(line) + len(w) + 1 > width and line:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}".strip()
    if line:
        lines.append(line)
    return lines


CLASSES = (
    CLUTTER_UL_composition,
    CLUTTER_UL_regions,
    CLUTTER_PT_main,
    CLUTTER_PT_regions,
    CLUTTER_PT_tags,
    CLUTTER_PT_variation,
    CLUTTER_PT_advanced,
)

register, unregister = bpy.utils.register_classes_factory(CLASSES)
