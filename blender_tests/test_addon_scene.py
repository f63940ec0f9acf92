"""No side effects on the user's scene: its settings (render engine, active object, selection,
frame, colour management...) as scene_state hashes them, unchanged by a folder import, Find
Regions, Augment, a cancel and Clear; the region preview never rendered, never offered by a picker,
never furniture or library."""

import types

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import gathering, library_io, operators, preview, scene_state, writing  # noqa: E402
from clutter_panel import properties  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


def user_scene():
    """The demo, with the settings a user might have that the add-on must not touch."""
    helpers.build_demo(count=20)
    for coll in bpy.data.collections:
        coll.clutter_tag.use = False  # the demo's tags name classes of the demo library
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.frame_current = 7
    scene.view_settings.view_transform = "Standard"
    desk = bpy.data.objects["desk"]
    bpy.context.view_layer.objects.active = desk
    desk.select_set(True)
    bpy.data.objects["sofa"].select_set(True)
    return scene


def op_run(name):
    """Run an operator as the panel does and return its reports."""
    result = getattr(bpy.ops.clutter, name)()
    assert result == {"FINISHED"}, (name, result)


def test_settings_hash_sees_what_an_importer_changes():
    user_scene()
    before = scene_state.settings_hash()
    for change in (lambda s: setattr(s.render, "engine", "BLENDER_EEVEE"),
                   lambda s: setattr(bpy.context.view_layer.objects, "active", None),
                   lambda s: bpy.data.objects["desk"].select_set(False),
                   lambda s: setattr(s, "frame_current", 1),
                   lambda s: setattr(s.view_settings, "view_transform", "Filmic")):
        snap = scene_state.snapshot()
        change(bpy.context.scene)
        assert scene_state.settings_hash() != before
        scene_state.restore(snap)
        assert scene_state.settings_hash() == before


def test_folder_import_keeps_engine_selection_and_active(assets_dir, tmp_path):
    user_scene()
    before = scene_state.settings_hash()
    lib = library_io.import_folder(str(real_library_folder(assets_dir, tmp_path)))
    assert len(lib.all_objects) == 5  # it did import (and the glTF importer did switch to Eevee)
    assert bpy.context.scene.render.engine == "BLENDER_WORKBENCH"
    assert bpy.context.view_layer.objects.active.name == "desk"
    assert scene_state.settings_hash() == before


def test_find_regions_augment_cancel_and_clear_keep_the_settings(assets_dir, tmp_path):
    scene = user_scene()
    props = scene.clutter
    props.library_source = "FOLDER"
    props.library_folder = str(real_library_folder(assets_dir, tmp_path))
    before = scene_state.settings_hash()
    op_run("find_regions")  # imports the folder, to measure the capacity
    assert scene_state.settings_hash() == before
    imported = library_io.find_imported(props.library_folder)
    assert imported is not None
    # A cancelled run keeps the settings, and the import it did not make (a cancel while importing
    # removes its own: test_cancel_while_importing_removes_the_import_and_keeps_the_settings).
    job = helpers.run_job(cancel_after=0.0)
    assert job.cancelled
    job.discard()
    assert scene_state.settings_hash() == before
    assert library_io.find_imported(props.library_folder) == imported
    op_run("augment")  # imports the folder, runs, writes
    assert helpers.clutter_objects()
    assert scene_state.settings_hash() == before
    op_run("clear")
    assert scene_state.settings_hash() == before
    assert scene.render.engine == "BLENDER_WORKBENCH" and scene.frame_current == 7


def test_cancel_while_importing_removes_the_import_and_keeps_the_settings(assets_dir, tmp_path):
    scene = user_scene()
    props = scene.clutter
    props.library_source = "FOLDER"
    props.library_folder = str(real_library_folder(assets_dir, tmp_path))
    bpy.context.view_layer.update()  # matrices evaluated, as the hash reads them
    before_settings, before_scene = scene_state.settings_hash(), helpers.scene_hash()
    op = helpers.modal_operator()
    next(op._steps)  # the file count
    next(op._steps)  # one file imported
    assert op._job.importing and op._job.stage == "Importing 1 of 5 files"
    esc = types.SimpleNamespace(type="ESC", value="PRESS")
    assert op.modal(bpy.context, esc) == {"CANCELLED"}
    assert ({"WARNING"}, operators.CANCELLED) in op.reports
    assert scene_state.settings_hash() == before_settings
    assert helpers.scene_hash() == before_scene


def picker_offers(prop_name, coll):
    """Whether the picker ``prop_name`` lists ``coll``: its poll function, as Blender calls it."""
    deferred = properties.ClutterSettings.__annotations__[prop_name]
    if isinstance(deferred, str):  # the module's postponed annotations, as Blender evaluates them
        deferred = eval(deferred, vars(properties))
    return deferred.keywords["poll"](bpy.context.scene.clutter, coll)


def test_preview_is_not_rendered_not_picked_not_gathered():
    scene = user_scene()
    props = scene.clutter
    op_run("find_regions")
    coll = preview.collection()
    obj = bpy.data.objects[preview.OBJECT_NAME]
    assert coll.hide_render and obj.hide_render
    assert all(o.hide_render for o in coll.objects)  # the highlight too
    for name in ("library_collection", "furniture_collection", "output_collection"):
        assert not picker_offers(name, coll), name
        assert picker_offers(name, bpy.data.collections["Furniture"]), name
    furniture, obstacles = gathering.gather_furniture(scene, bpy.context.view_layer, props)
    assert obj not in furniture and obj not in obstacles
    # Not in a library either, even when the user puts it under their library collection.
    props.library_collection.children.link(coll)
    tree, objects = library_io.from_collection(props.library_collection)
    assert preview.COLLECTION_NAME not in tree.class_paths() and obj not in objects.values()
    assert preview.COLLECTION_NAME not in gathering.library_class_paths(props)
    props.library_collection.children.unlink(coll)
    # Augment leaves the preview in place, still out of renders; the CLI's regions picture shows it.
    op_run("augment")
    assert preview.collection().hide_render
    was = preview.set_rendered(True)
    assert was is False and not obj.hide_render
    preview.set_rendered(False)
    assert obj.hide_render


def test_pickers_leave_out_generated_and_imported_collections(assets_dir, tmp_path):
    user_scene()
    op_run("augment")
    out = writing.output_collection(bpy.context.scene, bpy.context.scene.clutter, create=False)
    assert not picker_offers("furniture_collection", out)
    assert not picker_offers("library_collection", out)
    lib = library_io.import_folder(str(real_library_folder(assets_dir, tmp_path)))
    assert not picker_offers("furniture_collection", lib)
    assert picker_offers("library_collection", lib)
