"""Region colours for the preview (paper figure 4: green is attractive, red is not)."""

from __future__ import annotations

from typing import Tuple

DISMISSED = (0.35, 0.35, 0.38, 1.0)  # grey: dismissed (dropped or switched off)
BUCKETS = 11  # material buckets for the solid viewport, weight 0, 0.1, ..., 1


def weight_color(weight: float, max_weight: float = 1.0) -> Tuple[float, float, float, float]:
    """Linear RGBA from red (weight 0) through yellow to green (the largest weight)."""
    t = 0.0 if max_weight <= 0 else min(max(weight / max_weight, 0.0), 1.0)
    if t < 0.5:
        r, g = 1.0, 2.0 * t
    else:
        r, g = 2.0 * (1.0 - t), 1.0
    return (r, g, 0.05, 1.0)


def bucket(weight: float, max_weight: float = 1.0) -> int:
    t = 0.0 if max_weight <= 0 else min(max(weight / max_weight, 0.0), 1.0)
    return int(round(t * (BUCKETS - 1)))


def bucket_color(index: int) -> Tuple[float, float, float, float]:
    return weight_color(index / (BUCKETS - 1), 1.0)
