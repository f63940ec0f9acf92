"""Loader for the compiled core module ``clutter_native`` (no bpy here).

CMake builds the pybind11 module straight into this folder, for example
``clutter_native.cpython-311-x86_64-linux-gnu.so``. :func:`load` imports it
under its own name ``clutter_native`` and caches it. When the file is missing,
or was built for another Python than the one running, it raises ImportError
saying which files were found and which Python is running, so the user knows
what to rebuild.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys
from types import ModuleType
from typing import List, Optional

MODULE_NAME = "clutter_native"
PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))

_module: Optional[ModuleType] = None


def _python_description() -> str:
    where = f"prefix {sys.prefix}"
    if "bpy" in sys.modules:
        where += ", inside Blender"
    else:
        where += f", executable {sys.executable or '?'}"
    return (
        f"Python {sys.version.split()[0]} ({where}; it imports files ending in "
        f"{', '.join(importlib.machinery.EXTENSION_SUFFIXES)})"
    )


def found_files(folder: str = PACKAGE_DIR) -> List[str]:
    """Every file in ``folder`` that looks like a build of the module, any Python."""
    try:
        names = os.listdir(folder)
    except OSError:
        return []
    return sorted(
        n
        for n in names
        if n.startswith(MODULE_NAME + ".") and n.endswith((".so", ".pyd", ".dylib"))
    )


def compatible_file(folder: str = PACKAGE_DIR) -> Optional[str]:
    """Path of the build that this Python can import, or None.

    A name matches when it is exactly ``clutter_native`` plus one of this
    interpreter's extension suffixes, as the normal import system requires.
    The most specific suffix (the ABI-tagged one) wins.
    """
    present = set(found_files(folder))
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        name = MODULE_NAME + suffix
        if name in present:
            return os.path.join(folder, name)
    return None


def load(folder: str = PACKAGE_DIR) -> ModuleType:
    """Import and return ``clutter_native`` from ``folder`` (cached).

    Raises ImportError with a clear message if no compatible build is there.
    """
    global _module
    if _module is not None:
        return _module

    existing = sys.modules.get(MODULE_NAME)
    if existing is not None:
        # Loading one extension twice under one name would clash; reuse it.
        _module = existing
        return existing

    path = compatible_file(folder)
    if path is None:
        found = found_files(folder)
        if found:
            detail = (
                "found only builds for another Python: "
                + ", ".join(found)
                + f"; expected a file named {MODULE_NAME}"
                + importlib.machinery.EXTENSION_SUFFIXES[0]
            )
        else:
            detail = "no clutter_native*.so file is there"
        raise ImportError(
            f"Cannot load the Clutter native module from {folder}: {detail}. "
            f"Running {_python_description()}. Build it for this Python, e.g. "
            "cmake -S . -B build -DPython_EXECUTABLE=/usr/bin/python3 && "
            "cmake --build build",
            name=MODULE_NAME,
        )

    spec = importlib.util.spec_from_file_location(MODULE_NAME, path)
    if spec is None or spec.loader is None:  # pragma: no cover - defensive
        raise ImportError(f"Cannot create an import spec for {path}", name=MODULE_NAME, path=path)
    try:
        module = importlib.util.module_from_spec(spec)  # dlopen happens here
        sys.modules[MODULE_NAME] = module
        spec.loader.exec_module(module)
    except Exception as exc:
        sys.modules.pop(MODULE_NAME, None)
        raise ImportError(
            f"Found {path} but could not load it ({type(exc).__name__}: {exc}). "
            f"Running {_python_description()}. The build may be stale, for another "
            "Python, or missing a shared library (Embree, ODE, GAlib)",
            name=MODULE_NAME,
            path=path,
        ) from exc
    _module = module
    return module
