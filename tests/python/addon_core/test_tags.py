"""Tags from the panel and from --tags JSON: compositions, region keys, overrides (core/tags.py)."""

import pytest

from clutter_panel.core import tags


def test_compositions_normalise_with_warning_and_check_classes():
    w = []
    c = tags.normalise_composition([("books/", 2), ("/mugs", 2), ("books", 0)], "desk", ["books", "mugs"], w)
    assert c == {"books": 0.5, "mugs": 0.5} and len(w) == 1 and "desk" in w[0]
    w = []
    assert tags.normalise_composition([("books", 0.3), ("mugs", 0.7000000149)], "t", None, w)
    assert w == []  # single-precision noise is no warning
    with pytest.raises(ValueError, match="not in the library"):
        tags.normalise_composition([("pens", 1)], "desk", ["books"])
    with pytest.raises(ValueError, match=">= 0"):
        tags.normalise_composition([("books", -1)], "desk")
    with pytest.raises(ValueError, match="sum to 0"):
        tags.normalise_composition([("books", 0)], "desk")
    assert tags.normalise_composition([], "x") == {}


def test_region_keys_and_tag_files():
    assert tags.region_key("desk.001", 17) == "desk.001:17"
    assert tags.parse_region_key("a:b:3") == ("a:b", 3)
    with pytest.raises(ValueError):
        tags.parse_region_key("desk")
    t = tags.tags_from_json({
        "default": {"composition": {"books": 1}},
        "collections": {"Desk": {"composition": {"books": 1, "mugs": 1}, "attraction": 2, "neatness": 0.5}},
        "regions": [{"object": "desk", "polygon": 5, "enabled": False}],
    }, ["books", "mugs"], [])
    assert t["collections"]["Desk"] == {"composition": {"books": 0.5, "mugs": 0.5}, "attraction": 2.0,
                                        "neatness": 0.5}
    assert t["regions"] == [{"object": "desk", "polygon": 5, "enabled": False, "weight_scale": 1.0}]
    for bad in ({"nope": {}}, {"default": {"composition": {"books": 1}, "x": 1}}, {"regions": [{"object": "a"}]},
                {"objects": {"a": {"neatness": 3}}}):
        with pytest.raises(ValueError):
            tags.tags_from_json(bad)
