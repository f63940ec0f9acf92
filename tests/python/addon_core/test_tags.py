"""Tags from the panel and from --tags JSON: compositions, region keys, overrides (core/tags.py)."""

import pytest

from clutter_panel.core import tags


LIBRARY = [dict(path="books"), dict(path="books/novel", item=True, size=(0.15, 0.22, 0.03)),
           dict(path="mugs"), dict(path="mugs/mug", item=True, size=(0.09, 0.09, 0.1))]


def test_compositions_merge_rows_and_the_core_normalises_them_with_its_warning():
    w = []
    c = tags.normalise_composition([("books/", 2), ("/mugs", 2), ("books", 0)], "desk", LIBRARY, w)
    assert c == {"books": 0.5, "mugs": 0.5} and len(w) == 1
    assert w[0] == "tag 'desk': composition weights sum to 4, normalised to 1"  # the core's words
    w = []
    assert tags.normalise_composition([("books", 0.3), ("mugs", 0.7000000149)], "t", LIBRARY, w)
    assert w == []  # single-precision noise is no warning
    with pytest.raises(ValueError, match=r"tag 'desk': unknown class path 'pens' in the library "
                                         r"\(classes: books, mugs\)"):
        tags.normalise_composition([("pens", 1)], "desk", LIBRARY)
    with pytest.raises(ValueError, match=">= 0"):
        tags.normalise_composition([("books", -1)], "desk", LIBRARY)
    with pytest.raises(ValueError, match="every composition weight is 0"):
        tags.normalise_composition([("books", 0)], "desk", LIBRARY)
    assert tags.normalise_composition([], "x", LIBRARY) == {}
    # Without a library the rows are only merged: place_clutter checks them against its own.
    assert tags.normalise_composition([("books/", 2), ("books", -1)], "desk") == {"books": 1.0}
    # but a weight no composition may hold is refused where it is read (a --tags file), before a
    # property bounded at 0 could clamp it.
    for bad in (-1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="objects.desk: weight of 'books' must be finite and >= 0"):
            tags.normalise_composition([("books", bad)], "objects.desk")


def test_tags_take_the_cores_defaults(cn):
    assert tags.make_tag({}) == {"composition": {}, **cn.defaults()["tag"]}
    override = tags.make_override("desk", 5)
    assert {k: override[k] for k in ("enabled", "weight_scale")} == cn.defaults()["region_override"]


def test_region_keys_and_tag_files():
    assert tags.region_key("desk.001", 17) == "desk.001:17"
    assert tags.parse_region_key("a:b:3") == ("a:b", 3)
    with pytest.raises(ValueError):
        tags.parse_region_key("desk")
    t = tags.tags_from_json({
        "default": {"composition": {"books": 1}},
        "collections": {"Desk": {"composition": {"books": 1, "mugs": 1}, "attraction": 2, "neatness": 0.5}},
        "regions": [{"object": "desk", "polygon": 5, "enabled": False}],
    }, LIBRARY, [])
    assert t["collections"]["Desk"] == {"composition": {"books": 0.5, "mugs": 0.5}, "attraction": 2.0,
                                        "neatness": 0.5}
    assert t["regions"] == [{"object": "desk", "polygon": 5, "enabled": False, "weight_scale": 1.0}]
    for bad in ({"nope": {}}, {"default": {"composition": {"books": 1}, "x": 1}}, {"regions": [{"object": "a"}]},
                {"objects": {"a": {"neatness": 3}}}):
        with pytest.raises(ValueError):
            tags.tags_from_json(bad)
