"""Furniture as it is found (issue 21): a table of ../shared/assets with a desk lamp and a fruit bowl
standing on it, as furniture, takes clutter beside them. Before 3b6399d its top was dropped as "the
room's floor" (a lone table holding most others on its top looked like one); a region's clearance
is the most free height its rays find, and the region map keeps it per cell (8d73a8e), so what
stands on the top removes only its own part of it. Judged by ../shared/tools/judge.py."""

import os
from collections import Counter

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
import room  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")

TABLE = "square_table"
ON_TABLE = (("desk_lamp", (-0.2, 0.15)), ("fruit_bowl_01", (0.2, -0.15)))  # offsets from its centre, m


def _stand_on(assets_dir, name, top, xy):
    """Model ``name`` in the Furniture collection, standing at ``xy`` on the height ``top``."""
    new = room.import_model(assets_dir, name, bpy.data.collections["Furniture"])
    room._place_on_floor([o for o in new if o.parent is None], new, 0.0, xy, None, z=top)


@pytest.fixture(scope="module")
def table_blend(tmp_path_factory, assets_dir):
    if not os.path.isfile(room.JUDGE):
        pytest.skip(f"judge not found: {room.JUDGE}")
    folder = tmp_path_factory.mktemp("things_on_furniture")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _, furniture = room.build_room(assets_dir, layout=((TABLE, 0.0, (0.0, 0.0), None),))
    lo, hi = room._world_bounds(furniture[TABLE])
    for name, (dx, dy) in ON_TABLE:
        _stand_on(assets_dir, name, hi.z, ((lo.x + hi.x) / 2 + dx, (lo.y + hi.y) / 2 + dy))
    room.load_library(assets_dir, folder=str(folder / "lib")).name = "Library"
    path = str(folder / "table.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, check_existing=False)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return path, hi.z


@pytest.mark.parametrize("seed", [1, 2])
def test_a_table_with_a_lamp_and_a_fruit_bowl_on_it_takes_clutter_beside_them(table_blend, tmp_path, seed):
    path, top = table_blend
    bpy.ops.wm.open_mainfile(filepath=path)
    helpers.setup_addon()
    props = bpy.context.scene.clutter
    props.library_source = "COLLECTION"
    props.library_collection = bpy.data.collections["Library"]
    props.furniture_collection = None
    props.count, props.seed = 30, seed
    job = helpers.run_job()
    job.finish()
    r = job.result
    dropped = {d.id[0]: d.drop_reason for d in r.analysis.dropped}
    tops = [x for x in r.analysis.regions if x.id[0] == TABLE and abs(float(x.centroid[2]) - top) < 0.01]
    assert tops, f"the table's top is no region: {dropped.get(TABLE)}"
    on = Counter(p.region[0] for p in r.placed)
    assert on[TABLE] >= 5, f"{on[TABLE]} of {len(r.placed)} on the table: {job.summary}"
    after = str(tmp_path / "after.blend")
    room.save_copy(after)
    report = room.run_judge(path, after, str(tmp_path / "judge.json"))
    s = report["summary"]
    print(f"\n[seed {seed}] {job.summary}; on the table {on[TABLE]}; judge {s}")
    for key in ("cutting_in", "floating", "perched"):
        assert s[key] == 0, f"{key}: {s[key]}, e.g. {room.judge_examples(report, key)}"
    # At most one moved, as for the pens: at seed 2 Bullet tips a book standing free near the
    # table's edge 30 degrees, the fault of free-standing books that issue 24's note describes.
    assert s["unstable_bullet"] <= 1, room.judge_examples(report, "unstable")
