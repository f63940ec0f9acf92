"""Cancelling a long call from another thread, as a UI cancel button does."""

from __future__ import annotations

import threading
import time
import types

import clutter_native as cn


def cancel_during(call, after=None, at_progress=None):
    """Runs call(ctx) while another thread cancels ctx `after` seconds in, or once its progress
    reaches `at_progress`. Returns outcome ("cancelled" or "returned normally"), progress (when
    cancel() came), latency (from cancel() to the call's end), into (seconds into the call) and
    cancelled (the context's flag). Fails when the call ended before the cancel."""
    ctx = cn.Context()
    cancelled_at, progress_at_cancel = [], []
    finished = threading.Event()

    def canceller():
        if at_progress is None:
            finished.wait(after)
        else:
            while not finished.is_set() and ctx.progress < at_progress:
                time.sleep(0.001)
        if not finished.is_set():
            progress_at_cancel.append(ctx.progress)
            cancelled_at.append(time.perf_counter())
            ctx.cancel()

    thread = threading.Thread(target=canceller, daemon=True)
    start = time.perf_counter()
    thread.start()
    outcome = None
    try:
        call(ctx)
        outcome = "returned normally"
    except cn.Cancelled:
        outcome = "cancelled"
    finally:
        ended = time.perf_counter()
        finished.set()
        thread.join(10)
    assert cancelled_at, f"the call ended ({outcome}) after {ended - start:.2f} s, before the cancel"
    return types.SimpleNamespace(outcome=outcome, progress=progress_at_cancel[0], latency=ended - cancelled_at[0],
                                 into=cancelled_at[0] - start, cancelled=ctx.cancelled)
