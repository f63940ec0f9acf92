"""Furniture tags and region overrides, marshalled into place_clutter's ``tags``.

A tag is ``{"composition": {class path: weight}, "attraction": F_A,
"neatness": F_N}``. The core checks and normalises compositions, with its
warnings and errors naming the tag.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from .. import native  # the compiled module's loader, bpy-free like this package

REGION_KEY_SEP = ":"


def region_key(object_name: str, first_polygon: int) -> str:
    """The stable id of a region as one string: "object:first_polygon"."""
    return f"{object_name}{REGION_KEY_SEP}{int(first_polygon)}"


def parse_region_key(key: str) -> Tuple[str, int]:
    name, sep, poly = key.rpartition(REGION_KEY_SEP)
    if not sep or not name:
        raise ValueError(f"region key {key!r} is not of the form object:first_polygon")
    try:
        return name, int(poly)
    except ValueError:
        raise ValueError(f"region key {key!r}: {poly!r} is not a polygon index") from None


def normalise_composition(
    rows: Iterable[Tuple[str, float]],
    where: str,
    library: Optional[Sequence[Mapping[str, Any]]] = None,
    warnings: Optional[List[str]] = None,
) -> Dict[str, float]:
    """{class path: weight} of a composition's rows; rows with the same path add up.

    Paths may be written with or without leading/trailing slashes; an empty path means the whole
    library. Given the library (as place_clutter takes it), the core checks the composition and
    normalises it (clutter_native.normalise_composition, naming it ``where``), its warnings
    appended to ``warnings``; without one the core does so when it places.
    """
    comp: Dict[str, float] = {}
    for path, weight in rows:
        path = str(path).strip().strip("/")
        comp[path] = comp.get(path, 0.0) + float(weight)
    if library is None or not comp:
        # Checked where it is read (a --tags file, say), so that a bad weight is never written into
        # a 0-bounded property that would clamp it; the core checks the rest against the library.
        for path, weight in comp.items():
            if not math.isfinite(weight) or weight < 0:
                raise ValueError(f"{where}: weight of {path or '(whole library)'!r} must be finite and >= 0, "
                                 f"not {weight}")
        return comp
    comp, said = native.load().normalise_composition(comp, library, where)
    if warnings is not None:
        warnings += said
    return comp


def make_tag(composition: Mapping[str, float], attraction: Optional[float] = None,
             neatness: Optional[float] = None, where: str = "tag") -> Dict[str, Any]:
    """A tag; attraction and neatness not given are the core's defaults."""
    defaults = native.load().defaults()["tag"]
    a = float(defaults["attraction"] if attraction is None else attraction)
    n = float(defaults["neatness"] if neatness is None else neatness)
    if not math.isfinite(a) or a < 0:
        raise ValueError(f"{where}: attraction F_A must be >= 0, not {attraction}")
    if not 0.0 <= n <= 1.0:
        raise ValueError(f"{where}: neatness F_N must lie in [0, 1], not {neatness}")
    return {"composition": dict(composition), "attraction": a, "neatness": n}


def make_override(
    object_name: str,
    first_polygon: int,
    enabled: Optional[bool] = None,
    composition: Optional[Mapping[str, float]] = None,
    weight_scale: Optional[float] = None,
) -> Dict[str, Any]:
    """A region override; enabled and weight_scale not given are the core's defaults."""
    defaults = native.load().defaults()["region_override"]
    out: Dict[str, Any] = {
        "object": object_name,
        "polygon": int(first_polygon),
        "enabled": bool(defaults["enabled"] if enabled is None else enabled),
        "weight_scale": float(defaults["weight_scale"] if weight_scale is None else weight_scale),
    }
    if composition:
        out["composition"] = dict(composition)
    return out


def make_tags(
    default: Optional[Mapping[str, Any]] = None,
    objects: Optional[Mapping[str, Mapping[str, Any]]] = None,
    regions: Iterable[Mapping[str, Any]] = (),
) -> Dict[str, Any]:
    return {
        "default": dict(default) if default else make_tag({}),
        "objects": {k: dict(v) for k, v in (objects or {}).items()},
        "regions": [dict(r) for r in regions],
    }


def tags_from_json(data: Mapping[str, Any], library: Optional[Sequence[Mapping[str, Any]]] = None,
                   warnings: Optional[List[str]] = None) -> Dict[str, Any]:
    """Tags from the CLI's --tags file.

    Format: {"default": TAG, "objects": {name: TAG}, "collections": {name: TAG},
    "regions": [{"object":..., "polygon":..., "enabled":..., "composition":...,
    "weight_scale":...}]}, where TAG = {"composition": {path: w}, "attraction":
    F_A, "neatness": F_N}. "collections" are expanded by the caller (it needs
    the scene), and returned under "collections".
    """
    if not isinstance(data, Mapping):
        raise ValueError("tags file: must hold a JSON object")
    unknown = set(data) - {"default", "objects", "collections", "regions"}
    if unknown:
        raise ValueError(f"tags file: unknown keys {sorted(unknown)}")

    def tag(raw: Any, where: str) -> Dict[str, Any]:
        if not isinstance(raw, Mapping):
            raise ValueError(f"{where}: must be an object")
        bad = set(raw) - {"composition", "attraction", "neatness"}
        if bad:
            raise ValueError(f"{where}: unknown keys {sorted(bad)}")
        comp = raw.get("composition", {})
        if not isinstance(comp, Mapping):
            raise ValueError(f"{where}: composition must map class path -> weight")
        comp = normalise_composition(comp.items(), where, library, warnings)
        return make_tag(comp, raw.get("attraction"), raw.get("neatness"), where)

    out: Dict[str, Any] = {
        "default": tag(data.get("default", {}), "tags file: default"),
        "objects": {k: tag(v, f"tags file: objects.{k}") for k, v in data.get("objects", {}).items()},
        "collections": {k: tag(v, f"tags file: collections.{k}") for k, v in data.get("collections", {}).items()},
        "regions": [],
    }
    for i, r in enumerate(data.get("regions", [])):
        where = f"tags file: regions[{i}]"
        if not isinstance(r, Mapping) or "object" not in r or "polygon" not in r:
            raise ValueError(f"{where}: needs object and polygon")
        comp = r.get("composition")
        if comp is not None:
            comp = normalise_composition(comp.items(), where, library, warnings)
        out["regions"].append(
            make_override(r["object"], r["polygon"], r.get("enabled"), comp, r.get("weight_scale"))
        )
    return out
