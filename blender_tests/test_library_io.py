"""The library: collection trees, folders with clutter.json, every model format, measured from the mesh."""

import json
import os

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import library_io  # noqa: E402
from clutter_panel.core import library as core_library  # noqa: E402

CUBE_OBJ = """o cube
v -0.05 -0.02 0.0\nv 0.05 -0.02 0.0\nv 0.05 0.02 0.0\nv -0.05 0.02 0.0
v -0.05 -0.02 0.03\nv 0.05 -0.02 0.03\nv 0.05 0.02 0.03\nv -0.05 0.02 0.03
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8
"""


def write_ply(path, lo, hi):
    v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]
    with open(path, "w") as fh:
        fh.write("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 6\nproperty list uchar int vertex_indices\nend_header\n")
        for p in v:
            fh.write("%f %f %f\n" % p)
        for f in faces:
            fh.write("4 %d %d %d %d\n" % f)


def write_stl(path, lo, hi):
    v = np.array([(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])])
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]
    with open(path, "w") as fh:
        fh.write("solid box\n")
        for a, b, c, d in quads:
            for tri in ((a, b, c), (a, c, d)):
                fh.write(" facet normal 0 0 0\n  outer loop\n")
                for i in tri:
                    fh.write("   vertex %f %f %f\n" % tuple(v[i]))
                fh.write("  endloop\n endfacet\n")
        fh.write("endsolid box\n")


def write_x3d(path, lo, hi):
    v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]
    idx = " ".join(" ".join(str(i) for i in f) + " -1" for f in faces)
    pts = " ".join("%f %f %f" % p for p in v)
    with open(path, "w") as fh:
        fh.write('<?xml version="1.0"?>\n<X3D><Scene><Shape><IndexedFaceSet coordIndex="%s">'
                 '<Coordinate point="%s"/></IndexedFaceSet></Shape></Scene></X3D>\n' % (idx, pts))


pytestmark = pytest.mark.usefixtures("addon_enabled")


def test_collection_tree_classes_items_and_params():
    parts = helpers.build_demo()
    tree, objs = library_io.from_collection(parts["library"])
    assert tree.class_paths() == ["kitchen", "kitchen/bottles", "kitchen/bowls", "kitchen/mugs", "kitchen/plates",
                                  "stationery", "stationery/books", "stationery/paper", "stationery/pens", "storage",
                                  "storage/boxes"]
    items = tree.item_paths()
    assert set(objs) == set(items) and len(items) == 20
    books = [c for c in tree.classes if c.name == "stationery"][0].classes[0]
    assert books.params["batch_likelihood"] == 0.7 and books.params["patterns"]["boundary_alignment"] == 1.5
    # The novel's origin is at its centre: the box is measured from the mesh, not the origin.
    novel = items["stationery/books/novel"]
    assert novel.size == pytest.approx((0.13, 0.20, 0.03), abs=1e-6)
    assert novel.centre_offset == pytest.approx((0, 0, 0), abs=1e-6)
    paper = items["stationery/paper/paper_stack"]
    assert paper.centre_offset == pytest.approx((0, 0, 0.006), abs=1e-6)
    # The convex hull holds the mug's handle.
    mug = items["kitchen/mugs/mug"]
    hull = np.asarray(mug.hull)
    assert hull[:, 0].max() == pytest.approx(0.04 + 0.025 - 0.002 + 0.002, abs=0.003)
    assert 8 <= len(hull) <= 150  # the mug is round in 32 sides, its handle a tube of 10
    native = core_library.to_native(tree)
    assert [n["path"] for n in native if n["item"]] == sorted(items, key=[n["path"] for n in native].index)


def test_item_frame_includes_object_scale_and_rotation():
    import math
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(5, 5, 5))
    obj = bpy.context.active_object
    obj.scale = (0.1, 0.2, 0.3)
    obj.rotation_euler = (0, 0, math.pi / 2)
    bpy.context.view_layer.update()
    size, centre, hull, _ = library_io.measure_item(obj, bpy.context.evaluated_depsgraph_get())
    assert size == pytest.approx((0.2, 0.1, 0.3), abs=1e-5)  # rotated 90 degrees about z
    assert centre == pytest.approx((0, 0, 0), abs=1e-6)  # the location is not part of the item frame
    assert len(hull) == 8


def test_folder_of_every_format_with_clutter_json(tmp_path):
    lib = tmp_path / "lib"
    (lib / "boxes" / "small").mkdir(parents=True)
    (lib / "boxes" / "cube.obj").write_text(CUBE_OBJ)
    write_ply(str(lib / "boxes" / "small" / "brick.ply"), (0, 0, 0), (0.2, 0.1, 0.05))
    write_stl(str(lib / "boxes" / "small" / "tile.stl"), (-0.1, -0.1, 0), (0.1, 0.1, 0.01))
    write_x3d(str(lib / "boxes" / "block.x3d"), (0, 0, 0), (0.1, 0.1, 0.1))
    (lib / "empty").mkdir()
    (lib / "clutter.json").write_text(json.dumps({"neatness": 0.25}))
    (lib / "boxes" / "clutter.json").write_text(json.dumps(
        {"batch_likelihood": 0.9, "patterns": {"containment": 3}, "items": {"cube": {"edge_weight": 4}}}))
    # A .blend item too.
    bpy.ops.mesh.primitive_cube_add(size=0.1)
    bpy.context.active_object.name = "blend_cube"
    blend = lib / "boxes" / "small" / "saved.blend"
    bpy.data.libraries.write(str(blend), {bpy.context.active_object})
    bpy.data.objects.remove(bpy.context.active_object)
    before = set(bpy.data.objects)
    warnings = []
    root = library_io.import_folder(str(lib), warnings=warnings)
    assert warnings == []
    assert root.hide_viewport and root.hide_render
    assert root[library_io.LIBRARY_PROP] == os.path.realpath(str(lib))
    tree, objs = library_io.from_collection(root)
    assert tree.class_paths() == ["boxes", "boxes/small"]  # the empty folder is no class
    assert sorted(tree.item_paths()) == ["boxes/block", "boxes/cube", "boxes/small/brick", "boxes/small/saved",
                                         "boxes/small/tile"]
    items = tree.item_paths()
    assert tree.params == {"neatness": 0.25}
    assert tree.classes[0].params == {"batch_likelihood": 0.9, "patterns": {"containment": 3.0}}
    assert items["boxes/cube"].params == {"edge_weight": 4.0}
    # OBJ is Y-up on disk: 0.10 x 0.04 x 0.03 in the file becomes 0.10 x 0.03 x 0.04 (z up) in Blender.
    assert sorted(items["boxes/cube"].size) == pytest.approx(sorted((0.10, 0.04, 0.03)), abs=1e-4)
    assert items["boxes/small/brick"].size == pytest.approx((0.2, 0.1, 0.05), abs=1e-4)
    assert items["boxes/small/brick"].centre_offset == pytest.approx((0.1, 0.05, 0.025), abs=1e-4)
    assert items["boxes/small/tile"].size == pytest.approx((0.2, 0.2, 0.01), abs=1e-4)
    assert items["boxes/small/saved"].size == pytest.approx((0.1, 0.1, 0.1), abs=1e-4)
    assert sorted(items["boxes/block"].size) == pytest.approx((0.1, 0.1, 0.1), abs=1e-4)
    # Every imported object sits in the hidden library, nowhere else.
    new = set(bpy.data.objects) - before
    assert new == set(root.all_objects)
    # Importing again reuses the collection.
    assert library_io.import_folder(str(lib)) == root
    library_io.remove_collection_tree(root)
    assert set(bpy.data.objects) == before


def test_folder_of_real_models_with_gltf_shim(assets_dir, tmp_path):
    lib = real_library_folder(assets_dir, tmp_path)
    root = library_io.import_folder(str(lib))
    tree, objs = library_io.from_collection(root)
    items = tree.item_paths()
    assert sorted(items) == ["desk/stapler", "kitchen/mug", "stationery/books/book_01", "stationery/paper_pad",
                             "stationery/pen_01"]
    book = items["stationery/books/book_01"]
    # book_01's origin is at its centre: the box centre offset says where the mesh really is.
    assert max(book.size) < 0.4 and min(book.size) > 0.005
    for path, item in items.items():
        lo = np.asarray(item.centre_offset) - np.asarray(item.size) / 2
        hull = np.asarray(item.hull)
        assert len(hull) >= 4, path
        assert hull.min(axis=0) == pytest.approx(lo, abs=1e-5), path
    stationery = [c for c in tree.classes if c.name == "stationery"][0]
    assert stationery.params["neatness"] == 0.8  # stationery/clutter.json


def real_library_folder(assets_dir, tmp_path):
    """book, paper pad, pen, mug and stapler as a folder library (symlinks to the shared models)."""
    lib = tmp_path / "real_lib"
    layout = {"stationery/books": ["book_01"], "stationery": ["paper_pad", "pen_01"], "kitchen": ["mug"],
              "desk": ["stapler"]}
    for folder, names in layout.items():
        (lib / folder).mkdir(parents=True, exist_ok=True)
        for n in names:
            src = os.path.join(assets_dir, n, n + ".glb")
            if not os.path.isfile(src):
                pytest.skip(f"model missing: {src}")
            os.symlink(src, lib / folder / (n + ".glb"))
    (lib / "stationery" / "clutter.json").write_text(json.dumps({"neatness": 0.8, "batch_likelihood": 0.6}))
    return lib
