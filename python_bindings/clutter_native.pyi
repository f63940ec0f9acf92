"""Type stubs for clutter_native, the pybind11 module over the Clutter core.

Every call validates its input and raises ValueError naming the object and
field at fault; long calls release the GIL.
"""

from typing import Mapping, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class Cancelled(Exception):
    """Raised when a long call is cancelled through its Context."""

class Context:
    """Progress and cancel flag shared with a running call (any thread)."""

    def __init__(self) -> None: ...
    def cancel(self) -> None: ...
    @property
    def cancelled(self) -> bool: ...
    @property
    def progress(self) -> float:
        """Fraction done in [0, 1]."""

class Region:
    """A connected set of upward-facing polygons of one object."""

    object_index: int
    object_name: str
    first_polygon: int
    @property
    def id(self) -> Tuple[str, int]:
        """Stable id: (object name, lowest polygon index)."""
    polygons: npt.NDArray[np.int64]
    area: float
    normal: npt.NDArray[np.float64]
    centroid: npt.NDArray[np.float64]
    plane_offset: float
    bounds_min: npt.NDArray[np.float64]
    bounds_max: npt.NDArray[np.float64]
    boundary_loops: list[npt.NDArray[np.float64]]
    visibility: float
    """Fraction of rays that arrived; NaN when dropped for area before any ray."""
    clearance: float
    """Free height above the region (inf when open); NaN when not measured."""
    weight: float
    drop_reason: Optional[str]

class SceneAnalysis:
    regions: list[Region]
    """Regions kept, ordered by object then first polygon."""
    dropped: list[Region]
    """Regions dismissed, each with its drop_reason."""
    warnings: list[str]
    seed: int
    def sample_points(
        self, region: int, count: int, seed: int = 0
    ) -> npt.NDArray[np.float64]:
        """Uniform random points (count, 3) on kept region number `region`."""

def analyse_scene(
    objects: Sequence[Mapping[str, object]],
    *,
    phi_degrees: float = 10.0,
    min_area: float = 0.01,
    scene_scale: float = 1.0,
    visibility_rays: int = 16,
    visibility_threshold: float = 0.1,
    visibility_use: str = "auto",
    hemisphere: str = "furniture",
    clearance_rays: int = 16,
    weld_tolerance: float = 1e-6,
    seed: int = 0,
    context: Optional[Context] = None,
) -> SceneAnalysis:
    """Find, weigh and filter the regions of a whole scene.

    Each object is a mapping with keys:
      name        str
      vertices    (N, 3) float32/float64, world space
      loop_start  (P,) integer, first loop of each polygon
      loop_total  (P,) integer, corner count of each polygon (>= 3)
      loops       (L,) integer, vertex index of each loop
      triangles   optional (T, 3) integer vertex indices; else triangulated
      attraction  optional real number >= 0, the furniture's F_A (default 1)

    visibility_use: "dismiss" (only drop below threshold), "weight" (also
    scale weight) or "auto" (weight when visibility_rays >= 64).
    hemisphere: the visibility hemisphere is the smallest about the region's
    centroid that encloses the region ("local"), its furniture ("furniture":
    its object joined with any object of comparable size whose bounds contain
    the region, such as a carcass around separate drawers) or the scene.
    min_area is notional and is multiplied by scene_scale squared.
    weld_tolerance is relative to each object's bounding-box diagonal.
    """

def allocate_counts(
    weights: npt.ArrayLike, total: int
) -> npt.NDArray[np.int64]:
    """Split an item count in proportion to weights (largest remainder).

    The shares sum exactly to total, which must lie in [0, 2**53]."""

def allocate_volume(
    weights: npt.ArrayLike, total: float
) -> npt.NDArray[np.float64]:
    """Split a volume in proportion to weights; sums to total."""

def hemisphere_spiral(count: int) -> npt.NDArray[np.float64]:
    """(count, 3) unit points on the upper (+Z) hemisphere along a spiral."""
