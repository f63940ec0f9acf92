"""Shared setup for the clutter_native tests and the add-on core's tests (addon_core/).

Puts addon/clutter_panel (where CMake builds the module), addon/ (for the
bpy-free clutter_panel.core) and this folder (for the mesh helpers in
clutter_meshes.py) on sys.path, so that `import clutter_native`, `import
clutter_panel.core` and `import clutter_meshes` work from any working directory.
"""

from __future__ import annotations

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ADDON_DIR = os.path.join(REPO, "addon")
MODULE_DIR = os.path.join(ADDON_DIR, "clutter_panel")

for path in (MODULE_DIR, ADDON_DIR, HERE):
    if path not in sys.path:
        sys.path.insert(0, path)

import clutter_native  # noqa: E402  (needs the path above)
import clutter_meshes  # noqa: E402


def pytest_report_header(config):
    return f"clutter_native {clutter_native.__version__} from {clutter_native.__file__}"


@pytest.fixture
def cn():
    """The native module."""
    return clutter_native


@pytest.fixture
def cube():
    """A fresh unit cube object (6 outward quads, top is polygon 1)."""
    return clutter_meshes.box(name="cube")
