"""augment.py end to end, in fresh Blender processes: --help, bad arguments (exit 2), refusing to
overwrite the input, the demo run with report and renders, and the same seed giving the same result."""

import json
import os
import re
import subprocess

import pytest

bpy = pytest.importorskip("bpy")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AUGMENT = os.path.join(REPO, "augment.py")


def run(*args, scene=None, timeout=240, cwd=None):
    cmd = [bpy.app.binary_path, "-b", "--factory-startup"]
    if scene:
        cmd.append(str(scene))
    cmd += ["-P", AUGMENT, "--"] + [str(a) for a in args]
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def test_help():
    code, out, err = run("--help")
    assert code == 0, err
    assert "usage: blender -b [scene.blend] -P augment.py --" in out
    for opt in ("--library", "--count", "--volume", "--seed", "--output", "--render", "--report", "--overwrite"):
        assert opt in out


@pytest.mark.parametrize("args, message", [
    (("--count", "3"), "--output"),
    (("--output", "x.blend", "--count", "-2"), "count"),
    (("--output", "x.blend", "--count", "2", "--volume", "1"), "not allowed with"),
    (("--output", "x.blend", "--bogus"), "unrecognized"),
    (("--output", "x.blend", "--library", "/no/such/dir_or_collection"), "neither a folder nor a collection"),
    (("--output", "x.blend", "--furniture", "NoSuchCollection"), "no collection named"),
])
def test_bad_arguments_exit_2(tmp_path, args, message):
    code, out, err = run(*args, cwd=tmp_path)  # so that a relative x.blend would land in tmp_path
    assert code == 2, (out, err)
    assert message in err
    assert not (tmp_path / "x.blend").exists()


def test_a_bad_weight_in_a_tags_file_exits_2(tmp_path):
    # Refused as it is read, before Blender's 0-bounded weight property could clamp it to 0.
    tags = tmp_path / "neg.json"
    tags.write_text(json.dumps({"objects": {"Cube": {"composition": {"books": -1, "mugs": 1}}}}))
    code, out, err = run("--library", tmp_path, "--output", "x.blend", "--tags", tags, cwd=tmp_path)
    assert code == 2, (out, err)
    assert "objects.Cube: weight of 'books' must be finite and >= 0, not -1" in err
    assert not (tmp_path / "x.blend").exists()


def test_never_overwrites_its_input(tmp_path):
    scene = tmp_path / "in.blend"
    bpy.ops.mesh.primitive_cube_add()
    bpy.ops.wm.save_as_mainfile(filepath=str(scene))
    stamp = os.stat(scene).st_mtime_ns
    code, out, err = run("--library", "Collection", "--output", scene, scene=scene)
    assert code == 2 and "refusing to overwrite" in err
    assert os.stat(scene).st_mtime_ns == stamp


def test_demo_end_to_end_and_deterministic(tmp_path, addon_enabled):
    base = ["--count", "15", "--seed", "3", "--resolution", "320", "200"]
    code, out, err = run(*base, "--output", tmp_path / "a.blend", "--render", tmp_path / "a.png",
                         "--report", tmp_path / "a.json", "--side-by-side")
    assert code == 0, out + err
    for name in ("a.blend", "a_before.png", "a_after.png", "a_regions.png", "a.png", "a.json"):
        assert (tmp_path / name).is_file(), name
    report = json.loads((tmp_path / "a.json").read_text())
    assert report["demo"] is True and len(report["placed"]) + len(report["rejected"]) == 15
    assert report["settings"]["seed"] == 3 and report["summary"].startswith("placed ")
    assert report["analysis"]["regions"] and "timings" in report
    # The counts printed are the result's own analysis, made once (Augment's), not a second one.
    kept, dropped = report["analysis"]["regions"], report["analysis"]["dropped"]
    assert out.count("regions kept") == 1
    assert f"Clutter: {len(kept)} regions kept, {len(dropped)} dismissed" in out
    for p in report["placed"]:
        assert len(p["matrix"]) == 4 and re.fullmatch(r".+\.clutter(\.\d+)?", p["object"]), p["object"]
    # A second fresh process with the same seed gives the same result.
    code, out, err = run(*base, "--output", tmp_path / "b.blend", "--report", tmp_path / "b.json")
    assert code == 0, out + err
    again = json.loads((tmp_path / "b.json").read_text())
    assert [(p["item"], p["matrix"]) for p in again["placed"]] == [(p["item"], p["matrix"]) for p in report["placed"]]
    # The saved file holds the clutter, as linked duplicates with their properties.
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "a.blend"))
    made = [o for o in bpy.data.objects if "clutter_item" in o.keys()]
    assert len(made) == len(report["placed"])
    # Its panel lists that analysis's regions, and the preview the regions picture took is gone.
    rows = bpy.context.scene.clutter.regions
    assert sorted((r.object_name, r.first_polygon) for r in rows if not r.dropped) == sorted(
        (r["object"], r["first_polygon"]) for r in kept)
    from clutter_panel import preview
    assert not [o for o in bpy.data.objects if o.get(preview.MARK)]
    assert all(o.data.users >= 2 for o in made)  # shared with the library object
