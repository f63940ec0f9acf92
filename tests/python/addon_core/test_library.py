"""The library tree marshalled for the native module, parents first (core/library.py)."""

import pytest

from clutter_panel.core import library as lib


def small_tree():
    books = lib.ClassNode("books", {"batch_likelihood": 0.7},
                          items=[lib.ItemNode("novel", (0.1, 0.2, 0.03), (0, 0, 0.015),
                                              [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])])
    mugs = lib.ClassNode("mugs", items=[lib.ItemNode("mug", (0.08, 0.08, 0.1), (0, 0, 0.05))])
    return lib.ClassNode("root", {"neatness": 0.3, "edge_weight": 9},
                         classes=[lib.ClassNode("stationery", classes=[books]), mugs])


def test_library_to_native_parents_first_and_root_params_pushed_down():
    nodes = lib.to_native(small_tree())
    paths = [n["path"] for n in nodes]
    assert paths == ["stationery", "stationery/books", "stationery/books/novel", "mugs", "mugs/mug"]
    for i, n in enumerate(nodes):
        parent = n["path"].rpartition("/")[0]
        assert not parent or parent in paths[:i]
    by = {n["path"]: n for n in nodes}
    assert by["stationery"]["neatness"] == 0.3 and by["mugs"]["neatness"] == 0.3
    assert "edge_weight" not in by["stationery"]  # the root's edge weight means nothing
    assert by["stationery/books"]["batch_likelihood"] == 0.7
    assert by["stationery/books/novel"]["item"] and len(by["stationery/books/novel"]["hull"]) == 4
    assert "hull" not in by["mugs/mug"]
    assert small_tree().class_paths() == ["stationery", "stationery/books", "mugs"]


def test_library_to_native_rejects_bad_items():
    tree = lib.ClassNode("r", items=[lib.ItemNode("flat", (0.1, 0.0, 0.1), (0, 0, 0))])
    with pytest.raises(ValueError, match="'flat': size"):
        lib.to_native(tree)
    with pytest.raises(ValueError, match="no items"):
        lib.to_native(lib.ClassNode("r", classes=[lib.ClassNode("empty")]))
    assert lib.clean_name("a/b ") == "a_b" and lib.clean_name("") == "unnamed"
