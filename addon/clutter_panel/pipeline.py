"""What Find Regions, Augment and the CLI share: gathering, marshalling, writing.

Everything here runs on the main thread, except :meth:`AugmentJob.run`,
which only calls the native module on prepared arrays (no bpy).
"""

from __future__ import annotations

import threading
import time
from typing import Any, Dict, List, Optional, Set, Tuple

import bpy
from mathutils import Matrix

from . import asset_catalog, library_io, native, preview, scene_io, scene_state
from .core import capacity as core_capacity
from .core import reasons as core_reasons
from .core import report as core_report
from .core import tags as core_tags
from .core.library import to_native as library_to_native
from .core.settings import Settings

OUTPUT_NAME = "Clutter"
ITEM_PROP = "clutter_item"  # marks generated objects; value is the class path of the item


# --------------------------------------------------------------------------
# gathering


def library_collection(props, warnings: Optional[List[str]] = None, create: bool = True):
    """(collection, created) of the library the settings name; folder libraries are imported."""
    return library_io.drain(library_collection_steps(props, warnings, create))


def library_collection_steps(props, warnings: Optional[List[str]] = None, create: bool = True):
    """:func:`library_collection` as a generator that yields (files done, files) while a folder
    library is imported (see :func:`library_io.import_folder_steps`), and returns its result."""
    if props.library_source == "FOLDER":
        folder = bpy.path.abspath(props.library_folder) if props.library_folder else ""
        if not folder:
            raise ValueError("no library folder is set")
        found = library_io.find_imported(folder)
        if found is not None or not create:
            return found, False
        coll = yield from library_io.import_folder_steps(folder, warnings=warnings)
        return coll, True
    if props.library_source == "CATALOG":
        found = asset_catalog.find_imported(props.asset_library, props.asset_catalog)
        if found is not None or not create:
            return found, False
        coll = yield from asset_catalog.import_catalog_steps(props.asset_library, props.asset_catalog, warnings)
        return coll, True
    if props.library_collection is None:
        raise ValueError("no library collection is set")
    return props.library_collection, False


def library_class_paths(props) -> List[str]:
    """The class paths of the library the settings name, for the composition pickers ([] when
    there is none yet: a folder not imported, no collection)."""
    try:
        lib, _ = library_collection(props, create=False)
    except ValueError:
        return []
    if lib is None:
        return []
    paths: List[str] = []

    def walk(coll, prefix):
        for child in sorted(coll.children, key=library_io.class_name):
            if internal_collection(child) == "the region preview":
                continue
            path = prefix + library_io.class_name(child)
            paths.append(path)
            walk(child, path + "/")

    walk(lib, "")
    return paths


def class_collection(props, path: str):
    """The collection of library class ``path`` ("" the library's own), or None when the library
    is not there yet (a folder not imported) or has no such class."""
    try:
        coll, _ = library_collection(props, create=False)
    except ValueError:
        return None
    for name in [p for p in path.split("/") if p]:
        if coll is None:
            return None
        coll = next((c for c in coll.children if library_io.class_name(c) == name), None)
    return coll


def _all_objects(coll) -> Set:
    return set(coll.all_objects) if coll is not None else set()


def excluded_objects(scene, props, library=None) -> Set:
    out = set()
    out |= _all_objects(library if library is not None else props.library_collection)
    if props.library_source == "FOLDER" and props.library_folder:
        out |= _all_objects(library_io.find_imported(bpy.path.abspath(props.library_folder)))
    out |= _all_objects(output_collection(scene, props, create=False))
    for coll in bpy.data.collections:
        if coll.get(preview.MARK) or coll.get(asset_catalog.CATALOG_PROP):
            out |= _all_objects(coll)
    out |= {o for o in bpy.data.objects if ITEM_PROP in o.keys() or o.get(preview.MARK)}
    return out


def internal_collection(coll) -> Optional[str]:
    """Why ``coll`` is the add-on's own and not the user's (the preview, an imported folder
    library, generated clutter), or None. The pickers offer no such collection as furniture."""
    if coll.get(preview.MARK):
        return "the region preview"
    if coll.get(library_io.LIBRARY_PROP):
        return "an imported folder library"
    if coll.get(asset_catalog.CATALOG_PROP):
        return "an imported asset catalog"
    if any(ITEM_PROP in o.keys() for o in coll.objects):
        return "generated clutter"
    return None


def gather_furniture(scene, view_layer, props, library=None) -> Tuple[List, List]:
    """(furniture, obstacles): furniture gets regions; obstacles only block rays and items."""
    skip = excluded_objects(scene, props, library)
    visible = [o for o in scene.objects if o.type in scene_io.MESH_LIKE_TYPES and o.visible_get(view_layer=view_layer)
               and o not in skip]
    if props.furniture_collection is not None:
        chosen = _all_objects(props.furniture_collection)
        furniture = [o for o in visible if o in chosen]
        obstacles = [o for o in visible if o not in chosen]
    else:
        furniture, obstacles = visible, []
    furniture.sort(key=lambda o: o.name)
    obstacles.sort(key=lambda o: o.name)
    return furniture, obstacles


def _parents(scene) -> Dict:
    parent = {}

    def walk(coll):
        for child in coll.children:
            parent.setdefault(child, coll)
            walk(child)

    walk(scene.collection)
    return parent


def _tag_dict(tag, where: str, library, warnings) -> Dict[str, Any]:
    comp = core_tags.normalise_composition(
        [(r.class_path, r.weight) for r in tag.composition], where, library, warnings)
    return core_tags.make_tag(comp, tag.attraction, tag.neatness, where)


def tag_source(obj, scene, parents=None):
    """The ClutterTag that applies to ``obj`` (its override, or its nearest tagged collection), or None."""
    if obj.clutter_tag.use:
        return obj.clutter_tag, f"object {obj.name!r}"
    parents = parents if parents is not None else _parents(scene)
    for coll in obj.users_collection:
        c = coll
        while c is not None:
            if c.clutter_tag.use:
                return c.clutter_tag, f"collection {c.name!r}"
            c = parents.get(c)
    return None, None


def gather_tags(scene, props, furniture, library=None, warnings=None) -> Dict[str, Any]:
    """place_clutter's tags: the global default, each tagged furniture's tag, and region overrides,
    their compositions checked and normalised by the core against ``library`` when given."""
    parents = _parents(scene)
    default = _tag_dict_from_rows(props.default_composition, "global composition", library, warnings)
    objects = {}
    regions = []
    made = {}  # by source: a collection's tag is checked, and warned about, once for all its objects
    for obj in furniture:
        tag, where = tag_source(obj, scene, parents)
        if tag is not None:
            if where not in made:
                made[where] = _tag_dict(tag, where, library, warnings)
            objects[obj.name] = made[where]
        for o in obj.clutter_regions:
            comp = None
            if o.use_composition and len(o.composition):
                comp = core_tags.normalise_composition(
                    [(r.class_path, r.weight) for r in o.composition],
                    f"region override {core_tags.region_key(obj.name, o.polygon)}", library, warnings)
            regions.append(core_tags.make_override(obj.name, o.polygon, o.enabled, comp, o.weight_scale))
    return core_tags.make_tags(default, objects, regions)


def _tag_dict_from_rows(rows, where, library, warnings):
    comp = core_tags.normalise_composition([(r.class_path, r.weight) for r in rows], where, library, warnings)
    return core_tags.make_tag(comp, where=where)


def export_scene(furniture, obstacles, depsgraph) -> List[dict]:
    """Dicts for the native module: furniture with attraction 1, obstacles with 0.

    The tags' F_A is not in them: the core applies it, once, from the tags.
    """
    data = scene_io.export_objects(furniture, depsgraph, 1.0)
    data += scene_io.export_objects(obstacles, depsgraph, 0.0)
    return data


# --------------------------------------------------------------------------
# output


def output_collection(scene, props, create: bool = True):
    if props.output_collection is not None:
        return props.output_collection
    coll = bpy.data.collections.get(OUTPUT_NAME)
    if coll is None and create:
        coll = bpy.data.collections.new(OUTPUT_NAME)
        scene.collection.children.link(coll)
    if coll is not None and create:
        props.output_collection = coll
    return coll


def clear_output(coll) -> int:
    """Remove the generated objects of a collection; return how many."""
    if coll is None:
        return 0
    n = 0
    for obj in list(coll.objects):
        if ITEM_PROP in obj.keys():
            bpy.data.objects.remove(obj)
            n += 1
    return n


def write_result(result, coll, item_objects: Dict[str, Any], seed: int) -> List:
    """Linked duplicates of the library objects, one per placed item, in ``coll``."""
    clear_output(coll)
    return [write_item(p, coll, item_objects, seed, i) for i, p in enumerate(result.placed)]


def write_item(p, coll, item_objects: Dict[str, Any], seed: int, index: int):
    """The linked duplicate of placed item ``p`` (one of ``place_clutter``'s ``placed``) in ``coll``."""
    src = item_objects.get(p.item_path)
    if src is None:
        raise ValueError(f"placed item {p.item_path!r} is not in the library")
    obj = bpy.data.objects.new(f"{src.name}.clutter", src.data)
    obj.matrix_world = Matrix([list(row) for row in p.matrix]) @ library_io.item_frame(src)
    obj[ITEM_PROP] = p.item_path
    obj["clutter_region"] = core_tags.region_key(p.region[0], p.region[1])
    obj["clutter_batch"] = int(p.batch)
    obj["clutter_fitness"] = float(p.fitness)
    obj["clutter_index"] = index
    obj["clutter_seed"] = str(seed)  # Blender's integer properties hold 32 bits; a seed is 64
    coll.objects.link(obj)
    return obj


# --------------------------------------------------------------------------
# the job


LOST_EVERY = 0.25  # seconds between a running job's looks for what its result needs (AugmentJob.lost)
_clock = time.perf_counter


def _pointers_by_name(table: str) -> Dict[str, int]:
    """Name -> address of each block of ``bpy.data.<table>``, the first of a name as ``get`` finds
    it: one pass, where a ``get`` per name walks the table each time."""
    blocks = getattr(bpy.data, table)
    return dict(zip(reversed(blocks.keys()), reversed([b.as_pointer() for b in blocks])))


class AugmentJob:
    """One Augment run: :meth:`prepare` (main thread), :meth:`run` (any thread), :meth:`finish` (main).

    ``prepare`` reads the scene and, for a folder library not yet imported,
    imports it (:meth:`prepare_steps` does so a file at a time, for the modal
    operator); :meth:`discard` undoes exactly that, so a cancel or an error
    leaves the scene as it was. Only :meth:`finish` writes the result. The
    scene's settings, active object and selection are kept throughout.

    :attr:`progress` covers the whole run: the import (when there is one) its
    :data:`IMPORT_SHARE`, then the core's own progress, per item in placement.
    """

    IMPORT_SHARE = 0.2

    def __init__(self, context, props=None):
        self.scene = context.scene
        self.view_layer = context.view_layer
        self.props = props if props is not None else self.scene.clutter
        self.settings: Settings = self.props.to_settings()
        self.warnings: List[str] = []
        self.error: Optional[BaseException] = None
        self.result = None
        self.cancelled = False
        self.seconds = 0.0
        self.thread: Optional[threading.Thread] = None
        # run() sets it as it ends. Thread.join is no witness: a KeyboardInterrupt during join marks
        # a running thread dead (CPython issue 90882), and a process that then exits while the thread
        # is still in the native call aborts ("terminate called without an active exception").
        self._finished = threading.Event()
        self.ctx = None
        self._created_library = None
        self._data_before = None
        self._import = None  # (files done, files) while a folder library is imported
        self.interrupted: Optional[str] = None  # why the run must stop (an undo, a file load), once known
        self._needs: List[Tuple[str, str, int, str]] = []  # what finish writes with: see lost()
        self._needs_checked = float("-inf")  # when lost() last looked them up

    # main thread
    def prepare(self) -> None:
        for _ in self.prepare_steps():
            pass

    def prepare_steps(self):
        """:meth:`prepare` as a generator: yields after each imported file; closing it early
        (a cancel) removes what it imported."""
        self.settings.check()
        self.cn = native.load()
        if not hasattr(self.cn, "place_clutter"):
            raise RuntimeError("the Clutter native module has no place_clutter yet: rebuild it")
        self._data_before = {k: set(getattr(bpy.data, k)) for k in ("materials", "meshes", "images", "objects")}
        steps = library_collection_steps(self.props, self.warnings)
        try:
            while True:
                try:
                    self._import = next(steps)
                except StopIteration as done:
                    lib, created = done.value
                    break
                yield self.progress
        finally:
            steps.close()  # a cancel: the import removes what it made
        if created:
            self._created_library = lib
        with scene_state.kept(self.scene, self.view_layer):
            depsgraph = bpy.context.evaluated_depsgraph_get()
            tree, self.item_objects = library_io.from_collection(lib, depsgraph)
            self.library = library_to_native(tree)
            furniture, obstacles = gather_furniture(self.scene, self.view_layer, self.props, lib)
            if not furniture:
                raise ValueError("no furniture: no visible mesh outside the library and the output")
            self.furniture_names = [o.name for o in furniture]
            self.tags = gather_tags(self.scene, self.props, furniture, self.library, self.warnings)
            self.objects = export_scene(furniture, obstacles, depsgraph)
            out = output_collection(self.scene, self.props, create=False)
        needs = [("scenes", self.scene, "the scene")]
        needs += [("objects", o, f"the furniture {o.name!r}") for o in furniture]
        needs += [("objects", o, f"the library item {o.name!r}") for o in self.item_objects.values()]
        needs += [("collections", out, f"the output collection {out.name!r}")] if out is not None else []
        # By name and address: a block deleted in the UI may leave a Python reference that is unsafe to touch.
        self._needs = [(table, b.name, b.as_pointer(), what) for table, b, what in needs]
        self.kwargs = self.settings.placement_kwargs()
        self.ctx = self.cn.Context()

    # worker thread: no bpy here
    def run(self) -> None:
        t0 = time.perf_counter()
        try:
            self.result = self.cn.place_clutter(self.objects, self.library, self.tags, context=self.ctx, **self.kwargs)
        except self.cn.Cancelled:
            self.cancelled = True
        except BaseException as exc:  # reported on the main thread
            self.error = exc
        finally:
            self.seconds = time.perf_counter() - t0
            self._finished.set()

    def interrupt(self, why: str) -> None:
        """Stop the run because the scene is about to be replaced (an undo, a redo, a file load)."""
        self.interrupted = self.interrupted or f"{why} came during the run"
        self.cancel()

    def scene_alive(self) -> bool:
        """False once an undo or a file load has freed the scene the job read (its references too)."""
        try:
            self.scene.name
        except ReferenceError:
            return False
        return True

    def lost(self, every: float = 0.0) -> Optional[str]:
        """Why the result can no longer be written (an undo; the scene, furniture, a library item or
        the output collection deleted or renamed since prepare), else None.

        With ``every``, what the result needs is looked up only when that many seconds have passed
        since the last look (the running operator asks 20 times a second); an undo, a load or a
        replaced scene is seen at every call. Each look is one pass over each table it needs."""
        if self.interrupted:
            return self.interrupted
        if not self.scene_alive():
            return "the scene was replaced during the run (an undo or a file load)"
        now = _clock()
        if every > 0.0 and now - self._needs_checked < every:
            return None
        self._needs_checked = now
        tables: Dict[str, Dict[str, int]] = {}
        for table, name, pointer, what in self._needs:
            if table not in tables:
                tables[table] = _pointers_by_name(table)
            if tables[table].get(name) != pointer:
                return f"{what} was deleted or renamed during the run"
        return None

    def start(self) -> None:
        self.thread = threading.Thread(target=self.run, name="clutter-augment", daemon=True)
        self.thread.start()

    def cancel(self) -> None:
        if self.ctx is not None:
            self.ctx.cancel()

    @property
    def done(self) -> bool:
        return self.thread is not None and self._finished.is_set()

    @property
    def importing(self) -> bool:
        return self.ctx is None and self._import is not None

    @property
    def progress(self) -> float:
        """The whole run's progress in [0, 1], never going back."""
        share = self.IMPORT_SHARE if self._import is not None else 0.0
        if self.ctx is None:
            done, total = self._import or (0, 0)
            return share * (done / total if total else 0.0)
        return share + (1.0 - share) * float(self.ctx.progress)

    @property
    def stage(self) -> str:
        """What the run is doing, short enough for the panel's progress bar (which adds the percent)."""
        if self.importing:
            done, total = self._import
            return f"Importing {done} of {total} files"
        return "Placing clutter"

    @property
    def status(self) -> str:
        """The stage and the whole run's progress, for the status bar and the command line."""
        return f"{self.stage}: {self.progress:.0%}"

    def wait(self, timeout: Optional[float] = None) -> None:
        if self.thread is not None:
            self._finished.wait(timeout)

    # main thread
    def discard(self) -> None:
        """Undo what prepare did (a folder import), leaving the scene as it was."""
        if not self.scene_alive():  # an undo or a load replaced the scene, and took the import with it
            self._created_library = self._data_before = None
            return
        if self._created_library is not None:
            if self._created_library.get(asset_catalog.CATALOG_PROP):
                asset_catalog.remove_tree(self._created_library)  # this file's own assets stay
            else:
                library_io.remove_collection_tree(self._created_library)
            self._created_library = None
        if self._data_before is not None:
            for kind in ("materials", "meshes", "images"):
                coll = getattr(bpy.data, kind)
                for block in [b for b in coll if b not in self._data_before[kind]]:
                    if block.users == 0:
                        coll.remove(block)

    def finish(self) -> List:
        """Write the result (main thread); returns the new objects."""
        if self.error is not None:
            raise self.error
        if self.result is None:
            raise RuntimeError("the job has no result")
        lost = self.lost()
        if lost:
            raise RuntimeError(lost)
        with scene_state.kept(self.scene, self.view_layer):
            coll = output_collection(self.scene, self.props)
            made = write_result(self.result, coll, self.item_objects, self.settings.seed)
        self.warnings += list(self.result.warnings)
        self.summary = core_report.summary(self.result, self.seconds)
        self.props.last_summary = self.summary
        self.object_names = [o.name for o in made]
        return made

    def report_dict(self) -> Dict[str, Any]:
        return core_report.result_to_dict(
            self.result, self.settings.to_dict(), getattr(self, "object_names", None), self.seconds,
            {"furniture": self.furniture_names, "warnings_addon": list(self.warnings)})


# --------------------------------------------------------------------------
# Find Regions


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


def library_key(props) -> str:
    """Which library the settings name, to tell when it changes."""
    source = props.library_source
    if source == "COLLECTION":
        return f"{source}:{props.library_collection.name if props.library_collection else ''}"
    if source == "FOLDER":
        return f"{source}:{bpy.path.abspath(props.library_folder) if props.library_folder else ''}"
    return f"{source}:{props.asset_library}:{props.asset_catalog}"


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
