"""Instance ids, the instance-id pass and annotations.json for a finished Augment (Blender side).

Only the gathering from bpy lives here; :mod:`clutter_panel.core.annotations` decides the ids and
builds the document. ``label`` runs after ``AugmentJob.finish`` and before the .blend is saved, so
the saved file carries each object's ``pass_index`` (and the ``clutter_instance_id`` property).
"""

from __future__ import annotations

import json
import os
from typing import Optional

import bpy

from . import render
from .core import annotations as core


def _rows(matrix):
    return [list(row) for row in matrix]


def _local_box(obj):
    corners = [tuple(c) for c in obj.bound_box]
    return [min(c[a] for c in corners) for a in range(3)], [max(c[a] for c in corners) for a in range(3)]


def _source(src, record, item_path: str) -> dict:
    """The library object an item copies, and the model file it came from: the folder library's
    file, or the .blend a linked library object lives in."""
    if record.library_source == "FOLDER":
        path = core.source_file(bpy.path.abspath(record.library_folder), item_path)
    else:
        path = bpy.path.abspath(src.library.filepath) if src.library is not None else None
    return {"object": src.name, "mesh": src.data.name if src.data is not None else None, "file": path}


def label(context, job, scene_path: str, annotations_path: Optional[str], instance_pass_path: Optional[str],
          run: dict, resolution) -> dict:
    """Give the furniture and the placed items their instance ids, then render the id pass (at
    ``resolution``) and write annotations.json if asked. The paths are where to write now (the CLI
    gives temporary names); ``run`` says where the files will be: "output", "instance_pass" (None
    for none). Returns the object name -> id map."""
    scene = context.scene
    items = [bpy.data.objects[n] for n in job.object_names]
    furniture = [bpy.data.objects[n] for n in job.furniture_names]
    ids = core.instance_ids(job.furniture_names, job.object_names)
    for obj in furniture + items:
        obj.pass_index = ids[obj.name]
        obj[core.ID_PROP] = ids[obj.name]
    context.view_layer.update()  # bound_box and matrix_world of the new objects
    if instance_pass_path:
        render_instance_pass(scene, instance_pass_path, set(furniture + items), furniture, resolution)
    if annotations_path:
        record = job.record
        item_entries = []
        for p, obj in zip(job.result.placed, items):
            source = _source(job.item_objects[p.item_path], record, p.item_path)
            item_entries.append(core.item_entry(ids[obj.name], obj.name, p.item_path, source,
                                                _rows(obj.matrix_world), _local_box(obj),
                                                (p.region[0], p.region[1]), p.batch, p.fitness))
        furniture_entries = [core.furniture_entry(ids[o.name], o.name, _rows(o.matrix_world), _local_box(o))
                             for o in sorted(furniture, key=lambda o: ids[o.name])]
        library = ({"folder": bpy.path.abspath(record.library_folder)} if record.library_source == "FOLDER"
                   else {"collection": record.library_collection.name if record.library_collection else None})
        doc = core.document(scene_path or None, record.settings.seed, record.settings.to_dict(), library,
                            furniture_entries, item_entries, len(job.result.rejected), run)
        with open(annotations_path, "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=1)
    return ids


def render_instance_pass(scene, path: str, labelled, furniture, resolution) -> str:
    """Render Cycles' object index into a 16-bit grey PNG (id / 65535), from the camera and at the
    resolution the CLI's renders use (see :func:`render.scene_copy`), so its pixels are theirs.

    It renders a temporary linked copy of the scene, so the scene's engine, compositor and colour
    settings are never touched; objects that carry no instance id render as 0 for the pass.
    """
    others = {o: o.pass_index for o in scene.objects if o not in labelled and o.pass_index}
    with render.scene_copy(scene, resolution, furniture) as copy:
        _render_ids(copy, path, others)
    return path


def _render_ids(copy, path, others):
    """Set the copy up for the id pass and render it, with the ``others`` (object -> id) at 0 meanwhile."""
    try:
        for o in others:
            o.pass_index = 0
        copy.render.engine = "CYCLES"
        copy.cycles.samples = 1
        copy.cycles.use_denoising = False
        copy.cycles.use_adaptive_sampling = False
        copy.cycles.filter_width = 0.01  # one ray at the pixel's centre: no mixed ids at edges
        copy.render.use_compositing = True
        copy.render.dither_intensity = 0.0
        copy.display_settings.display_device = "sRGB"
        copy.view_settings.view_transform = "Raw"
        copy.view_settings.look = "None"
        copy.view_settings.exposure, copy.view_settings.gamma = 0.0, 1.0
        copy.render.image_settings.file_format = "PNG"
        copy.render.image_settings.color_mode = "BW"
        copy.render.image_settings.color_depth = "16"
        for layer in copy.view_layers:
            layer.use_pass_object_index = True
        copy.use_nodes = True
        tree = copy.node_tree
        tree.nodes.clear()
        layers = tree.nodes.new("CompositorNodeRLayers")
        layers.scene = copy
        scale = tree.nodes.new("CompositorNodeMath")
        scale.operation = "DIVIDE"
        scale.inputs[1].default_value = core.ID_SCALE
        out = tree.nodes.new("CompositorNodeComposite")
        tree.links.new(layers.outputs["IndexOB"], scale.inputs[0])
        tree.links.new(scale.outputs[0], out.inputs["Image"])
        copy.render.filepath = os.path.abspath(path)
        bpy.ops.render.render(write_still=True, scene=copy.name)
    finally:
        for o, index in others.items():
            o.pass_index = index
