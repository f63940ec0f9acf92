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
            _remove_object(obj)
        bpy.data.collections.remove(coll)
    for mat in [m for m in bpy.data.materials if m.name.startswith(MATERIAL_PREFIX)]:
        if mat.users == 0:
            bpy.data.materials.remove(mat)


def region_colour(weight: float, max_weight: float, dismissed: bool):
    return colors.DISMISSED if dismissed else colors.weight_color(weight, max_weight)


def _bucket_material(weight: float, max_weight: float, dismissed: bool) -> Tuple[str, Tuple[float, ...]]:
    """The name and viewport colour of the bucket material a region's faces use."""
    if dismissed:
        return MATERIAL_PREFIX + "dismissed", colors.DISMISSED
    bucket = colors.bucket(weight, max_weight)
    return MATERIAL_PREFIX + f"{bucket:02d}", colors.bucket_color(bucket)


def _polygon_mesh(name: str, verts: np.ndarray, totals: np.ndarray) -> "bpy.types.Mesh":
    """A mesh of polygons with one vertex per corner: polygon i takes the next totals[i] of verts."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(verts))
    mesh.vertices.foreach_set("co", verts.astype(np.float32).ravel())
    mesh.loops.add(len(verts))
    mesh.loops.foreach_set("vertex_index", np.arange(len(verts), dtype=np.int32))
    mesh.polygons.add(len(totals))
    mesh.polygons.foreach_set("loop_start", np.concatenate([[0], np.cumsum(totals)[:-1]]).astype(np.int32))
    mesh.polygons.foreach_set("loop_total", totals)
    mesh.update(calc_edges=True)
    return mesh


def _link_marked(coll, name: str, mesh) -> "bpy.types.Object":
    """A viewport-only object of `mesh` in the preview's collection: wired, never selected or rendered."""
    obj = bpy.data.objects.new(name, mesh)
    obj[MARK] = True
    obj.show_wire = True
    obj.hide_select = True
    obj.hide_render = True
    coll.objects.link(obj)
    return obj


def _remove_object(obj) -> None:
    """Delete `obj`, and its mesh once nothing else uses it."""
    data = obj.data
    bpy.data.objects.remove(obj)
    if data is not None and data.users == 0:
        bpy.data.meshes.remove(data)


class _RegionFaces:
    """The preview's faces gathered region by region: corners, loop totals, and per face its row,
    colour and material slot."""

    def __init__(self):
        self.verts: List[np.ndarray] = []
        self.loop_totals: List[np.ndarray] = []
        self.face_region: List[int] = []
        self.face_colour: List[Tuple[float, ...]] = []
        self.face_material: List[int] = []
        self.materials: List = []
        self._slot_of: Dict[str, int] = {}

    def add(self, row: int, d: dict, polys: np.ndarray, rgba, material: Tuple[str, Tuple[float, ...]],
            lift: float) -> None:
        starts, totals = d["loop_start"][polys], d["loop_total"][polys]
        idx = np.concatenate([d["loops"][s:s + t] for s, t in zip(starts, totals)])
        v = d["vertices"][idx].copy()
        v[:, 2] += lift
        self.verts.append(v)
        self.loop_totals.append(totals)
        name, colour = material
        if name not in self._slot_of:
            self._slot_of[name] = len(self.materials)
            self.materials.append(_material(name, colour))
        self.face_region += [row] * len(polys)
        self.face_colour += [rgba] * len(polys)
        self.face_material += [self._slot_of[name]] * len(polys)

    def mesh(self) -> "bpy.types.Mesh":
        """The preview mesh, with its materials, colour attribute and region index."""
        if not self.verts:
            return bpy.data.meshes.new(OBJECT_NAME)
        totals = np.concatenate(self.loop_totals).astype(np.int32)
        mesh = _polygon_mesh(OBJECT_NAME, np.concatenate(self.verts), totals)
        for mat in self.materials:
            mesh.materials.append(mat)
        mesh.polygons.foreach_set("material_index", np.array(self.face_material, dtype=np.int32))
        col = mesh.color_attributes.new(COLOR_ATTRIBUTE, "FLOAT_COLOR", "CORNER")
        corner_rgba = np.repeat(np.array(self.face_colour, dtype=np.float32), totals, axis=0)
        col.data.foreach_set("color", corner_rgba.ravel())
        try:
            mesh.color_attributes.active_color = col
            mesh.color_attributes.render_color_index = mesh.color_attributes.active_color_index
        except (AttributeError, TypeError):  # pragma: no cover - older API
            pass
        ia = mesh.attributes.new(INDEX_ATTRIBUTE, "INT", "FACE")
        ia.data.foreach_set("value", np.array(self.face_region, dtype=np.int32))
        return mesh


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
    faces = _RegionFaces()
    for row, (name, _first, polys, weight, dismissed) in enumerate(rows):
        d = by_name.get(name)
        if d is None or len(polys) == 0:
            continue
        faces.add(row, d, np.asarray(polys, dtype=np.int64), region_colour(weight, max_w, dismissed),
                  _bucket_material(weight, max_w, dismissed), lift)
    coll = bpy.data.collections.new(COLLECTION_NAME)
    coll[MARK] = True
    coll.hide_render = True  # a viewport aid: F12 renders never show it
    scene.collection.children.link(coll)
    return _link_marked(coll, OBJECT_NAME, faces.mesh())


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
        name, colour = _bucket_material(weight, max_w, dismissed)
        if name not in slots:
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
        _remove_object(old)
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
    out = _polygon_mesh(HIGHLIGHT_NAME, verts, totals[faces])
    out.materials.append(_material(MATERIAL_PREFIX + "selected", HIGHLIGHT_COLOUR))
    obj = _link_marked(coll, HIGHLIGHT_NAME, out)
    obj.show_in_front = True
    return obj
