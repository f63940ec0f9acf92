"""place_clutter's per-class variation (scale_range, yaw_range) and its fixed clutter (what a redo
keeps): ranges hold, the collider follows the scale, an unset or one-point range changes nothing
bit for bit, bad ranges name their class, and new items neither cut into nor ignore fixed ones."""

from __future__ import annotations

import math

import numpy as np
import pytest

import clutter_native as cn
from test_placement import DESK_TOP, FAST, MUG, NOVEL, TOL, desk, penetration, quat_matrix

BOOK_SIZE = np.asarray(NOVEL["size"], float)


def books(**params):
    return [dict(path="books", **params), dict(NOVEL)]


def run(lib, count=12, seed=4, **kw):
    return cn.place_clutter([desk()], lib, None, count=count, seed=seed, **FAST, **kw)


def yaw_of(matrix):
    """The heading of the level one of the item's local X and Y axes, as placement.cpp reads it."""
    m = np.asarray(matrix, float)[:3, :3]
    r = m / np.linalg.norm(m[:, 0])
    if abs(r[2, 0]) < 0.5:
        return math.degrees(math.atan2(r[1, 0], r[0, 0]))
    return math.degrees(math.atan2(r[1, 1], r[0, 1])) - 90.0


def matrices(result):
    return [np.asarray(p.matrix).tobytes() for p in result.placed]


def test_scales_are_drawn_within_the_range_and_the_box_follows():
    result = run(books(scale_range=(0.6, 0.8)))
    assert len(result.placed) >= 8
    scales = [p.scale for p in result.placed]
    assert all(0.6 <= s <= 0.8 for s in scales) and max(scales) - min(scales) > 0.02, scales
    for p in result.placed:
        assert np.linalg.norm(np.asarray(p.matrix)[:3, 0]) == pytest.approx(p.scale, rel=1e-12)
        # The collider was scaled too: the box rests on the desk (or a book) at its scaled height.
        R = quat_matrix(np.asarray(p.rotation))
        half = BOOK_SIZE * p.scale / 2
        bottom = p.position[2] - np.sum(np.abs(R[2, :]) * half)
        assert bottom >= DESK_TOP - TOL


def test_yaw_stays_within_the_range():
    for lo, hi in ((20.0, 50.0), (-100.0, -60.0)):
        yaws = [yaw_of(p.matrix) for p in run(books(yaw_range=(lo, hi))).placed]
        assert yaws and all(lo - 1.0 <= y <= hi + 1.0 for y in yaws), yaws


def test_a_range_is_of_headings_whatever_its_turn():
    yaws = [yaw_of(p.matrix) for p in run(books(yaw_range=(720.0, 740.0))).placed]
    assert yaws and all(-1.0 <= y <= 21.0 for y in yaws), yaws


def test_a_narrow_range_holds_after_the_final_settle_of_a_pile():
    # 70 books on the desk pile up; the final settle used to turn some of them out of range, and
    # those are taken out. Since piles that lean are refused (Placer::pileHolds) and landings on
    # clutter are held better, no seed of 1-20 at 40, 70 or 100 books turns one any more, so this
    # checks what is written only; the removal itself has no case that reaches it now.
    result = run(books(yaw_range=(10.0, 12.0)), count=70, seed=18)
    yaws = [yaw_of(p.matrix) for p in result.placed]
    assert len(yaws) >= 25 and all(9.0 <= y <= 13.0 for y in yaws), yaws


def test_no_range_and_a_one_point_scale_range_give_the_same_result_bit_for_bit():
    plain = run(books())
    assert matrices(run(books(scale_range=(1.0, 1.0)))) == matrices(plain)
    assert [p.scale for p in plain.placed] == [1.0] * len(plain.placed)


def test_ranges_are_inherited_and_an_item_may_set_its_own():
    lib = [dict(path="things", yaw_range=(30, 40)), dict(NOVEL, path="things/novel"),
           dict(MUG, path="things/mug", yaw_range=(-5, 5))]
    result = run(lib, count=14)
    for p in result.placed:
        lo, hi = (-5, 5) if p.item_path == "things/mug" else (30, 40)
        assert lo - 1.0 <= yaw_of(p.matrix) <= hi + 1.0, (p.item_path, yaw_of(p.matrix))


@pytest.mark.parametrize("params, match", [
    (dict(scale_range=(1.2, 0.8)), r"'books': scale range is \[1.2.*low end must not exceed its high end"),
    (dict(scale_range=(0.0, 1.0)), r"'books': scale range .*both ends must be > 0"),
    (dict(scale_range=(1.0, math.inf)), r"'books': scale range .*finite"),
    (dict(yaw_range=(0.0, 400.0)), r"'books': yaw range .*at most 360 degrees"),
    (dict(yaw_range=(5.0,)), r"'books': yaw_range must be \(low, high\)"),
])
def test_a_bad_range_is_a_value_error_naming_the_class_and_field(params, match):
    with pytest.raises(ValueError, match=match):
        run(books(**params), count=1)


def test_new_items_rest_on_and_never_cut_into_fixed_items():
    lib = books()
    first = run(lib, count=10, seed=1)
    fixed = [{"item_path": p.item_path, "matrix": p.matrix} for p in first.placed]
    boxes = [(np.asarray(p.position), quat_matrix(np.asarray(p.rotation)), BOOK_SIZE / 2) for p in first.placed]
    # The same call as the first: without the fixed items it would put every book where they are.
    second = run(lib, count=10, seed=1, fixed=fixed)
    assert second.placed
    for p in second.placed:
        mine = (np.asarray(p.position), quat_matrix(np.asarray(p.rotation)), BOOK_SIZE / 2)
        assert max(penetration(mine, b) for b in boxes) <= TOL, p.item_path
    alone = run(lib, count=10, seed=1)
    worst = max(penetration((np.asarray(p.position), quat_matrix(np.asarray(p.rotation)), BOOK_SIZE / 2), b)
                for p in alone.placed for b in boxes)
    assert worst > TOL


@pytest.mark.parametrize("entry, match", [
    ({"item_path": "books/atlas", "matrix": np.eye(4)}, r"fixed item 0 \('books/atlas'\): no such item"),
    ({"item_path": "books", "matrix": np.eye(4)}, r"fixed item 0 \('books'\): no such item"),
    ({"item_path": "books/novel", "matrix": np.diag([1.0, 2.0, 1.0, 1.0])}, "rotation times a uniform scale"),
    ({"item_path": "books/novel", "matrix": np.diag([1.0, 1.0, -1.0, 1.0])}, "rotation times a uniform scale"),
    ({"item_path": "books/novel", "matrix": np.eye(3)}, "matrix must be 4 x 4"),
    ({"item_path": "books/novel", "matrix": np.vstack([np.eye(4)[:3], [0, 0, 1, 1]])},
     "uniform scale, then a translation"),
    ({"item_path": "books/novel"}, "needs an item_path string and a matrix"),
])
def test_bad_fixed_items_are_value_errors(entry, match):
    with pytest.raises(ValueError, match=match):
        run(books(), count=1, fixed=[entry])
