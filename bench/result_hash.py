"""Hashes of what the module gives, to show that a refactor changes no result bit for bit.

Run it on two builds and compare the lines: every case prints one hash, and the last line hashes
them all. Cases: placements over seeds x collision shapes x tags x scene scales (with F_A, F_N, an
override, facing, carries, a yaw range, a fixed item and an attractor), an analysis, sample
points, item shapes, defaults() and the Python settings' keywords.

    /usr/bin/python3 bench/result_hash.py            # the build in addon/clutter_panel
    /usr/bin/python3 bench/result_hash.py -v         # also each case's placed count
"""

from __future__ import annotations

import argparse
import hashlib
import os
import sys

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
for path in (os.path.join(REPO, "addon", "clutter_panel"), os.path.join(REPO, "addon"),
             os.path.join(REPO, "tests", "python")):
    sys.path.insert(0, path)

import clutter_native as cn  # noqa: E402  (needs the path above)
from clutter_meshes import box, merge  # noqa: E402

FAST = dict(population=(6, 10), generations=(6, 10), visibility_rays=8)


def scene(scale):
    """A desk, a two-shelf unit and a low table, in metres times scale."""
    desk = box((0.0, 0.0, 0.0), (1.2, 0.6, 0.75), name="desk")
    shelf = merge("shelf", box((2.0, 0.0, 0.0), (2.8, 0.3, 0.02)), box((2.0, 0.0, 0.4), (2.8, 0.3, 0.42)),
                  box((2.0, 0.28, 0.0), (2.8, 0.3, 0.8)), box((2.0, 0.0, 0.0), (2.02, 0.3, 0.8)))
    table = box((0.0, 1.5, 0.0), (0.5, 2.0, 0.45), name="table")
    objects = [desk, shelf, table]
    for o in objects:
        o["vertices"] = o["vertices"] * scale
    return objects


def cylinder_points(radius, height, n=16):
    a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)
    return np.concatenate([np.c_[ring, np.full(n, -height / 2)], np.c_[ring, np.full(n, height / 2)]])


def library():
    return [
        dict(path="books", neatness=0.8, facing_axis="-y"),
        dict(path="books/novel", item=True, size=(0.15, 0.22, 0.03), centre_offset=(0.0, 0.0, 0.015)),
        dict(path="books/atlas", item=True, size=(0.25, 0.32, 0.04), centre_offset=(0.0, 0.0, 0.02),
             carries=True),
        dict(path="mugs", batch_likelihood=0.6, yaw_range=(0.0, 90.0)),
        dict(path="mugs/mug", item=True, size=(0.09, 0.09, 0.1), centre_offset=(0.0, 0.0, 0.05),
             hull=cylinder_points(0.045, 0.1)),
        dict(path="papers", scale_range=(0.9, 1.1)),
        dict(path="papers/sheet", item=True, size=(0.21, 0.297, 0.004), centre_offset=(0.0, 0.0, 0.002)),
    ]


def tag_sets():
    return {
        "none": None,
        "tagged": {
            "default": {"composition": {"books": 0.5, "mugs": 0.3, "papers": 0.2}, "neatness": 0.7},
            "objects": {"table": {"composition": {"mugs": 1.0}, "attraction": 2.0, "neatness": 0.1}},
            "regions": [{"object": "desk", "polygon": 1, "weight_scale": 1.5}],
        },
    }


class Digest:
    def __init__(self, verbose):
        self.verbose = verbose
        self.total = hashlib.sha256()

    def case(self, name, parts, note=""):
        h = hashlib.sha256()
        for part in parts:
            h.update(part if isinstance(part, bytes) else repr(part).encode())
        line = f"{name:40s} {h.hexdigest()[:16]}" + (f"  {note}" if self.verbose and note else "")
        print(line, flush=True)
        self.total.update(h.digest())


def placement_parts(result):
    for p in result.placed:
        yield p.item_path
        yield np.asarray(p.matrix, dtype=np.float64).tobytes()
        yield (p.region, p.batch, p.fitness, sorted(p.terms.items()), p.settle_steps, p.scale)
    yield [(r.item_path, r.region, r.reason) for r in result.rejected]
    yield [(f.object, f.polygon, f.item, f.placed, f.why) for f in result.full_regions]
    yield list(result.warnings), list(result.unsettled), sorted(result.counters.items())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()
    digest = Digest(args.verbose)

    for scale in (1.0, 100.0):
        for tag_name, tags in tag_sets().items():
            for shape in ("auto", "box", "hull"):
                for seed in (1, 2, 3):
                    result = cn.place_clutter(
                        scene(scale), library(), tags, count=14, seed=seed, scene_scale=scale,
                        collision_shape=shape, **FAST)
                    digest.case(f"place s{scale:g} {tag_name} {shape} seed{seed}", placement_parts(result),
                                f"{len(result.placed)} placed")

    extras = cn.place_clutter(
        scene(1.0), library(), None, count=10, seed=4, **FAST,
        attractors=[{"centre": (0.3, 0.3, 0.75), "radius": 0.4, "falloff": 1.0}],
        fixed=[{"item_path": "books/atlas", "matrix": np.array(
            [[1, 0, 0, 0.6], [0, 1, 0, 0.3], [0, 0, 1, 0.75], [0, 0, 0, 1]], dtype=np.float64)}])
    digest.case("place attractor fixed", placement_parts(extras), f"{len(extras.placed)} placed")
    volume = cn.place_clutter(scene(1.0), library(), None, volume=0.004, seed=5, **FAST)
    digest.case("place volume", placement_parts(volume), f"{len(volume.placed)} placed")

    analysis = cn.analyse_scene(scene(1.0), library=library(), tags=tag_sets()["tagged"], seed=2,
                                visibility_rays=8)
    digest.case("analysis", [(r.id, r.area, r.weight, r.visibility, r.clearance, r.drop_reason,
                              r.centroid.tobytes(), [loop.tobytes() for loop in r.boundary_loops])
                             for r in analysis.regions + analysis.dropped]
                + [analysis.warnings, analysis.shells, analysis.floor_level])
    digest.case("sample points", [analysis.sample_points(i, 20, seed=i).tobytes()
                                  for i in range(len(analysis.regions))])
    digest.case("item shapes", [sorted(cn.item_shapes(library()).items())])
    digest.case("defaults", [sorted(cn.defaults().items())])
    from clutter_panel.core import settings
    made = settings.Settings()
    digest.case("settings", [sorted(made.to_dict().items()), sorted(made.analysis_kwargs().items()),
                             sorted(made.placement_kwargs().items())])
    print(f"{'all':40s} {digest.total.hexdigest()[:16]}")


if __name__ == "__main__":
    main()
