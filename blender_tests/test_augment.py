"""Augment: the job and the operator on the demo scene and on real models; cancel, undo, clear."""

import types

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import library_io, operators  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402


pytestmark = pytest.mark.usefixtures("addon_enabled")


def test_augment_demo_writes_linked_duplicates():
    parts = helpers.build_demo(count=20)
    furniture = set(parts["furniture"].all_objects) | set(bpy.data.collections["Room"].all_objects)
    bpy.context.view_layer.update()
    furn_hash = helpers.scene_hash(furniture)
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    assert helpers.scene_hash(furniture) == furn_hash  # the furniture is never modified
    props = bpy.context.scene.clutter
    out = props.output_collection
    made = helpers.clutter_objects()
    assert out is not None and set(made) == set(out.objects)
    assert len(made) == 20
    lib_objs = set(parts["library"].all_objects)
    tree, objs = library_io.from_collection(parts["library"])
    for o in made:
        src = objs[o["clutter_item"]]
        assert o.data is src.data and src in lib_objs  # linked duplicate: shared mesh
        assert o["clutter_region"].count(":") == 1
        assert isinstance(o["clutter_batch"], int) and 0.0 <= o["clutter_fitness"] <= 1.0 + 1e-9
    assert props.last_summary.startswith("placed 20")
    # Re-running replaces the previous result.
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    again = helpers.clutter_objects()
    assert len(again) == 20 and set(again) == set(out.objects)
    # Clear removes it all, and nothing else.
    assert bpy.ops.clutter.clear() == {"FINISHED"}
    assert helpers.clutter_objects() == [] and len(out.objects) == 0
    assert helpers.scene_hash(furniture) == furn_hash


def test_same_seed_same_result_across_runs():
    helpers.build_demo(count=20)

    def run():
        job = helpers.run_job()
        return np.array([p.matrix for p in job.result.placed])

    a, b = run(), run()
    assert np.array_equal(a, b)


def test_cancel_leaves_scene_unchanged(tmp_path, assets_dir):
    helpers.build_demo(count=60)
    for coll in bpy.data.collections:
        coll.clutter_tag.use = False  # the demo's tags name classes of the demo library
    props = bpy.context.scene.clutter
    # A folder library, so prepare() imports models that a cancel must remove again.
    props.library_source = "FOLDER"
    props.library_folder = str(real_library_folder(assets_dir, tmp_path))
    bpy.context.view_layer.update()
    before = helpers.scene_hash()
    job = helpers.run_job(cancel_after=0.0)
    assert job.cancelled and job.result is None
    job.discard()
    assert helpers.scene_hash() == before
    assert helpers.clutter_objects() == []


def test_modal_operator_esc_cancels_and_scene_is_unchanged():
    helpers.build_demo(count=80)
    bpy.context.view_layer.update()
    before = helpers.scene_hash()
    op = helpers.modal_operator()
    esc = types.SimpleNamespace(type="ESC", value="PRESS")
    timer = helpers.TIMER
    assert op.modal(bpy.context, timer) == {"RUNNING_MODAL"}  # prepared, and running
    assert op.modal(bpy.context, esc) == {"RUNNING_MODAL"}
    op._job.wait()
    assert op.modal(bpy.context, timer) == {"CANCELLED"}
    assert any(m == operators.CANCELLED for _, m in op.reports)
    assert helpers.scene_hash() == before


def test_modal_operator_polls_progress_then_finishes():
    helpers.build_demo(count=10)
    op = helpers.modal_operator()
    props = bpy.context.scene.clutter
    props.running = True
    timer = helpers.TIMER
    states = []
    while True:
        r = op.modal(bpy.context, timer)
        states.append(r)
        if r != {"RUNNING_MODAL"}:
            break
        op._job.wait(0.05)
    assert states[-1] == {"FINISHED"} and not props.running
    assert len(helpers.clutter_objects()) == 10
    assert any(m.startswith("Clutter: placed 10") for _, m in op.reports)
    mouse = types.SimpleNamespace(type="MOUSEMOVE", value="NOTHING")
    op = helpers.modal_operator()  # other events pass through to Blender (the UI stays live)
    assert op.modal(bpy.context, mouse) == {"PASS_THROUGH"}


def test_undo_restores_the_scene():
    helpers.build_demo(count=12)
    win = bpy.context.window_manager.windows[0]
    area = [a for a in win.screen.areas if a.type == "VIEW_3D"][0]
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        bpy.ops.ed.undo_push(message="before clutter")
        bpy.context.view_layer.update()
        before = helpers.scene_hash()
        assert "UNDO" in bpy.types.CLUTTER_OT_augment.bl_options
        assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
        # The push that Blender makes after an UNDO operator run from the UI (asking bpy.ops for it
        # with its undo argument crashes Blender 3.4 in background mode, so push it here).
        bpy.ops.ed.undo_push(message="Augment")
        assert len(helpers.clutter_objects()) == 12
        assert helpers.scene_hash() != before
        bpy.ops.ed.undo()
    assert helpers.clutter_objects() == []
    assert helpers.scene_hash() == before


def test_error_leaves_scene_unchanged():
    helpers.build_demo(count=5)
    props = bpy.context.scene.clutter
    row = props.default_composition.add()
    row.class_path, row.weight = "no/such/class", 1.0
    bpy.context.view_layer.update()
    before = helpers.scene_hash()
    with pytest.raises(RuntimeError, match="no/such/class"):
        bpy.ops.clutter.augment("EXEC_DEFAULT")
    assert helpers.scene_hash() == before


def real_scene(assets_dir, tmp_path, count=12):
    """Desk, bookcase and chest of drawers as furniture; book, paper pad, pen, mug and stapler as a folder."""
    helpers.setup_addon()
    furniture = helpers.import_furniture(
        assets_dir, {"office_desk": (0, 0, 0), "medieval_bookcase": (1.6, 0, 0), "chest_of_drawers_01": (3.0, 0, 0)})
    props = bpy.context.scene.clutter
    props.furniture_collection = furniture
    props.library_source = "FOLDER"
    props.library_folder = str(real_library_folder(assets_dir, tmp_path))
    props.count = count
    props.visibility_rays = 64
    bpy.context.view_layer.update()
    return furniture


def test_augment_real_models(assets_dir, tmp_path):
    furniture = real_scene(assets_dir, tmp_path)
    furn_hash = helpers.scene_hash(set(furniture.all_objects))
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    assert helpers.scene_hash(set(furniture.all_objects)) == furn_hash
    made = helpers.clutter_objects()
    assert len(made) >= 8, bpy.context.scene.clutter.last_summary
    for o in made:
        assert not o.clutter_regions  # nothing was written to furniture either
        assert o["clutter_region"].split(":")[0] in {f.name for f in furniture.all_objects}
        # No clutter on the hidden drawer bottoms.
        assert not o["clutter_region"].startswith("drawer_")
