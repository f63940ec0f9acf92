"""Augment, then Find Regions, with a folder library, in a real Blender window (not -b, where
Blender logs no operator), then the Info editor's log as JSON. test_addon_info_log runs it:

    blender --factory-startup -p 0 0 1024 768 -P blender_tests/info_log_window.py -- OUT.json FOLDER

The log is read as a person would copy it: an area turned into an Info editor, all its reports
selected and copied (Ctrl-A, Ctrl-C), then the clipboard.
"""

import json
import os
import sys
import traceback

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
OUT, FOLDER = sys.argv[sys.argv.index("--") + 1:][:2]
state = {"phase": "setup", "polls": 0}


def _window_override(kind="VIEW_3D"):
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == kind), key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "WINDOW")
    return bpy.context.temp_override(window=win, screen=win.screen, area=area, region=region, scene=win.scene)


def setup():
    import clutter_panel
    from clutter_panel import demo

    clutter_panel.register()
    scene = bpy.context.window_manager.windows[0].scene
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    demo.build(scene)
    for coll in bpy.data.collections:  # the demo's tags name the demo library's classes
        coll.clutter_tag.use = False
    desk = next(o for o in scene.objects if o.type == "MESH")  # a selection, as a person has one:
    desk.select_set(True)  # the glTF importer's select_all logs only when it deselects something
    bpy.context.window_manager.windows[0].view_layer.objects.active = desk
    props = scene.clutter
    props.library_source, props.library_folder, props.count = "FOLDER", FOLDER, 8


def dump():
    """Every report of the Info log, one a line, through the clipboard."""
    from clutter_panel import writing

    win = bpy.context.window_manager.windows[0]
    area = min(win.screen.areas, key=lambda a: a.width * a.height)
    area.type = "INFO"
    space = area.spaces.active
    for kind in ("debug", "info", "operator", "warning", "error"):
        setattr(space, f"show_report_{kind}", True)
    with _window_override("INFO"):
        bpy.ops.info.select_all(action="SELECT")
        bpy.ops.info.report_copy()
    props = win.scene.clutter
    clutter = sum(1 for o in win.scene.objects if writing.ITEM_PROP in o.keys())
    return {"lines": bpy.context.window_manager.clipboard.splitlines(), "summary": props.last_summary,
            "regions": len(props.regions), "clutter": clutter}


def step():
    try:
        phase = state["phase"]
        if phase == "setup":
            setup()
            with _window_override():
                bpy.ops.clutter.augment("INVOKE_DEFAULT")  # as the button does: modal, the import included
            state["phase"] = "augment"
            return 0.2
        if phase == "augment":
            state["polls"] += 1
            if bpy.context.window_manager.windows[0].scene.clutter.running and state["polls"] < 600:
                return 0.2
            with _window_override():
                bpy.ops.clutter.find_regions()
            state["phase"] = "dump"
            return 0.2
        with open(OUT, "w") as f:
            json.dump(dump(), f)
    except Exception:
        traceback.print_exc()
        with open(OUT, "w") as f:
            json.dump({"error": traceback.format_exc()}, f)
    bpy.ops.wm.quit_blender()
    return None


bpy.app.timers.register(step, first_interval=1.0)
