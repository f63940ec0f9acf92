"""Placement cost and plausibility on a real room, in Blender (issues 8 and 12).

    blender -b --factory-startup -P bench/room_bench.py -- [--scene room|shop] [--counts 60 200 1000]
        [--repeats 3] [--shapes default box] [--seed 1] [--threads 0] [--thread-check 100] [--judge-max 1000]
        [--no-judge] [--report out.json]

It builds the room of blender_tests/room.py (a 5 x 5 x 2.7 m shell with seven pieces of
../shared/assets furniture) or, with ``--scene shop``, its shop (issue 20's big scene: a 10 x 8 x 3 m
shell with 14 shelving units and bookcases and three desks and tables, room for over 1,200 items),
and the whole clutter library (42 models), then runs the add-on's
Augment job with default settings and no furniture collection, at each count and collision shape,
``--repeats`` times with the same seed. ``--shapes`` takes ``default`` (the add-on's default
collision shape, whatever it is today) and any of the shape names; a shape that resolves to one
already listed is run once. Per count and shape it prints:

* items asked and placed, and the rejections by reason;
* the regions that had items rejected as full, by their map (no room for the item) or after
  misses in a row;
* when each region was declared full (result.full_regions: the drawn item's index, also as a share
  of the count, past 100% in the re-draws of items not placed, the items placed by then, and why),
  or "n/a" from a core that does not report it;
* the native placement seconds (result.timings["placement"]) and the whole native time (every
  phase of result.timings), medians of the repeats;
* ms per placed item and per item asked (RUN): the whole native time divided by the items placed,
  and by the items asked (issue 12's measure, median of the repeats in the table; the target is
  10 ms an item), and the share of settles that never came to rest (counters["unrested"]);
* what placement cost (result.counters): candidates, predictions and settles per item asked, and
  steps, bodies, woken and context items per settle;
* the ratio of that cost at the largest count to the cost at the smallest (60 by default; issue
  12's target is 1.5 or less);
* with ``--thread-check N``: N items on 1 and on 2 threads, the speed-up and whether every placed
  matrix and counter is the same bit for bit;
* the judge's figures (../shared/tools/judge.py in a fresh Blender) for the first repeat, unless
  ``--no-judge`` or the count is above ``--judge-max``.

It is a benchmark, not a test: nothing in the test suite runs it. Keep the other core free while it
runs (2 cores here). Expect minutes: before issues 8 and 12, 200 items took 24 s with boxes and 98 s with
auto, 1,000 items 240 s with boxes, and the judge 30 s at 200 items.
"""

import argparse
import json
import os
import statistics
import sys
import tempfile
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
for p in (os.path.join(REPO, "addon"), os.path.join(REPO, "blender_tests")):
    if p not in sys.path:
        sys.path.insert(0, p)
sys.dont_write_bytecode = True

import helpers  # noqa: E402
import room  # noqa: E402
from clutter_panel.core.settings import Settings, choices  # noqa: E402


def parse():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="blender -b --factory-startup -P bench/room_bench.py --")
    ap.add_argument("--scene", choices=("room", "shop"), default="room",
                    help="room: the 5 x 5 m room of seven pieces; shop: the 10 x 8 m shop (issue 20)")
    ap.add_argument("--counts", type=int, nargs="+", default=[60, 200, 1000])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--shapes", nargs="+", default=["default", "box"],
                    help="'default' and/or " + ", ".join(choices("collision_shape")))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=Settings().threads)
    ap.add_argument("--thread-check", type=int, metavar="COUNT",
                    help="also run COUNT items of the default shape on 1 and 2 threads: the speed-up, and "
                         "whether the results are the same bit for bit")
    ap.add_argument("--judge-max", type=int, default=1000, help="judge only counts up to this")
    ap.add_argument("--no-judge", action="store_true")
    ap.add_argument("--assets", default=room.ASSETS)
    ap.add_argument("--report", help="write every figure to this JSON file")
    args = ap.parse_args(argv)
    default = Settings().collision_shape
    shapes = []
    for s in args.shapes:
        name = default if s == "default" else s
        if name not in choices("collision_shape"):
            ap.error(f"unknown shape {s!r}: 'default' or one of {choices('collision_shape')}")
        if name not in shapes:
            shapes.append(name)
    args.shape_names = shapes
    args.default_shape = default
    if not os.path.isdir(args.assets):
        ap.error(f"assets not found: {args.assets}")
    return args


def run_once(props, count, shape, seed, threads):
    props.count = count
    props.seed = seed
    props.collision_shape = shape
    props.threads = threads
    bpy.context.view_layer.update()
    wall = time.perf_counter()
    job = helpers.run_job()
    job.finish()
    wall = time.perf_counter() - wall
    r = job.result
    timings = {k: float(v) for k, v in dict(r.timings).items()}
    reasons = {}
    full = {"map": set(), "misses": set()}  # the regions called full, by how (the core's reasons)
    for x in r.rejected:
        reasons[x.reason] = reasons.get(x.reason, 0) + 1
        if x.reason.startswith("region full"):
            full["map" if ":" in x.reason else "misses"].add(f"{x.region[0]}/{x.region[1]}")
    declared = getattr(r, "full_regions", None)  # None from a core that does not report it
    if declared is not None:
        declared = [{"region": f"{f.object}/{int(f.polygon)}", "item": int(f.item), "placed": int(f.placed),
                     "why": str(f.why)} for f in declared]
    return {"asked": count, "placed": len(r.placed), "rejected": len(r.rejected), "reasons": reasons,
            "full": {k: sorted(v) for k, v in full.items()}, "full_regions": declared,
            "placement_s": timings.get("placement", float("nan")), "native_s": sum(timings.values()),
            "timings": timings, "counters": dict(r.counters),
            "poses": [(p.item_path, tuple(tuple(row) for row in p.matrix)) for p in r.placed],
            "mean_fitness": statistics.fmean(p.fitness for p in r.placed) if r.placed else float("nan"),
            "unsettled": len(r.unsettled), "wall_s": wall}


def cost_line(run):
    """Where placement's time went: per item asked, and per settle."""
    c, n = run["counters"], run["asked"]
    settles = max(1, c["settles"])
    return (f"per item: {c['candidates_evaluated'] / n:.0f} candidates, "
            f"{c['poses_predicted'] / n:.0f} poses predicted, "
            f"{c['searches'] / n:.2f} searches ({c['searches_failed'] / n:.2f} failed), "
            f"{c['settles'] / n:.1f} settles; per settle: {c['settle_steps'] / settles:.0f} steps, "
            f"{c['body_steps'] / max(1, c['settle_steps']):.2f} awake bodies, {c['woken'] / settles:.2f} woken, "
            f"{c['context'] / settles:.1f} context, {c['contacts'] / max(1, c['settle_steps']):.1f} contacts a step, "
            f"{100 * c['unrested'] / settles:.0f}% never rested")


def unrested_pct(run):
    c = run["counters"]
    return 100 * c["unrested"] / max(1, c["settles"])


def full_lines(run):
    """The regions declared full, in order: when (drawn item, items placed by then) and why."""
    declared = run["full_regions"]
    if declared is None:
        return ["n/a (core has no full_regions yet)"]
    out = [f"{len(declared)} regions declared full"]
    out += [f"  {f['region']} at item {f['item']} ({100 * f['item'] / max(1, run['asked']):.0f}% of the count), "
            f"{f['placed']} placed by then: {f['why']}" for f in declared]
    return out


def layout_sanity(scene, size, furniture):
    """The furniture's world bounds against the room's, one line each (and the whole), so a layout
    that stands outside its walls or floats shows."""
    hx, hy, h = size[0] / 2, size[1] / 2, size[2]
    print(f"LAYOUT scene={scene} room [{-hx:.2f}, {hx:.2f}] x [{-hy:.2f}, {hy:.2f}] x [0, {h:.2f}] m, "
          f"{len(furniture)} pieces", flush=True)
    allb = []
    for key, meshes in sorted(furniture.items()):
        lo, hi = room._world_bounds(meshes)
        allb += [lo, hi]
        print(f"LAYOUT   {key:26} x [{lo.x:6.2f}, {hi.x:6.2f}] y [{lo.y:6.2f}, {hi.y:6.2f}] "
              f"z [{lo.z:5.2f}, {hi.z:5.2f}]")
    lo = [min(b[i] for b in allb) for i in range(3)]
    hi = [max(b[i] for b in allb) for i in range(3)]
    inside = -hx < lo[0] and hi[0] < hx and -hy < lo[1] and hi[1] < hy and abs(lo[2]) < 1e-4 and hi[2] < h
    print(f"LAYOUT all furniture x [{lo[0]:.2f}, {hi[0]:.2f}] y [{lo[1]:.2f}, {hi[1]:.2f}] "
          f"z [{lo[2]:.3f}, {hi[2]:.2f}]: {'inside the walls, on the floor' if inside else 'OUTSIDE THE ROOM'} "
          f"(overlaps checked by room._check_layout)", flush=True)


def main():
    args = parse()
    tmp = tempfile.mkdtemp(prefix="clutter_room_bench_")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    helpers.setup_addon()
    t0 = time.perf_counter()
    layout, size = (room.SHOP, room.SHOP_SIZE) if args.scene == "shop" else (room.FURNITURE, room.ROOM_SIZE)
    _, furniture = room.build_room(args.assets, layout, size=size)
    layout_sanity(args.scene, size, furniture)
    lib = room.load_library(args.assets, folder=os.path.join(tmp, "lib"))
    props = bpy.context.scene.clutter
    props.library_source = "COLLECTION"
    props.library_collection = lib
    props.furniture_collection = None
    before = os.path.join(tmp, "before.blend")
    room.save_copy(before)
    print(f"ROOM scene {args.scene} built with the library in {time.perf_counter() - t0:.1f} s; files in {tmp}")
    print(f"ROOM default collision shape: {args.default_shape}; shapes run: {args.shape_names}; "
          f"seed {args.seed}; threads {args.threads}; repeats {args.repeats}")

    rows = []
    for shape in args.shape_names:
        for count in args.counts:
            runs = []
            judge = None
            for k in range(args.repeats):
                run = run_once(props, count, shape, args.seed, args.threads)
                runs.append(run)
                print(f"RUN shape={shape} asked={count} repeat={k} placed={run['placed']} "
                      f"placement_s={run['placement_s']:.2f} native_s={run['native_s']:.2f} "
                      f"wall_s={run['wall_s']:.2f} ms_per_placed={1000 * run['native_s'] / max(1, run['placed']):.1f} "
                      f"ms_per_asked={1000 * run['native_s'] / count:.1f} unrested_pct={unrested_pct(run):.1f} "
                      f"fitness={run['mean_fitness']:.3f} unsettled={run['unsettled']} "
                      f"rejected={run['reasons']}",
                      flush=True)
                print(f"COST shape={shape} asked={count} repeat={k} " + cost_line(run), flush=True)
                print(f"FULL shape={shape} asked={count} repeat={k} regions whose items the map refused "
                      f"{run['full']['map']}; rejected as full after misses {run['full']['misses']}", flush=True)
                print(f"FULL_AT shape={shape} asked={count} repeat={k} " + "\n".join(full_lines(run)), flush=True)
                if k == 0 and not args.no_judge and count <= args.judge_max:
                    after = os.path.join(tmp, f"after_{shape}_{count}.blend")
                    room.save_copy(after)
                    t = time.perf_counter()
                    judge = room.run_judge(before, after, os.path.join(tmp, f"judge_{shape}_{count}.json"))["summary"]
                    print(f"JUDGE shape={shape} asked={count} " + " ".join(f"{a}={b}" for a, b in judge.items())
                          + f" ({time.perf_counter() - t:.0f} s)", flush=True)
            rows.append({
                "shape": shape, "asked": count,
                "placed": statistics.median(r["placed"] for r in runs),
                "placement_s": statistics.median(r["placement_s"] for r in runs),
                "native_s": statistics.median(r["native_s"] for r in runs),
                "ms_per_item": statistics.median(1000 * r["native_s"] / count for r in runs),
                "ms_per_placed": statistics.median(1000 * r["native_s"] / max(1, r["placed"]) for r in runs),
                "unrested_pct": statistics.median(unrested_pct(r) for r in runs),
                "judge": judge, "runs": runs})

    print()
    print(f"{'shape':6} {'asked':>6} {'placed':>6} {'place s':>8} {'native s':>9} {'ms/item':>8} {'x cost':>7} "
          f"{'ms/plcd':>8} {'unrest%':>7}  judge")
    for shape in args.shape_names:
        mine = [r for r in rows if r["shape"] == shape]
        base = min(mine, key=lambda r: r["asked"])
        for r in mine:
            ratio = r["ms_per_item"] / base["ms_per_item"] if base["ms_per_item"] > 0 else float("nan")
            r["cost_ratio_to_smallest"] = ratio
            j = r["judge"]
            jt = ("-" if j is None else
                  " ".join(f"{k}={j[k]}" for k in ("cutting_in", "floating", "perched", "unstable_bullet", "on_floor")))
            label = shape + ("*" if shape == args.default_shape else "")
            print(f"{label:6} {r['asked']:6d} {r['placed']:6.0f} {r['placement_s']:8.2f} {r['native_s']:9.2f} "
                  f"{r['ms_per_item']:8.1f} {ratio:7.2f} {r['ms_per_placed']:8.1f} {r['unrested_pct']:7.1f}  {jt}")
        big = max(mine, key=lambda r: r["asked"])
        print(f"SUMMARY shape={shape} ms_per_item_at_{big['asked']}={big['ms_per_item']:.1f} (target 10) "
              f"cost_ratio_{big['asked']}_to_{base['asked']}={big['cost_ratio_to_smallest']:.2f} (target 1.5)")
    print("* the default shape; ms/item = whole native time / items asked, median of repeats; "
          "x cost = ms/item against the smallest count; ms/plcd = whole native time / items placed; "
          "unrest% = settles that never came to rest; judge on the first repeat")
    thread_check = None
    if args.thread_check:
        one, two = (run_once(props, args.thread_check, args.default_shape, args.seed, t) for t in (1, 2))
        same = one["poses"] == two["poses"] and one["counters"] == two["counters"]
        print(f"THREADS asked={args.thread_check} 1 thread {one['native_s']:.2f} s, 2 threads {two['native_s']:.2f} s, "
              f"speed-up {one['native_s'] / two['native_s']:.2f}; placed {one['placed']} and {two['placed']}; "
              f"same result bit for bit: {same}")
        thread_check = {"asked": args.thread_check, "one": one, "two": two, "identical": same}
    if args.report:
        with open(args.report, "w") as f:
            json.dump({"scene": args.scene, "default_shape": args.default_shape, "seed": args.seed,
                       "threads": args.threads,
                       "rows": rows, "thread_check": thread_check}, f, indent=1)


if __name__ == "__main__":
    main()
    sys.stdout.flush()
