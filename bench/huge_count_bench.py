"""What a huge count costs against what fits (issue 22, item 12), with plain /usr/bin/python3:

    /usr/bin/python3 bench/huge_count_bench.py [--desks 10] [--count 1000000] [--seed 0]

It places books on a row of desks twice: once at --count (capped at what the regions can hold, with
a warning) and once at the number the first run placed. Per run it prints the items placed, the
seconds of each phase (result.timings) and the whole, and the longest the progress stood still;
then the ratio of the two wholes, which says how far a huge count costs more than what fits.
It is a benchmark, not a test. Expect about 2 s a desk on this machine.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [os.path.join(HERE, "..", "addon", "clutter_panel"), os.path.join(HERE, "..", "tests", "python")]

import clutter_native as cn  # noqa: E402
from clutter_meshes import box  # noqa: E402

LIBRARY = [{"path": "books"},
           {"path": "books/novel", "item": True, "size": (0.15, 0.22, 0.03), "centre_offset": (0, 0, 0)}]


def run(desks, count, seed):
    """One call; returns its result, its seconds and the longest the progress stood still."""
    context, finished, stalls = cn.Context(), threading.Event(), [0.0]

    def watch():
        last, since = -1.0, time.monotonic()
        while not finished.wait(0.05):
            now, progress = time.monotonic(), context.progress
            if progress != last:
                last, since = progress, now
            stalls[0] = max(stalls[0], now - since)

    watcher = threading.Thread(target=watch)
    watcher.start()
    start = time.monotonic()
    try:
        result = cn.place_clutter(desks, LIBRARY, None, count=count, seed=seed, context=context,
                                  population=(4, 6), generations=(3, 4))
    finally:
        finished.set()
        watcher.join()
    return result, time.monotonic() - start, stalls[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--desks", type=int, default=10)
    parser.add_argument("--count", type=int, default=1000000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    desks = [box((2.0 * i, 0.0, 0.7), (2.0 * i + 1.2, 0.6, 0.75), name=f"desk{i}") for i in range(args.desks)]
    wholes = []
    count = args.count
    for label in ("asked", "what fits"):
        result, seconds, stall = run(desks, count, args.seed)
        phases = " ".join(f"{k} {v:.1f}" for k, v in sorted(result.timings.items()))
        print(f"{label:9s} count {count:>8d}: {len(result.placed):6d} placed in {seconds:6.1f} s ({phases}); "
              f"progress still for at most {stall:.1f} s")
        wholes.append(seconds)
        count = len(result.placed)
    print(f"RATIO {wholes[0] / wholes[1]:.2f} (the huge count's time over what fits)")


if __name__ == "__main__":
    main()
