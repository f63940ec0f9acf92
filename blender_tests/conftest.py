"""Fixtures for tests run inside Blender (see run.py)."""

import os
import sys

import pytest

bpy = pytest.importorskip("bpy", reason="blender_tests must run inside Blender: see blender_tests/run.py")

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ADDON_DIR = os.path.join(REPO, "addon")
if ADDON_DIR not in sys.path:
    sys.path.insert(0, ADDON_DIR)


@pytest.fixture(autouse=True)
def factory_scene():
    """Every test starts from an empty factory scene."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    yield
    bpy.ops.wm.read_factory_settings(use_empty=True)


@pytest.fixture(scope="session")
def assets_dir():
    """Folder of the real third-party models (<repo>/../shared/assets/base_meshes/models)."""
    import room  # beside this file; it needs the add-on on the path, as above

    if not os.path.isdir(room.ASSETS):
        pytest.skip(f"real assets not found: {room.ASSETS} does not exist")
    return room.ASSETS


@pytest.fixture(scope="session")
def clutter_native():
    """The compiled core, loaded the way the add-on loads it."""
    from clutter_panel import native

    try:
        return native.load()
    except ImportError as exc:
        pytest.fail(f"clutter_native is not importable: {exc}")


@pytest.fixture
def addon_enabled(clutter_native):
    """The add-on registered (with its module loaded) for one test."""
    import helpers

    helpers.setup_addon()
    yield
    helpers.teardown_addon()
