"""Still renders for the CLI and the README: before, regions, after (Workbench or Cycles)."""

from __future__ import annotations

import os

import bpy
import numpy as np

from . import demo, pipeline, preview


def render_still(scene, path: str, show_clutter: bool, show_regions: bool) -> str:
    """Render the scene's camera to ``path``, with the clutter and the region preview shown or not."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    out = pipeline.output_collection(scene, scene.clutter, create=False)
    saved_out = out.hide_render if out is not None else None
    shading = scene.display.shading
    saved_colour = shading.color_type
    saved_prev = preview.set_rendered(show_regions)
    try:
        if out is not None:
            out.hide_render = not show_clutter
        if show_regions and scene.render.engine == "BLENDER_WORKBENCH":
            shading.color_type = "VERTEX"  # the preview's colour attribute; furniture shows plain
        scene.render.filepath = path
        bpy.ops.render.render(write_still=True)
    finally:
        if out is not None:
            out.hide_render = saved_out
        preview.set_rendered(saved_prev)
        shading.color_type = saved_colour
    return path


def ensure_camera(scene, furniture) -> None:
    if scene.camera is None:
        demo.frame_camera(scene, furniture)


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
