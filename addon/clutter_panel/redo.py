"""Redo what is selected: place the selected clutter items (or one region's) again, keeping every
other item exactly where it is.

The other items of the output collection go to the core as fixed clutter (``place_clutter``'s
``fixed``): they are placed items of its physics world before it places anything, so the new
items rest on them and never cut into them, carry rules included, while the regions, their
clearance and visibility are measured without them, as for the first run (were they furniture,
a desk's clearance would end at the first book on it). The items go back to their own regions
with their own library items: one core call per (region, item), with every other region switched
off by an override and the region's composition that item alone. Each call's result is fixed for
the next. Items whose region is no region any more, or for which a call places nothing, are left as they
are (and fixed for the calls after), and said so; when a call places some of its items, the rest
were not fixed while it ran, so they are removed, and said so.

Everything runs on the main thread, inside :func:`scene_state.kept`; the new objects take the old
ones' place in the selection.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Tuple

import bpy
from mathutils import Vector

from . import gathering, library_io, native, scene_state, writing
from .core import tags as core_tags
from .core.library import to_native as library_to_native

REDO_COUNT = "clutter_redo_count"  # on the output collection: each redo draws new poses
REGION_PROP = "clutter_region"
SUPPORT_GAP = 0.005  # m: an unselected item whose bottom is this near a selected one's top rested on it


@dataclass
class RedoOutcome:
    made: List = field(default_factory=list)          # the new objects
    removed: int = 0                                   # selected items taken out
    kept: List[str] = field(default_factory=list)      # selected items left as they were, with why
    rejected: List[str] = field(default_factory=list)  # core's reasons for items it could not place again
    perched: List[str] = field(default_factory=list)   # unselected items that rested on a selected one
    warnings: List[str] = field(default_factory=list)

    def summary(self) -> str:
        placed = len(self.made)
        text = f"Re-placed {placed} of {self.removed} items"
        if self.rejected:
            text += f"; {len(self.rejected)} found no new pose and were removed ({self.rejected[0]})"
        if self.kept:
            text += f"; {len(self.kept)} left as they were ({self.kept[0]})"
        if self.perched:
            text += f"; {len(self.perched)} unselected items rested on them and may now float: " \
                    + ", ".join(self.perched[:3])
        return text


def clutter_items(coll) -> List:
    return sorted((o for o in coll.objects if writing.ITEM_PROP in o.keys()), key=lambda o: o.name) if coll else []


def items_of_region(coll, key: str) -> List:
    """The output collection's items that stand on region ``key`` ("object:first_polygon")."""
    return [o for o in clutter_items(coll) if o.get(REGION_PROP) == key]


def core_matrix(obj, source) -> List[List[float]]:
    """The matrix place_clutter gave ``obj`` (its origin, with scale), undoing write_result's
    library frame: where the item is now, a manual nudge included."""
    m = obj.matrix_world @ library_io.item_frame(source).inverted()
    return [list(row) for row in m]


def _bounds(obj) -> Tuple:
    pts = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    return tuple(min(p[i] for p in pts) for i in range(3)), tuple(max(p[i] for p in pts) for i in range(3))


def rested_on(others, selected) -> List[str]:
    """Names of ``others`` whose bottom lies on a selected item's top over a shared footprint."""
    tops = [_bounds(s) for s in selected]
    out = []
    for o in others:
        lo, hi = _bounds(o)
        for slo, shi in tops:
            overlap = lo[0] < shi[0] and slo[0] < hi[0] and lo[1] < shi[1] and slo[1] < hi[1]
            if overlap and abs(lo[2] - shi[2]) <= SUPPORT_GAP:
                out.append(o.name)
                break
    return out


def redo(context, selected, props=None) -> RedoOutcome:
    """Place ``selected`` (objects of the output collection) again; see the module's docstring.
    Raises ValueError, before changing anything, when they are not clutter of the output or the
    library lacks an item they need."""
    with scene_state.kept(context.scene, context.view_layer) as snap:
        outcome = _redo(context, selected, props if props is not None else context.scene.clutter)
    # The new objects take the old ones' place in the selection that was kept.
    for obj in outcome.made:
        obj.select_set(True, view_layer=context.view_layer)
    if outcome.made and context.view_layer.objects.active is None and snap["active_object"] is not None:
        context.view_layer.objects.active = outcome.made[0]
    return outcome


def _redo(context, selected, props) -> RedoOutcome:
    scene, view_layer = context.scene, context.view_layer
    settings = props.to_settings().check()
    coll = writing.output_collection(scene, props, create=False)
    items = clutter_items(coll)
    chosen = [o for o in selected if o in items]
    if not chosen:
        raise ValueError("nothing to redo: select clutter items of the output collection "
                         f"({coll.name if coll else writing.OUTPUT_NAME})")
    cn = native.load()
    lib, _ = gathering.library_collection(props, create=False)
    if lib is None:
        raise ValueError("the library is not in the scene (import the folder with Augment first)")
    depsgraph = context.evaluated_depsgraph_get()
    tree, sources = library_io.from_collection(lib, depsgraph)
    library = library_to_native(tree)
    missing = sorted({o[writing.ITEM_PROP] for o in items} - set(sources))
    if missing:
        raise ValueError(f"the library has no item {missing[0]!r} any more, which clutter of the output uses")
    furniture, obstacles = gathering.gather_furniture(scene, view_layer, props, lib)
    if not furniture:
        raise ValueError("no furniture: no visible mesh outside the library and the output")
    warnings: List[str] = []
    tags = gathering.gather_tags(scene, props, furniture, library, warnings)
    objects = gathering.export_scene(furniture, obstacles, depsgraph)
    fixed = [{"item_path": o[writing.ITEM_PROP], "matrix": core_matrix(o, sources[o[writing.ITEM_PROP]])}
             for o in items if o not in chosen]
    # One region at a time, so visibility decides nothing: the region held these items before.
    kwargs = settings.placement_kwargs()
    kwargs.pop("count", None), kwargs.pop("volume", None)
    kwargs["visibility_threshold"] = 0.0
    analysis_kwargs = dict(settings.analysis_kwargs(), visibility_threshold=0.0)

    outcome = RedoOutcome(warnings=warnings)
    outcome.perched = rested_on([o for o in items if o not in chosen], chosen)
    groups: Dict[Tuple[str, str], List] = {}
    for obj in chosen:
        groups.setdefault((str(obj.get(REGION_PROP, "")), obj[writing.ITEM_PROP]), []).append(obj)
    count = int(coll.get(REDO_COUNT, 0)) + 1
    next_index = 1 + max((int(o.get("clutter_index", -1)) for o in items), default=-1)
    placed: List = []
    redone: List = []
    for g, ((key, item_path), objs) in enumerate(sorted(groups.items())):
        try:
            region = core_tags.parse_region_key(key)
        except ValueError:
            region = None
        # The regions of the call's own analysis (its seed draws the rays), so that every one but
        # this is switched off: with another seed's, a region kept only by this draw took items.
        # The seed is the core's stream for this group of this redo of the run's seed.
        seed = cn.derive_seed(cn.derive_seed(settings.seed, count), g)
        analysis = cn.analyse_scene(objects, tags=tags, library=library, **dict(analysis_kwargs, seed=seed))
        regions = [r.id for r in analysis.regions]
        if region not in regions:
            outcome.kept += [f"{o.name}: its region {key or '(none)'} is no region now" for o in objs]
            fixed += [{"item_path": item_path, "matrix": core_matrix(o, sources[item_path])} for o in objs]
            continue
        overrides = [core_tags.make_override(region[0], region[1], True, {item_path: 1.0})]
        overrides += [core_tags.make_override(r[0], r[1], False) for r in regions if r != region]
        result = cn.place_clutter(objects, library, core_tags.make_tags(tags["default"], tags["objects"], overrides),
                                  count=len(objs), fixed=fixed, **dict(kwargs, seed=seed))
        # Every item asked for and not placed is named: by its region's drop reason (the item alone
        # may not fit a region that its class's other items made worth keeping), the core's
        # reasons, else its warnings (a count capped at what the region holds has no record).
        reasons = [f"{key}: {r.drop_reason}" for r in result.analysis.dropped if tuple(r.id) == region]
        reasons = reasons + [r.reason for r in result.rejected] + list(result.warnings) or ["no reason given"]
        if not result.placed:  # none placed: they stay as they are, and fixed for the next calls
            outcome.kept += [f"{o.name}: {reasons[0]}" for o in objs]
            fixed += [{"item_path": item_path, "matrix": core_matrix(o, sources[item_path])} for o in objs]
            continue
        outcome.rejected += [reasons[min(i, len(reasons) - 1)] for i in range(len(objs) - len(result.placed))]
        outcome.warnings += list(result.warnings)
        redone += objs
        for p in result.placed:
            fixed.append({"item_path": p.item_path, "matrix": [list(row) for row in p.matrix]})
            placed.append((p, seed))
    # Only now, every core call done, is the scene changed.
    outcome.removed = len(redone)
    for obj in redone:
        bpy.data.objects.remove(obj)
    for i, (p, seed) in enumerate(placed):
        outcome.made.append(writing.write_item(p, coll, sources, seed, next_index + i))
    coll[REDO_COUNT] = count
    return outcome
