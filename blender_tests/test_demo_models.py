"""The demo's procedural models (addon/clutter_panel/procedural.py) and the demo run on them.

* every clutter item is closed and manifold (each edge between two faces), has a positive volume,
  a sane size in metres, and Principled BSDF materials, each used by some face;
* books have a cover and a page block inset within it, in several sizes and cover colours; mugs a
  handle and a cavity; the furniture has a bookcase's shelves, a sofa's cushions, and materials;
* the generators build with bmesh and the data API (no bpy.ops), and the demo reads no file;
* the demo at its own count places every item, and Blender's checks find none cutting in,
  floating, perched on other clutter or moved by Bullet.
"""

import ast
import inspect
import math

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")
bmesh = pytest.importorskip("bmesh")

import helpers  # noqa: E402
from mathutils import Vector  # noqa: E402
from mathutils.bvhtree import BVHTree  # noqa: E402

from clutter_panel import demo, procedural  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")


@pytest.fixture
def built():
    helpers.setup_addon()
    parts = demo.build(bpy.context.scene)
    items = {o.name: o for o in parts["library"].all_objects}
    return parts, items


def mesh_tree(obj):
    """A BVH tree of ``obj``'s own mesh (a library object is hidden, so it has no evaluated mesh)."""
    return BVHTree.FromPolygons([v.co for v in obj.data.vertices], [p.vertices for p in obj.data.polygons])


def islands(mesh):
    """The number of connected pieces of ``mesh``."""
    bm = bmesh.new()
    bm.from_mesh(mesh)
    seen, count = set(), 0
    for v in bm.verts:
        if v.index in seen:
            continue
        count += 1
        stack = [v]
        while stack:
            u = stack.pop()
            if u.index in seen:
                continue
            seen.add(u.index)
            stack += [e.other_vert(u) for e in u.link_edges]
    bm.free()
    return count


def test_every_item_is_closed_manifold_sized_and_has_materials(built):
    _, items = built
    expected = {name for entries in demo.LIBRARY.values() for name, *_ in entries}
    assert set(items) == expected and len(items) >= 18
    for name, obj in items.items():
        f = procedural.mesh_facts(obj.data)
        assert f["closed"] and f["manifold"], name
        assert f["volume"] > 1e-6, name  # outward normals: the signed volume is positive
        size = [hi - lo for lo, hi in zip(f["lo"], f["hi"])]
        assert all(0.004 < s < 0.35 for s in size), (name, size)
        assert 12 <= f["faces"] <= 1000, (name, f["faces"])
        assert f["used_materials"] == list(range(f["materials"])), name  # every slot used, none missing
        for mat in obj.data.materials:
            bsdf = mat.node_tree.nodes.get("Principled BSDF")
            assert mat.use_nodes and bsdf is not None, (name, mat.name)
            assert tuple(bsdf.inputs["Base Color"].default_value)[:3] == pytest.approx(tuple(mat.diffuse_color)[:3])


def test_books_have_covers_and_page_blocks_in_several_sizes_and_colours(built):
    _, items = built
    books = [items[name] for name, *_ in demo.LIBRARY["stationery/books"]]
    assert len(books) >= 5
    covers = {tuple(round(c, 3) for c in b.data.materials[0].diffuse_color) for b in books}
    sizes = {tuple(round(d, 3) for d in b.dimensions) for b in books}
    assert len(covers) == len(books) and len(sizes) == len(books)
    for b in books:
        assert islands(b.data) == 2, b.name  # a cover and a page block
        assert [m.name.split()[1] for m in b.data.materials] == ["cover", "pages"]
        co = np.array([v.co for v in b.data.vertices])
        mat = np.array([p.material_index for p in b.data.polygons])
        pages = np.unique([i for p in np.array(b.data.polygons)[mat == 1] for i in p.vertices])
        lo, hi = co.min(axis=0), co.max(axis=0)
        plo, phi = co[pages].min(axis=0), co[pages].max(axis=0)
        assert (plo >= lo - 1e-9).all() and (phi <= hi + 1e-9).all(), b.name
        # the pages sit in from the fore-edge and the head
        assert phi[0] < hi[0] - 0.0004 and phi[1] < hi[1] - 0.0004, b.name
        assert plo[0] > lo[0] + 0.0005, b.name  # and from the spine, inside it (at -X)
        assert np.allclose((lo + hi) / 2, 0, atol=1e-6), b.name  # the origin at the centre
    novel = items["novel"]
    assert tuple(novel.dimensions) == pytest.approx((0.13, 0.20, 0.03), abs=1e-6)


def test_mugs_have_a_handle_and_a_cavity_bottles_plates_bowls_stand_on_their_base(built):
    _, items = built
    for name in ("mug", "cup"):
        mug = items[name]
        f = procedural.mesh_facts(mug.data)
        assert 300 <= f["faces"] <= 800, (name, f["faces"])
        assert islands(mug.data) == 2  # the body and the handle
        r = -f["lo"][0]  # the body's radius: it is round about the origin, the handle at +X
        assert f["hi"][0] == pytest.approx(r + 0.025, abs=0.001)
        # A cavity: ray down the middle from above meets the floor, not the base's underside.
        hit = mesh_tree(mug).ray_cast(Vector((0, 0, f["hi"][2] + 0.01)), Vector((0, 0, -1)))
        assert hit[0] and 0.005 < hit[0].z < 0.02 and hit[1].z > 0.99, name
    for name in ("wine_bottle", "water_bottle", "plate", "side_plate", "bowl"):
        f = procedural.mesh_facts(items[name].data)
        assert f["lo"][2] == pytest.approx(0, abs=1e-9), name  # the origin at the base
        assert f["hi"][0] == pytest.approx(-f["lo"][0], abs=1e-6), name  # round about the origin
    assert items["wine_bottle"].dimensions.z == pytest.approx(0.30, abs=1e-6)
    bowl = items["bowl"]
    hit = mesh_tree(bowl).ray_cast(Vector((0, 0, 0.1)), Vector((0, 0, -1)))
    assert hit[0] and hit[0].z > 0.005  # a bowl is hollow
    for name in ("pen", "pencil"):
        d = items[name].dimensions
        assert d.x > 10 * max(d.y, d.z), name


def code_names(module):
    """The dotted names and string constants the code of ``module`` uses (its docstrings left out)."""
    tree = ast.parse(inspect.getsource(module))
    names, strings = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            names.add(ast.unparse(node))
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            strings.add(node.value)
    return names, strings


def test_the_generators_use_no_operator_and_the_demo_no_file():
    for module in (procedural, demo):
        names, strings = code_names(module)
        calls = {n for n in names if n.startswith("bpy.ops")}
        if module is demo:  # its camera and render settings are no generator
            calls = set()
        assert not calls, (module.__name__, calls)
        assert not {n for n in names if n.endswith(".load") or "libraries" in n or "import_scene" in n}
        assert not [s for s in strings if "shared" in s or "assets" in s or s.endswith((".blend", ".glb", ".obj"))]


def test_the_room_has_its_furniture_with_cushions_shelves_and_materials(built):
    parts, _ = built
    names = {o.name for o in parts["furniture"].all_objects}
    assert {"desk", "bookcase", "sofa", "coffee_table", "chest_of_drawers"} <= names
    assert islands(bpy.data.objects["sofa"].data) >= 4 + 1 + 1 + 2 + 6  # legs, base, back, arms, 3 + 3 cushions
    room = {o.name for o in parts["room"].all_objects}
    assert {"floor", "wall_back", "wall_left", "window"} <= room
    for o in list(parts["furniture"].all_objects) + list(parts["room"].all_objects):
        assert o.data.materials and all(m.use_nodes for m in o.data.materials), o.name
    lights = [o for o in bpy.context.scene.objects if o.type == "LIGHT"]
    assert len(lights) >= 2 and bpy.context.scene.world is not None


def perched(clutter, others, share=0.2):
    """Items resting on other clutter with under ``share`` of a 9 x 9 grid over their base's hull
    over anything within 5 mm (the judge's rule): (name, share)."""
    from mathutils.geometry import convex_hull_2d

    trees = {o.name: helpers.bvh(o) for o in list(others) + list(clutter)}
    names = {o.name for o in clutter}
    bad = []
    for c in clutter:
        v, _ = helpers.world_mesh(c)
        z0 = v[:, 2].min()
        base = [Vector((p[0], p[1])) for p in v if p[2] < z0 + 0.003]
        if len(base) < 3:
            continue
        hull = [base[i] for i in convex_hull_2d(base)]
        lo, hi = v.min(axis=0), v.max(axis=0)
        area = 0.5 * abs(sum(hull[i].x * hull[i - 1].y - hull[i - 1].x * hull[i].y for i in range(len(hull))))
        if area <= 0.1 * (hi[0] - lo[0]) * (hi[1] - lo[1]):
            continue

        def inside(q):
            s = [(a.x - b.x) * (q.y - b.y) - (a.y - b.y) * (q.x - b.x) for a, b in zip(hull, hull[-1:] + hull[:-1])]
            return all(x >= 0 for x in s) or all(x <= 0 for x in s)

        pts = [Vector((lo[0] + (hi[0] - lo[0]) * (i + 0.5) / 9, lo[1] + (hi[1] - lo[1]) * (j + 0.5) / 9))
               for i in range(9) for j in range(9)]
        pts = [q for q in pts if inside(q)]
        hits, on_clutter = 0, False
        for q in pts:
            for name, t in trees.items():
                if name == c.name:
                    continue
                hit = t.ray_cast(Vector((q.x, q.y, z0 + 0.001)), Vector((0, 0, -1)), 0.006)
                if hit[0] is not None:
                    hits += 1
                    on_clutter |= name in names
                    break
        if pts and on_clutter and hits / len(pts) < share:
            bad.append((c.name, hits / len(pts)))
    return bad


def test_the_demo_places_every_item_plausibly():
    parts = helpers.build_demo(count=demo.COUNT)
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    clutter = helpers.clutter_objects()
    assert len(clutter) == demo.COUNT
    furniture = [o for o in parts["furniture"].all_objects if o.type == "MESH"]
    room = [o for o in parts["room"].all_objects if o.type == "MESH"]
    kinds = {o.data.name for o in clutter}
    assert len(kinds) >= 10  # the demo shows much of its library
    assert helpers.overlaps(clutter, furniture) == []
    assert helpers.floating(clutter, furniture + room) == []
    assert perched(clutter, furniture + room) == []
    moved = helpers.rigid_body_motion(clutter, furniture + room)
    assert max(moved.values()) <= 0.01, sorted(moved.items(), key=lambda kv: -kv[1])[:3]
    assert all(math.isfinite(v) for v in moved.values())
