"""Still renders for the CLI and the README: before, regions, after (Workbench or Cycles), each made
from a temporary copy of the scene, so that the scene keeps its own render settings."""

from __future__ import annotations

import contextlib
import math
import os

import bpy
import numpy as np
from mathutils import Vector

from . import preview


def _bounds(points):
    return (Vector((min(p.x for p in points), min(p.y for p in points), min(p.z for p in points))),
            Vector((max(p.x for p in points), max(p.y for p in points), max(p.z for p in points))))


def _enclosure(objects):
    """The object among ``objects`` whose bounds hold every other's, with room to spare (a closed
    room), and the others; (None, objects) when there is none."""
    boxes = {o: _bounds([o.matrix_world @ Vector(c) for c in o.bound_box]) for o in objects}
    for o, (lo, hi) in boxes.items():
        others = [x for x in objects if x is not o]
        if others and all(lo.x <= b[0].x and lo.y <= b[0].y and b[1].x <= hi.x and b[1].y <= hi.y and b[1].z <= hi.z
                          for b in (boxes[x] for x in others)):
            return o, others
    return None, objects


def frame_camera(scene, objects, direction=(0.75, -1.0, 0.8), lens=35.0, margin=1.05, new=False):
    """A camera looking along -direction at the objects, at the least distance that shows them all:
    the "Clutter Camera" (made if missing), or with ``new`` one of its own, which touches no other.
    When one object holds all the others (a closed room), the camera frames the others from inside
    it, as near as it must: from outside, its walls hid everything."""
    room, objects = _enclosure(objects)
    pts = [o.matrix_world @ Vector(c) for o in objects for c in o.bound_box]
    lo, hi = _bounds(pts)
    centre = (lo + hi) / 2
    cam_data = (None if new else bpy.data.cameras.get("Clutter Camera")) or bpy.data.cameras.new("Clutter Camera")
    cam_data.lens = lens
    cam_data.sensor_fit = "AUTO"
    cam = None if new else bpy.data.objects.get("Clutter Camera")
    if cam is None:
        cam = bpy.data.objects.new("Clutter Camera", cam_data)
        scene.collection.objects.link(cam)
    d = Vector(direction).normalized()
    rot = (-d).to_track_quat("-Z", "Y")
    right, up = rot @ Vector((1, 0, 0)), rot @ Vector((0, 1, 0))
    aspect = scene.render.resolution_x / max(1, scene.render.resolution_y)
    half = math.atan(cam_data.sensor_width / (2 * lens))  # across the wider side
    tan_x = math.tan(half) if aspect >= 1 else math.tan(half) * aspect
    tan_y = tan_x / aspect
    distance = 0.0
    for p in pts:
        q = p - centre
        x, y, z = q.dot(right), q.dot(up), q.dot(d)
        distance = max(distance, z + abs(x) * margin / tan_x, z + abs(y) * margin / tan_y)
    if room is not None:  # no farther than 5 cm inside its bounds, along d
        rlo, rhi = _bounds([room.matrix_world @ Vector(c) for c in room.bound_box])
        for k in range(3):
            if abs(d[k]) > 1e-9:
                wall = (rhi[k] - 0.05) if d[k] > 0 else (rlo[k] + 0.05)
                distance = min(distance, max(0.0, (wall - centre[k]) / d[k]))
    cam.location = centre + d * distance
    cam.rotation_euler = rot.to_euler()
    cam_data.clip_end = max(100.0, distance * 4)
    scene.camera = cam
    return cam


def cycles_can_denoise() -> bool:
    """Whether Cycles can denoise a CPU render: it needs OpenImageDenoise, which Debian's Blender 3.4
    is built without, and a render that asks for it then fails ("Build without OpenImageDenoiser")."""
    try:
        import _cycles  # Cycles' own module; what its add-on asks to offer the denoiser
    except ImportError:
        return False
    return bool(getattr(_cycles, "with_openimagedenoise", False))


def render_settings(scene, resolution=(960, 600), engine="BLENDER_WORKBENCH"):
    """Render ``scene`` as the demo's pictures are made. Returns the world it made when the scene had
    none (a scene's own world is used as it is), else None."""
    scene.render.engine = engine
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    made = None
    if scene.world is None:
        made = scene.world = bpy.data.worlds.new("Clutter World")
        made.color = (0.62, 0.64, 0.68)
    if engine == "BLENDER_WORKBENCH":
        shading = scene.display.shading
        shading.light = "STUDIO"
        shading.color_type = "MATERIAL"
        shading.show_shadows = True
        shading.show_cavity = True
        scene.display.render_aa = "8"
    elif engine == "BLENDER_EEVEE":
        eevee = scene.eevee
        eevee.taa_render_samples = 32
        eevee.use_gtao = True
        eevee.gtao_distance = 0.5
        eevee.use_soft_shadows = True
        eevee.shadow_cube_size = "1024"
        eevee.shadow_cascade_size = "2048"
        eevee.use_ssr = True
        scene.view_settings.view_transform = "Filmic"
        scene.view_settings.look = "Medium High Contrast"
    elif engine == "CYCLES":
        scene.cycles.samples = 32
        scene.cycles.device = "CPU"
        scene.cycles.use_denoising = cycles_can_denoise()
        if scene.cycles.use_denoising:
            scene.cycles.denoiser = "OPENIMAGEDENOISE"
    return made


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
            camera = frame_camera(copy, furniture, new=True)
        yield copy
    finally:
        bpy.data.scenes.remove(copy)
        if camera is not None:
            data = camera.data
            bpy.data.objects.remove(camera)
            bpy.data.cameras.remove(data)


def render_still(scene, path: str, furniture, out, resolution, engine: str, show_clutter: bool,
                 show_regions: bool) -> str:
    """Render the scene to ``path`` with ``engine`` (a render.engine name), the clutter (the output
    collection ``out``, or None) and the region preview shown or not."""
    saved_out = out.hide_render if out is not None else None
    saved_prev = preview.set_rendered(show_regions)
    with scene_copy(scene, resolution, furniture) as copy:
        world = render_settings(copy, resolution, engine)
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
