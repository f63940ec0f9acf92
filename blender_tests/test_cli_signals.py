"""Ctrl-C of augment.py wherever it lands, in fresh Blender processes: in the folder library's glTF
import, in the instance pass's Cycles render (whose engine swallows the KeyboardInterrupt), and twice
in quick succession; each exits 130 and writes nothing. And an importer that fails half way leaves
none of what it made."""

import os
import signal
import subprocess
import time
import warnings

import pytest

bpy = pytest.importorskip("bpy")

import test_cli_exits  # noqa: E402
import test_cli_outputs  # noqa: E402
from test_cli_exits import FAST, command, error_lines  # noqa: E402

from clutter_panel import library_io  # noqa: E402

scene, table = test_cli_exits.scene, test_cli_outputs.table  # their fixtures


def interrupt(cmd, ready, delays=(0.0,), timeout=60):
    """Start cmd, wait for a stdout line for which ready(line) holds, then send SIGINT after each
    of delays (seconds from the previous one). Returns (exit code, stdout, stderr)."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.Popen([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)
    seen = []
    try:
        for line in proc.stdout:
            seen.append(line)
            if ready(line):
                break
        for delay in delays:
            time.sleep(delay)
            proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=timeout)
        return proc.returncode, "".join(seen) + out, err
    finally:
        proc.kill()
        proc.wait()


def assert_interrupted(code, out, err, folder):
    assert code == 130, out + err
    assert "interrupted" in err and len(error_lines(err)) == 1, err
    assert "terminate called" not in err, err
    assert os.listdir(folder) == []


@pytest.fixture(scope="module")
def big_folder_library(tmp_path_factory, assets_dir):
    """Forty glTF models in one class: an import long enough to be interrupted in."""
    lib = tmp_path_factory.mktemp("biglib")
    (lib / "things").mkdir()
    names = sorted(n for n in os.listdir(assets_dir) if os.path.isfile(os.path.join(assets_dir, n, n + ".glb")))
    for i in range(40):
        n = names[i % len(names)]
        os.symlink(os.path.join(assets_dir, n, n + ".glb"), lib / "things" / f"{i:02d}_{n}.glb")
    return lib


def test_ctrl_c_during_the_folder_librarys_import_exits_130(table, big_folder_library, tmp_path):
    path, _, options = table
    out_dir = tmp_path / "out"
    cmd = command(path, "--library", big_folder_library, *options, *FAST, "--output", out_dir / "o.blend",
                  "--report", out_dir / "r.json")
    # The importer prints this after each file: the next is under way when the signal lands.
    assert_interrupted(*interrupt(cmd, lambda line: "glTF import finished" in line), tmp_path)


def test_ctrl_c_during_the_instance_pass_exits_130(table, tmp_path):
    path, _, options = table
    cmd = command(path, "--library", "Lib", *options, *FAST, "--output", tmp_path / "o.blend",
                  "--instance-pass", tmp_path / "ids.png", "--resolution", "480", "300")
    # Cycles prints "Fra:1 ..." as it renders; only the instance pass uses it here.
    assert_interrupted(*interrupt(cmd, lambda line: line.startswith("Fra:")), tmp_path)


@pytest.mark.parametrize("attempt", range(3))
def test_two_ctrl_c_50_ms_apart_exit_130(scene, tmp_path, attempt):
    path, _, options = scene
    cmd = command(path, *options, "--count", "200", "--seed", str(attempt), "--output", tmp_path / "o.blend")
    ready = lambda line: line.startswith("Clutter: ") and line.strip().endswith("%")  # noqa: E731
    assert_interrupted(*interrupt(cmd, ready, delays=(0.0, 0.05)), tmp_path)


@pytest.mark.parametrize("failure", [ValueError, KeyboardInterrupt])
def test_an_import_that_fails_half_way_leaves_nothing_it_made(tmp_path, monkeypatch, failure):
    """The glTF importer fails after it has made an object: that object is gone with the failed
    file, whose failure is a warning. A KeyboardInterrupt (a Ctrl-C) there stops the whole import,
    which leaves nothing either: the importer runs through its module, no operator swallows it."""
    from io_scene_gltf2.blender.imp import gltf2_blender_gltf

    bpy.ops.mesh.primitive_plane_add()
    lib = tmp_path / "lib" / "things"
    lib.mkdir(parents=True)
    with warnings.catch_warnings():  # Blender 3.4's exporter has invalid escapes, which -W error would raise
        warnings.simplefilter("ignore")
        bpy.ops.export_scene.gltf(filepath=str(lib / "plane.glb"))
    bpy.ops.object.delete()
    before, collections = set(bpy.data.objects), set(bpy.data.collections)

    def half_way(gltf):
        bpy.context.scene.collection.objects.link(bpy.data.objects.new("half", bpy.data.meshes.new("half")))
        raise failure("half way")

    monkeypatch.setattr(gltf2_blender_gltf.BlenderGlTF, "create", staticmethod(half_way))
    told = []
    if failure is KeyboardInterrupt:
        with pytest.raises(KeyboardInterrupt):
            library_io.import_folder(str(tmp_path / "lib"), warnings=told)
        assert set(bpy.data.collections) == collections  # the library's collections too
    else:
        root = library_io.import_folder(str(tmp_path / "lib"), warnings=told)
        assert any("import failed" in w and "half way" in w for w in told), told
        library_io.remove_collection_tree(root)
    assert set(bpy.data.objects) == before and "half" not in bpy.data.meshes
