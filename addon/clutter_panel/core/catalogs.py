"""Asset Browser catalogs as a library's classes (no bpy).

An asset library keeps its catalogs in ``blender_assets.cats.txt`` at its root: a ``VERSION 1``
line, then one ``UUID:catalog/path:simple name`` line per catalog (``#`` starts a comment). An
asset names its catalog by UUID (``asset_data.catalog_id``). Choosing catalog ``Clutter`` as the
library makes each catalog below it a class, by its path under it: an asset in
``Clutter/stationery/books`` is an item of class ``stationery/books``, one in ``Clutter`` itself
an item of the library's root.
"""

from __future__ import annotations

import os
from typing import Dict, List, Optional

CATS_FILE = "blender_assets.cats.txt"


def parse_catalogs(text: str, where: str = CATS_FILE) -> Dict[str, str]:
    """{UUID: catalog path} of a catalog definition file's text. ValueError naming ``where`` for a
    version this does not know or a line that is not UUID:path:name."""
    catalogs: Dict[str, str] = {}
    version = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("VERSION "):
            version = line.split(None, 1)[1].strip()
            if version != "1":
                raise ValueError(f"{where}: catalog file version {version} is not supported (only 1)")
            continue
        uuid, sep, rest = line.partition(":")
        path = rest.rpartition(":")[0] if rest.count(":") else rest
        if not sep or not uuid or not path:
            raise ValueError(f"{where}, line {number}: not a catalog line (UUID:path:simple name): {raw!r}")
        catalogs[uuid.strip()] = "/".join(p for p in path.strip().split("/") if p)
    if catalogs and version is None:
        raise ValueError(f"{where}: no VERSION line")
    return catalogs


def read_catalogs(library_dir: str) -> Dict[str, str]:
    """The catalogs of the asset library at ``library_dir`` ({} when it has no catalog file)."""
    path = os.path.join(library_dir, CATS_FILE)
    if not os.path.isfile(path):
        return {}
    with open(path, "r", encoding="utf-8") as fh:
        return parse_catalogs(fh.read(), path)


def class_of(catalog_path: str, chosen: str) -> Optional[str]:
    """The class path of an asset in catalog ``catalog_path`` when catalog ``chosen`` is the library
    ("" for ``chosen`` itself), or None when it lies outside it. Every catalog is under "". """
    chosen = chosen.strip("/")
    if not chosen:
        return catalog_path
    if catalog_path == chosen:
        return ""
    if catalog_path.startswith(chosen + "/"):
        return catalog_path[len(chosen) + 1:]
    return None


def catalog_paths(catalogs: Dict[str, str]) -> List[str]:
    """Every catalog path, its parents included (a file may list only the leaves), sorted."""
    out = set()
    for path in catalogs.values():
        parts = path.split("/")
        out.update("/".join(parts[:i]) for i in range(1, len(parts) + 1))
    return sorted(out)
