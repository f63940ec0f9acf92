"""allocate_counts, allocate_volume and hemisphere_spiral."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import clutter_native as cn
from conftest import MODULE_DIR


def check_counts(weights, total):
    """Calls allocate_counts and checks the largest-remainder contract; returns the shares."""
    shares = cn.allocate_counts(weights, total)
    w = np.asarray(weights, dtype=np.float64)
    assert isinstance(shares, np.ndarray)
    assert shares.dtype == np.int64 and shares.shape == w.shape
    assert int(shares.sum()) == total  # exactly, as Python ints
    assert np.all(shares >= 0)
    assert np.all(shares[w == 0] == 0)
    if total > 0:
        scaled = w / w.max()  # so that the reference sum cannot overflow
        exact = total * (scaled / scaled.sum())
        # Each share is the floor or the ceiling of its exact share.
        assert np.all(np.abs(shares - exact) < 1.0 + 1e-9 * total), (shares, exact)
    return shares


# --- allocate_counts --------------------------------------------------------------------------


def test_three_equal_weights_into_ten():
    shares = check_counts([1, 1, 1], 10)
    assert sorted(shares.tolist()) == [3, 3, 4]
    assert shares.tolist() == [4, 3, 3]  # ties go to the lower index


@pytest.mark.parametrize(
    "weights, total, expected",
    [
        ([1, 2, 3, 4], 10, [1, 2, 3, 4]),
        ([1, 2, 3, 4], 20, [2, 4, 6, 8]),
        ([1, 1], 1, [1, 0]),
        ([0.5], 7, [7]),
        ([3, 1], 3, [2, 1]),  # exact 2.25 and 0.75: the larger remainder gets the unit
        ([1, 0, 1], 2, [1, 0, 1]),
        ([0, 0, 5], 9, [0, 0, 9]),
        ([1, 0, 0, 3], 8, [2, 0, 0, 6]),
    ],
)
def test_known_splits(weights, total, expected):
    assert check_counts(weights, total).tolist() == expected


@pytest.mark.parametrize("total", [0, 1, 7, 999, 10**6, 10**9 + 7, 2**52 + 3])
@pytest.mark.parametrize("seed", [0, 1])
def test_many_random_weights_sum_exactly(total, seed):
    rng = np.random.default_rng(seed)
    weights = rng.random(5000) ** 3 * 1000.0
    weights[rng.random(5000) < 0.1] = 0.0  # some zeros among them
    check_counts(weights, total)


def test_awkward_weights():
    check_counts([1e-300, 1.0, 1e-300], 5)
    check_counts([1e-320, 1e-320, 1e-320], 10)  # subnormal
    check_counts([0.1] * 10, 1)
    check_counts([1 / 3, 2 / 3, 1 / 7, 1 / 11], 1000003)
    check_counts(np.full(10000, 1.0), 9999)  # fewer items than regions
    check_counts(np.full(7, 1e12), 10**15 + 1)


def test_huge_finite_weights_are_still_proportional_counts():
    # The weights are finite but their sum overflows a double; the split must not degrade.
    assert check_counts([1e308, 1e308, 1e307], 10).tolist() == [5, 5, 0]


def test_huge_finite_weights_are_still_proportional_volume():
    shares = cn.allocate_volume([1e308, 1e308], 1.0)
    np.testing.assert_allclose(shares, [0.5, 0.5], rtol=1e-12)


def test_largest_exact_total_is_two_to_the_53():
    total = 2**53
    shares = cn.allocate_counts([1.0, 1.0, 2.0], total)
    assert sum(int(s) for s in shares) == total
    assert [int(s) for s in shares] == [total // 4, total // 4, total // 2]


@pytest.mark.parametrize("total", [2**53 + 1, 2**62, 2**63 - 1])
def test_totals_a_double_cannot_split_exactly_are_rejected(total):
    # Run in a child process: a wrong conversion here can make the call loop for ages.
    code = textwrap.dedent(
        f"""
        import sys
        sys.path.insert(0, {MODULE_DIR!r})
        import clutter_native as cn
        try:
            cn.allocate_counts([1.0, 1.0, 2.0], {total})
        except ValueError as e:
            print("ValueError:", e)
        """
    )
    try:
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=5)
    except subprocess.TimeoutExpired:
        pytest.fail(f"allocate_counts([1, 1, 2], {total}) did not return within 5 s", pytrace=False)
    assert proc.returncode == 0, proc.stderr
    assert "ValueError" in proc.stdout and "2^53" in proc.stdout, proc.stdout


def test_zero_total_and_empty_weights():
    assert check_counts([0, 0, 0], 0).tolist() == [0, 0, 0]
    assert check_counts([1, 2], 0).tolist() == [0, 0]
    empty = cn.allocate_counts([], 0)
    assert empty.shape == (0,) and empty.dtype == np.int64
    empty = cn.allocate_counts(np.zeros(0), 0)
    assert empty.shape == (0,)


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.int32, np.int64, np.uint8, np.uint64])
def test_weight_dtypes(dtype):
    assert check_counts(np.array([1, 1, 2], dtype=dtype), 8).tolist() == [2, 2, 4]


def test_proportional_for_large_totals():
    weights = np.array([1.0, 2.0, 3.0, 4.0])
    shares = check_counts(weights, 10**12)
    np.testing.assert_array_equal(shares, [10**11, 2 * 10**11, 3 * 10**11, 4 * 10**11])


# --- allocate_volume --------------------------------------------------------------------------


@pytest.mark.parametrize("total", [0.0, 1.0, 1e-9, 3.7, 1e6, 1e300])
@pytest.mark.parametrize("seed", [0, 1])
def test_allocate_volume_sums_to_total(total, seed):
    rng = np.random.default_rng(seed)
    weights = rng.random(3000) ** 2
    weights[::7] = 0.0
    shares = cn.allocate_volume(weights, total)
    assert isinstance(shares, np.ndarray)
    assert shares.dtype == np.float64 and shares.shape == weights.shape
    assert np.all(shares >= 0)
    assert np.all(shares[weights == 0] == 0)
    assert abs(float(np.sum(shares)) - total) <= 1e-9 * total
    if total > 0:
        np.testing.assert_allclose(shares, total * weights / weights.sum(), rtol=1e-9, atol=1e-12 * total)


def test_allocate_volume_simple():
    np.testing.assert_allclose(cn.allocate_volume([1, 1, 2], 2.0), [0.5, 0.5, 1.0], rtol=1e-15)
    np.testing.assert_allclose(cn.allocate_volume([1, 1, 1], 1.0).sum(), 1.0, rtol=1e-15)
    np.testing.assert_array_equal(cn.allocate_volume([0, 0], 0.0), [0.0, 0.0])
    assert cn.allocate_volume([], 0.0).shape == (0,)


# --- hemisphere_spiral -----------------------------------------------------------------------


@pytest.mark.parametrize("count", [1, 2, 16, 64, 257, 10000])
def test_hemisphere_spiral_points_are_unit_and_upper(count):
    points = cn.hemisphere_spiral(count)
    assert isinstance(points, np.ndarray)
    assert points.dtype == np.float64 and points.shape == (count, 3)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 1.0, atol=1e-12)
    assert np.all(points[:, 2] >= 0)
    assert len(np.unique(np.round(points, 12), axis=0)) == count


def test_hemisphere_spiral_covers_the_hemisphere_evenly():
    points = cn.hemisphere_spiral(4000)
    # Equal-area bands: z is uniform on [0, 1]; the azimuths are spread all round.
    assert np.mean(points[:, 2]) == pytest.approx(0.5, abs=0.01)
    np.testing.assert_allclose(points[:, :2].mean(axis=0), [0.0, 0.0], atol=0.02)
    np.testing.assert_array_equal(cn.hemisphere_spiral(50), cn.hemisphere_spiral(50))


def test_hemisphere_spiral_zero():
    points = cn.hemisphere_spiral(0)
    assert points.shape == (0, 3) and points.dtype == np.float64


def test_hemisphere_spiral_rejects_negative_count():
    with pytest.raises(ValueError, match="count"):
        cn.hemisphere_spiral(-1)
