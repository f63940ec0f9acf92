"""The bpy-free part of the add-on: marshalling, settings, parameters and reports.

Nothing here imports bpy, so plain pytest runs its tests (tests/python/addon_core/). The settings'
defaults and the names of choices and patterns are the compiled core's: settings.py and params.py
read them through clutter_panel.native when first asked.
"""
