"""The region preview: a temporary mesh with one coloured copy of every region.

Green is the most attractive region and red the least (paper figure 4);
dismissed regions (dropped by the analysis, or switched off by an override)
are grey. Each face carries its colour twice: in a face-corner colour
attribute (``clutter_region_color``, for Workbench's attribute/vertex colour
mode and for the material's Color Attribute node, so Eevee and Cycles render
it), and through one of a few bucket materials whose viewport colour matches
(for the default Solid shading). A face integer attribute
``clutter_region`` holds the region's row in the panel's list.

The mesh lives in its own collection, marked with :data:`MARK`, which Find
Regions replaces and :func:`remove` deletes; it is hidden from renders and
never furniture, library or output, nor offered by the pickers.
"""

from __future__ import annotations

from typing import Dict, List, Sequence, Tuple

import bpy
import numpy as np

from .core import colors

OBJECT_NAME = "Clutter Regions"
HIGHLIGHT_NAME = "Clutter Region Highlight"  # the selected row's region, drawn in front
HIGHLIGHT_COLOUR = (0.15, 0.75, 1.0, 1.0)
COLLECTION_NAME = "Clutter Region Preview"
COLOR_ATTRIBUTE = "clutter_region_color"
INDEX_ATTRIBUTE = "clutter_region"
MATERIAL_PREFIX = "Clutter Region "
MARK = "clutter_preview"  # on the preview's collection and object: never furniture, library or output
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


def collection():
    """The preview's collection, or None."""
    return next((c for c in bpy.data.collections if c.get(MARK)), None)


def set_rendered(shown: bool) -> bool:
    """Show the preview in renders (the CLI's regions picture) or hide it; returns whether it was."""
    coll = collection()
    if coll is None:
        return False
    was = not coll.hide_render
    coll.hide_render = not shown
    for obj in coll.objects:
        obj.hide_render = not shown
    return was


def remove() -> None:
    """Delete the preview object, its mesh, collection and materials."""
    coll = collection()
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
    coll[MARK] = True
    coll.hide_render = True  # a viewport aid: F12 renders never show it
    scene.collection.children.link(coll)
    obj = bpy.data.objects.new(OBJECT_NAME, mesh)
    obj[MARK] = True
    obj.show_wire = True
    obj.hide_select = True
    obj.hide_render = True
    coll.objects.link(obj)
    return obj


def _preview_object():
    coll = collection()
    if coll is None:
        return None
    return next((o for o in coll.objects if o.name.startswith(OBJECT_NAME) and o.type == "MESH"
                 and INDEX_ATTRIBUTE in o.data.attributes), None)


def _face_rows(mesh) -> np.ndarray:
    rows = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.attributes[INDEX_ATTRIBUTE].data.foreach_get("value", rows)
    return rows


def refresh_from_rows(props) -> None:
    """Recolour the preview from the panel's rows: a region switched off turns grey at once, one
    switched back on takes its weight's colour again (Find Regions weighs anew)."""
    obj = _preview_object()
    if obj is None or not len(obj.data.polygons):
        return
    mesh = obj.data
    rows = props.regions
    kept = [r.weight for r in rows if not r.dropped and r.enabled]
    max_w = max(kept or [1.0])
    face_rows = _face_rows(mesh)
    totals = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", totals)
    colours = np.empty((len(face_rows), 4), dtype=np.float32)
    materials = np.empty(len(face_rows), dtype=np.int32)
    slots = {m.name: i for i, m in enumerate(mesh.materials) if m is not None}
    for i, row_index in enumerate(face_rows):
        row = rows[row_index] if 0 <= row_index < len(rows) else None
        dismissed = row is None or row.dropped or not row.enabled
        weight = 0.0 if row is None else row.weight
        colours[i] = region_colour(weight, max_w, dismissed)
        key = "dismissed" if dismissed else f"{colors.bucket(weight, max_w):02d}"
        name = MATERIAL_PREFIX + key
        if name not in slots:
            colour = colors.DISMISSED if dismissed else colors.bucket_color(colors.bucket(weight, max_w))
            mesh.materials.append(_material(name, colour))
            slots[name] = len(mesh.materials) - 1
        materials[i] = slots[name]
    mesh.color_attributes[COLOR_ATTRIBUTE].data.foreach_set("color", np.repeat(colours, totals, axis=0).ravel())
    mesh.polygons.foreach_set("material_index", materials)
    mesh.update()


def highlight(props) -> "bpy.types.Object":
    """Outline the selected row's region in the viewport: a copy of its faces drawn in front of
    everything in a bright colour; None when there is no preview or no selected row."""
    coll = collection()
    if coll is None:
        return None
    old = coll.objects.get(HIGHLIGHT_NAME)
    if old is not None:
        data = old.data
        bpy.data.objects.remove(old)
        if data is not None and data.users == 0:
            bpy.data.meshes.remove(data)
    src = _preview_object()
    if src is None or not (0 <= props.region_index < len(props.regions)):
        return None
    mesh = src.data
    faces = np.flatnonzero(_face_rows(mesh) == props.region_index)
    if not len(faces):
        return None
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    totals = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    idx = np.concatenate([np.arange(starts[f], starts[f] + totals[f]) for f in faces])
    verts = co[idx].copy()  # the preview has one vertex per corner, so corners index vertices
    verts[:, 2] += LIFT
    sub_totals = totals[faces]
    out = bpy.data.meshes.new(HIGHLIGHT_NAME)
    out.vertices.add(len(verts))
    out.vertices.foreach_set("co", verts.ravel())
    out.loops.add(len(verts))
    out.loops.foreach_set("vertex_index", np.arange(len(verts), dtype=np.int32))
    out.polygons.add(len(faces))
    out.polygons.foreach_set("loop_start", np.concatenate([[0], np.cumsum(sub_totals)[:-1]]).astype(np.int32))
    out.polygons.foreach_set("loop_total", sub_totals)
    out.update(calc_edges=True)
    out.materials.append(_material(MATERIAL_PREFIX + "selected", HIGHLIGHT_COLOUR))
    obj = bpy.data.objects.new(HIGHLIGHT_NAME, out)
    obj[MARK] = True
    obj.show_in_front = True
    obj.show_wire = True
    obj.hide_select = True
    obj.hide_render = True
    coll.objects.link(obj)
    return obj
