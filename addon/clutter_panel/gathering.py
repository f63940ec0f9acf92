"""What a run reads from the scene: the library, the furniture and obstacles, and the tags (main
thread; reads, never writes). ``choices`` is the panel's settings or a :class:`run.Run`, which
share the names of what they choose (library_source, furniture_collection...)."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Set, Tuple

import bpy

from . import asset_catalog, library_io, preview, scene_io
from .core import tags as core_tags
from .writing import ITEM_PROP, output_collection


def library_collection(choices, warnings: Optional[List[str]] = None, create: bool = True):
    """(collection, created) of the library the settings name; folder libraries are imported."""
    return library_io.drain(library_collection_steps(choices, warnings, create))


def library_collection_steps(choices, warnings: Optional[List[str]] = None, create: bool = True):
    """:func:`library_collection` as a generator that yields (files done, files) while a folder
    library is imported (see :func:`library_io.import_folder_steps`), and returns its result."""
    if choices.library_source == "FOLDER":
        folder = bpy.path.abspath(choices.library_folder) if choices.library_folder else ""
        if not folder:
            raise ValueError("no library folder is set")
        found = library_io.find_imported(folder)
        if found is not None or not create:
            return found, False
        coll = yield from library_io.import_folder_steps(folder, warnings=warnings)
        return coll, True
    if choices.library_source == "CATALOG":
        found = asset_catalog.find_imported(choices.asset_library, choices.asset_catalog)
        if found is not None or not create:
            return found, False
        coll = yield from asset_catalog.import_catalog_steps(choices.asset_library, choices.asset_catalog, warnings)
        return coll, True
    if choices.library_collection is None:
        raise ValueError("no library collection is set")
    return choices.library_collection, False


def library_class_paths(choices) -> List[str]:
    """The class paths of the library the settings name, for the composition pickers ([] when
    there is none yet: a folder not imported, no collection)."""
    try:
        lib, _ = library_collection(choices, create=False)
    except ValueError:
        return []
    if lib is None:
        return []
    paths: List[str] = []

    def walk(coll, prefix):
        for child in sorted(coll.children, key=library_io.class_name):
            if internal_collection(child) == "the region preview":
                continue
            path = prefix + library_io.class_name(child)
            paths.append(path)
            walk(child, path + "/")

    walk(lib, "")
    return paths


def class_collection(choices, path: str):
    """The collection of library class ``path`` ("" the library's own), or None when the library
    is not there yet (a folder not imported) or has no such class."""
    try:
        coll, _ = library_collection(choices, create=False)
    except ValueError:
        return None
    for name in [p for p in path.split("/") if p]:
        if coll is None:
            return None
        coll = next((c for c in coll.children if library_io.class_name(c) == name), None)
    return coll


def _all_objects(coll) -> Set:
    return set(coll.all_objects) if coll is not None else set()


def excluded_objects(scene, choices, library=None) -> Set:
    out = set()
    out |= _all_objects(library if library is not None else choices.library_collection)
    if choices.library_source == "FOLDER" and choices.library_folder:
        out |= _all_objects(library_io.find_imported(bpy.path.abspath(choices.library_folder)))
    out |= _all_objects(output_collection(scene, choices, create=False))
    for coll in bpy.data.collections:
        if coll.get(preview.MARK) or coll.get(asset_catalog.CATALOG_PROP):
            out |= _all_objects(coll)
    out |= {o for o in bpy.data.objects if ITEM_PROP in o.keys() or o.get(preview.MARK)}
    return out


def internal_collection(coll) -> Optional[str]:
    """Why ``coll`` is the add-on's own and not the user's (the preview, an imported folder
    library, generated clutter), or None. The pickers offer no such collection as furniture."""
    if coll.get(preview.MARK):
        return "the region preview"
    if coll.get(library_io.LIBRARY_PROP):
        return "an imported folder library"
    if coll.get(asset_catalog.CATALOG_PROP):
        return "an imported asset catalog"
    if any(ITEM_PROP in o.keys() for o in coll.objects):
        return "generated clutter"
    return None


def gather_furniture(scene, view_layer, choices, library=None) -> Tuple[List, List]:
    """(furniture, obstacles): furniture gets regions; obstacles only block rays and items."""
    skip = excluded_objects(scene, choices, library)
    visible = [o for o in scene.objects if o.type in scene_io.MESH_LIKE_TYPES and o.visible_get(view_layer=view_layer)
               and o not in skip]
    if choices.furniture_collection is not None:
        chosen = _all_objects(choices.furniture_collection)
        furniture = [o for o in visible if o in chosen]
        obstacles = [o for o in visible if o not in chosen]
    else:
        furniture, obstacles = visible, []
    furniture.sort(key=lambda o: o.name)
    obstacles.sort(key=lambda o: o.name)
    return furniture, obstacles


def _parents(scene) -> Dict:
    parent = {}

    def walk(coll):
        for child in coll.children:
            parent.setdefault(child, coll)
            walk(child)

    walk(scene.collection)
    return parent


def _tag_dict(tag, where: str, library, warnings) -> Dict[str, Any]:
    comp = core_tags.normalise_composition(
        [(r.class_path, r.weight) for r in tag.composition], where, library, warnings)
    return core_tags.make_tag(comp, tag.attraction, tag.neatness, where)


def tag_source(obj, scene, parents=None):
    """The ClutterTag that applies to ``obj`` (its override, or its nearest tagged collection), or None."""
    if obj.clutter_tag.use:
        return obj.clutter_tag, f"object {obj.name!r}"
    parents = parents if parents is not None else _parents(scene)
    for coll in obj.users_collection:
        c = coll
        while c is not None:
            if c.clutter_tag.use:
                return c.clutter_tag, f"collection {c.name!r}"
            c = parents.get(c)
    return None, None


def gather_tags(scene, choices, furniture, library=None, warnings=None) -> Dict[str, Any]:
    """place_clutter's tags: the global default, each tagged furniture's tag, and region overrides."""
    parents = _parents(scene)
    default = _tag_dict_from_rows(choices.default_composition, "global composition", library, warnings)
    objects = {}
    regions = []
    made = {}  # by source: a collection's tag is checked, and warned about, once for all its objects
    for obj in furniture:
        tag, where = tag_source(obj, scene, parents)
        if tag is not None:
            if where not in made:
                made[where] = _tag_dict(tag, where, library, warnings)
            objects[obj.name] = made[where]
        for o in obj.clutter_regions:
            comp = None
            if o.use_composition and len(o.composition):
                comp = core_tags.normalise_composition(
                    [(r.class_path, r.weight) for r in o.composition],
                    f"region override {core_tags.region_key(obj.name, o.polygon)}", library, warnings)
            regions.append(core_tags.make_override(obj.name, o.polygon, o.enabled, comp, o.weight_scale))
    return core_tags.make_tags(default, objects, regions)


def _tag_dict_from_rows(rows, where, library, warnings):
    comp = core_tags.normalise_composition([(r.class_path, r.weight) for r in rows], where, library, warnings)
    return core_tags.make_tag(comp, where=where)


def export_scene(furniture, obstacles, depsgraph) -> List[dict]:
    """Dicts for the native module: furniture with attraction 1, obstacles with 0.

    The tags' F_A is not in them: the core applies it, once, from the tags.
    """
    data = scene_io.export_objects(furniture, depsgraph, 1.0)
    data += scene_io.export_objects(obstacles, depsgraph, 0.0)
    return data


def library_key(choices) -> str:
    """Which library the settings name, to tell when it changes."""
    source = choices.library_source
    if source == "COLLECTION":
        return f"{source}:{choices.library_collection.name if choices.library_collection else ''}"
    if source == "FOLDER":
        return f"{source}:{bpy.path.abspath(choices.library_folder) if choices.library_folder else ''}"
    return f"{source}:{choices.asset_library}:{choices.asset_catalog}"
