"""The bpy-free part of the add-on: marshalling, settings, parameters and reports.

Nothing here imports bpy, so plain pytest can run it (see blender_tests/test_core.py,
which also runs inside Blender).
"""
