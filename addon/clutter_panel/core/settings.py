"""Run settings: one record for the panel and the CLI, validated in one place.

:class:`Settings` holds every parameter of a run. Its defaults, and the names of the choices, are
the native core's (``clutter_native.defaults()`` and ``clutter_native.CHOICES``), read when a
Settings is first made, so importing this module needs no compiled module; only the amount (count,
volume), which the core leaves to its caller, is the add-on's own. :meth:`Settings.validate`
returns every problem at once (as messages naming the setting); :meth:`analysis_kwargs` and
:meth:`placement_kwargs` give the keywords of ``analyse_scene`` and ``place_clutter``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Dict, List, Tuple

from .. import native  # the compiled module's loader, bpy-free like this package

AMOUNT_MODES = ("count", "volume")
# Module attributes read from the core on first use (see __getattr__ below).
_CHOICE_CONSTANTS = {"VISIBILITY_USES": "visibility_use", "HEMISPHERES": "hemisphere",
                     "COLLISION_SHAPES": "collision_shape"}


@functools.lru_cache(maxsize=None)
def core_defaults() -> Dict[str, Any]:
    """The core's defaults, clutter_native.defaults(): "settings", "class", "tag", "region_override"."""
    return native.load().defaults()


def choices(name: str) -> Tuple[str, ...]:
    """The values setting ``name`` takes, in the core's order (visibility_use, hemisphere, ...)."""
    return tuple(native.load().CHOICES[name])


def __getattr__(name: str) -> Tuple[str, ...]:
    if name in _CHOICE_CONSTANTS:
        return choices(_CHOICE_CONSTANTS[name])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _core(name: str, part: int = -1):
    """A dataclass field whose default is the core's setting ``name`` (element ``part`` of a pair)."""
    def default():
        value = core_defaults()["settings"][name]
        return value if part < 0 else value[part]
    return field(default_factory=default)


@dataclass
class Settings:
    amount_mode: str = "count"  # "count" or "volume"
    count: int = 30
    volume: float = 0.01  # m\u00b3 of bounding boxes (at scene scale 1)
    seed: int = _core("seed")
    phi_degrees: float = _core("phi_degrees")
    min_area: float = _core("min_area")
    scene_scale: float = _core("scene_scale")
    visibility_rays: int = _core("visibility_rays")
    visibility_threshold: float = _core("visibility_threshold")
    visibility_use: str = _core("visibility_use")
    hemisphere: str = _core("hemisphere")
    clearance_rays: int = _core("clearance_rays")
    floor_regions: bool = _core("floor_regions")
    min_height_above_floor: float = _core("min_height_above_floor")
    population_min: int = _core("population", 0)
    population_max: int = _core("population", 1)
    generations_min: int = _core("generations", 0)
    generations_max: int = _core("generations", 1)
    collision_shape: str = _core("collision_shape")
    threads: int = _core("threads")  # 0: one per core

    # What each setting does and in which unit: the panel's tooltips and the CLI's --help both read
    # these, so a setting is explained once.
    HELP = {
        "amount_mode": "how the amount is given: count (a number of items) or volume (a total item volume)",
        "count": "how many items to place, split among the regions by their weight",
        "volume": "total volume of the items' bounding boxes to place, in m\u00b3 (cubic metres at scene scale 1)",
        "seed": "random seed: the same scene, settings and seed give the same result, bit for bit",
        "phi_degrees": "in degrees: a face belongs to a surface when it tilts less than this from level",
        "min_area": ("smallest surface kept, in m\u00b2 (at scene scale 1; the threshold is this times the "
                     "scene scale squared)"),
        "scene_scale": "scene units per metre: 1 for a scene modelled in metres, 100 for one in centimetres",
        "visibility_rays": "rays from around each surface that measure how much of it can be seen; 0 skips it",
        "visibility_threshold": ("surfaces hit by fewer than this fraction of their visibility rays are dismissed "
                                 "(0 to 1)"),
        "visibility_use": ("how visibility counts: dismiss (it only drops hidden surfaces), weight (it also "
                           "scales their share of items) or auto (weight from 64 rays on)"),
        "hemisphere": ("where the visibility rays start: on a dome around the surface (local), around its "
                       "piece of furniture, or around the whole scene"),
        "clearance_rays": "upward rays per surface that measure the free height above it (what fits under a shelf)",
        "floor_regions": "also put clutter on the room's floor (walls' and ceilings' tops never take any)",
        "min_height_above_floor": ("in m (times the scene scale): surfaces lower than this above the floor, "
                                   "such as foot bars, are dismissed; 0 keeps them"),
        "population_min": "candidate poses per generation of the genetic search for the untidiest batches",
        "population_max": "candidate poses per generation of the genetic search for the neatest batches",
        "generations_min": "generations of the genetic search for the untidiest batches",
        "generations_max": "generations of the genetic search for the neatest batches",
        "collision_shape": ("each item's shape in the physics settle: auto follows its mesh (a box where it "
                            "fills its box, a cylinder where it is round, its convex hull otherwise); box or "
                            "hull use that shape for every item"),
        "threads": ("threads for the analysis and the genetic search (0: one per core); the result does not "
                    "depend on it"),
    }
    # The panel's label of each setting: the setting's name, shortened to fit the sidebar.
    LABELS = {
        "amount_mode": "Amount",
        "count": "Count",
        "volume": "Volume (m\u00b3)",
        "seed": "Seed",
        "phi_degrees": "Phi (\u00b0)",
        "min_area": "Min Area (m\u00b2)",
        "scene_scale": "Scene Scale",
        "visibility_rays": "Visibility Rays",
        "visibility_threshold": "Visibility Threshold",
        "visibility_use": "Visibility Use",
        "hemisphere": "Hemisphere",
        "clearance_rays": "Clearance Rays",
        "floor_regions": "Floor Regions",
        "min_height_above_floor": "Min Height (m)",
        "population_min": "Population Min",
        "population_max": "Population Max",
        "generations_min": "Generations Min",
        "generations_max": "Generations Max",
        "collision_shape": "Collision Shape",
        "threads": "Threads",
    }

    # The panel's label and tooltip of each choice, by the core's name of it (CHOICES).
    CHOICE_TEXT = {
        "visibility_use": {
            "auto": ("Auto", "Weight from 64 rays on, else only dismiss"),
            "dismiss": ("Dismiss", "Visibility only dismisses hidden surfaces"),
            "weight": ("Weight", "Visibility also scales each surface's share of items"),
        },
        "hemisphere": {
            "local": ("Local", "Rays from a dome just around the surface"),
            "furniture": ("Furniture", "Rays from a dome around the surface's furniture"),
            "scene": ("Scene", "Rays from a dome around the whole scene"),
        },
        "collision_shape": {
            "auto": ("Auto", "Follows each item: a box where it fills its box, a cylinder where it is round, "
                             "its convex hull otherwise"),
            "box": ("Box", "Every item as its bounding box"),
            "hull": ("Convex Hull", "Every item as the convex hull of its mesh"),
        },
    }

    def validate(self) -> List[str]:
        """Every problem, as a message naming the setting; [] when all is well."""
        errors: List[str] = []

        def check(ok: bool, message: str) -> None:
            if not ok:
                errors.append(message)

        def finite(v: Any) -> bool:
            return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)

        visibility_uses, hemispheres, collision_shapes = (
            choices("visibility_use"), choices("hemisphere"), choices("collision_shape"))
        check(self.amount_mode in AMOUNT_MODES, f"amount_mode must be one of {AMOUNT_MODES}, not {self.amount_mode!r}")
        if self.amount_mode == "count":
            check(isinstance(self.count, int) and self.count >= 0,
                  f"count must be a whole number >= 0, not {self.count!r}")
        else:
            check(finite(self.volume) and self.volume >= 0, f"volume must be >= 0, not {self.volume!r}")
        check(isinstance(self.seed, int) and 0 <= self.seed < 2**63,
              f"seed must be a whole number >= 0, not {self.seed!r}")
        check(finite(self.phi_degrees) and 0 < self.phi_degrees < 90,
              f"phi_degrees must lie in (0, 90), not {self.phi_degrees!r}")
        check(finite(self.min_area) and self.min_area >= 0, f"min_area must be >= 0, not {self.min_area!r}")
        check(finite(self.scene_scale) and self.scene_scale > 0, f"scene_scale must be > 0, not {self.scene_scale!r}")
        check(isinstance(self.visibility_rays, int) and self.visibility_rays >= 0,
              f"visibility_rays must be a whole number >= 0, not {self.visibility_rays!r}")
        check(finite(self.visibility_threshold) and 0 <= self.visibility_threshold <= 1,
              f"visibility_threshold must lie in [0, 1], not {self.visibility_threshold!r}")
        check(self.visibility_use in visibility_uses,
              f"visibility_use must be one of {visibility_uses}, not {self.visibility_use!r}")
        check(self.hemisphere in hemispheres, f"hemisphere must be one of {hemispheres}, not {self.hemisphere!r}")
        check(isinstance(self.clearance_rays, int) and self.clearance_rays >= 0,
              f"clearance_rays must be a whole number >= 0, not {self.clearance_rays!r}")
        check(isinstance(self.floor_regions, bool), f"floor_regions must be True or False, not {self.floor_regions!r}")
        check(finite(self.min_height_above_floor) and self.min_height_above_floor >= 0,
              f"min_height_above_floor must be >= 0, not {self.min_height_above_floor!r}")
        for name in ("population", "generations"):
            lo, hi = getattr(self, name + "_min"), getattr(self, name + "_max")
            ok = isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi
            check(ok, f"{name} bounds must be whole numbers with 1 <= minimum <= maximum, not ({lo!r}, {hi!r})")
        check(self.collision_shape in collision_shapes,
              f"collision_shape must be one of {collision_shapes}, not {self.collision_shape!r}")
        check(isinstance(self.threads, int) and not isinstance(self.threads, bool) and 0 <= self.threads <= 1024,
              f"threads must be a whole number in [0, 1024], not {self.threads!r}")
        return errors

    def check(self) -> "Settings":
        errors = self.validate()
        if errors:
            raise ValueError("; ".join(errors))
        return self

    def analysis_kwargs(self) -> Dict[str, Any]:
        return {
            "phi_degrees": float(self.phi_degrees),
            "min_area": float(self.min_area),
            "scene_scale": float(self.scene_scale),
            "visibility_rays": int(self.visibility_rays),
            "visibility_threshold": float(self.visibility_threshold),
            "visibility_use": self.visibility_use,
            "hemisphere": self.hemisphere,
            "clearance_rays": int(self.clearance_rays),
            "floor_regions": bool(self.floor_regions),
            "min_height_above_floor": float(self.min_height_above_floor),
            "threads": int(self.threads),
            "seed": int(self.seed),
        }

    def placement_kwargs(self) -> Dict[str, Any]:
        kw = self.analysis_kwargs()
        if self.amount_mode == "count":
            kw["count"] = int(self.count)
        else:
            kw["volume"] = float(self.volume)
        kw["population"] = (int(self.population_min), int(self.population_max))
        kw["generations"] = (int(self.generations_min), int(self.generations_max))
        kw["collision_shape"] = self.collision_shape
        return kw

    def to_dict(self) -> Dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: Dict[str, Any]) -> "Settings":
        names = {f.name for f in fields(cls)}
        unknown = set(data) - names
        if unknown:
            raise ValueError(f"unknown settings: {sorted(unknown)}")
        return cls(**data)
