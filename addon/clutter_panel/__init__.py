"""Clutter: a Blender add-on that augments furniture scenes with naturalistic clutter."""
