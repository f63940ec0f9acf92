"""annotations.json's content, built without Blender: instance ids, world boxes, source files,
the document and its check."""

from __future__ import annotations

import math

import pytest

from clutter_panel.core import annotations as core


def test_instance_ids_furniture_by_name_then_items_in_order():
    ids = core.instance_ids(["sofa", "desk"], ["mug.clutter", "book.clutter"])
    assert ids == {"desk": 1, "sofa": 2, "mug.clutter": 3, "book.clutter": 4}
    with pytest.raises(ValueError, match="listed twice"):
        core.instance_ids(["desk"], ["desk"])
    with pytest.raises(ValueError, match="at most 65535"):
        core.instance_ids([], [f"o{i}" for i in range(65536)])


def test_world_box_of_a_turned_and_moved_box():
    c, s = math.cos(math.pi / 2), math.sin(math.pi / 2)  # 90 degrees about z, then moved by (1, 2, 3)
    m = [[c, -s, 0, 1], [s, c, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]
    box = core.world_box((-0.5, -0.1, 0.0), (0.5, 0.1, 0.2), m)
    assert box["min"] == pytest.approx([0.9, 1.5, 3.0]) and box["max"] == pytest.approx([1.1, 2.5, 3.2])
    assert len(box["corners"]) == 8
    assert sorted(map(tuple, box["corners"]))[0] == pytest.approx((0.9, 1.5, 3.0))


def test_source_file_found_again_from_the_class_path(tmp_path):
    (tmp_path / "kitchen" / "mugs").mkdir(parents=True)
    (tmp_path / "kitchen" / "mugs" / "tall mug.glb").write_bytes(b"")
    (tmp_path / "kitchen" / "mugs" / "notes.txt").write_bytes(b"")
    assert core.source_file(str(tmp_path), "kitchen/mugs/tall mug") == "kitchen/mugs/tall mug.glb"
    assert core.source_file(str(tmp_path), "kitchen/mugs/notes") is None
    assert core.source_file(str(tmp_path), "garden/pots/pot") is None
    assert core.source_file(None, "kitchen/mugs/tall mug") is None


def entry(i=3):
    eye = [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0.75], [0, 0, 0, 1]]
    return core.item_entry(i, "mug.clutter", "kitchen/mugs/mug", {"object": "mug", "mesh": "mug", "file": None},
                           eye, ((-0.05, -0.05, 0.0), (0.05, 0.05, 0.1)), ("desk", 4), 2, 0.9)


def test_item_entry_and_document():
    e = entry()
    assert e["class_path"] == "kitchen/mugs" and e["item"] == "kitchen/mugs/mug"
    assert e["region"] == {"object": "desk", "polygon": 4, "key": "desk:4"} and e["batch"] == 2
    assert e["bbox_world"]["min"] == pytest.approx([0.45, -0.05, 0.75])
    furniture = [core.furniture_entry(1, "desk", [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
                                      ((0, 0, 0), (1, 1, 1)))]
    doc = core.document("/scenes/room.blend", 7, {"count": 3, "threads": 4}, {"collection": "Lib"}, furniture, [e],
                        rejected=2, run={"output": "/tmp/x.blend"})
    assert core.check(doc) == []
    assert doc["scene"] == "room.blend" and doc["seed"] == 7 and doc["counts"] == {"placed": 1, "rejected": 2}
    assert "threads" not in doc["settings"]  # it changes no result, so two runs still compare equal
    assert "run" not in core.comparable(doc) and core.comparable(doc)["items"] == [e]
    with pytest.raises(ValueError, match="share an instance id"):
        core.document(None, 0, {}, {}, furniture, [entry(1)], 0, {})


def test_check_finds_what_is_missing():
    doc = core.document(None, 0, {}, {}, [], [entry()], 0, {})
    del doc["items"][0]["region"]
    assert core.check(doc) == ["items[0] lacks region"]
    assert core.check({"schema": "other"})[0].startswith("schema is 'other'")


def test_augment_options_for_annotations_and_the_id_pass():
    from clutter_panel.core import cli

    args = cli.parse(["--output", "o.blend", "--annotations", "a.json", "--instance-pass", "ids.png"])
    assert (args.annotations, args.instance_pass) == ("a.json", "ids.png")
    assert cli.parse(["--output", "o.blend"]).annotations is None
    with pytest.raises(cli.UsageError, match="--instance-pass must name a .png file"):
        cli.parse(["--output", "o.blend", "--instance-pass", "ids.exr"])
    with pytest.raises(cli.UsageError, match="--annotations in.blend is the input scene"):
        cli.parse(["--output", "o.blend", "--library", "L", "--annotations", "in.blend"], "in.blend")
