"""annotations.json: the labels of one augmented scene, built from plain values (no bpy).

The Blender side (``clutter_panel.annotations``) gathers matrices, mesh bounds and names and
hands them here; everything that decides the file's content lives in this module, so it is
tested without Blender. The README's "annotations.json" section documents the schema.

Instance ids: the furniture first, 1..F in name order (so a scene's furniture keeps its ids
across seeds and settings), then the placed items F+1..F+N in placement order; 0 is the
background and everything else.
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

from .library import MODEL_EXTENSIONS, clean_name

SCHEMA = "clutter-annotations/1"
ID_PROP = "clutter_instance_id"  # the custom property that mirrors pass_index on each object
# The id pass stores id / ID_SCALE in a 16-bit grey PNG, so the largest id is 65535.
ID_SCALE = 65535
# Keys whose values depend on where and when a run happened, not on what it made.
RUN_KEY = "run"

Matrix = Sequence[Sequence[float]]


def instance_ids(furniture: Sequence[str], items: Sequence[str]) -> Dict[str, int]:
    """Object name -> instance id: furniture 1..F sorted by name, then items in the given order."""
    names = sorted(furniture) + list(items)
    if len(set(names)) != len(names):
        raise ValueError("instance ids: an object name is listed twice")
    if len(names) > ID_SCALE:
        raise ValueError(f"instance ids: {len(names)} objects, at most {ID_SCALE} fit the id pass")
    return {name: i + 1 for i, name in enumerate(names)}


def _num(x: float) -> Optional[float]:
    f = float(x)
    return f if math.isfinite(f) else None


def _transform(m: Matrix, p: Sequence[float]) -> List[float]:
    return [sum(m[r][c] * p[c] for c in range(3)) + m[r][3] for r in range(3)]


def world_box(local_min: Sequence[float], local_max: Sequence[float], matrix: Matrix) -> Dict[str, Any]:
    """The world bounding box of a local box under ``matrix`` (4x4, row-major, Blender's
    matrix_world): axis-aligned ``min``/``max`` and the eight ``corners`` of the oriented box."""
    corners = []
    for i in range(8):
        p = [local_max[a] if (i >> a) & 1 else local_min[a] for a in range(3)]
        corners.append([_num(v) for v in _transform(matrix, p)])
    lo = [min(c[a] for c in corners) for a in range(3)]
    hi = [max(c[a] for c in corners) for a in range(3)]
    return {"min": lo, "max": hi, "corners": corners}


def source_file(library_folder: Optional[str], item_path: str) -> Optional[str]:
    """The model file an item of a folder library was imported from, relative to the folder.

    A folder library's class path is its sub-folders and the item is the file's stem (see
    library_io.import_folder), so the file is found again from the path; None when not found.
    """
    if not library_folder:
        return None
    *classes, item = item_path.split("/")
    folder = library_folder
    for name in classes:
        match = [e for e in sorted(os.listdir(folder)) if clean_name(e) == name
                 and os.path.isdir(os.path.join(folder, e))] if os.path.isdir(folder) else []
        if not match:
            return None
        folder = os.path.join(folder, match[0])
    if not os.path.isdir(folder):
        return None
    for entry in sorted(os.listdir(folder)):
        stem, ext = os.path.splitext(entry)
        if ext.lower() in MODEL_EXTENSIONS and clean_name(stem) == item:
            return os.path.relpath(os.path.join(folder, entry), library_folder)
    return None


def _matrix(m: Matrix) -> List[List[Optional[float]]]:
    return [[_num(v) for v in row] for row in m]


def item_entry(instance_id: int, obj: str, item_path: str, source: Dict[str, Any], matrix: Matrix,
               local_box: Tuple[Sequence[float], Sequence[float]], region: Tuple[str, int], batch: int,
               fitness: float) -> Dict[str, Any]:
    """One placed item's record."""
    return {
        "instance_id": int(instance_id),
        "object": obj,
        "class_path": item_path.rsplit("/", 1)[0] if "/" in item_path else "",
        "item": item_path,
        "source": source,
        "matrix_world": _matrix(matrix),
        "bbox_world": world_box(local_box[0], local_box[1], matrix),
        "region": {"object": region[0], "polygon": int(region[1]), "key": f"{region[0]}:{int(region[1])}"},
        "batch": int(batch),
        "fitness": _num(fitness),
    }


def furniture_entry(instance_id: int, name: str, matrix: Matrix,
                    local_box: Tuple[Sequence[float], Sequence[float]]) -> Dict[str, Any]:
    return {"instance_id": int(instance_id), "object": name, "matrix_world": _matrix(matrix),
            "bbox_world": world_box(local_box[0], local_box[1], matrix)}


def document(scene: Optional[str], seed: int, settings: Dict[str, Any], library: Dict[str, Any],
             furniture: List[Dict[str, Any]], items: List[Dict[str, Any]], rejected: int,
             run: Dict[str, Any]) -> Dict[str, Any]:
    """The whole annotations.json. Everything outside ``run`` follows from the scene, the library,
    the settings and the seed, so two runs of the same job agree on it."""
    ids = [e["instance_id"] for e in furniture + items]
    if len(set(ids)) != len(ids):
        raise ValueError("annotations: two objects share an instance id")
    return {
        "schema": SCHEMA,
        "scene": os.path.basename(scene) if scene else None,
        "seed": int(seed),
        "settings": {k: v for k, v in settings.items() if k != "threads"},  # threads change no result
        "library": library,
        "instance_id_pass": {"background": 0, "encoding": f"16-bit grey PNG, value = id / {ID_SCALE}"},
        "furniture": furniture,
        "items": items,
        "counts": {"placed": len(items), "rejected": int(rejected)},
        RUN_KEY: run,
    }


def comparable(doc: Dict[str, Any]) -> Dict[str, Any]:
    """The annotations without their ``run`` part: what two runs of the same job must share."""
    return {k: v for k, v in doc.items() if k != RUN_KEY}


def check(doc: Dict[str, Any]) -> List[str]:
    """Problems with an annotations document (empty when it follows the schema)."""
    problems = []
    if doc.get("schema") != SCHEMA:
        problems.append(f"schema is {doc.get('schema')!r}, not {SCHEMA!r}")
    for key in ("seed", "settings", "library", "furniture", "items", "counts", RUN_KEY):
        if key not in doc:
            problems.append(f"missing {key!r}")
    for kind, need in (("furniture", ("instance_id", "object", "matrix_world", "bbox_world")),
                       ("items", ("instance_id", "object", "class_path", "item", "source", "matrix_world",
                                  "bbox_world", "region", "batch"))):
        for i, entry in enumerate(doc.get(kind, ())):
            missing = [k for k in need if k not in entry]
            if missing:
                problems.append(f"{kind}[{i}] lacks {', '.join(missing)}")
    if not problems and doc["counts"].get("placed") != len(doc["items"]):
        problems.append("counts.placed differs from the number of items")
    return problems
