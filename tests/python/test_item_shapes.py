"""item_shapes(library): the collider, carrying and mass centre that place_clutter measures from
each item's mesh, the class parameter carries that overrides it, its input checks, and the
add-on's carries reaching it (its parsing is in addon_core/test_params.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import clutter_native
from clutter_panel.core import params


# ------------------------------------------------------------------------------ meshes

def closed_box(lo, hi):
    """Vertices and outward triangles of an axis-aligned box."""
    v = np.array([[hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]]
                  for i in range(8)], dtype=np.float64)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]
    t = np.array([tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))], dtype=np.int64)
    return v, t


def lathe(profile, n):
    """A surface of revolution about +Z of (radius, height) points, material on the right."""
    verts, rings = [], []
    for r, h in profile:
        if r == 0:
            verts.append((0.0, 0.0, h))
            rings.append([len(verts) - 1] * n)
        else:
            ring = []
            for k in range(n):
                a = 2 * math.pi * k / n
                verts.append((r * math.cos(a), r * math.sin(a), h))
                ring.append(len(verts) - 1)
            rings.append(ring)
    tris = []
    for lo, hi in zip(rings, rings[1:]):
        for k in range(n):
            a0, a1, b0, b1 = lo[k], lo[(k + 1) % n], hi[k], hi[(k + 1) % n]
            if a0 != a1:
                tris.append((a0, a1, b1))
            if b0 != b1:
                tris.append((a0, b1, b0))
    return np.array(verts, dtype=np.float64), np.array(tris, dtype=np.int64)


def item(path, vertices, triangles=None, *, hull=True, **extra):
    """A library item from its mesh: its box, box centre as offset, hull points and mesh."""
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    entry = dict(path=path, item=True, size=(hi - lo).tolist(), centre_offset=((lo + hi) / 2).tolist())
    if hull:
        entry["hull"] = vertices
    if triangles is not None:
        entry["mesh_vertices"] = vertices
        entry["mesh_triangles"] = triangles
    entry.update(extra)
    return entry


def tumbler():
    return lathe([(0, 0), (0.04, 0), (0.04, 0.07), (0.036, 0.07), (0.036, 0.004), (0, 0.004)], 32)


def l_shape():
    """A slab 0.2 x 0.05 x 0.02 with an upright 0.04 x 0.05 x 0.1 on its -X end, standing at
    (1, 2, 3): two closed boxes, volume centre 4 cm towards -X and 2 cm down from the box's."""
    v1, t1 = closed_box((0, 0, 0), (0.2, 0.05, 0.02))
    v2, t2 = closed_box((0, 0, 0.02), (0.04, 0.05, 0.12))
    v = np.concatenate([v1, v2]) + np.array([1.0, 2.0, 3.0])
    return v, np.concatenate([t1, t2 + len(v1)])


# ------------------------------------------------------------------------------ item_shapes

def test_colliders_carrying_and_mass_centres_follow_the_meshes():
    book = closed_box((0, 0, 0), (0.15, 0.22, 0.03))
    can = lathe([(0, 0), (0.04, 0), (0.04, 0.1), (0, 0.1)], 32)
    pencil = lathe([(0, 0), (0.004, 0), (0.004, 0.16), (0, 0.18)], 12)
    glass = lathe([(0, 0), (0.024, 0), (0.024, 0.004), (0.003, 0.008), (0.003, 0.08), (0.04, 0.16)], 32)
    library = [
        dict(path="things"),
        item("things/book", *book),
        item("things/can", *can),
        item("things/pencil", *pencil),
        item("things/glass", *glass),
        item("things/tumbler", *tumbler()),
        item("things/l", *l_shape()),
    ]
    shapes = clutter_native.item_shapes(library)
    assert set(shapes) == {"things/book", "things/can", "things/pencil", "things/glass", "things/tumbler", "things/l"}

    book = shapes["things/book"]
    assert book["collider"] == "box"
    assert book["carries"] == [True, True, False, False, False, False]
    assert book["top_cover"] == pytest.approx([1.0] * 6, abs=0.05)
    np.testing.assert_allclose(book["mass_centre"], [0, 0, 0], atol=1e-12)

    can = shapes["things/can"]
    assert can["collider"] == "cylinder"
    assert can["axis"] == 2
    assert can["radius"] == pytest.approx(0.04)
    assert can["may_lie"] is False
    assert can["carries"] == [False] * 6  # taller than wide

    pencil = shapes["things/pencil"]
    assert pencil["collider"] == "hull"  # its point is narrower than its end
    assert pencil["may_lie"] is True

    assert shapes["things/glass"]["collider"] == "hull"
    assert shapes["things/glass"]["carries"] == [False] * 6

    cup = shapes["things/tumbler"]
    assert cup["collider"] == "cylinder"
    assert cup["carries"] == [False] * 6  # open upright, on its rim upside down
    assert cup["top_cover"][0] < 0.25 and cup["top_cover"][1] > 0.7

    # About the box centre, whatever the item's origin.
    np.testing.assert_allclose(shapes["things/l"]["mass_centre"], [-0.04, 0, -0.02], atol=1e-9)
    assert shapes["things/l"]["hull_fill"] < 1.0


def test_without_a_mesh_the_hull_judges_and_gives_the_mass_centre():
    v, _ = l_shape()
    shapes = clutter_native.item_shapes([item("l", v)])
    # Its hull's centroid (a pentagonal prism), not the L's volume centre.
    centre = shapes["l"]["mass_centre"]
    assert abs(centre[0] - -0.04) > 0.005
    # Judged by its hull a tumbler has a lid, and carries upright; its mesh says it does not.
    v, t = tumbler()
    assert clutter_native.item_shapes([item("cup", v)])["cup"]["carries"][0] is True
    assert clutter_native.item_shapes([item("cup", v, t)])["cup"]["carries"][0] is False
    # Without a hull either, an item is a box that carries.
    bare = clutter_native.item_shapes([item("crate", v, hull=False)])["crate"]
    assert bare["collider"] == "box"
    assert bare["carries"] == [True] * 6


def test_carries_on_a_class_is_inherited_and_overrides_the_mesh():
    cup_v, cup_t = tumbler()
    book_v, book_t = closed_box((0, 0, 0), (0.15, 0.22, 0.03))
    library = [
        dict(path="cups", carries=True),
        item("cups/sturdy", cup_v, cup_t),
        item("cups/own", cup_v, cup_t, carries=None),  # None: inherits (unset here)
        dict(path="books", carries=False),
        item("books/novel", book_v, book_t),
        item("books/atlas", book_v, book_t, carries=True),  # the nearest setting wins
        dict(path="loose"),
        item("loose/cup", cup_v, cup_t),
        item("loose/book", book_v, book_t, carries=np.bool_(False)),
    ]
    s = clutter_native.item_shapes(library)
    assert s["cups/sturdy"]["carries"] == [True] * 6
    assert s["cups/own"]["carries"] == [True] * 6
    assert s["books/novel"]["carries"] == [False] * 6
    assert s["books/atlas"]["carries"] == [True] * 6
    assert s["loose/cup"]["carries"] == [False] * 6
    assert s["loose/book"]["carries"] == [False] * 6
    # The override changes carrying only: the collider is still the mesh's.
    assert s["cups/sturdy"]["collider"] == "cylinder"


@pytest.mark.parametrize(
    "change, match",
    [
        (lambda e: e.pop("mesh_triangles"), "mesh_vertices and mesh_triangles"),
        (lambda e: e.pop("mesh_vertices"), "mesh_vertices and mesh_triangles"),
        (lambda e: e.update(mesh_triangles=np.array([[0, 1, 99]])), "names vertex 99"),
        (lambda e: e.update(mesh_triangles=np.array([0, 1, 2, 3])), "mesh_triangles"),
        (lambda e: e.update(mesh_vertices=np.zeros((8, 2))), "mesh_vertices"),
        (lambda e: e.update(carries="x"), "carries"),
        (lambda e: e.update(carries=1), "carries"),
    ],
)
def test_bad_mesh_and_carries_raise_value_error_naming_the_field(change, match):
    v, t = closed_box((0, 0, 0), (0.1, 0.1, 0.1))
    entry = item("crate", v, t)
    change(entry)
    with pytest.raises(ValueError, match=match):
        clutter_native.item_shapes([entry])
    with pytest.raises(ValueError, match=match):
        clutter_native.place_clutter([], [entry], count=1)


def test_the_item_is_named_in_errors():
    v, t = closed_box((0, 0, 0), (0.1, 0.1, 0.1))
    with pytest.raises(ValueError, match="'crate'"):
        clutter_native.item_shapes([item("crate", v, np.array([[0, 1, 8]]))])


# ------------------------------------------------------------------------------ params.py to the module

def test_carries_reaches_the_native_library():
    assert params.to_native(params.parse_params({"carries": 0}, "c")) == {"carries": False}
    assert params.to_native(params.parse_params({"carries": "auto"}, "c")) == {}
    assert "carries" in params.param_names()
    # What to_native gives, the native library takes.
    v, t = tumbler()
    library = [dict(path="cups", **params.to_native(params.parse_params({"carries": "yes"}, "c"))),
               item("cups/cup", v, t)]
    assert clutter_native.item_shapes(library)["cups/cup"]["carries"] == [True] * 6
