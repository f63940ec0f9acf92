"""The result judged by Blender itself, not by our module: BVH overlaps, ray-cast support, Bullet rest.

* mathutils.bvhtree.BVHTree.overlap finds no clutter cutting into furniture or
  other clutter (each item shrunk by 2 mm per face, the allowed tolerance);
* downward ray casts from each item's lowest points find support within 2 mm;
* a rigid-body world run for 2 seconds (clutter active with convex hulls,
  furniture passive with mesh shapes, collision margin 0.5 mm) moves no item
  more than 1 cm.
"""

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from test_augment import real_scene  # noqa: E402


pytestmark = pytest.mark.usefixtures("addon_enabled")


def check_all(furniture, others):
    """Run all three checks and report every failure together."""
    clutter = helpers.clutter_objects()
    assert clutter, "nothing was placed"
    problems = []
    bad = helpers.overlaps(clutter, furniture)
    if bad:
        problems.append(f"clutter cuts into furniture or clutter: {bad}")
    floats = helpers.floating(clutter, list(furniture) + list(others))
    if floats:
        problems.append(f"clutter floats or is sunk in (name, gap m): {floats}")
    moved = helpers.rigid_body_motion(clutter, list(furniture) + list(others))
    worst = sorted(moved.items(), key=lambda kv: -kv[1])[:5]
    print(f"Bullet: largest motions {worst}")
    if max(moved.values()) > 0.01:
        problems.append(f"Bullet moved items more than 1 cm (name, m): {[w for w in worst if w[1] > 0.01]}")
    assert not problems, "\n".join(problems)


def test_demo_result_is_plausible():
    parts = helpers.build_demo(count=30)
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    furniture = [o for o in parts["furniture"].all_objects if o.type == "MESH"]
    room = [o for o in bpy.data.collections["Room"].all_objects if o.type == "MESH"]
    check_all(furniture, room)


def test_real_models_result_is_plausible(assets_dir, tmp_path):
    furniture = real_scene(assets_dir, tmp_path, count=15)
    assert bpy.ops.clutter.augment("EXEC_DEFAULT") == {"FINISHED"}
    check_all([o for o in furniture.all_objects if o.type == "MESH"], [])
