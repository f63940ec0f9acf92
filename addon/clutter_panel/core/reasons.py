"""Drop reasons as the panel shows them (no bpy): the core's numbers, printed to nine digits in scene
units ("area 0.00591108461 is below the minimum area 0.00999999978"), in cm² or m², cm or m, and
percent ("area 59 cm² is below the minimum 100 cm²"). A reason without numbers is left as it is.
"""

from __future__ import annotations

import re

_NUMBER = r"([-+0-9.eE]+|nan|inf)"
_AREA = re.compile(rf"area {_NUMBER} is below the minimum area {_NUMBER}")
_HEIGHT = re.compile(rf"height {_NUMBER} above the floor is below min_height_above_floor {_NUMBER}")
_VISIBILITY = re.compile(rf"visibility {_NUMBER} is below the threshold {_NUMBER}")


def area_text(m2: float) -> str:
    """An area in cm² below a square metre, else in m²."""
    if abs(m2) < 1.0:
        cm2 = m2 * 1e4
        return f"{cm2:.0f} cm\u00b2" if abs(cm2) >= 10 else f"{cm2:.1f} cm\u00b2"
    return f"{m2:.2f} m\u00b2"


def length_text(m: float) -> str:
    """A length in cm below a metre, else in m."""
    return f"{m * 100:.0f} cm" if abs(m) < 1.0 else f"{m:.2f} m"


def readable(reason: str, scene_scale: float = 1.0) -> str:
    """``reason`` with its numbers in units; ``scene_scale`` is scene units per metre."""
    m = _AREA.fullmatch(reason)
    if m:
        a, b = (float(x) / scene_scale ** 2 for x in m.groups())
        return f"area {area_text(a)} is below the minimum {area_text(b)}"
    m = _HEIGHT.fullmatch(reason)
    if m:
        h, least = (float(x) / scene_scale for x in m.groups())
        return f"height {length_text(h)} above the floor is below the minimum {length_text(least)}"
    m = _VISIBILITY.fullmatch(reason)
    if m:
        seen, least = (float(x) for x in m.groups())
        return f"visibility {seen:.0%} is below the threshold {least:.0%}"
    return reason
