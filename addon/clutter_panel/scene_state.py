"""The user's scene settings, kept across what the add-on does.

Importers change more than they import: Blender 3.4's glTF importer switches
Workbench to Eevee, clears the active object and selects what it made.
:func:`snapshot` records every plain setting of the scene's render, display,
colour management, units, Eevee and Cycles blocks, the scene's own frame,
camera and world, the 3D cursor, and the view layer's active object,
selection and active collection; :func:`restore` puts back whatever changed;
:func:`kept` does both around a block. :func:`settings_hash` is what the
tests compare.
"""

from __future__ import annotations

import contextlib
import hashlib
from typing import Any, Dict, Tuple

import bpy

# (name, path from the scene): the blocks of settings that are kept.
BLOCKS: Tuple[Tuple[str, str], ...] = (
    ("scene", ""),
    ("render", "render"),
    ("image_settings", "render.image_settings"),
    ("display", "display"),
    ("shading", "display.shading"),
    ("view_settings", "view_settings"),
    ("display_settings", "display_settings"),
    ("unit_settings", "unit_settings"),
    ("eevee", "eevee"),
    ("cycles", "cycles"),
    ("cursor", "cursor"),
)
# Pointers of the scene kept by name (other pointers and collections are data, not settings).
SCENE_POINTERS = ("camera", "world")
# Not settings, or (Cycles' denoiser without OpenImageDenoise) a value that warns on every read.
_SKIP = {"rna_type", "name", "name_full", "is_evaluated", "original", "users", "session_uid", "frame_float",
         "denoiser", "preview_denoiser"}


def _resolve(scene, path: str):
    block = scene
    for part in path.split(".") if path else ():
        block = getattr(block, part, None)
        if block is None:
            return None
    return block


def _plain(value: Any) -> Any:
    if isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, set):
        return tuple(sorted(value))
    try:
        return tuple(value)
    except TypeError:
        return None


def _block_values(block) -> Dict[str, Any]:
    values = {}
    for prop in block.bl_rna.properties:
        name = prop.identifier
        if name in _SKIP or prop.is_readonly or prop.type in ("POINTER", "COLLECTION"):
            continue
        try:
            value = _plain(getattr(block, name))
        except (AttributeError, RuntimeError):
            continue
        if value is not None:
            values[name] = value
    return values


def snapshot(scene=None, view_layer=None) -> Dict[str, Any]:
    """Every kept setting of ``scene`` and ``view_layer`` (default: the context's)."""
    scene = scene or bpy.context.scene
    view_layer = view_layer or bpy.context.view_layer
    snap: Dict[str, Any] = {"scene": scene.name}
    for name, path in BLOCKS:
        block = _resolve(scene, path)
        if block is not None:
            snap[name] = _block_values(block)
    for name in SCENE_POINTERS:
        block = getattr(scene, name)
        snap["pointer_" + name] = block.name if block is not None else None
    active = view_layer.objects.active
    snap["active_object"] = active.name if active is not None else None
    snap["selected"] = tuple(sorted(o.name for o in view_layer.objects
                                    if o is not None and o.select_get(view_layer=view_layer)))
    snap["active_collection"] = view_layer.active_layer_collection.name
    return snap


def _find_layer_collection(layer_collection, name):
    if layer_collection.name == name:
        return layer_collection
    for child in layer_collection.children:
        found = _find_layer_collection(child, name)
        if found is not None:
            return found
    return None


def restore(snap: Dict[str, Any], scene=None, view_layer=None) -> None:
    """Put back every kept setting that differs from ``snap``; objects gone since stay gone."""
    scene = scene or bpy.context.scene
    view_layer = view_layer or bpy.context.view_layer
    for name, path in BLOCKS:
        block = _resolve(scene, path)
        if block is None or name not in snap:
            continue
        for prop, value in snap[name].items():
            try:
                if _plain(getattr(block, prop)) != value:
                    setattr(block, prop, set(value) if isinstance(getattr(block, prop), set) else value)
            except (AttributeError, TypeError, ValueError, RuntimeError):
                pass  # a setting that cannot be set back (read-only in this context) is left
    for name in SCENE_POINTERS:
        wanted = snap.get("pointer_" + name)
        table = bpy.data.objects if name == "camera" else bpy.data.worlds
        block = table.get(wanted) if wanted else None
        if getattr(scene, name) != block:
            setattr(scene, name, block)
    selected = set(snap["selected"])
    for obj in view_layer.objects:
        if obj is None:  # a base whose object was just removed, before the layer resyncs
            continue
        want = obj.name in selected
        if obj.select_get(view_layer=view_layer) != want:
            try:
                obj.select_set(want, view_layer=view_layer)
            except RuntimeError:
                pass
    wanted = snap["active_object"]
    view_layer.objects.active = view_layer.objects.get(wanted) if wanted else None
    if view_layer.active_layer_collection.name != snap["active_collection"]:
        found = _find_layer_collection(view_layer.layer_collection, snap["active_collection"])
        if found is not None:
            view_layer.active_layer_collection = found


@contextlib.contextmanager
def kept(scene=None, view_layer=None):
    """Run a block and put the scene's settings back as they were, whatever the block did."""
    scene = scene or bpy.context.scene
    view_layer = view_layer or bpy.context.view_layer
    snap = snapshot(scene, view_layer)
    try:
        yield snap
    finally:
        restore(snap, scene, view_layer)


def settings_hash(scene=None, view_layer=None) -> str:
    """A hash of everything :func:`snapshot` keeps."""
    return hashlib.sha256(repr(sorted(snapshot(scene, view_layer).items())).encode()).hexdigest()
