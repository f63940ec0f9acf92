"""Procedural models for the demo, made with bmesh and the data API alone (no file, no bpy.ops).

Clutter items are closed, manifold meshes in metres, each solid part its own closed shell (a book's
cover and its page block, a mug's body and its handle), so that their volume centre and convex hull
mean what they say. A hollow item (a mug, a bowl) is one closed surface: its inside wall and floor
are part of it. The origin is where a user would expect it: at the centre of a book (as many real
files have it), at the bottom centre of what stands (a mug, a bottle, a plate, a box).

Furniture and the room are built of boxes, bevelled where soft (the sofa's cushions); they need not
be closed. Every mesh gets Principled BSDF materials whose viewport colour is the base colour, so
Workbench shows the same colours as Eevee.
"""

from __future__ import annotations

import math
from typing import Dict, List, Optional, Sequence, Tuple

import bmesh
import bpy
from mathutils import Matrix, Vector

Vec = Tuple[float, float, float]

# --------------------------------------------------------------------------
# materials


def material(name: str, rgba, roughness: float = 0.6, metallic: float = 0.0, specular: float = 0.5,
             emission: Optional[float] = None):
    """A Principled BSDF material named ``name`` (reused when it exists) with this base colour."""
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    rgba = tuple(rgba) if len(rgba) == 4 else (*rgba, 1.0)
    mat.diffuse_color = rgba
    mat.roughness = roughness
    mat.metallic = metallic
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes.get("Principled BSDF")
    if bsdf is not None:
        bsdf.inputs["Base Color"].default_value = rgba
        bsdf.inputs["Roughness"].default_value = roughness
        bsdf.inputs["Metallic"].default_value = metallic
        bsdf.inputs["Specular"].default_value = specular
        if emission is not None:
            bsdf.inputs["Emission"].default_value = rgba
            bsdf.inputs["Emission Strength"].default_value = emission
    return mat


# --------------------------------------------------------------------------
# geometry: each adds one closed shell to a bmesh, its faces given a material index


def _finish(bm, faces, mat: int, smooth: bool = False):
    for f in faces:
        f.material_index = mat
        f.smooth = smooth
    bmesh.ops.recalc_face_normals(bm, faces=faces)
    return faces


def box(bm, lo: Vec, hi: Vec, mat: int = 0, bevel: float = 0.0, segments: int = 2, top: bool = True):
    """An axis-aligned box from ``lo`` to ``hi``, its edges rounded by ``bevel`` (m); ``top=False``
    leaves out its top face (a drawer unit hung under a desk top, where nothing could stand)."""
    geom = bmesh.ops.create_cube(bm, size=1.0)
    verts = geom["verts"]
    c = [(lo[i] + hi[i]) / 2 for i in range(3)]
    s = [hi[i] - lo[i] for i in range(3)]
    bmesh.ops.transform(bm, matrix=Matrix.Translation(c) @ Matrix.Diagonal((*s, 1.0)), verts=verts)
    faces = list({f for v in verts for f in v.link_faces})
    if bevel > 0:
        edges = list({e for v in verts for e in v.link_edges})
        res = bmesh.ops.bevel(bm, geom=verts + edges, offset=bevel, offset_type="OFFSET", segments=segments,
                              profile=0.5, affect="EDGES", clamp_overlap=True)
        faces = list({f for f in faces if f.is_valid} | set(res["faces"]))
    if not top:
        lid = [f for f in faces if f.normal.z > 0.99 and f.calc_center_median().z > hi[2] - 1e-6]
        bmesh.ops.delete(bm, geom=lid, context="FACES_ONLY")
        faces = [f for f in faces if f.is_valid]
        for f in faces:
            f.material_index = mat
        return faces
    return _finish(bm, faces, mat, smooth=bevel > 0)


def lathe(bm, profile: Sequence[Tuple[float, float]], segments: int, mats=0, smooth: bool = True,
          twist: float = 0.0):
    """A closed solid of revolution about +Z: ``profile`` is (radius, z) from the axis at the bottom
    round to the axis at the top (both ends at radius 0, so the shell closes in two poles). ``mats``
    is one material index, or one per band between profile points."""
    if profile[0][0] != 0 or profile[-1][0] != 0:
        raise ValueError("a lathe profile starts and ends on the axis")
    rings = []
    for r, z in profile:
        if r == 0:
            rings.append([bm.verts.new((0.0, 0.0, z))])
        else:
            rings.append([bm.verts.new((r * math.cos(twist + 2 * math.pi * k / segments),
                                        r * math.sin(twist + 2 * math.pi * k / segments), z))
                          for k in range(segments)])
    faces = []
    for i in range(len(rings) - 1):
        a, b = rings[i], rings[i + 1]
        band = []
        for k in range(segments):
            k1 = (k + 1) % segments
            if len(a) == 1 and len(b) == 1:
                raise ValueError("two poles in a row")
            if len(a) == 1:
                band.append(bm.faces.new((a[0], b[k1], b[k])))
            elif len(b) == 1:
                band.append(bm.faces.new((a[k], a[k1], b[0])))
            else:
                band.append(bm.faces.new((a[k], a[k1], b[k1], b[k])))
        m = mats if isinstance(mats, int) else mats[i]
        for f in band:
            f.material_index = m
        faces += band
    for f in faces:
        f.smooth = smooth
    bmesh.ops.recalc_face_normals(bm, faces=faces)
    return faces


def tube(bm, path: Sequence[Vec], radius: float, sides: int, mat: int = 0, smooth: bool = True):
    """A closed tube of ``radius`` along ``path`` (a polyline in the XZ plane), capped at both ends."""
    pts = [Vector(p) for p in path]
    side = Vector((0.0, 1.0, 0.0))
    rings = []
    for i, p in enumerate(pts):
        t = (pts[min(i + 1, len(pts) - 1)] - pts[max(i - 1, 0)]).normalized()
        n = t.cross(side).normalized()
        rings.append([bm.verts.new(p + radius * (math.cos(2 * math.pi * k / sides) * n +
                                                 math.sin(2 * math.pi * k / sides) * side))
                      for k in range(sides)])
    faces = []
    for a, b in zip(rings, rings[1:]):
        for k in range(sides):
            k1 = (k + 1) % sides
            faces.append(bm.faces.new((a[k], a[k1], b[k1], b[k])))
    caps = [bm.faces.new(rings[0]), bm.faces.new(list(reversed(rings[-1])))]
    for f in caps:
        f.smooth = False
        f.material_index = mat
    for f in faces:
        f.smooth = smooth
        f.material_index = mat
    bmesh.ops.recalc_face_normals(bm, faces=faces + caps)
    return faces + caps


def prism(bm, outline: Sequence[Tuple[float, float]], y0: float, y1: float, mat: int = 0):
    """A closed prism: ``outline`` (x, z), a simple polygon, swept along Y from ``y0`` to ``y1``."""
    front = [bm.verts.new((x, y0, z)) for x, z in outline]
    back = [bm.verts.new((x, y1, z)) for x, z in outline]
    n = len(outline)
    faces = [bm.faces.new(front), bm.faces.new(list(reversed(back)))]
    faces += [bm.faces.new((front[i], front[(i + 1) % n], back[(i + 1) % n], back[i])) for i in range(n)]
    return _finish(bm, faces, mat)


def rotate(bm, faces, matrix):
    """Apply ``matrix`` to the vertices of ``faces``."""
    verts = list({v for f in faces for v in f.verts})
    bmesh.ops.transform(bm, matrix=matrix, verts=verts)


def fine(bm, faces, longer: float = 0.04, cuts: int = 4):
    """Cut the edges of ``faces`` longer than ``longer`` (m) into ``cuts`` + 1, so that a large flat
    side has vertices across it, not only at its corners: a check that measures contact at vertices
    (the nearest distance from each vertex to what lies under it) then sees a big book resting on a
    small one. The shell stays closed."""
    edges = list({e for f in faces for e in f.edges if e.calc_length() > longer})
    if edges:
        bmesh.ops.subdivide_edges(bm, edges=edges, cuts=cuts, use_grid_fill=True)


# --------------------------------------------------------------------------
# clutter generators: (bm, ...) -> None, material indices as each documents


def book(bm, w: float, d: float, t: float, cover: float = 0.0025, inset: float = 0.003):
    """A book lying on its back cover, its spine along -X: ``w`` across the cover, ``d`` tall, ``t``
    thick, its origin at the centre. A hard cover (0: cover) wraps a page block (1: pages) that sits
    ``inset`` in from the cover's three open edges."""
    x0, x1, z0, z1 = -w / 2, w / 2, -t / 2, t / 2
    c = cover
    faces = prism(bm, [(x0, z0), (x1, z0), (x1, z0 + c), (x0 + c, z0 + c), (x0 + c, z1 - c), (x1, z1 - c),
                       (x1, z1), (x0, z1)], -d / 2, d / 2, mat=0)
    fine(bm, faces)
    box(bm, (x0 + c, -d / 2 + inset, z0 + c), (x1 - inset, d / 2 - inset, z1 - c), mat=1)


def paper_stack(bm, w: float, d: float, t: float, sheets: int = 3):
    """A stack of paper, origin at the bottom centre: a block (0: paper) with a few sheets on top
    each a little askew (1: the top sheets), all within the block's outline."""
    body = t * 0.75
    fine(bm, box(bm, (-w / 2, -d / 2, 0.0), (w / 2, d / 2, body), mat=0))
    z = body
    step = (t - body) / sheets
    for i in range(sheets):
        a = math.radians((-1.0, 0.8, -0.4, 0.6)[i % 4])
        # a sheet turned by a, shrunk so that its corners stay within the block's outline
        cs, sn = math.cos(a), abs(math.sin(a))
        k = min(w / (w * cs + d * sn), d / (w * sn + d * cs))
        f = box(bm, (-w / 2 * k, -d / 2 * k, z), (w / 2 * k, d / 2 * k, z + step), mat=1 if i == sheets - 1 else 0)
        rotate(bm, f, Matrix.Rotation(a, 4, "Z"))
        fine(bm, f)
        z += step


def note_pad(bm, w: float, d: float, t: float):
    """A pad, origin at the bottom centre: a card back (1), the pages (0) and a binding strip (2)."""
    back = 0.0015
    fine(bm, box(bm, (-w / 2, -d / 2, 0.0), (w / 2, d / 2, back), mat=1))
    fine(bm, box(bm, (-w / 2, -d / 2, back), (w / 2, d / 2 - 0.012, t), mat=0))
    box(bm, (-w / 2, d / 2 - 0.012, back), (w / 2, d / 2, t), mat=2)


def pen(bm, r: float, length: float, sides: int, tip: float = 0.018, cap: float = 0.0):
    """A pen or pencil along X, its origin at the centre: body (0), a turned point at +X (1) ending in
    a lead or nib (2) and, with ``cap`` > 0, a cap at -X (3). ``sides`` flats, turned so that a flat,
    not an edge, faces each side of the bounding box: a pen lying on an edge rolls."""
    h = length / 2
    profile = [(0.0, -h), (r, -h)]
    mats = [3 if cap else 0]
    if cap:
        profile.append((r, -h + cap))
        mats.append(3)
    profile += [(r, h - tip), (r * 0.25, h - 0.003), (0.0, h)]
    mats += [0, 1, 2]
    pitch = 2 * math.pi / sides
    twist = (1.5 * math.pi - pitch / 2) % pitch
    faces = lathe(bm, profile, sides, mats, smooth=False, twist=twist)
    rotate(bm, faces, Matrix.Rotation(math.pi / 2, 4, "Y"))  # +Z to +X


def mug(bm, r: float, h: float, wall: float = 0.005, segments: int = 32):
    """A mug, its origin at the bottom centre: a body (0) with its cavity (1: inside and floor) and a
    handle on +X, a closed tube whose ends are set into the wall (0). The handle reaches 0.025 m
    out of the body."""
    base = 0.008
    lathe(bm, [(0.0, 0.0), (r - 0.004, 0.0), (r, 0.004), (r, h), (r - wall, h), (r - wall, base),
               (0.0, base)], segments, [0, 0, 0, 0, 1, 1])
    tr = 0.0045
    reach = r + 0.025 - tr  # the tube's centre at its outermost
    top, bottom = h * 0.82, h * 0.22
    path = []
    n = 12
    for i in range(n + 1):
        a = math.pi / 2 - math.pi * i / n
        x = r - wall / 2 + (reach - (r - wall / 2)) * max(0.0, math.cos(a)) ** 0.7
        z = (top + bottom) / 2 + (top - bottom) / 2 * math.sin(a)
        path.append((x, 0.0, z))
    tube(bm, path, tr, 10, mat=0)


def bottle(bm, r: float, h: float, neck: float, segments: int = 24):
    """A bottle, its origin at the bottom centre: glass (0), a label (1) and a cap (2)."""
    nr = neck
    shoulder = h * 0.62
    profile = [(0.0, 0.0), (r - 0.003, 0.0), (r, 0.003), (r, h * 0.18), (r, h * 0.55), (r, shoulder),
               (r * 0.72, shoulder + (h - shoulder) * 0.18), (nr * 1.15, shoulder + (h - shoulder) * 0.45),
               (nr, h * 0.9), (nr * 1.12, h * 0.9), (nr * 1.12, h), (0.0, h)]
    mats = [0, 0, 0, 1, 0, 0, 0, 0, 2, 2, 2]
    lathe(bm, profile, segments, mats)


def plate(bm, r: float, h: float = 0.022, segments: int = 40):
    """A plate, origin at the bottom centre: one closed shell (0), a foot ring under a flat well and a
    rim rising to ``h``."""
    lathe(bm, [(0.0, 0.0), (r * 0.55, 0.0), (r * 0.6, 0.003), (r * 0.92, h * 0.7), (r, h * 0.92), (r, h),
               (r * 0.95, h), (r * 0.62, h * 0.42), (0.0, h * 0.42)], segments, 0)


def bowl(bm, r: float, h: float, segments: int = 36):
    """A bowl, origin at the bottom centre: outside (0), inside (1), one closed shell."""
    w = 0.005
    lathe(bm, [(0.0, 0.0), (r * 0.45, 0.0), (r * 0.48, 0.006), (r * 0.7, h * 0.3), (r * 0.9, h * 0.62),
               (r, h), (r - w, h), (r * 0.9 - w, h * 0.62 + 0.002), (r * 0.7 - w, h * 0.3 + 0.004),
               (r * 0.45 - w, 0.012), (0.0, 0.012)], segments, [0, 0, 0, 0, 0, 0, 1, 1, 1, 1])


def storage_box(bm, w: float, d: float, h: float, lid: float = 0.02, lip: float = 0.0015):
    """A cardboard box with a lid, origin at the bottom centre: body (0), lid (1) overhanging by
    ``lip``, two closed shells that meet at the lid's underside."""
    fine(bm, box(bm, (-w / 2 + lip, -d / 2 + lip, 0.0), (w / 2 - lip, d / 2 - lip, h - lid), mat=0))
    fine(bm, box(bm, (-w / 2, -d / 2, h - lid), (w / 2, d / 2, h), mat=1))


# --------------------------------------------------------------------------
# objects


def make_mesh(name: str, build, materials: List) -> "bpy.types.Mesh":
    """A mesh ``name`` that ``build(bm)`` fills, with ``materials`` in its slots."""
    bm = bmesh.new()
    build(bm)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    for m in materials:
        mesh.materials.append(m)
    mesh.use_auto_smooth = True
    mesh.auto_smooth_angle = math.radians(40)
    return mesh


def make_object(name: str, build, materials: List, coll, location=(0.0, 0.0, 0.0)) -> "bpy.types.Object":
    obj = bpy.data.objects.new(name, make_mesh(name, build, materials))
    obj.location = location
    coll.objects.link(obj)
    return obj


def mesh_facts(mesh) -> Dict:
    """What the tests check of a model: closed, manifold, volume, size, material count."""
    bm = bmesh.new()
    bm.from_mesh(mesh)
    try:
        closed = all(len(e.link_faces) == 2 for e in bm.edges)
        manifold = all(e.is_manifold for e in bm.edges) and all(v.is_manifold for v in bm.verts)
        volume = bm.calc_volume(signed=True)
        lo = [min(v.co[i] for v in bm.verts) for i in range(3)]
        hi = [max(v.co[i] for v in bm.verts) for i in range(3)]
        return {"closed": closed, "manifold": manifold, "volume": volume, "lo": lo, "hi": hi,
                "faces": len(bm.faces), "materials": len(mesh.materials),
                "used_materials": sorted({f.material_index for f in bm.faces})}
    finally:
        bm.free()
