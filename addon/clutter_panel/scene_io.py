"""Scene input/output between Blender and the native core (the only bpy user here).

:func:`export_objects` turns furniture objects into the plain dicts of numpy
arrays that ``clutter_native.analyse_scene`` takes, in WORLD space, from the
evaluated depsgraph (modifiers, constraints and parenting applied). It reads
only: the objects and their data are never modified; the temporary evaluated
meshes are freed with ``to_mesh_clear``.

:func:`import_gltf` imports a .glb/.gltf file and returns the new objects,
after installing the ``numpy.bool`` alias that Debian's Blender 3.4 glTF
importer needs with numpy >= 1.24. It calls the importer's module, not its
operator, which Blender would write to the Info log (:func:`run_gltf_importer`).
"""

from __future__ import annotations

import os
import time
import warnings
from typing import Callable, Iterable, List, Mapping, Optional, Union

import bpy
import numpy

np = numpy

# Object types whose evaluated form can be turned into a mesh.
MESH_LIKE_TYPES = frozenset({"MESH", "CURVE", "SURFACE", "FONT", "META"})

AttractionSpec = Union[None, float, Mapping[str, float], Callable[["bpy.types.Object"], float]]


def ensure_numpy_bool_shim() -> None:
    """Restore ``numpy.bool`` (removed in numpy 1.24) as an alias of ``bool``.

    Debian's Blender 3.4 glTF importer still calls ``numpy.bool``. Harmless on
    numpy versions that have it (numpy >= 2 defines it again).
    """
    with warnings.catch_warnings():
        # numpy 1.24's module __getattr__ warns about "bool" before raising.
        warnings.simplefilter("ignore", FutureWarning)
        missing = not hasattr(numpy, "bool")
    if missing:
        numpy.bool = bool


def _attraction_of(obj: "bpy.types.Object", attraction: AttractionSpec) -> float:
    if attraction is None:
        return 1.0
    if callable(attraction):
        return float(attraction(obj))
    if isinstance(attraction, Mapping):
        return float(attraction.get(obj.name, 1.0))
    return float(attraction)


def mesh_to_arrays(mesh: "bpy.types.Mesh", matrix_world) -> Optional[dict]:
    """Arrays of ``mesh`` transformed by ``matrix_world``; None if it has no faces.

    ``mesh`` must be a temporary mesh (it gets its loop triangles computed).
    """
    n_verts = len(mesh.vertices)
    n_polys = len(mesh.polygons)
    if n_verts == 0 or n_polys == 0:
        return None

    co = np.empty(n_verts * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    local = co.reshape(n_verts, 3).astype(np.float64)

    m = np.array(matrix_world, dtype=np.float64)  # 4x4, row-major rows
    world = local @ m[:3, :3].T + m[:3, 3]

    loop_start = np.empty(n_polys, dtype=np.int32)
    loop_total = np.empty(n_polys, dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", loop_start)
    mesh.polygons.foreach_get("loop_total", loop_total)

    n_loops = len(mesh.loops)
    loops = np.empty(n_loops, dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", loops)

    mesh.calc_loop_triangles()
    n_tris = len(mesh.loop_triangles)
    tris = np.empty(n_tris * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tris)
    triangles = tris.reshape(n_tris, 3).astype(np.int64)

    loop_start = loop_start.astype(np.int64)
    loop_total = loop_total.astype(np.int64)
    loops = loops.astype(np.int64)

    if np.linalg.det(m[:3, :3]) < 0.0:
        # A mirroring transform reverses the winding in world space, which
        # would turn every normal inside out. Reverse each polygon's corners
        # (keeping its first corner first) and each triangle to undo that.
        if n_loops:
            poly_of_loop = np.repeat(np.arange(n_polys), loop_total)
            offset = np.arange(n_loops) - loop_start[poly_of_loop]
            rev = np.where(offset == 0, 0, loop_total[poly_of_loop] - offset)
            loops = loops[loop_start[poly_of_loop] + rev]
        triangles = triangles[:, ::-1].copy()

    return {
        "vertices": np.ascontiguousarray(world),
        "loop_start": loop_start,
        "loop_total": loop_total,
        "loops": loops,
        "triangles": np.ascontiguousarray(triangles),
    }


def export_object(
    obj: "bpy.types.Object", depsgraph: "bpy.types.Depsgraph", attraction: AttractionSpec = None
) -> Optional[dict]:
    """One object as a dict for ``analyse_scene``; None if it has no faces."""
    if obj.type not in MESH_LIKE_TYPES:
        return None
    obj_eval = obj.evaluated_get(depsgraph)
    mesh = obj_eval.to_mesh()
    try:
        if mesh is None:
            return None
        arrays = mesh_to_arrays(mesh, obj_eval.matrix_world)
    finally:
        obj_eval.to_mesh_clear()
    if arrays is None:
        return None
    out = {"name": obj.name}
    out.update(arrays)
    out["attraction"] = _attraction_of(obj, attraction)
    return out


def export_objects(
    objects: Iterable["bpy.types.Object"],
    depsgraph: "bpy.types.Depsgraph",
    attraction: AttractionSpec = None,
) -> List[dict]:
    """Dicts for ``clutter_native.analyse_scene``, one per object with faces.

    Keys: name, vertices (N,3) float64 world space, loop_start (P,) int64,
    loop_total (P,) int64, loops (L,) int64, triangles (T,3) int64 (vertex
    indices, from the loop triangles) and attraction (float; from
    ``attraction``: a number, a name->value mapping or a callable; default 1).
    Non-geometry objects and objects with empty meshes are skipped, so use
    each dict's "name" (not the list position) to map results back.
    """
    result = []
    for obj in objects:
        item = export_object(obj, depsgraph, attraction)
        if item is not None:
            result.append(item)
    return result


def import_gltf(path: str) -> List["bpy.types.Object"]:
    """Import a .glb/.gltf file into the current scene; return the new objects."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"glTF file not found: {path}")
    scene = bpy.context.scene
    before = {o.as_pointer() for o in scene.objects}
    run_gltf_importer(path)
    return [o for o in scene.objects if o.as_pointer() not in before]


def deselect_all(view_layer=None) -> None:
    """Deselect every object of the view layer, through the data API.

    Importers start with ``bpy.ops.object.select_all(action='DESELECT')``, which Blender writes to
    the Info log whenever it deselects something; with nothing selected it changes nothing and is
    not logged.
    """
    view_layer = view_layer or bpy.context.view_layer
    for obj in list(view_layer.objects.selected):
        obj.select_set(False, view_layer=view_layer)


def _gltf_settings(path: str, options) -> dict:
    """The settings the glTF importer operator hands its importer when called with ``options``:
    its properties' defaults (what ``as_keywords`` gives), the log level it derives from the debug
    value, and the user extensions of the enabled add-ons."""
    import logging
    import sys

    settings = {}
    for prop in bpy.ops.import_scene.gltf.get_rna_type().properties:
        key = prop.identifier
        if key == "rna_type":
            continue
        if prop.type == "COLLECTION":
            settings[key] = []  # "files": one file, from filepath
        elif prop.type == "ENUM":
            settings[key] = set(prop.default_flag) if prop.is_enum_flag else prop.default
        elif getattr(prop, "is_array", False):
            settings[key] = tuple(prop.default_array)
        else:
            settings[key] = prop.default
    unknown = set(options) - set(settings)
    if unknown:
        raise TypeError(f"the glTF importer has no option {', '.join(sorted(unknown))}")
    settings.update(options, filepath=path)
    debug = bpy.app.debug_value  # as the operator's set_debug_log
    levels = {0: logging.CRITICAL, 1: logging.ERROR, 2: logging.WARNING, 3: logging.INFO}
    settings["loglevel"] = levels.get(debug, logging.NOTSET)
    extensions = []
    for name in bpy.context.preferences.addons.keys():
        module = sys.modules.get(name)
        if module is not None and hasattr(module, "glTF2ImportUserExtension"):
            extensions.append(module.glTF2ImportUserExtension())
    settings["import_user_extensions"] = extensions
    return settings


def run_gltf_importer(path: str, **options) -> None:
    """Import a .glb/.gltf file as ``bpy.ops.import_scene.gltf(filepath=path, **options)`` does, by
    calling the importer's module as that operator's execute() does.

    Run through bpy.ops in a window, the import is written to the Info log (one line a file,
    with the importer's own select_all); called directly it is not: the importer's
    select_all finds nothing to deselect (see :func:`deselect_all`). A failed import raises
    RuntimeError, as the operator's error report would; a KeyboardInterrupt is no longer
    swallowed by the operator.
    """
    ensure_numpy_bool_shim()
    try:
        from io_scene_gltf2.blender.imp import gltf2_blender_gltf
        from io_scene_gltf2.io.imp import gltf2_io_gltf
    except ImportError:  # pragma: no cover - a Blender without the importer's module layout
        deselect_all()
        result = bpy.ops.import_scene.gltf(filepath=path, **options)
        if "FINISHED" not in result:
            raise RuntimeError(f"glTF import of {path} failed: {sorted(result)}")
        return
    settings = _gltf_settings(path, options)
    deselect_all()
    importer = gltf2_io_gltf.glTFImporter(path, settings)
    try:
        importer.read()
        importer.checks()
        print("Data are loaded, start creating Blender stuff")  # the operator's lines, which the CLI shows
        start = time.time()
        gltf2_blender_gltf.BlenderGlTF.create(importer)
        print(f"glTF import finished in {time.time() - start:.2f}s")
    except gltf2_io_gltf.ImportError as exc:
        raise RuntimeError(f"glTF import of {path} failed: {exc.args[0] if exc.args else exc}") from exc
    except Exception as exc:  # as the operator's report of a Python error would
        raise RuntimeError(f"glTF import of {path} failed: {type(exc).__name__}: {exc}") from exc
    finally:
        importer.log.removeHandler(importer.log_handler)
