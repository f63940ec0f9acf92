"""Still renders for the CLI and the README: before, regions, after (Workbench or Cycles), each made
from a temporary copy of the scene, so that the scene keeps its own render settings."""

from __future__ import annotations

import contextlib
import os

import bpy
import numpy as np

from . import demo, pipeline, preview


@contextlib.contextmanager
def scene_copy(scene, resolution, furniture):
    """A temporary linked copy of ``scene`` to render at ``resolution`` (W, H) from the scene's camera
    or, when it has none, from one of the copy's own that frames ``furniture``. The copy shares the
    scene's objects, collections and world, so what a render changes on it stays off the scene."""
    copy = scene.copy()
    camera = None
    try:
        copy.render.resolution_x, copy.render.resolution_y = resolution
        copy.render.resolution_percentage = 100
        if copy.camera is None:
            camera = demo.frame_camera(copy, furniture, new=True)
        yield copy
    finally:
        bpy.data.scenes.remove(copy)
        if camera is not None:
            data = camera.data
            bpy.data.objects.remove(camera)
            bpy.data.cameras.remove(data)


def render_still(scene, path: str, furniture, resolution, engine: str, show_clutter: bool,
                 show_regions: bool) -> str:
    """Render the scene to ``path`` with ``engine`` (a render.engine name), the clutter and the region
    preview shown or not."""
    out = pipeline.output_collection(scene, scene.clutter, create=False)
    saved_out = out.hide_render if out is not None else None
    saved_prev = preview.set_rendered(show_regions)
    with scene_copy(scene, resolution, furniture) as copy:
        world = demo.render_settings(copy, resolution, engine)
        try:
            if out is not None:
                out.hide_render = not show_clutter
            if show_regions and engine == "BLENDER_WORKBENCH":
                copy.display.shading.color_type = "VERTEX"  # the preview's colour attribute; furniture shows plain
            copy.render.filepath = os.path.abspath(path)
            bpy.ops.render.render(write_still=True, scene=copy.name)
        finally:
            if out is not None:
                out.hide_render = saved_out
            preview.set_rendered(saved_prev)
            if world is not None:
                bpy.data.worlds.remove(world)
    return path


def side_by_side(left: str, right: str, path: str) -> str:
    """Write ``left`` and ``right`` next to each other as one PNG."""
    imgs = [bpy.data.images.load(p, check_existing=False) for p in (left, right)]
    try:
        arrays = []
        for im in imgs:
            w, h = im.size
            a = np.empty(w * h * 4, dtype=np.float32)
            im.pixels.foreach_get(a)
            arrays.append(a.reshape(h, w, 4))
        h = max(a.shape[0] for a in arrays)
        arrays = [np.pad(a, ((0, h - a.shape[0]), (0, 0), (0, 0))) for a in arrays]
        both = np.concatenate(arrays, axis=1)
        out = bpy.data.images.new("clutter_side_by_side", both.shape[1], both.shape[0], alpha=True)
        out.pixels.foreach_set(both.ravel())
        out.filepath_raw = path
        out.file_format = "PNG"
        out.save()
        bpy.data.images.remove(out)
    finally:
        for im in imgs:
            bpy.data.images.remove(im)
    return path
