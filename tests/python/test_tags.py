"""Tags through both entry points: analyse_scene(tags=...) shows the weights place_clutter uses."""

from __future__ import annotations

import pytest

import clutter_native as cn
from clutter_meshes import BOX_TOP, box

LIBRARY = [
    dict(path="books"),
    dict(path="books/novel", item=True, size=(0.15, 0.22, 0.03), centre_offset=(0.0, 0.0, 0.015)),
    dict(path="mugs"),
    dict(path="mugs/mug", item=True, size=(0.09, 0.09, 0.1), centre_offset=(0.0, 0.0, 0.05)),
]


def scene():
    """Three tables of one size and an obstacle (attraction 0) beside them: a low crate, not a floor,
    which the core would take for a room shell."""
    return [
        box((0, 0, 0), (1.2, 0.6, 0.75), name="desk"),
        box((3, 0, 0), (4.2, 0.6, 0.75), name="side"),
        box((6, 0, 0), (7.2, 0.6, 0.75), name="bench"),
        box((9, 0, 0), (9.6, 0.6, 0.4), name="crate", attraction=0.0),
    ]


TAGS = {
    "default": {"attraction": 3.0},  # reaches every untagged object, but 0 times 3 is still 0
    "objects": {"desk": {"attraction": 2.0}, "side": {"attraction": 1.0}},
    "regions": [
        {"object": "side", "polygon": BOX_TOP, "weight_scale": 0.5},
        {"object": "bench", "polygon": BOX_TOP, "enabled": False},
    ],
}


def weights(analysis):
    return {r.id: r.weight for r in analysis.regions}


def reasons(analysis):
    return {r.id: r.drop_reason for r in analysis.dropped}


def test_analyse_scene_with_tags_shows_the_weights_place_clutter_uses():
    shown = cn.analyse_scene(scene(), tags=TAGS)
    used = cn.place_clutter(scene(), LIBRARY, TAGS, count=0).analysis
    assert weights(shown) == weights(used)
    assert reasons(shown) == reasons(used)
    assert weights(shown) == pytest.approx({("desk", BOX_TOP): 2.0, ("side", BOX_TOP): 0.5})
    assert reasons(shown)[("bench", BOX_TOP)] == "turned off by a region override"
    assert reasons(shown)[("crate", BOX_TOP)] == "attraction is 0"
    assert all(r.weight == 0 for r in shown.dropped)


def test_attraction_two_doubles_a_weight_once():
    plain = weights(cn.analyse_scene(scene()))
    tagged = weights(cn.analyse_scene(scene(), tags={"objects": {"desk": {"attraction": 2.0}}}))
    # The copies' areas may differ in the last bit, so the largest is not exactly the desk.
    assert tagged[("desk", BOX_TOP)] == 2.0 * plain[("desk", BOX_TOP)] == pytest.approx(2.0)
    assert tagged[("side", BOX_TOP)] == plain[("side", BOX_TOP)]
    placed = cn.place_clutter(scene(), LIBRARY, {"objects": {"desk": {"attraction": 2.0}}}, count=0)
    assert weights(placed.analysis) == tagged


def test_attraction_zero_drops_and_the_rest_are_weighed_again():
    objects = scene()
    objects[1] = box((3, 0, 0), (5.4, 0.6, 0.75), name="side")  # twice the desk's area
    assert weights(cn.analyse_scene(objects))[("desk", BOX_TOP)] == pytest.approx(0.5)
    result = cn.analyse_scene(objects, tags={"objects": {"side": {"attraction": 0.0}}})
    assert weights(result)[("desk", BOX_TOP)] == pytest.approx(1.0)
    assert reasons(result)[("side", BOX_TOP)] == "attraction is 0"


def test_composition_warning_is_given_once_naming_the_tag():
    tags = {"default": {"composition": {"books": 1, "mugs": 1}}}
    result = cn.place_clutter(scene(), LIBRARY, tags, count=0)
    normalised = [w for w in result.warnings if "normalised" in w]
    assert len(normalised) == 1, result.warnings
    assert "'default'" in normalised[0]
    assert not any(name in w for w in result.warnings for name in ("'desk'", "'side'", "'bench'"))


def test_analyse_scene_does_not_read_compositions():
    # No library to check them against: an unknown class is place_clutter's error, not this one's.
    tags = {"objects": {"desk": {"composition": {"no/such/class": 2.0}}}}
    result = cn.analyse_scene(scene(), tags=tags)
    assert weights(result) == weights(cn.analyse_scene(scene()))
    assert result.warnings == []


def test_analyse_scene_warns_about_a_duplicate_override():
    first = {"object": "desk", "polygon": BOX_TOP}
    tags = {"regions": [first, dict(first, enabled=False)]}
    result = cn.analyse_scene(scene(), tags=tags)
    assert ("desk", BOX_TOP) in weights(result)  # the first is used
    assert any("more than once" in w for w in result.warnings)


@pytest.mark.parametrize(
    "tags, pattern",
    [
        ({"objects": {"desk": {"attraction": -1.0}}}, r"tag 'desk': attraction"),
        ({"default": {"attraction": float("nan")}}, r"the default tag attraction must be finite"),
        ({"regions": [{"object": "desk", "polygon": 1, "weight_scale": -2}]}, r"desk:1: weight scale"),
        ({"objects": {"desk": {"colour": 1}}}, r"the tag of 'desk': unknown key 'colour'"),
        ({"regions": [{"object": "desk"}]}, r"needs 'object' and 'polygon'"),
        ([], r"tags must be a mapping"),
    ],
    ids=repr,
)
def test_bad_tags_raise_value_error_naming_the_field(tags, pattern):
    with pytest.raises(ValueError, match=pattern):
        cn.analyse_scene(scene(), tags=tags)


def test_tags_are_keyword_only():
    with pytest.raises(TypeError):
        cn.analyse_scene(scene(), TAGS)
