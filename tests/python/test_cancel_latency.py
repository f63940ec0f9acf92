"""A cancel is honoured within 100 ms wherever it lands, and leaves nothing behind: 20 random
moments in each of a 120-item run, one item with a population of 5,000, and the analysis of a
60,000-corner polygon; after them, the same call gives what a fresh process gives.

Run as a script (`python3 test_cancel_latency.py SCENARIO`) it prints the digest of one full
call of that scenario, which the test compares with the digest after its cancels."""

from __future__ import annotations

import hashlib
import os
import random
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
for path in (os.path.join(os.path.dirname(os.path.dirname(HERE)), "addon", "clutter_panel"), HERE):
    if path not in sys.path:
        sys.path.insert(0, path)

import clutter_native as cn  # noqa: E402
from cancel_check import cancel_during  # noqa: E402
from clutter_meshes import box, grid, polygons  # noqa: E402

LATENCY = 0.1  # seconds from cancel() to Cancelled in the caller
MOMENTS = 20
RETURNING = 0.05  # a call that ends normally this soon after the cancel may have been past its last poll

LIBRARY = [
    {"path": "books", "batch_likelihood": 0.7},
    {"path": "books/novel", "item": True, "size": (0.15, 0.22, 0.03), "centre_offset": (0, 0, 0.015)},
    {"path": "mugs"},
    {"path": "mugs/mug", "item": True, "size": (0.09, 0.09, 0.1), "centre_offset": (0, 0, 0.05)},
]
DESKS = [box((3.0 * i, 3.0 * j, 0.7), (3.0 * i + 1.2, 3.0 * j + 0.6, 0.75), name=f"desk{i}{j}")
         for i in range(3) for j in range(2)]


def comb(teeth):
    """A flat comb of `teeth` teeth at desk height: 4 * teeth + 2 corners, half of them reflex."""
    corners = [(0.0, -0.01)]
    for i in range(teeth):
        x = i * 1e-4
        corners += [(x, 0.0), (x, 0.5), (x + 5e-5, 0.5), (x + 5e-5, 0.0)]
    corners.append((teeth * 1e-4 - 5e-5, -0.01))
    corners.reverse()  # counter-clockwise seen from above
    vertices = np.array([(x, y, 0.75) for x, y in corners])
    return polygons("comb", vertices, [list(range(len(corners)))])


COMB = comb(15000)  # 60,002 corners

SCENARIOS = {
    "run": lambda ctx=None: cn.place_clutter(DESKS, LIBRARY, count=120, seed=2, population=(4, 6), generations=(3, 4),
                                             visibility_rays=8, clearance_rays=4, threads=2, context=ctx),
    "population": lambda ctx=None: cn.place_clutter(DESKS[:1], LIBRARY, count=1, seed=2, population=(5000, 5000),
                                                    generations=(3, 3), visibility_rays=8, threads=2, context=ctx),
    "polygon": lambda ctx=None: cn.analyse_scene([COMB], visibility_rays=8, clearance_rays=4, threads=2, context=ctx),
}


def digest(result):
    """A fingerprint of a result that two equal runs share bit for bit."""
    h = hashlib.sha256()
    if hasattr(result, "placed"):
        for p in result.placed:
            h.update(p.item_path.encode())
            h.update(np.ascontiguousarray(p.matrix).tobytes())
        h.update(repr(sorted((r.item_path, r.reason) for r in result.rejected)).encode())
    else:
        for r in result.regions:
            h.update(repr((r.id, r.area, r.weight, r.visibility, r.clearance)).encode())
    return h.hexdigest()


def cancel_at(call, moment):
    """Cancels call(ctx) `moment` seconds in; returns the latency (to Cancelled, or to the call's
    normal end just after), or None when it ended first."""
    ctx = cn.Context()
    cancelled_at = []
    done = threading.Event()

    def canceller():
        if not done.wait(moment):
            cancelled_at.append(time.perf_counter())
            ctx.cancel()

    thread = threading.Thread(target=canceller, daemon=True)
    thread.start()
    try:
        call(ctx)
        outcome = "returned"
    except cn.Cancelled:
        outcome = "cancelled"
    ended = time.perf_counter()
    done.set()
    thread.join(10)
    if not cancelled_at:
        return None
    # Only a cancel in the call's last moments, after its last poll, may let it end normally: the
    # canceller can fire as the call is returning.
    assert outcome == "cancelled" or ended - cancelled_at[0] < RETURNING, \
        "the call returned normally after its context was cancelled"
    return ended - cancelled_at[0]


@pytest.mark.threads
@pytest.mark.parametrize("scenario", sorted(SCENARIOS))
def test_a_cancel_at_any_moment_is_honoured_within_100_ms(scenario):
    call = SCENARIOS[scenario]

    def timed():
        start = time.perf_counter()
        call()
        return time.perf_counter() - start

    # The shortest of two: a moment past a faster call's end would find it already returned.
    full = min(timed(), timed())
    rng = random.Random(f"cancel {scenario}")
    latencies = []
    for _ in range(MOMENTS):
        latency = None
        for fraction in (rng.uniform(0.0, 0.9), rng.uniform(0.0, 0.3)):  # a second try, earlier
            latency = cancel_at(call, fraction * full)
            if latency is not None:
                break
        assert latency is not None, f"{scenario}: the call ended before two cancels"
        for _ in range(2):
            if latency < LATENCY:
                break
            # Again at the same moment: a loop that does not poll is slow again there, while the
            # scheduler of a shared machine (other builds, other tests) is not.
            latency = min(latency, cancel_at(call, fraction * full) or latency)
        latencies.append(latency)
    print(f"{scenario}: a full call {full:.2f} s; cancel latencies over {MOMENTS} moments: "
          f"median {1000 * sorted(latencies)[MOMENTS // 2]:.1f} ms, max {1000 * max(latencies):.1f} ms")
    assert max(latencies) < LATENCY, f"{scenario}: latencies {[round(1000 * t, 1) for t in latencies]} ms"
    # Nothing left behind: a later call here gives exactly what a fresh process gives.
    here = digest(call())
    fresh = subprocess.run([sys.executable, __file__, scenario], capture_output=True, text=True, timeout=300)
    assert fresh.returncode == 0, fresh.stderr
    assert here == fresh.stdout.strip()


@pytest.mark.threads
def test_a_cancel_as_two_million_polygons_go_to_the_ray_tracer_is_honoured_within_100_ms():
    # Region finding ends at progress 0.3; the polygons are then triangulated for the rays, which
    # polled nothing: 0.5 s on 2.56M quads (issue 22), as a region's sort and sums had before.
    top = grid(1400, name="top", z=0.75, size=1.2)  # 1.96M quads
    run = cancel_during(lambda ctx: cn.analyse_scene([top], visibility_rays=8, clearance_rays=4, threads=2,
                                                     context=ctx), at_progress=0.3)
    assert run.outcome == "cancelled"
    assert run.latency < LATENCY, f"{1000 * run.latency:.0f} ms, {run.into:.2f} s into the call at {run.progress}"


if __name__ == "__main__":
    print(digest(SCENARIOS[sys.argv[1]]()))
