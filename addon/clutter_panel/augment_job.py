"""One Augment run, :class:`AugmentJob`: it takes a :class:`run.Run`, reads the scene (main thread),
calls the native module (any thread, no bpy) and writes the result (main thread)."""

from __future__ import annotations

import threading
import time
from typing import Any, Dict, List, Optional, Tuple

import bpy

from . import asset_catalog, gathering, library_io, native, scene_state, writing
from .core import report as core_report
from .core.library import to_native as library_to_native
from .run import Run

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
    scene's settings, active object and selection are kept throughout; the job
    writes none of the panel's properties.

    :attr:`progress` covers the whole run: the import (when there is one) its
    :data:`IMPORT_SHARE`, then the core's own progress, per item in placement.
    """

    IMPORT_SHARE = 0.2

    def __init__(self, context, record: Optional[Run] = None):
        """The run ``record`` says, by default the one the scene's panel describes."""
        self.scene = context.scene
        self.view_layer = context.view_layer
        self.record = record if record is not None else Run.from_props(self.scene.clutter)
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
        self.record.settings.check()
        self.cn = native.load()
        if not hasattr(self.cn, "place_clutter"):
            raise RuntimeError("the Clutter native module has no place_clutter yet: rebuild it")
        self._data_before = {k: set(getattr(bpy.data, k)) for k in ("materials", "meshes", "images", "objects")}
        steps = gathering.library_collection_steps(self.record, self.warnings)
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
            furniture, obstacles = gathering.gather_furniture(self.scene, self.view_layer, self.record, lib)
            if not furniture:
                raise ValueError("no furniture: no visible mesh outside the library and the output")
            self.furniture_names = [o.name for o in furniture]
            self.tags = gathering.gather_tags(self.scene, self.record, furniture, self.library, self.warnings)
            self.objects = gathering.export_scene(furniture, obstacles, depsgraph)
            out = writing.output_collection(self.scene, self.record)
        needs = [("scenes", self.scene, "the scene")]
        needs += [("objects", o, f"the furniture {o.name!r}") for o in furniture]
        needs += [("objects", o, f"the library item {o.name!r}") for o in self.item_objects.values()]
        needs += [("collections", out, f"the output collection {out.name!r}")] if out is not None else []
        # By name and address: a block deleted in the UI may leave a Python reference that is unsafe to touch.
        self._needs = [(table, b.name, b.as_pointer(), what) for table, b, what in needs]
        self.kwargs = self.record.settings.placement_kwargs()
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
        """Write the result (main thread) into :attr:`output`; returns the new objects."""
        if self.error is not None:
            raise self.error
        if self.result is None:
            raise RuntimeError("the job has no result")
        lost = self.lost()
        if lost:
            raise RuntimeError(lost)
        with scene_state.kept(self.scene, self.view_layer):
            self.output = writing.output_collection(self.scene, self.record, create=True)
            made = writing.write_result(self.result, self.output, self.item_objects, self.record.settings.seed)
        self.warnings += list(self.result.warnings)
        self.summary = core_report.summary(self.result, self.seconds)
        self.object_names = [o.name for o in made]
        return made

    def report_dict(self) -> Dict[str, Any]:
        return core_report.result_to_dict(
            self.result, self.record.settings.to_dict(), getattr(self, "object_names", None), self.seconds,
            {"furniture": self.furniture_names, "warnings_addon": list(self.warnings)})
