"""Run inside Blender on a saved result and its instance-id pass; prints one JSON line.

    blender -b OUT.blend -P instance_pass_check.py -- IDS.png

It reads the pass (value * 65535 is the id), and for each id seen gives its pixel count and pixel
bounds, and the pixel bounds of the object with that pass_index projected through the camera,
so the test can check that every labelled pixel lies where its object is.
"""

import json
import sys

import bpy
import numpy as np
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

path = sys.argv[sys.argv.index("--") + 1]
img = bpy.data.images.load(path)
img.colorspace_settings.name = "Non-Color"
w, h = img.size
px = np.empty(w * h * 4, dtype=np.float32)
img.pixels.foreach_get(px)
ids = np.rint(px.reshape(h, w, 4)[:, :, 0] * 65535).astype(int)  # row 0 is the image's bottom
raw = px.reshape(h, w, 4)[:, :, 0] * 65535
scene = bpy.context.scene
by_id = {o.pass_index: o for o in scene.objects if o.pass_index}
out = {"size": [w, h], "max_rounding_error": float(np.abs(raw - np.rint(raw)).max()), "ids": {},
       "objects": {str(i): {"name": o.name, "prop": o.get("clutter_instance_id")} for i, o in by_id.items()}}
for i in sorted(set(np.unique(ids).tolist()) - {0}):
    ys, xs = np.nonzero(ids == i)
    entry = {"pixels": int(len(xs)), "bounds": [int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())]}
    obj = by_id.get(i)
    if obj is not None:
        pts = [world_to_camera_view(scene, scene.camera, obj.matrix_world @ Vector(c)) for c in obj.bound_box]
        entry["projected"] = [min(p.x for p in pts) * w, min(p.y for p in pts) * h,
                              max(p.x for p in pts) * w, max(p.y for p in pts) * h]
    out["ids"][str(i)] = entry
print("RESULT " + json.dumps(out))
sys.stdout.flush()
