"""The command line as the add-on's users meet it: every option's help says what it does and its
default, each setting has one name across the panel, the CLI, the module and the README, and
`blender -b -P augment.py` with no arguments runs the demo into out/."""

import dataclasses
import json
import os
import re
import subprocess

import pytest

bpy = pytest.importorskip("bpy")

from clutter_panel.core import cli  # noqa: E402
from clutter_panel.core.settings import Settings  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Settings given by one option for two fields, or by a pair of options.
PAIRS = {"population_min": "--population", "population_max": "--population",
         "generations_min": "--generations", "generations_max": "--generations",
         "amount_mode": None}  # amount_mode is which of --count and --volume is given


def option_of(name):
    return PAIRS.get(name, "--" + name.replace("_", "-"))


def test_every_option_has_a_help_that_says_its_default():
    parser = cli.build_parser()
    for action in parser._actions:
        if action.dest == "help":
            continue
        text = action.help or ""
        assert len(text) > 25, (action.option_strings, text)
        assert "default" in text, (action.option_strings, text)
        if action.default not in (None, False) and not isinstance(action.default, (list, tuple)):
            shown = "on" if action.default is True else str(action.default)
            assert shown in text, (action.option_strings, text)
    help_text = parser.format_help()
    for unit in ("m\u00b3", "m\u00b2", "degrees", "in m", "pixels"):
        assert unit in help_text, unit


def test_one_name_per_setting_across_cli_panel_module_and_readme():
    parser = cli.build_parser()
    options = {s: a for a in parser._actions for s in a.option_strings}
    dests = [a.dest for a in parser._actions]
    assert len(dests) == len(set(dests))
    names = [f.name for f in dataclasses.fields(Settings)]
    for name in names:
        opt = option_of(name)
        if opt is None:
            continue
        assert opt in options, name
        if name not in PAIRS:
            assert options[opt].dest == name, (name, options[opt].dest)
    # No option names a setting under another name (the old --phi and --visibility-mode).
    for action in parser._actions:
        for s in action.option_strings:
            base = s[2:].replace("-", "_")
            assert base not in ("phi", "visibility_mode"), s
    # The module's keywords are the settings' names.
    kw = Settings().placement_kwargs()
    for name in names:
        if name in PAIRS or name in ("count", "volume"):
            continue
        assert name in kw, name
    # The README's table: each row's setting, panel label, option and default.
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as fh:
        readme = fh.read()
    table = readme[readme.index("### Settings"):readme.index("### Python API inside Blender")]
    rows = {}
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 5 and cells[0] not in ("setting", "---"):
            rows[cells[0]] = cells
    defaults = Settings()
    for name in names:
        if name in PAIRS:
            continue
        assert name in rows, f"README's settings table has no row {name}"
        _setting, label, option, default, _meaning = rows[name]
        assert label == Settings.LABELS[name], name
        assert option.strip("`").split()[0] == option_of(name), name
        value = getattr(defaults, name)
        shown = ("on" if value else "off") if isinstance(value, bool) else default
        assert float(default) == value if not isinstance(value, (bool, str)) else shown == default, name
    assert rows["population_min, population_max"][2] == "`--population MIN MAX`"


def test_no_arguments_run_the_demo_into_out(tmp_path):
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "-P", os.path.join(REPO, "augment.py")],
                          capture_output=True, text=True, timeout=300, cwd=str(tmp_path), env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    out = tmp_path / "out"
    for name in ("demo.blend", "demo_before.png", "demo_regions.png", "demo_after.png", "demo_report.json"):
        assert (out / name).is_file(), name
    report = json.loads((out / "demo_report.json").read_text())
    assert report["demo"] is True and report["placed"]
    assert re.search(r"Clutter: placed \d+", proc.stdout)


def test_a_folder_import_prints_a_line_per_file_and_per_stage(assets_dir, tmp_path):
    from test_cli_exits import FAST, run
    from test_library_io import real_library_folder

    from clutter_panel import demo

    bpy.ops.wm.read_homefile(use_empty=True)
    built = demo.build(bpy.context.scene)
    scene = tmp_path / "room.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(scene), copy=True)
    lib = real_library_folder(assets_dir, tmp_path)
    code, out, err = run(scene, "--library", lib, "--furniture", built["furniture"].name, *FAST,
                         "--output", tmp_path / "out.blend")
    assert code == 0, out + err
    lines = [line for line in out.splitlines() if line.startswith("Clutter: ")]
    files = [f"Clutter: Importing {i} of 5 files" for i in range(6)]
    assert [line for line in lines if line.startswith("Clutter: Importing")] == files
    stages = ["Clutter: placing clutter on", "Clutter: 100%", "Clutter: writing the result", "Clutter: placed"]
    at = [next(i for i, line in enumerate(lines) if line.startswith(s)) for s in stages]
    assert lines.index(files[-1]) < at[0] and at == sorted(at), lines
