"""Messages and names: drop reasons in cm², cm and percent rather than the core's nine digits, imports
that leave plain collection names to the user, and pickers whose "Whole Library" is a choice (not a
heading) that a new row shows, with no console warning on every read."""

import re

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import asset_catalog, gathering, library_io, properties  # noqa: E402
from clutter_panel.core import reasons  # noqa: E402
from test_addon_catalog import asset_library  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


def test_drop_reasons_are_in_units():
    helpers.build_demo(count=5)
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    shown = [r.drop_reason for r in bpy.context.scene.clutter.regions if r.dropped]
    small = [t for t in shown if t.startswith("area ")]
    assert small and all(re.fullmatch(r"area \d+(\.\d)? cm\u00b2 is below the minimum 100 cm\u00b2", t) for t in small)
    assert not any(re.search(r"\d\.\d{4,}", t) for t in shown), shown  # no float noise anywhere
    # A scene in centimetres: the same reason, its numbers in scene units, reads the same.
    assert reasons.readable("area 59.1108461 is below the minimum area 100", 100.0) == \
        reasons.readable("area 0.00591108461 is below the minimum area 0.00999999978") == \
        "area 59 cm\u00b2 is below the minimum 100 cm\u00b2"
    assert reasons.readable("visibility 0.0625 is below the threshold 0.1") == \
        "visibility 6% is below the threshold 10%"


def test_imports_leave_plain_collection_names_to_the_user(assets_dir, tmp_path):
    helpers.setup_addon()
    library_io.import_folder(str(real_library_folder(assets_dir, tmp_path)))
    library_io.drain(asset_catalog.import_catalog_steps(str(asset_library(tmp_path)), "Clutter", []))
    for name in ("stationery", "books", "kitchen", "desk"):
        assert bpy.data.collections.new(name).name == name  # not "stationery.001"
    props = bpy.context.scene.clutter
    props.library_source, props.library_folder = "FOLDER", str(tmp_path / "real_lib")
    assert "stationery/books" in gathering.library_class_paths(props)  # the classes keep their names


def test_whole_library_is_a_choice_and_nothing_reads_blank(capfd):
    helpers.build_demo(count=5)
    props = bpy.context.scene.clutter
    row = props.default_composition.add()
    capfd.readouterr()
    assert props.variation_class == properties.WHOLE and row.class_choice == properties.WHOLE
    assert properties.variation_path(props) == "" and row.class_path == ""
    out, err = capfd.readouterr()
    assert "pyrna_enum_to_py" not in out + err
    items = properties._class_path_items(row, bpy.context)
    assert items[0][:2] == (properties.WHOLE, "Whole Library") and all(i[0] for i in items)
    row.class_choice = "stationery/books"
    row.class_choice = properties.WHOLE  # the whole library can be picked again
    assert row.class_path == ""
    props.library_source, props.asset_catalog = "CATALOG", ""
    assert props.asset_catalog_choice == properties.WHOLE
    assert all(i[0] for i in properties._catalog_items(props, bpy.context))
