"""The capacity and the warnings: Find Regions tells how many items fit for every library source
(a folder or catalog is imported for it, and Augment reuses that import), the summary drops an old
library's estimate when the library changes, and the panel shows warnings until the next run."""

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import asset_catalog, library_io, panels, regions  # noqa: E402
from clutter_panel.properties import find_override  # noqa: E402
from clutter_panel.core import capacity  # noqa: E402
from test_addon_catalog import asset_library, use_catalog  # noqa: E402
from test_addon_panel import draw_panel  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


def demo_untagged(count=10):
    helpers.build_demo(count=count)
    for coll in bpy.data.collections:
        coll.clutter_tag.use = False  # the demo's tags name classes of the demo library
    return bpy.context.scene.clutter


def panel_text(icon):
    """The main panel's wrapped labels that start with ``icon``, each joined back into one line."""
    texts, current = [], None
    for entry in draw_panel(panels.CLUTTER_PT_main):
        if entry[0] != "label":
            continue
        if entry[2] == icon:
            current = [entry[1]]
            texts.append(current)
        elif entry[2] == "BLANK1" and current is not None:
            current.append(entry[1])
        else:
            current = None
    return [" ".join(t) for t in texts]


@pytest.mark.parametrize("source", ["FOLDER", "CATALOG"])
def test_find_regions_shows_the_capacity_for_every_library_source(source, assets_dir, tmp_path):
    props = demo_untagged()
    if source == "FOLDER":
        props.library_source, props.library_folder = "FOLDER", str(real_library_folder(assets_dir, tmp_path))
        imported = lambda: library_io.find_imported(props.library_folder)  # noqa: E731
    else:
        use_catalog(asset_library(tmp_path))
        imported = lambda: asset_catalog.find_imported(props.asset_library, props.asset_catalog)  # noqa: E731
    assert imported() is None
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    assert props.capacity > 0, props.region_summary
    assert props.region_summary.endswith(f"at most {props.capacity} items fit side by side")
    assert imported() is not None
    job = helpers.run_job()
    assert job._created_library is None  # Augment measures the same import, and does not redo it
    job.discard()


def test_the_panels_capacity_is_the_count_augment_caps_at():
    props = demo_untagged()
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    kept = [r for r in props.regions if not r.dropped]
    for r in kept[1:]:  # one region, and boxes only: a capacity small enough to place
        find_override(bpy.data.objects[r.object_name], r.first_polygon, create=True).enabled = False
    row = props.default_composition.add()
    row.class_path, row.weight = "storage/boxes", 1.0
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    assert 0 < props.capacity < 40, props.region_summary
    props.count = props.capacity + 1
    job = helpers.run_job()
    assert job.error is None
    assert any(f"count {props.count} is more than the regions can hold (at most {props.capacity} of" in w
               for w in job.result.warnings), job.result.warnings
    job.discard()


def test_a_new_library_drops_the_old_estimate():
    props = demo_untagged()
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    assert props.capacity > 0
    measured = props.region_summary
    props.library_collection = props.library_collection  # the same library: nothing changes
    assert props.region_summary == measured and props.capacity > 0
    props.library_source = "FOLDER"
    kept = [r for r in props.regions if not r.dropped]
    assert props.capacity == -1
    assert props.region_summary == (capacity.summary(len(kept), len(props.regions) - len(kept),
                                                     sum(r.area for r in kept), None) + capacity.LIBRARY_CHANGED)
    assert regions.known_capacity(props) is None


def test_warnings_stay_in_the_panel_until_the_next_run():
    props = demo_untagged()
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    props.count = props.capacity + 50
    shortfall = capacity.shortfall(props.count, props.capacity)
    assert shortfall in panel_text("ERROR")  # not only a report that the progress overwrites
    props.count = 8
    assert panel_text("ERROR") == []
    row = props.default_composition.add()
    row.class_path, row.weight = "stationery/books", 2.0  # a composition that warns
    assert bpy.ops.clutter.augment() == {"FINISHED"}
    warned = [w for w in panel_text("ERROR") if "normalised to 1" in w]
    assert len(warned) == 1 and props.last_warnings.splitlines() == [warned[0]]
    bpy.context.scene.frame_set(3)  # other work in between: the warning stays
    assert warned[0] in panel_text("ERROR")
    row.weight = 1.0
    assert bpy.ops.clutter.augment() == {"FINISHED"}  # the next run has none
    assert panel_text("ERROR") == [] and props.last_warnings == ""
