"""Per-class variation: the ``scale_range`` and ``yaw_range`` class parameters.

Each placed copy of an item in a class with a scale range is scaled by a factor drawn uniformly
in it (from the run's seed); the placement searches yaw, degrees about world up, only within a
yaw range. Both are inherited like the other class parameters; unset, items keep their size and
may turn any way. The core checks the same rules; checking here names the collection or
clutter.json at fault before anything runs.
"""

from __future__ import annotations

import math
from typing import Any, Tuple

RANGE_KEYS = ("scale_range", "yaw_range")
# What the panel's Add button starts a range at.
DEFAULTS = {"scale_range": (0.8, 1.2), "yaw_range": (-15.0, 15.0)}
LABELS = {"scale_range": "Scale", "yaw_range": "Yaw (°)"}
HELP = {
    "scale_range": "Each placed copy is scaled by a factor drawn in [low, high] (both > 0; 1 is the model's size)",
    "yaw_range": "Placement turns items about the vertical only within [low, high] degrees of world +X "
                 "(at most 360 wide)",
}


def parse_range(value: Any, where: str, key: str) -> Tuple[float, float]:
    """(low, high) of a range parameter; ValueError naming ``where`` and ``key`` when it is bad."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"{where}: {key} must be [low, high], not {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
            raise ValueError(f"{where}: {key} must be two finite numbers, not {list(value)!r}")
        out.append(float(v))
    lo, hi = out
    if lo > hi:
        raise ValueError(f"{where}: {key} is [{lo:g}, {hi:g}]; its low end must not exceed its high end")
    if key == "scale_range" and lo <= 0:
        raise ValueError(f"{where}: {key} is [{lo:g}, {hi:g}]; both ends must be > 0")
    if key == "yaw_range" and hi - lo > 360:
        raise ValueError(f"{where}: {key} is [{lo:g}, {hi:g}]; it may span at most 360 degrees")
    return lo, hi
