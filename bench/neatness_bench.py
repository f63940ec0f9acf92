"""Neatness that shows (issue 24, item 2): batches, edges and piles against neatness, in Blender.

    blender -b --factory-startup -P bench/neatness_bench.py -- [--count 150] [--seeds 1 2 3 4]
        [--neatness 0 0.5 1] [--class-neatness C] [--draws 400] [--no-regions] [--judge] [--report out.json]

It builds the shared room of blender_tests/room.py (the 5 x 5 x 2.7 m shell and its seven pieces of
../shared/assets furniture) and the whole clutter library (42 models in 13 classes), as
bench/room_bench.py does, and runs the add-on's Augment job (augment_job.AugmentJob, the operator's
job) with default settings, ``--count`` items, at each neatness and seed. A neatness F_N is set by
giving every furniture object (every object gathering.gather_furniture returns: the furniture's
meshes, their drawers and the room shell) an object tag (``Object.clutter_tag``) with that
neatness, attraction 1 and an empty composition (the whole library, as the untagged default
has); there is no global neatness. The core turns it into each batch's GA budget through
O_N = mean(C_N) x F_N (the paper's section 4.3): the library's classes keep their C_N (the core's
0.5 unless ``--class-neatness`` sets the library root collection's ``neatness``, which its
classes inherit).

The measures, per run (a neatness and a seed) and per region (result.placed[i].region):

* **batch spread**: a batch is the placed items that share a region and a batch number
  (placed[i].region and placed[i].batch). Its spread is the mean plan (x, y) distance of its
  items' centres (placed[i].position, the bounding-box centre) from their centroid, divided by
  the same for a scatter of the same items on the region's polygon (its result.analysis.regions
  boundary_loops in plan, even-odd, so holes count), the mean over ``--draws`` draws. Each item of
  the scatter is a disc about its centre inscribed in its plan footprint, drawn uniformly where it
  overlaps none drawn before it: two books cannot lie closer than their sides, and on a shelf a
  scatter of points would put them closer than any real batch can be. The disc is the smallest
  honest footprint (a book's disc is its width across), so the scatter is still tighter than one
  of whole footprints. 1 is as spread as a scatter, 0 all at one point. ``points`` is the same
  against a scatter of points (the item-less figure of earlier versions). A region's and a run's
  figure is the item-weighted mean over its batches of 2 items or more.
* **squared**: the share of items whose yaw is within 5 degrees of parallel or perpendicular to
  the nearest edge (in plan, to the item's centre) of its region's polygon. The yaw is that of
  the item's box axes (the columns of placed[i].matrix): of the two axes other than the one
  nearest world up, the one with the longer plan projection, so an item lying on its side is
  taken by its box axis in plan. A scatter of yaws gives 10/90 = 11%. ``sq_cut`` is the same
  share over the items whose yaw means something: it leaves out the items the core collides as
  cylinders (clutter_native.item_shapes) standing on their round axis.
* **in piles**: the share of items that rest on another placed item: the lowest vertex of the
  item's mesh (world, as written) is within 2 mm of another item's highest vertex, above that
  item's lowest by more than 2 mm (so two flat items side by side are no pile), and their plan
  footprints (the convex hulls of their vertices in plan) overlap by more than 1 mm (the
  smallest separating-axis overlap).
* **own kind**: the share of items that rest so on an item of their own class (item_path's
  parent, e.g. paper/books).

Each line also gives ``inside``, the share of items whose centre lies inside its region's polygon in
plan (a check on the polygons used, not a neatness figure).

With ``--judge`` the first seed's runs are also judged by ../shared/tools/judge.py (its on_items and
on_own_kind, measured by rays down from each item's base, are an independent count of the last
two). At the end it prints, per neatness, the means over seeds and each seed's figures, whether
each figure is ordered by neatness (spread falling, the shares rising; ties count as ordered) and
issue 24's targets at the highest neatness: at least 60% squared and a spread of at most 0.5.

It is a benchmark, not a test. At 150 items a run takes 3 to 12 s (more with neatness), the
default 12 runs about 75 s, and ``--judge`` adds about 10 s a judged run.
"""

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
import time

import bpy
import numpy as np
from mathutils import Vector, geometry

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
for p in (os.path.join(REPO, "addon"), os.path.join(REPO, "blender_tests")):
    if p not in sys.path:
        sys.path.insert(0, p)
sys.dont_write_bytecode = True

import helpers  # noqa: E402
import room  # noqa: E402
from clutter_panel import gathering  # noqa: E402

SQUARE_DEG = 5.0     # squared to an edge: within this of parallel or perpendicular
PILE_GAP = 0.002     # a bottom within this of another item's top
PILE_OVERLAP = 0.001  # and plan footprints overlapping by more than this
TARGET_SQUARED = 0.60
TARGET_SPREAD = 0.5


def parse():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="blender -b --factory-startup -P bench/neatness_bench.py --")
    ap.add_argument("--count", type=int, default=150)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--neatness", type=float, nargs="+", default=[0.0, 0.5, 1.0], help="F_N of every furniture tag")
    ap.add_argument("--class-neatness", type=float, help="C_N of the library's root (its classes inherit it)")
    ap.add_argument("--draws", type=int, default=400, help="scatters drawn per batch size and region")
    ap.add_argument("--no-regions", action="store_true", help="print no per-region lines")
    ap.add_argument("--judge", action="store_true", help="also run ../shared/tools/judge.py on the first seed")
    ap.add_argument("--assets", default=room.ASSETS)
    ap.add_argument("--report", help="write every figure to this JSON file")
    args = ap.parse_args(argv)
    for n in args.neatness + ([args.class_neatness] if args.class_neatness is not None else []):
        if not 0.0 <= n <= 1.0:
            ap.error(f"neatness {n} is not in [0, 1]")
    if not os.path.isdir(args.assets):
        ap.error(f"assets not found: {args.assets}")
    return args


# --------------------------------------------------------------------------
# geometry


def region_key(region):
    return f"{region[0]}:{int(region[1])}"


class RegionShape:
    """A region's polygon in plan: its loops' edges, an even-odd inside test and a pool of uniform points."""

    def __init__(self, region, rng, pool=20000):
        self.loops = [np.asarray(loop, dtype=np.float64)[:, :2] for loop in region.boundary_loops if len(loop) >= 3]
        a = np.concatenate(self.loops) if self.loops else np.zeros((0, 2))
        b = np.concatenate([np.roll(loop, -1, axis=0) for loop in self.loops]) if self.loops else np.zeros((0, 2))
        keep = np.linalg.norm(b - a, axis=1) > 1e-6
        self.a, self.b = a[keep], b[keep]
        self.from_bounds = len(self.a) < 3
        lo = np.asarray(region.bounds_min, dtype=np.float64)[:2]
        hi = np.asarray(region.bounds_max, dtype=np.float64)[:2]
        if self.from_bounds:  # no polygon: the region's bounds
            self.a = np.array([lo, (hi[0], lo[1]), hi, (lo[0], hi[1])])
            self.b = np.roll(self.a, -1, axis=0)
        pts = np.zeros((0, 2))
        for _ in range(50):
            q = lo + (hi - lo) * rng.random((pool, 2))
            pts = np.concatenate([pts, q[self.inside(q)]])
            if len(pts) >= pool:
                break
        self.pool = pts[:pool] if len(pts) else lo + (hi - lo) * rng.random((pool, 2))
        self.angles = np.degrees(np.arctan2(self.b[:, 1] - self.a[:, 1], self.b[:, 0] - self.a[:, 0]))
        self._scatter = {}

    def inside(self, q):
        """Even-odd over every loop (so holes are out), for points q (n, 2)."""
        x, y = q[:, 0:1], q[:, 1:2]
        ax, ay, bx, by = self.a[:, 0], self.a[:, 1], self.b[:, 0], self.b[:, 1]
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = ax + (y - ay) * (bx - ax) / (by - ay)
        return (np.count_nonzero(crosses & (x < xc), axis=1) % 2) == 1

    def nearest_edge_angle(self, p):
        """The direction in degrees of the polygon edge nearest plan point p."""
        d = self.b - self.a
        t = np.clip(((p - self.a) * d).sum(axis=1) / (d * d).sum(axis=1), 0.0, 1.0)
        dist = np.linalg.norm(self.a + t[:, None] * d - p, axis=1)
        return float(self.angles[int(np.argmin(dist))])

    def scatter_spread(self, n, draws, rng):
        """The mean distance of n uniform points from their centroid, over ``draws`` draws."""
        if n not in self._scatter:
            idx = rng.integers(0, len(self.pool), size=(draws, n))
            pts = self.pool[idx]
            c = pts.mean(axis=1, keepdims=True)
            self._scatter[n] = float(np.linalg.norm(pts - c, axis=2).mean())
        return self._scatter[n]

    def disc_scatter_spread(self, radii, draws, rng, tries=64):
        """The same for a scatter of discs of these radii that do not overlap: each disc in turn at
        the first of ``tries`` uniform points clear of the discs before it; a draw where some disc
        finds none is dropped. NaN when fewer than a tenth of the draws succeed."""
        r = np.asarray(radii, dtype=np.float64)
        centres = np.zeros((draws, len(r), 2))
        ok = np.ones(draws, dtype=bool)
        for k in range(len(r)):
            cand = self.pool[rng.integers(0, len(self.pool), size=(draws, tries))]
            clear = np.ones((draws, tries), dtype=bool)
            for j in range(k):
                clear &= np.linalg.norm(cand - centres[:, j:j + 1], axis=2) >= r[k] + r[j]
            first = clear.argmax(axis=1)
            ok &= clear.any(axis=1)
            centres[:, k] = cand[np.arange(draws), first]
        if ok.sum() < draws / 10:
            return float("nan")
        c = centres[ok]
        return float(np.linalg.norm(c - c.mean(axis=1, keepdims=True), axis=2).mean())


def inscribed_radius(hull, centre):
    """The radius of the largest disc about plan point ``centre`` inside convex polygon ``hull``
    (0 when the centre lies outside it)."""
    if len(hull) < 3:
        return 0.0
    d = np.roll(hull, -1, axis=0) - hull
    length = np.linalg.norm(d, axis=1)
    keep = length > 1e-9
    cross = d[keep, 0] * (centre[1] - hull[keep, 1]) - d[keep, 1] * (centre[0] - hull[keep, 0])
    dist = cross / length[keep]
    inside = (dist >= 0).all() or (dist <= 0).all()
    return float(np.abs(dist).min()) if inside else 0.0


def box_yaw(matrix):
    """The yaw in degrees of an item's box in plan: of the two axes other than the one nearest world
    up, the one with the longer plan projection."""
    m = np.asarray(matrix, dtype=np.float64)[:3, :3]
    axes = m / np.linalg.norm(m, axis=0)
    up = int(np.argmax(np.abs(axes[2])))
    rest = [i for i in range(3) if i != up]
    k = max(rest, key=lambda i: np.hypot(axes[0, i], axes[1, i]))
    return math.degrees(math.atan2(axes[1, k], axes[0, k])), up


def off_square(yaw, edge):
    """Degrees from parallel or perpendicular, in [0, 45]."""
    d = (yaw - edge) % 90.0
    return min(d, 90.0 - d)


def world_geometry(obj, depsgraph):
    """(z min, z max, plan hull (k, 2), plan bounds) of an object's evaluated mesh in world space."""
    w, _ = helpers.world_mesh(obj, depsgraph)
    plan = [Vector((float(x), float(y))) for x, y in w[:, :2]]
    hull = np.array([tuple(plan[i]) for i in geometry.convex_hull_2d(plan)], dtype=np.float64)
    return float(w[:, 2].min()), float(w[:, 2].max()), hull, (w[:, :2].min(axis=0), w[:, :2].max(axis=0))


def plan_overlap(p, q):
    """The smallest overlap of convex polygons p and q along their edge normals (separating axes);
    <= 0 when they are apart."""
    best = math.inf
    for poly in (p, q):
        if len(poly) < 2:
            continue
        d = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-d[:, 1], d[:, 0]], axis=1)
        length = np.linalg.norm(normals, axis=1)
        normals = normals[length > 1e-9] / length[length > 1e-9, None]
        pp, qq = p @ normals.T, q @ normals.T
        o = np.minimum(pp.max(axis=0), qq.max(axis=0)) - np.maximum(pp.min(axis=0), qq.min(axis=0))
        best = min(best, float(o.min()))
    return best


def supports(geo):
    """For each item, the indices of the items it rests on."""
    out = [[] for _ in geo]
    for i, (zmin, _, hull, (lo, hi)) in enumerate(geo):
        for j, (zmin_b, zmax_b, hull_b, (lo_b, hi_b)) in enumerate(geo):
            if i == j or abs(zmin - zmax_b) > PILE_GAP or zmin <= zmin_b + PILE_GAP:
                continue
            if (lo > hi_b).any() or (lo_b > hi).any():
                continue
            if plan_overlap(hull, hull_b) > PILE_OVERLAP:
                out[i].append(j)
    return out


def kind(path):
    parts = path.split("/")
    return "/".join(parts[:-1]) or parts[0]


# --------------------------------------------------------------------------
# one run


def set_neatness(furniture, neatness):
    for o in furniture:
        t = o.clutter_tag
        t.use = True
        t.composition.clear()
        t.attraction = 1.0
        t.neatness = neatness


def measure(job, objects, args, rng, round_items):
    r = job.result
    regions = {(g.object_name, int(g.first_polygon)): g for g in r.analysis.regions}
    shapes = {}
    dg = bpy.context.evaluated_depsgraph_get()
    geo = [world_geometry(o, dg) for o in objects]
    rests = supports(geo)
    per_region = {}
    for i, p in enumerate(r.placed):
        key = (p.region[0], int(p.region[1]))
        if key not in shapes:
            shapes[key] = RegionShape(regions[key], rng)
        shape = shapes[key]
        yaw, up = box_yaw(p.matrix)
        off = off_square(yaw, shape.nearest_edge_angle(np.asarray(p.position, dtype=np.float64)[:2]))
        rnd = round_items.get(p.item_path)
        meaningful = not (rnd is not None and rnd == up)
        d = per_region.setdefault(key, {"items": [], "batches": {}})
        inside = bool(shape.inside(np.asarray(p.position, dtype=np.float64)[None, :2])[0])
        d["items"].append({"path": p.item_path, "off_deg": off, "yaw_means": meaningful, "inside": inside,
                           "on": [r.placed[j].item_path for j in rests[i]]})
        centre = np.asarray(p.position, dtype=np.float64)[:2]
        d["batches"].setdefault(int(p.batch), []).append((centre, inscribed_radius(geo[i][2], centre)))
    rows = {}
    for key, d in sorted(per_region.items()):
        batches = []
        for b, pts in sorted(d["batches"].items()):
            if len(pts) < 2:
                continue
            centres = np.array([c for c, _ in pts])
            spread = float(np.linalg.norm(centres - centres.mean(axis=0), axis=1).mean())
            points = shapes[key].scatter_spread(len(pts), args.draws, rng)
            discs = shapes[key].disc_scatter_spread([r for _, r in pts], args.draws, rng)
            batches.append({"batch": b, "n": len(pts), "spread_m": spread, "scatter_m": discs, "points_m": points,
                            "ratio": spread / discs if discs > 0 else float("nan"),
                            "ratio_pts": spread / points if points > 0 else float("nan")})
        rows[region_key(key)] = figures(d["items"], batches) | {"from_bounds": shapes[key].from_bounds}
    allitems = [it for d in per_region.values() for it in d["items"]]
    allbatches = [b for k in rows for b in rows[k]["batch_list"]]
    return rows, figures(allitems, allbatches)


def weighted(batches, key):
    """The item-weighted mean of a batch figure, over the batches where it is a number."""
    known = [b for b in batches if not math.isnan(b[key])]
    w = sum(b["n"] for b in known)
    return sum(b["n"] * b[key] for b in known) / w if w else float("nan")


def figures(items, batches):
    n = len(items)
    cut = [it for it in items if it["yaw_means"]]
    w = sum(b["n"] for b in batches)
    return {
        "items": n,
        "batches2": len(batches),
        "batched_items": w,
        "spread": weighted(batches, "ratio"),
        "spread_pts": weighted(batches, "ratio_pts"),
        "squared": sum(it["off_deg"] <= SQUARE_DEG for it in items) / n if n else float("nan"),
        "sq_cut": sum(it["off_deg"] <= SQUARE_DEG for it in cut) / len(cut) if cut else float("nan"),
        "piles": sum(bool(it["on"]) for it in items) / n if n else float("nan"),
        "own": sum(any(kind(o) == kind(it["path"]) for o in it["on"]) for it in items) / n if n else float("nan"),
        "inside": sum(it["inside"] for it in items) / n if n else float("nan"),
        "batch_list": batches,
    }


FIELDS = ("spread", "spread_pts", "squared", "sq_cut", "piles", "own")


def line(f):
    return (f"items={f['items']:3d} batches>=2={f['batches2']:2d} ({f['batched_items']:3d} items) "
            f"spread={f['spread']:.3f} (points {f['spread_pts']:.3f}) squared={100 * f['squared']:5.1f}% "
            f"sq_cut={100 * f['sq_cut']:5.1f}% piles={100 * f['piles']:5.1f}% own={100 * f['own']:5.1f}% "
            f"inside={100 * f['inside']:.0f}%")


def table_row(neat, seed, placed, f):
    return (f"{neat:8g} {seed} {placed} {f['spread']:7.3f} {f['spread_pts']:7.3f} {100 * f['squared']:7.1f}% "
            f"{100 * f['sq_cut']:6.1f}% {100 * f['piles']:5.1f}% {100 * f['own']:5.1f}%")


def round_axes(job):
    """item path -> the local axis of an item the core collides as a cylinder (None otherwise)."""
    out = {}
    for path, s in job.cn.item_shapes(job.library).items():
        out[path] = int(s["axis"]) if s.get("collider") == "cylinder" else None
    return out


def main():
    args = parse()
    tmp = tempfile.mkdtemp(prefix="clutter_neatness_bench_")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    helpers.setup_addon()
    t0 = time.perf_counter()
    room.build_room(args.assets)
    lib = room.load_library(args.assets, folder=os.path.join(tmp, "lib"))
    if args.class_neatness is not None:
        lib["neatness"] = float(args.class_neatness)
    props = bpy.context.scene.clutter
    props.library_source = "COLLECTION"
    props.library_collection = lib
    props.furniture_collection = None
    furniture, _ = gathering.gather_furniture(bpy.context.scene, bpy.context.view_layer, props, lib)
    before = os.path.join(tmp, "before.blend")
    if args.judge:
        room.save_copy(before)
    print(f"ROOM built with the library in {time.perf_counter() - t0:.1f} s; {len(furniture)} furniture objects "
          f"tagged; class neatness C_N "
          f"{'as the library has it (core default 0.5)' if args.class_neatness is None else args.class_neatness}; "
          f"count {args.count}; seeds {args.seeds}; neatness {args.neatness}; files in {tmp}", flush=True)

    runs = []
    round_cache = None
    for neat in args.neatness:
        set_neatness(furniture, neat)
        for seed in args.seeds:
            props.count = args.count
            props.seed = seed
            bpy.context.view_layer.update()
            t = time.perf_counter()
            job = helpers.run_job()
            objects = job.finish()
            wall = time.perf_counter() - t
            tags = job.tags["objects"]
            assert tags and all(abs(v["neatness"] - neat) < 1e-6 for v in tags.values()), "tags not set"
            if round_cache is None:
                round_cache = round_axes(job)
            rng = np.random.default_rng(seed)
            rows, total = measure(job, objects, args, rng, round_cache)
            run = {"neatness": neat, "seed": seed, "placed": len(job.result.placed), "wall_s": wall,
                   "regions": rows, "total": total}
            if not args.no_regions:
                for k, f in rows.items():
                    print(f"REGION neatness={neat:g} seed={seed} {k:32} " + line(f)
                          + (" (scatter on the region's bounds)" if f["from_bounds"] else ""))
            print(f"RUN neatness={neat:g} seed={seed} placed={run['placed']} wall_s={wall:.1f} " + line(total),
                  flush=True)
            if args.judge and seed == args.seeds[0]:
                after = os.path.join(tmp, f"after_{neat:g}.blend")
                room.save_copy(after)
                j = room.run_judge(before, after, os.path.join(tmp, f"judge_{neat:g}.json"))["summary"]
                run["judge"] = j
                print(f"JUDGE neatness={neat:g} seed={seed} " + " ".join(f"{a}={b}" for a, b in j.items()), flush=True)
            runs.append(run)

    print()
    print(f"{'neatness':>8} {'seed':>5} {'placed':>6} {'spread':>7} {'points':>7} {'squared':>8} {'sq_cut':>7} "
          f"{'piles':>6} {'own':>6}")
    means = {}
    for neat in args.neatness:
        mine = [r for r in runs if r["neatness"] == neat]
        for r in mine:
            f = r["total"]
            print(table_row(neat, f"{r['seed']:5d}", f"{r['placed']:6d}", f))
        m = {k: statistics.fmean(r["total"][k] for r in mine) for k in FIELDS}
        m["placed"] = statistics.fmean(r["placed"] for r in mine)
        means[neat] = m
        print(table_row(neat, f"{'mean':>5}", f"{m['placed']:6.1f}", m))
    order = sorted(args.neatness)
    ordered = {}
    for k in FIELDS:
        v = [means[n][k] for n in order]
        falling = k.startswith("spread")
        ordered[k] = all(b <= a for a, b in zip(v, v[1:])) if falling else all(b >= a for a, b in zip(v, v[1:]))
        print(f"ORDER {k}: {' -> '.join(f'{x:.3f}' for x in v)} over neatness {order}: "
              f"{'ordered' if ordered[k] else 'NOT ordered'} ({'falling' if falling else 'rising'} wanted)")
    top = means[order[-1]]
    print(f"TARGET at neatness {order[-1]:g}: squared {100 * top['squared']:.1f}% (>= {100 * TARGET_SQUARED:.0f}%): "
          f"{'met' if top['squared'] >= TARGET_SQUARED else 'NOT met'}; spread {top['spread']:.3f} "
          f"(<= {TARGET_SPREAD}): {'met' if top['spread'] <= TARGET_SPREAD else 'NOT met'} "
          f"(against points: {top['spread_pts']:.3f}, {'met' if top['spread_pts'] <= TARGET_SPREAD else 'NOT met'}); "
          f"all figures ordered: {'yes' if all(ordered.values()) else 'NO'}")
    if args.report:
        with open(args.report, "w") as f:
            json.dump({"count": args.count, "seeds": args.seeds, "neatness": args.neatness,
                       "class_neatness": args.class_neatness, "runs": runs,
                       "means": {str(k): v for k, v in means.items()}, "ordered": ordered}, f, indent=1, default=float)


if __name__ == "__main__":
    main()
    sys.stdout.flush()
