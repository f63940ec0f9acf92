"""Find Regions on real models in a closed room, with default settings and no furniture collection
(issue 8): the room is recognised as a shell, open shelves stay, closed drawers, the floor and the
desk's foot bars go, and removing the room changes no verdict.

Heights are of the shared models (../shared/assets/README.md): medieval_bookcase boards at
0.33 / 0.60 / 0.87 / 1.14; chest_of_drawers_01 drawer bottoms at 0.17 / 0.44 / 0.71;
bedside_table_01 top 0.61 and two drawers over a board at 0.27; filing_cabinet top 1.50 and four
drawers; office_desk top 0.72 and foot bars at 0.03. The room is blender_tests/room.py's.
"""

import pytest

bpy = pytest.importorskip("bpy")

import room as room_builder  # noqa: E402
from clutter_panel import regions  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")

MIN_SHELF_AREA = 0.05  # m²: boards, tops and drawer bottoms; posts, rails and edges are smaller
LOW = 0.1  # m: the default min_height_above_floor


def verdicts(analysis, furniture):
    """(object, first polygon) -> (kept, region) for every region of the furniture."""
    names = {o.name for objects in furniture.values() for o in objects}
    out = {}
    for kept, listed in ((True, analysis.regions), (False, analysis.dropped)):
        for r in listed:
            if r.object_name in names:
                out[r.id] = (kept, r)
    return out


def describe(kept, r):
    state = "kept" if kept else f"dropped: {r.drop_reason}"
    return (f"{r.object_name:>26s} z={r.centroid[2]:6.3f} area={r.area:7.4f} "
            f"visibility={r.visibility:5.2f} clearance={r.clearance:6.3f}  {state}")


def find_regions():
    props = bpy.context.scene.clutter
    assert props.furniture_collection is None
    analysis, _ = regions.find_regions(bpy.context, props, build_preview=False)
    return analysis


def shelves(found, objects):
    """Regions of these objects big enough to hold things, lowest first."""
    names = {o.name for o in objects}
    rows = [(kept, r) for kept, r in found.values() if r.object_name in names and r.area >= MIN_SHELF_AREA]
    return sorted(rows, key=lambda kr: kr[1].centroid[2])


def test_room_regions_on_real_furniture(assets_dir):
    room, furniture = room_builder.build_room(assets_dir)
    analysis = find_regions()
    found = verdicts(analysis, furniture)
    print("\nin the room:")
    for kept, r in sorted(found.values(), key=lambda kr: (kr[1].object_name, kr[1].centroid[2])):
        print(describe(kept, r))
    assert analysis.shells == [room.name]

    # The room carries nothing: its floor is dropped with its reason, and listed as such.
    room_regions = [r for r in analysis.regions if r.object_name == room.name]
    assert room_regions == []
    floor = [r for r in analysis.dropped if r.object_name == room.name]
    assert floor and all("floor_regions" in r.drop_reason for r in floor)
    rows = {(row.object_name, row.first_polygon): row for row in bpy.context.scene.clutter.regions}
    assert all(rows[r.id].dropped and "floor" in rows[r.id].drop_reason for r in floor)

    # Every open board of both shelf units is kept.
    boards = shelves(found, furniture["medieval_bookcase"])
    assert [round(r.centroid[2], 2) for _, r in boards] == [0.33, 0.60, 0.87, 1.14]
    # (shelving_unit's bottom board lies 1 cm above the floor: a low surface, dropped as such.)
    for name in ("medieval_bookcase", "shelving_unit"):
        for kept, r in shelves(found, furniture[name]):
            if r.centroid[2] < LOW:
                assert not kept and "min_height_above_floor" in r.drop_reason, describe(kept, r)
            else:
                assert kept, describe(kept, r)

    # Every closed drawer's bottom is dismissed for its visibility.
    for name, count in (("chest_of_drawers_01", 3), ("filing_cabinet", 4), ("bedside_table_01", 2)):
        drawers = furniture[name][1:]
        assert len(drawers) == count
        for drawer in drawers:
            bottoms = shelves(found, [drawer])
            assert bottoms, f"{drawer.name} has no bottom region"
            for kept, r in bottoms:
                assert not kept and "visibility" in r.drop_reason, describe(kept, r)

    # The tops of the furniture are kept. (bedside_table_01's board at 0.27 lies 1 cm under its
    # lower drawer's bottom, inside the carcass, so it is hidden too.)
    for name, z in (("chest_of_drawers_01", 0.97), ("filing_cabinet", 1.50), ("bedside_table_01", 0.61),
                    ("office_desk", 0.72), ("coffee_table", 0.47)):
        at = [(kept, r) for kept, r in shelves(found, furniture[name][:1]) if abs(r.centroid[2] - z) < 0.02]
        assert at and all(kept for kept, _ in at), f"{name} at {z}: {[describe(*kr) for kr in at]}"

    # The desk's foot bars are no region.
    bars = [(kept, r) for kept, r in found.values()
            if r.object_name == furniture["office_desk"][0].name and r.centroid[2] < LOW]
    assert bars
    for kept, r in bars:
        assert not kept and "min_height_above_floor" in r.drop_reason, describe(kept, r)

    # With the room deleted every verdict is the same.
    bpy.data.objects.remove(room)
    alone = verdicts(find_regions(), furniture)
    assert alone.keys() == found.keys()
    for key, (kept, r) in found.items():
        assert alone[key][0] == kept, f"{describe(kept, r)}\n  without the room: {describe(*alone[key])}"
        if not kept:
            assert alone[key][1].drop_reason.split(" ")[0] == r.drop_reason.split(" ")[0]


def test_room_trim_belongs_to_the_room(assets_dir):
    """Issue 21, item 4: baseboards, a door frame and door, a sill and a picture rail, as separate
    objects with no furniture collection, are room shells that carry no region, and the
    furniture's verdicts are those of the bare room."""
    room, furniture = room_builder.build_room(assets_dir)
    bare = verdicts(find_regions(), furniture)
    trim = room_builder.add_trim()
    analysis = find_regions()
    for r in analysis.dropped:
        if r.object_name.startswith("walls_"):
            print(describe(False, r))
    assert sorted(analysis.shells) == sorted([room.name] + [o.name for o in trim])
    trim_names = {o.name for o in trim}
    assert [describe(True, r) for r in analysis.regions if r.object_name in trim_names] == []
    # Each baseboard's top, the sill and the door's top were regions to drop, and are dropped as the room's.
    on_trim = [r for r in analysis.dropped if r.object_name in trim_names and r.area >= 0.01]
    wanted = {"walls_baseboard_n", "walls_baseboard_s", "walls_baseboard_w", "walls_door_frame", "walls_sill"}
    assert {r.object_name for r in on_trim} >= wanted
    assert all("room shell" in r.drop_reason for r in on_trim), [describe(False, r) for r in on_trim]
    found = verdicts(analysis, furniture)
    assert found.keys() == bare.keys()
    for key, (kept, r) in bare.items():
        assert found[key][0] == kept, f"{describe(kept, r)}\n  with the trim: {describe(*found[key])}"


# Every furniture model of ../shared/assets/README.md; the wall shelves hang at 1.2 m.
FURNITURE_MODELS = ("office_desk", "writing_desk", "square_table", "coffee_table", "coffee_table_02",
                    "stem_bar_table", "medieval_bookcase", "storage_shelving_01", "shelving_unit",
                    "industrial_shelving_01", "chest_of_drawers_01", "bedside_table_01", "filing_cabinet",
                    "organizer_drawers_01", "dining_chair_01", "office_chair", "lounge_chair_01")
WALL_SHELVES = ("corner_shelf_01", "honeycomb_shelving")


@pytest.mark.parametrize("yaw, wall", [(0.0, "N"), (90.0, "W")])
def test_no_furniture_model_is_room_trim(assets_dir, yaw, wall):
    """Each furniture model backed flush onto a wall of the trimmed room, by its back and by its
    side, stays furniture: the trim rule takes no shallow, tall or long piece of it."""
    from mathutils import Matrix

    from clutter_panel import scene_io
    room = room_builder.room_shell()
    trim = room_builder.add_trim()
    bpy.context.scene.collection.objects.link(room)
    for name in FURNITURE_MODELS + WALL_SHELVES:
        new = scene_io.import_gltf(room_builder.model_path(assets_dir, name))
        roots = [o for o in new if o.parent is None]
        room_builder._place_on_floor(roots, new, yaw, (0.0, 0.0), wall, gap=0.0)
        if name in WALL_SHELVES:
            for r in roots:
                r.matrix_world = Matrix.Translation((0, 0, 1.2)) @ r.matrix_world
        meshes = [o for o in new if o.type in scene_io.MESH_LIKE_TYPES]
        analysis = find_regions()
        shells = set(analysis.shells)
        taken = [o.name for o in meshes if o.name in shells]
        assert not taken, f"{name}: {taken} taken for room parts"
        assert shells == {room.name} | {o.name for o in trim}, f"{name}: shells {sorted(shells)}"
        for o in new:
            bpy.data.objects.remove(o)
