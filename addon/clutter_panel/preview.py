"""The region preview: a temporary mesh with one coloured copy of every region.

Green is the most attractive region and red the least (paper figure 4);
dismissed regions (dropped by the analysis, or switched off by an override)
are grey. Each face carries its colour twice: in a face-corner colour
attribute (``clutter_region_color``, for Workbench's attribute/vertex colour
mode and for the material's Color Attribute node, so Eevee and Cycles render
it), and through one of a few bucket materials whose viewport colour matches
(for the default Solid shading). A face integer attribute
``clutter_region`` holds the region's row in the panel's list.

The mesh lives in its own collection, which Find Regions replaces and
:func:`remove` deletes; it is never furniture.
"""

from __future__ import annotations

from typing import Dict, List, Sequence, Tuple

import bpy
import numpy as np

from .core import colors

OBJECT_NAME = "Clutter Regions"
COLLECTION_NAME = "Clutter Region Preview"
COLOR_ATTRIBUTE = "clutter_region_color"
INDEX_ATTRIBUTE = "clutter_region"
MATERIAL_PREFIX = "Clutter Region "
LIFT = 0.002  # metres above the furniture (times the scene scale), against z-fighting


def _material(name: str, rgba) -> "bpy.types.Material":
    mat = bpy.data.materials.get(name)
    if mat is None:
        mat = bpy.data.materials.new(name)
        mat.use_nodes = True
        nt = mat.node_tree
        nt.nodes.clear()
        out = nt.nodes.new("ShaderNodeOutputMaterial")
        emit = nt.nodes.new("ShaderNodeEmission")
        try:
            attr = nt.nodes.new("ShaderNodeVertexColor")
            attr.layer_name = COLOR_ATTRIBUTE
            nt.links.new(attr.outputs["Color"], emit.inputs["Color"])
        except RuntimeError:  # pragma: no cover
            emit.inputs["Color"].default_value = rgba
        nt.links.new(emit.outputs["Emission"], out.inputs["Surface"])
    mat.diffuse_color = rgba
    return mat


def remove() -> None:
    """Delete the preview object, its mesh, collection and materials."""
    coll = bpy.data.collections.get(COLLECTION_NAME)
    if coll is not None:
        for obj in list(coll.objects):
            data = obj.data
            bpy.data.objects.remove(obj)
            if data is not None and data.users == 0:
                bpy.data.meshes.remove(data)
        bpy.data.collections.remove(coll)
    for mat in [m for m in bpy.data.materials if m.name.startswith(MATERIAL_PREFIX)]:
        if mat.users == 0:
            bpy.data.materials.remove(mat)


def region_colour(weight: float, max_weight: float, dismissed: bool):
    return colors.DISMISSED if dismissed else colors.weight_color(weight, max_weight)


def build(scene, exported: Sequence[dict], rows: Sequence[Tuple[str, int, Sequence[int], float, bool]],
          lift: float = LIFT) -> "bpy.types.Object":
    """Make the preview object.

    ``exported``: the dicts given to the analysis (world-space arrays).
    ``rows``: (object name, first polygon, polygon indices, weight, dismissed)
    per region, in the panel's order.
    """
    remove()
    by_name = {d["name"]: d for d in exported}
    max_w = max([w for (_, _, _, w, dis) in rows if not dis] or [1.0])

    verts: List[np.ndarray] = []
    loop_totals: List[np.ndarray] = []
    face_region: List[int] = []
    face_colour: List[Tuple[float, ...]] = []
    face_material: List[int] = []
    n_verts = 0
    bucket_of_material: Dict[str, int] = {}
    materials: List = []
    for row, (name, _first, polys, weight, dismissed) in enumerate(rows):
        d = by_name.get(name)
        if d is None or len(polys) == 0:
            continue
        polys = np.asarray(polys, dtype=np.int64)
        starts, totals = d["loop_start"][polys], d["loop_total"][polys]
        idx = np.concatenate([d["loops"][s:s + t] for s, t in zip(starts, totals)])
        v = d["vertices"][idx].copy()
        v[:, 2] += lift
        verts.append(v)
        loop_totals.append(totals)
        rgba = region_colour(weight, max_w, dismissed)
        key = "dismissed" if dismissed else f"{colors.bucket(weight, max_w):02d}"
        if key not in bucket_of_material:
            colour = colors.DISMISSED if dismissed else colors.bucket_color(colors.bucket(weight, max_w))
            bucket_of_material[key] = len(materials)
            materials.append(_material(MATERIAL_PREFIX + key, colour))
        for _ in range(len(polys)):
            face_region.append(row)
            face_colour.append(rgba)
            face_material.append(bucket_of_material[key])
        n_verts += len(v)

    mesh = bpy.data.meshes.new(OBJECT_NAME)
    if verts:
        all_v = np.concatenate(verts)
        totals = np.concatenate(loop_totals).astype(np.int32)
        starts = np.concatenate([[0], np.cumsum(totals)[:-1]]).astype(np.int32)
        mesh.vertices.add(len(all_v))
        mesh.vertices.foreach_set("co", all_v.astype(np.float32).ravel())
        mesh.loops.add(len(all_v))
        mesh.loops.foreach_set("vertex_index", np.arange(len(all_v), dtype=np.int32))
        mesh.polygons.add(len(totals))
        mesh.polygons.foreach_set("loop_start", starts)
        mesh.polygons.foreach_set("loop_total", totals)
        mesh.update(calc_edges=True)
        for mat in materials:
            mesh.materials.append(mat)
        mesh.polygons.foreach_set("material_index", np.array(face_material, dtype=np.int32))
        col = mesh.color_attributes.new(COLOR_ATTRIBUTE, "FLOAT_COLOR", "CORNER")
        corner_rgba = np.repeat(np.array(face_colour, dtype=np.float32), totals, axis=0)
        col.data.foreach_set("color", corner_rgba.ravel())
        try:
            mesh.color_attributes.active_color = col
            mesh.color_attributes.render_color_index = mesh.color_attributes.active_color_index
        except (AttributeError, TypeError):  # pragma: no cover - older API
            pass
        ia = mesh.attributes.new(INDEX_ATTRIBUTE, "INT", "FACE")
        ia.data.foreach_set("value", np.array(face_region, dtype=np.int32))

    coll = bpy.data.collections.new(COLLECTION_NAME)
    scene.collection.children.link(coll)
    obj = bpy.data.objects.new(OBJECT_NAME, mesh)
    obj.show_wire = True
    obj.hide_select = True
    coll.objects.link(obj)
    return obj
