"""The compiled segment test through the disks' grid (planning/_segments_numba.py): the same
answers as the numpy walk and as a brute force over every disk (tests/brute_planning.py's
clamped projection, no package code), on random cities and on the cases a grid walk gets
wrong (segments leaving or missing the grid, axis-parallel, of zero length, grazing); and when
``Disks.segments_blocked`` uses it."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from docopt_cli.planning.obstacles import disks as disk_geometry
from docopt_cli.planning.obstacles.disks import Disks, collision_limit, walk_blocked
from tests.brute_planning import _point_segment_distance

pytest.importorskip("numba")
from docopt_cli.planning.obstacles import _segments_numba as kernel


def brute_blocked(a, b, centers, radii):
    """Whether each segment comes closer to a centre than its disk's limit (every disk)."""
    lim = np.maximum(collision_limit(np.asarray(radii)), 0.0)
    out = np.zeros(len(a), dtype=bool)
    for k in range(0, len(a), 100):
        d = _point_segment_distance(centers[None, :, :], a[k:k + 100, None, :],
                                    b[k:k + 100, None, :])
        out[k:k + 100] = (d < lim[None, :]).any(axis=1)
    return out


def random_case(rng, n, m, spread):
    centers = rng.uniform(0.0, 5000.0, (n, 2))
    radii = rng.uniform(5.0, 80.0, n)
    a = rng.uniform(-800.0, 5800.0, (m, 2))
    b = a + rng.normal(0.0, spread, (m, 2))
    return Disks(centers, radii, np.arange(n)), a, b


@pytest.mark.parametrize("seed", range(6))
def test_compiled_walk_and_brute_force_agree_on_random_cities(seed):
    rng = np.random.default_rng(seed)
    d, a, b = random_case(rng, int(rng.integers(50, 3000)), 1500,
                          float(rng.choice([20.0, 300.0, 3000.0])))
    b[:40] = a[:40]  # zero length
    b[40:80, 1] = a[40:80, 1]  # horizontal
    b[80:120, 0] = a[80:120, 0]  # vertical
    got = kernel.segments_blocked(d.grid, a, b, d.centers, collision_limit(d.radii))
    walk = walk_blocked(d.grid, a, b, d.centers, collision_limit(d.radii))
    brute = brute_blocked(a, b, d.centers, d.radii)
    np.testing.assert_array_equal(got, brute)
    np.testing.assert_array_equal(walk, brute)
    assert 0.05 < got.mean() < 0.95  # both answers occur


def test_segments_outside_crossing_and_grazing():
    # One disk at the origin, radius 10: a segment missing the grid's box, one entering it
    # from far away, one ending inside the disk, tangent lines just outside and just inside
    # the limit, and a segment on the grid's edge.
    d = Disks(np.array([[0.0, 0.0]]), np.array([10.0]), np.arange(1))
    lim = float(collision_limit(d.radii)[0])
    a = np.array([[1e5, 1e5], [-1e5, 0.0], [50.0, 0.0], [-50.0, lim + 1e-7],
                  [-50.0, lim - 1e-7], [-40.0, 30.0], [-1e5, -1e5]])
    b = np.array([[2e5, 1e5], [1e5, 0.0], [5.0, 0.0], [50.0, lim + 1e-7],
                  [50.0, lim - 1e-7], [40.0, 30.0], [1e5, 1e5]])
    want = [False, True, True, False, True, False, True]
    got = kernel.segments_blocked(d.grid, a, b, d.centers, collision_limit(d.radii))
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(brute_blocked(a, b, d.centers, d.radii), want)


def test_long_segments_past_small_disks_in_cell_corners():
    # One large disk far off sets the cell size (twice the largest radius), so that the small
    # ones each sit in one or two cells; long segments cross many cell corners, where a walk
    # that samples too sparsely (every 1.5 h, or in rare cases every h, instead of h/2)
    # misses a disk registered in a cell it only clips.
    rng = np.random.default_rng(0)
    centers = np.vstack([rng.uniform(0.0, 3000.0, (1000, 2)), [[-3000.0, -3000.0]]])
    radii = np.append(np.full(1000, 3.0), 150.0)
    d = Disks(centers, radii, np.arange(len(radii)))
    a = rng.uniform(0.0, 3000.0, (20000, 2))
    b = a + rng.normal(0.0, 1000.0, (20000, 2))
    got = kernel.segments_blocked(d.grid, a, b, d.centers, collision_limit(d.radii))
    np.testing.assert_array_equal(got, brute_blocked(a, b, d.centers, d.radii))


def test_disks_use_the_compiled_test_for_many_segments(monkeypatch):
    rng = np.random.default_rng(7)
    d, a, b = random_case(rng, 3000, 3000, 300.0)
    calls = []
    original = kernel.segments_blocked

    def spy(*args):
        calls.append(len(args[1]))
        return original(*args)
    monkeypatch.setattr(kernel, "segments_blocked", spy)
    brute = brute_blocked(a, b, d.centers, d.radii)
    np.testing.assert_array_equal(d.segments_blocked(a, b), brute)
    assert calls == [3000]
    monkeypatch.setattr(disk_geometry, "SEGMENT_KERNEL", "numpy")
    np.testing.assert_array_equal(d.segments_blocked(a, b), brute)
    assert calls == [3000]
    monkeypatch.setattr(disk_geometry, "SEGMENT_KERNEL", "fast")
    with pytest.raises(ValueError, match="SEGMENT_KERNEL"):
        d.segments_blocked(a, b)


def test_auto_loads_the_kernel_only_for_large_calls(monkeypatch):
    # Before the module is imported, "auto" keeps small calls on numpy (no numba import for a
    # small plan); once imported, every call through the grid uses it.
    import docopt_cli.planning.obstacles as package

    monkeypatch.delitem(sys.modules, "docopt_cli.planning.obstacles._segments_numba")
    monkeypatch.delattr(package, "_segments_numba")
    assert disk_geometry.segment_kernel(disk_geometry.KERNEL_MIN_SEGMENTS - 1) is None
    assert "docopt_cli.planning.obstacles._segments_numba" not in sys.modules
    module = disk_geometry.segment_kernel(disk_geometry.KERNEL_MIN_SEGMENTS)
    assert module is not None and module.AVAILABLE
    assert disk_geometry.segment_kernel(1) is module
