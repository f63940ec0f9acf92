"""Clutter: a Blender add-on that augments furniture scenes with naturalistic clutter.

Blender 3.4 reads ``bl_info``; Blender 4.2+ installs the package as an
extension from ``blender_manifest.toml``. Importing this package does not
import bpy (so ``clutter_panel.core`` and ``clutter_panel.native`` work under
plain pytest); :func:`register` imports the bpy parts.
"""

bl_info = {
    "name": "Clutter",
    "author": "Clutter project",
    "version": (0, 2, 0),  # blender_manifest.toml's, which owns it (a literal: Blender parses bl_info)
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Clutter",
    "description": "Augment furniture scenes with plausible, physically settled clutter",
    "category": "Object",
    "doc_url": "",
    "support": "COMMUNITY",
}

_registered = []


def register():
    from . import operators, panels, properties

    for module in (properties, operators, panels):
        module.register()
        _registered.append(module)


def unregister():
    while _registered:
        _registered.pop().unregister()
