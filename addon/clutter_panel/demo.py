"""The embedded demo: a procedural living room/office and a procedural clutter library.

Nothing is fetched: every mesh is built here from boxes and cylinders, so the
demo can be committed and run anywhere. :func:`build` makes, in the scene:

* ``Room`` (floor and two walls; obstacles, never furniture),
* ``Furniture`` with one tagged child collection per piece: a desk, a
  bookcase, a coffee table, a sofa-like seat and a chest of drawers whose
  three closed drawers are separate objects inside the carcass,
* ``Clutter Library`` (hidden): classes stationery/{books, paper, pens},
  kitchen/mugs and storage/boxes, with class parameters as custom properties,
* a camera that frames the furniture, and Workbench render settings.
"""

from __future__ import annotations

import math
from typing import Dict, Iterable, Tuple

import bmesh
import bpy
from mathutils import Matrix, Vector

Box = Tuple[Tuple[float, float, float], Tuple[float, float, float]]

# Tags of the furniture collections: composition, F_A, F_N.
TAGS = {
    "Desk": ({"stationery/books": 0.3, "stationery/paper": 0.3, "stationery/pens": 0.2, "kitchen/mugs": 0.2}, 1.0, 0.7),
    "Bookcase": ({"stationery/books": 0.8, "storage/boxes": 0.2}, 1.2, 0.9),
    "Coffee Table": ({"stationery/books": 0.4, "kitchen/mugs": 0.4, "stationery/paper": 0.2}, 0.8, 0.6),
    "Sofa": ({"stationery/books": 0.5, "stationery/paper": 0.5}, 0.3, 0.3),
    "Chest of Drawers": ({"storage/boxes": 0.5, "stationery/books": 0.3, "kitchen/mugs": 0.2}, 0.7, 0.8),
}

# Library: class path -> (parameters, items); an item is (name, builder, kwargs, colour).
LIBRARY_PARAMS = {
    "stationery": {"neatness": 0.7},
    "stationery/books": {"batch_likelihood": 0.7, "pattern_boundary_alignment": 1.5, "pattern_positional": 1.5},
    "stationery/paper": {"batch_likelihood": 0.6, "neatness": 0.8},
    "stationery/pens": {"batch_likelihood": 0.4, "neatness": 0.5},
    "kitchen": {"neatness": 0.4},
    "kitchen/mugs": {"batch_likelihood": 0.2, "pattern_default_orientation": 3.0},
    "storage": {"neatness": 0.9},
    "storage/boxes": {"batch_likelihood": 0.5, "pattern_default_orientation": 2.0},
}


def _box(bm, lo, hi):
    """Add an axis-aligned box to a bmesh."""
    geom = bmesh.ops.create_cube(bm, size=1.0)
    verts = geom["verts"]
    c = [(lo[i] + hi[i]) / 2 for i in range(3)]
    s = [hi[i] - lo[i] for i in range(3)]
    bmesh.ops.transform(bm, matrix=Matrix.Translation(c) @ Matrix.Diagonal((*s, 1.0)), verts=verts)


def _cylinder(bm, radius, depth, segments=16, centre=(0, 0, 0), axis="Z", twist=0.0):
    geom = bmesh.ops.create_cone(bm, cap_ends=True, cap_tris=False, segments=segments,
                                 radius1=radius, radius2=radius, depth=depth)
    m = Matrix.Translation(centre)
    if axis == "X":
        m = m @ Matrix.Rotation(math.pi / 2, 4, "Y")
    elif axis == "Y":
        m = m @ Matrix.Rotation(math.pi / 2, 4, "X")
    bmesh.ops.transform(bm, matrix=m @ Matrix.Rotation(twist, 4, "Z"), verts=geom["verts"])


def _material(name, rgba):
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat.diffuse_color = rgba
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes.get("Principled BSDF")
    if bsdf is not None:
        bsdf.inputs["Base Color"].default_value = rgba
        bsdf.inputs["Roughness"].default_value = 0.6
    return mat


def _mesh_object(name, boxes: Iterable[Box], coll, colour, location=(0, 0, 0), extra=None):
    bm = bmesh.new()
    for lo, hi in boxes:
        _box(bm, lo, hi)
    if extra is not None:
        extra(bm)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(_material(f"demo {name}", colour))
    obj = bpy.data.objects.new(name, mesh)
    obj.location = location
    coll.objects.link(obj)
    return obj


def _collection(name, parent):
    coll = bpy.data.collections.new(name)
    parent.children.link(coll)
    coll["clutter_name"] = name
    return coll


WOOD = (0.45, 0.30, 0.18, 1.0)
LIGHT_WOOD = (0.70, 0.55, 0.38, 1.0)
FABRIC = (0.25, 0.33, 0.45, 1.0)
PAINT = (0.82, 0.80, 0.76, 1.0)


def build_room(scene):
    """Floor, walls and the five pieces of furniture; returns (room coll, furniture coll)."""
    room = _collection("Room", scene.collection)
    _mesh_object("floor", [((-3.0, -2.5, -0.02), (3.5, 2.6, 0.0))], room, (0.55, 0.52, 0.48, 1.0))
    _mesh_object("wall_back", [((-3.0, 2.5, 0.0), (3.5, 2.6, 2.6))], room, PAINT)
    _mesh_object("wall_left", [((-3.1, -2.5, 0.0), (-3.0, 2.6, 2.6))], room, PAINT)

    furniture = _collection("Furniture", scene.collection)
    colls = {name: _collection(name, furniture) for name in TAGS}

    # Desk against the back wall: top 1.4 x 0.7 at 0.75, four legs.
    x0, y0 = -2.5, 1.7
    desk = [((x0, y0, 0.72), (x0 + 1.4, y0 + 0.7, 0.75))]
    for dx in (0.02, 1.33):
        for dy in (0.02, 0.63):
            desk.append(((x0 + dx, y0 + dy, 0.0), (x0 + dx + 0.05, y0 + dy + 0.05, 0.72)))
    _mesh_object("desk", desk, colls["Desk"], LIGHT_WOOD)

    # Open bookcase: 0.9 wide, 0.3 deep, 1.8 tall; bottom, three shelves, top, sides, back.
    x0, y0 = -0.6, 2.2
    bc = [((x0, y0, 0.0), (x0 + 0.02, y0 + 0.3, 1.8)), ((x0 + 0.88, y0, 0.0), (x0 + 0.9, y0 + 0.3, 1.8)),
          ((x0, y0 + 0.28, 0.0), (x0 + 0.9, y0 + 0.3, 1.8))]
    for z in (0.05, 0.45, 0.85, 1.25, 1.78):
        bc.append(((x0 + 0.02, y0, z - 0.02), (x0 + 0.88, y0 + 0.28, z)))
    _mesh_object("bookcase", bc, colls["Bookcase"], WOOD)

    # Coffee table in the middle: top 1.0 x 0.55 at 0.45.
    x0, y0 = -1.5, -0.55
    ct = [((x0, y0, 0.42), (x0 + 1.0, y0 + 0.55, 0.45))]
    for dx in (0.03, 0.92):
        for dy in (0.03, 0.47):
            ct.append(((x0 + dx, y0 + dy, 0.0), (x0 + dx + 0.05, y0 + dy + 0.05, 0.42)))
    _mesh_object("coffee_table", ct, colls["Coffee Table"], WOOD)

    # Sofa-like seat along the left wall, facing the table: seat, back, arms.
    x0, y0 = -2.95, -1.1
    sofa = [((x0 + 0.2, y0 + 0.15, 0.0), (x0 + 1.0, y0 + 1.65, 0.42)),  # seat block
            ((x0, y0, 0.0), (x0 + 0.2, y0 + 1.8, 0.85)),                # back
            ((x0 + 0.2, y0, 0.0), (x0 + 1.0, y0 + 0.15, 0.6)),          # arms
            ((x0 + 0.2, y0 + 1.65, 0.0), (x0 + 1.0, y0 + 1.8, 0.6))]
    _mesh_object("sofa", sofa, colls["Sofa"], FABRIC)

    # Chest of drawers against the back wall: carcass 0.9 x 0.45 x 0.95 with three closed drawers.
    x0, y0, w, d = 1.3, 2.05, 0.9, 0.45
    carcass = [((x0, y0, 0.92), (x0 + w, y0 + d, 0.95)),          # top
               ((x0, y0, 0.0), (x0 + 0.02, y0 + d, 0.92)),         # sides
               ((x0 + w - 0.02, y0, 0.0), (x0 + w, y0 + d, 0.92)),
               ((x0 + 0.02, y0 + d - 0.02, 0.0), (x0 + w - 0.02, y0 + d, 0.92)),  # back
               ((x0 + 0.02, y0, 0.0), (x0 + w - 0.02, y0 + d - 0.02, 0.05))]      # plinth
    for z in (0.33, 0.62):
        carcass.append(((x0 + 0.02, y0 + 0.02, z - 0.01), (x0 + w - 0.02, y0 + d - 0.02, z)))  # runners
    _mesh_object("chest_of_drawers", carcass, colls["Chest of Drawers"], LIGHT_WOOD)
    for i, (z0, z1) in enumerate(((0.05, 0.32), (0.34, 0.61), (0.63, 0.91))):
        xa, xb = x0 + 0.025, x0 + w - 0.025
        ya, yb = y0, y0 + d - 0.03
        drawer = [((xa, ya, z0), (xb, ya + 0.02, z1)),            # front, flush with the carcass
                  ((xa, ya + 0.02, z0), (xb, yb, z0 + 0.01)),      # bottom
                  ((xa, yb - 0.01, z0), (xb, yb, z1 - 0.03)),      # back
                  ((xa, ya + 0.02, z0), (xa + 0.01, yb, z1 - 0.03)),
                  ((xb - 0.01, ya + 0.02, z0), (xb, yb, z1 - 0.03))]
        _mesh_object(f"chest_drawer_{i + 1}", drawer, colls["Chest of Drawers"], WOOD)

    for name, (composition, attraction, neatness) in TAGS.items():
        if hasattr(colls[name], "clutter_tag"):  # the add-on is registered
            set_tag(colls[name].clutter_tag, composition, attraction, neatness)
    return room, furniture


def set_tag(tag, composition: Dict[str, float], attraction=1.0, neatness=1.0):
    tag.use = True
    tag.composition.clear()
    for path, w in composition.items():
        row = tag.composition.add()
        row.class_path, row.weight = path, w
    tag.attraction, tag.neatness = attraction, neatness


# --------------------------------------------------------------------------
# the procedural library


def _book(bm, w, d, t):
    _box(bm, (-w / 2, -d / 2, -t / 2), (w / 2, d / 2, t / 2))  # origin at the centre, like many real files


def _paper(bm, w, d, t):
    _box(bm, (-w / 2, -d / 2, 0.0), (w / 2, d / 2, t))


def _pen(bm, r, length, sides):
    # Turned so that a flat, not an edge, faces each side of the bounding box: the physics
    # settles items as boxes, and a pen lying on an edge rolls once its real shape is simulated.
    pitch = 2 * math.pi / sides
    twist = (1.5 * math.pi - pitch / 2) % pitch
    _cylinder(bm, r, length, segments=sides, axis="X", twist=twist)


def _mug(bm, r, h):
    _cylinder(bm, r, h, segments=20, centre=(0, 0, h / 2))
    _box(bm, (r - 0.002, -0.006, h * 0.25), (r + 0.025, 0.006, h * 0.8))  # handle


def _crate(bm, w, d, h):
    _box(bm, (-w / 2, -d / 2, 0.0), (w / 2, d / 2, h))


LIBRARY = {
    "stationery/books": [("novel", _book, (0.13, 0.20, 0.03), (0.55, 0.12, 0.10, 1)),
                         ("hardback", _book, (0.16, 0.24, 0.035), (0.10, 0.25, 0.45, 1)),
                         ("paperback", _book, (0.11, 0.18, 0.02), (0.85, 0.65, 0.15, 1))],
    "stationery/paper": [("paper_stack", _paper, (0.21, 0.297, 0.012), (0.95, 0.95, 0.92, 1)),
                         ("note_pad", _paper, (0.10, 0.15, 0.008), (0.95, 0.85, 0.30, 1))],
    "stationery/pens": [("pen", _pen, (0.005, 0.14, 12), (0.05, 0.10, 0.60, 1)),
                        ("pencil", _pen, (0.0045, 0.175, 6), (0.90, 0.70, 0.10, 1))],
    "kitchen/mugs": [("mug", _mug, (0.04, 0.095), (0.85, 0.85, 0.82, 1)),
                     ("cup", _mug, (0.035, 0.08), (0.70, 0.20, 0.20, 1))],
    "storage/boxes": [("small_box", _crate, (0.15, 0.10, 0.08), (0.60, 0.45, 0.28, 1)),
                      ("shoe_box", _crate, (0.30, 0.18, 0.11), (0.35, 0.35, 0.38, 1))],
}


def build_library(scene, name="Clutter Library"):
    """The procedural clutter library collection tree (hidden); returns its root collection."""
    root = _collection(name, scene.collection)
    classes = {"": root}
    for path in sorted(set(LIBRARY) | set(LIBRARY_PARAMS)):
        parts = path.split("/")
        for i in range(1, len(parts) + 1):
            sub = "/".join(parts[:i])
            if sub not in classes:
                classes[sub] = _collection(parts[i - 1], classes["/".join(parts[:i - 1])])
    for path, params in LIBRARY_PARAMS.items():
        for k, v in params.items():
            classes[path][k] = v
    for path, items in LIBRARY.items():
        for item_name, builder, args, colour in items:
            bm = bmesh.new()
            builder(bm, *args)
            mesh = bpy.data.meshes.new(item_name)
            bm.to_mesh(mesh)
            bm.free()
            mesh.materials.append(_material(f"demo {item_name}", colour))
            obj = bpy.data.objects.new(item_name, mesh)
            obj["clutter_item_name"] = item_name
            classes[path].objects.link(obj)
    root.hide_viewport = True
    root.hide_render = True
    return root


# --------------------------------------------------------------------------
# camera and render settings


def frame_camera(scene, objects, direction=(0.75, -1.0, 0.8), lens=35.0, margin=1.05, new=False):
    """A camera looking along -direction at the objects, at the least distance that shows them all:
    the "Clutter Camera" (made if missing), or with ``new`` one of its own, which touches no other."""
    pts = [o.matrix_world @ Vector(c) for o in objects for c in o.bound_box]
    lo = Vector((min(p.x for p in pts), min(p.y for p in pts), min(p.z for p in pts)))
    hi = Vector((max(p.x for p in pts), max(p.y for p in pts), max(p.z for p in pts)))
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
    elif engine == "CYCLES":
        scene.cycles.samples = 32
        scene.cycles.device = "CPU"
        scene.cycles.use_denoising = cycles_can_denoise()
        if scene.cycles.use_denoising:
            scene.cycles.denoiser = "OPENIMAGEDENOISE"
    return made


def build(scene=None, with_library=True):
    """Build the whole demo in ``scene`` (default: the current one) and point its settings at it."""
    scene = scene or bpy.context.scene
    room, furniture = build_room(scene)
    library = build_library(scene) if with_library else None
    if hasattr(scene, "clutter"):
        props = scene.clutter
        props.library_source = "COLLECTION"
        if library is not None:
            props.library_collection = library
        props.furniture_collection = furniture
        props.count = 40
    render_settings(scene)
    frame_camera(scene, list(furniture.all_objects))
    return {"room": room, "furniture": furniture, "library": library}
