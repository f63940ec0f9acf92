"""The clutter library as a tree of classes and items, and its marshalling.

The bpy side (library_io.py) builds a :class:`ClassNode` tree from a
collection tree or a folder; :func:`to_native` flattens it into the list of
node mappings that ``clutter_native.place_clutter`` takes (parents before
children, paths joined by "/").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple

from . import params as params_mod

# Model files a folder library imports, by extension.
MODEL_EXTENSIONS = (".glb", ".gltf", ".obj", ".ply", ".stl", ".wrl", ".x3d", ".blend")


def clean_name(name: str) -> str:
    """A node name the core accepts: no '/', not empty."""
    name = name.replace("/", "_").strip()
    return name or "unnamed"


@dataclass
class ItemNode:
    name: str
    size: Tuple[float, float, float]
    centre_offset: Tuple[float, float, float]
    hull: Optional[Sequence[Sequence[float]]] = None
    params: Dict[str, Any] = field(default_factory=dict)
    # The mesh in the item's frame, (n, 3) vertices and (m, 3) triangles: which sides are flat.
    mesh: Optional[Tuple[Any, Any]] = None


@dataclass
class ClassNode:
    name: str
    params: Dict[str, Any] = field(default_factory=dict)
    classes: List["ClassNode"] = field(default_factory=list)
    items: List[ItemNode] = field(default_factory=list)

    def walk(self, prefix: str = "") -> Iterator[Tuple[str, Any]]:
        """(path, node) for every node below this one, parents first; the root is not listed."""
        for child in self.classes:
            path = f"{prefix}{child.name}"
            yield path, child
            yield from child.walk(path + "/")
        for item in self.items:
            yield f"{prefix}{item.name}", item

    def item_paths(self) -> Dict[str, ItemNode]:
        return {p: n for p, n in self.walk() if isinstance(n, ItemNode)}

    def class_paths(self) -> List[str]:
        return [p for p, n in self.walk() if isinstance(n, ClassNode)]

    def item_count(self) -> int:
        return len(self.items) + sum(c.item_count() for c in self.classes)


def _check_vec(values, what: str, positive: bool) -> List[float]:
    out = [float(v) for v in values]
    if len(out) != 3 or not all(math.isfinite(v) for v in out):
        raise ValueError(f"{what} must be 3 finite numbers, not {values!r}")
    if positive and not all(v > 0 for v in out):
        raise ValueError(f"{what} must be > 0 on every axis, not {out}")
    return out


def to_native(root: ClassNode) -> List[Dict[str, Any]]:
    """Node mappings for place_clutter, parents before children.

    The root's own parameters are pushed down into its top-level nodes, since
    the core's root (path "") is implicit. Raises ValueError for an item with a
    degenerate size, naming its path.
    """
    nodes: List[Dict[str, Any]] = []
    root_params = params_mod.to_native({k: v for k, v in root.params.items() if k != "edge_weight"})

    def with_root(p: Dict[str, Any], top: bool) -> Dict[str, Any]:
        if not top or not root_params:
            return p
        merged = dict(root_params)
        pats = dict(root_params.get("patterns", {}))
        pats.update(p.get("patterns", {}))
        merged.update(p)
        if pats:
            merged["patterns"] = pats
        return merged

    for path, node in root.walk():
        top = "/" not in path
        entry: Dict[str, Any] = {"path": path}
        entry.update(with_root(params_mod.to_native(node.params), top))
        if isinstance(node, ItemNode):
            entry["item"] = True
            entry["size"] = _check_vec(node.size, f"library item {path!r}: size", True)
            entry["centre_offset"] = _check_vec(node.centre_offset, f"library item {path!r}: centre_offset", False)
            if node.hull is not None and len(node.hull) >= 4:
                entry["hull"] = [[float(c) for c in p] for p in node.hull]
            if node.mesh is not None:
                entry["mesh_vertices"], entry["mesh_triangles"] = node.mesh
        else:
            entry["item"] = False
        nodes.append(entry)
    if not any(n["item"] for n in nodes):
        raise ValueError("the clutter library holds no items (no mesh objects or model files)")
    return nodes
