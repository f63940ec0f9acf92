"""Checks that a native call releases the GIL: a pure-Python thread keeps ticking through it."""

from __future__ import annotations

import threading
import time


def assert_releases_gil(call, shortest=0.05):
    """Runs ``call()`` beside a ticking Python thread and returns its result."""
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            sum(range(200))  # pure Python work: needs the GIL

    thread = threading.Thread(target=ticker, daemon=True)
    thread.start()
    time.sleep(0.05)
    start = time.perf_counter()
    result = call()
    end = time.perf_counter()
    stop.set()
    thread.join(5)

    duration = end - start
    assert duration > shortest, "the call was too short to tell"
    # The other thread keeps running through the middle of the call, not just at its edges
    # (where the interpreter may switch threads before the native code takes over).
    middle = [t for t in ticks if start + 0.25 * duration < t < end - 0.25 * duration]
    assert len(middle) > 20, f"only {len(middle)} ticks of another thread mid-way through a {duration:.2f} s call"
    inside = [start] + [t for t in ticks if start < t < end] + [end]
    largest_gap = max(b - a for a, b in zip(inside, inside[1:]))
    assert largest_gap < 0.5 * duration, f"another thread stalled {largest_gap:.2f} s of a {duration:.2f} s call"
    return result
