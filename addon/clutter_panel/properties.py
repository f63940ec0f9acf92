"""Settings and tags as Blender properties.

* ``Scene.clutter`` (:class:`ClutterSettings`): pickers, amount, analysis and
  GA settings, the global composition, the last region list and run state.
* ``Collection.clutter_tag`` and ``Object.clutter_tag`` (:class:`ClutterTag`):
  the furniture tag of a collection, and an object's override of it.
* ``Object.clutter_regions``: per-region overrides on a furniture object,
  keyed by the region's stable id (its lowest polygon), so they survive a
  re-run of Find Regions.

Every property is removed again in :func:`unregister`.
"""

from __future__ import annotations

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    EnumProperty,
    FloatProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from .core.settings import Settings

HELP = Settings.HELP
_D = Settings()


class ClutterCompositionRow(bpy.types.PropertyGroup):
    class_path: StringProperty(
        name="Class", description="Library class path, e.g. stationery/books (empty: the whole library)"
    )
    weight: FloatProperty(name="Weight", description="Share of this class (normalised over the rows)",
                          default=1.0, min=0.0, soft_max=1.0)


class ClutterTag(bpy.types.PropertyGroup):
    use: BoolProperty(
        name="Tagged",
        description="On a collection: its objects use this tag. On an object: override its collection's tag",
        default=False,
    )
    composition: CollectionProperty(type=ClutterCompositionRow)
    composition_index: IntProperty(default=0)
    attraction: FloatProperty(name="F_A", description="Attraction: scales the weight of this furniture's regions",
                              default=1.0, min=0.0, soft_max=4.0)
    neatness: FloatProperty(name="F_N", description="Neatness of the clutter placed on this furniture",
                            default=1.0, min=0.0, max=1.0)


class ClutterRegionOverride(bpy.types.PropertyGroup):
    polygon: IntProperty(name="First polygon", description="The region's stable id within its object")
    enabled: BoolProperty(name="Enabled", default=True)
    weight_scale: FloatProperty(name="Weight scale", default=1.0, min=0.0, soft_max=4.0)
    use_composition: BoolProperty(name="Override composition", default=False)
    composition: CollectionProperty(type=ClutterCompositionRow)
    composition_index: IntProperty(default=0)


def find_override(obj, polygon, create=False):
    """The override of region (obj, polygon) stored on the object, or None."""
    if obj is None:
        return None
    for o in obj.clutter_regions:
        if o.polygon == polygon:
            return o
    if create:
        o = obj.clutter_regions.add()
        o.polygon = polygon
        return o
    return None


def _row_override(row, create=False):
    obj = bpy.data.objects.get(row.object_name)
    return find_override(obj, row.first_polygon, create)


def _get_enabled(self):
    o = _row_override(self)
    return True if o is None else bool(o.enabled)


def _set_enabled(self, value):
    o = _row_override(self, create=not value)
    if o is not None:
        o.enabled = bool(value)


class ClutterRegionRow(bpy.types.PropertyGroup):
    """One region of the last Find Regions run (display only; overrides live on the object)."""
    object_name: StringProperty(name="Object")
    first_polygon: IntProperty(name="First polygon")
    area: FloatProperty(name="Area")
    visibility: FloatProperty(name="Visibility")
    clearance: FloatProperty(name="Clearance")
    weight: FloatProperty(name="Weight")
    dropped: BoolProperty(name="Dropped")
    drop_reason: StringProperty(name="Drop reason")
    enabled: BoolProperty(name="Enabled", description="Use this region (stored on the furniture object)",
                          get=_get_enabled, set=_set_enabled)


def _amount_items():
    return [("COUNT", "Count", HELP["count"]), ("VOLUME", "Volume", HELP["volume"])]


class ClutterSettings(bpy.types.PropertyGroup):
    library_source: EnumProperty(
        name="Library",
        items=[("COLLECTION", "Collection", "A collection tree: child collections are classes, objects are items"),
               ("FOLDER", "Folder", "A folder: sub-folders are classes, model files are items")],
        default="COLLECTION",
    )
    library_collection: PointerProperty(name="Library collection", type=bpy.types.Collection)
    library_folder: StringProperty(name="Library folder", subtype="DIR_PATH")
    furniture_collection: PointerProperty(
        name="Furniture", type=bpy.types.Collection,
        description="Furniture: every mesh in this collection and its children. "
                    "Empty: all visible meshes outside the library and the output",
    )
    output_collection: PointerProperty(
        name="Output", type=bpy.types.Collection,
        description="Generated clutter goes here (created as 'Clutter' when empty); a re-run replaces it",
    )

    amount_mode: EnumProperty(name="Amount", items=_amount_items(), default="COUNT")
    count: IntProperty(name="Count", description=HELP["count"], default=_D.count, min=0, soft_max=500)
    volume: FloatProperty(name="Volume", description=HELP["volume"], default=_D.volume, min=0.0,
                          precision=4, step=0.1)
    seed: IntProperty(name="Seed", description=HELP["seed"], default=_D.seed, min=0)

    phi_degrees: FloatProperty(name="Phi", description=HELP["phi_degrees"], default=_D.phi_degrees,
                               min=0.01, max=89.99)
    min_area: FloatProperty(name="Min Area", description=HELP["min_area"], default=_D.min_area, min=0.0,
                            precision=4, step=0.1)
    scene_scale: FloatProperty(name="Scene Scale", description=HELP["scene_scale"], default=_D.scene_scale,
                               min=1e-6, soft_max=1000.0)
    visibility_rays: IntProperty(name="Visibility Rays", description=HELP["visibility_rays"],
                                 default=_D.visibility_rays, min=0, soft_max=1024)
    visibility_threshold: FloatProperty(name="Visibility Threshold", description=HELP["visibility_threshold"],
                                        default=_D.visibility_threshold, min=0.0, max=1.0)
    visibility_use: EnumProperty(
        name="Visibility", description=HELP["visibility_use"],
        items=[("auto", "Auto", "Weight from 64 rays on, else only dismiss"),
               ("dismiss", "Dismiss", "Visibility only dismisses regions"),
               ("weight", "Weight", "Visibility also scales the weight")],
        default=_D.visibility_use,
    )
    hemisphere: EnumProperty(
        name="Hemisphere", description=HELP["hemisphere"],
        items=[("local", "Local", "The smallest hemisphere enclosing the region"),
               ("furniture", "Furniture", "Enclosing the region's furniture"),
               ("scene", "Scene", "Enclosing the whole scene")],
        default=_D.hemisphere,
    )
    clearance_rays: IntProperty(name="Clearance Rays", description=HELP["clearance_rays"],
                                default=_D.clearance_rays, min=0, soft_max=256)
    floor_regions: BoolProperty(name="Floor Regions", description=HELP["floor_regions"], default=_D.floor_regions)
    min_height_above_floor: FloatProperty(name="Min Height Above Floor", description=HELP["min_height_above_floor"],
                                          default=_D.min_height_above_floor, min=0.0, soft_max=1.0, precision=3)
    population_min: IntProperty(name="Population Min", description=HELP["population_min"],
                                default=_D.population_min, min=1)
    population_max: IntProperty(name="Population Max", description=HELP["population_max"],
                                default=_D.population_max, min=1)
    generations_min: IntProperty(name="Generations Min", description=HELP["generations_min"],
                                 default=_D.generations_min, min=1)
    generations_max: IntProperty(name="Generations Max", description=HELP["generations_max"],
                                 default=_D.generations_max, min=1)
    collision_shape: EnumProperty(
        name="Collision", description=HELP["collision_shape"],
        items=[("auto", "Auto", "Follows each item: a box where it fills its box, a cylinder where it is round, "
                         "its convex hull otherwise"),
               ("box", "Box", "Bounding box"), ("hull", "Convex Hull", "Convex hull of the item's mesh")],
        default=_D.collision_shape,
    )
    threads: IntProperty(name="Threads", description=HELP["threads"], default=_D.threads, min=0, max=1024, soft_max=64)

    default_composition: CollectionProperty(type=ClutterCompositionRow)
    default_composition_index: IntProperty(default=0)

    regions: CollectionProperty(type=ClutterRegionRow)
    region_index: IntProperty(default=0)

    running: BoolProperty(default=False, options={"SKIP_SAVE"})
    progress: FloatProperty(default=0.0, min=0.0, max=1.0, subtype="FACTOR", options={"SKIP_SAVE"})
    status: StringProperty(default="", options={"SKIP_SAVE"})
    last_summary: StringProperty(name="Last run", default="")

    def to_settings(self) -> Settings:
        """The bpy-free settings record of these properties."""
        return Settings(
            amount_mode=self.amount_mode.lower(),
            count=int(self.count),
            volume=float(self.volume),
            seed=int(self.seed),
            phi_degrees=float(self.phi_degrees),
            min_area=float(self.min_area),
            scene_scale=float(self.scene_scale),
            visibility_rays=int(self.visibility_rays),
            visibility_threshold=float(self.visibility_threshold),
            visibility_use=self.visibility_use,
            hemisphere=self.hemisphere,
            clearance_rays=int(self.clearance_rays),
            floor_regions=bool(self.floor_regions),
            min_height_above_floor=float(self.min_height_above_floor),
            population_min=int(self.population_min),
            population_max=int(self.population_max),
            generations_min=int(self.generations_min),
            generations_max=int(self.generations_max),
            collision_shape=self.collision_shape,
            threads=int(self.threads),
        )

    def from_settings(self, s: Settings) -> None:
        for name, value in s.to_dict().items():
            if name == "amount_mode":
                value = value.upper()
            setattr(self, name, value)


CLASSES = (
    ClutterCompositionRow,
    ClutterTag,
    ClutterRegionOverride,
    ClutterRegionRow,
    ClutterSettings,
)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.clutter = PointerProperty(type=ClutterSettings)
    bpy.types.Collection.clutter_tag = PointerProperty(type=ClutterTag)
    bpy.types.Object.clutter_tag = PointerProperty(type=ClutterTag)
    bpy.types.Object.clutter_regions = CollectionProperty(type=ClutterRegionOverride)


def unregister():
    del bpy.types.Object.clutter_regions
    del bpy.types.Object.clutter_tag
    del bpy.types.Collection.clutter_tag
    del bpy.types.Scene.clutter
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
