"""Shared helpers for the Blender tests: scenes, scene hashes and Blender-side plausibility checks.

The checks use only Blender's own tools (mathutils.bvhtree, BVH ray casts, the
Bullet rigid-body world), never our module, so they judge the result
independently.
"""

import hashlib
import os
import struct
import types

import bpy
import numpy as np
from mathutils import Vector
from mathutils.bvhtree import BVHTree

import clutter_panel
from clutter_panel import augment_job, demo, operators, scene_io, writing

TOL = 0.002  # 2 mm


def setup_addon():
    if not hasattr(bpy.types.Scene, "clutter"):
        clutter_panel.register()


def teardown_addon():
    if hasattr(bpy.types.Scene, "clutter"):
        clutter_panel.unregister()


def import_furniture(assets_dir, offsets):
    """Imports real models (name -> location) into a new "Furniture" collection, and returns it."""
    furniture = bpy.data.collections.new("Furniture")
    bpy.context.scene.collection.children.link(furniture)
    for name, offset in offsets.items():
        for o in scene_io.import_gltf(os.path.join(assets_dir, name, name + ".glb")):
            for c in list(o.users_collection):
                c.objects.unlink(o)
            furniture.objects.link(o)
            if o.parent is None:
                o.location = offset
    return furniture


def scene_hash(include=None):
    """A hash of every object's name, transform, parent and mesh, and of the collection tree."""
    h = hashlib.sha256()
    for obj in sorted(bpy.data.objects, key=lambda o: o.name):
        if include is not None and obj not in include:
            continue
        h.update(obj.name.encode())
        h.update(struct.pack("16d", *[x for row in obj.matrix_world for x in row]))
        h.update((obj.parent.name if obj.parent else "").encode())
        h.update(repr(sorted(c.name for c in obj.users_collection)).encode())
        if obj.type == "MESH":
            me = obj.data
            co = np.empty(len(me.vertices) * 3, dtype=np.float32)
            me.vertices.foreach_get("co", co)
            loops = np.empty(len(me.loops), dtype=np.int32)
            me.loops.foreach_get("vertex_index", loops)
            h.update(me.name.encode())
            h.update(co.tobytes())
            h.update(loops.tobytes())
    if include is None:
        for coll in sorted(bpy.data.collections, key=lambda c: c.name):
            h.update(coll.name.encode())
            h.update(repr(sorted(o.name for o in coll.objects)).encode())
            h.update(repr(sorted(c.name for c in coll.children)).encode())
        h.update(repr((len(bpy.data.meshes), len(bpy.data.materials), len(bpy.data.objects))).encode())
    return h.hexdigest()


def build_demo(count=24, **settings):
    setup_addon()
    parts = demo.build(bpy.context.scene)
    props = bpy.context.scene.clutter
    props.count = count
    for k, v in settings.items():
        setattr(props, k, v)
    return parts


def run_job(context=None, cancel_after=None):
    """Run an AugmentJob to the end on this thread (as the modal operator does, minus the timer)."""
    context = context or bpy.context
    job = augment_job.AugmentJob(context)
    try:
        job.prepare()
    except BaseException:
        job.discard()
        raise
    job.start()
    if cancel_after is not None:
        job.wait(cancel_after)
        job.cancel()
    job.wait()
    return job


def clutter_objects(scene=None):
    scene = scene or bpy.context.scene
    return sorted((o for o in scene.objects if writing.ITEM_PROP in o.keys()), key=lambda o: o.name)


def world_mesh(obj, depsgraph=None, shrink=0.0):
    """(vertices, polygons) of an object's evaluated mesh in world space.

    With ``shrink``, the item is scaled about its bounding-box centre, in its
    local frame, so each face moves in by ``shrink`` (the allowed tolerance).
    """
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(depsgraph)
    me = ev.to_mesh()
    try:
        co = np.empty(len(me.vertices) * 3, dtype=np.float64)
        me.vertices.foreach_get("co", co)
        co = co.reshape(-1, 3)
        polys = [tuple(p.vertices) for p in me.polygons]
    finally:
        ev.to_mesh_clear()
    m = np.array(ev.matrix_world)
    if shrink > 0 and len(co):
        # Shrink in the frame of the item's world axes (scale included) about the bbox centre.
        lin = m[:3, :3]
        local = co @ lin.T
        lo, hi = local.min(axis=0), local.max(axis=0)
        c = (lo + hi) / 2
        size = np.maximum(hi - lo, 1e-9)
        f = np.maximum(size - 2 * shrink, size * 0.5) / size
        local = c + (local - c) * f
        world = local + m[:3, 3]
    else:
        world = co @ m[:3, :3].T + m[:3, 3]
    return world, polys


def bvh(obj, shrink=0.0):
    v, p = world_mesh(obj, shrink=shrink)
    return BVHTree.FromPolygons([Vector(x) for x in v], p, all_triangles=False, epsilon=0.0)


def overlaps(clutter, furniture, tol=TOL):
    """Pairs (clutter name, other name) whose meshes intersect by more than ``tol``."""
    bad = []
    furn_trees = [(f.name, bvh(f)) for f in furniture]
    trees = [(c.name, bvh(c, shrink=tol)) for c in clutter]
    for i, (name, t) in enumerate(trees):
        for fname, ft in furn_trees:
            if t.overlap(ft):
                bad.append((name, fname))
        for name2, t2 in trees[i + 1:]:
            if t.overlap(t2):
                bad.append((name, name2))
    return bad


def _bottom_samples(v, polys, per_edge=4):
    """Points spread over the downward-facing faces of a mesh (vertices and interior samples)."""
    pts = []
    for poly in polys:
        p = v[list(poly)]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        for k in range(2, len(p)):
            n = n if k == 2 else n + np.cross(p[k - 1] - p[0], p[k] - p[0])
        if np.linalg.norm(n) == 0 or n[2] / np.linalg.norm(n) > -0.2:
            continue
        for k in range(1, len(p) - 1):
            a, b, c = p[0], p[k], p[k + 1]
            for i in range(per_edge + 1):
                for j in range(per_edge + 1 - i):
                    u, w = i / per_edge, j / per_edge
                    pts.append(a + u * (b - a) + w * (c - a))
    return np.array(pts).reshape(-1, 3)


def floating(clutter, others, tol=TOL):
    """Items with no support within ``tol`` under them: (name, smallest gap in m).

    Rays go straight down from points spread over each item's downward-facing
    faces (and its lowest vertices) to everything else; the item is supported
    when some ray hits within ``tol``. An item sunk into a solid also fails,
    since its rays first hit that solid's far side.
    """
    bad = []
    all_objs = list(others) + list(clutter)
    trees = {o.name: bvh(o) for o in all_objs}
    for c in clutter:
        v, polys = world_mesh(c)
        zmin = v[:, 2].min()
        samples = np.concatenate([v[v[:, 2] <= zmin + 0.001], _bottom_samples(v, polys)])
        best = float("inf")
        for p in samples:
            origin = Vector((p[0], p[1], p[2] + 0.0005))
            for name, t in trees.items():
                if name == c.name:
                    continue
                hit = t.ray_cast(origin, Vector((0, 0, -1)), 1.0)
                if hit[0] is not None:
                    best = min(best, hit[3] - 0.0005)
            if best <= tol:
                break
        if best > tol:
            bad.append((c.name, best))
    return bad


def rigid_body_motion(clutter, furniture, seconds=2.0, margin=0.0005):
    """Largest displacement (m) of any item after Bullet runs ``seconds`` on the scene.

    Bullet rests convex shapes a margin apart from what they touch, so each level of a pile
    rises by about twice the margin when the run starts: with 1 mm margins a pile three items
    high "moves" a centimetre without sliding at all. Half a millimetre keeps that lift well
    inside the 1 cm allowance and still avoids the floating that Blender's 4 cm default causes.
    """
    scene = bpy.context.scene
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win, scene=scene):
        if scene.rigidbody_world is None:
            bpy.ops.rigidbody.world_add()
    world = scene.rigidbody_world
    fps = scene.render.fps / scene.render.fps_base
    frames = int(round(seconds * fps))
    world.point_cache.frame_start = 1
    world.point_cache.frame_end = frames + 1
    world.substeps_per_frame = 20
    world.solver_iterations = 20
    for obj, kind, shape in [(o, "ACTIVE", "CONVEX_HULL") for o in clutter] + \
                            [(o, "PASSIVE", "MESH") for o in furniture]:
        with bpy.context.temp_override(window=win, scene=scene, object=obj, active_object=obj,
                                       selected_objects=[obj], selected_editable_objects=[obj]):
            bpy.ops.rigidbody.object_add(type=kind)
        rb = obj.rigid_body
        rb.type = kind
        rb.collision_shape = shape
        rb.use_margin = True
        rb.collision_margin = margin
        if kind == "ACTIVE":
            rb.mass = 0.3
            rb.friction = 0.8
        else:
            rb.friction = 0.8
    scene.frame_set(1)
    dg = bpy.context.evaluated_depsgraph_get()
    start = {o.name: Vector(o.evaluated_get(dg).matrix_world.translation) for o in clutter}
    for f in range(2, frames + 2):
        scene.frame_set(f)
    dg = bpy.context.evaluated_depsgraph_get()
    moved = {o.name: (Vector(o.evaluated_get(dg).matrix_world.translation) - start[o.name]).length for o in clutter}
    return moved


# The event a running modal operator's timer sends it.
TIMER = types.SimpleNamespace(type="TIMER", value="NOTHING")


def modal_operator():
    """The modal Augment operator's methods on a stand-in, as invoke leaves it (no window timer)."""
    op = types.SimpleNamespace(_timer=None, reports=[])
    op.report = lambda kind, msg: op.reports.append((kind, msg))
    for name in ("_prepare_some", "_close_steps", "_lost", "_props", "_end", "_finish", "modal", "_modal", "cancel",
                 "_warn_capacity"):
        setattr(op, name, types.MethodType(getattr(operators.CLUTTER_OT_augment, name), op))
    op._job = augment_job.AugmentJob(bpy.context)
    op._steps = op._job.prepare_steps()
    return op
