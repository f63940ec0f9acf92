"""Operators: Find Regions, Augment (a modal job), Clear, and the list editors.

Augment's native work runs on a worker thread with the GIL released; the
modal timer polls its progress and touches bpy only on the main thread. Esc
cancels through the native Context. The result is written in one step when
the operator finishes, so one undo removes it; a cancel or an error leaves
the scene as it was.
"""

from __future__ import annotations

import bpy
from bpy.props import EnumProperty

from . import pipeline, preview


def _props(context):
    return context.scene.clutter


def _redraw(context):
    screen = getattr(context, "screen", None)
    if screen is None:
        return
    for area in screen.areas:
        if area.type in ("VIEW_3D", "STATUSBAR"):
            area.tag_redraw()


def _report_warnings(op, warnings, limit=8):
    for w in warnings[:limit]:
        op.report({"WARNING"}, w)
    if len(warnings) > limit:
        op.report({"WARNING"}, f"... and {len(warnings) - limit} more warnings")


class CLUTTER_OT_find_regions(bpy.types.Operator):
    """Find the furniture's clutter regions and show them, green (attractive) to red; grey is dismissed"""
    bl_idname = "clutter.find_regions"
    bl_label = "Find Regions"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return context.scene is not None and not _props(context).running

    def execute(self, context):
        warnings = []
        try:
            analysis, _ = pipeline.find_regions(context, warnings=warnings)
        except (ValueError, ImportError, RuntimeError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        _report_warnings(self, warnings)
        self.report({"INFO"}, f"{len(analysis.regions)} regions kept, {len(analysis.dropped)} dismissed")
        return {"FINISHED"}


class CLUTTER_OT_clear_regions(bpy.types.Operator):
    """Remove the region preview"""
    bl_idname = "clutter.clear_regions"
    bl_label = "Hide Regions"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        preview.remove()
        return {"FINISHED"}


class CLUTTER_OT_augment(bpy.types.Operator):
    """Place clutter from the library on the furniture (Esc cancels)"""
    bl_idname = "clutter.augment"
    bl_label = "Augment"
    bl_options = {"REGISTER", "UNDO"}

    _timer = None
    _job = None

    @classmethod
    def poll(cls, context):
        return context.scene is not None and not _props(context).running

    def _prepare(self, context):
        job = pipeline.AugmentJob(context)
        try:
            job.prepare()
        except BaseException:
            job.discard()
            raise
        return job

    def execute(self, context):
        """Blocking run (scripts, the CLI): the same job, waited for on this thread."""
        try:
            job = self._prepare(context)
        except (ValueError, ImportError, RuntimeError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        job.start()
        job.wait()
        return self._finish(context, job)

    def invoke(self, context, event):
        try:
            job = self._prepare(context)
        except (ValueError, ImportError, RuntimeError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self._job = job
        props = _props(context)
        props.running, props.progress, props.status = True, 0.0, "Starting"
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 1000)
        job.start()
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC" and event.value == "PRESS":
            job.cancel()
            _props(context).status = "Cancelling"
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not job.done:
            p = job.progress
            props = _props(context)
            props.progress = p
            props.status = f"Placing clutter: {p:.0%} (Esc to cancel)"
            context.window_manager.progress_update(int(p * 1000))
            if context.workspace is not None:
                context.workspace.status_text_set(props.status)
            _redraw(context)
            return {"RUNNING_MODAL"}
        self._end(context)
        return self._finish(context, job)

    def _end(self, context):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)
        props = _props(context)
        props.running, props.status = False, ""
        _redraw(context)

    def cancel(self, context):
        """Blender calls this when the operator is aborted (file load, window close)."""
        if self._job is not None:
            self._job.cancel()
            self._job.wait()
            self._job.discard()
        self._end(context)

    def _finish(self, context, job):
        if job.cancelled:
            job.discard()
            self.report({"WARNING"}, "Augment cancelled; the scene is unchanged")
            return {"CANCELLED"}
        if job.error is not None:
            job.discard()
            self.report({"ERROR"}, f"Augment failed: {job.error}")
            return {"CANCELLED"}
        try:
            job.finish()
        except (ValueError, RuntimeError) as exc:
            job.discard()
            self.report({"ERROR"}, f"Augment failed while writing the result: {exc}")
            return {"CANCELLED"}
        _report_warnings(self, job.warnings)
        self.report({"INFO"}, "Clutter: " + job.summary)
        context.window_manager["clutter_last_report"] = job.summary
        return {"FINISHED"}


class CLUTTER_OT_clear(bpy.types.Operator):
    """Remove the generated clutter from the output collection"""
    bl_idname = "clutter.clear"
    bl_label = "Clear"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return context.scene is not None and not _props(context).running

    def execute(self, context):
        coll = pipeline.output_collection(context.scene, _props(context), create=False)
        n = pipeline.clear_output(coll)
        self.report({"INFO"}, f"Removed {n} clutter objects")
        return {"FINISHED"}


TARGETS = [
    ("DEFAULT", "Global", "The global composition for untagged furniture"),
    ("COLLECTION", "Collection", "The tag of the active collection"),
    ("OBJECT", "Object", "The tag override of the active object"),
    ("REGION", "Region", "The composition override of the active region"),
]


def composition_owner(context, target, create=False):
    """(owner with .composition and .composition_index) for a list target, or None."""
    props = _props(context)
    if target == "DEFAULT":
        return props.default_composition, props, "default_composition_index"
    if target == "COLLECTION":
        coll = context.collection
        return (coll.clutter_tag.composition, coll.clutter_tag, "composition_index") if coll else None
    if target == "OBJECT":
        obj = context.active_object
        return (obj.clutter_tag.composition, obj.clutter_tag, "composition_index") if obj else None
    if target == "REGION":
        if not (0 <= props.region_index < len(props.regions)):
            return None
        row = props.regions[props.region_index]
        from .properties import find_override
        o = find_override(bpy.data.objects.get(row.object_name), row.first_polygon, create)
        return (o.composition, o, "composition_index") if o is not None else None
    return None


class CLUTTER_OT_composition_add(bpy.types.Operator):
    """Add a composition row"""
    bl_idname = "clutter.composition_add"
    bl_label = "Add Composition Row"
    bl_options = {"REGISTER", "UNDO"}
    target: EnumProperty(items=TARGETS)

    def execute(self, context):
        found = composition_owner(context, self.target, create=True)
        if found is None:
            self.report({"ERROR"}, f"nothing to add a row to ({self.target.lower()})")
            return {"CANCELLED"}
        rows, owner, index_name = found
        if self.target == "REGION":
            owner.use_composition = True
        if self.target in ("COLLECTION", "OBJECT"):
            owner.use = True
        rows.add()
        setattr(owner, index_name, len(rows) - 1)
        return {"FINISHED"}


class CLUTTER_OT_composition_remove(bpy.types.Operator):
    """Remove the selected composition row"""
    bl_idname = "clutter.composition_remove"
    bl_label = "Remove Composition Row"
    bl_options = {"REGISTER", "UNDO"}
    target: EnumProperty(items=TARGETS)

    def execute(self, context):
        found = composition_owner(context, self.target)
        if found is None:
            return {"CANCELLED"}
        rows, owner, index_name = found
        i = getattr(owner, index_name)
        if 0 <= i < len(rows):
            rows.remove(i)
            setattr(owner, index_name, max(0, min(i, len(rows) - 1)))
        return {"FINISHED"}


class CLUTTER_OT_region_override_clear(bpy.types.Operator):
    """Drop every override of the active region (switch, weight scale and composition)"""
    bl_idname = "clutter.region_override_clear"
    bl_label = "Reset Region"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        props = _props(context)
        if not (0 <= props.region_index < len(props.regions)):
            return {"CANCELLED"}
        row = props.regions[props.region_index]
        obj = bpy.data.objects.get(row.object_name)
        if obj is not None:
            for i in reversed(range(len(obj.clutter_regions))):
                if obj.clutter_regions[i].polygon == row.first_polygon:
                    obj.clutter_regions.remove(i)
        return {"FINISHED"}


class CLUTTER_OT_build_demo(bpy.types.Operator):
    """Build the procedural demo room and its procedural clutter library in this scene"""
    bl_idname = "clutter.build_demo"
    bl_label = "Build Demo Room"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        from . import demo
        demo.build(context.scene)
        return {"FINISHED"}


CLASSES = (
    CLUTTER_OT_find_regions,
    CLUTTER_OT_clear_regions,
    CLUTTER_OT_augment,
    CLUTTER_OT_clear,
    CLUTTER_OT_composition_add,
    CLUTTER_OT_composition_remove,
    CLUTTER_OT_region_override_clear,
    CLUTTER_OT_build_demo,
)

register, unregister = bpy.utils.register_classes_factory(CLASSES)
