"""Tests of the add-on's bpy-free core (addon/clutter_panel/core), one file per module.

A package, so that its test files may share names with the module's tests one folder up.
"""
