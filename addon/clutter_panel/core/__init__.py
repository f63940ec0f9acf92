"""The bpy-free part of the add-on: marshalling, settings, parameters and reports.

Nothing here imports bpy, so plain pytest runs its tests (tests/python/addon_core/).
"""
