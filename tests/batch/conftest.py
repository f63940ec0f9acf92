"""Shared setup for the batch runner's tests: the batch package and the add-on's pure Python on
sys.path, Blender, a fake Blender for the fast tests, and a Dask LocalCluster of 2 workers."""

from __future__ import annotations

import os
import shutil
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
for path in (os.path.join(REPO, "batch"), os.path.join(REPO, "addon"), HERE):
    if path not in sys.path:
        sys.path.insert(0, path)

FAKE_BLENDER = os.path.join(HERE, "fake_blender.py")


@pytest.fixture(scope="session")
def blender():
    """The real Blender (CLUTTER_BLENDER, else blender on PATH); scripts/setup.sh installs it."""
    exe = shutil.which(os.environ.get("CLUTTER_BLENDER", "blender"))
    assert exe, "Blender not found: install it (scripts/setup.sh) or set CLUTTER_BLENDER"
    return exe


@pytest.fixture(scope="session")
def cluster_client():
    """A LocalCluster of 2 single-threaded workers on loopback, shared by the Dask tests."""
    from distributed import Client

    from clutter_batch import runner

    cluster = runner.local_cluster(2)
    client = Client(cluster)
    yield client
    client.close()
    cluster.close()
