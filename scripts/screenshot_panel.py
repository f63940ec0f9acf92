"""Screenshots of the Clutter panel, from a real Blender window at the default sidebar width.

    scripts/screenshots.sh            # starts Xvfb and runs this; writes docs/panel_*.png

Inside that window it opens the sidebar on the Clutter tab (clicks sent by xdotool, as a person
would switch tabs) and takes the sidebar as a new user sees it, after Build Demo Room, after Find
Regions (and the viewport beside it) and after Augment, each cropped from a screenshot of the
whole window.
"""

import os
import subprocess
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "addon"))
OUT = os.path.join(REPO, "docs")
CHECKS = os.path.join(REPO, "out", "screenshots")  # whole-window pictures that the checks look at
SHOTS = ("panel_new", "panel_before", "panel_regions", "panel_after")  # and viewport_regions.png
drawn = {"main": False}


def _argv():
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


def window_area():
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    sidebar = next(r for r in area.regions if r.type == "UI")
    return win, area, sidebar


def setup():
    _xdotool("mousemove", "300", "300")
    _xdotool("key", "Escape")  # the splash screen
    # An opaque sidebar, so the picture ends where the panels do rather than in the viewport behind
    # (the panels and their width are Blender's defaults either way; preferences are not saved).
    bpy.context.preferences.system.use_region_overlap = False
    import clutter_panel
    from clutter_panel import panels

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    original = panels.CLUTTER_PT_main.draw

    def draw(self, context):  # tells the script the Clutter tab is the one showing
        drawn["main"] = True
        original(self, context)

    panels.CLUTTER_PT_main.draw = draw  # before registering: Blender keeps the function it is given
    clutter_panel.register()
    win, area, _ = window_area()
    area.spaces.active.show_region_ui = True
    with bpy.context.temp_override(window=win, area=area, region=next(r for r in area.regions if r.type == "WINDOW")):
        bpy.ops.view3d.view_camera()
    return None


def build_demo():
    with _override():
        bpy.ops.clutter.build_demo()
    bpy.context.scene.clutter.count = 30
    win, area, _ = window_area()
    with bpy.context.temp_override(window=win, area=area, region=next(r for r in area.regions if r.type == "WINDOW")):
        bpy.ops.view3d.view_camera()
        bpy.ops.view3d.view_center_camera()


def _xdotool(*args):
    subprocess.run(["xdotool", *args], check=True)


tries = {"n": 0}


def show_clutter_tab():
    """Click down the sidebar's tab strip, as a person would, until the Clutter panel draws."""
    if drawn["main"]:
        return None
    tries["n"] += 1
    win, _area, sidebar = window_area()
    y = 30 * tries["n"]
    if y > sidebar.height:
        print("screenshot_panel: the Clutter tab did not show", file=sys.stderr)
        bpy.ops.wm.quit_blender()
        return None
    tabs_x = sidebar.x + sidebar.width - 10
    top = win.height - (sidebar.y + sidebar.height)
    _xdotool("mousemove", str(tabs_x), str(top + y), "click", "1")
    return 0.5


def _grab():
    """The whole window as an (h, w, 4) array, bottom row first."""
    import numpy as np

    win = bpy.context.window_manager.windows[0]
    full = os.path.join(OUT, ".window.png")
    with bpy.context.temp_override(window=win):
        bpy.ops.screen.screenshot(filepath=full)
    image = bpy.data.images.load(full, check_existing=False)
    w, h = image.size
    px = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    bpy.data.images.remove(image)
    os.remove(full)
    return px.reshape(h, w, 4)


def _save(name, pixels, folder=OUT):
    out = bpy.data.images.new(name, pixels.shape[1], pixels.shape[0], alpha=True)
    out.pixels.foreach_set(pixels.ravel())
    out.filepath_raw = path = os.path.join(folder, name + ".png")
    out.file_format = "PNG"
    out.save()
    bpy.data.images.remove(out)
    print(f"screenshot_panel: wrote {path} ({pixels.shape[1]} x {pixels.shape[0]} px)")


def _panel_bottom(sidebar_pixels) -> int:
    """Rows from the top that the panels fill: down a column just inside their left edge they are
    Blender's panel greys; below them the sidebar's own darker background."""
    import numpy as np

    edge = sidebar_pixels[::-1, 12, :3]  # top row first
    grey = (np.ptp(edge, axis=1) < 0.004) & (edge[:, 0] > 0.2) & (edge[:, 0] < 0.27)
    last, gap = 0, 0
    for i, inside in enumerate(grey):
        last, gap = (i, 0) if inside else (last, gap + 1)
        if gap > 3 and i > 20:
            break
    return last + 6


def shot(name, viewport=False, window=False, folder=OUT):
    """A step that takes the sidebar (or the 3D view beside it, at half size) as ``name``.png, or
    with ``window`` the whole window into out/screenshots/."""

    def take():
        px = _grab()
        if window:
            _save(name, px, CHECKS)
            return
        _win, area, sidebar = window_area()
        print(f"screenshot_panel: the sidebar is {sidebar.width} px wide")
        if viewport:
            view = next(r for r in area.regions if r.type == "WINDOW")
            _save(name, px[view.y:view.y + view.height, view.x:sidebar.x][::2, ::2])
            return
        crop = px[sidebar.y:sidebar.y + sidebar.height, sidebar.x:sidebar.x + sidebar.width]
        _save(name, crop[max(len(crop) - _panel_bottom(crop), 0):], folder)

    return [take]


def _override():
    win, area, sidebar = window_area()
    return bpy.context.temp_override(window=win, area=area, region=sidebar, scene=win.scene)


steps = []


def step():
    if not steps:
        bpy.ops.wm.quit_blender()
        return None
    steps.pop(0)()
    for a in bpy.context.window_manager.windows[0].screen.areas:
        a.tag_redraw()
    return 1.0


def find_regions():
    with _override():
        bpy.ops.clutter.find_regions()
    props = bpy.context.scene.clutter
    rows = list(props.regions)
    # Show a dismissed row selected, as a user inspecting the list would.
    props.region_index = next((i for i, r in enumerate(rows) if not r.dropped), 0)


def augment():
    with _override():
        bpy.ops.clutter.augment("EXEC_DEFAULT")


def augment_in_background():
    """Augment as the button starts it: modal, with progress, events passed through."""
    win, area, _ = window_area()
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        bpy.ops.ed.undo_push(message="Augment")  # the steps a person's clicks would have left to undo
        bpy.context.scene.clutter.count = 200
        bpy.ops.ed.undo_push(message="Count")
    with _override():
        bpy.ops.clutter.augment("INVOKE_DEFAULT")


def press_undo_key():
    _xdotool("key", "ctrl+z")  # refused while the run goes on


def undo_from_the_menu():
    win, area, _ = window_area()
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        bpy.ops.ed.undo()  # Edit > Undo: the run is cancelled, with a message
    print(f"screenshot_panel: after the undo: {bpy.context.scene.clutter.last_summary!r}")


LONG_NAMES = {"bookcase": "painted_wooden_bookcase_with_five_shelves_01", "desk": "painted_wooden_writing_desk_02",
              "chest_of_drawers": "painted_wooden_cabinet_with_drawers_03"}


def long_names():
    """The furniture named as real assets are, then Find Regions, with a shelf selected."""
    for old, new in LONG_NAMES.items():
        bpy.data.objects[old].name = new
    with _override():
        bpy.ops.clutter.find_regions()
    props = bpy.context.scene.clutter
    props.region_index = next(i for i, r in enumerate(props.regions)
                              if r.object_name == LONG_NAMES["bookcase"] and r.level == 2)


def catalog_source():
    """A catalog library not yet chosen: its picker reads "Whole Library", not blank."""
    bpy.context.scene.clutter.library_source = "CATALOG"


def main():
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(CHECKS, exist_ok=True)
    steps.extend(shot(SHOTS[0]) + [build_demo, lambda: None] + shot(SHOTS[1]) + [find_regions, lambda: None]
                 + shot(SHOTS[2]) + shot("viewport_regions", True) + [augment, lambda: None] + shot(SHOTS[3])
                 # Checks, not README pictures: an undo during a run (issue 23).
                 + [augment_in_background, press_undo_key] + shot("running_undo_key", window=True)
                 + [undo_from_the_menu] + shot("running_undone", window=True)
                 + [long_names, lambda: None] + shot("panel_regions_long_names", folder=CHECKS)
                 + [catalog_source, lambda: None] + shot("panel_catalog", folder=CHECKS))

    def after_tab():
        if not drawn["main"]:
            return 0.5
        bpy.app.timers.register(step, first_interval=1.0)
        return None

    bpy.app.timers.register(setup, first_interval=2.0)
    bpy.app.timers.register(show_clutter_tab, first_interval=4.0)
    bpy.app.timers.register(after_tab, first_interval=5.0)


main()
