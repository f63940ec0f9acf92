"""Writing the result: each placed copy takes the core's pose as it is."""

import math
import types

import pytest

bpy = pytest.importorskip("bpy")

from mathutils import Quaternion  # noqa: E402

from clutter_panel import writing  # noqa: E402


def test_a_copy_lying_on_its_x_face_keeps_its_placed_turn():
    # Local X straight up is Euler XYZ's gimbal lock: there Blender's float32 decomposition turned a
    # storage box 2.4 degrees off its placed pose, 5.6 mm into a shelf's side (shop, 1,000, seed 1).
    src = bpy.data.objects.new("lying", bpy.data.meshes.new("lying"))
    coll = bpy.data.collections.new("written")
    bpy.context.scene.collection.children.link(coll)
    worst = 0.0
    for tilt in (0.0, 1e-6, 1e-5, 1e-4):
        for yaw in (0.05, 0.5, 1.3):
            q = Quaternion((0, 0, 1), yaw) @ Quaternion((0, 1, 0), -math.pi / 2 + tilt) @ Quaternion((1, 0, 0), 0.3)
            m = q.to_matrix().to_4x4()
            m.translation = (1.0, 2.0, 0.75)
            p = types.SimpleNamespace(item_path="things/lying", matrix=[list(row) for row in m], region=("desk", 0),
                                      batch=0, fitness=1.0)
            obj = writing.write_item(p, coll, {"things/lying": src}, 1, 0)
            bpy.context.view_layer.update()
            worst = max(worst, obj.matrix_world.to_quaternion().rotation_difference(q).angle)
            assert (obj.matrix_world.translation - m.translation).length < 1e-6
    assert math.degrees(worst) < 0.01
