"""The add-on itself: register/unregister, the panel's drawing, the module-missing message."""

import os
import sys

import pytest

bpy = pytest.importorskip("bpy")

import clutter_panel  # noqa: E402
from clutter_panel import native, panels  # noqa: E402

ADDON = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon", "clutter_panel")


def registered():
    return (
        hasattr(bpy.types.Scene, "clutter"),
        hasattr(bpy.types, "CLUTTER_PT_main"),
        hasattr(bpy.types, "CLUTTER_OT_augment"),
        hasattr(bpy.types.Collection, "clutter_tag"),
        hasattr(bpy.types.Object, "clutter_regions"),
    )


def test_register_unregister_twice():
    assert registered() == (False,) * 5
    for _ in range(2):
        clutter_panel.register()
        assert registered() == (True,) * 5
        assert bpy.ops.clutter.find_regions.poll()
        clutter_panel.unregister()
        assert registered() == (False,) * 5


def test_scene_operators_wait_while_augment_runs(addon_enabled):
    """Find Regions, Augment, Clear and Redo share one poll: a scene, and no run going."""
    ops = (bpy.ops.clutter.find_regions, bpy.ops.clutter.augment, bpy.ops.clutter.clear, bpy.ops.clutter.redo)
    props = bpy.context.scene.clutter
    assert [op.poll() for op in ops] == [True] * 4
    props.running = True
    try:
        assert [op.poll() for op in ops] == [False] * 4
        assert bpy.ops.clutter.composition_add.poll()  # the list editors stay usable during a run
    finally:
        props.running = False
    assert [op.poll() for op in ops] == [True] * 4


def test_bl_info_and_manifest_agree():
    info = clutter_panel.bl_info
    assert info["blender"] <= (3, 4, 0)
    with open(os.path.join(ADDON, "blender_manifest.toml")) as fh:
        text = fh.read()
    import re
    version = re.search(r'^version = "([^"]+)"', text, re.M).group(1)
    assert tuple(int(x) for x in version.split(".")) == info["version"]
    assert re.search(r'^id = "clutter_panel"', text, re.M)
    assert re.search(r'^type = "add-on"', text, re.M)


def test_no_bgl_anywhere():
    checked = 0
    for folder, _dirs, names in os.walk(ADDON):
        for name in names:
            if name.endswith(".py"):
                with open(os.path.join(folder, name)) as fh:
                    assert "import bgl" not in fh.read(), name
                checked += 1
    assert checked > 10, "the add-on's modules, core/ included"


class FakeLayout:
    """Records what a panel draws, and checks every property and operator it names exists."""

    def __init__(self, log):
        self.log = log
        self.enabled = self.active = self.alert = True
        self.scale_y = 1.0

    def _sub(self, *a, **k):
        return FakeLayout(self.log)

    row = column = box = split = _sub

    def separator(self, **k):
        pass

    def label(self, text="", icon="NONE", **k):
        self.log.append(("label", text))

    def prop(self, data, name, **k):
        assert name in data.bl_rna.properties.keys(), f"{type(data).__name__} has no property {name!r}"
        self.log.append(("prop", name))

    def prop_enum(self, data, name, value, **k):
        assert value in data.bl_rna.properties[name].enum_items.keys(), f"{name} has no item {value!r}"
        self.log.append(("prop_enum", name, value))

    def operator(self, idname, **k):
        mod, op = idname.split(".")
        getattr(getattr(bpy.ops, mod), op).get_rna_type()  # raises KeyError when missing
        self.log.append(("operator", idname))
        return type("OpProps", (), {})()

    def template_list(self, listtype, list_id, data, prop, active_data, active_prop, **k):
        assert hasattr(bpy.types, listtype), listtype
        assert prop in data.bl_rna.properties.keys() and active_prop in active_data.bl_rna.properties.keys()
        self.log.append(("list", prop))


@pytest.fixture
def addon():
    clutter_panel.register()
    yield
    clutter_panel.unregister()


def draw_all(context):
    log = []
    for cls in [c for c in panels.CLASSES if issubclass(c, bpy.types.Panel)]:
        fake = type("P", (), {"layout": FakeLayout(log)})()
        cls.draw(fake, context)
    return log


def draw_main(context):
    log = []
    panels.CLUTTER_PT_main.draw(type("P", (), {"layout": FakeLayout(log)})(), context)
    return log


def test_panels_draw(addon):
    bpy.ops.mesh.primitive_cube_add()
    ctx = bpy.context
    props = ctx.scene.clutter
    log = draw_all(ctx)
    ops = {x[1] for x in log if x[0] == "operator"}
    assert {"clutter.find_regions", "clutter.augment", "clutter.clear"} <= ops
    drawn = {x[1] for x in log if x[0] == "prop"}
    for name in ("library_collection", "furniture_collection", "output_collection", "amount_mode", "count", "seed",
                 "phi_degrees", "min_area", "scene_scale", "visibility_rays", "visibility_use", "hemisphere",
                 "population_min", "population_max", "generations_min", "generations_max", "collision_shape",
                 "threads"):
        assert name in drawn, name
    assert ("list", "default_composition") in log
    assert ("operator", "clutter.build_demo") in log  # no library yet: the demo is offered
    # The other branches: folder library, volume, a region row with an override, tags in use.
    props.library_source, props.amount_mode = "FOLDER", "VOLUME"
    ctx.active_object.clutter_tag.use = True
    ctx.collection.clutter_tag.use = True
    row = props.regions.add()
    row.object_name, row.first_polygon = ctx.active_object.name, 4
    row.enabled = False  # writes an override on the object
    assert ctx.active_object.clutter_regions[0].polygon == 4
    props.running = True
    log = draw_all(ctx)
    assert ("list", "regions") in log
    drawn = {x[1] for x in log if x[0] == "prop"}
    assert {"library_folder", "volume", "weight_scale", "attraction", "neatness", "progress_percent"} <= drawn
    props.running = False


@pytest.mark.parametrize("source, hint, demo", [
    ("COLLECTION", "New here? Try the demo:", True),
    ("FOLDER", "Pick a folder of models below", False),
    ("CATALOG", "Pick an asset library and a catalog below", False),
])
def test_the_hint_without_a_library_fits_the_chosen_source(addon, source, hint, demo):
    props = bpy.context.scene.clutter
    props.library_source = source
    log = draw_main(bpy.context)
    labels = " ".join(x[1] for x in log if x[0] == "label")
    assert hint in labels
    assert (("operator", "clutter.build_demo") in log) == demo
    assert demo or "demo" not in labels.lower()  # a source the user chose: no "New here?"
    if source == "CATALOG":
        props.asset_catalog = "Clutter"
    elif source == "FOLDER":
        props.library_folder = "//models"
    else:
        props.library_collection = bpy.data.collections.new("Lib")
    log = draw_main(bpy.context)
    assert hint not in " ".join(x[1] for x in log if x[0] == "label")  # a library named: no hint
    assert ("operator", "clutter.build_demo") not in log  # (the Advanced panel keeps one)


def test_module_missing_message(addon, tmp_path, monkeypatch):
    # A folder holding only a build for another Python.
    (tmp_path / "clutter_native.cpython-39-x86_64-linux-gnu.so").write_bytes(b"")
    monkeypatch.setattr(native, "_module", None)
    monkeypatch.delitem(sys.modules, "clutter_native", raising=False)
    with pytest.raises(ImportError) as info:
        native.load(str(tmp_path))
    msg = str(info.value)
    assert "another Python" in msg and "cpython-39" in msg and "3.11" in msg
    # The panel shows it.
    monkeypatch.setattr(panels, "module_problem", lambda: msg)
    log = draw_all(bpy.context)
    labels = " ".join(x[1] for x in log if x[0] == "label")
    assert "Native module not loaded" in labels and "another Python" in labels
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(ImportError, match="no clutter_native"):
        native.load(str(empty))
