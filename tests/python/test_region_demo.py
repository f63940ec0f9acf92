"""examples/region_demo.py, run as a user runs it: plain /usr/bin/python3, no Blender."""

from __future__ import annotations

import os
import subprocess
import sys

import clutter_native

from conftest import REPO

DEMO = os.path.join(REPO, "examples", "region_demo.py")


def run(*args):
    return subprocess.run([sys.executable, DEMO, *args], capture_output=True, text=True, timeout=120)


def test_the_demo_room_keeps_the_furniture_tops_and_dismisses_the_hidden_shelf():
    proc = run("--rays", "32")
    assert proc.returncode == 0, proc.stderr
    kept, _, dropped = proc.stdout.partition("regions dropped:")
    for name in ("desk", "bookcase", "cabinet"):
        assert f"\n{name} " in kept, proc.stdout
    assert "cabinet_shelf:1 at z=0.46: visibility 0 is below the threshold" in dropped, proc.stdout
    assert "floor:1 at z=0.00: the room's floor" in dropped, proc.stdout  # a room shell, no attraction 0 needed
    assert "cabinet_shelf" not in kept and "\nfloor " not in kept


def test_hemisphere_choices_and_default_are_the_modules():
    help_text = run("--help").stdout
    names = clutter_native.CHOICES["hemisphere"]
    assert "{" + ",".join(names) + "}" in help_text
    default = clutter_native.defaults()["settings"]["hemisphere"]
    assert f"(default {default})" in " ".join(help_text.split())
    for name in names:
        assert run("--hemisphere", name, "--rays", "8").returncode == 0, name
    wrong = run("--hemisphere", "room")
    assert wrong.returncode == 2 and "invalid choice: 'room'" in wrong.stderr
    with open(DEMO) as fh:
        source = fh.read()
    assert not [n for n in names if f'"{n}"' in source or f"'{n}'" in source], "the example spells a choice again"
