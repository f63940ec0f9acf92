"""A room of shared furniture and the whole shared clutter library, and an independent judge of a result.

Used by test_real_room.py, test_room_regions.py and bench/room_bench.py (issues 8 and 12):

* :func:`build_room` builds a procedural room shell (one object named :data:`ROOM_NAME`: floor,
  four walls and a ceiling, 5 x 5 x 2.7 m, faces pointing inward) and imports seven pieces of the
  shared furniture into it, each put on the floor by its bounding box (several models' origins are
  not at their base); :func:`add_trim` adds baseboards, a door frame, a sill and a picture rail.
  ``build_room(assets_dir, SHOP, size=SHOP_SIZE)`` builds the shop instead (issue 20's big scene:
  a 10 x 8 x 3 m shell, 14 shelving units and bookcases along the walls and in two free-standing
  rows, three desks and tables; room for well over 1,200 items).
* :func:`load_library` imports the 42 clutter models of ``../shared/assets``' README ("Clutter"
  list), or some of them, as a folder library through the add-on's own folder import (symlinks in
  a temporary folder, never copies), sorted into sensible classes.
* :func:`run_judge` runs ``../shared/tools/judge.py`` in a fresh Blender on a before and an after
  .blend and returns its JSON report.
* :func:`pile_heights` measures how far each placed item's top lies above its region.

Only bpy, mathutils and the add-on's import helpers are used here; no test framework, so the
benchmark can import it too.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import tempfile
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import bpy
from mathutils import Matrix, Vector

from clutter_panel import library_io, scene_io

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
JUDGE = os.path.normpath(os.path.join(REPO, "..", "shared", "tools", "judge.py"))
ASSETS = os.path.normpath(os.path.join(REPO, "..", "shared", "assets", "base_meshes", "models"))

ROOM_SIZE = (5.0, 5.0, 2.7)  # x, y, z in metres; the floor spans [-2.5, 2.5]^2 at z = 0
WALL_GAP = 0.01              # furniture stands this far from the wall it backs onto
# The add-on orders furniture by object name (gathering.gather_furniture), and each object's index
# seeds its regions' random streams. Named to sort after every furniture object, the room leaves
# those indices, and so every verdict, the same when it is deleted (test_room_regions checks that).
ROOM_NAME = "walls"

# name, yaw in degrees, (x, y) of its bounding box's centre, wall it backs onto (or None).
# The models' fronts face -Y (drawer handles stick out that way), so a yaw of 0 puts the back on +Y.
# Backing onto a wall overrides the coordinate across that wall.
FURNITURE: Sequence[Tuple[str, float, Tuple[float, float], Optional[str]]] = (
    ("medieval_bookcase", 0.0, (-1.3, 0.0), "N"),
    ("chest_of_drawers_01", 0.0, (0.6, 0.0), "N"),
    ("shelving_unit", 90.0, (0.0, 0.3), "W"),
    ("filing_cabinet", -90.0, (0.0, 1.5), "E"),
    ("bedside_table_01", -90.0, (0.0, -0.5), "E"),
    ("office_desk", 0.0, (0.6, -1.6), None),
    ("coffee_table", 0.0, (-0.8, -0.3), None),
)

# The shop of issue 20's benchmark: the same form as FURNITURE, in a room of SHOP_SIZE (the floor
# spans [-5, 5] x [-4, 4]). A model may come more than once; build_room names the copies after the
# first name_2, name_3, ... Every name must sort before ROOM_NAME ("walls"), so no writing_desk.
SHOP_SIZE = (10.0, 8.0, 3.0)
SHOP: Sequence[Tuple[str, float, Tuple[float, float], Optional[str]]] = (
    # along the north wall, fronts to the room
    ("industrial_shelving_01", 0.0, (-3.9, 0.0), "N"),
    ("medieval_bookcase", 0.0, (-2.3, 0.0), "N"),
    ("storage_shelving_01", 0.0, (-1.1, 0.0), "N"),
    ("industrial_shelving_01", 0.0, (0.6, 0.0), "N"),
    ("medieval_bookcase", 0.0, (2.2, 0.0), "N"),
    # along the south wall
    ("industrial_shelving_01", 180.0, (-3.6, 0.0), "S"),
    ("shelving_unit", 180.0, (-1.6, 0.0), "S"),
    ("storage_shelving_01", 180.0, (1.2, 0.0), "S"),
    # the west and east walls
    ("medieval_bookcase", 90.0, (0.0, 1.6), "W"),
    ("honeycomb_shelving", -90.0, (0.0, 0.6), "E"),
    # two free-standing rows across the middle, each of two open racks facing opposite ways
    ("industrial_shelving_01", 0.0, (-2.4, 1.3), None),
    ("industrial_shelving_01", 180.0, (0.2, 1.3), None),
    ("industrial_shelving_01", 180.0, (-2.4, -1.2), None),
    ("industrial_shelving_01", 0.0, (0.2, -1.2), None),
    # the counter and tables, in the east part
    ("office_desk", 0.0, (2.8, 1.0), None),
    ("square_table", 0.0, (2.8, -1.2), None),
    ("coffee_table_02", 0.0, (2.6, -2.6), None),
)

# The assets README's "Clutter" list, in sensible classes (class path -> models).
CLUTTER_CLASSES: Dict[str, Sequence[str]] = {
    "paper/books": ("book_01",),
    "paper/sheets": ("paper_pad", "office_folder", "clipboard", "sticky_note_pad"),
    "paper/files": ("ring_binder", "desk_calendar"),
    "stationery/writing": ("pen_01", "pencil"),
    "stationery/holders": ("pen_tidy", "paper_tidy", "letter_rack_01"),
    "stationery/tools": ("stapler", "magnifying_glass"),
    "electronics": ("computer_keyboard", "computer_mouse_01", "computer_screen", "desk_lamp"),
    "decor": ("photo_frame", "globe", "flower_pot", "candle_holder_01", "tealight", "cushion_01"),
    "tableware/dishes": ("plate", "bowl_01", "fruit_bowl_01", "tea_tray_01"),
    "tableware/pots": ("mug", "coffee_cup", "teapot", "salt_shaker"),
    "tableware/glasses": ("whiskey_glass", "wine_glass", "glass_jar_01"),
    "tableware/bottles": ("wine_bottle", "plastic_bottle_01", "soda_can"),
    "boxes": ("cardboard_box_01", "storage_box", "product_box", "take_away_box_01"),
}
CLUTTER_MODELS: List[str] = [m for names in CLUTTER_CLASSES.values() for m in names]
assert len(CLUTTER_MODELS) == 42 and len(set(CLUTTER_MODELS)) == 42


def model_path(assets_dir: str, name: str) -> str:
    return os.path.join(assets_dir, name, name + ".glb")


# --------------------------------------------------------------------------
# the room


def room_shell(name: str = ROOM_NAME, size: Tuple[float, float, float] = ROOM_SIZE):
    """One mesh object: floor, four walls and a ceiling, every face's normal pointing into the room."""
    hx, hy, h = size[0] / 2, size[1] / 2, size[2]
    v = [(-hx, -hy, 0), (hx, -hy, 0), (hx, hy, 0), (-hx, hy, 0),
         (-hx, -hy, h), (hx, -hy, h), (hx, hy, h), (-hx, hy, h)]
    faces = [
        (0, 1, 2, 3),  # floor, normal +Z
        (4, 7, 6, 5),  # ceiling, normal -Z
        (0, 4, 5, 1),  # south wall (y = -hy), normal +Y
        (2, 6, 7, 3),  # north wall (y = +hy), normal -Y
        (3, 7, 4, 0),  # west wall (x = -hx), normal +X
        (1, 5, 6, 2),  # east wall (x = +hx), normal -X
    ]
    me = bpy.data.meshes.new(name)
    me.from_pydata(v, [], faces)
    me.update()
    obj = bpy.data.objects.new(name, me)
    # Checked here, so a change to the face list cannot silently turn a face outward.
    for p in me.polygons:
        centre = Vector(p.center)
        inward = Vector((0, 0, h / 2)) - centre
        assert p.normal.dot(inward) > 0, f"room face {p.index} points outward"
    return obj


# Room trim (issue 21, item 4), as separate objects a room model brings: name -> boxes (lo, hi).
# Named after ROOM_NAME so that they sort after every furniture object, as the room does. The
# baseboards are 9 mm thick (the furniture stands 1 cm off its wall) with a 5 mm step, so each top
# is two strips a region finder sees; the door frame and door stand in the east wall (3 cm out of
# both of its sides), the sill in the south wall, 5 cm into the room; the picture rail runs along
# the north wall at 2.3 m.
def _trim_boxes(size=ROOM_SIZE):
    hx, hy = size[0] / 2, size[1] / 2

    def baseboard(axis, face, inward, lo, hi):
        boxes = []
        for depth, height in ((0.009, 0.08), (0.004, 0.1)):
            a, b = sorted((face, face + inward * depth))
            boxes.append(((a, lo, 0), (b, hi, height)) if axis == 0 else ((lo, a, 0), (hi, b, height)))
        return boxes

    door = (0.6, 1.5)  # its opening along y in the east wall
    jamb = 0.06
    return {
        "walls_baseboard_n": baseboard(1, hy, -1, -hx, hx),
        "walls_baseboard_s": baseboard(1, -hy, 1, -hx, hx),
        "walls_baseboard_w": baseboard(0, -hx, 1, -hy, hy),
        "walls_baseboard_e1": baseboard(0, hx, -1, -hy, door[0] - jamb),
        "walls_baseboard_e2": baseboard(0, hx, -1, door[1] + jamb, hy),
        "walls_door_frame": [((hx - 0.03, door[0] - jamb, 0), (hx + 0.03, door[0], 2.1)),
                             ((hx - 0.03, door[1], 0), (hx + 0.03, door[1] + jamb, 2.1)),
                             ((hx - 0.03, door[0], 2.04), (hx + 0.03, door[1], 2.1))],
        "walls_door": [((hx, door[0], 0), (hx + 0.04, door[1], 2.04))],
        "walls_sill": [((-0.6, -hy - 0.05, 0.9), (0.6, -hy + 0.05, 0.93))],
        "walls_picture_rail": [((-hx, hy - 0.02, 2.3), (hx, hy, 2.34))],
    }


def boxes_object(name: str, boxes):
    """One mesh object of axis-aligned boxes (6 outward quads each)."""
    verts, faces = [], []
    for lo, hi in boxes:
        k = len(verts)
        verts += [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
        faces += [(k + a, k + b, k + c, k + d) for a, b, c, d in
                  ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5))]
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], faces)
    me.update()
    return bpy.data.objects.new(name, me)


def add_trim(scene=None, size=ROOM_SIZE):
    """Baseboards, a door frame and its door, a window sill and a picture rail on the walls of
    :func:`room_shell`, in the "Room" collection (made if missing); the new objects."""
    scene = scene or bpy.context.scene
    coll = bpy.data.collections.get("Room")
    if coll is None:
        coll = bpy.data.collections.new("Room")
        scene.collection.children.link(coll)
    out = []
    for name, boxes in _trim_boxes(size).items():
        obj = boxes_object(name, boxes)
        coll.objects.link(obj)
        out.append(obj)
    bpy.context.view_layer.update()
    return out


def _world_bounds(objects) -> Tuple[Vector, Vector]:
    pts = [o.matrix_world @ Vector(c) for o in objects if o.type in scene_io.MESH_LIKE_TYPES for c in o.bound_box]
    lo = Vector([min(p[i] for p in pts) for i in range(3)])
    hi = Vector([max(p[i] for p in pts) for i in range(3)])
    return lo, hi


def _place_on_floor(roots, objects, yaw_deg: float, xy: Tuple[float, float], wall: Optional[str],
                    size=ROOM_SIZE, gap: float = WALL_GAP, z: float = 0.0) -> None:
    """Turn the model about Z, then move it so its bounding box stands on height ``z`` (the floor,
    else a top it stands on) at ``xy`` (backed onto ``wall`` ``gap`` away, when given)."""
    turn = Matrix.Rotation(math.radians(yaw_deg), 4, "Z")
    for r in roots:
        r.matrix_world = turn @ r.matrix_world
    bpy.context.view_layer.update()
    lo, hi = _world_bounds(objects)
    centre = (lo + hi) / 2
    target = Vector((xy[0], xy[1], 0.0))
    hx, hy = size[0] / 2, size[1] / 2
    if wall == "N":
        target.y = hy - gap - (hi.y - lo.y) / 2
    elif wall == "S":
        target.y = -hy + gap + (hi.y - lo.y) / 2
    elif wall == "E":
        target.x = hx - gap - (hi.x - lo.x) / 2
    elif wall == "W":
        target.x = -hx + gap + (hi.x - lo.x) / 2
    shift = Vector((target.x - centre.x, target.y - centre.y, z - lo.z))
    for r in roots:
        r.matrix_world = Matrix.Translation(shift) @ r.matrix_world
    bpy.context.view_layer.update()


def import_model(assets_dir: str, name: str, collection) -> List:
    """Shared model ``name`` imported into ``collection`` alone; its new objects."""
    path = model_path(assets_dir, name)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"model missing: {path}")
    new = scene_io.import_gltf(path)
    for o in new:
        for c in list(o.users_collection):
            c.objects.unlink(o)
        collection.objects.link(o)
    return new


def build_room(assets_dir: str, layout=FURNITURE, scene=None, size=ROOM_SIZE):
    """The room shell (``size``: x, y, z in metres) and its furniture in the current scene:
    (room object, furniture).

    ``furniture`` maps each model name of ``layout`` to its mesh objects, the carcass first, then
    its drawers by name. A model's second, third, ... copy is keyed ``name_2``, ``name_3``, ...,
    and its carcass and root are named so (the first copy keeps the model's names). The room goes
    into a "Room" collection, the furniture into "Furniture" (its drawers are separate objects,
    parented as the models have them). Neither collection is meant
    to be given to the add-on as its furniture: the tests run with no furniture collection set.
    """
    scene = scene or bpy.context.scene
    room_coll = bpy.data.collections.new("Room")
    scene.collection.children.link(room_coll)
    room = room_shell(size=size)
    room_coll.objects.link(room)
    furn_coll = bpy.data.collections.new("Furniture")
    scene.collection.children.link(furn_coll)
    furniture: Dict[str, List] = {}
    copies: Dict[str, int] = {}
    for name, yaw, xy, wall in layout:
        copies[name] = copies.get(name, 0) + 1
        key = name if copies[name] == 1 else f"{name}_{copies[name]}"
        assert key not in furniture, f"layout key {key!r} twice"
        new = import_model(assets_dir, name, furn_coll)
        roots = [o for o in new if o.parent is None]
        for r in roots:
            if r.type == "EMPTY":
                r.name = key + "_root"  # "RootNode", "RootNode.001", ... says nothing
        _place_on_floor(roots, new, yaw, xy, wall, size=size)
        meshes = [o for o in new if o.type in scene_io.MESH_LIKE_TYPES]
        meshes = sorted(meshes, key=lambda o: (_mesh_depth(o), o.name))
        if key != name and meshes and _mesh_depth(meshes[0]) == 0:
            meshes[0].name = key  # "industrial_shelving_01.001" would say less than its layout key
        furniture[key] = meshes
    bpy.context.view_layer.update()
    _check_layout(room, furniture, size)
    return room, furniture


def _mesh_depth(obj) -> int:
    """How many mesh ancestors ``obj`` has: 0 for a model's carcass, 1 for a drawer in it."""
    n, p = 0, obj.parent
    while p is not None:
        n += p.type in scene_io.MESH_LIKE_TYPES
        p = p.parent
    return n


def _check_layout(room, furniture, size=ROOM_SIZE) -> None:
    """Every piece inside the room (of ``size``), on the floor, and no two pieces' boxes
    overlapping; each model one carcass, and the room sorting after every furniture object."""
    hx, hy, h = size[0] / 2, size[1] / 2, size[2]
    for k, meshes in furniture.items():
        assert [_mesh_depth(o) for o in meshes].count(0) == 1, f"{k} has no single carcass"
        late = [o.name for o in meshes if o.name >= room.name]
        assert not late, f"the room {room.name!r} does not sort after {late}"
    boxes = {k: _world_bounds(v) for k, v in furniture.items()}
    for k, (lo, hi) in boxes.items():
        assert abs(lo.z) < 1e-4, f"{k} does not stand on the floor: lowest point {lo.z:.4f}"
        assert -hx < lo.x and hi.x < hx and -hy < lo.y and hi.y < hy and hi.z < h, f"{k} sticks out of the room"
    names = sorted(boxes)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            (alo, ahi), (blo, bhi) = boxes[a], boxes[b]
            apart = any(ahi[j] <= blo[j] or bhi[j] <= alo[j] for j in range(2))
            assert apart, f"{a} and {b} overlap"


# --------------------------------------------------------------------------
# the library


def make_library_folder(assets_dir: str, names: Optional[Iterable[str]] = None, folder: Optional[str] = None) -> str:
    """A folder library of symlinks to the shared models: sub-folders are classes."""
    wanted = list(CLUTTER_MODELS if names is None else names)
    unknown = [n for n in wanted if n not in CLUTTER_MODELS]
    if unknown:
        raise ValueError(f"not in the clutter list: {unknown}")
    folder = folder or tempfile.mkdtemp(prefix="clutter_room_lib_")
    for cls, models in CLUTTER_CLASSES.items():
        for m in models:
            if m not in wanted:
                continue
            src = model_path(assets_dir, m)
            if not os.path.isfile(src):
                raise FileNotFoundError(f"clutter model missing: {src}")
            d = os.path.join(folder, *cls.split("/"))
            os.makedirs(d, exist_ok=True)
            link = os.path.join(d, m + ".glb")
            if not os.path.lexists(link):
                os.symlink(src, link)
    return folder


def load_library(assets_dir: str, names: Optional[Iterable[str]] = None, folder: Optional[str] = None):
    """The clutter models (all 42, or ``names``) as an imported library collection tree.

    The add-on's folder import does the work (one item object per model, its parts merged), so
    the result is what a user gets from a folder library; the collection is hidden, as the
    add-on leaves it. Give it to the add-on as a collection library::

        props.library_source = "COLLECTION"; props.library_collection = load_library(assets_dir)
    """
    names = None if names is None else list(names)
    path = make_library_folder(assets_dir, names, folder)
    warnings: List[str] = []
    coll = library_io.import_folder(path, reuse=False, warnings=warnings)
    if warnings:
        raise RuntimeError("library import: " + "; ".join(warnings))
    got = {o.get("clutter_item_name", o.name) for o in coll.all_objects}
    want = set(CLUTTER_MODELS if names is None else names)
    if got != want:
        raise RuntimeError(f"library import: missing {sorted(want - got)}, unexpected {sorted(got - want)}")
    return coll


# --------------------------------------------------------------------------
# judging


def run_judge(before_blend: str, after_blend: str, report_json: str, timeout: float = 1800) -> Dict:
    """``../shared/tools/judge.py`` on a before and an after .blend, in a fresh Blender; its JSON.

    The judge moves each item's origin to its volume centre on its own copy before the Bullet
    run, since Blender's Bullet puts the centre of mass at the origin.
    """
    if not os.path.isfile(JUDGE):
        raise FileNotFoundError(f"judge not found: {JUDGE}")
    cmd = [bpy.app.binary_path, "-b", "--factory-startup", "-P", JUDGE, "--", before_blend, after_blend, report_json]
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    if p.returncode != 0 or not os.path.isfile(report_json):
        raise RuntimeError(f"judge failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    with open(report_json) as f:
        return json.load(f)


def judge_examples(report: Dict, key: str, limit: int = 8) -> List:
    """A few (name, figures) of the judged items that fail ``key`` (cutting_in, floating, perched, unstable)."""
    out = []
    for name, p in sorted(report["items"].items()):
        if key == "cutting_in":
            bad = bool(p["cuts"])
            fig = p["cuts"][:3]
        elif key == "floating":
            bad = p["gap"] is None or p["gap"] > 0.002
            fig = p["gap"]
        elif key == "perched":
            bad = p["support"] is not None and p["support"] < 0.2 and bool(p["on_clutter"])
            fig = (p["support"], p["on_clutter"][:2])
        elif key == "unstable":
            bad = p.get("bullet_move_m", 0) > 0.01 or p.get("bullet_tilt_deg", 0) > 5
            fig = (p.get("bullet_move_m"), p.get("bullet_tilt_deg"))
        else:
            raise ValueError(key)
        if bad:
            out.append((name, fig))
    return out[:limit]


def save_copy(path: str) -> None:
    """Save the current file to ``path`` without making it the current file."""
    bpy.ops.wm.save_as_mainfile(filepath=path, copy=True, check_existing=False)


def pile_heights(result, objects) -> List[Tuple[str, str, float, float]]:
    """(object, region key, top above the region's top, region clearance) of each placed object.

    ``objects`` are the written objects in the order of ``result.placed``. The region's height is
    the top of its bounds, so an item on a slightly sloping board is not penalised.
    """
    regions = {(r.object_name, int(r.first_polygon)): r for r in result.analysis.regions}
    dg = bpy.context.evaluated_depsgraph_get()
    out = []
    for p, o in zip(result.placed, objects):
        r = regions[(p.region[0], int(p.region[1]))]
        ev = o.evaluated_get(dg)
        me = ev.to_mesh()
        try:
            mw = ev.matrix_world
            top = max((mw @ v.co).z for v in me.vertices)
        finally:
            ev.to_mesh_clear()
        clearance = float(r.clearance)
        out.append((o.name, f"{p.region[0]}:{int(p.region[1])}", top - float(r.bounds_max[2]), clearance))
    return out
