"""augment.py's exit codes follow the facts, in fresh Blender processes: 0 only when the output
(and the report, when asked) was written; 1 with a one-line reason when a write fails, leaving
nothing behind; 2 for bad arguments, including an output that is the input by another path (a
symlink, a hard link); 130 on Ctrl-C, which cancels at once and writes nothing; 1 with the loader's
message when the compiled module (which owns the options' defaults) cannot be loaded. Every case
checks that the input .blend is byte for byte what it was."""

import hashlib
import os
import shutil
import signal
import subprocess
import time

import pytest

bpy = pytest.importorskip("bpy")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AUGMENT = os.path.join(REPO, "augment.py")
FAST = ["--count", "3", "--seed", "1", "--population", "4", "6", "--generations", "3", "4",
        "--visibility-rays", "8", "--clearance-rays", "4"]


def sha256(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    """The demo room and library saved as an input scene; yields (path, its sha256, options)."""
    from clutter_panel import demo

    bpy.ops.wm.read_homefile(use_empty=True)
    built = demo.build(bpy.context.scene)
    path = tmp_path_factory.mktemp("input") / "room.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    options = ["--library", built["library"].name, "--furniture", built["furniture"].name]
    return path, sha256(path), options


def command(scene_path, *args):
    blender = [bpy.app.binary_path, "-b", "--factory-startup", str(scene_path), "-P", AUGMENT, "--"]
    return blender + [str(a) for a in args]


def run(scene_path, *args, timeout=300):
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(command(scene_path, *args), capture_output=True, text=True, timeout=timeout, env=env)
    return p.returncode, p.stdout, p.stderr


def error_lines(err):
    return [line for line in err.splitlines() if line.startswith("augment.py: error:")]


def leftovers(folder):
    return sorted(f for f in os.listdir(folder) if ".partial-" in f)


def test_success_writes_output_and_report_and_exits_0(scene, tmp_path):
    path, digest, options = scene
    code, out, err = run(path, *options, *FAST, "--output", tmp_path / "out.blend", "--report", tmp_path / "r.json")
    assert code == 0, out + err
    assert (tmp_path / "out.blend").is_file() and (tmp_path / "r.json").is_file()
    assert leftovers(tmp_path) == []
    assert sha256(path) == digest


@pytest.mark.parametrize("where", ["unwritable folder", "under a file"])
def test_an_output_that_cannot_be_written_exits_1_with_one_line(scene, tmp_path, where):
    path, digest, options = scene
    (tmp_path / "file.txt").write_text("not a folder")
    # /proc takes no new files even from root, for whom a folder's mode bits mean nothing.
    output = "/proc/clutter_out.blend" if where == "unwritable folder" else tmp_path / "file.txt" / "out.blend"
    code, out, err = run(path, *options, *FAST, "--output", output)
    assert code == 1, out + err
    assert len(error_lines(err)) == 1 and "could not write the output" in err, err
    assert "Traceback" not in err
    assert not os.path.exists(output) and leftovers(tmp_path) == []
    assert sha256(path) == digest


def test_a_report_that_cannot_be_written_exits_1_and_writes_no_output(scene, tmp_path):
    path, digest, options = scene
    (tmp_path / "file.txt").write_text("not a folder")
    code, out, err = run(path, *options, *FAST, "--output", tmp_path / "out.blend",
                         "--report", tmp_path / "file.txt" / "r.json")
    assert code == 1, out + err
    assert len(error_lines(err)) == 1 and "could not write the output" in err, err
    assert not (tmp_path / "out.blend").exists() and leftovers(tmp_path) == []
    assert sha256(path) == digest


@pytest.mark.parametrize("link", ["hard link", "symlink"])
def test_an_output_that_is_the_input_by_another_path_exits_2(scene, tmp_path, link):
    path, digest, options = scene
    other = tmp_path / "other.blend"
    (os.link if link == "hard link" else os.symlink)(path, other)
    code, out, err = run(path, *options, *FAST, "--output", other)
    assert code == 2, out + err
    assert "refusing to overwrite" in err
    assert sha256(path) == digest


def test_bad_arguments_exit_2(scene, tmp_path):
    path, digest, options = scene
    code, out, err = run(path, *options, "--count", "x", "--output", tmp_path / "out.blend")
    assert code == 2, out + err
    assert not (tmp_path / "out.blend").exists()
    assert sha256(path) == digest


def test_ctrl_c_cancels_at_once_exits_130_and_writes_nothing(scene, tmp_path):
    path, digest, options = scene
    output = tmp_path / "out.blend"
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.Popen(command(path, *options, "--count", "200", "--seed", "1", "--output", output),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        for line in proc.stdout:  # placement under way: its progress is printed
            if line.startswith("Clutter: ") and line.strip().endswith("%"):
                break
        sent = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=30)
        waited = time.perf_counter() - sent
        err = proc.stderr.read()
    finally:
        proc.kill()
        proc.wait()
        proc.stdout.close()
        proc.stderr.close()
    print(f"Ctrl-C to exit: {waited:.2f} s")
    assert code == 130, err
    assert "interrupted" in err and len(error_lines(err)) == 1, err
    assert waited < 5, f"Ctrl-C took {waited:.1f} s to stop the run"  # Blender's own shutdown included
    assert not output.exists() and leftovers(tmp_path) == []
    assert sha256(path) == digest


@pytest.fixture
def without_module(tmp_path):
    """augment.py beside a copy of the add-on that lacks the compiled module (a build for another
    Python would look the same to the loader)."""
    tree = tmp_path / "tree"
    shutil.copytree(os.path.join(REPO, "addon", "clutter_panel"), tree / "addon" / "clutter_panel",
                    ignore=shutil.ignore_patterns("clutter_native*.so", "__pycache__"))
    shutil.copy(AUGMENT, tree / "augment.py")
    return tree


def test_no_module_exits_1_with_the_loaders_message(scene, tmp_path, without_module):
    path, digest, options = scene
    cmd = command(path, *options, "--output", tmp_path / "out.blend")
    cmd[cmd.index(AUGMENT)] = str(without_module / "augment.py")
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    assert p.returncode == 1, p.stdout + p.stderr
    assert len(error_lines(p.stderr)) == 1 and "Cannot load the Clutter native module" in p.stderr, p.stderr
    assert "no clutter_native" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "out.blend").exists()
    assert sha256(path) == digest


def test_no_module_the_add_on_still_registers_and_its_panel_says_why(without_module):
    # The settings' defaults are the module's; without it the add-on must still register, so that
    # the panel can name the problem instead of Blender refusing the add-on with a traceback.
    code = ("import sys; sys.path.insert(0, sys.argv[-1]); import bpy, clutter_panel; clutter_panel.register(); "
            "from clutter_panel import panels; print('REGISTERED', hasattr(bpy.types.Scene, 'clutter')); "
            "print('PROBLEM', panels.module_problem()); "
            "exec('try:\\n bpy.ops.clutter.find_regions()\\nexcept RuntimeError as e:\\n print(\\'FIND\\', e)')")
    p = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr",
                        code, "--", str(without_module / "addon")], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "REGISTERED True" in p.stdout, p.stdout + p.stderr
    assert "PROBLEM Cannot load the Clutter native module" in p.stdout and "no clutter_native" in p.stdout
    # An operator called anyway (from a script, or F3) says the same, not a traceback.
    assert "FIND Error: Cannot load the Clutter native module" in p.stdout, p.stdout + p.stderr
