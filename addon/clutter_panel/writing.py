"""Writing a run's result: the output collection and the linked duplicates in it (main thread)."""

from __future__ import annotations

from typing import Any, Dict, List

import bpy
from mathutils import Matrix

from . import library_io
from .core import tags as core_tags

OUTPUT_NAME = "Clutter"
ITEM_PROP = "clutter_item"  # marks generated objects; value is the class path of the item


def output_collection(scene, choices, create: bool = False):
    """The collection ``choices`` (the panel's settings or a :class:`run.Run`) writes into: the one
    chosen, else the scene's "Clutter", made when ``create``."""
    if choices.output_collection is not None:
        return choices.output_collection
    coll = bpy.data.collections.get(OUTPUT_NAME)
    if coll is None and create:
        coll = bpy.data.collections.new(OUTPUT_NAME)
        scene.collection.children.link(coll)
    return coll


def clear_output(coll) -> int:
    """Remove the generated objects of a collection; return how many."""
    if coll is None:
        return 0
    n = 0
    for obj in list(coll.objects):
        if ITEM_PROP in obj.keys():
            bpy.data.objects.remove(obj)
            n += 1
    return n


def write_result(result, coll, item_objects: Dict[str, Any], seed: int) -> List:
    """Linked duplicates of the library objects, one per placed item, in ``coll``."""
    clear_output(coll)
    return [write_item(p, coll, item_objects, seed, i) for i, p in enumerate(result.placed)]


def write_item(p, coll, item_objects: Dict[str, Any], seed: int, index: int):
    """The linked duplicate of placed item ``p`` (one of ``place_clutter``'s ``placed``) in ``coll``."""
    src = item_objects.get(p.item_path)
    if src is None:
        raise ValueError(f"placed item {p.item_path!r} is not in the library")
    obj = bpy.data.objects.new(f"{src.name}.clutter", src.data)
    # Euler XYZ is at gimbal lock for an item whose local X stands up (lying on its +-X face), and
    # Blender's float32 decomposition there turned a storage box 2.4 degrees from the core's pose,
    # 5.6 mm into a shelf's side (shop, 1,000 items, seed 1). A quaternion keeps the pose as placed.
    obj.rotation_mode = "QUATERNION"
    obj.matrix_world = Matrix([list(row) for row in p.matrix]) @ library_io.item_frame(src)
    obj[ITEM_PROP] = p.item_path
    obj["clutter_region"] = core_tags.region_key(p.region[0], p.region[1])
    obj["clutter_batch"] = int(p.batch)
    obj["clutter_fitness"] = float(p.fitness)
    obj["clutter_index"] = index
    obj["clutter_seed"] = int(seed)
    coll.objects.link(obj)
    return obj
