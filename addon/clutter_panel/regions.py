"""Find Regions and the panel's region list: analyse the furniture, list its regions with their
weights and the capacity, and build the preview (main thread)."""

from __future__ import annotations

from typing import Dict, List, Optional

from . import library_io, native, preview, scene_state
from .core import capacity as core_capacity
from .core import reasons as core_reasons
from .core.library import to_native as library_to_native
from .gathering import export_scene, gather_furniture, gather_tags, library_collection, library_key


def find_regions(context, props=None, build_preview: bool = True, warnings: Optional[List[str]] = None):
    """Analyse the furniture, fill the panel's region list and build the preview.

    Returns (analysis, preview object or None). Reads furniture, never writes it; the scene's
    settings, active object and selection are kept.
    """
    with scene_state.kept(context.scene, context.view_layer):
        return _find_regions(context, props, build_preview, warnings)


def _find_regions(context, props, build_preview, warnings):
    scene = context.scene
    props = props if props is not None else scene.clutter
    settings = props.to_settings().check()
    cn = native.load()
    warnings = warnings if warnings is not None else []
    lib = None
    try:  # a folder or catalog not yet imported is imported now, for the capacity; Augment reuses it
        lib, _ = library_collection(props, warnings)
    except ValueError:
        pass  # regions need no library
    except (ImportError, RuntimeError) as exc:
        warnings.append(f"the library could not be read, so no capacity is shown: {exc}")
    furniture, obstacles = gather_furniture(scene, context.view_layer, props, lib)
    if not furniture:
        raise ValueError("no furniture: no visible mesh outside the library and the output")
    depsgraph = context.evaluated_depsgraph_get()
    library = None
    if lib is not None:  # Augment drops the regions no item of the library fits on: so do these
        tree, _ = library_io.from_collection(lib, depsgraph)
        if tree.item_count():
            library = library_to_native(tree)
    tags = gather_tags(scene, props, furniture, library, warnings)
    exported = export_scene(furniture, obstacles, depsgraph)
    # With the tags the core weighs as Augment does: F_A, then region overrides.
    analysis = cn.analyse_scene(exported, tags=tags, library=library, **settings.analysis_kwargs())
    warnings += list(analysis.warnings)
    return analysis, _show_regions(scene, props, settings, analysis, exported, build_preview)


def show_regions(context, props, settings, analysis, exported, build_preview: bool = True):
    """Fill the panel's region list (and the preview) from an analysis already made, such as an
    Augment result's: what Find Regions shows, without analysing again. ``exported`` are the
    objects it was made of, as export_scene gives them. Returns the preview object or None."""
    with scene_state.kept(context.scene, context.view_layer):
        return _show_regions(context.scene, props, settings, analysis, exported, build_preview)


def _show_regions(scene, props, settings, analysis, exported, build_preview):
    props.regions.clear()
    rows = []
    obstacle_names = {o["name"] for o in exported if o["attraction"] == 0.0}  # as export_scene marks them
    floor = float(analysis.floor_level)
    for r, dropped in [(r, False) for r in analysis.regions] + [(r, True) for r in analysis.dropped]:
        if dropped and r.object_name in obstacle_names:
            continue  # floors and walls are not furniture; do not list them
        row = props.regions.add()
        row.object_name = r.object_name
        row.first_polygon = int(r.first_polygon)
        row.area = float(r.area)
        row.visibility = float(r.visibility) if r.visibility == r.visibility else -1.0
        row.clearance = float(r.clearance) if r.clearance == r.clearance else -1.0
        row.weight = float(r.weight)
        row.height = float(r.centroid[2]) - floor
        row.dropped = dropped
        row.drop_reason = core_reasons.readable(r.drop_reason or "", settings.scene_scale)
        rows.append((r.object_name, int(r.first_polygon), list(r.polygons), row.weight, dropped))
    _number_levels(props.regions)
    props.region_index = 0
    props.capacity = -1 if analysis.capacity is None else analysis.capacity  # the count Augment caps at
    props.capacity_library = library_key(props)
    refresh_region_summary(props)
    return preview.build(scene, exported, rows, preview.LIFT * settings.scene_scale) if build_preview else None


def known_capacity(props) -> Optional[int]:
    """The items the listed regions hold side by side, or None when not known (no library measured)."""
    return None if props.capacity < 0 else props.capacity


def refresh_region_summary(props, library_changed: bool = False) -> None:
    """The panel's line on the listed regions; a library changed since Find Regions has no capacity yet."""
    if library_changed:
        props.capacity = -1
    kept = [r for r in props.regions if not r.dropped]
    text = core_capacity.summary(len(kept), len(props.regions) - len(kept), sum(r.area for r in kept),
                                 known_capacity(props))
    props.region_summary = text + (core_capacity.LIBRARY_CHANGED if library_changed else "")


def _number_levels(rows) -> None:
    """Number each object's regions bottom to top (level 1 the lowest), for the list's names."""
    by_object: Dict[str, List] = {}
    for row in rows:
        by_object.setdefault(row.object_name, []).append(row)
    for same in by_object.values():
        for level, row in enumerate(sorted(same, key=lambda r: (r.height, r.first_polygon)), start=1):
            row.level = level
            row.levels = len(same)
