"""What the judge says of items resting on a carrier's real inner surface (issue 21, item 3).

    blender -b --factory-startup -P bench/carrier_judge.py -- [--out DIR]

On a table of its own it puts pairs from ../shared/assets: a bowl nested in a bowl, a plate on a
plate and a tealight in a bowl. Blender's Bullet settles each upper item (its convex hull) against
the lower one's real mesh, held still, as a carrier with an inner surface would leave it. Then it
runs ../shared/tools/judge.py on the result and prints, per pair, what the judge finds: its Bullet
check makes every clutter item a convex hull, so what rests inside a carrier's hull is pushed out.
"""

import argparse
import os
import sys
import tempfile

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
for p in (os.path.join(REPO, "addon"), os.path.join(REPO, "blender_tests")):
    if p not in sys.path:
        sys.path.insert(0, p)
sys.dont_write_bytecode = True

import room  # noqa: E402

PAIRS = [("bowl_01", "bowl_01"), ("plate", "plate"), ("bowl_01", "tealight")]
TOP = 0.7  # m, the table's top


def import_model(name, x, lift):
    """One model as a single mesh object, its bottom `lift` over the table at (x, 0)."""
    new = room.import_model(room.ASSETS, name, bpy.context.scene.collection)
    meshes = [o for o in new if o.type == "MESH"]
    with bpy.context.temp_override(active_object=meshes[0], selected_editable_objects=meshes):
        if len(meshes) > 1:
            bpy.ops.object.join()
    obj = meshes[0]
    obj.parent = None
    with bpy.context.temp_override(active_object=obj, selected_editable_objects=[obj]):
        bpy.ops.object.transform_apply(location=False, rotation=True, scale=True)
    room._place_on_floor([obj], [obj], 0.0, (x, 0.0), None, z=TOP + lift)
    return obj


def build(out_dir):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_cube_add(size=1, location=(0, 0, TOP / 2))
    table = bpy.context.object
    table.name = "table"
    table.scale = (1.6, 0.8, TOP)
    with bpy.context.temp_override(active_object=table, selected_editable_objects=[table]):
        bpy.ops.object.transform_apply(scale=True)
    before = os.path.join(out_dir, "before.blend")
    bpy.ops.wm.save_as_mainfile(filepath=before)
    pairs = [(import_model(lower, x, 0), import_model(upper, x, 0.15))
             for (lower, upper), x in zip(PAIRS, (-0.5, 0.0, 0.5))]
    for o in list(scene.objects):
        if o.type != "MESH":
            bpy.data.objects.remove(o)
    bpy.ops.rigidbody.world_add()
    world = scene.rigidbody_world
    world.substeps_per_frame, world.solver_iterations = 20, 20
    rigid = bpy.data.collections.new("Rigid")
    world.collection = rigid
    for o in scene.objects:
        rigid.objects.link(o)
    bpy.context.view_layer.update()
    scene.frame_set(1)
    carriers = {table} | {lower for lower, _ in pairs}
    for o in scene.objects:
        body = o.rigid_body
        body.friction, body.use_margin, body.collision_margin = 0.6, True, 0.0005
        body.type = "PASSIVE" if o in carriers else "ACTIVE"
        body.collision_shape = "MESH" if o in carriers else "CONVEX_HULL"  # the carriers' real inner surfaces
    world.point_cache.frame_end = 121
    for f in range(1, 122):
        scene.frame_set(f)
    settled = {o.name: o.matrix_world.copy() for o in scene.objects}
    bpy.ops.rigidbody.world_remove()
    bpy.data.collections.remove(rigid)
    for o in scene.objects:
        o.matrix_world = settled[o.name]
    after = os.path.join(out_dir, "after.blend")
    bpy.ops.wm.save_as_mainfile(filepath=after)
    return before, after, [(lower.name, upper.name) for lower, upper in pairs]


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="carrier_judge.py")
    parser.add_argument("--out", default=None, help="folder for the .blend files and the report")
    args = parser.parse_args(argv)
    if not os.path.isdir(room.ASSETS):
        sys.exit(f"carrier_judge: {room.ASSETS} is absent: it needs ../shared beside the checkout")
    out_dir = args.out or tempfile.mkdtemp(prefix="clutter_carrier_judge_")
    before, after, pairs = build(out_dir)
    judged = room.run_judge(before, after, os.path.join(out_dir, "report.json"))
    print("JUDGE", " ".join(f"{k}={v}" for k, v in judged["summary"].items()))
    for lower, upper in pairs:
        for role, name in (("carrier", lower), ("held", upper)):
            item = judged["items"][name]
            print(f"PAIR {lower} <- {upper}: {role} {name} cuts={item['cuts']} gap_m={item['gap']} "
                  f"bullet_move_m={item['bullet_move_m']} bullet_tilt_deg={item['bullet_tilt_deg']}")


main()
