"""Operators: Find Regions and the region list, Augment (a modal job), Clear, Redo, the
composition and variation editors, and Build Demo Room.

Augment's native work runs on a worker thread with the GIL released; the
modal timer polls its progress and touches bpy only on the main thread. Esc
cancels through the native Context. The result is written in one step when
the operator finishes, so one undo removes it; a cancel or an error leaves
the scene as it was.
"""

from __future__ import annotations

import time

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty

from . import augment_job, gathering, panels, preview, properties, redo, regions, scene_state, writing
from .core import capacity as core_capacity
from .core import tags as core_tags
from .core import variation as core_variation

CANCELLED = "Cancelled: the previous result was kept"
IMPORT_BUDGET = 0.1  # seconds of folder import per timer tick, so the window keeps answering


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


RUNNING = []  # the Augment operators running now, for the handlers below and the poll


def _interrupter(why):
    """A handler that stops every running Augment before ``why`` replaces the scene it reads."""

    @bpy.app.handlers.persistent
    def handler(*_args):
        for op in list(RUNNING):
            op._job.interrupt(why)

    return handler


# An undo from the Edit menu or a file load cannot be refused: the run stops, with a message.
HANDLERS = {"undo_pre": _interrupter("an undo"), "redo_pre": _interrupter("a redo"),
            "load_pre": _interrupter("a file load")}
UNDO_OPERATORS = ("ed.undo", "ed.redo", "ed.undo_history")
UNDO_REFUSED = "Undo waits until Augment ends (Esc cancels the run)"
# Blender's own keys for them, where no key map is loaded (background mode): (key, ctrl, shift).
DEFAULT_UNDO_KEYS = (("Z", True, False), ("Z", True, True))


def is_undo_key(context, event) -> bool:
    """Whether ``event`` runs undo, redo or undo history in the user's key map."""
    if event.value != "PRESS":
        return False
    keymap = context.window_manager.keyconfigs.user.keymaps.get("Screen")
    items = [i for i in keymap.keymap_items if i.idname in UNDO_OPERATORS and i.active] if keymap else []
    if not items:
        return (event.type, bool(event.ctrl), bool(event.shift)) in DEFAULT_UNDO_KEYS
    return any(i.type == event.type and bool(i.ctrl) == bool(event.ctrl) and bool(i.shift) == bool(event.shift)
               and bool(i.alt) == bool(event.alt) and bool(i.oskey) == bool(event.oskey) for i in items)


class _WhileIdle:
    """For the operators that read or change the scene's clutter: they wait while Augment runs."""

    @classmethod
    def poll(cls, context):
        # RUNNING too: an undo during a run restores ``running`` to False before the run has ended.
        return context.scene is not None and not _props(context).running and not RUNNING


class CLUTTER_OT_find_regions(_WhileIdle, bpy.types.Operator):
    """Find the furniture's clutter regions and show them, green (attractive) to red; grey is dismissed"""
    bl_idname = "clutter.find_regions"
    bl_label = "Find Regions"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        warnings = []
        try:
            regions.find_regions(context, warnings=warnings)
        except (ValueError, ImportError, RuntimeError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        _report_warnings(self, warnings)
        preview.highlight(_props(context))
        self.report({"INFO"}, _props(context).region_summary)
        return {"FINISHED"}


ROW_INDEX = IntProperty(name="Row", description="The row of the region list", default=0, min=0)


class CLUTTER_OT_region_select(bpy.types.Operator):
    """Select this region: it is outlined in the viewport"""
    bl_idname = "clutter.region_select"
    bl_label = "Select Region"
    bl_options = {"INTERNAL"}
    index: ROW_INDEX

    @classmethod
    def description(cls, context, properties):
        rows = _props(context).regions
        if not (0 <= properties.index < len(rows)):
            return cls.__doc__
        row = rows[properties.index]
        if row.dropped:
            return f"Dismissed: {row.drop_reason}"
        vis = "not measured" if row.visibility < 0 else f"{row.visibility:.0%}"
        return (f"{row.object_name}, region {row.level} of {row.levels} from the bottom, {row.height:.2f} m up "
                f"(polygon {row.first_polygon}): {row.area:.3f} m\u00b2, seen by {vis} of the rays, "
                f"weight {row.weight:.2f}. Click to outline it in the viewport")

    def execute(self, context):
        _props(context).region_index = self.index  # its update outlines the region
        return {"FINISHED"}


class CLUTTER_OT_clear_regions(bpy.types.Operator):
    """Remove the coloured region preview from the viewport (the region list stays)"""
    bl_idname = "clutter.clear_regions"
    bl_label = "Hide Regions"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        preview.remove()
        return {"FINISHED"}


class CLUTTER_OT_augment(_WhileIdle, bpy.types.Operator):
    """Place clutter from the library on the furniture, in the background with progress; Esc cancels and keeps
    the previous result"""
    bl_idname = "clutter.augment"
    bl_label = "Augment"
    bl_options = {"REGISTER", "UNDO"}

    _timer = None
    _job = None
    _steps = None  # the job's prepare_steps while a folder library is imported

    def _warn_capacity(self, context):
        props = _props(context)
        if props.amount_mode == "COUNT":
            warning = core_capacity.shortfall(props.count, regions.known_capacity(props))
            if warning:
                self.report({"WARNING"}, warning)

    def execute(self, context):
        """Blocking run (scripts, the CLI): the same job, waited for on this thread."""
        _props(context).last_warnings = ""
        job = augment_job.AugmentJob(context)
        try:
            job.prepare()
        except (ValueError, ImportError, RuntimeError) as exc:
            job.error = exc
            return self._finish(context, job)
        self._warn_capacity(context)
        job.start()
        job.wait()
        return self._finish(context, job)

    def invoke(self, context, event):
        self._job = job = augment_job.AugmentJob(context)
        self._steps = job.prepare_steps()
        self._warn_capacity(context)
        props = _props(context)
        props.running, props.progress, props.status, props.last_warnings = True, 0.0, "Starting", ""
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.05, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 1000)
        RUNNING.append(self)
        return {"RUNNING_MODAL"}

    def _prepare_some(self):
        """Advance the preparation (a folder import, a file at a time) for up to IMPORT_BUDGET
        seconds; True once it is done and the job runs."""
        deadline = time.perf_counter() + IMPORT_BUDGET
        while True:  # at least one step a tick
            try:
                next(self._steps)
            except StopIteration:
                self._steps = None
                self._job.start()
                return True
            if time.perf_counter() >= deadline:
                return False

    def _close_steps(self):
        """Stop an import under way; it removes what it made, unless an undo or a load already did."""
        if self._steps is not None:
            steps, self._steps = self._steps, None
            try:
                steps.close()
            except ReferenceError:
                pass

    def _lost(self, context):
        """Why the run must stop now (see AugmentJob.lost, and a switch to another scene), or None."""
        job = self._job
        if job.scene_alive() and context.scene is not None and context.scene != job.scene:
            return f"the window switched to scene {context.scene.name!r} during the run"
        return job.lost(every=augment_job.LOST_EVERY)  # _finish looks again, at once, before writing

    def modal(self, context, event):
        try:
            return self._modal(context, event)
        except Exception as exc:  # never a traceback with the run left going and the buttons locked
            try:
                self._close_steps()
                self._job.cancel()
                self._job.wait()
                self._job.discard()
            except Exception as cleanup:  # noqa: BLE001 (e.g. the user deleted what it would remove)
                exc = f"{exc}; and its cleanup: {cleanup}"
            finally:
                self._end(context)
            self.report({"ERROR"}, f"Clutter: the run stopped: {exc}")
            return {"CANCELLED"}

    def _modal(self, context, event):
        job = self._job
        if event.type == "ESC" and event.value == "PRESS":
            if self._steps is not None:  # still importing: stop, and remove what was imported
                self._close_steps()
                job.cancelled = True
                self._end(context)
                return self._finish(context, job)
            job.cancel()
            self._props(context).status = "Cancelling"
            return {"RUNNING_MODAL"}
        if is_undo_key(context, event):
            self.report({"WARNING"}, UNDO_REFUSED)
            return {"RUNNING_MODAL"}  # eaten: the run goes on
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        lost = self._lost(context)
        if lost:
            self._close_steps()
            job.cancel()
            job.wait()
            job.interrupted = job.interrupted or lost
            self._end(context)
            return self._finish(context, job)
        if self._steps is not None:
            try:
                self._prepare_some()
            except (ValueError, ImportError, RuntimeError) as exc:
                self._steps = None
                job.error = exc
                self._end(context)
                return self._finish(context, job)
        if self._steps is not None or not job.done:
            p = job.progress
            props = self._props(context)
            props.progress = p
            props.status = job.stage
            context.window_manager.progress_update(int(p * 1000))
            if context.workspace is not None:
                context.workspace.status_text_set(f"{job.status} (Esc to cancel)")
            _redraw(context)
            return {"RUNNING_MODAL"}
        self._end(context)
        return self._finish(context, job)

    def _props(self, context):
        """The settings of the scene the run started in while it is there, else the context's."""
        if self._job is not None and self._job.scene_alive():
            return self._job.scene.clutter
        return _props(context) if context.scene is not None else None

    def _end(self, context):
        if self in RUNNING:
            RUNNING.remove(self)
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)
        props = self._props(context)
        if props is not None:
            props.running, props.status = False, ""
        _redraw(context)

    def cancel(self, context):
        """Blender calls this when the operator is aborted (file load, window close)."""
        self._close_steps()
        if self._job is not None:
            self._job.cancel()
            self._job.wait()
            self._job.discard()
            why = self._job.lost()
            if why:
                self.report({"WARNING"}, f"Clutter: cancelled: {why}")
        self._end(context)

    def _finish(self, context, job):
        props = self._props(context)
        lost = job.lost()
        if lost:
            job.discard()
            message = f"Cancelled: {lost}. Nothing was written"
            if props is not None:
                props.last_summary = message
            self.report({"WARNING"}, message)
            return {"CANCELLED"}
        if job.cancelled:
            job.discard()
            props.last_summary = CANCELLED
            self.report({"WARNING"}, CANCELLED)
            return {"CANCELLED"}
        if job.error is not None:
            job.discard()
            props.last_summary = f"Failed: {job.error}. The previous result was kept"
            self.report({"ERROR"}, props.last_summary)
            return {"CANCELLED"}
        try:
            job.finish()
        except (ValueError, RuntimeError) as exc:
            job.discard()
            props.last_summary = f"Failed while writing the result: {exc}"
            self.report({"ERROR"}, props.last_summary)
            return {"CANCELLED"}
        props.output_collection = job.output  # the one it made, when none was chosen
        props.last_summary = job.summary
        _report_warnings(self, job.warnings)
        props.last_warnings = "\n".join(job.warnings)  # the status bar shows a report for a moment only
        self.report({"INFO"}, "Clutter: " + job.summary)
        return {"FINISHED"}


class CLUTTER_OT_clear(_WhileIdle, bpy.types.Operator):
    """Remove the generated clutter from the output collection, and the last run's summary"""
    bl_idname = "clutter.clear"
    bl_label = "Clear"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        props = _props(context)
        coll = writing.output_collection(context.scene, props, create=False)
        with scene_state.kept(context.scene, context.view_layer):
            n = writing.clear_output(coll)
        props.last_summary = props.last_warnings = ""
        self.report({"INFO"}, f"Removed {n} clutter objects")
        return {"FINISHED"}


TARGETS = [
    ("DEFAULT", "Global", "The global composition for untagged furniture"),
    ("COLLECTION", "Collection", "The tag of the active collection"),
    ("OBJECT", "Object", "The tag override of the active object"),
    ("REGION", "Region", "The composition override of the active region"),
]


def composition_owner(context, target, create=False):
    """(rows, owner, index name) for a list target: its composition rows, what holds them and the name
    of the owner's property that holds the selected row; None when the target has nothing."""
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


class CLUTTER_OT_redo(_WhileIdle, bpy.types.Operator):
    """Place the selected clutter items again (or the active region's), keeping every other item where it is"""
    bl_idname = "clutter.redo"
    bl_label = "Redo"
    bl_options = {"REGISTER", "UNDO"}
    scope: EnumProperty(items=[
        ("SELECTED", "Selected", "The selected clutter items, each on its own region"),
        ("REGION", "Region", "Every clutter item on the region selected in the region list"),
    ], default="SELECTED")

    @classmethod
    def description(cls, context, properties):
        if properties.scope == "REGION":
            return "Place the items of the region selected in the list again; every other item stays"
        return "Place the selected clutter items again, each on its own region; every other item stays"

    def execute(self, context):
        props = _props(context)
        coll = writing.output_collection(context.scene, props, create=False)
        if self.scope == "REGION":
            if not (0 <= props.region_index < len(props.regions)):
                self.report({"ERROR"}, "No region is selected in the region list: run Find Regions")
                return {"CANCELLED"}
            row = props.regions[props.region_index]
            chosen = redo.items_of_region(coll, core_tags.region_key(row.object_name, row.first_polygon))
            if not chosen:
                self.report({"ERROR"}, f"No clutter stands on {panels.region_name(row)}")
                return {"CANCELLED"}
        else:
            chosen = list(context.selected_objects)
        try:
            outcome = redo.redo(context, chosen, props)
        except (ValueError, ImportError, RuntimeError) as exc:
            self.report({"ERROR"}, f"Redo failed: {exc}. Nothing was changed")
            return {"CANCELLED"}
        _report_warnings(self, outcome.warnings)
        props.last_summary = outcome.summary()
        self.report({"WARNING"} if outcome.rejected or outcome.kept or outcome.perched else {"INFO"},
                    props.last_summary)
        return {"FINISHED"}


_RANGE_ITEMS = [(k, core_variation.LABELS[k], core_variation.HELP[k]) for k in core_variation.RANGE_KEYS]


class CLUTTER_OT_variation_set(bpy.types.Operator):
    """Give the class a range (a custom property on its collection, as in clutter.json), or remove it"""
    bl_idname = "clutter.variation_set"
    bl_label = "Set Variation Range"
    bl_options = {"REGISTER", "UNDO", "INTERNAL"}
    key: EnumProperty(items=_RANGE_ITEMS)
    remove: BoolProperty(name="Remove", default=False)

    @classmethod
    def description(cls, context, properties):
        what = core_variation.HELP[properties.key]
        return f"Stop varying this class ({what.lower()})" if properties.remove else what

    def execute(self, context):
        props = _props(context)
        coll = gathering.class_collection(props, properties.variation_path(props))
        if coll is None or props.library_source != "COLLECTION":
            self.report({"ERROR"}, "Pick a class of a collection library (a folder's ranges are in its clutter.json)")
            return {"CANCELLED"}
        if self.remove:
            if self.key in coll.keys():
                del coll[self.key]
            return {"FINISHED"}
        coll[self.key] = list(core_variation.DEFAULTS[self.key])
        limits = {"min": 0.001, "soft_max": 4.0} if self.key == "scale_range" else {"min": -360.0, "max": 360.0}
        coll.id_properties_ui(self.key).update(description=core_variation.HELP[self.key], **limits)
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
    CLUTTER_OT_region_select,
    CLUTTER_OT_clear_regions,
    CLUTTER_OT_augment,
    CLUTTER_OT_clear,
    CLUTTER_OT_composition_add,
    CLUTTER_OT_composition_remove,
    CLUTTER_OT_region_override_clear,
    CLUTTER_OT_redo,
    CLUTTER_OT_variation_set,
    CLUTTER_OT_build_demo,
)

_register, _unregister = bpy.utils.register_classes_factory(CLASSES)


def register():
    _register()
    for name, handler in HANDLERS.items():
        getattr(bpy.app.handlers, name).append(handler)


def unregister():
    for name, handler in HANDLERS.items():
        if handler in getattr(bpy.app.handlers, name):
            getattr(bpy.app.handlers, name).remove(handler)
    _unregister()
