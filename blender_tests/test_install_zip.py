"""The add-on zip from addon/build_zip.py installs, enables and works like a user's "Install...".

The zip is built into tmp_path and installed with Blender's own operator,
``preferences.addon_install(target='PREFS')``, into ``<tmp>/scripts/addons``:
the test points ``preferences.filepaths.script_directory`` at ``<tmp>/scripts``
for its duration, so nothing lands in the user's real config (``target='DEFAULT'``
would write to ``~/.config/blender/3.4/scripts/addons``).

The suite imports the repo's ``clutter_panel`` (``addon/`` is on sys.path), so the
test takes that package out of sys.modules and ``addon/`` out of sys.path while the
installed copy is enabled, and puts both back afterwards (a fixture does it even
when the test fails), so later tests keep using the repo's package.

One limit: pybind11 refuses a second copy of ``clutter_native`` in one process
("type already registered"), and the suite loads the repo's build first (the
``clutter_native`` fixture). The installed package therefore runs on that
already-loaded module inside Blender; that the installed ``.so`` itself is a
complete, loadable build is checked by a byte comparison and by loading it with
the installed ``clutter_panel.native`` in a separate /usr/bin/python3.
"""

import hashlib
import importlib
import os
import subprocess
import sys

import pytest

bpy = pytest.importorskip("bpy")

import addon_utils  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ADDON_DIR = os.path.join(REPO, "addon")
BUILD_ZIP = os.path.join(ADDON_DIR, "build_zip.py")
SYSTEM_PYTHON = "/usr/bin/python3"
NAME = "clutter_panel"

# Classes the add-on registers (operators.py, panels.py), and the properties properties.py hangs
# on Blender's types: written out here, so that one the add-on stops registering fails the test.
OPERATORS = ("CLUTTER_OT_find_regions", "CLUTTER_OT_clear_regions", "CLUTTER_OT_augment", "CLUTTER_OT_clear",
             "CLUTTER_OT_composition_add", "CLUTTER_OT_composition_remove", "CLUTTER_OT_region_override_clear",
             "CLUTTER_OT_build_demo", "CLUTTER_OT_region_select", "CLUTTER_OT_redo", "CLUTTER_OT_variation_set")
PANELS = ("CLUTTER_PT_main", "CLUTTER_PT_regions", "CLUTTER_PT_tags", "CLUTTER_PT_variation", "CLUTTER_PT_advanced",
          "CLUTTER_UL_composition", "CLUTTER_UL_regions")
RNA_PROPS = ((bpy.types.Scene, "clutter"), (bpy.types.Collection, "clutter_tag"),
             (bpy.types.Object, "clutter_tag"), (bpy.types.Object, "clutter_regions"))


def ours(name):
    return name == NAME or name.startswith(NAME + ".")


def registered():
    return ([hasattr(bpy.types, c) for c in OPERATORS + PANELS]
            + [hasattr(t, p) for t, p in RNA_PROPS])


def under(path, folder):
    return os.path.commonpath([os.path.realpath(path), os.path.realpath(folder)]) == os.path.realpath(folder)


def reraise(exc):
    raise exc


def sha256(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


@pytest.fixture
def isolated(tmp_path):
    """Preferences script directory in tmp_path; sys.path/sys.modules/preferences restored afterwards."""
    prefs = bpy.context.preferences
    saved_script_dir = prefs.filepaths.script_directory
    saved_path = list(sys.path)
    saved_modules = {k: v for k, v in sys.modules.items() if ours(k)}
    scripts = tmp_path / "scripts"
    scripts.mkdir()
    addons = scripts / "addons"
    prefs.filepaths.script_directory = str(scripts)
    # The installed copy must be the one imported: no repo package in sys.modules or on sys.path.
    for k in saved_modules:
        del sys.modules[k]
    sys.path[:] = [p for p in sys.path if not os.path.isdir(os.path.join(p or ".", NAME))]
    importlib.invalidate_caches()
    try:
        yield str(addons)
    finally:
        # Best effort when the test stopped half-way; the test itself checks each step.
        mod = sys.modules.get(NAME)
        if mod is not None and getattr(mod, "__addon_enabled__", False):
            addon_utils.disable(NAME, default_set=True)
        if mod is not None and hasattr(bpy.types.Scene, "clutter"):
            try:
                mod.unregister()
            except Exception:  # pragma: no cover - cleanup only
                pass
        if NAME in bpy.context.preferences.addons:
            bpy.context.preferences.addons.remove(bpy.context.preferences.addons[NAME])
        installed = os.path.join(str(addons), NAME)
        if os.path.isdir(installed):
            import shutil
            shutil.rmtree(installed)
        for k in [k for k in sys.modules if ours(k)]:
            del sys.modules[k]
        sys.modules.update(saved_modules)
        prefs.filepaths.script_directory = saved_script_dir
        addon_utils.modules_refresh()
        sys.path[:] = saved_path
        for p in list(sys.path_importer_cache):
            if p and under(p, str(tmp_path)):
                del sys.path_importer_cache[p]
        importlib.invalidate_caches()


def _build_zip(tmp_path):
    """Step 1: the zip, built with the project's script as a user would."""
    zip_path = tmp_path / "dist" / "clutter_panel.zip"
    proc = subprocess.run([SYSTEM_PYTHON, BUILD_ZIP, "--output", str(zip_path)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert zip_path.is_file() and (tmp_path / "dist" / "clutter_panel_extension.zip").is_file()
    import zipfile
    with zipfile.ZipFile(zip_path) as zf:
        names = zf.namelist()
    assert f"{NAME}/__init__.py" in names
    assert any(n.startswith(f"{NAME}/clutter_native.") and n.endswith(".so") for n in names), names
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names), names
    assert f"{NAME}/augment.py" in names  # the CLI comes with the add-on
    return zip_path


def _install(zip_path, addons, clutter_native):
    """Step 2: installed with Blender's operator into <tmp>/scripts/addons (target='PREFS');
    returns the installed folder and its .so."""
    assert bpy.ops.preferences.addon_install(filepath=str(zip_path), overwrite=True, target='PREFS') == {"FINISHED"}
    installed = os.path.join(addons, NAME)
    assert os.path.isfile(os.path.join(installed, "__init__.py"))
    so_name = os.path.basename(clutter_native.__file__)
    installed_so = os.path.join(installed, so_name)
    assert os.path.isfile(installed_so), os.listdir(installed)
    assert sha256(installed_so) == sha256(clutter_native.__file__)
    assert not os.path.exists(os.path.join(os.path.expanduser("~"), ".config", "blender", "3.4", "scripts",
                                           "addons", NAME))
    assert addons in sys.path  # Blender's refresh_script_paths() added the new folder
    return installed, installed_so


def _run_installed_cli(installed, tmp_path):
    """The CLI runs from the installed add-on, as the README says, with no checkout."""
    proc = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "-P", os.path.join(installed, "augment.py"),
                           "--", "--help"], capture_output=True, text=True, timeout=120, cwd=str(tmp_path))
    assert proc.returncode == 0 and "usage: blender -b [scene.blend] -P augment.py" in proc.stdout, proc.stderr
    assert NAME in {m.__name__ for m in addon_utils.modules()}


def _enable(installed):
    """Step 3: enabled the way the preferences checkbox does; every class of the installed copy registered."""
    mod = addon_utils.enable(NAME, default_set=True, handle_error=reraise)
    assert mod is not None
    assert under(mod.__file__, installed) and not under(mod.__file__, ADDON_DIR), mod.__file__
    assert sys.modules[NAME] is mod
    assert NAME in bpy.context.preferences.addons
    assert addon_utils.check(NAME) == (True, True)
    for sub in ("operators", "panels", "properties", "augment_job", "regions", "native"):
        assert under(sys.modules[f"{NAME}.{sub}"].__file__, installed), sub
    assert all(registered()), dict(zip(OPERATORS + PANELS + tuple(p for _, p in RNA_PROPS), registered()))
    ops_mod = sys.modules[f"{NAME}.operators"]
    panels_mod = sys.modules[f"{NAME}.panels"]
    assert bpy.types.CLUTTER_OT_find_regions is ops_mod.CLUTTER_OT_find_regions
    assert bpy.types.CLUTTER_PT_main is panels_mod.CLUTTER_PT_main
    scene = bpy.context.scene
    assert scene.clutter.count == 30 and len(scene.clutter.regions) == 0  # the installed defaults


def _check_installed_loader(addons, installed, installed_so, repo_clutter, tmp_path):
    """The installed loader finds the installed build; in this process it shares the loaded module
    (see top), and in a fresh system Python the installed .so loads on its own."""
    inst_native = sys.modules[f"{NAME}.native"]
    assert inst_native.compatible_file() == installed_so
    assert inst_native.load() is repo_clutter
    code = ("import sys; sys.path.insert(0, sys.argv[1]); from clutter_panel import native; "
            "m = native.load(); print(m.__file__); print(native.__file__)")
    proc = subprocess.run([SYSTEM_PYTHON, "-B", "-c", code, addons], capture_output=True, text=True, timeout=120,
                          cwd=str(tmp_path))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    so_file, loader_file = proc.stdout.split()[-2:]
    assert so_file == installed_so and under(loader_file, installed), proc.stdout


def _find_regions_on_a_cube():
    """Step 4: Find Regions on a cube as furniture, through the installed add-on."""
    calls = []
    inst_regions = sys.modules[f"{NAME}.regions"]
    real_find = inst_regions.find_regions

    def spy(*a, **k):
        calls.append(1)
        return real_find(*a, **k)

    inst_regions.find_regions = spy
    try:
        bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0.5))
        cube = bpy.context.active_object
        assert bpy.ops.clutter.find_regions.poll()
        assert bpy.ops.clutter.find_regions() == {"FINISHED"}
    finally:
        inst_regions.find_regions = real_find
    assert calls == [1]
    scene = bpy.context.scene
    rows = [r for r in scene.clutter.regions if r.object_name == cube.name]
    assert rows, [(r.object_name, r.area) for r in scene.clutter.regions]
    top = max(rows, key=lambda r: r.area)
    assert top.area == pytest.approx(1.0, rel=0.02) and not top.dropped
    preview = sys.modules[f"{NAME}.preview"]
    assert preview.OBJECT_NAME in bpy.data.objects
    assert bpy.ops.clutter.clear_regions() == {"FINISHED"}
    assert preview.OBJECT_NAME not in bpy.data.objects


def _disable_and_remove(installed):
    """Step 5: disabled, then removed with Blender's operator (it redraws an area, so give it one)."""
    addon_utils.disable(NAME, default_set=True, handle_error=reraise)
    assert not any(registered())
    assert NAME not in bpy.context.preferences.addons
    assert addon_utils.check(NAME) == (False, False)
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win, area=win.screen.areas[0]):
        assert bpy.ops.preferences.addon_remove(module=NAME) == {"FINISHED"}
    assert not os.path.exists(installed)
    assert NAME not in {m.__name__ for m in addon_utils.modules()}


def test_install_enable_run_remove_zip(tmp_path, isolated, clutter_native):
    addons = isolated
    assert sys.modules.get("clutter_native") is clutter_native
    assert not any(registered()), "the add-on is already registered before the test"
    zip_path = _build_zip(tmp_path)
    installed, installed_so = _install(zip_path, addons, clutter_native)
    _run_installed_cli(installed, tmp_path)
    _enable(installed)
    _check_installed_loader(addons, installed, installed_so, clutter_native, tmp_path)
    _find_regions_on_a_cube()
    _disable_and_remove(installed)


def test_repo_package_is_back_after_install_test():
    """Runs after the test above (file order): the suite's clutter_panel is the repo's again."""
    import clutter_panel
    from clutter_panel import native, operators

    assert under(clutter_panel.__file__, ADDON_DIR)
    assert under(operators.__file__, ADDON_DIR) and under(native.__file__, ADDON_DIR)
    assert ADDON_DIR in sys.path
    assert not any(registered())
    clutter_panel.register()
    try:
        assert all(registered())
        assert bpy.types.CLUTTER_OT_find_regions is operators.CLUTTER_OT_find_regions
    finally:
        clutter_panel.unregister()
