"""Type stubs for clutter_native, the pybind11 module over the Clutter core.

Every call validates its input and raises ValueError naming the object and
field at fault; long calls release the GIL. The defaults written here are the
core's, as defaults() gives them: tests/python/test_defaults.py checks that
they agree, and every name of PATTERN_NAMES and CHOICES.
"""

from typing import Dict, Mapping, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

PATTERN_NAMES: Tuple[str, ...]
"""The eight patterns in the paper's order: containment, positional, default_orientation,
orientation_conformity, boundary_alignment, disruption, attractor, facing. The keys of a library
node's patterns and of a placed item's terms."""

CHOICES: Dict[str, Tuple[str, ...]]
"""The values each choice takes: visibility_use ("auto", "dismiss", "weight"), hemisphere
("local", "furniture", "scene"), collision_shape ("auto", "box", "hull") and a library node's
facing_axis ("+x", "-x", "+y", "-y", "+z", "-z")."""

def defaults() -> Dict[str, Dict[str, object]]:
    """The core's defaults, a fresh dict each call:
      "settings"         every keyword of analyse_scene and place_clutter that has a default
                         (population and generations as (minimum, maximum) tuples)
      "class"            a library node's parameters where neither it nor a parent sets them:
                         edge_weight (None: the subtree's item count), neatness, batch_likelihood,
                         notional_scale, facing_axis (None), carries (None: the mesh says) and
                         patterns ({name: coefficient}, in PATTERN_NAMES order)
      "tag"              a tag's attraction (F_A) and neatness (F_N)
      "region_override"  an override's enabled and weight_scale
    """

def settings_schema() -> Tuple[Dict[str, object], ...]:
    """The settings of analyse_scene and place_clutter, one dict each in the core's order (the
    keys of defaults()["settings"]), the one owner of their names, types, defaults and bounds:
      name, type       "real", "whole", "flag", "choice" or "range" (a (minimum, maximum) pair)
      default          as defaults() gives it
      min, max         the bounds (None: unbounded or none apply); min_open and max_open when
                       the bound itself is excluded
      unit             "length", "area", "degrees", "count" or None
      choices          a choice's values, each {"name", "label", "help"}; else None
      label, help      the panel's label, and the tooltip and --help text
      section          where the add-on offers it: "run", "surfaces", "placement"; None: nowhere
      scope            "analysis" (both calls take it) or "placement" (place_clutter alone)
    """

def check_settings(settings: Mapping[str, object]) -> list[str]:
    """Every problem of these settings keywords, as messages naming the setting (unknown names,
    wrong types, values out of bounds); [] when place_clutter takes them all."""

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
    """The most free height above the region (inf where a ray meets nothing); NaN when not measured.

    place_clutter measures it again per cell of the region's map."""
    weight: float
    drop_reason: Optional[str]

class SceneAnalysis:
    regions: list[Region]
    """Regions kept, ordered by object then first polygon."""
    dropped: list[Region]
    """Regions dismissed, each with its drop_reason."""
    warnings: list[str]
    shells: list[str]
    """Objects recognised as room shells: they occlude clearance rays only."""
    floor_level: float
    """Height of the room shells' floor, else of the scene's lowest point."""
    capacity: Optional[int]
    """With a library (analyse_scene): the most of its items the kept regions hold side by side,
    the count place_clutter caps a run with no fixed clutter at. None without one."""
    seed: int
    def sample_points(
        self, region: int, count: int, seed: int = 0
    ) -> npt.NDArray[np.float64]:
        """Uniform random points (count, 3) on kept region number `region`."""

def analyse_scene(
    objects: Sequence[Mapping[str, object]],
    *,
    tags: Optional[Mapping[str, object]] = None,
    library: Optional[Sequence[Mapping[str, object]]] = None,
    phi_degrees: float = 10.0,
    min_area: float = 0.01,
    scene_scale: float = 1.0,
    visibility_rays: int = 16,
    visibility_threshold: float = 0.1,
    visibility_use: str = "auto",
    hemisphere: str = "furniture",
    clearance_rays: int = 16,
    floor_regions: bool = False,
    min_height_above_floor: float = 0.1,
    weld_tolerance: float = 1e-6,
    threads: int = 0,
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
      triangles   optional (T, 3) integer vertex indices; else triangulated. What
                  the rays and the physics see: triangles that leave part of
                  the polygons open get a warning
      attraction  optional real number >= 0: 1 (the default) for furniture, 0 for
                  an obstacle, which blocks rays but has no regions; a tag's F_A
                  multiplies it

    tags: as for place_clutter. Each region's weight is multiplied by its
    object's tag F_A (regions it makes 0 drop, and the rest are weighed
    again), then region overrides turn regions off or scale them, exactly as
    place_clutter does: these are the weights it allocates by.
    library: as for place_clutter; with it the regions no item of their
    composition fits on (lying on its largest side, under the clearance) are
    dropped, as place_clutter drops them. Without it compositions are not read.

    visibility_use: "dismiss" (only drop below threshold), "weight" (also
    scale weight) or "auto" (weight when visibility_rays >= 64).
    hemisphere: the visibility hemisphere is the smallest about the region's
    centroid that encloses the region ("local"), its furniture ("furniture":
    its object joined with any object of comparable size whose bounds contain
    the region, such as a carcass around separate drawers) or the scene.
    min_area is notional and is multiplied by scene_scale squared.
    Room shells (a room object holding most others, a floor or ground plane
    under them, a ceiling over them, thin wall slabs from floor to top) are
    left out of visibility and of every region's furniture, and carry no
    regions, except the floor when floor_regions is True. Surfaces lower than
    min_height_above_floor * scene_scale above the floor, on furniture that
    rises higher (foot bars, stretchers), are dropped.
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

def normalise_composition(
    composition: Mapping[str, float],
    library: Sequence[Mapping[str, object]],
    name: str = "tag",
) -> Tuple[Dict[str, float], list[str]]:
    """A tag's composition checked against the library and normalised as place_clutter does:
    (composition, warnings). Raises ValueError, naming the tag `name`, for a negative weight, an
    unknown class path or a composition that can draw nothing."""

def derive_seed(seed: int, key: int) -> int:
    """An independent seed, in the range the seed setting takes (settings_schema()), from a seed
    and a key, both in [0, 2**64): the core's derivation of its own streams (splitmix64 mixing)."""

def hemisphere_spiral(count: int) -> npt.NDArray[np.float64]:
    """(count, 3) unit points on the upper (+Z) hemisphere along a spiral."""

# place_clutter returns plain records (types.SimpleNamespace) with the attributes below.

class PlacedItem:
    item_path: str
    """Library path of the item, e.g. "stationery/books/novel"."""
    matrix: npt.NDArray[np.float64]
    """(4, 4) world transform of the item's origin (row-major, Blender's convention)."""
    position: npt.NDArray[np.float64]
    """World position of the item's bounding-box centre."""
    rotation: npt.NDArray[np.float64]
    """Unit quaternion (w, x, y, z)."""
    region: Tuple[str, int]
    batch: int
    fitness: float
    terms: dict[str, float]
    """Each pattern's score in [0, 1], by PATTERN_NAMES in that order."""
    settle_steps: int
    scale: float
    """World size over library size: scene_scale / notional_scale, times the class's
    scale_range draw."""

class RejectedItem:
    item_path: str
    region: Tuple[str, int]
    reason: str

class FullRegion:
    object: str
    polygon: int
    """The region, as PlacedItem.region names it."""
    item: int
    """Index, in placement order (top-up after the drawn items), of the item at which it was
    declared full."""
    placed: int
    """Items placed in all by then."""
    why: str

class PlacementResult:
    placed: list[PlacedItem]
    rejected: list[RejectedItem]
    full_regions: list[FullRegion]
    """Regions declared full during placement, in that order."""
    warnings: list[str]
    unsettled: list[int]
    """Indices into placed of items that still moved in the final settle."""
    timings: dict[str, float]
    """Seconds per phase."""
    counters: dict[str, int]
    """What placement cost: candidates_evaluated (GA genomes scored), candidates_settled,
    poses_predicted, searches (GA searches: one per region an item tried and per other pick it
    retried there), searches_failed (of them, those that found no pose), settles (ODE settles,
    nudges included), settle_steps (solver steps over all
    settles), body_steps (awake dynamic bodies times steps), woken (placed items that joined a settle as
    bodies), context (as static geometry), unrested (settles that never came to rest) and contacts
    (contact joints over all steps)."""
    seed: int
    analysis: SceneAnalysis

def item_shapes(library: Sequence[Mapping[str, object]]) -> Dict[str, Dict[str, object]]:
    """What each item's mesh says, as place_clutter measures it: {item path: {"collider": "box" |
    "cylinder" | "hull", "axis": int, "radius": float, "may_lie": bool, "mass_centre": (3,)
    about the box centre, "hull_fill": float, "top_cover": 6 floats, "carries": 6 bools}}, per
    die face up (+z, -z, +x, -x, +y, -y). library: as for place_clutter."""
    ...


def place_clutter(
    objects: Sequence[Mapping[str, object]],
    library: Sequence[Mapping[str, object]],
    tags: Optional[Mapping[str, object]] = None,
    *,
    count: Optional[int] = None,
    volume: Optional[float] = None,
    seed: int = 0,
    population: Tuple[int, int] = (8, 35),
    generations: Tuple[int, int] = (8, 30),
    collision_shape: str = "auto",
    attractors: Sequence[Mapping[str, object]] = (),
    context: Optional[Context] = None,
    fixed: Sequence[Mapping[str, object]] = (),
    **analysis_settings: object,
) -> PlacementResult:
    """Place clutter on the scene's regions (steps 1 to 7 of the data flow).

    objects: as for analyse_scene.
    library: one mapping per node, parents before children:
      path        "class/sub/item" (str); its last part is the node's name
      item        bool; items also need size (3,), centre_offset (3,), and
                  optionally hull (n, 3) points and mesh_vertices (n, 3) with
                  mesh_triangles (m, 3), all in the item's local frame; the
                  mesh tells which sides are flat faces that can carry
      carries     optional bool: whether items may rest on it; None or absent:
                  a side up carries where a flat face covers half its footprint
      edge_weight, neatness, batch_likelihood, notional_scale: optional floats
      facing_axis optional "+x" | "-x" | "+y" | "-y" | "+z" | "-z"
      patterns    optional mapping of pattern name (PATTERN_NAMES) -> coefficient
      scale_range optional (low, high), both > 0: each placement of an item
                  is scaled by a factor drawn uniformly in it (from the seed)
      yaw_range   optional (low, high) degrees about world up, at most 360
                  wide, any turn of them ((720, 740) is (0, 20)): the search
                  turns items only within it, and an item a settle turns out
                  of it is not placed
    tags: {"default": TAG, "objects": {name: TAG}, "regions": [OVERRIDE]}
      TAG         {"composition": {class path: weight}, "attraction": float,
                   "neatness": float}
      OVERRIDE    {"object": str, "polygon": int, "enabled": bool,
                   "composition": {...}, "weight_scale": float}
    Exactly one of count (a whole number in [0, 1000000]) and volume; beyond what the regions
    can hold either is capped, with a warning. seed is a whole number in [0, 2**31) and context a
    Context or None; any other value raises ValueError naming it. A tag or region override
    that matches no object or region gets a warning. population and generations are the
    (minimum, maximum) budget, interpolated by each batch's neatness.
    collision_shape: "auto" (default: each item's own shape, a box where its hull fills 95%
    of its box, ODE's cylinder where it is round, its hull otherwise), "box" or "hull"; items
    without hull points always use their box. An item rests at its volume centre, never on an
    item that carries nothing, and never with its base mostly over air on other clutter.
    attractors: [{"centre": (3,), "radius": float, "falloff": float}].
    fixed: [{"item_path": str, "matrix": (4, 4)}]: clutter already in the scene (a library item
      at a matrix as placed[i].matrix gives it: a rotation times a uniform scale, then the
      origin), in the physics world as placed clutter before anything is placed, and never in
      the result. Items rest on them and do not cut into them; regions and clearance are
      measured without them. Each must lie within 1 km (notional) of the scene's objects.
    analysis_settings: any keyword of analyse_scene; threads also sets the threads that
      predict the GA's candidates (settles stay on one: ODE's solver draws from a process-wide
      generator). Results do not depend on it.
    Raises ValueError for bad input and Cancelled when cancelled; a cancelled
    call returns nothing.
    """
