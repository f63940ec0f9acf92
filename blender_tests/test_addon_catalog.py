"""An Asset Browser catalog as the library: the object assets of a catalog and its sub-catalogs, in
the .blend files of an asset library, become items of classes named by the catalog paths below
it; assets elsewhere, objects that are no assets and other catalogs stay out; the import is
hidden, reused, keeps the user's settings and is no furniture; Augment places its items."""

import uuid

import bmesh
import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import asset_catalog, gathering, library_io, properties, scene_state, writing  # noqa: E402
from clutter_panel.core import catalogs  # noqa: E402

pytestmark = pytest.mark.usefixtures("addon_enabled")

CATALOGS = {"Clutter": str(uuid.uuid4()), "Clutter/stationery/books": str(uuid.uuid4()),
            "Clutter/kitchen": str(uuid.uuid4()), "Props": str(uuid.uuid4())}
# asset name -> (catalog, size): a box standing for each model.
ASSETS = {"novel": ("Clutter/stationery/books", (0.13, 0.20, 0.03)),
          "atlas": ("Clutter/stationery/books", (0.25, 0.32, 0.04)),
          "tin": ("Clutter/kitchen", (0.08, 0.08, 0.10)),
          "crate": ("Clutter", (0.20, 0.15, 0.12)),
          "lamp": ("Props", (0.15, 0.15, 0.40))}


def box_object(name, size):
    bm = bmesh.new()
    bmesh.ops.create_cube(bm, size=1.0)
    bmesh.ops.scale(bm, vec=size, verts=bm.verts)
    bmesh.ops.translate(bm, vec=(0, 0, size[2] / 2), verts=bm.verts)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    return bpy.data.objects.new(name, mesh)


def asset_library(tmp_path):
    """A folder with two .blend files of object assets and its catalog file; this file keeps none."""
    lib = tmp_path / "assets"
    (lib / "sub").mkdir(parents=True)
    made = {n: box_object(n, size) for n, (_, size) in ASSETS.items()}
    for name, (catalog, _) in ASSETS.items():
        made[name].asset_mark()
        made[name].asset_data.catalog_id = CATALOGS[catalog]
    plain = box_object("not_an_asset", (0.1, 0.1, 0.1))
    bpy.data.libraries.write(str(lib / "books.blend"), {made["novel"], made["atlas"], plain})
    bpy.data.libraries.write(str(lib / "sub" / "rest.blend"), {made["tin"], made["crate"], made["lamp"]})
    for obj in list(made.values()) + [plain]:
        mesh = obj.data
        bpy.data.objects.remove(obj)
        bpy.data.meshes.remove(mesh)
    lines = ["# Asset catalogs", "VERSION 1", ""]
    lines += [f"{u}:{path}:{path.replace('/', '-')}" for path, u in CATALOGS.items()]
    (lib / catalogs.CATS_FILE).write_text("\n".join(lines) + "\n")
    return lib


def use_catalog(lib, catalog="Clutter"):
    props = bpy.context.scene.clutter
    props.library_source = "CATALOG"
    props.asset_library = str(lib)
    props.asset_catalog = catalog
    return props


def test_a_catalog_and_its_sub_catalogs_are_the_library(tmp_path):
    lib = asset_library(tmp_path)
    helpers.build_demo(count=20)
    for coll in bpy.data.collections:
        coll.clutter_tag.use = False  # the demo's tags name the demo library's classes
    props = use_catalog(lib)
    assert [p for p, _, _ in properties._catalog_items(props, bpy.context)] == [
        properties.WHOLE, "Clutter", "Clutter/kitchen", "Clutter/stationery", "Clutter/stationery/books", "Props"]
    settings = scene_state.settings_hash()
    job = helpers.run_job()
    made = job.finish()
    root = asset_catalog.find_imported(str(lib), "Clutter")
    assert root is not None and root.hide_viewport and root.hide_render
    tree, objects = library_io.from_collection(root)
    assert sorted(objects) == ["crate", "kitchen/tin", "stationery/books/atlas", "stationery/books/novel"]
    assert all(o.asset_data is None for o in objects.values())  # no new assets in this file
    assert {o[writing.ITEM_PROP] for o in made} <= set(objects) and len(made) >= 10
    assert len({o[writing.ITEM_PROP].split("/")[0] for o in made}) >= 2
    assert gathering.internal_collection(root) == "an imported asset catalog"
    furniture, _ = gathering.gather_furniture(bpy.context.scene, bpy.context.view_layer, props)
    assert not set(furniture) & set(root.all_objects)
    assert scene_state.settings_hash() == settings
    # A second run reuses the import.
    n = len(bpy.data.objects)
    helpers.run_job().finish()
    assert asset_catalog.find_imported(str(lib), "Clutter") == root and len(bpy.data.objects) == n


def test_a_sub_catalog_alone_and_the_whole_library(tmp_path):
    lib = asset_library(tmp_path)
    helpers.build_demo(count=5)
    props = use_catalog(lib, "Clutter/stationery")
    coll, _ = gathering.library_collection(props)
    assert sorted(library_io.from_collection(coll)[1]) == ["books/atlas", "books/novel"]
    props.asset_catalog = ""
    coll, _ = gathering.library_collection(props)
    assert sorted(library_io.from_collection(coll)[1]) == [
        "Clutter/crate", "Clutter/kitchen/tin", "Clutter/stationery/books/atlas", "Clutter/stationery/books/novel",
        "Props/lamp"]


@pytest.mark.parametrize("change, match", [
    (lambda lib: (lib / catalogs.CATS_FILE).unlink(), "has no blender_assets.cats.txt"),
    (lambda lib: None, "has no catalog 'Nothing'"),
])
def test_a_missing_catalog_file_or_catalog_is_refused_and_leaves_nothing(tmp_path, change, match):
    lib = asset_library(tmp_path)
    change(lib)
    helpers.build_demo(count=5)
    props = use_catalog(lib, "Nothing" if "catalog 'Nothing'" in match else "Clutter")
    before = helpers.scene_hash()
    with pytest.raises(ValueError, match=match):
        gathering.library_collection(props)
    assert helpers.scene_hash() == before


def test_a_catalog_with_no_object_asset_is_refused(tmp_path):
    lib = asset_library(tmp_path)
    text = (lib / catalogs.CATS_FILE).read_text() + f"{uuid.uuid4()}:Empty:Empty\n"
    (lib / catalogs.CATS_FILE).write_text(text)
    helpers.build_demo(count=5)
    props = use_catalog(lib, "Empty")
    before = helpers.scene_hash()
    with pytest.raises(ValueError, match="catalog Empty of .* holds no object asset"):
        gathering.library_collection(props)
    assert helpers.scene_hash() == before


def test_this_files_own_assets_with_the_catalogs_of_the_library_it_is_saved_in(tmp_path):
    lib = asset_library(tmp_path)
    helpers.build_demo(count=12)
    for coll in bpy.data.collections:
        coll.clutter_tag.use = False
    props = use_catalog("", "Clutter/stationery")
    with pytest.raises(ValueError, match="this file is not saved"):
        gathering.library_collection(props)
    # This file's own assets: two books in Clutter/stationery/books, a lamp elsewhere.
    own = {}
    for name, catalog, size in (("diary", "Clutter/stationery/books", (0.12, 0.18, 0.025)),
                                ("ledger", "Clutter/stationery/books", (0.2, 0.3, 0.04)),
                                ("vase", "Props", (0.1, 0.1, 0.3))):
        own[name] = box_object(name, size)
        bpy.context.scene.collection.objects.link(own[name])
        own[name].hide_set(True)
        own[name].asset_mark()
        own[name].asset_data.catalog_id = CATALOGS[catalog]
    (lib / "room").mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(lib / "room" / "room.blend"))
    settings = scene_state.settings_hash()
    job = helpers.run_job()
    made = job.finish()
    assert {o[writing.ITEM_PROP] for o in made} <= {"books/diary", "books/ledger"} and len(made) >= 3
    assert scene_state.settings_hash() == settings
    root = asset_catalog.find_imported("", "Clutter/stationery")
    assert root is not None and root.get(asset_catalog.LINKED_PROP)
    # The assets are linked, not copied, and stay assets of this file; removing the tree (as a
    # cancelled import does) unlinks them and deletes nothing of the user's.
    assert own["diary"].asset_data is not None and own["diary"] in root.all_objects.values()
    asset_catalog.remove_tree(root)
    assert all(bpy.data.objects.get(n) is not None for n in own)
    assert asset_catalog.find_imported("", "Clutter/stationery") is None
