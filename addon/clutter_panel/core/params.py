"""Class parameters of the clutter library: parsing and validation (the core inherits them).

A class (or item) may set any of these; the native core inherits unset ones
from the parent class (``edge_weight`` excepted: it belongs to the edge from
the parent). The same keys are read from a collection's custom properties and
from a folder's ``clutter.json``.

``clutter.json`` format (every key optional)::

    {
      "edge_weight": 2.0, "neatness": 0.8, "batch_likelihood": 0.6,
      "notional_scale": 1.0, "facing_axis": "-y",
      "patterns": {"containment": 2.0, "boundary_alignment": 1.0},
      "items": {"novel": {"edge_weight": 3.0}}
    }

``items`` maps an item's name (its file name without extension) to that
item's own parameters.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Dict, List, Mapping

from .. import native  # the compiled module's loader, bpy-free like this package
from . import variation

FLOAT_KEYS = ("edge_weight", "neatness", "batch_likelihood", "notional_scale")
PARAM_KEYS = FLOAT_KEYS + ("facing_axis", "carries", "patterns")
PARAM_KEYS += variation.RANGE_KEYS
CLUTTER_JSON = "clutter.json"


def pattern_names() -> tuple:
    """The eight patterns' names, in the paper's order: the core's (clutter_native.PATTERN_NAMES)."""
    return tuple(native.load().PATTERN_NAMES)


def facing_axes() -> tuple:
    """The values of facing_axis: the core's (clutter_native.CHOICES)."""
    return tuple(native.load().CHOICES["facing_axis"])


def _real(value: Any, where: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{where}: {key} must be a number, not {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{where}: {key} must be finite, not {value!r}")
    return value


def parse_params(raw: Mapping[str, Any], where: str, *, strict: bool = True) -> Dict[str, Any]:
    """Validate class parameters; return a clean dict with only the keys that were set.

    ``where`` names the source (collection or file) in error messages. With
    ``strict`` an unknown key is an error (for clutter.json); custom
    properties pass ``strict=False``, since collections carry other properties.
    """
    out: Dict[str, Any] = {}
    for key, value in raw.items():
        if key in FLOAT_KEYS:
            v = _real(value, where, key)
            if key == "edge_weight" and v < 0:
                raise ValueError(f"{where}: edge_weight must be >= 0, not {v}")
            if key in ("neatness", "batch_likelihood") and not 0.0 <= v <= 1.0:
                raise ValueError(f"{where}: {key} must lie in [0, 1], not {v}")
            if key == "notional_scale" and v <= 0:
                raise ValueError(f"{where}: notional_scale must be > 0, not {v}")
            out[key] = v
        elif key in variation.RANGE_KEYS:
            out[key] = variation.parse_range(value, where, key)
        elif key == "facing_axis":
            if value in (None, ""):
                continue
            axis = str(value).lower()
            if axis not in facing_axes():
                raise ValueError(f"{where}: facing_axis must be one of {', '.join(facing_axes())}, not {value!r}")
            out[key] = axis
        elif key == "carries":
            # True, False, or "auto"/None: inferred from the mesh. Blender's custom properties
            # store booleans as 0 and 1.
            text = str(value).strip().lower()
            if value is None or text in ("", "auto"):
                continue
            if value is True or text in ("true", "1", "yes"):
                out[key] = True
            elif value is False or text in ("false", "0", "no"):
                out[key] = False
            else:
                raise ValueError(f"{where}: carries must be true, false or auto, not {value!r}")
        elif key == "patterns":
            if not hasattr(value, "items"):
                raise ValueError(f"{where}: patterns must be a mapping of pattern name to coefficient")
            patterns = {}
            for name, coef in value.items():
                if name not in pattern_names():
                    raise ValueError(
                        f"{where}: unknown pattern {name!r}; known: {', '.join(pattern_names())}"
                    )
                c = _real(coef, where, f"patterns.{name}")
                if c < 0:
                    raise ValueError(f"{where}: patterns.{name} must be >= 0, not {c}")
                patterns[name] = c
            if patterns:
                out["patterns"] = patterns
        elif key.startswith("pattern_") and key[len("pattern_"):] in pattern_names():
            # Flat form, handy for collection custom properties: pattern_containment = 2.0
            c = _real(value, where, key)
            if c < 0:
                raise ValueError(f"{where}: {key} must be >= 0, not {c}")
            out.setdefault("patterns", {})[key[len("pattern_"):]] = c
        elif strict and key != "items":
            raise ValueError(f"{where}: unknown parameter {key!r}; known: {', '.join(PARAM_KEYS)}")
    return out


def read_clutter_json(folder: str) -> Dict[str, Any]:
    """Parameters of the class in ``folder`` from its clutter.json ({} if absent).

    Returns the parsed dict with ``items`` (name -> item params) kept apart
    under the key ``"items"``. Raises ValueError naming the file on bad JSON.
    """
    path = os.path.join(folder, CLUTTER_JSON)
    if not os.path.isfile(path):
        return {}
    try:
        with open(path, "r", encoding="utf-8") as fh:
            data = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: must hold a JSON object, not {type(data).__name__}")
    out = parse_params(data, path)
    items = data.get("items", {})
    if not isinstance(items, dict):
        raise ValueError(f"{path}: items must be an object of item name -> parameters")
    out_items = {}
    for name, raw in items.items():
        if not isinstance(raw, dict):
            raise ValueError(f"{path}: items.{name} must be an object")
        out_items[name] = parse_params(raw, f"{path} items.{name}")
    if out_items:
        out["items"] = out_items
    return out


def to_native(params: Mapping[str, Any]) -> Dict[str, Any]:
    """The keys of ``params`` that place_clutter's library nodes take."""
    out: Dict[str, Any] = {}
    for key in FLOAT_KEYS:
        if key in params:
            out[key] = float(params[key])
    if params.get("facing_axis"):
        out["facing_axis"] = params["facing_axis"]
    if params.get("carries") is not None:
        out["carries"] = bool(params["carries"])
    if params.get("patterns"):
        out["patterns"] = {k: float(v) for k, v in params["patterns"].items()}
    out.update({k: [float(v) for v in params[k]] for k in variation.RANGE_KEYS if k in params})
    return out


def param_names() -> List[str]:
    return list(FLOAT_KEYS) + ["facing_axis", "carries"] + [f"pattern_{p}" for p in pattern_names()]
