"""The clutter library on the Blender side: collection trees and folders on disk.

* :func:`from_collection` reads a collection tree: child collections are
  classes, the mesh objects directly in a collection are its items, and class
  parameters are custom properties on the collections (and objects).
* :func:`import_folder` imports a folder into a hidden library collection
  (sub-folders become child collections, each model file one item object,
  ``clutter.json`` parameters become custom properties), so the result is
  again a collection tree.
* :func:`measure_item` measures an item from its evaluated mesh in the
  item's frame: the object's own axes with its world scale and rotation
  applied, but not its location. Bounding box and convex hull therefore come
  from the mesh, not from where the origin happens to be.

The item frame of object ``o`` is ``linear(o.matrix_world)``; a placed copy
gets ``matrix_world = PlacedItem.matrix @ linear(o.matrix_world)``.
"""

from __future__ import annotations

import os
from typing import Dict, List, Optional, Tuple

import bmesh
import bpy
import numpy as np
from mathutils import Matrix

from . import preview, scene_io, scene_state
from .core import library as core_library
from .core import params as core_params

LIBRARY_PROP = "clutter_library_folder"  # on a collection imported from a folder


def item_frame(obj) -> Matrix:
    """The world matrix of ``obj`` without its translation (the item's frame)."""
    m = obj.matrix_world.copy()
    m.translation = (0.0, 0.0, 0.0)
    return m


def _mesh_in_item_frame(obj, depsgraph) -> Optional[Tuple[np.ndarray, np.ndarray]]:
    """(vertices (n, 3), loop triangles (m, 3)) of the evaluated mesh in the item frame, or None."""
    obj_eval = obj.evaluated_get(depsgraph) if depsgraph is not None else obj
    mesh = obj_eval.to_mesh()
    try:
        n = len(mesh.vertices) if mesh is not None else 0
        if n == 0:
            return None
        co = np.empty(n * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", co)
        mesh.calc_loop_triangles()
        tris = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int64)
        mesh.loop_triangles.foreach_get("vertices", tris)
    finally:
        obj_eval.to_mesh_clear()
    m = np.array(item_frame(obj), dtype=np.float64)
    return co.reshape(n, 3) @ m[:3, :3].T, tris.reshape(-1, 3)


def convex_hull_points(points: np.ndarray) -> np.ndarray:
    """Vertices of the convex hull of ``points`` (bmesh's quickhull)."""
    bm = bmesh.new()
    try:
        for p in points:
            bm.verts.new(p)
        res = bmesh.ops.convex_hull(bm, input=list(bm.verts), use_existing_faces=False)
        interior = {id(v) for v in res.get("geom_interior", [])}
        unused = {id(v) for v in res.get("geom_unused", [])}
        hull = [tuple(v.co) for v in bm.verts if id(v) not in interior and id(v) not in unused]
    finally:
        bm.free()
    return np.array(hull, dtype=np.float64).reshape(-1, 3)


def measure_item(obj, depsgraph=None):
    """(size, centre_offset, hull points, (vertices, triangles)) of ``obj`` in its item frame, or
    None if it has no vertices."""
    measured = _mesh_in_item_frame(obj, depsgraph)
    if measured is None:
        return None
    v, tris = measured
    lo, hi = v.min(axis=0), v.max(axis=0)
    size = np.maximum(hi - lo, 1e-6)
    centre = (lo + hi) / 2.0
    hull = convex_hull_points(v) if len(v) >= 4 else v
    return size.tolist(), centre.tolist(), hull, (v, tris)


def _idprops(idblock) -> Dict:
    out = {}
    for key in idblock.keys():
        if key.startswith("_") or key in ("cycles",):
            continue
        value = idblock[key]
        if hasattr(value, "to_dict"):
            value = value.to_dict()
        out[key] = value
    return out


def params_of(idblock) -> Dict:
    """Class parameters set as custom properties on a collection or object."""
    raw = {k: v for k, v in _idprops(idblock).items() if k in core_params.PARAM_KEYS or k.startswith("pattern_")}
    return core_params.parse_params(raw, f"{type(idblock).__name__} {idblock.name!r}", strict=False)


def imported_name(name: str, source: str) -> str:
    """The name of a class collection an import makes: not the plain class name, which a collection
    the user makes later would then lose to a ".001" (the class keeps its name in "clutter_name")."""
    return f"{name} ({source})"


def class_name(coll) -> str:
    """A class's name: the collection's "clutter_name" property (set by imports, since Blender
    renames clashing collections to "books.001"), else the collection's name."""
    return core_library.clean_name(str(coll.get("clutter_name", coll.name)))


def from_collection(root, depsgraph=None) -> Tuple[core_library.ClassNode, Dict[str, "bpy.types.Object"]]:
    """The class tree of collection ``root``, and a map item path -> library object."""
    objects: Dict[str, bpy.types.Object] = {}

    def build(coll, prefix: str) -> core_library.ClassNode:
        node = core_library.ClassNode(class_name(coll), params_of(coll))
        for child in sorted(coll.children, key=class_name):
            if child.get(preview.MARK):
                continue  # the region preview is never part of a library
            sub = build(child, prefix + class_name(child) + "/")
            if sub.item_count():
                node.classes.append(sub)
        for obj in sorted(coll.objects, key=lambda o: o.name):
            if obj.type not in scene_io.MESH_LIKE_TYPES or obj.get(preview.MARK):
                continue
            measured = measure_item(obj, depsgraph)
            if measured is None:
                continue
            size, centre, hull, mesh = measured
            name = core_library.clean_name(obj.get("clutter_item_name", obj.name))
            item = core_library.ItemNode(name, tuple(size), tuple(centre), hull, params_of(obj), mesh)
            node.items.append(item)
            objects[prefix + name] = obj
        return node

    tree = build(root, "")
    return tree, objects


# --------------------------------------------------------------------------
# folder import


def _operator_exists(idname: str) -> bool:
    mod, name = idname.split(".")
    try:
        getattr(getattr(bpy.ops, mod), name).get_rna_type()
        return True
    except (AttributeError, KeyError):
        return False


def ensure_x3d_open_shim() -> None:
    """Let Blender 3.4's X3D/VRML importer run on Python 3.11.

    It opens files with mode 'rU', which Python 3.11 removed ("invalid mode:
    'rU'"). Give that module an ``open`` that drops the 'U'; harmless where the
    importer is already fixed.
    """
    try:
        from io_scene_x3d import import_x3d
    except ImportError:  # the add-on is absent (Blender 4.x ships it as an extension)
        return
    if getattr(import_x3d, "_clutter_open_shim", False):
        return
    import builtins

    def _open(file, mode="r", *args, **kwargs):
        return builtins.open(file, mode.replace("U", ""), *args, **kwargs)

    import_x3d.open = _open
    import_x3d._clutter_open_shim = True


def _import_file(path: str) -> List["bpy.types.Object"]:
    """Import one model file; return the objects it created. An importer that fails (or is
    interrupted) leaves nothing of what it made so far."""
    before = set(bpy.data.objects)
    images = set(bpy.data.images)
    try:
        _run_importer(path, before)
    except BaseException:
        for obj in [o for o in bpy.data.objects if o not in before]:
            _remove_object(obj)
        raise
    _relative_images(images)
    return [o for o in bpy.data.objects if o not in before]


def _relative_images(before) -> None:
    """Give the images an import loaded from files a path relative to the saved .blend, as the glTF
    importer does, so that saving elsewhere rebases them (an unsaved file's become relative as it
    is saved): the output links the library's textures, and may move with the library."""
    if not bpy.data.is_saved:
        return
    for image in bpy.data.images:
        if image not in before and image.source == "FILE" and image.packed_file is None and image.filepath:
            image.filepath = bpy.path.relpath(bpy.path.abspath(image.filepath))


def pack_images(coll) -> int:
    """Pack the image textures of the materials of ``coll``'s objects into the .blend; returns how
    many were packed."""
    images, trees = set(), [slot.material.node_tree for obj in coll.all_objects for slot in obj.material_slots
                            if slot.material is not None and slot.material.node_tree is not None]
    seen = set()
    while trees:  # the materials' trees and the node groups inside them
        tree = trees.pop()
        if tree.as_pointer() in seen:  # a material's own tree is named alike in every material
            continue
        seen.add(tree.as_pointer())
        for node in tree.nodes:
            if node.type == "TEX_IMAGE" and node.image is not None:
                images.add(node.image)
            elif node.type == "GROUP" and node.node_tree is not None:
                trees.append(node.node_tree)
    packed = [im for im in images if im.packed_file is None and im.source == "FILE"]
    for image in packed:
        image.pack()
    return len(packed)


def _run_importer(path: str, before) -> None:
    """Import one file. Whatever Blender would write to the Info log is kept out of it: glTF, the
    usual library format, is imported through its module rather than its operator, and nothing is
    selected for the other importers' select_all to deselect (the import_folder_steps put the
    selection back). Only the OBJ and STL importers, in C++ with no Python module, still log a line."""
    ext = os.path.splitext(path)[1].lower()
    scene_io.deselect_all()
    if ext in (".glb", ".gltf"):
        # Linked, not packed (the importer's default): packed, every output would carry a copy.
        scene_io.run_gltf_importer(path, import_pack_images=False)
    elif ext == ".obj":
        if _operator_exists("wm.obj_import"):
            bpy.ops.wm.obj_import(filepath=path, forward_axis="NEGATIVE_Z", up_axis="Y")
        else:  # pragma: no cover - Blender < 3.2
            bpy.ops.import_scene.obj(filepath=path)
    elif ext == ".ply":
        if _operator_exists("wm.ply_import"):
            bpy.ops.wm.ply_import(filepath=path)
        else:
            bpy.ops.import_mesh.ply(filepath=path)
    elif ext == ".stl":
        if _operator_exists("wm.stl_import"):
            bpy.ops.wm.stl_import(filepath=path)
        else:
            bpy.ops.import_mesh.stl(filepath=path)
    elif ext in (".wrl", ".x3d"):
        ensure_x3d_open_shim()
        bpy.ops.import_scene.x3d(filepath=path)
    elif ext == ".blend":
        with bpy.data.libraries.load(path, link=False) as (src, dst):
            dst.objects = list(src.objects)
        for obj in dst.objects:
            if obj is not None and obj not in before:
                bpy.context.scene.collection.objects.link(obj)
    else:
        raise ValueError(f"{path}: not a model file ({', '.join(core_library.MODEL_EXTENSIONS)})")


def _merge_to_item(name: str, new_objects, coll) -> Optional["bpy.types.Object"]:
    """One mesh object (identity transform, world-space vertices) from an imported file's objects.

    The imported objects and their meshes are removed. Materials are kept per face.
    """
    depsgraph = bpy.context.evaluated_depsgraph_get()
    bm = bmesh.new()
    materials: List = []
    for obj in new_objects:
        if obj.type not in scene_io.MESH_LIKE_TYPES:
            continue
        obj_eval = obj.evaluated_get(depsgraph)
        mesh = obj_eval.to_mesh()
        try:
            if mesh is None or not len(mesh.polygons):
                continue
            mesh = mesh.copy()
        finally:
            obj_eval.to_mesh_clear()
        mesh.transform(obj.matrix_world)
        if obj.matrix_world.determinant() < 0:
            mesh.flip_normals()
        offset = len(materials)
        for mat in mesh.materials:
            materials.append(mat)
        for poly in mesh.polygons:
            poly.material_index += offset
        bm.from_mesh(mesh)
        bpy.data.meshes.remove(mesh)
    for obj in new_objects:
        _remove_object(obj)
    if not len(bm.faces):
        bm.free()
        return None
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    for mat in materials:
        mesh.materials.append(mat)
    obj = bpy.data.objects.new(name, mesh)
    obj["clutter_item_name"] = name
    coll.objects.link(obj)
    return obj


def _set_params(idblock, params: Dict) -> None:
    for key, value in params.items():
        if key == "items":
            continue
        if key == "patterns":
            for p, c in value.items():
                idblock[f"pattern_{p}"] = float(c)
        else:
            idblock[key] = value


def find_imported(folder: str) -> Optional["bpy.types.Collection"]:
    folder = os.path.realpath(folder)
    for coll in bpy.data.collections:
        if coll.get(LIBRARY_PROP) == folder:
            return coll
    return None


def import_folder(folder: str, reuse: bool = True, warnings: Optional[List[str]] = None) -> "bpy.types.Collection":
    """Import a library folder into a hidden collection tree (reused if already imported)."""
    return drain(import_folder_steps(folder, reuse, warnings))


def drain(steps):
    """Run a step generator (as the modal operator runs one a tick) to its end; its return value."""
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return done.value


def _model_files(folder: str) -> int:
    return sum(1 for _root, _dirs, names in os.walk(folder)
               for n in names if n.lower().endswith(core_library.MODEL_EXTENSIONS))


def import_folder_steps(folder: str, reuse: bool = True, warnings: Optional[List[str]] = None):
    """:func:`import_folder` one file at a time: a generator that yields (files done, files in all)
    after each file and returns the collection, so a modal operator can show progress and take Esc.

    The collection is linked under the scene collection, hidden in viewport and render, and
    marked with the folder's real path. The scene's settings, active object and selection, which
    importers change, are put back after every file (see :mod:`scene_state`). Closing the
    generator early (a cancel) removes what it imported.
    """
    folder = os.path.realpath(folder)
    if not os.path.isdir(folder):
        raise ValueError(f"library folder not found: {folder}")
    if reuse:
        found = find_imported(folder)
        if found is not None:
            return found
    total = _model_files(folder)
    done = 0
    scene = bpy.context.scene
    view_layer = bpy.context.view_layer
    label = os.path.basename(folder) or folder
    root = bpy.data.collections.new(f"Clutter Library ({label})")
    root[LIBRARY_PROP] = folder
    scene.collection.children.link(root)
    root.hide_viewport = True
    root.hide_render = True
    snap = scene_state.snapshot(scene, view_layer)
    objects_before = set(bpy.data.objects)
    finished = False
    try:
        def walk(path: str, coll):
            nonlocal done
            params = core_params.read_clutter_json(path)
            _set_params(coll, params)
            item_params = params.get("items", {})
            count = 0
            for entry in sorted(os.listdir(path)):
                full = os.path.join(path, entry)
                if os.path.isdir(full):
                    child = bpy.data.collections.new(imported_name(entry, label))
                    child["clutter_name"] = entry
                    coll.children.link(child)
                    n = yield from walk(full, child)
                    if n == 0:
                        bpy.data.collections.remove(child)
                    count += n
                elif entry.lower().endswith(core_library.MODEL_EXTENSIONS):
                    name = os.path.splitext(entry)[0]
                    try:
                        new = _import_file(full)
                    except Exception as exc:  # an importer's failure names the file, we keep going
                        new = None
                        if warnings is not None:
                            warnings.append(f"{full}: import failed ({exc})")
                    obj = _merge_to_item(name, new, coll) if new is not None else None
                    scene_state.restore(snap, scene, view_layer)
                    done += 1
                    if obj is None:
                        if new is not None and warnings is not None:
                            warnings.append(f"{full}: no mesh in the file")
                    else:
                        _set_params(obj, item_params.get(name, {}))
                        count += 1
                    yield done, total
            return count

        yield 0, total
        yield from walk(folder, root)
        finished = True
    finally:
        scene_state.restore(snap, scene, view_layer)
        if not finished:  # an error, or the generator closed by a cancel
            remove_collection_tree(root)
            for obj in [o for o in bpy.data.objects if o not in objects_before]:
                _remove_object(obj)  # a file's objects not yet merged into its item
    return root


def remove_collection_tree(coll) -> None:
    """Delete a collection, its children, their objects and the meshes only they used."""
    for child in list(coll.children):
        remove_collection_tree(child)
    for obj in list(coll.objects):
        _remove_object(obj)
    bpy.data.collections.remove(coll)


def _remove_object(obj) -> None:
    """Delete an object, and its mesh when nothing else uses it."""
    data = obj.data
    bpy.data.objects.remove(obj)
    if isinstance(data, bpy.types.Mesh) and data.users == 0:
        bpy.data.meshes.remove(data)
