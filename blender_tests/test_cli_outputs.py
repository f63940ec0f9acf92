"""What augment.py writes, in fresh Blender processes: the saved scene keeps its own render settings
(the renders are made from a copy), Cycles renders without OpenImageDenoise, an output that cannot be
written fails the run before the analysis and leaves nothing, outputs that name the same file are
refused, a folder library's textures are linked, not packed, unless asked, and a closed room is
framed from inside."""

import hashlib
import json
import pathlib
import os
import struct
import warnings

import pytest

bpy = pytest.importorskip("bpy")

from test_cli_exits import FAST, error_lines, run  # noqa: E402

from clutter_panel import demo  # noqa: E402
from clutter_panel.core import cli  # noqa: E402


def render_state():
    """What a user set up to render their scene with, and what the CLI used to change."""
    s = bpy.context.scene
    return {
        "engine": s.render.engine,
        "resolution": (s.render.resolution_x, s.render.resolution_y, s.render.resolution_percentage),
        "filepath": s.render.filepath, "format": s.render.image_settings.file_format,
        "world": s.world.name if s.world else None, "worlds": sorted(w.name for w in bpy.data.worlds),
        "camera": s.camera.name if s.camera else None,
        "cameras": sorted(o.name for o in bpy.data.objects if o.type == "CAMERA"),
        "view": (s.view_settings.view_transform, s.view_settings.look, s.view_settings.exposure),
        "display": s.display_settings.display_device,
        "shading": (s.display.shading.light, s.display.shading.color_type, s.display.render_aa),
        "cycles": (s.cycles.samples, s.cycles.use_denoising),
    }


def table_scene(folder):
    """A table in "Furniture", a one-class library collection "Lib", and render settings unlike the
    CLI's: 1920 x 1080 at 50 %, Eevee, no world, no camera, Filmic High Contrast. Returns (path, its
    render_state(), the options that name its furniture)."""
    import bmesh

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene

    def box(name, coll, size, location):
        mesh = bpy.data.meshes.new(name)
        bm = bmesh.new()
        bmesh.ops.create_cube(bm, size=1.0)
        bm.to_mesh(mesh)
        bm.free()
        obj = bpy.data.objects.new(name, mesh)
        obj.scale, obj.location = size, location
        coll.objects.link(obj)

    furniture = bpy.data.collections.new("Furniture")
    scene.collection.children.link(furniture)
    box("table", furniture, (1.2, 0.8, 0.7), (0, 0, 0.35))
    lib = bpy.data.collections.new("Lib")
    scene.collection.children.link(lib)
    boxes = bpy.data.collections.new("boxes")
    lib.children.link(boxes)
    box("crate", boxes, (0.1, 0.08, 0.06), (5, 5, 0))
    scene.render.engine = "BLENDER_EEVEE"
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 1920, 1080, 50
    scene.view_settings.view_transform, scene.view_settings.look = "Filmic", "High Contrast"
    path = os.path.join(folder, "table.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, copy=True)
    return path, render_state(), ["--furniture", "Furniture"]


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    return table_scene(str(tmp_path_factory.mktemp("table")))


def png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


def saved_state(path):
    bpy.ops.wm.open_mainfile(filepath=str(path))
    return render_state()


@pytest.mark.parametrize("renders", [False, True])
def test_the_saved_scene_keeps_its_render_settings(table, tmp_path, renders):
    path, state, options = table
    extra = ["--render", tmp_path / "r.png", "--instance-pass", tmp_path / "ids.png", "--resolution", "40", "24",
             "--side-by-side"] if renders else []
    code, out, err = run(path, "--library", "Lib", *options, *FAST, "--output", tmp_path / "out.blend", *extra)
    assert code == 0, out + err
    assert saved_state(tmp_path / "out.blend") == state
    if renders:  # made at --resolution from a camera framing the furniture, which the saved file lacks
        for name in ("r_before.png", "r_regions.png", "r_after.png", "ids.png"):
            assert png_size(tmp_path / name) == (40, 24), name
        assert png_size(tmp_path / "r.png") == (80, 24)


def panel_state():
    """The scene's panel: its settings and its choices of library, furniture, output and composition."""
    p = bpy.context.scene.clutter
    chosen = {n: getattr(getattr(p, n), "name", None) for n in ("library_collection", "furniture_collection",
                                                                "output_collection")}
    return {"settings": p.to_settings().to_dict(), "library_source": p.library_source, **chosen,
            "composition": [(r.class_path, r.weight) for r in p.default_composition]}


def test_the_options_reach_the_job_as_parsed_and_the_saved_panel_records_the_run(table, tmp_path, addon_enabled):
    """The CLI hands its settings to the job as parsed (float64): they once went through the panel's
    32-bit properties and came back rounded. And the saved scene's panel records the run, so that
    Redo and Clear there take its settings, library and output; the input file is left as it was."""
    path, _, options = table
    digest = hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()
    exact = {"min_height_above_floor": 0.1 + 1e-9, "phi_degrees": 33.3, "min_area": 0.0123, "seed": 7}
    assert all(struct.unpack("f", struct.pack("f", v))[0] != v for k, v in exact.items() if k != "seed")
    given = [a for k, v in exact.items() for a in ("--" + k.replace("_", "-"), repr(v))]
    code, out, err = run(path, "--library", "Lib", *options, *FAST, *given, "--output", tmp_path / "out.blend",
                         "--report", tmp_path / "r.json", "--output-collection", "Made")
    assert code == 0, out + err
    report = json.loads((tmp_path / "r.json").read_text())
    assert {k: report["settings"][k] for k in exact} == exact
    assert hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest() == digest
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "out.blend"))
    assert len([o for o in bpy.data.objects if "clutter_item" in o.keys()]) == len(report["placed"]) > 0
    saved = panel_state()
    assert saved["library_collection"] == "Lib" and saved["output_collection"] == "Made"
    for k, v in exact.items():
        assert saved["settings"][k] == pytest.approx(v, rel=1e-6), k  # as 32-bit properties hold it


def test_a_cycles_render_works(table, tmp_path):
    path, state, options = table
    code, out, err = run(path, "--library", "Lib", *options, *FAST, "--output", tmp_path / "out.blend",
                         "--render", tmp_path / "r.png", "--engine", "cycles", "--resolution", "32", "20")
    assert code == 0, out + err
    after = bpy.data.images.load(str(tmp_path / "r_after.png"))
    pixels = list(after.pixels)
    assert tuple(after.size) == (32, 20)
    assert max(pixels[0::4]) - min(pixels[0::4]) > 0.05  # a picture of something, not one flat colour


# /proc takes no new files even from root, for whom a folder's mode bits mean nothing.
@pytest.mark.parametrize("unwritable", ["--output", "--annotations"])
def test_an_output_that_cannot_be_written_fails_before_the_analysis_and_leaves_nothing(table, tmp_path, unwritable):
    path, state, options = table
    files = {"--output": "sub/out.blend", "--report": "sub/r.json", "--annotations": "a/b/ann.json",
             "--render": "r.png", "--instance-pass": "ids/ids.png"}
    argv = []
    for option, name in files.items():
        argv += [option, "/proc/clutter_" + os.path.basename(name) if option == unwritable else tmp_path / name]
    code, out, err = run(path, "--library", "Lib", *options, *FAST, "--resolution", "32", "20", *argv)
    assert code == 1, out + err
    assert len(error_lines(err)) == 1 and "could not write" in err and "/proc/clutter_" in err, err
    assert "Clutter:" not in out  # no analysis, no placement: it failed before them
    assert os.listdir(tmp_path) == []  # nor the folders made for the other outputs


def test_annotations_naming_a_folder_is_refused_and_leaves_it_empty(table, tmp_path):
    path, state, options = table
    (tmp_path / "adir").mkdir()
    code, out, err = run(path, "--library", "Lib", *options, *FAST, "--output", tmp_path / "out.blend",
                         "--annotations", tmp_path / "adir")
    assert code == 2, out + err
    assert "is a folder" in err, err
    assert os.listdir(tmp_path) == ["adir"] and os.listdir(tmp_path / "adir") == []


def test_a_report_named_as_the_output_is_refused_and_writes_nothing(table, tmp_path):
    path, state, options = table
    code, out, err = run(path, "--library", "Lib", *options, *FAST, "--output", tmp_path / "x.blend",
                         "--report", tmp_path / "x.blend")
    assert code == 2, out + err
    assert "--report and --output name the same file" in err, err
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("argv, message", [
    (["--report", "o.blend"], "--report and --output"),
    (["--report", "a.json", "--annotations", "a.json"], "--annotations and --report"),
    (["--annotations", "o.blend"], "--annotations and --output"),
    (["--annotations", "sub/../o.blend"], "--annotations and --output"),
    (["--render", "r.png", "--instance-pass", "r_after.png"], "--instance-pass and --render's after picture"),
    (["--render", "r.png", "--side-by-side", "--instance-pass", "r.png"], "--instance-pass and --render"),
    (["--render", "r.png", "--report", "r_before.png"], "--render's before picture and --report"),
    (["--render", "r_before.png", "--side-by-side", "--instance-pass", "r_before_after.png"],
     "--instance-pass and --render's after picture"),
    (["--report", "ABSOLUTE"], "--report and --output"),
    (["--report", "LINK"], "--report and --output"),
])
def test_outputs_that_name_the_same_file_are_refused(tmp_path, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    os.symlink(tmp_path / "o.blend", tmp_path / "link.json")  # a link to the output, which is not there yet
    (tmp_path / "sub").mkdir()
    argv = [{"ABSOLUTE": str(tmp_path / "o.blend"), "LINK": "link.json"}.get(a, a) for a in argv]
    with pytest.raises(cli.UsageError, match=message.replace("'", ".")):
        cli.parse(["--output", "o.blend"] + argv)


@pytest.mark.parametrize("option", ["--report", "--annotations", "--instance-pass", "--render"])
def test_an_empty_output_path_is_refused(option):
    with pytest.raises(cli.UsageError, match=f"{option} must name a file"):
        cli.parse(["--output", "o.blend", option, ""])


def test_outputs_that_differ_pass():
    args = cli.parse(["--output", "o.blend", "--report", "o.json", "--annotations", "a.json", "--render", "r.png",
                      "--side-by-side", "--instance-pass", "ids.png"])
    assert sorted(os.path.basename(p) for p in cli.outputs(args).values()) == [
        "a.json", "ids.png", "o.blend", "o.json", "r.png", "r_after.png", "r_before.png", "r_regions.png"]


@pytest.fixture(scope="module")
def textured_library(tmp_path_factory):
    """A folder library of one textured plane, a .gltf beside its .bin and its 512 x 512 PNG texture."""
    folder = tmp_path_factory.mktemp("texlib")
    bpy.ops.wm.read_homefile(use_empty=True)
    image = bpy.data.images.new("tex", 512, 512)
    image.generated_type = "COLOR_GRID"
    image.filepath_raw, image.file_format = str(folder / "tex.png"), "PNG"
    image.save()
    bpy.ops.mesh.primitive_plane_add(size=0.2)
    mat = bpy.data.materials.new("tex")
    mat.use_nodes = True
    node = mat.node_tree.nodes.new("ShaderNodeTexImage")
    node.image = image
    mat.node_tree.links.new(node.outputs["Color"], mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"])
    bpy.context.object.data.materials.append(mat)
    (folder / "lib" / "tiles").mkdir(parents=True)
    with warnings.catch_warnings():  # Blender 3.4's exporter has invalid escapes, which -W error would raise
        warnings.simplefilter("ignore")
        bpy.ops.export_scene.gltf(filepath=str(folder / "lib" / "tiles" / "tile.gltf"), export_format="GLTF_SEPARATE")
    assert os.path.isfile(folder / "lib" / "tiles" / "tex.png")
    return folder / "lib"


@pytest.mark.parametrize("pack", [False, True])
def test_a_folder_librarys_textures_are_linked_by_a_relative_path_unless_packing_is_asked(
        table, textured_library, tmp_path, pack):
    path, state, options = table
    output = tmp_path / "out" / "out.blend"
    code, out, err = run(path, "--library", textured_library, *options, *FAST, "--output", output,
                         *(["--pack-textures"] if pack else []))
    assert code == 0, out + err
    bpy.ops.wm.open_mainfile(filepath=str(output))
    images = [im for im in bpy.data.images if im.source == "FILE"]
    assert len(images) == 1, [im.name for im in bpy.data.images]
    image = images[0]
    texture = os.path.getsize(textured_library / "tiles" / "tex.png")
    if pack:
        assert image.packed_file is not None and os.path.getsize(output) > texture
    else:
        assert image.packed_file is None
        assert image.filepath.startswith("//"), image.filepath  # the output and the library may move together
        assert os.path.samefile(bpy.path.abspath(image.filepath), textured_library / "tiles" / "tex.png")


def test_packing_reaches_textures_inside_node_groups(tmp_path):
    from clutter_panel import library_io

    bpy.ops.wm.read_homefile(use_empty=True)
    image = bpy.data.images.new("grouped", 8, 8)
    image.filepath_raw, image.file_format = str(tmp_path / "grouped.png"), "PNG"
    image.save()
    group = bpy.data.node_groups.new("textured", "ShaderNodeTree")
    group.nodes.new("ShaderNodeTexImage").image = image
    mat = bpy.data.materials.new("grouped")
    mat.use_nodes = True
    mat.node_tree.nodes.new("ShaderNodeGroup").node_tree = group
    plain = bpy.data.materials.new("plain")  # its own tree has the same name as mat's
    plain.use_nodes = True
    coll = bpy.data.collections.new("lib")
    for m in (plain, mat):
        mesh = bpy.data.meshes.new(m.name)
        mesh.materials.append(m)
        coll.objects.link(bpy.data.objects.new(m.name, mesh))
    assert library_io.pack_images(coll) == 1
    assert image.packed_file is not None


def test_outputs_are_renamed_into_place_all_or_none(tmp_path):
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "augment", os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "augment.py"))
    augment = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(augment)
    outputs = augment._Outputs({"--output": str(tmp_path / "a.blend"), "--report": str(tmp_path / "r.json")})
    outputs.reserve()
    (tmp_path / "r.json").mkdir()  # the report's rename, the second, fails
    with pytest.raises(OSError):
        outputs.commit()
    outputs.discard()
    assert os.listdir(tmp_path) == ["r.json"]


def test_a_closed_room_is_framed_from_inside():
    """With no camera, the renders frame the furniture. In a closed room the camera stood outside it,
    and the pictures showed a grey box: it now frames the rest from inside the room, and sees it."""
    import room  # noqa: E402  (blender_tests/room.py, beside this file)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    shell = room.room_shell()
    scene.collection.objects.link(shell)
    table = room.boxes_object("table", [((-0.5, -0.4, 0.7), (0.5, 0.4, 0.75)),
                                        ((-0.5, -0.4, 0.0), (-0.45, -0.35, 0.7))])
    scene.collection.objects.link(table)
    bpy.context.view_layer.update()
    camera = demo.frame_camera(scene, [shell, table], new=True)
    bpy.context.view_layer.update()
    half = [s / 2 for s in room.ROOM_SIZE[:2]]
    assert abs(camera.location.x) < half[0] and abs(camera.location.y) < half[1], camera.location
    assert 0 < camera.location.z < room.ROOM_SIZE[2], camera.location
    from mathutils import Vector

    towards = (Vector((0.0, 0.0, 0.749)) - camera.location).normalized()  # into the table's top
    hit, _, _, _, obj, _ = scene.ray_cast(bpy.context.view_layer.depsgraph, camera.location, towards)
    assert hit and obj == table, obj
