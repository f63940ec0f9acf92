"""The panel's words on how many items the kept regions hold: the core's capacity, shown after
Find Regions and checked before a run (no bpy).

The number is the analysis's ``capacity`` (clutter_native.analyse_scene with a library): what
each kept region's map holds side by side of the items it may be drawn, the count place_clutter
caps a run at.
"""

from __future__ import annotations

from typing import Optional

LIBRARY_CHANGED = "; the library changed: Find Regions again for its capacity"


def summary(kept: int, dismissed: int, area: float, capacity: Optional[int]) -> str:
    """One line for the panel: regions, their area in m², and the capacity when a library is set."""
    text = f"{kept} regions ({dismissed} dismissed), {area:.2f} m\u00b2"
    if capacity is not None:
        text += f": at most {capacity} items fit side by side"
    return text


def shortfall(asked: int, capacity: Optional[int]) -> Optional[str]:
    """A warning when a run asks for more items than the regions hold, else None."""
    if capacity is None or asked <= capacity:
        return None
    return (f"{asked} items asked for, but the regions hold at most {capacity} side by side: "
            f"{capacity} are placed at most")
