"""A run that the scene changes under: the undo keys are refused while Augment runs; an undo from
the menu, a file load, a switch to another scene, or deleting the furniture or the output
collection cancels it with a message, never with a traceback or a result lost without a word."""

import time
import types

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import augment_job, operators  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


def started(count=12):
    """A modal run on the demo, one tick in, registered as running (as invoke does)."""
    op = helpers.modal_operator()
    operators.RUNNING.append(op)
    assert op.modal(bpy.context, helpers.TIMER) == {"RUNNING_MODAL"}
    return op


def run_out(op):
    while True:
        state = op.modal(bpy.context, helpers.TIMER)
        if state != {"RUNNING_MODAL"}:
            return state
        op._job.wait(0.05)


def test_the_undo_keys_are_refused_and_the_run_goes_on():
    helpers.build_demo(count=12)
    op = started()
    for shift in (False, True):  # undo, redo
        key = types.SimpleNamespace(type="Z", value="PRESS", ctrl=True, shift=shift, alt=False, oskey=False)
        assert op.modal(bpy.context, key) == {"RUNNING_MODAL"}  # eaten, not passed to Blender
    assert op.reports.count(({"WARNING"}, operators.UNDO_REFUSED)) == 2
    plain = types.SimpleNamespace(type="Z", value="PRESS", ctrl=False, shift=False, alt=False, oskey=False)
    assert op.modal(bpy.context, plain) == {"PASS_THROUGH"}
    assert run_out(op) == {"FINISHED"} and len(helpers.clutter_objects()) == 12
    assert not operators.RUNNING


@pytest.mark.parametrize("when", ["placing", "importing"])
def test_an_undo_from_the_menu_cancels_the_run_with_a_message(when, assets_dir, tmp_path, monkeypatch):
    helpers.build_demo(count=40)
    if when == "importing":  # a folder library, a file a tick: the undo comes between two files
        for coll in bpy.data.collections:
            coll.clutter_tag.use = False
        props = bpy.context.scene.clutter
        props.library_source, props.library_folder = "FOLDER", str(real_library_folder(assets_dir, tmp_path))
        monkeypatch.setattr(operators, "IMPORT_BUDGET", 0.0)
    win = bpy.context.window_manager.windows[0]
    area = next(a for a in win.screen.areas if a.type == "VIEW_3D")
    with bpy.context.temp_override(window=win, area=area, screen=win.screen):
        bpy.ops.ed.undo_push(message="demo")
        bpy.context.scene.clutter.seed = 3
        bpy.ops.ed.undo_push(message="seed")
        op = started()
        assert op._job.importing == (when == "importing")
        assert not operators.CLUTTER_OT_augment.poll(bpy.context)
        bpy.ops.ed.undo()  # Edit > Undo: no key to refuse; the scene the job read is freed
        assert run_out(op) == {"CANCELLED"}
    props = bpy.context.scene.clutter
    assert props.seed == 0 and not props.running  # the undo was done
    assert props.last_summary == "Cancelled: an undo came during the run. Nothing was written"
    assert ({"WARNING"}, props.last_summary) in op.reports
    assert helpers.clutter_objects() == [] and not operators.RUNNING
    assert operators.CLUTTER_OT_augment.poll(bpy.context)


def test_a_file_load_cancels_the_run():
    helpers.build_demo(count=40)
    op = started()
    operators.HANDLERS["load_pre"]()  # as Blender calls it before reading the file
    op.cancel(bpy.context)  # then aborts the operator
    assert ({"WARNING"}, "Clutter: cancelled: a file load came during the run") in op.reports
    assert op._job.done and op._job.cancelled and not operators.RUNNING
    assert not bpy.context.scene.clutter.running


def test_a_switch_to_another_scene_cancels_the_run():
    helpers.build_demo(count=40)
    first = bpy.context.scene
    op = started()
    bpy.context.window.scene = bpy.data.scenes.new("Other")
    assert run_out(op) == {"CANCELLED"}
    assert first.clutter.last_summary == ("Cancelled: the window switched to scene 'Other' during the run. "
                                          "Nothing was written")
    assert not first.clutter.running and not any(helpers.clutter_objects(first))


@pytest.mark.parametrize("what", ["furniture", "library item", "output collection"])
def test_deleting_what_the_result_needs_cancels_the_run(what):
    helpers.build_demo(count=6)
    assert bpy.ops.clutter.augment() == {"FINISHED"}
    before = [o.name for o in helpers.clutter_objects()]
    props = bpy.context.scene.clutter
    props.count = 40
    op = started()
    if what == "furniture":
        name = "desk"
        bpy.data.objects.remove(bpy.data.objects[name])
    elif what == "library item":
        name = next(iter(op._job.item_objects.values())).name
        bpy.data.objects.remove(bpy.data.objects[name])
    else:
        name = props.output_collection.name
        bpy.data.collections.remove(props.output_collection)
    assert run_out(op) == {"CANCELLED"}
    assert props.last_summary == f"Cancelled: the {what} {name!r} was deleted or renamed during the run. " \
                                 "Nothing was written"
    assert not props.running and not operators.RUNNING
    if what != "output collection":  # the previous result is still there
        assert [o.name for o in helpers.clutter_objects()] == before


def test_what_the_result_needs_is_looked_up_a_few_times_a_second(monkeypatch):
    """The timer ticks 20 times a second; the furniture and library items are looked up at most
    every LOST_EVERY seconds of it, and a deletion is still found: at the next look, or at once
    when the run ends."""
    helpers.build_demo(count=400)  # seconds of work, so the ticks below find it running
    now, looks, real = [100.0], [], augment_job._pointers_by_name
    monkeypatch.setattr(augment_job, "_clock", lambda: now[0])
    monkeypatch.setattr(augment_job, "_pointers_by_name", lambda table: looks.append(table) or real(table))
    op = started()
    while op._job.importing or not op._job._needs:
        op.modal(bpy.context, helpers.TIMER)
    now[0] += augment_job.LOST_EVERY
    assert op.modal(bpy.context, helpers.TIMER) == {"RUNNING_MODAL"} and looks
    del looks[:]
    for _ in range(5):  # within LOST_EVERY: no look
        now[0] += augment_job.LOST_EVERY / 10
        assert op.modal(bpy.context, helpers.TIMER) == {"RUNNING_MODAL"} or op._job.done
    assert looks == []
    bpy.data.objects.remove(bpy.data.objects["desk"])
    now[0] += augment_job.LOST_EVERY
    assert run_out(op) == {"CANCELLED"} and looks
    assert bpy.context.scene.clutter.last_summary.startswith("Cancelled: the furniture 'desk' was deleted")


def test_a_deletion_the_ticks_have_not_looked_for_is_found_when_the_run_ends(monkeypatch):
    helpers.build_demo(count=12)
    monkeypatch.setattr(augment_job, "LOST_EVERY", 1e9)  # the ticks look once, then never again
    op = started()
    while op._job.importing or not op._job._needs:
        op.modal(bpy.context, helpers.TIMER)
    bpy.data.objects.remove(bpy.data.objects["desk"])
    assert run_out(op) == {"CANCELLED"}
    assert bpy.context.scene.clutter.last_summary.startswith("Cancelled: the furniture 'desk' was deleted")
    assert helpers.clutter_objects() == []


def test_a_look_is_one_pass_over_a_big_scene():
    """4000 furniture objects among 8000: a look took a walk of the table per name (about 0.5 s
    at 20 looks a second); it is one pass per table now."""
    helpers.build_demo(count=6)
    job = augment_job.AugmentJob(bpy.context)
    mesh = bpy.data.meshes.new("m")
    blocks = [bpy.data.objects.new(f"furniture_{i:05d}", mesh) for i in range(8000)]
    job._needs = [("objects", b.name, b.as_pointer(), f"the furniture {b.name!r}") for b in blocks[::2]]
    start = time.perf_counter()
    assert job.lost() is None
    assert time.perf_counter() - start < 0.05
    bpy.data.objects.remove(blocks[-2])
    assert job.lost() == "the furniture 'furniture_07998' was deleted or renamed during the run"
    blocks[0].name = "renamed"
    assert job.lost() == "the furniture 'furniture_00000' was deleted or renamed during the run"


def test_an_unexpected_error_ends_the_run_and_frees_the_buttons(monkeypatch):
    helpers.build_demo(count=40)
    op = started()
    monkeypatch.setattr(type(op._job), "lost", lambda job, **_: job.no_such_attribute)  # any bug, mid-run
    assert op.modal(bpy.context, helpers.TIMER) == {"CANCELLED"}
    assert any(kind == {"ERROR"} and "no_such_attribute" in m for kind, m in op.reports)
    assert not operators.RUNNING and not bpy.context.scene.clutter.running
    assert operators.CLUTTER_OT_augment.poll(bpy.context)


def test_a_cleanup_that_fails_too_still_frees_the_buttons(monkeypatch):
    helpers.build_demo(count=40)
    op = started()
    monkeypatch.setattr(type(op._job), "lost", lambda job, **_: job.no_such_attribute)

    def discard(job):
        raise ReferenceError("StructRNA of type Collection has been removed")

    monkeypatch.setattr(type(op._job), "discard", discard)
    assert op.modal(bpy.context, helpers.TIMER) == {"CANCELLED"}
    assert any(kind == {"ERROR"} and "has been removed" in m for kind, m in op.reports)
    assert not operators.RUNNING and not bpy.context.scene.clutter.running
    assert operators.CLUTTER_OT_augment.poll(bpy.context)
