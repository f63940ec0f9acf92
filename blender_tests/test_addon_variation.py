"""Per-class variation: a class's scale range sizes each placed copy within it (its collider too:
what is placed still neither cuts in nor floats), its yaw range bounds how items turn, both come
from clutter.json or the collection's custom properties, which the Variation panel edits, and a bad
range is refused naming the class and the field."""

import json
import math

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import gathering, library_io, panels, writing  # noqa: E402
from clutter_panel.core import library as core_library  # noqa: E402
from test_addon_panel import draw_panel  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")

BOOKS = "stationery/books"
SCALE = (0.7, 0.9)
YAW = (20.0, 50.0)
SETTLE_TURN = 1.0  # degrees a settle may turn an item past its class's range (placement.cpp's kYawSlack)


def placed_scale_and_yaw(obj):
    """(scale, yaw in degrees) of a placed copy, relative to its library object (the demo's have
    identity transforms). The yaw is of whichever local axis lies level: X unless it stands on
    its X end (die faces +X / -X up), then Y, less a quarter turn."""
    m = np.array(obj.matrix_world)[:3, :3]
    scale = float(np.linalg.norm(m[:, 0]))
    r = m / scale
    if abs(r[2, 0]) < 0.5:
        yaw = math.degrees(math.atan2(r[1, 0], r[0, 0]))
    else:
        yaw = math.degrees(math.atan2(r[1, 1], r[0, 1])) - 90.0
    return scale, yaw


def in_range(yaw, lo, hi, slack):
    """Whether ``yaw`` lies in [lo - slack, hi + slack] modulo a full turn."""
    return any(lo - slack <= yaw + k * 360.0 <= hi + slack for k in (-1, 0, 1))


def demo_with_book_variation(count=30):
    parts = helpers.build_demo(count=count, seed=2)
    books = gathering.class_collection(bpy.context.scene.clutter, BOOKS)
    books["scale_range"] = list(SCALE)
    books["yaw_range"] = list(YAW)
    return parts


def test_scale_and_yaw_stay_within_the_class_ranges_and_placements_stay_plausible():
    parts = demo_with_book_variation()
    job = helpers.run_job()
    made = job.finish()
    books = [o for o in made if o[writing.ITEM_PROP].startswith(BOOKS + "/")]
    others = [o for o in made if not o[writing.ITEM_PROP].startswith(BOOKS + "/")]
    assert len(books) >= 4 and others, [o[writing.ITEM_PROP] for o in made]
    scales, yaws = zip(*(placed_scale_and_yaw(o) for o in books))
    assert all(SCALE[0] - 1e-6 <= s <= SCALE[1] + 1e-6 for s in scales), scales
    assert max(scales) - min(scales) > 0.02, scales  # drawn, not one factor for all
    assert all(in_range(y, *YAW, SETTLE_TURN) for y in yaws), yaws
    # The core reports the scale it placed at, and the written matrix carries it.
    by_name = dict(zip(job.object_names, job.result.placed))
    for o in books:
        assert placed_scale_and_yaw(o)[0] == pytest.approx(by_name[o.name].scale, rel=1e-6)
    # Classes without a range keep their size (matrix_world is float32).
    assert all(placed_scale_and_yaw(o)[0] == pytest.approx(1.0, abs=1e-6) for o in others)
    # The collider was scaled with the matrix: nothing cuts in, nothing floats.
    furniture = list(parts["furniture"].all_objects)
    assert helpers.overlaps(made, furniture) == []
    assert helpers.floating(made, furniture) == []


def test_without_ranges_every_item_keeps_its_size_and_turns_freely():
    helpers.build_demo(count=30, seed=2)
    made = helpers.run_job().finish()
    scales, yaws = zip(*(placed_scale_and_yaw(o) for o in made))
    assert all(s == pytest.approx(1.0, abs=1e-6) for s in scales)
    assert not all(in_range(y, *YAW, SETTLE_TURN) for y in yaws)  # the range above is a real limit


def test_clutter_json_ranges_reach_the_core_and_children_inherit_them(tmp_path):
    lib = tmp_path / "lib"
    (lib / "books").mkdir(parents=True)
    (lib / "books" / "clutter.json").write_text(json.dumps(
        {"scale_range": [0.9, 1.1], "yaw_range": [-10, 10], "items": {"slim": {"yaw_range": [80, 100]}}}))
    for name, size in (("slim", (0.1, 0.2, 0.02)), ("thick", (0.12, 0.2, 0.05))):
        bpy.ops.mesh.primitive_cube_add(size=1.0)
        obj = bpy.context.active_object
        obj.scale = size
        bpy.ops.object.transform_apply(scale=True)
        bpy.ops.export_mesh.stl(filepath=str(lib / "books" / f"{name}.stl"), use_selection=True)
        bpy.data.objects.remove(obj)
    coll = library_io.import_folder(str(lib))
    tree, _ = library_io.from_collection(coll)
    nodes = {n["path"]: n for n in core_library.to_native(tree)}
    assert nodes["books"]["scale_range"] == [0.9, 1.1] and nodes["books"]["yaw_range"] == [-10.0, 10.0]
    assert nodes["books/slim"]["yaw_range"] == [80.0, 100.0] and "scale_range" not in nodes["books/slim"]
    assert "yaw_range" not in nodes["books/thick"]  # inherited in the core, not copied


@pytest.mark.parametrize("key, value, message", [
    ("scale_range", [1.2, 0.8], "low end must not exceed its high end"),
    ("scale_range", [0.0, 1.0], "both ends must be > 0"),
    ("yaw_range", [0.0, 400.0], "at most 360 degrees"),
    ("yaw_range", [5.0], "must be [low, high]"),
])
def test_a_bad_range_is_refused_naming_the_class_and_the_field(key, value, message):
    helpers.build_demo(count=5)
    gathering.class_collection(bpy.context.scene.clutter, BOOKS)[key] = value
    with pytest.raises(ValueError, match=f"Collection 'books'.*{key}.*{message}".replace("[", r"\[")):
        helpers.run_job()


def test_the_variation_panel_adds_and_removes_a_class_range():
    helpers.build_demo(count=5)
    props = bpy.context.scene.clutter
    props.variation_class = BOOKS
    books = gathering.class_collection(props, BOOKS)
    log = draw_panel(panels.CLUTTER_PT_variation)
    adds = [e for e in log if e[0] == "operator" and e[1] == "clutter.variation_set"]
    assert [e[2] for e in adds] == ["Vary Scale", "Vary Yaw (°)"]
    assert bpy.ops.clutter.variation_set(key="scale_range") == {"FINISHED"}
    assert list(books["scale_range"]) == pytest.approx([0.8, 1.2])
    assert books.id_properties_ui("scale_range").as_dict()["min"] == pytest.approx(0.001)
    log = draw_panel(panels.CLUTTER_PT_variation)
    assert ("prop", '["scale_range"]', "Scale", True) in log
    assert bpy.ops.clutter.variation_set(key="scale_range", remove=True) == {"FINISHED"}
    assert "scale_range" not in books.keys()
    # A folder library's ranges live in its clutter.json: shown, not edited here.
    props.library_source = "FOLDER"
    props.library_folder = "/nonexistent"
    with pytest.raises(RuntimeError, match="clutter.json"):
        bpy.ops.clutter.variation_set(key="yaw_range")
