"""An Asset Browser catalog as the clutter library.

The asset library is a folder of .blend files with ``blender_assets.cats.txt`` at its root (one of
Preferences › File Paths › Asset Libraries, or any such folder). Its object assets in the chosen
catalog or below it are appended into a hidden collection tree, one child collection per catalog
path under the chosen one (see :mod:`core.catalogs`), so the rest of the add-on reads it as any
collection library. The tree is marked with its library and catalog and reused, as a folder
import is; the appended copies are no assets of this file (their mark is cleared), and the
scene's settings and selection are put back after every file.

With no library folder, the assets are this file's own (Blender's "Current File" library), read
with the catalog file of the asset library the saved file lies in (the nearest
``blender_assets.cats.txt`` in its folder or above). They are linked into the tree, not copied, and
:func:`remove_tree` only unlinks them.
"""

from __future__ import annotations

import os
from typing import Dict, List, Optional

import bpy

from . import library_io, scene_io, scene_state
from .core import catalogs as core_catalogs
from .core import library as core_library

CATALOG_PROP = "clutter_library_catalog"  # on the collection tree imported from a catalog
LINKED_PROP = "clutter_library_linked"     # on a tree of this file's own assets: never delete them
CURRENT_FILE = "current file"


def catalog_key(library_dir: str, catalog: str) -> str:
    where = os.path.realpath(bpy.path.abspath(library_dir)) if library_dir else CURRENT_FILE
    return f"{where}::{catalog.strip('/')}"


def current_file_library() -> str:
    """The folder of the asset library the saved file lies in: the nearest one up from it with a
    catalog file. ValueError when the file is not saved or no folder above it has one."""
    if not bpy.data.filepath:
        raise ValueError("this file is not saved, so its asset catalogs cannot be read: save it in its "
                         "asset library, or set the asset library folder")
    folder = os.path.dirname(os.path.realpath(bpy.data.filepath))
    while True:
        if os.path.isfile(os.path.join(folder, core_catalogs.CATS_FILE)):
            return folder
        parent = os.path.dirname(folder)
        if parent == folder:
            raise ValueError(f"no {core_catalogs.CATS_FILE} beside {bpy.data.filepath} or above it: save the "
                             "catalogs in the Asset Browser")
        folder = parent


def remove_tree(coll) -> None:
    """Remove an imported catalog tree: with what it appended, or, for this file's own assets,
    only its collections."""
    if coll.get(LINKED_PROP):
        for child in list(coll.children):
            remove_tree(child)
        bpy.data.collections.remove(coll)
    else:
        library_io.remove_collection_tree(coll)


def find_imported(library_dir: str, catalog: str):
    """The tree imported from this library's catalog, or None."""
    key = catalog_key(library_dir, catalog)
    return next((c for c in bpy.data.collections if c.get(CATALOG_PROP) == key), None)


def blend_files(library_dir: str) -> List[str]:
    out = []
    for root, dirs, names in os.walk(library_dir):
        dirs.sort()
        out += [os.path.join(root, n) for n in sorted(names) if n.lower().endswith(".blend")]
    return out


def import_catalog_steps(library_dir: str, catalog: str, warnings: Optional[List[str]] = None):
    """A generator that appends the catalog's object assets a .blend file at a time, yielding
    (files done, files) after each, and returns the hidden collection tree. ValueError when the
    folder, its catalog file or the catalog is missing, or the catalog holds no object asset.
    Closing it early (a cancel), or an error, removes what it appended."""
    own = not library_dir
    key = catalog_key(library_dir, catalog)
    library_dir = current_file_library() if own else os.path.realpath(bpy.path.abspath(library_dir))
    if not os.path.isdir(library_dir):
        raise ValueError(f"asset library folder not found: {library_dir}")
    cats = core_catalogs.read_catalogs(library_dir)
    if not cats:
        raise ValueError(f"{library_dir} has no {core_catalogs.CATS_FILE}: save its catalogs in the Asset Browser")
    chosen = catalog.strip("/")
    if chosen and chosen not in core_catalogs.catalog_paths(cats):
        raise ValueError(f"the asset library {library_dir} has no catalog {chosen!r}")
    files = [] if own else blend_files(library_dir)
    scene, view_layer = bpy.context.scene, bpy.context.view_layer
    root = bpy.data.collections.new(f"Clutter Library (catalog {chosen or 'all'})")
    root[CATALOG_PROP] = key
    scene.collection.children.link(root)
    root.hide_viewport = root.hide_render = True
    classes: Dict[str, "bpy.types.Collection"] = {"": root}
    snap = scene_state.snapshot(scene, view_layer)
    finished, count = False, 0
    try:
        if own:
            root[LINKED_PROP] = True
            for obj in sorted(bpy.data.objects, key=lambda o: o.name):
                uuid = obj.asset_data.catalog_id if obj.asset_data is not None and obj.library is None else ""
                cls = core_catalogs.class_of(cats[uuid], chosen) if uuid in cats else None
                if cls is not None and obj.type in scene_io.MESH_LIKE_TYPES:
                    _class_collection(classes, cls).objects.link(obj)
                    count += 1
        yield 0, len(files)
        for done, path in enumerate(files, start=1):
            try:
                with bpy.data.libraries.load(path, link=False, assets_only=True) as (src, dst):
                    names = list(src.objects)  # the assets' own names: a clash renames the copies
                    dst.objects = list(names)
                loaded = list(zip(names, dst.objects))
            except (OSError, RuntimeError) as exc:
                if warnings is not None:
                    warnings.append(f"{path}: could not be read ({exc})")
                loaded = []
            for name, obj in loaded:
                if obj is None:
                    continue
                uuid = obj.asset_data.catalog_id if obj.asset_data is not None else ""
                mesh = obj.type in scene_io.MESH_LIKE_TYPES
                cls = core_catalogs.class_of(cats[uuid], chosen) if mesh and uuid in cats else None
                if cls is None:
                    _remove(obj)
                    continue
                obj.asset_clear()
                coll = _class_collection(classes, cls)
                taken = {library_io.class_name(c) for c in coll.children} | \
                    {str(o.get("clutter_item_name", o.name)) for o in coll.objects}
                obj["clutter_item_name"] = core_library.clean_name(name if name not in taken else obj.name)
                coll.objects.link(obj)
                count += 1
            scene_state.restore(snap, scene, view_layer)
            yield done, len(files)
        if count == 0:
            raise ValueError(f"the catalog {chosen or '(all)'} of {library_dir} holds no object asset")
        finished = True
    finally:
        scene_state.restore(snap, scene, view_layer)
        if not finished:
            remove_tree(root)
    return root


def _class_collection(classes, path: str):
    if path in classes:
        return classes[path]
    parent, _, name = path.rpartition("/")
    coll = bpy.data.collections.new(library_io.imported_name(name, "catalog"))
    coll["clutter_name"] = name
    if classes[""].get(LINKED_PROP):
        coll[LINKED_PROP] = True
    _class_collection(classes, parent).children.link(coll)
    classes[path] = coll
    return coll


def _remove(obj) -> None:
    data = obj.data
    bpy.data.objects.remove(obj)
    if isinstance(data, bpy.types.Mesh) and data.users == 0:
        bpy.data.meshes.remove(data)


def catalog_choices(library_dir: str) -> List[str]:
    """The catalog paths of an asset library, for the panel's picker ([] when it has none)."""
    try:
        folder = os.path.realpath(bpy.path.abspath(library_dir)) if library_dir else current_file_library()
        return core_catalogs.catalog_paths(core_catalogs.read_catalogs(folder))
    except (OSError, ValueError):
        return []
