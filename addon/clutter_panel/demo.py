"""The embedded demo: a procedural living room and study, and a procedural clutter library.

Nothing is fetched: every mesh is built here and in :mod:`procedural` with bmesh, so the demo can be
committed and run anywhere. :func:`build` makes, in the scene:

* ``Room`` (a plank floor, a rug, two walls, the back one with a window, and skirting; obstacles,
  never furniture),
* ``Furniture`` with one tagged child collection per piece: a desk with a drawer unit, a bookcase,
  a coffee table with a lower shelf, a sofa with seat and back cushions, and a chest of drawers
  whose three closed drawers are separate objects inside the carcass,
* ``Clutter Library`` (hidden): classes stationery/{books, paper, pens}, kitchen/{mugs, bottles,
  plates, bowls} and storage/boxes, with class parameters as custom properties: books with covers
  and page blocks in several sizes and colours, mugs with handles, bottles, plates, bowls, pens,
  stacks of paper and boxes with lids,
* lights and a world for Eevee, a camera that frames the furniture, and Workbench render settings.
"""

from __future__ import annotations

import math
from typing import Tuple

import bpy

from . import procedural as pm
from .properties import set_tag
from .render import frame_camera, render_settings

Box = Tuple[Tuple[float, float, float], Tuple[float, float, float]]

# How many items the demo asks for (scripts/demo.sh passes it, the panel's Build Demo sets it): at
# 40 the judge finds none cutting in, floating, perched or moved over seeds 0 to 3.
COUNT = 40

# Tags of the furniture collections: composition, F_A, F_N.
TAGS = {
    "Desk": ({"stationery/books": 0.25, "stationery/paper": 0.25, "stationery/pens": 0.2, "kitchen/mugs": 0.2,
              "kitchen/bottles": 0.1}, 1.0, 0.7),
    "Bookcase": ({"stationery/books": 0.75, "storage/boxes": 0.15, "kitchen/bowls": 0.1}, 1.2, 0.9),
    "Coffee Table": ({"stationery/books": 0.3, "kitchen/mugs": 0.25, "kitchen/plates": 0.15, "kitchen/bowls": 0.1,
                      "stationery/paper": 0.2}, 0.8, 0.6),
    "Sofa": ({"stationery/books": 0.5, "stationery/paper": 0.5}, 0.3, 0.3),
    "Chest of Drawers": ({"storage/boxes": 0.4, "stationery/books": 0.3, "kitchen/bottles": 0.15,
                          "kitchen/bowls": 0.15}, 0.7, 0.8),
}

# Library: class path -> parameters (custom properties of its collection).
LIBRARY_PARAMS = {
    "stationery": {"neatness": 0.7},
    "stationery/books": {"batch_likelihood": 0.7, "pattern_boundary_alignment": 1.5, "pattern_positional": 1.5},
    "stationery/paper": {"batch_likelihood": 0.6, "neatness": 0.8},
    "stationery/pens": {"batch_likelihood": 0.4, "neatness": 0.5},
    "kitchen": {"neatness": 0.4},
    "kitchen/mugs": {"batch_likelihood": 0.2, "pattern_default_orientation": 3.0},
    "kitchen/bottles": {"batch_likelihood": 0.3, "pattern_default_orientation": 4.0},
    "kitchen/plates": {"batch_likelihood": 0.5, "pattern_default_orientation": 4.0},
    "kitchen/bowls": {"batch_likelihood": 0.3, "pattern_default_orientation": 4.0},
    "storage": {"neatness": 0.9},
    "storage/boxes": {"batch_likelihood": 0.5, "pattern_default_orientation": 2.0},
}

# Materials: name -> (colour, roughness, metallic).
PAGES = ("pages", (0.86, 0.82, 0.72), 0.8)
PAPER = ("paper", (0.93, 0.93, 0.90), 0.85)


def _book(cover, w, d, t, hard=True):
    kw = {"cover": 0.0025, "inset": 0.003} if hard else {"cover": 0.0008, "inset": 0.0006}
    return (pm.book, (w, d, t), kw, [(f"cover {cover[0]}", cover[1], 0.55 if hard else 0.4), PAGES])


# Items: class path -> [(name, generator, args, kwargs, [material specs in slot order])].
LIBRARY = {
    "stationery/books": [
        ("novel", *_book(("oxblood", (0.42, 0.07, 0.06)), 0.13, 0.20, 0.03)),
        ("hardback", *_book(("navy", (0.06, 0.12, 0.30)), 0.16, 0.24, 0.035)),
        ("paperback", *_book(("mustard", (0.80, 0.55, 0.10)), 0.11, 0.18, 0.02, hard=False)),
        ("atlas", *_book(("forest", (0.10, 0.28, 0.16)), 0.23, 0.31, 0.025)),
        ("journal", *_book(("tan", (0.45, 0.26, 0.12)), 0.12, 0.17, 0.022)),
        ("cookbook", *_book(("teal", (0.05, 0.40, 0.42)), 0.19, 0.25, 0.028)),
        ("pocket_book", *_book(("cream", (0.85, 0.80, 0.62)), 0.105, 0.17, 0.015, hard=False)),
    ],
    "stationery/paper": [
        ("paper_stack", pm.paper_stack, (0.21, 0.297, 0.012), {}, [PAPER, ("paper top", (0.96, 0.96, 0.95), 0.85)]),
        ("note_pad", pm.note_pad, (0.10, 0.15, 0.008), {},
         [("pad", (0.95, 0.86, 0.35), 0.8), ("card", (0.40, 0.33, 0.25), 0.9), ("binding", (0.15, 0.15, 0.17), 0.5)]),
    ],
    "stationery/pens": [
        ("pen", pm.pen, (0.005, 0.14, 12), {"tip": 0.02, "cap": 0.045},
         [("pen body", (0.03, 0.06, 0.45), 0.3), ("pen grip", (0.08, 0.08, 0.09), 0.5),
          ("steel", (0.75, 0.75, 0.76), 0.25, 1.0), ("pen cap", (0.02, 0.04, 0.30), 0.3)]),
        ("pencil", pm.pen, (0.0045, 0.175, 6), {},
         [("pencil paint", (0.90, 0.62, 0.05), 0.45), ("pencil wood", (0.80, 0.62, 0.42), 0.8),
          ("graphite", (0.08, 0.08, 0.08), 0.4)]),
    ],
    "kitchen/mugs": [
        ("mug", pm.mug, (0.04, 0.095), {},
         [("mug glaze", (0.88, 0.87, 0.83), 0.25), ("mug inside", (0.80, 0.79, 0.75), 0.3)]),
        ("cup", pm.mug, (0.035, 0.08), {},
         [("cup glaze", (0.62, 0.14, 0.12), 0.25), ("cup inside", (0.85, 0.83, 0.78), 0.3)]),
    ],
    "kitchen/bottles": [
        ("wine_bottle", pm.bottle, (0.037, 0.30, 0.013), {},
         [("bottle glass", (0.05, 0.16, 0.07), 0.1), ("wine label", (0.88, 0.84, 0.72), 0.7),
          ("foil", (0.35, 0.05, 0.07), 0.3, 0.8)]),
        ("water_bottle", pm.bottle, (0.032, 0.21, 0.013), {},
         [("bottle blue", (0.20, 0.45, 0.65), 0.15), ("water label", (0.95, 0.95, 0.95), 0.6),
          ("bottle cap", (0.95, 0.95, 0.95), 0.5)]),
    ],
    "kitchen/plates": [
        ("plate", pm.plate, (0.12,), {}, [("china", (0.92, 0.92, 0.90), 0.2)]),
        ("side_plate", pm.plate, (0.09,), {"h": 0.018}, [("china blue", (0.35, 0.50, 0.68), 0.2)]),
    ],
    "kitchen/bowls": [
        ("bowl", pm.bowl, (0.075, 0.06), {},
         [("bowl glaze", (0.55, 0.30, 0.18), 0.3), ("bowl inside", (0.90, 0.86, 0.78), 0.3)]),
    ],
    "storage/boxes": [
        ("small_box", pm.storage_box, (0.15, 0.10, 0.08), {"lid": 0.015},
         [("kraft", (0.55, 0.40, 0.24), 0.85), ("kraft lid", (0.50, 0.36, 0.21), 0.85)]),
        ("shoe_box", pm.storage_box, (0.30, 0.18, 0.11), {},
         [("box grey", (0.30, 0.31, 0.33), 0.8), ("box lid", (0.80, 0.30, 0.22), 0.7)]),
    ],
}


def _materials(specs):
    return [pm.material(f"demo {spec[0]}", spec[1], *spec[2:]) for spec in specs]


def _collection(name, parent):
    coll = bpy.data.collections.new(name)
    parent.children.link(coll)
    coll["clutter_name"] = name
    return coll


# Furniture and room materials.
WOOD = ("walnut", (0.23, 0.12, 0.06), 0.45)
LIGHT_WOOD = ("oak", (0.55, 0.38, 0.22), 0.5)
PAINTED = ("painted wood", (0.85, 0.84, 0.80), 0.5)
BLACK_METAL = ("black metal", (0.03, 0.03, 0.03), 0.35, 1.0)
BRASS = ("brass", (0.80, 0.60, 0.30), 0.3, 1.0)
FABRIC = ("sofa fabric", (0.16, 0.25, 0.30), 0.95)
CUSHION = ("cushion fabric", (0.20, 0.30, 0.36), 0.95)
WALL = ("wall paint", (0.78, 0.74, 0.66), 0.9)
FLOOR = ("floor boards", (0.36, 0.22, 0.12), 0.4)
RUG = ("rug", (0.55, 0.22, 0.15), 1.0)
FRAME = ("window frame", (0.93, 0.93, 0.91), 0.4)


def _object(name, coll, materials, parts):
    """A mesh object of boxes: ``parts`` is [(lo, hi, material index, bevel)] or (lo, hi)."""
    def build(bm):
        for part in parts:
            lo, hi = part[0], part[1]
            mat = part[2] if len(part) > 2 else 0
            bevel = part[3] if len(part) > 3 else 0.0
            top = part[4] if len(part) > 4 else True
            pm.box(bm, lo, hi, mat=mat, bevel=bevel, segments=3, top=top)
    return pm.make_object(name, build, _materials(materials), coll)


def build_room(scene):
    """Floor, walls and the five pieces of furniture; returns (room coll, furniture coll)."""
    room = _collection("Room", scene.collection)
    _object("floor", room, [FLOOR], [((-3.0, -2.5, -0.02), (3.5, 2.6, 0.0))])
    _object("rug", room, [RUG], [((-2.2, -1.3, 0.0), (0.4, 0.5, 0.008))])
    # The back wall, with a window over the desk: four pieces round the opening, a frame, a sill.
    wx0, wx1, wz0, wz1 = -2.35, -1.25, 1.0, 2.15
    _object("wall_back", room, [WALL], [((-3.0, 2.5, 0.0), (3.5, 2.6, wz0)), ((-3.0, 2.5, wz1), (3.5, 2.6, 2.6)),
                                        ((-3.0, 2.5, wz0), (wx0, 2.6, wz1)), ((wx1, 2.5, wz0), (3.5, 2.6, wz1))])
    f = 0.05
    xm = (wx0 + wx1) / 2
    _object("window", room, [FRAME], [
        ((wx0, 2.52, wz0), (wx1, 2.58, wz0 + f)), ((wx0, 2.52, wz1 - f), (wx1, 2.58, wz1)),  # frame
        ((wx0, 2.52, wz0), (wx0 + f, 2.58, wz1)), ((wx1 - f, 2.52, wz0), (wx1, 2.58, wz1)),
        ((xm - 0.02, 2.53, wz0), (xm + 0.02, 2.57, wz1)),  # mullion
        ((wx0 - 0.05, 2.44, wz0 - 0.03), (wx1 + 0.05, 2.52, wz0))])  # sill
    _object("wall_left", room, [WALL], [((-3.1, -2.5, 0.0), (-3.0, 2.6, 2.6))])
    _object("skirting", room, [PAINTED], [((-3.0, 2.485, 0.0), (3.5, 2.5, 0.08)),
                                          ((-3.0, -2.5, 0.0), (-2.985, 2.485, 0.08))])

    furniture = _collection("Furniture", scene.collection)
    colls = {name: _collection(name, furniture) for name in TAGS}

    # Desk against the back wall: top 1.4 x 0.7 at 0.75 on black legs, a drawer unit under its right.
    x0, y0 = -2.5, 1.7
    desk = [((x0, y0, 0.72), (x0 + 1.4, y0 + 0.7, 0.75), 0)]
    for dx in (0.03, 1.33):
        for dy in (0.03, 0.63):
            desk.append(((x0 + dx, y0 + dy, 0.0), (x0 + dx + 0.04, y0 + dy + 0.04, 0.72), 1))
    desk.append(((x0 + 0.85, y0 + 0.08, 0.56), (x0 + 1.3, y0 + 0.66, 0.72), 0, 0.0, False))  # drawer unit
    desk.append(((x0 + 1.03, y0 + 0.065, 0.625), (x0 + 1.12, y0 + 0.08, 0.64), 2))  # its pull
    _object("desk", colls["Desk"], [LIGHT_WOOD, BLACK_METAL, BRASS], desk)

    # Open bookcase: 0.9 wide, 0.3 deep, 1.8 tall; bottom, three shelves, top, sides, back.
    x0, y0 = -0.6, 2.2
    bc = [((x0, y0, 0.0), (x0 + 0.02, y0 + 0.3, 1.8)), ((x0 + 0.88, y0, 0.0), (x0 + 0.9, y0 + 0.3, 1.8)),
          ((x0, y0 + 0.28, 0.0), (x0 + 0.9, y0 + 0.3, 1.8), 1)]
    for z in (0.05, 0.45, 0.85, 1.25, 1.78):
        bc.append(((x0 + 0.02, y0, z - 0.02), (x0 + 0.88, y0 + 0.28, z)))
    _object("bookcase", colls["Bookcase"], [WOOD, ("bookcase back", (0.16, 0.08, 0.04), 0.6)], bc)

    # Coffee table in front of the sofa: top 1.0 x 0.55 at 0.45, a shelf under it.
    x0, y0 = -1.5, -0.55
    ct = [((x0, y0, 0.42), (x0 + 1.0, y0 + 0.55, 0.45))]
    for dx in (0.03, 0.92):
        for dy in (0.03, 0.47):
            ct.append(((x0 + dx, y0 + dy, 0.0), (x0 + dx + 0.05, y0 + dy + 0.05, 0.42)))
    ct.append(((x0 + 0.08, y0 + 0.08, 0.12), (x0 + 0.92, y0 + 0.47, 0.14), 0))
    _object("coffee_table", colls["Coffee Table"], [WOOD], ct)

    # Sofa along the left wall, facing the table: legs, a base, a back, two arms, three seat
    # cushions and three back cushions (one object, so its cushions' tops are its regions).
    x0, y0, length, depth = -2.95, -1.1, 1.8, 0.95
    arm, back = 0.18, 0.16
    sofa = []
    for dx in (0.04, depth - 0.09):
        for dy in (0.04, length - 0.09):
            sofa.append(((x0 + dx, y0 + dy, 0.0), (x0 + dx + 0.05, y0 + dy + 0.05, 0.1), 2))
    sofa.append(((x0, y0, 0.1), (x0 + depth, y0 + length, 0.3), 0, 0.01))  # base
    sofa.append(((x0, y0, 0.3), (x0 + back, y0 + length, 0.85), 0, 0.03))  # back
    for ya in (y0, y0 + length - arm):
        sofa.append(((x0 + back, ya, 0.3), (x0 + depth, ya + arm, 0.62), 0, 0.04))  # arms
    inner = (length - 2 * arm - 0.012) / 3
    for i in range(3):
        ya = y0 + arm + 0.003 + i * (inner + 0.003)
        sofa.append(((x0 + back + 0.17, ya, 0.3), (x0 + depth - 0.01, ya + inner, 0.45), 1, 0.035))  # seat
        sofa.append(((x0 + back + 0.003, ya, 0.3), (x0 + back + 0.165, ya + inner, 0.8), 1, 0.05))  # back
    _object("sofa", colls["Sofa"], [FABRIC, CUSHION, WOOD], sofa)

    # Chest of drawers against the back wall: carcass 0.9 x 0.45 x 0.95 with three closed drawers.
    x0, y0, w, d = 1.3, 2.05, 0.9, 0.45
    carcass = [((x0, y0, 0.92), (x0 + w, y0 + d, 0.95)),          # top
               ((x0, y0, 0.0), (x0 + 0.02, y0 + d, 0.92)),         # sides
               ((x0 + w - 0.02, y0, 0.0), (x0 + w, y0 + d, 0.92)),
               ((x0 + 0.02, y0 + d - 0.02, 0.0), (x0 + w - 0.02, y0 + d, 0.92)),  # back
               ((x0 + 0.02, y0, 0.0), (x0 + w - 0.02, y0 + d - 0.02, 0.05))]      # plinth
    for z in (0.33, 0.62):
        carcass.append(((x0 + 0.02, y0 + 0.02, z - 0.01), (x0 + w - 0.02, y0 + d - 0.02, z)))  # runners
    _object("chest_of_drawers", colls["Chest of Drawers"], [PAINTED], carcass)
    for i, (z0, z1) in enumerate(((0.05, 0.32), (0.34, 0.61), (0.63, 0.91))):
        xa, xb = x0 + 0.025, x0 + w - 0.025
        ya, yb = y0, y0 + d - 0.03
        drawer = [((xa, ya, z0), (xb, ya + 0.02, z1)),            # front, flush with the carcass
                  ((xa, ya + 0.02, z0), (xb, yb, z0 + 0.01)),      # bottom
                  ((xa, yb - 0.01, z0), (xb, yb, z1 - 0.03)),      # back
                  ((xa, ya + 0.02, z0), (xa + 0.01, yb, z1 - 0.03)),
                  ((xb - 0.01, ya + 0.02, z0), (xb, yb, z1 - 0.03))]
        zm = (z0 + z1) / 2
        for xm in (x0 + 0.25, x0 + w - 0.25):
            drawer.append(((xm - 0.05, ya - 0.015, zm - 0.008), (xm + 0.05, ya, zm + 0.008), 1))  # pulls
        _object(f"chest_drawer_{i + 1}", colls["Chest of Drawers"], [PAINTED, BRASS], drawer)

    for name, (composition, attraction, neatness) in TAGS.items():
        if hasattr(colls[name], "clutter_tag"):  # the add-on is registered
            set_tag(colls[name].clutter_tag, composition, attraction, neatness)
    return room, furniture


# --------------------------------------------------------------------------
# the procedural library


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
        for item_name, generator, args, kwargs, materials in items:
            obj = pm.make_object(item_name, lambda bm, g=generator, a=args, k=kwargs: g(bm, *a, **k),
                                 _materials(materials), classes[path])
            obj["clutter_item_name"] = item_name
    root.hide_viewport = True
    root.hide_render = True
    return root


# --------------------------------------------------------------------------
# lights and world


def build_lights(scene):
    """A sun through the window, a soft ceiling light and a fill from the camera's side."""
    made = []
    for name, kind, loc, rot, energy, extra in (
            ("Clutter Sun", "SUN", (-1.8, 4.0, 4.0), (math.radians(50), 0.0, math.radians(200)), 3.0, {"angle": 0.08}),
            ("Clutter Ceiling Light", "AREA", (-0.8, 0.3, 2.55), (0.0, 0.0, 0.0), 160.0, {"size": 2.5}),
            ("Clutter Fill Light", "AREA", (2.5, -3.5, 2.2), (math.radians(60), 0.0, math.radians(35)), 90.0,
             {"size": 3.0})):
        data = bpy.data.lights.new(name, kind)
        data.energy = energy
        data.color = (1.0, 0.95, 0.88) if kind != "SUN" else (1.0, 0.93, 0.82)
        for k, v in extra.items():
            setattr(data, k, v)
        if hasattr(data, "use_contact_shadow"):
            data.use_contact_shadow = True
        obj = bpy.data.objects.new(name, data)
        obj.location, obj.rotation_euler = loc, rot
        scene.collection.objects.link(obj)
        made.append(obj)
    if scene.world is None:
        scene.world = bpy.data.worlds.new("Clutter Demo World")
        scene.world.color = (0.62, 0.64, 0.68)
        scene.world.use_nodes = True
        bg = scene.world.node_tree.nodes.get("Background")
        if bg is not None:
            bg.inputs["Color"].default_value = (0.55, 0.62, 0.72, 1.0)
            bg.inputs["Strength"].default_value = 0.35
    return made


def build(scene=None, with_library=True):
    """Build the whole demo in ``scene`` (default: the current one) and point its settings at it."""
    scene = scene or bpy.context.scene
    room, furniture = build_room(scene)
    library = build_library(scene) if with_library else None
    build_lights(scene)
    if hasattr(scene, "clutter"):
        props = scene.clutter
        props.library_source = "COLLECTION"
        if library is not None:
            props.library_collection = library
        props.furniture_collection = furniture
        props.count = COUNT
    render_settings(scene)
    frame_camera(scene, list(furniture.all_objects))
    return {"room": room, "furniture": furniture, "library": library}
