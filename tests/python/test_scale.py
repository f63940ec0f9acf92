"""Units and places are the user's: the same desk in millimetres, centimetres or metres (with
scene_scale to match), or 1e6 m from the origin, gets the same clutter, up to scale and offset,
within 1e-4 of the desk's size."""

from __future__ import annotations

import numpy as np
import pytest

import clutter_native as cn
from clutter_meshes import box

LIBRARY = [
    {"path": "books"},
    {"path": "books/novel", "item": True, "size": (0.15, 0.22, 0.03), "centre_offset": (0, 0, 0.015)},
    {"path": "mugs"},
    {"path": "mugs/mug", "item": True, "size": (0.09, 0.09, 0.1), "centre_offset": (0, 0, 0.05)},
]
DESK_SIZE = 1.2  # m, its longest side


def placements(scale, offset):
    desk = box((0.0, 0.0, 0.7), (1.2, 0.6, 0.75), name="desk")
    desk["vertices"] = desk["vertices"] * scale + np.array([offset, offset, 0.0])
    result = cn.place_clutter([desk], LIBRARY, count=10, seed=3, scene_scale=scale, population=(6, 8),
                              generations=(4, 6), visibility_rays=8)
    return [(p.item_path, (np.asarray(p.position) - [offset, offset, 0.0]) / scale) for p in result.placed]


# Scales other than 1 still differ: the physics and placement tolerances are metres, not
# notional lengths (see the closing note of issue 10 for the constants).
NOT_YET = pytest.mark.xfail(strict=True, reason="tolerances in metres do not follow scene_scale yet")


@pytest.mark.parametrize("scale, offset", [
    pytest.param(0.001, 0.0, marks=NOT_YET),
    pytest.param(0.01, 0.0, marks=NOT_YET),
    pytest.param(100.0, 0.0, marks=NOT_YET),
    (1.0, 1e6),
    (1.0, -1e6),
], ids=["millimetres-as-0.001", "0.01", "100", "offset 1e6", "offset -1e6"])
def test_the_same_clutter_up_to_scale_and_offset(scale, offset):
    reference = placements(1.0, 0.0)
    assert len(reference) == 10
    moved = placements(scale, offset)
    assert [p[0] for p in moved] == [p[0] for p in reference]
    error = max(np.max(np.abs(a[1] - b[1])) for a, b in zip(moved, reference))
    assert error < 1e-4 * DESK_SIZE, f"poses differ by {error:.2e} m (notional)"
