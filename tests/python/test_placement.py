"""place_clutter end to end: records, physics sanity, determinism, volume mode, tags, clearance,
bad input, Context (cancel, progress, GIL) and convex-hull collision shapes."""

from __future__ import annotations

import itertools
import math
import threading
import time

import numpy as np
import pytest

import clutter_native as cn
from cancel_check import cancel_during
from clutter_meshes import BOX_TOP, box, grid
from gil_check import assert_releases_gil

# Small GA budgets keep each call well under a second.
FAST = dict(population=(6, 6), generations=(6, 6))
TOL = 0.002  # 2 mm

DESK_LO = (0.0, 0.0, 0.0)
DESK_HI = (1.2, 0.6, 0.75)
DESK_TOP = DESK_HI[2]

NOVEL = dict(path="books/novel", item=True, size=(0.15, 0.22, 0.03), centre_offset=(0.0, 0.0, 0.015))
MUG = dict(path="mugs/mug", item=True, size=(0.09, 0.09, 0.1), centre_offset=(0.0, 0.0, 0.05))

TERM_KEYS = set(cn.PATTERN_NAMES)  # the paper's eight: tests/python/test_defaults.py


def desk():
    return box(DESK_LO, DESK_HI, name="desk")


def library():
    return [dict(path="books"), dict(NOVEL), dict(path="mugs"), dict(MUG)]


def shapes(lib):
    """item path -> (size, centre_offset) as arrays."""
    return {
        e["path"]: (np.asarray(e["size"], float), np.asarray(e.get("centre_offset", (0, 0, 0)), float))
        for e in lib
        if e.get("item")
    }


def quat_matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def oriented_box(item, sizes):
    """(centre, R, half extents) of a placed item's bounding box."""
    size, _ = sizes[item.item_path]
    return np.asarray(item.position, float), quat_matrix(np.asarray(item.rotation, float)), size / 2


def corners(centre, R, half):
    signs = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
    return centre + (signs * half) @ R.T


def penetration(a, b):
    """Separating-axis test of two oriented boxes: the smallest overlap over the 15 axes
    (<= 0 when they are apart)."""
    ca, Ra, ha = a
    cb, Rb, hb = b
    axes = [Ra[:, i] for i in range(3)] + [Rb[:, i] for i in range(3)]
    for i in range(3):
        for j in range(3):
            c = np.cross(Ra[:, i], Rb[:, j])
            n = np.linalg.norm(c)
            if n > 1e-6:
                axes.append(c / n)
    t = cb - ca
    depth = math.inf
    for L in axes:
        ra = np.sum(np.abs(Ra.T @ L) * ha)
        rb = np.sum(np.abs(Rb.T @ L) * hb)
        depth = min(depth, ra + rb - abs(t @ L))
    return depth


def place(objects=None, lib=None, tags=None, **kw):
    args = dict(FAST)
    args.update(kw)
    return cn.place_clutter([desk()] if objects is None else objects, library() if lib is None else lib, tags, **args)


# --------------------------------------------------------------------------------------------
# 1. Round trip on a desk


@pytest.mark.parametrize("count", [3, 6])
def test_round_trip_on_a_desk(count):
    lib = library()
    sizes = shapes(lib)
    result = place(lib=lib, count=count, seed=3)

    assert len(result.placed) + len(result.rejected) == count
    assert len(result.placed) > 0
    for r in result.rejected:
        assert isinstance(r.reason, str) and r.reason
        assert r.region == ("desk", BOX_TOP)
    assert result.seed == 3
    assert all(isinstance(w, str) for w in result.warnings)
    assert all(0 <= i < len(result.placed) for i in result.unsettled)

    for p in result.placed:
        assert p.item_path in sizes
        assert p.region == ("desk", BOX_TOP)
        pos = np.asarray(p.position)
        assert pos.shape == (3,)
        assert DESK_LO[0] <= pos[0] <= DESK_HI[0] and DESK_LO[1] <= pos[1] <= DESK_HI[1], pos
        assert pos[2] > DESK_TOP, pos

        q = np.asarray(p.rotation)
        assert q.shape == (4,)
        assert abs(np.linalg.norm(q) - 1) < 1e-9

        m = p.matrix
        assert isinstance(m, np.ndarray) and m.shape == (4, 4) and m.dtype == np.float64
        R = m[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-9)
        assert abs(np.linalg.det(R) - 1) < 1e-9
        np.testing.assert_array_equal(m[3], [0, 0, 0, 1])
        # The matrix's rotation is the quaternion's, and it puts the item origin where the
        # box centre sits minus the rotated centre offset.
        np.testing.assert_allclose(R, quat_matrix(q), atol=1e-9)
        _, offset = sizes[p.item_path]
        np.testing.assert_allclose(m[:3, 3], pos - R @ offset, atol=1e-9)

        assert 0.0 <= p.fitness <= 1.0
        assert set(p.terms) == TERM_KEYS
        for k, v in p.terms.items():
            assert 0.0 <= v <= 1.0, (k, v)
        assert isinstance(p.settle_steps, int) and p.settle_steps > 0
        assert isinstance(p.batch, int) and p.batch >= 0

    assert {"regions", "allocation", "placement", "final_settle"} <= set(result.timings)
    assert all(v >= 0 for v in result.timings.values())
    assert [r.id for r in result.analysis.regions] == [("desk", BOX_TOP)]


def test_counters_say_what_placement_cost():
    result = place(count=6, seed=3)
    c = result.counters
    assert set(c) == {"candidates_evaluated", "candidates_settled", "poses_predicted", "searches", "searches_failed",
                      "settles", "settle_steps", "body_steps", "woken", "context", "unrested", "contacts"}
    assert c["candidates_evaluated"] > 0 and c["poses_predicted"] >= c["candidates_evaluated"]
    # One search found each placed item's pose, and the failed ones found none.
    assert c["searches"] - c["searches_failed"] >= len(result.placed) and c["searches_failed"] >= 0
    # Every settled candidate is a settle; nudges of slender items are settles too.
    assert c["settles"] >= c["candidates_settled"] > 0
    assert c["settles"] <= c["settle_steps"] <= 240 * c["settles"]  # the candidate's step limit
    assert c["body_steps"] >= c["settle_steps"] and c["contacts"] > 0
    assert 0 <= c["unrested"] <= c["settles"]
    assert result.counters == place(count=6, seed=3).counters  # as reproducible as the poses


def test_origin_matrix_with_an_off_centre_origin():
    """An item whose origin is far from its box centre: the matrix must still satisfy
    translation = position - R @ centre_offset."""
    crate = dict(path="boxes/crate", item=True, size=(0.1, 0.2, 0.08), centre_offset=(0.03, -0.07, 0.04))
    lib = [dict(path="boxes"), crate]
    result = place(lib=lib, count=4, seed=1)
    assert result.placed
    for p in result.placed:
        R = p.matrix[:3, :3]
        np.testing.assert_allclose(R, quat_matrix(p.rotation), atol=1e-9)
        np.testing.assert_allclose(p.matrix[:3, 3], p.position - R @ np.array([0.03, -0.07, 0.04]), atol=1e-9)


# --------------------------------------------------------------------------------------------
# 2. Physics sanity: no interpenetration, nothing floats


def _physics_checks(result, sizes, top):
    boxes = [oriented_box(p, sizes) for p in result.placed]
    for (i, a), (j, b) in itertools.combinations(enumerate(boxes), 2):
        depth = penetration(a, b)
        assert depth <= TOL, (
            f"items {i} ({result.placed[i].item_path}) and {j} ({result.placed[j].item_path}) "
            f"interpenetrate by {depth * 1000:.1f} mm"
        )
    cs = [corners(*b) for b in boxes]
    for i, c in enumerate(cs):
        low = c[:, 2].min()
        assert low >= top - TOL, f"item {i} sinks {1000 * (top - low):.1f} mm into the desk"
        if abs(low - top) <= TOL:
            continue
        lo_xy, hi_xy = c[:, :2].min(0), c[:, :2].max(0)
        supported = False
        for j, d in enumerate(cs):
            if j == i:
                continue
            if np.any(d[:, :2].max(0) < lo_xy) or np.any(d[:, :2].min(0) > hi_xy):
                continue  # not under it
            zs = np.sort(d[:, 2])
            top_lo, top_hi = zs[4], zs[7]  # the height range of its four highest corners
            if top_lo - TOL <= low <= top_hi + TOL:
                supported = True
                break
        assert supported, f"item {i} ({result.placed[i].item_path}) floats: its bottom is at {low:.4f}"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_items_neither_interpenetrate_nor_float(seed):
    lib = library()
    result = place(lib=lib, count=8, seed=seed)
    assert len(result.placed) >= 6
    _physics_checks(result, shapes(lib), DESK_TOP)


def test_crowded_small_table_neither_interpenetrates_nor_floats():
    lib = library()
    table = box((0, 0, 0), (0.4, 0.35, 0.5), name="table")
    result = place(objects=[table], lib=lib, count=8, seed=4)
    assert len(result.placed) + len(result.rejected) == 8
    assert result.placed
    _physics_checks(result, shapes(lib), 0.5)


# --------------------------------------------------------------------------------------------
# 3. Determinism


def test_same_result_with_one_thread_or_two():
    a = place(count=6, seed=5, threads=1)
    b = place(count=6, seed=5, threads=2)
    assert a.placed
    assert [p.item_path for p in a.placed] == [p.item_path for p in b.placed]
    for p, q in zip(a.placed, b.placed):
        assert np.array_equal(p.matrix, q.matrix)


@pytest.mark.threads
def test_calls_running_at_once_give_what_each_gives_alone():
    # ODE's solver draws from one process-wide generator; two calls settling at the same moment
    # must not take each other's numbers.
    solo = place(count=15, seed=8)
    assert solo.placed
    results = [None, None]

    def run(k):
        results[k] = place(count=15, seed=8)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    for r in results:
        assert r is not None
        assert [p.item_path for p in r.placed] == [p.item_path for p in solo.placed]
        for p, q in zip(r.placed, solo.placed):
            assert np.array_equal(p.matrix, q.matrix)


def test_same_seed_same_result_other_seed_different():
    a = place(count=5, seed=11)
    b = place(count=5, seed=11)
    c = place(count=5, seed=12)
    assert len(a.placed) == len(b.placed) > 0
    assert [p.item_path for p in a.placed] == [p.item_path for p in b.placed]
    for p, q in zip(a.placed, b.placed):
        assert np.array_equal(p.matrix, q.matrix)
        assert np.array_equal(p.position, q.position)
        assert np.array_equal(p.rotation, q.rotation)
        assert p.fitness == q.fitness
    same = len(a.placed) == len(c.placed) and all(
        np.array_equal(p.matrix, q.matrix) for p, q in zip(a.placed, c.placed)
    )
    assert not same, "seeds 11 and 12 gave identical placements"


# --------------------------------------------------------------------------------------------
# 4. Volume mode


@pytest.mark.parametrize("volume", [0.003, 0.006])
def test_volume_mode_reaches_the_requested_volume(volume):
    lib = library()
    sizes = shapes(lib)
    item_volumes = {k: float(np.prod(s)) for k, (s, _) in sizes.items()}
    largest = max(item_volumes.values())
    result = place(lib=lib, volume=volume, seed=2)
    assert not result.rejected, [r.reason for r in result.rejected]
    placed = sum(item_volumes[p.item_path] for p in result.placed)
    assert placed >= volume - largest, (placed, volume)
    assert placed < volume + largest, (placed, volume)


def test_volume_zero_places_nothing():
    assert place(volume=0.0).placed == []


def test_count_and_volume_together_is_an_error():
    with pytest.raises(ValueError, match="exactly one of count and volume"):
        place(count=3, volume=0.01)


def test_neither_count_nor_volume_is_an_error():
    with pytest.raises(ValueError, match="exactly one of count and volume"):
        place()


# --------------------------------------------------------------------------------------------
# 5. Tags


def test_composition_with_only_mugs_places_only_mugs():
    result = place(tags={"default": {"composition": {"mugs": 1.0}}}, count=5, seed=1)
    assert result.placed
    assert {p.item_path for p in result.placed} == {"mugs/mug"}
    # Also through the object's own tag.
    result = place(tags={"objects": {"desk": {"composition": {"books": 1.0}}}}, count=4, seed=1)
    assert result.placed
    assert {p.item_path for p in result.placed} == {"books/novel"}


def test_composition_weights_not_summing_to_one_are_normalised_with_a_warning():
    result = place(tags={"default": {"composition": {"mugs": 0.3, "books": 0.3}}}, count=3)
    assert any("normalis" in w for w in result.warnings), result.warnings
    assert len(result.placed) + len(result.rejected) == 3


def test_unknown_class_path_in_composition_is_an_error():
    with pytest.raises(ValueError, match="plates/dinner"):
        place(tags={"default": {"composition": {"plates/dinner": 1.0}}}, count=3)


def test_negative_composition_weight_is_an_error():
    with pytest.raises(ValueError, match=r"mugs.*weight|weight.*-0\.5"):
        place(tags={"default": {"composition": {"mugs": -0.5, "books": 1.5}}}, count=3)


def test_object_tag_with_attraction_zero_places_nothing_and_warns():
    result = place(tags={"objects": {"desk": {"attraction": 0.0}}}, count=4)
    assert result.placed == []
    assert result.warnings
    assert ("desk", BOX_TOP) not in [r.id for r in result.analysis.regions]


def test_region_override_disabling_the_only_region_places_nothing():
    tags = {"regions": [{"object": "desk", "polygon": BOX_TOP, "enabled": False}]}
    result = place(tags=tags, count=4)
    assert result.placed == []
    assert result.warnings
    assert result.analysis.regions == []
    dropped = {r.id: r.drop_reason for r in result.analysis.dropped}
    assert ("desk", BOX_TOP) in dropped
    assert "override" in dropped[("desk", BOX_TOP)]


# --------------------------------------------------------------------------------------------
# 6. Clearance


def test_only_flat_items_go_under_a_low_lid():
    floor = box((0, 0, 0), (0.6, 0.4, 0.02), name="floor")
    lid = box((-0.02, -0.02, 0.08), (0.62, 0.42, 0.1), name="lid")
    lib = [
        dict(path="things"),
        dict(path="things/tall", item=True, size=(0.1, 0.1, 0.3), centre_offset=(0, 0, 0)),
        dict(path="things/flat", item=True, size=(0.1, 0.1, 0.02), centre_offset=(0, 0, 0)),
    ]
    result = place(objects=[floor, lid], lib=lib, count=8, seed=0)
    regions = {r.id: r for r in result.analysis.regions}
    assert ("floor", BOX_TOP) in regions
    assert regions[("floor", BOX_TOP)].clearance == pytest.approx(0.06, abs=1e-3)
    under = [p for p in result.placed if p.position[2] < 0.08]
    assert under, "nothing was placed under the lid"
    assert {p.item_path for p in under} == {"things/flat"}
    assert all(p.region == ("floor", BOX_TOP) for p in under)
    on_floor = [p for p in result.placed if p.region == ("floor", BOX_TOP)]
    assert {p.item_path for p in on_floor} == {"things/flat"}
    for p in on_floor:
        c = corners(*oriented_box(p, shapes(lib)))
        assert c[:, 2].max() <= 0.08 + TOL


# --------------------------------------------------------------------------------------------
# 7. Bad input


def _lib_with(**changes):
    entry = dict(MUG)
    entry.update(changes)
    return [dict(path="mugs"), entry]


def _lib_without(key):
    entry = dict(MUG)
    del entry[key]
    return [dict(path="mugs"), entry]


BAD_PLACEMENTS = [
    ("library not a list", dict(library=5), r"library must be a sequence"),
    ("library a string", dict(library="mugs/mug"), r"library must be a sequence"),
    ("entry not a mapping", dict(library=[3]), r"library entry must be a mapping"),
    ("entry without path", dict(library=[dict(item=True, size=(0.1, 0.1, 0.1))]), r"needs a 'path' string"),
    ("parent after child", dict(library=[dict(MUG), dict(path="mugs")]),
     r"mugs/mug.*parent class 'mugs' comes later or is missing"),
    ("duplicate siblings", dict(library=[dict(path="mugs"), dict(MUG), dict(MUG)]),
     r"'mugs/mug'.*already used by a sibling"),
    ("item without size", dict(library=_lib_without("size")), r"'mugs/mug'.*needs a size"),
    ("negative size", dict(library=_lib_with(size=(0.1, -0.1, 0.1))), r"'mugs/mug'.*size must be > 0"),
    ("zero size", dict(library=_lib_with(size=(0.1, 0.0, 0.1))), r"'mugs/mug'.*size must be > 0"),
    ("NaN size", dict(library=_lib_with(size=(0.1, math.nan, 0.1))), r"'mugs/mug'.*size.*(finite|NaN)"),
    ("size of 2", dict(library=_lib_with(size=(0.1, 0.1))), r"'mugs/mug'.*size must have 3 components"),
    ("unknown entry key", dict(library=_lib_with(colour="red")), r"'mugs/mug'.*unknown key 'colour'"),
    ("unknown pattern", dict(library=_lib_with(patterns={"tidiness": 1.0})), r"'mugs/mug'.*unknown pattern 'tidiness'"),
    ("negative pattern", dict(library=_lib_with(patterns={"facing": -1.0})), r"'mugs/mug'.*facing coefficient"),
    ("bad facing_axis", dict(library=_lib_with(facing_axis="up")), r"'mugs/mug'.*facing_axis must be one of"),
    ("neatness 1.5", dict(library=_lib_with(neatness=1.5)), r"'mugs/mug'.*neatness.*\[0, 1\]"),
    ("batch_likelihood -0.1", dict(library=_lib_with(batch_likelihood=-0.1)),
     r"'mugs/mug'.*batch likelihood.*\[0, 1\]"),
    ("notional_scale 0", dict(library=_lib_with(notional_scale=0.0)), r"'mugs/mug'.*notional scale"),
    ("edge_weight string", dict(library=_lib_with(edge_weight="1")), r"'mugs/mug' edge_weight must be a number"),
    ("class with no items", dict(library=[dict(path="mugs")]), r"library has no items"),
    ("empty library", dict(library=[]), r"library has no items"),
    ("tags not a dict", dict(tags=["mugs"]), r"tags must be a mapping"),
    ("unknown tags key", dict(tags={"colours": {}}), r"tags: unknown key 'colours'"),
    ("unknown tag key", dict(tags={"default": {"tidiness": 1}}), r"default tag: unknown key 'tidiness'"),
    ("tag neatness 2", dict(tags={"default": {"neatness": 2.0}}), r"tag 'default': neatness"),
    ("negative attraction", dict(tags={"objects": {"desk": {"attraction": -1.0}}}), r"tag 'desk': attraction"),
    ("override without polygon", dict(tags={"regions": [{"object": "desk"}]}),
     r"override needs 'object' and 'polygon'"),
    ("collision_shape sphere", dict(collision_shape="sphere"),
     r"collision_shape must be 'auto', 'box' or 'hull', got 'sphere'"),
    ("population (0, 5)", dict(population=(0, 5)), r"population must be \(minimum, maximum\)"),
    ("population (5, 2)", dict(population=(5, 2)), r"population must have minimum <= maximum"),
    ("generations (3,)", dict(generations=(3,)), r"generations must be \(minimum, maximum\)"),
    ("generations (9, 4)", dict(generations=(9, 4)), r"generations must have minimum <= maximum"),
    ("attractor without centre", dict(attractors=[{"radius": 0.2}]), r"attractor needs a centre"),
    ("attractor falloff 0", dict(attractors=[{"centre": (0.5, 0.3, 0.8), "falloff": 0.0}]), r"falloff > 0"),
    ("attractor unknown key", dict(attractors=[{"centre": (0.5, 0.3, 0.8), "strength": 1}]),
     r"attractor: unknown key 'strength'"),
    ("negative count", dict(count=-1), r"count must be a whole number in \[0, 1000000\], got -1"),
    ("negative volume", dict(count=None, volume=-1.0), r"volume must be finite and >= 0"),
    ("unknown analysis setting", dict(colour=1), r"unknown setting 'colour'"),
    ("bad analysis setting", dict(phi_degrees=0), r"phi_degrees"),
]


def _bad_desk(**changes):
    obj = desk()
    obj.update(changes)
    return obj


BAD_OBJECTS = [
    ("vertices (n, 2)", [_bad_desk(vertices=desk()["vertices"][:, :2].copy())],
     r"vertices must have shape \(n, 3\), got \(8, 2\)"),
    ("vertices int64", [_bad_desk(vertices=desk()["vertices"].astype(np.int64))],
     r"vertices must be an array of floats"),
    ("loops out of range", [_bad_desk(loops=np.where(desk()["loops"] == 7, 8, desk()["loops"]))],
     r"loop \d+ refers to vertex 8 but there are 8 vertices"),
    ("loops negative", [_bad_desk(loops=np.where(desk()["loops"] == 7, -1, desk()["loops"]))], r"loops holds index -1"),
    ("objects not a sequence", 3, r"objects"),
]


@pytest.mark.parametrize("changes, match", [c[1:] for c in BAD_PLACEMENTS], ids=[c[0] for c in BAD_PLACEMENTS])
def test_bad_input_is_a_value_error_naming_the_problem(changes, match):
    args = dict(objects=[desk()], library=library(), tags=None, count=3, **FAST)
    args.update(changes)
    with pytest.raises(ValueError, match=match):
        cn.place_clutter(args.pop("objects"), args.pop("library"), args.pop("tags"), **args)


@pytest.mark.parametrize("objects, match", [c[1:] for c in BAD_OBJECTS], ids=[c[0] for c in BAD_OBJECTS])
def test_bad_objects_are_value_errors(objects, match):
    with pytest.raises(ValueError, match=match):
        cn.place_clutter(objects, library(), count=3, **FAST)


def test_bad_input_wins_over_a_cancelled_context():
    ctx = cn.Context()
    ctx.cancel()
    with pytest.raises(ValueError, match="collision_shape"):
        place(count=3, collision_shape="sphere", context=ctx)


# --------------------------------------------------------------------------------------------
# 8. Context


def test_pre_cancelled_context_raises_cancelled():
    ctx = cn.Context()
    ctx.cancel()
    with pytest.raises(cn.Cancelled):
        place(count=3, context=ctx)
    # A fresh context works afterwards.
    assert place(count=3, context=cn.Context()).placed


def test_progress_is_one_after_a_successful_call():
    ctx = cn.Context()
    result = place(count=4, context=ctx)
    assert result.placed
    assert ctx.progress == 1.0
    assert ctx.cancelled is False
    # Reused for a second call: it restarts (seen from inside the call) and again ends at 1.
    seen = []
    thread = threading.Thread(target=lambda: seen.append(place(count=40, context=ctx)))
    thread.start()
    lowest = 1.0
    while thread.is_alive():
        lowest = min(lowest, ctx.progress)
        time.sleep(0.001)
    thread.join()
    assert seen and seen[0].placed
    assert lowest < 1.0, "progress did not restart"
    assert ctx.progress == 1.0


# Upper bound from Context.cancel() to Cancelled reaching the caller.
CANCEL_LATENCY = 1.0
# The uncancelled call below takes well over 10 s (about 17 s on the reference machine).
LONG = dict(count=200, population=(12, 12), generations=(12, 12))


@pytest.mark.threads
def test_cancel_from_another_thread_during_a_long_placement():
    run = cancel_during(lambda ctx: cn.place_clutter([desk()], library(), seed=0, context=ctx, **LONG), after=0.4)
    assert run.outcome == "cancelled"
    assert 0.0 < run.progress < 1.0, run.progress
    assert run.latency < CANCEL_LATENCY, f"Cancelled arrived {run.latency:.2f} s after cancel()"


@pytest.mark.threads
def test_cancel_reaches_the_scene_analysis_of_place_clutter():
    """A huge furniture mesh: the cancel lands while its regions are found (about 3 s here), and
    its progress stays within the analysis's share of the whole call."""
    floor = grid(1000, name="floor")
    run = cancel_during(lambda ctx: cn.place_clutter([floor], library(), count=5, seed=0, context=ctx), after=0.3)
    assert run.outcome == "cancelled"
    assert 0.0 <= run.progress <= 0.05, run.progress
    assert run.latency < CANCEL_LATENCY, f"Cancelled arrived {run.latency:.2f} s after cancel()"


@pytest.mark.threads
def test_gil_is_released_during_place_clutter():
    result = assert_releases_gil(
        lambda: cn.place_clutter([desk()], library(), count=40, population=(12, 12), generations=(12, 12)),
        shortest=0.1,
    )
    assert result.placed


# --------------------------------------------------------------------------------------------
# 9. Convex hull collision shapes (last: an ODE error here must not disturb earlier tests)


def box_corner_hull(size, offset):
    s = np.asarray(size, float) / 2
    return np.asarray(offset, float) + np.array(list(itertools.product((-1.0, 1.0), repeat=3))) * s


def chamfered_hull(size, offset, f=0.2):
    """A box with its corners cut: 24 points, 3 per corner."""
    s = np.asarray(size, float) / 2
    points = []
    for k in itertools.product((-1.0, 1.0), repeat=3):
        k = np.array(k)
        for axis in range(3):
            p = k * s
            p[axis] -= k[axis] * s[axis] * f
            points.append(p)
    return np.asarray(offset, float) + np.array(points)


@pytest.mark.parametrize("hull", [box_corner_hull, chamfered_hull], ids=["box corners", "chamfered"])
def test_hull_collision_shape_places_items(hull):
    lib = library()
    for e in lib:
        if e.get("item"):
            e["hull"] = hull(e["size"], e["centre_offset"])
    result = place(lib=lib, count=5, seed=1, collision_shape="hull")
    assert len(result.placed) + len(result.rejected) == 5
    assert len(result.placed) >= 3
    for p in result.placed:
        assert p.region == ("desk", BOX_TOP)
        assert p.position[2] > DESK_TOP
    _physics_checks(result, shapes(lib), DESK_TOP)


def test_full_regions_say_when_a_region_filled():
    assert place(count=2, seed=3).full_regions == []
    result = place(count=400, seed=3)
    assert [(f.object, f.polygon) for f in result.full_regions] == [("desk", BOX_TOP)]
    full = result.full_regions[0]
    assert 0 < full.placed <= full.item < 400 and full.why
