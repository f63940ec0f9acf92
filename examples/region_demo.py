"""Find, weigh and filter the clutter regions of a small procedural room, and print them.

    /usr/bin/python3 examples/region_demo.py [--rays N] [--hemisphere NAME] [--seed S]

The room has a desk, an open bookcase with three shelves, and a closed cabinet whose inner shelf
must be dismissed as hidden. --hemisphere takes the module's choices (clutter_native.CHOICES), its
default is the module's. Run scripts/build.sh first: it builds the module into addon/clutter_panel/.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "addon"))
from clutter_panel.native import load  # noqa: E402

# Corner ids of a box: bit 0 is x, bit 1 y, bit 2 z. Quads wind counter-clockwise from outside.
BOX_FACES = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (1, 3, 7, 5), (3, 2, 6, 7), (2, 0, 4, 6)]


class MeshBuilder:
    """Accumulates axis-aligned boxes into one object's polygon arrays."""

    def __init__(self, name):
        self.name, self.vertices, self.faces = name, [], []

    def box(self, lo, hi):
        base = len(self.vertices)
        for i in range(8):
            self.vertices.append([hi[k] if i >> k & 1 else lo[k] for k in range(3)])
        self.faces += [[base + c for c in face] for face in BOX_FACES]
        return self

    def as_object(self):
        sizes = np.array([len(f) for f in self.faces], dtype=np.int64)
        return {
            "name": self.name,
            "vertices": np.array(self.vertices, dtype=np.float64),
            "loop_start": np.concatenate([[0], np.cumsum(sizes)[:-1]]),
            "loop_total": sizes,
            "loops": np.array([v for f in self.faces for v in f], dtype=np.int64),
        }


def room():
    desk = MeshBuilder("desk").box((0, 0, 0.70), (1.4, 0.7, 0.74))
    for x in (0.0, 1.35):
        for y in (0.0, 0.65):
            desk.box((x, y, 0), (x + 0.05, y + 0.05, 0.70))
    bookcase = MeshBuilder("bookcase")
    bookcase.box((2.0, 0.0, 0), (2.02, 0.3, 1.5)).box((2.88, 0.0, 0), (2.9, 0.3, 1.5))
    bookcase.box((2.0, 0.28, 0), (2.9, 0.3, 1.5))  # back panel
    for z in (0.0, 0.5, 1.0, 1.48):
        bookcase.box((2.02, 0.0, z), (2.88, 0.28, z + 0.02))
    cabinet = MeshBuilder("cabinet").box((3.5, 0, 0), (4.3, 0.5, 0.9))
    shelf = MeshBuilder("cabinet_shelf").box((3.52, 0.02, 0.44), (4.28, 0.48, 0.46))
    floor = MeshBuilder("floor").box((-1, -1, -0.02), (5, 3, 0))
    return [o.as_object() for o in (desk, bookcase, cabinet, shelf, floor)]


def main():
    try:
        native = load()
    except ImportError as exc:
        sys.exit(str(exc))
    hemisphere = native.defaults()["settings"]["hemisphere"]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rays", type=int, default=100, help="visibility rays per region (default 100)")
    parser.add_argument("--hemisphere", default=hemisphere, choices=native.CHOICES["hemisphere"],
                        help=f"the hemisphere of each region's visibility rays (default {hemisphere})")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    objects = room()  # the floor is a room shell: its region is dismissed
    analysis = native.analyse_scene(objects, visibility_rays=args.rays, hemisphere=args.hemisphere, seed=args.seed)
    counts = native.allocate_counts([r.weight for r in analysis.regions], 30) if analysis.regions else []

    print(f"{'object':<14} {'polygon':>7} {'z':>6} {'area m2':>8} "
          f"{'visible':>7} {'clear m':>7} {'weight':>6} {'items':>5}")
    for region, n in zip(analysis.regions, counts):
        print(
            f"{region.object_name:<14} {region.first_polygon:>7} {region.centroid[2]:>6.2f} {region.area:>8.3f} "
            f"{region.visibility:>7.2f} {region.clearance:>7.2f} {region.weight:>6.2f} {n:>5}"
        )
    print(f"\n{len(analysis.dropped)} regions dropped:")
    for region in analysis.dropped:
        print(f"  {region.object_name}:{region.first_polygon} at z={region.centroid[2]:.2f}: {region.drop_reason}")
    for warning in analysis.warnings:
        print("warning:", warning)


if __name__ == "__main__":
    main()
