"""The Info log holds what the user did, not the add-on's own steps (issue 23, item 5): Find Regions
and Augment with a folder library import it with no operator that Blender would log (it logs every
registered operator that finishes, in a window), the glTF importer is called through its module
with the settings its operator would give it, and in a real window under Xvfb the log shows the
two buttons' lines and nothing else."""

import json
import os
import shutil
import subprocess
import warnings

import pytest

bpy = pytest.importorskip("bpy")

import helpers  # noqa: E402
from clutter_panel import library_io, operators, scene_io  # noqa: E402
from test_library_io import real_library_folder  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


class Calls(list):
    refused = frozenset()


@pytest.fixture
def operator_calls(monkeypatch):
    """Every bpy.ops call from Python while the test runs (the importers' own too), as
    (idname, result); an idname in ``refused`` raises instead."""
    calls, real = Calls(), bpy.ops._op_call

    def call(idname, *args):
        if idname in calls.refused:
            raise RuntimeError(f"{idname} was called through bpy.ops")
        result = real(idname, *args)
        calls.append((idname, result))
        return result

    monkeypatch.setattr(bpy.ops, "_op_call", call)
    return calls


def logged(calls):
    """The calls Blender writes to the Info log in a window: a registered operator that finished."""
    return [idname for idname, result in calls
            if "FINISHED" in result and "REGISTER" in _operator(idname).bl_options]


def _operator(idname):
    module, name = idname.split(".")
    return getattr(getattr(bpy.ops, module), name)


def folder_library_on_the_demo(assets_dir, tmp_path):
    helpers.build_demo(count=8)
    for coll in bpy.data.collections:  # the demo's tags name the demo library's classes
        coll.clutter_tag.use = False
    props = bpy.context.scene.clutter
    props.library_source, props.library_folder = "FOLDER", str(real_library_folder(assets_dir, tmp_path))
    desk = bpy.data.objects["desk"]  # a selection, for the importer's select_all to deselect
    desk.select_set(True)
    bpy.context.view_layer.objects.active = desk
    return props


@pytest.mark.usefixtures("addon_enabled")
def test_find_regions_imports_the_library_with_no_operator_the_log_would_show(assets_dir, tmp_path,
                                                                              operator_calls):
    props = folder_library_on_the_demo(assets_dir, tmp_path)
    assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    assert library_io.find_imported(props.library_folder) is not None and len(props.regions)
    assert not any(idname.startswith("import_scene.") for idname, _ in operator_calls), operator_calls
    assert logged(operator_calls) == ["clutter.find_regions"], operator_calls
    assert [o.name for o in bpy.context.selected_objects] == ["desk"]  # the selection put back
    assert bpy.context.view_layer.objects.active.name == "desk"


@pytest.mark.usefixtures("addon_enabled")
def test_augment_imports_the_library_with_no_operator_the_log_would_show(assets_dir, tmp_path, monkeypatch,
                                                                         operator_calls):
    folder_library_on_the_demo(assets_dir, tmp_path)
    monkeypatch.setattr(operators, "IMPORT_BUDGET", 0.0)  # a file a tick, as on a big library
    op = helpers.modal_operator()
    operators.RUNNING.append(op)
    while (state := op.modal(bpy.context, helpers.TIMER)) == {"RUNNING_MODAL"}:
        op._job.wait(0.05)
    assert state == {"FINISHED"} and len(helpers.clutter_objects()) == 8, op.reports
    assert operator_calls and logged(operator_calls) == [], operator_calls  # the importer's select_all is called


def test_a_gltf_import_needs_no_operator(assets_dir, tmp_path, operator_calls):
    operator_calls.refused = {"import_scene.gltf"}
    objects = scene_io.import_gltf(os.path.join(assets_dir, "mug", "mug.glb"))
    assert objects and all(o.name in bpy.context.scene.objects for o in objects)
    assert sorted(o.name for o in bpy.context.selected_objects) == sorted(o.name for o in objects)
    root = library_io.import_folder(str(real_library_folder(assets_dir, tmp_path)))
    assert len(list(root.all_objects)) == 5
    assert logged(operator_calls) == [], operator_calls


@pytest.mark.parametrize("options", [{}, {"import_pack_images": False}])
def test_the_importer_gets_the_settings_its_operator_gives_it(assets_dir, monkeypatch, options):
    from io_scene_gltf2.io.imp import gltf2_io_gltf

    seen, real = [], gltf2_io_gltf.glTFImporter.__init__

    def spy(self, filename, import_settings):
        seen.append((filename, dict(import_settings)))
        real(self, filename, import_settings)

    monkeypatch.setattr(gltf2_io_gltf.glTFImporter, "__init__", spy)
    path = os.path.join(assets_dir, "mug", "mug.glb")
    scene_io.ensure_numpy_bool_shim()
    assert bpy.ops.import_scene.gltf(filepath=path, **options) == {"FINISHED"}
    packed = {im.name: im.packed_file is not None for im in bpy.data.images}
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene_io.run_gltf_importer(path, **options)
    assert {im.name: im.packed_file is not None for im in bpy.data.images} == packed
    (op_file, op_settings), (file, settings) = seen
    assert file == op_file == path
    assert len(settings.pop("import_user_extensions")) == len(op_settings.pop("import_user_extensions"))
    assert list(settings.pop("files")) == list(op_settings.pop("files")) == []
    assert settings == op_settings


def test_a_failed_import_is_a_runtime_error_naming_the_file(tmp_path):
    bad = tmp_path / "bad.glb"
    bad.write_bytes(b"glTF not really")
    with pytest.raises(RuntimeError, match="glTF import of .*bad.glb failed"):
        scene_io.run_gltf_importer(str(bad))
    assert not bpy.data.objects


def _xvfb():
    """An Xvfb on a display it picks itself; returns (process, display)."""
    read, write = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                            pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        pytest.fail("Xvfb did not start")
    return proc, ":" + number


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="no Xvfb: scripts/setup.sh installs it")
def test_the_info_log_of_a_real_window_shows_the_buttons_and_no_import(assets_dir, tmp_path):
    folder = real_library_folder(assets_dir, tmp_path)
    out = tmp_path / "info.json"
    xvfb, display = _xvfb()
    try:
        run = subprocess.run([bpy.app.binary_path, "--factory-startup", "-p", "0", "0", "1024", "768",
                              "-P", os.path.join(HERE, "info_log_window.py"), "--", str(out), str(folder)],
                             env=dict(os.environ, DISPLAY=display, PYTHONDONTWRITEBYTECODE="1"),
                             capture_output=True, text=True, timeout=300)
    finally:
        xvfb.kill()
        xvfb.wait()
    assert out.exists(), run.stdout + run.stderr
    found = json.loads(out.read_text())
    assert "error" not in found, found.get("error")
    assert found["clutter"] == 8 and found["regions"] > 0, found  # both buttons did their work
    lines = found["lines"]
    assert [line for line in lines if line.startswith("bpy.ops.")] == \
        ["bpy.ops.clutter.augment()", "bpy.ops.clutter.find_regions()"], lines


def test_of_the_other_formats_only_obj_and_stl_log_their_import(tmp_path, operator_calls):
    """PLY and X3D import through operators that Blender does not log, whose select_all finds
    nothing to deselect; the OBJ and STL importers (C++, no Python module) log a line a file."""
    lib = tmp_path / "lib" / "things"
    lib.mkdir(parents=True)
    bpy.ops.mesh.primitive_cube_add()
    with warnings.catch_warnings():  # Blender 3.4's exporters have invalid escapes, which -W error would raise
        warnings.simplefilter("ignore")
        bpy.ops.export_mesh.ply(filepath=str(lib / "a.ply"))
        bpy.ops.export_mesh.stl(filepath=str(lib / "b.stl"))
        bpy.ops.export_scene.x3d(filepath=str(lib / "c.x3d"))
        bpy.ops.wm.obj_export(filepath=str(lib / "d.obj"))
    assert bpy.context.selected_objects  # the cube: something for an importer's select_all to deselect
    del operator_calls[:]
    told = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        root = library_io.import_folder(str(tmp_path / "lib"), warnings=told)
    assert len(list(root.all_objects)) == 4, told
    assert logged(operator_calls) == ["wm.stl_import", "wm.obj_import"], operator_calls
