"""The N-panel: View3D > Sidebar > Clutter."""

from __future__ import annotations

import bpy

from . import native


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


class CLUTTER_UL_composition(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        row.prop(item, "class_path", text="", emboss=False, icon="OUTLINER_COLLECTION")
        row.prop(item, "weight", text="")


class CLUTTER_UL_regions(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        row.prop(item, "enabled", text="")
        label = f"{item.object_name}:{item.first_polygon}"
        sub = row.row()
        sub.active = item.enabled and not item.dropped
        sub.label(text=label, icon="ERROR" if item.dropped else "MESH_PLANE")
        vis = "-" if item.visibility < 0 else f"{item.visibility:.2f}"
        sub.label(text=f"{item.area:.3f} m\u00b2  v{vis}  w{item.weight:.2f}")


def _composition_list(layout, data, prop, index_prop, target, list_id):
    row = layout.row()
    row.template_list("CLUTTER_UL_composition", list_id, data, prop, data, index_prop, rows=2)
    col = row.column(align=True)
    col.operator("clutter.composition_add", icon="ADD", text="").target = target
    col.operator("clutter.composition_remove", icon="REMOVE", text="").target = target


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
            for line in _wrap(problem, 48):
                box.label(text=line)

        col = layout.column()
        col.prop(props, "library_source", expand=True)
        if props.library_source == "COLLECTION":
            col.prop(props, "library_collection", text="Library")
        else:
            col.prop(props, "library_folder", text="Folder")
        col.prop(props, "furniture_collection", text="Furniture")
        col.prop(props, "output_collection", text="Output")

        col = layout.column(align=True)
        col.row().prop(props, "amount_mode", expand=True)
        col.prop(props, "count" if props.amount_mode == "COUNT" else "volume")
        col.prop(props, "seed")

        row = layout.row(align=True)
        row.scale_y = 1.3
        row.enabled = problem is None and not props.running
        row.operator("clutter.find_regions", icon="VIEWZOOM")
        row.operator("clutter.augment", icon="PLAY")
        row = layout.row(align=True)
        row.operator("clutter.clear", icon="TRASH")
        row.operator("clutter.clear_regions", icon="HIDE_ON")
        if props.running:
            layout.prop(props, "progress", text=props.status or "Running", slider=True)
            layout.label(text="Esc cancels", icon="CANCEL")
        if props.last_summary:
            layout.label(text=props.last_summary, icon="INFO")


class CLUTTER_PT_regions(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Regions"
    bl_parent_id = "CLUTTER_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        col = layout.column(align=True)
        col.prop(props, "phi_degrees")
        col.prop(props, "min_area")
        col.prop(props, "scene_scale")
        col = layout.column(align=True)
        col.prop(props, "visibility_rays")
        col.prop(props, "visibility_threshold")
        col.prop(props, "visibility_use", text="Visibility")
        col.prop(props, "hemisphere")
        col.prop(props, "clearance_rays")
        col = layout.column(align=True)
        col.prop(props, "floor_regions")
        col.prop(props, "min_height_above_floor")
        layout.template_list("CLUTTER_UL_regions", "", props, "regions", props, "region_index", rows=4)
        if 0 <= props.region_index < len(props.regions):
            row_item = props.regions[props.region_index]
            box = layout.box()
            box.label(text=f"{row_item.object_name}:{row_item.first_polygon}")
            if row_item.dropped:
                box.label(text=f"Dismissed: {row_item.drop_reason}", icon="ERROR")
            clear = "inf" if row_item.clearance > 1e30 else ("-" if row_item.clearance < 0 else f"{row_item.clearance:.3f}")
            box.label(text=f"area {row_item.area:.4f}  visibility {row_item.visibility:.2f}  clearance {clear}")
            from .properties import find_override
            o = find_override(bpy.data.objects.get(row_item.object_name), row_item.first_polygon)
            if o is not None:
                box.prop(o, "weight_scale")
                box.prop(o, "use_composition")
                if o.use_composition:
                    _composition_list(box, o, "composition", "composition_index", "REGION", "region")
                box.operator("clutter.region_override_clear", icon="LOOP_BACK")
            else:
                box.operator("clutter.composition_add", text="Override Composition", icon="ADD").target = "REGION"


class CLUTTER_PT_tags(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Tags"
    bl_parent_id = "CLUTTER_PT_main"

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        layout.label(text="Global composition (untagged furniture):")
        _composition_list(layout, props, "default_composition", "default_composition_index", "DEFAULT", "default")
        coll = context.collection
        if coll is not None:
            box = layout.box()
            box.prop(coll.clutter_tag, "use", text=f"Tag collection '{coll.name}'")
            if coll.clutter_tag.use:
                _tag_editor(box, coll.clutter_tag, "COLLECTION")
        obj = context.active_object
        if obj is not None:
            box = layout.box()
            box.prop(obj.clutter_tag, "use", text=f"Override on object '{obj.name}'")
            if obj.clutter_tag.use:
                _tag_editor(box, obj.clutter_tag, "OBJECT")


def _tag_editor(layout, tag, target):
    _composition_list(layout, tag, "composition", "composition_index", target, target.lower())
    row = layout.row(align=True)
    row.prop(tag, "attraction")
    row.prop(tag, "neatness")


class CLUTTER_PT_placement(ClutterPanelMixin, bpy.types.Panel):
    bl_label = "Placement"
    bl_parent_id = "CLUTTER_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = self.layout
        props = context.scene.clutter
        col = layout.column(align=True)
        col.label(text="GA budget (least to most neat):")
        row = col.row(align=True)
        row.prop(props, "population_min", text="Pop Min")
        row.prop(props, "population_max", text="Max")
        row = col.row(align=True)
        row.prop(props, "generations_min", text="Gen Min")
        row.prop(props, "generations_max", text="Max")
        layout.prop(props, "collision_shape")
        layout.prop(props, "threads")
        layout.operator("clutter.build_demo", icon="HOME")


def _wrap(text, width):
    words, lines, line = text.split(), [], ""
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
    CLUTTER_PT_placement,
)

register, unregister = bpy.utils.register_classes_factory(CLASSES)
