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
from clutter_panel import pipeline  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")

MIN_SHELF_AREA = 0.05  # m²: boards, tops and drawer bottoms; posts, rails and edges are smaller
LOW = 0.1  # m: the default min_height_above_floor


def verdicts(analysis, furniture):
    """(object, first polygon) -> (kept, region) for every region of the furniture."""
    names = {o.name for objects in furniture.values() for o in objects}
    out = {}
    for kept, regions in ((True, analysis.regions), (False, analysis.dropped)):
        for r in regions:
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
    analysis, _ = pipeline.find_regions(bpy.context, props, build_preview=False)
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
