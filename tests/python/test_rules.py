"""The core's rules the add-on calls instead of copying: normalise_composition, derive_seed and the
analysis's capacity, which is the count place_clutter caps a run at."""

from __future__ import annotations

import re

import pytest

import clutter_native as cn
from clutter_meshes import box

LIBRARY = [
    dict(path="books"),
    dict(path="books/novel", item=True, size=(0.15, 0.22, 0.03), centre_offset=(0.0, 0.0, 0.015)),
    dict(path="mugs"),
    dict(path="mugs/mug", item=True, size=(0.09, 0.09, 0.1), centre_offset=(0.0, 0.0, 0.05)),
    dict(path="empty"),
]
RAYS = dict(visibility_rays=8, clearance_rays=4)
FAST = dict(population=(4, 6), generations=(3, 4), **RAYS)


def test_normalise_composition_is_what_place_clutter_draws_by():
    comp, warnings = cn.normalise_composition({"books": 3.0, "mugs": 1.0}, LIBRARY, "desk")
    assert comp == {"books": 0.75, "mugs": 0.25}
    assert warnings == ["tag 'desk': composition weights sum to 4, normalised to 1"]
    # The same words as place_clutter's check of the same tag.
    placed = cn.place_clutter([box((0, 0, 0), (1.2, 0.6, 0.75), name="desk")], LIBRARY,
                              {"objects": {"desk": {"composition": {"books": 3.0, "mugs": 1.0}}}}, count=0)
    assert warnings[0] in placed.warnings


def test_normalise_composition_keeps_weights_that_sum_to_one_in_single_precision():
    comp, warnings = cn.normalise_composition({"books": 0.3, "mugs": 0.7000000149}, LIBRARY)
    assert comp == {"books": 0.3, "mugs": 0.7000000149} and warnings == []


def test_normalise_composition_warns_of_a_class_without_items_and_refuses_bad_ones():
    comp, warnings = cn.normalise_composition({"books": 1.0, "empty": 1.0}, LIBRARY, "shelf")
    assert comp == {"books": 0.5, "empty": 0.5}
    assert "tag 'shelf': class 'empty' holds no items, so it draws nothing" in warnings
    for composition, message in (({"pens": 1.0}, "tag 'shelf': unknown class path 'pens'"),
                                 ({"books": -1.0}, "tag 'shelf': class 'books' has weight -1"),
                                 ({"books": 0.0}, "tag 'shelf': every composition weight is 0"),
                                 ({"empty": 1.0}, "tag 'shelf': no class of its composition has an item")):
        with pytest.raises(ValueError, match=re.escape(message)):
            cn.normalise_composition(composition, LIBRARY, "shelf")


def test_derive_seed_is_the_cores_splitmix_and_tells_streams_apart():
    mask = 2**64 - 1

    def splitmix(seed, key):  # random.h's deriveSeed, written out once more to pin it
        z = (seed + 0x9E3779B97F4A7C15 * (key + 1)) & mask
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return z ^ (z >> 31)

    top = next(s for s in cn.settings_schema() if s["name"] == "seed")["max"]
    for seed, key in ((0, 0), (3, 1), (2**64 - 1, 2**64 - 1), (12345, 7)):
        assert cn.derive_seed(seed, key) == splitmix(seed, key) % (top + 1)
    assert len({cn.derive_seed(3, k) for k in range(100)}) == 100
    # What it derives is a seed to run with.
    cn.analyse_scene(shelf_scene(), seed=cn.derive_seed(2**64 - 1, 5), visibility_rays=8)


def shelf_scene():
    """A small table: room for a handful of mugs side by side."""
    return [box((0, 0, 0), (0.3, 0.3, 0.5), name="table")]


def test_capacity_is_the_count_place_clutter_caps_at():
    mugs = {"default": {"composition": {"mugs": 1.0}}}
    analysis = cn.analyse_scene(shelf_scene(), library=LIBRARY, tags=mugs, seed=1, **RAYS)
    capacity = analysis.capacity
    assert 0 < capacity < 30
    over = cn.place_clutter(shelf_scene(), LIBRARY, mugs, count=capacity + 1, seed=1, **FAST)
    assert f"count {capacity + 1} is more than the regions can hold (at most {capacity} of" in " ".join(over.warnings)
    at = cn.place_clutter(shelf_scene(), LIBRARY, mugs, count=capacity, seed=1, **FAST)
    assert not any("more than the regions can hold" in w for w in at.warnings)


def test_capacity_needs_a_library_and_follows_the_scene_scale():
    assert cn.analyse_scene(shelf_scene()).capacity is None
    metres = cn.analyse_scene(shelf_scene(), library=LIBRARY, seed=1, **RAYS).capacity
    centimetres = [box((0, 0, 0), (30, 30, 50), name="table")]
    assert cn.analyse_scene(centimetres, library=LIBRARY, seed=1, scene_scale=100.0, **RAYS).capacity == metres
