"""Small mesh builders for the clutter_native tests (Blender-style polygon data)."""

from __future__ import annotations

import numpy as np

# Corners of an axis-aligned box, bottom ring then top ring (counter-clockwise seen from +Z).
_BOX_QUADS = [
    [0, 3, 2, 1],  # 0: bottom, normal -Z
    [4, 5, 6, 7],  # 1: top, normal +Z
    [0, 1, 5, 4],  # 2: front, -Y
    [1, 2, 6, 5],  # 3: right, +X
    [2, 3, 7, 6],  # 4: back, +Y
    [3, 0, 4, 7],  # 5: left, -X
]
BOX_TOP = 1


def polygons(name, vertices, faces, **extra):
    """An object mapping from a vertex array and a list of polygons (vertex index lists)."""
    totals = np.array([len(f) for f in faces], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(totals)[:-1]]).astype(np.int64)
    loops = np.array([i for f in faces for i in f], dtype=np.int64)
    obj = dict(
        name=name,
        vertices=np.asarray(vertices, dtype=np.float64),
        loop_start=starts,
        loop_total=totals,
        loops=loops,
    )
    obj.update(extra)
    return obj


def box_vertices(lo=(0.0, 0.0, 0.0), hi=(1.0, 1.0, 1.0)):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    return np.array(
        [
            [x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
            [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1],
        ],
        dtype=np.float64,
    )


def box(lo=(0.0, 0.0, 0.0), hi=(1.0, 1.0, 1.0), name="cube", **extra):
    """A closed axis-aligned box of 6 outward-facing quads; its top is polygon BOX_TOP."""
    return polygons(name, box_vertices(lo, hi), _BOX_QUADS, **extra)


def box_triangles():
    """The 12 triangles of box(), consistent with its quads."""
    tris = []
    for a, b, c, d in _BOX_QUADS:
        tris += [[a, b, c], [a, c, d]]
    return np.array(tris, dtype=np.int64)


def merge(name, *objects):
    """One object holding the polygons of several (vertex indices renumbered)."""
    verts, starts, totals, loops = [], [], [], []
    vbase = lbase = 0
    for o in objects:
        verts.append(np.asarray(o["vertices"], dtype=np.float64))
        starts.append(np.asarray(o["loop_start"]) + lbase)
        totals.append(np.asarray(o["loop_total"]))
        loops.append(np.asarray(o["loops"]) + vbase)
        vbase += len(o["vertices"])
        lbase += len(o["loops"])
    return dict(
        name=name,
        vertices=np.concatenate(verts),
        loop_start=np.concatenate(starts).astype(np.int64),
        loop_total=np.concatenate(totals).astype(np.int64),
        loops=np.concatenate(loops).astype(np.int64),
    )


def grid(n, name="grid", z=0.0, size=1.0, skip=()):
    """An n x n grid of quads over [0, size]^2 at height z; `skip` lists (i, j) cells to leave out."""
    xs = np.linspace(0.0, size, n + 1)
    gx, gy = np.meshgrid(xs, xs, indexing="xy")
    vertices = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)], axis=1)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="xy")
    keep = np.ones((n, n), dtype=bool)
    for ci, cj in skip:
        keep[cj, ci] = False
    a = (j * (n + 1) + i)[keep].ravel()
    quads = np.stack([a, a + 1, a + n + 2, a + n + 1], axis=1)
    count = len(quads)
    return dict(
        name=name,
        vertices=vertices,
        loop_start=np.arange(0, 4 * count, 4, dtype=np.int64),
        loop_total=np.full(count, 4, dtype=np.int64),
        loops=quads.ravel().astype(np.int64),
    )
