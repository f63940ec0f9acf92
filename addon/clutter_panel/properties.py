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

import dataclasses
import math
from typing import Dict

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

from . import native
from .core import settings as core_settings

try:
    Settings = core_settings.Settings  # made from the core's schema, read from the compiled module
    SCHEMA = core_settings.schema()  # the settings the panel offers, in the core's order
    _CORE = core_settings.core_defaults()
except ImportError:  # no module: the add-on still registers without them, and the panel says what is wrong
    Settings, SCHEMA, _CORE = None, (), None


def _core_default(kind, name):
    """The ``default=`` of a tag's or region override's field: the core's (none without the module)."""
    return {} if _CORE is None else {"default": _CORE[kind][name]}


# The pickers' first choice. Blender takes an item with the identifier "" for a heading, which cannot be
# picked, and draws a value that matches no item blank (and warns of it on every read): so the whole
# library is "/", which no class path is (class names hold no "/"), and stands for the path "".
WHOLE = "/"


def _from_choice(identifier: str) -> str:
    return "" if identifier == WHOLE else identifier


def _class_path_items(self, context):
    """The library's class paths, for the composition rows' picker (the whole library first)."""
    from . import gathering

    paths = gathering.library_class_paths(context.scene.clutter) if context and context.scene else []
    items = [(WHOLE, "Whole Library", "Every class of the library")]
    items += [(p, p, f"The library class {p}") for p in paths]
    _class_path_items.cache = items  # Blender needs the strings kept alive while the menu is open
    return items


def _get_class_choice(self):
    for i, (path, _name, _desc) in enumerate(_class_path_items(self, bpy.context)):
        if _from_choice(path) == self.class_path:
            return i
    return 0


def _set_class_choice(self, index):
    items = _class_path_items(self, bpy.context)
    if 0 <= index < len(items):
        self.class_path = _from_choice(items[index][0])


def _catalog_items(self, context):
    """The asset library's catalogs, for the Catalog picker (the whole library first)."""
    from . import asset_catalog

    items = [(WHOLE, "Whole Library", "Every object asset of the asset library")]
    items += [(p, p, f"The catalog {p}") for p in asset_catalog.catalog_choices(self.asset_library)]
    _catalog_items.cache = items  # Blender needs the strings kept alive while the menu is open
    return items


def _get_catalog_choice(self):
    return next((i for i, item in enumerate(_catalog_items(self, bpy.context))
                 if _from_choice(item[0]) == self.asset_catalog), 0)


def _set_catalog_choice(self, index):
    items = _catalog_items(self, bpy.context)
    if 0 <= index < len(items):
        self.asset_catalog = _from_choice(items[index][0])


def variation_path(props) -> str:
    """The class path the Variation panel edits ("" the whole library)."""
    return _from_choice(props.variation_class)


class ClutterCompositionRow(bpy.types.PropertyGroup):
    class_path: StringProperty(
        name="Class", description="Library class path, such as stationery/books; empty: the whole library"
    )
    class_choice: EnumProperty(name="Class", description="Pick a class of the library",
                               items=_class_path_items, get=_get_class_choice, set=_set_class_choice)
    weight: FloatProperty(name="Share", description="This class's share of the items (the rows' shares are normalised)",
                          default=1.0, min=0.0, soft_max=1.0)


class ClutterTag(bpy.types.PropertyGroup):
    use: BoolProperty(
        name="Tagged",
        description="On a collection: its objects use this tag. On an object: override its collection's tag",
        default=False,
    )
    composition: CollectionProperty(type=ClutterCompositionRow)
    composition_index: IntProperty(name="Composition Row", description="The selected composition row", default=0)
    attraction: FloatProperty(name="Attraction",
                              description="Scales how many items this furniture's surfaces get "
                                          "(F_A; 0: none, 1: as measured)",
                              min=0.0, soft_max=4.0, **_core_default("tag", "attraction"))
    neatness: FloatProperty(name="Neatness",
                            description="How tidy the clutter on this furniture is (F_N; 0: strewn, 1: squared up)",
                            min=0.0, max=1.0, **_core_default("tag", "neatness"))


def _preview_update(self, context):
    from . import preview

    preview.refresh_from_rows(context.scene.clutter)


class ClutterRegionOverride(bpy.types.PropertyGroup):
    polygon: IntProperty(name="First Polygon", description="The region's stable id within its object")
    enabled: BoolProperty(name="Enabled", **_core_default("region_override", "enabled"))
    weight_scale: FloatProperty(name="Weight Scale", description="Multiplies this region's share of the items",
                                min=0.0, soft_max=4.0, **_core_default("region_override", "weight_scale"))
    use_composition: BoolProperty(name="Own Composition", description="Give this region its own class shares",
                                  default=False)
    composition: CollectionProperty(type=ClutterCompositionRow)
    composition_index: IntProperty(name="Composition Row", description="The selected composition row", default=0)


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


def set_tag(tag, composition: Dict[str, float], attraction: float, neatness: float):
    """Turn ``tag`` (a ClutterTag) on with this composition (class path -> share), F_A and F_N."""
    tag.use = True
    tag.composition.clear()
    for path, w in composition.items():
        row = tag.composition.add()
        row.class_path, row.weight = path, w
    tag.attraction, tag.neatness = attraction, neatness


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
    first_polygon: IntProperty(name="First Polygon")
    area: FloatProperty(name="Area")
    visibility: FloatProperty(name="Visibility")
    clearance: FloatProperty(name="Clearance")
    weight: FloatProperty(name="Weight")
    height: FloatProperty(name="Height", description="Height above the floor, in m")
    level: IntProperty(name="Level", description="1 for the object's lowest region")
    levels: IntProperty(name="Levels", description="How many regions the object has")
    dropped: BoolProperty(name="Dropped")
    drop_reason: StringProperty(name="Drop Reason")
    enabled: BoolProperty(name="Enabled",
                          description="Use this region (kept on the furniture object, so a new Find Regions keeps it)",
                          get=_get_enabled, set=_set_enabled, update=_preview_update)


def _amount_items():
    amount = core_settings.AMOUNT
    return [("COUNT", "Count", amount["count"][2]), ("VOLUME", "Volume", amount["volume"][2])]


def _user_collection(self, coll):
    """The pickers offer the user's collections: not the preview, an imported library, or clutter."""
    from . import gathering

    return gathering.internal_collection(coll) is None


def _library_collection(self, coll):
    from . import gathering

    return gathering.internal_collection(coll) in (None, "an imported folder library")


def _library_update(self, context):
    """A new library: the region summary's capacity was the old one's."""
    from . import gathering, regions

    if self.region_summary and self.capacity_library != gathering.library_key(self):
        regions.refresh_region_summary(self, library_changed=True)


def _region_index_update(self, context):
    from . import preview

    preview.highlight(context.scene.clutter)


def _amount(name, **kw):
    """The name, tooltip and default of the add-on's own setting ``name`` (core.settings.AMOUNT)."""
    default, label, text = core_settings.AMOUNT[name]
    return dict(name=label, description=text, **{"default": default, **kw})


# Decimals shown by unit: areas are small (0.01 m\u00b2).
_PRECISION = {"area": 4}
_STEP = {"area": 0.1}  # bpy's step is in hundredths: 0.001 m² a click, not its 0.03


def _bound(spec, which, inward):
    """The schema's bound ``which`` as a bpy limit: an open one moved to the next float32 inside
    (bpy holds 32-bit floats), so the property holds only values the core takes."""
    bound = spec[which]
    if bound is None or not spec[which + "_open"]:
        return {} if bound is None else {which: bound}
    import numpy  # Blender's Python has it

    return {which: float(numpy.nextafter(numpy.float32(bound), numpy.float32(inward)))}


def _setting_property(spec, field, default):
    """The bpy property of Settings field ``field`` of the schema entry ``spec``."""
    kw = dict(name=Settings.LABELS[field], description=Settings.HELP[field], default=default)
    kind = spec["type"]
    if kind == "choice":
        return EnumProperty(items=[(c["name"], c["label"], c["help"]) for c in spec["choices"]], **kw)
    if kind == "flag":
        return BoolProperty(**kw)
    kw.update(_bound(spec, "min", math.inf), **_bound(spec, "max", -math.inf))
    if kind == "real":
        return FloatProperty(precision=_PRECISION.get(spec["unit"], 3), step=_STEP.get(spec["unit"], 3), **kw)
    return IntProperty(**kw)


def _setting_properties():
    """Every Settings field of the schema as a bpy property, by its name."""
    defaults = Settings() if Settings else None
    return {field: _setting_property(spec, field, getattr(defaults, field))
            for spec in SCHEMA for field in core_settings.fields_of(spec)}


class ClutterSettings(bpy.types.PropertyGroup):
    library_source: EnumProperty(
        name="Library Source", description="Where the clutter's models come from",
        items=[("COLLECTION", "Collection", "A collection tree: child collections are classes, objects are items"),
               ("FOLDER", "Folder", "A folder: sub-folders are classes, model files are items"),
               ("CATALOG", "Catalog", "An Asset Browser catalog: catalogs below it are classes, object assets items")],
        default="COLLECTION",
        update=_library_update,
    )
    library_collection: PointerProperty(
        name="Library", type=bpy.types.Collection, poll=_library_collection,
        description="The clutter's models: child collections are classes, their mesh objects the items",
        update=_library_update,
    )
    library_folder: StringProperty(
        name="Folder", subtype="DIR_PATH",
        description="A folder of models: sub-folders are classes, .glb .obj .ply .stl .blend files the items",
        update=_library_update,
    )
    asset_library: StringProperty(
        name="Assets", subtype="DIR_PATH",
        description="An asset library: a folder of .blend files with its blender_assets.cats.txt "
                    "(as in Preferences > File Paths > Asset Libraries). Empty: this file's own assets, "
                    "with the catalogs of the asset library it is saved in",
        update=_library_update,
    )
    asset_catalog: StringProperty(
        name="Catalog", description="The catalog whose object assets are the clutter, such as Clutter; "
                                    "its sub-catalogs are the classes. Empty: the whole library",
        update=_library_update,
    )
    asset_catalog_choice: EnumProperty(name="Catalog", description="Pick a catalog of the asset library",
                                       items=_catalog_items, get=_get_catalog_choice, set=_set_catalog_choice)
    furniture_collection: PointerProperty(
        name="Furniture", type=bpy.types.Collection, poll=_user_collection,
        description="What gets clutter: every mesh in this collection and its children. "
                    "Empty: every visible mesh outside the library and the output",
    )
    output_collection: PointerProperty(
        name="Output", type=bpy.types.Collection, poll=_user_collection,
        description="Where the clutter goes (made as 'Clutter' when empty); a new run replaces what it holds",
    )

    # The core's settings are added from its schema below the class.
    amount_mode: EnumProperty(**_amount("amount_mode", items=_amount_items(), default="COUNT"))
    count: IntProperty(min=0, soft_max=500, **_amount("count"))
    volume: FloatProperty(min=0.0, precision=4, step=0.1, **_amount("volume"))

    variation_class: EnumProperty(name="Class", items=_class_path_items,
                                  description="The library class whose scale and yaw ranges the Variation panel edits")

    default_composition: CollectionProperty(type=ClutterCompositionRow)
    default_composition_index: IntProperty(name="Composition Row", description="The selected composition row",
                                           default=0)

    regions: CollectionProperty(type=ClutterRegionRow)
    region_index: IntProperty(name="Region", description="The selected region, outlined in the viewport",
                              default=0, update=_region_index_update)
    region_summary: StringProperty(name="Regions", default="", description="What the last Find Regions found")
    capacity: IntProperty(name="Capacity", default=-1,
                          description="Items the kept regions hold side by side (-1: not known, no library)")
    capacity_library: StringProperty(name="Capacity Library", default="",
                                     description="The library the capacity was measured with (see library_key)")

    running: BoolProperty(default=False, options={"SKIP_SAVE"})
    progress: FloatProperty(name="Progress", default=0.0, min=0.0, max=1.0, subtype="FACTOR", options={"SKIP_SAVE"})
    progress_percent: FloatProperty(name="Progress", subtype="PERCENTAGE", min=0.0, max=100.0, precision=0,
                                    get=lambda self: 100.0 * self.progress, set=lambda self, value: None,
                                    description="How far the run is")  # a setter: read-only bars are drawn dim
    status: StringProperty(default="", options={"SKIP_SAVE"}, description="The run's stage")
    last_summary: StringProperty(name="Last Run", default="")
    last_warnings: StringProperty(name="Warnings", default="",
                                  description="The last run's warnings, one a line, shown until the next run")

    def to_settings(self) -> Settings:
        """The bpy-free settings record of these properties."""
        if Settings is None:  # no compiled module: the loader says why
            native.load()
        values = {f.name: f.type(getattr(self, f.name)) for f in dataclasses.fields(Settings)}
        return Settings(**dict(values, amount_mode=self.amount_mode.lower()))

    def from_settings(self, settings) -> None:
        """Sets these properties from a settings record (to_settings' inverse, in 32-bit floats)."""
        for f in dataclasses.fields(Settings):
            value = getattr(settings, f.name)
            setattr(self, f.name, value.upper() if f.name == "amount_mode" else value)


ClutterSettings.__annotations__.update(_setting_properties())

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
