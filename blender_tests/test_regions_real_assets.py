"""Regions found by the native core on real third-party models, imported by glTF.

Geometry facts these tests rely on (measured in Blender on the shipped .glb files):

* medieval_bookcase: one mesh, 1.0 x 0.3 x 1.4 m. Four boards 0.918 x 0.255 m
  (upper faces at z = 0.331, 0.600, 0.870, 1.139; lower faces 0.026 lower)
  between two posts whose arched tops reach 1.4 m. There is no back panel and
  no top board: the board at 1.139 IS the top, so nothing lies above it. The
  three lower boards have 0.574 - 0.331 = 0.243 m free height above them.
* office_desk: one mesh (object scale 100 in the file), top 1.4 x 0.8 m at
  z = 0.72 in 32 polygons (split vertices), footrest bars at z = 0.03.
* chest_of_drawers_01: carcass (top 0.98 x 0.42 m at z = 0.97) plus three
  child objects drawer_01/02/03 whose bottoms (0.741 x 0.287 m) lie at
  z = 0.71 / 0.44 / 0.17 inside the closed carcass.
"""

import math
import os

import numpy
import pytest

bpy = pytest.importorskip("bpy")

from clutter_panel import scene_io  # noqa: E402

SETTINGS = dict(
    phi_degrees=10.0,
    min_area=0.01,
    scene_scale=1.0,
    visibility_rays=64,
    visibility_threshold=0.1,
    hemisphere="furniture",
    clearance_rays=16,
    seed=0,
)


def model_path(assets_dir, name):
    path = os.path.join(assets_dir, name, name + ".glb")
    if not os.path.isfile(path):
        pytest.skip(f"model missing: {path}")
    return path


def describe(region):
    lo = numpy.asarray(region.bounds_min)
    hi = numpy.asarray(region.bounds_max)
    ext = hi - lo
    c = numpy.asarray(region.centroid)
    return (
        f"{region.object_name:>22s} poly {region.first_polygon:5d}  "
        f"z={c[2]:6.3f}  area={region.area:7.4f}  ext={ext[0]:.3f}x{ext[1]:.3f}  "
        f"npoly={len(region.polygons):3d}  vis={region.visibility:5.3f}  "
        f"clear={region.clearance:7.3f}  weight={region.weight:6.3f}  "
        f"drop={region.drop_reason}"
    )


def analyse_model(clutter_native, assets_dir, name):
    """Import the whole model, export all its meshes, analyse them in one call."""
    objects = scene_io.import_gltf(model_path(assets_dir, name))
    depsgraph = bpy.context.evaluated_depsgraph_get()
    data = scene_io.export_objects(objects, depsgraph)
    assert data, f"{name}: no mesh objects exported"
    analysis = clutter_native.analyse_scene(data, **SETTINGS)
    print(f"\n=== {name}: {len(analysis.regions)} kept, {len(analysis.dropped)} dropped")
    print("kept:")
    for r in analysis.regions:
        print("  " + describe(r))
    print("dropped:")
    for r in analysis.dropped:
        print("  " + describe(r))
    for w in analysis.warnings:
        print("  warning: " + w)
    return analysis


def z_of(region):
    return float(region.centroid[2])


def near(regions, z, obj=None, tol=0.02):
    return [
        r for r in regions
        if abs(z_of(r) - z) < tol and (obj is None or r.object_name == obj)
    ]


# --------------------------------------------------------------------------
# numpy.bool shim


@pytest.mark.filterwarnings("ignore:In the future `np.bool`:FutureWarning")
def test_numpy_bool_shim_makes_gltf_import_work(assets_dir):
    path = model_path(assets_dir, "office_desk")
    saved = numpy.__dict__.get("bool", None)
    try:
        # Without the alias Debian's Blender 3.4 importer fails on numpy 1.24.
        if "bool" in numpy.__dict__:
            del numpy.bool
        version = numpy.lib.NumpyVersion(numpy.__version__)
        if "1.24.0" <= version < "2.0.0":
            with pytest.raises(Exception, match="bool"):
                bpy.ops.import_scene.gltf(filepath=path)
            bpy.ops.wm.read_factory_settings(use_empty=True)

        scene_io.ensure_numpy_bool_shim()
        assert "bool" in numpy.__dict__
        assert numpy.bool is bool or numpy.bool is getattr(numpy, "bool_", None)
        scene_io.ensure_numpy_bool_shim()  # idempotent
        assert numpy.bool is bool or numpy.bool is getattr(numpy, "bool_", None)

        objects = scene_io.import_gltf(path)
        names = sorted(o.name for o in objects)
        print("imported:", names)
        assert "office_desk" in names
        assert all(o.name in bpy.context.scene.objects for o in objects)
    finally:
        if saved is not None:
            numpy.bool = saved


# --------------------------------------------------------------------------
# export (no native module needed)


def test_export_is_world_space_and_leaves_objects_alone(assets_dir):
    objects = scene_io.import_gltf(model_path(assets_dir, "office_desk"))
    desk = bpy.data.objects["office_desk"]
    assert max(desk.matrix_world.to_scale()) > 10  # the file scales it by 100
    before = (len(desk.data.vertices), len(desk.data.polygons), len(desk.data.loop_triangles),
              tuple(desk.matrix_world.col[3]), desk.data.name, len(bpy.data.meshes))
    data = scene_io.export_objects(objects, bpy.context.evaluated_depsgraph_get())
    after = (len(desk.data.vertices), len(desk.data.polygons), len(desk.data.loop_triangles),
             tuple(desk.matrix_world.col[3]), desk.data.name, len(bpy.data.meshes))
    assert before == after
    assert [d["name"] for d in data] == ["office_desk"]  # the RootNode empty is skipped
    d = data[0]
    v = d["vertices"]
    assert v.dtype == numpy.float64 and v.shape == (len(desk.data.vertices), 3)
    numpy.testing.assert_allclose(v.min(axis=0), [-0.70, -0.409, 0.0], atol=0.005)
    numpy.testing.assert_allclose(v.max(axis=0), [0.70, 0.409, 0.72], atol=0.005)
    for key in ("loop_start", "loop_total", "loops", "triangles"):
        assert d[key].dtype == numpy.int64, key
    assert d["loop_start"].shape == d["loop_total"].shape == (len(desk.data.polygons),)
    assert d["loops"].shape == (int(d["loop_total"].sum()),)
    assert d["triangles"].shape[1] == 3 and d["triangles"].max() < len(v)
    assert d["attraction"] == 1.0


def _newell_normals(d):
    v = d["vertices"]
    out = []
    for s, t in zip(d["loop_start"], d["loop_total"]):
        p = v[d["loops"][s:s + t]]
        out.append(numpy.cross(p, numpy.roll(p, -1, axis=0)).sum(axis=0))
    return numpy.array(out)


def test_export_mirrored_object_keeps_normals_outward():
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(0.0, 0.0, 0.5))
    plane = bpy.context.active_object
    plane.scale = (-1.0, 1.0, 1.0)
    bpy.ops.mesh.primitive_plane_add(size=1.0)
    empty_mesh = bpy.context.active_object
    empty_mesh.data.clear_geometry()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    data = scene_io.export_objects([plane, empty_mesh], depsgraph)
    assert [d["name"] for d in data] == [plane.name]  # empty mesh skipped
    n = _newell_normals(data[0])
    assert (n[:, 2] > 0).all()
    tri = data[0]["triangles"]
    v = data[0]["vertices"]
    tn = numpy.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
    assert (tn[:, 2] > 0).all()
    numpy.testing.assert_allclose(v[:, 2], 0.5)


# --------------------------------------------------------------------------
# regions on real models


def test_medieval_bookcase_shelves(clutter_native, assets_dir):
    analysis = analyse_model(clutter_native, assets_dir, "medieval_bookcase")
    kept = analysis.regions
    # Four boards, nothing else is flat and up-facing (post tops are arched).
    assert len(kept) == 4, [describe(r) for r in kept]
    for z in (0.331, 0.600, 0.870, 1.139):
        found = near(kept, z, "medieval_bookcase")
        assert len(found) == 1, f"shelf at z={z}: {[describe(r) for r in kept]}"
        r = found[0]
        assert r.area == pytest.approx(0.918 * 0.255, rel=0.05)
        ext = numpy.asarray(r.bounds_max) - numpy.asarray(r.bounds_min)
        assert ext[0] == pytest.approx(0.918, abs=0.02)
        assert ext[1] == pytest.approx(0.255, abs=0.02)
        assert r.drop_reason is None
        assert r.visibility >= SETTINGS["visibility_threshold"], describe(r)
    for z in (0.331, 0.600, 0.870):
        r = near(kept, z)[0]
        assert math.isfinite(r.clearance) and r.clearance < 0.35, describe(r)
        assert r.clearance == pytest.approx(0.243, abs=0.02), describe(r)
    # The top board has nothing above it.
    top = near(kept, 1.139)[0]
    assert not math.isfinite(top.clearance) or top.clearance > 0.35, describe(top)


def test_office_desk_top(clutter_native, assets_dir):
    analysis = analyse_model(clutter_native, assets_dir, "office_desk")
    tops = near(analysis.regions, 0.72, "office_desk")
    # The top is 32 polygons with split vertices: welded, it is ONE region.
    assert len(tops) == 1, [describe(r) for r in analysis.regions]
    top = tops[0]
    assert top.area == pytest.approx(1.12, rel=0.05)
    ext = numpy.asarray(top.bounds_max) - numpy.asarray(top.bounds_min)
    assert ext[0] == pytest.approx(1.40, abs=0.02)
    assert ext[1] == pytest.approx(0.80, abs=0.02)
    assert top.visibility > 0.5
    assert not math.isfinite(top.clearance) or top.clearance > 0.35
    # The top is the largest region, so it has the largest weight.
    assert top.weight == pytest.approx(max(r.weight for r in analysis.regions))
    # Anything else kept is the footrest near the floor.
    for r in analysis.regions:
        if r is not top:
            assert z_of(r) < 0.1, describe(r)
    assert not [r for r in near(analysis.dropped, 0.72) if r.area > 0.1], "desk top dropped"


def test_chest_of_drawers_top_kept_drawer_bottoms_hidden(clutter_native, assets_dir):
    analysis = analyse_model(clutter_native, assets_dir, "chest_of_drawers_01")
    tops = near(analysis.regions, 0.97, "chest_of_drawers_01")
    assert len(tops) == 1, [describe(r) for r in analysis.regions]
    top = tops[0]
    assert top.area == pytest.approx(0.98 * 0.42, rel=0.05)
    assert not math.isfinite(top.clearance) or top.clearance > 0.35

    for drawer, z in (("drawer_01", 0.71), ("drawer_02", 0.44), ("drawer_03", 0.17)):
        assert not near(analysis.regions, z, drawer), (
            f"{drawer} bottom at z={z} was kept: "
            f"{[describe(r) for r in near(analysis.regions, z, drawer)]}"
        )
        dropped = near(analysis.dropped, z, drawer)
        assert len(dropped) == 1, f"{drawer}: {[describe(r) for r in analysis.dropped]}"
        r = dropped[0]
        assert r.area == pytest.approx(0.741 * 0.287, rel=0.05), describe(r)
        assert r.drop_reason and "visib" in r.drop_reason.lower(), describe(r)
        assert r.visibility < SETTINGS["visibility_threshold"], describe(r)


# --------------------------------------------------------------------------
# soft and curved seats (issue 21, item 2)

# Each table top and seat of the shared furniture (../shared/assets/README.md), at its height: one
# region, not crumbs. office_chair's dished seat was three (0.062, 0.034 and 0.013 m²) before
# gentle faces that curve on smoothly joined a region.
TOPS_AND_SEATS = (
    ("writing_desk", 0.75), ("square_table", 0.72), ("coffee_table", 0.467), ("coffee_table_02", 0.40),
    ("stem_bar_table", 1.10), ("dining_chair_01", 0.471), ("office_chair", 0.472), ("lounge_chair_01", 0.479),
)


@pytest.mark.parametrize("name, z", TOPS_AND_SEATS)
def test_a_top_or_seat_is_one_region(clutter_native, assets_dir, name, z):
    analysis = analyse_model(clutter_native, assets_dir, name)
    pieces = [r for r in analysis.regions + analysis.dropped if abs(z_of(r) - z) < 0.03 and r.area >= 0.005]
    kept = [r for r in pieces if r.drop_reason is None]
    assert len(kept) == 1, [describe(r) for r in pieces]
    # Nothing of a useful size beside it, kept or dropped, save what lies hidden under it.
    others = [r for r in pieces if r is not kept[0] and "visib" not in (r.drop_reason or "")]
    assert not others, [describe(r) for r in others]
    assert kept[0].area >= 0.1, describe(kept[0])
