"""One version: the add-on's manifest owns it, CMake reads it for the project and the module, and
Blender 3.4's bl_info (a literal Blender parses without running the file) must say the same."""

import os
import re

import clutter_panel
from conftest import REPO


def test_the_module_and_bl_info_carry_the_manifests_version(cn):
    with open(os.path.join(REPO, "addon", "clutter_panel", "blender_manifest.toml"), encoding="utf-8") as fh:
        version = re.search(r'^version = "([^"]+)"', fh.read(), re.M).group(1)
    assert cn.__version__ == version
    assert ".".join(str(n) for n in clutter_panel.bl_info["version"]) == version
