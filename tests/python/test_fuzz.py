"""A bounded fuzz with fixed seeds: 300 random meshes through analyse_scene and 100 random
place_clutter calls. Each call must return or raise ValueError (a clear error), never crash,
hang or raise anything else (an internal error), and each must finish within its time limit.

The calls run in a child process (`python3 test_fuzz.py analyse|place`), so that a crash fails
the test with the case it happened on, and not the whole run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
for path in (os.path.join(os.path.dirname(os.path.dirname(HERE)), "addon", "clutter_panel"), HERE):
    if path not in sys.path:
        sys.path.insert(0, path)

import clutter_native as cn  # noqa: E402
from clutter_meshes import box  # noqa: E402

CALL_SECONDS = {"analyse": 5.0, "place": 20.0}
CALLS = {"analyse": 300, "place": 100}


def random_object(rng, name):
    """A random polygon soup: any corner count, repeated or loose vertices, some degenerate or
    non-planar polygons, sometimes triangles for only part of it, at any scale and offset."""
    scale = 10.0 ** rng.uniform(-3, 3)
    offset = rng.uniform(-1, 1, 3) * 10.0 ** rng.uniform(0, 6)
    n = int(rng.integers(3, 200))
    vertices = rng.uniform(-1, 1, (n, 3)) * scale + offset
    if rng.random() < 0.3:
        vertices[:, 2] = np.round(vertices[:, 2] / scale, 1) * scale + offset[2]  # flat tops
    if rng.random() < 0.2:
        vertices[rng.integers(0, n, n // 4)] = vertices[0]  # repeated corners
    totals = rng.integers(3, 9, int(rng.integers(1, 60)))
    loops = rng.integers(0, n, int(totals.sum()))
    obj = dict(name=name, vertices=vertices, loop_start=np.concatenate([[0], np.cumsum(totals)[:-1]]),
               loop_total=totals, loops=loops)
    if rng.random() < 0.3:
        obj["triangles"] = rng.integers(0, n, (int(rng.integers(1, 40)), 3))
    if rng.random() < 0.2:
        obj["attraction"] = float(rng.choice([0.0, 0.5, 1.0, 3.0]))
    return obj


def random_scene(rng):
    objects = [random_object(rng, f"o{i}") for i in range(int(rng.integers(1, 4)))]
    if rng.random() < 0.5:  # something a region can come from
        lo = rng.uniform(-2, 2, 3)
        objects.append(box(tuple(lo), tuple(lo + rng.uniform(0.2, 2.0, 3)), name="desk"))
    return objects


def random_library(rng):
    library = [{"path": "things", "batch_likelihood": float(rng.random()), "neatness": float(rng.random())}]
    for i in range(int(rng.integers(1, 4))):
        item = {"path": f"things/i{i}", "item": True, "size": tuple(rng.uniform(0.005, 0.4, 3))}
        if rng.random() < 0.5:
            item["hull"] = rng.uniform(-0.5, 0.5, (int(rng.integers(1, 12)), 3)) * np.array(item["size"])
        if rng.random() < 0.3:
            item["carries"] = bool(rng.random() < 0.5)
        library.append(item)
    return library


def analyse_call(rng):
    kw = dict(visibility_rays=int(rng.integers(0, 16)), clearance_rays=int(rng.integers(1, 8)),
              hemisphere=str(rng.choice(["local", "furniture", "scene"])), seed=int(rng.integers(0, 2**31)),
              scene_scale=float(10.0 ** rng.uniform(-2, 2)))
    return lambda: cn.analyse_scene(random_scene(rng), **kw)


def place_call(rng):
    objects, library = random_scene(rng), random_library(rng)
    kw = dict(count=int(rng.integers(0, 7)), seed=int(rng.integers(0, 2**31)), population=(3, 5), generations=(2, 4),
              visibility_rays=4, clearance_rays=4, collision_shape=str(rng.choice(["auto", "box", "hull"])))
    return lambda: cn.place_clutter(objects, library, None, **kw)


def fuzz(kind):
    """Runs every call of `kind`, printing one JSON line per call; stops at the first failure."""
    rng = np.random.default_rng({"analyse": 1010, "place": 2020}[kind])
    make = analyse_call if kind == "analyse" else place_call
    for case in range(CALLS[kind]):
        call = make(rng)
        start = time.perf_counter()
        try:
            call()
            outcome = "returned"
        except ValueError as e:
            outcome = f"ValueError: {e}"
        except Exception as e:  # noqa: BLE001 (an internal error is the finding)
            print(json.dumps({"case": case, "internal": f"{type(e).__name__}: {e}"}), flush=True)
            return
        print(json.dumps({"case": case, "outcome": outcome, "seconds": time.perf_counter() - start}), flush=True)


@pytest.mark.parametrize("kind", sorted(CALLS))
def test_random_calls_finish_without_crash_hang_or_internal_error(kind):
    limit = CALL_SECONDS[kind]
    proc = subprocess.run([sys.executable, __file__, kind], capture_output=True, text=True,
                          timeout=limit * CALLS[kind])
    # ODE prints its own warnings to stdout (a hull polygon's winding, say); only ours are JSON.
    records = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith('{"case"')]
    last = records[-1]["case"] if records else -1
    assert proc.returncode == 0, f"{kind}: the process died after case {last}: {proc.stderr[-2000:]}"
    internal = [r for r in records if "internal" in r]
    assert not internal, f"{kind}: internal error: {internal}"
    assert len(records) == CALLS[kind]
    slow = [r for r in records if r["seconds"] > limit]
    assert not slow, f"{kind}: calls over {limit} s: {slow}"
    rejected = sum(r["outcome"] != "returned" for r in records)
    print(f"{kind}: {len(records)} calls, {rejected} ValueError, slowest {max(r['seconds'] for r in records):.2f} s")


if __name__ == "__main__":
    fuzz(sys.argv[1])
