"""How many items the kept regions hold side by side: the estimate shown after Find Regions and
checked before a run (no bpy).

Each item lies on its largest side (as the core's fit test assumes), scaled as the core scales it
(scene_scale / notional_scale); the estimate is the kept regions' area over the mean of those
footprints. Piles hold more, gaps fewer: it is a guide, not a promise.
"""

from __future__ import annotations

from typing import Iterable, List, Optional

from .library import ClassNode


def footprint(size: Iterable[float], scale: float = 1.0) -> float:
    """Area an item of this bounding-box size covers lying on its largest side."""
    _thin, mid, big = sorted(float(s) for s in size)
    return mid * big * scale * scale


def item_footprints(root: ClassNode, scene_scale: float = 1.0) -> List[float]:
    """The footprint of every item of a library tree, notional_scale inherited from its classes."""
    out: List[float] = []

    def walk(node: ClassNode, notional: float) -> None:
        notional = float(node.params.get("notional_scale", notional))
        for child in node.classes:
            walk(child, notional)
        for item in node.items:
            own = float(item.params.get("notional_scale", notional))
            out.append(footprint(item.size, scene_scale / own))

    walk(root, 1.0)
    return out


def estimate(region_areas: Iterable[float], footprints: Iterable[float]) -> Optional[int]:
    """Items that fit side by side on regions of these areas, or None without items."""
    footprints = [f for f in footprints if f > 0]
    if not footprints:
        return None
    mean = sum(footprints) / len(footprints)
    return int(sum(float(a) for a in region_areas) / mean)


LIBRARY_CHANGED = "; the library changed: Find Regions again for its capacity"


def summary(kept: int, dismissed: int, area: float, capacity: Optional[int]) -> str:
    """One line for the panel: regions, their area in m², and the capacity when a library is set."""
    text = f"{kept} regions ({dismissed} dismissed), {area:.2f} m\u00b2"
    if capacity is not None:
        text += f": about {capacity} items fit side by side"
    return text


def shortfall(asked: int, capacity: Optional[int]) -> Optional[str]:
    """A warning when a run asks for more items than the regions hold side by side, else None."""
    if capacity is None or asked <= capacity:
        return None
    return (f"{asked} items asked for, but the regions hold about {capacity} side by side: "
            "the rest can only go on piles, or are not placed")
