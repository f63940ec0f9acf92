"""Context: progress, cancellation (before and during a call, from another thread), the GIL."""

from __future__ import annotations

import threading

import pytest

import clutter_native as cn
from cancel_check import cancel_during
from clutter_meshes import BOX_TOP, box, grid
from gil_check import assert_releases_gil

# Upper bound on the time from Context.cancel() to Cancelled reaching the caller. A UI cancel
# button should take effect well within this even on a loaded two-core machine.
CANCEL_LATENCY = 0.5


@pytest.fixture(scope="module")
def big_grid():
    """A 1000 x 1000 grid of quads: one region of a million polygons."""
    return grid(1000, name="floor")


def test_cancelled_is_an_exception_but_not_a_value_error():
    assert issubclass(cn.Cancelled, Exception)
    assert not issubclass(cn.Cancelled, ValueError)
    assert not issubclass(cn.Cancelled, RuntimeError)


def test_fresh_context_state():
    ctx = cn.Context()
    assert ctx.cancelled is False
    assert ctx.progress == 0.0
    ctx.cancel()
    assert ctx.cancelled is True
    ctx.cancel()  # idempotent
    assert ctx.cancelled is True


def test_progress_reaches_one_after_a_call():
    ctx = cn.Context()
    result = cn.analyse_scene([box(name="cube")], context=ctx)
    assert ctx.progress == 1.0
    assert ctx.cancelled is False
    assert [r.id for r in result.regions] == [("cube", BOX_TOP)]


def test_context_may_be_passed_as_none():
    assert len(cn.analyse_scene([box(name="cube")], context=None).regions) == 1


def test_context_cancelled_before_the_call_raises_cancelled():
    ctx = cn.Context()
    ctx.cancel()
    # Cancelled, which an `except ValueError` around bad input would not swallow.
    with pytest.raises(cn.Cancelled, match="cancel"):
        cn.analyse_scene([box(name="cube")], context=ctx)
    # A new context works normally afterwards.
    fresh = cn.Context()
    assert len(cn.analyse_scene([box(name="cube")], context=fresh).regions) == 1
    assert fresh.progress == 1.0


def test_bad_input_wins_over_a_cancelled_context():
    ctx = cn.Context()
    ctx.cancel()
    with pytest.raises(ValueError, match="phi_degrees"):
        cn.analyse_scene([box(name="cube")], phi_degrees=0, context=ctx)


@pytest.mark.threads
@pytest.mark.parametrize("when", ["after 0.3 s", "at progress 0.3", "at progress 0.5"])
def test_cancel_from_another_thread_during_a_long_call(big_grid, when):
    level = None if when == "after 0.3 s" else float(when.split()[-1])
    run = cancel_during(lambda ctx: cn.analyse_scene([big_grid], visibility_rays=256, context=ctx),
                        after=0.3, at_progress=level)
    assert run.outcome == "cancelled"
    assert run.cancelled
    assert run.latency < CANCEL_LATENCY, (
        f"Cancelled arrived {run.latency:.2f} s after cancel() (cancelled {when}, "
        f"{run.into:.2f} s into the call, progress then {run.progress})"
    )


@pytest.mark.threads
def test_gil_is_released_during_analyse_scene():
    scene = [grid(300, name="floor")]
    result = assert_releases_gil(lambda: cn.analyse_scene(scene, visibility_rays=64))
    assert len(result.regions) == 1


@pytest.mark.threads
def test_concurrent_calls_agree_with_a_sequential_one():
    def scene():
        return [
            box((0, 0, 0), (1, 1, 0.5), name="table"),
            box((-0.2, -1, 1.0), (0.6, 2, 1.05), name="plate"),
            grid(40, name="rug", z=0.01, size=0.5),
        ]

    def summary(result):
        return [(r.id, r.area, r.visibility, r.clearance, r.weight) for r in result.regions]

    expected = summary(cn.analyse_scene(scene(), visibility_rays=64, seed=5))
    results = [None] * 4
    errors = []

    def work(i):
        try:
            results[i] = summary(cn.analyse_scene(scene(), visibility_rays=64, seed=5, context=cn.Context()))
        except BaseException as exc:  # reported below, not lost in the thread
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(30)
    assert not errors, errors
    assert results == [expected] * 4
