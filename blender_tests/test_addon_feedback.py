"""Honest feedback: a run's progress only goes forward and in small steps (an import's files, then
the core's items), a cancel says the previous result was kept, Clear resets the summary, and
Find Regions tells how many items the regions hold."""

import time
import types

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import augment_job, operators, regions  # noqa: E402
from clutter_panel.core import capacity  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")

MAX_STEP = 0.15


def progress_of_a_run(poll=0.005):
    """The progress the panel shows, tick by tick, through a whole modal run."""
    op = helpers.modal_operator()
    props = bpy.context.scene.clutter
    timer = helpers.TIMER
    seen, statuses = [0.0], []
    while True:
        state = op.modal(bpy.context, timer)
        if state != {"RUNNING_MODAL"}:
            break
        seen.append(props.progress)
        statuses.append(props.status)
        time.sleep(poll)
    assert state == {"FINISHED"}, op.reports
    seen.append(1.0)
    return seen, statuses, op


def check_smooth(seen):
    steps = [b - a for a, b in zip(seen, seen[1:])]
    assert min(steps) >= 0, f"progress went back: {seen}"
    assert max(steps) <= MAX_STEP, f"progress jumped by {max(steps):.0%}: {seen}"


def test_progress_is_monotonic_and_smooth_with_a_folder_import(assets_dir, tmp_path):
    helpers.build_demo(count=40)
    for coll in bpy.data.collections:
        coll.clutter_tag.use = False  # the demo's tags name classes of the demo library
    props = bpy.context.scene.clutter
    props.library_source = "FOLDER"
    props.library_folder = str(real_library_folder(assets_dir, tmp_path))
    operators.IMPORT_BUDGET, budget = 0.0, operators.IMPORT_BUDGET  # one file per tick: 5 steps of 4%
    try:
        seen, statuses, _ = progress_of_a_run()
    finally:
        operators.IMPORT_BUDGET = budget
    check_smooth(seen)
    importing = [s for s in statuses if s.startswith("Importing")]
    assert importing and importing[-1] == "Importing 5 of 5 files"
    assert any(s.startswith("Placing clutter") for s in statuses)
    # The import has its share, then placement takes over from it.
    assert augment_job.AugmentJob.IMPORT_SHARE in [round(p, 6) for p in seen]


def test_progress_is_per_item_in_placement():
    helpers.build_demo(count=60)
    seen, _, op = progress_of_a_run(poll=0.002)
    check_smooth(seen)
    assert len(set(seen)) > 10, seen  # not a jump from 0 to done


def test_cancel_says_the_previous_result_was_kept():
    helpers.build_demo(count=12)
    assert bpy.ops.clutter.augment() == {"FINISHED"}
    props = bpy.context.scene.clutter
    first = [(o.name, tuple(map(tuple, o.matrix_world))) for o in helpers.clutter_objects()]
    assert props.last_summary.startswith("placed 12")
    op = helpers.modal_operator()
    timer = helpers.TIMER
    esc = types.SimpleNamespace(type="ESC", value="PRESS")
    op.modal(bpy.context, timer)
    op.modal(bpy.context, esc)
    op._job.wait()
    assert op.modal(bpy.context, timer) == {"CANCELLED"}
    assert props.last_summary == operators.CANCELLED == "Cancelled: the previous result was kept"
    assert ({"WARNING"}, operators.CANCELLED) in op.reports
    assert [(o.name, tuple(map(tuple, o.matrix_world))) for o in helpers.clutter_objects()] == first


def test_failure_says_so_and_keeps_the_result():
    helpers.build_demo(count=5)
    assert bpy.ops.clutter.augment() == {"FINISHED"}
    props = bpy.context.scene.clutter
    props.library_collection = None
    props.library_source = "COLLECTION"
    with pytest.raises(RuntimeError, match="no library collection is set"):
        bpy.ops.clutter.augment()  # bpy.ops raises what the operator reports as an error
    assert len(helpers.clutter_objects()) == 5
    assert props.last_summary == "Failed: no library collection is set. The previous result was kept"
    props.last_summary = ""
    op = helpers.modal_operator()  # the modal path reports a failed preparation the same way
    assert op.modal(bpy.context, helpers.TIMER) == {"CANCELLED"}
    assert props.last_summary.startswith("Failed: no library collection is set")
    assert props.last_summary.endswith("The previous result was kept")


def test_clear_resets_the_summary():
    helpers.build_demo(count=6)
    props = bpy.context.scene.clutter
    assert bpy.ops.clutter.augment() == {"FINISHED"}
    assert props.last_summary.startswith("placed 6")
    assert bpy.ops.clutter.clear() == {"FINISHED"}
    assert props.last_summary == "" and helpers.clutter_objects() == []


def test_capacity_after_find_regions_and_before_a_run():
    helpers.build_demo(count=20)
    props = bpy.context.scene.clutter
    assert props.capacity == -1 and props.region_summary == ""
    analysis, _ = regions.find_regions(bpy.context, build_preview=False)
    kept = [r.area for r in props.regions if not r.dropped]
    assert props.capacity == analysis.capacity > 20  # the core's, which Augment caps the count at
    assert f"at most {props.capacity} items fit side by side" in props.region_summary
    assert props.region_summary.startswith(f"{len(kept)} regions")
    # Asking for more than that warns before the run starts.
    props.count = props.capacity + 50
    op = helpers.modal_operator()
    op._warn_capacity(bpy.context)
    assert any(kind == {"WARNING"} and f"at most {props.capacity} side by side" in m for kind, m in op.reports)
    op._steps.close()
    props.count = 10
    op.reports.clear()
    op._warn_capacity(bpy.context)
    assert op.reports == []


def test_capacity_words():
    assert capacity.shortfall(5, 5) is None and capacity.shortfall(6, None) is None
    assert capacity.shortfall(6, 5) == "6 items asked for, but the regions hold at most 5 side by side: " \
        "5 are placed at most"
    assert capacity.summary(2, 1, 1.5, 7) == "2 regions (1 dismissed), 1.50 m\u00b2: at most 7 items fit side by side"


def test_the_progress_label_is_the_stage_and_its_percent():
    """Blender draws a slider as "text: value": the text is the stage alone, the value a percent."""
    from test_addon_panel import draw_panel

    from clutter_panel import panels

    helpers.build_demo(count=400)  # seconds of work: still running when placement has begun
    op = helpers.modal_operator()
    props = bpy.context.scene.clutter
    props.running = True
    timer = helpers.TIMER
    assert op.modal(bpy.context, timer) == {"RUNNING_MODAL"}
    deadline = time.monotonic() + 60
    while props.progress <= 0.1:  # past the analysis, into placement
        assert time.monotonic() < deadline, "the job never got to placing"
        op._job.wait(0.05)
        assert op.modal(bpy.context, timer) == {"RUNNING_MODAL"}
    bar = [x for x in draw_panel(panels.CLUTTER_PT_main) if x[0] == "prop" and "progress" in x[1]]
    assert len(bar) == 1
    _, name, text, _ = bar[0]
    assert text == "Placing clutter"  # no percent of its own, no hint that the bar would cut
    rna = type(props).bl_rna.properties[name]
    assert rna.subtype == "PERCENTAGE" and rna.precision == 0
    assert getattr(props, name) == pytest.approx(100 * props.progress) and props.progress > 0
    op._job.cancel()
    op._job.wait()
    op.modal(bpy.context, timer)
