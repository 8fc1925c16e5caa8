"""Segment-versus-disk geometry and the Obstacles interface, against closed forms and direct
numpy computations written here."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning.geometry import (
    BoxIndex,
    DiskIndex,
    Disks,
    Obstacles,
    points_in_disks,
    segments_collide,
)
from docopt_cli.planning.rrt import rrt_star
from tests.planning.common import GOAL, START, disks, paper_city


class GenericDisks(Obstacles):
    """Disks seen only through the abstract methods of Obstacles, as a new obstacle type
    (polygons) would be: widths, near_hull and spatial_index are the generic defaults."""

    def __init__(self, d: Disks):
        self.d = d
        self.index = d.index

    def __len__(self):
        return len(self.d)

    def contains(self, points):
        return self.d.contains(points)

    def segments_blocked(self, a, b):
        return self.d.segments_blocked(a, b)

    def tangent_points(self, point):
        return self.d.tangent_points(point)

    def bitangents(self):
        return self.d.bitangents()

    def subset(self, mask):
        return GenericDisks(self.d.subset(mask))

    def bounds(self):
        return self.d.bounds()


def random_disks(rng, n, extent=1000.0, radius=(5.0, 40.0)):
    return Disks(rng.uniform(0, extent, (n, 2)), rng.uniform(*radius, n), np.arange(n))


# --- the interface ---------------------------------------------------------------------------


def test_disks_are_obstacles_and_delegate_to_the_plain_functions():
    rng = np.random.default_rng(0)
    d = random_disks(rng, 60)
    assert isinstance(d, Obstacles) and len(d) == 60
    p = rng.uniform(0, 1000, (300, 2))
    np.testing.assert_array_equal(d.contains(p), points_in_disks(p, d.centers, d.radii).any(1))
    a, b = rng.uniform(0, 1000, (300, 2)), rng.uniform(0, 1000, (300, 2))
    np.testing.assert_array_equal(d.segments_blocked(a, b),
                                  segments_collide(a, b, d.centers, d.radii))
    box = d.bounds()
    np.testing.assert_allclose(box[:, 2] - box[:, 0], 2 * d.radii)
    np.testing.assert_allclose(0.5 * (box[:, :2] + box[:, 2:]), d.centers)
    np.testing.assert_array_equal(d.widths(), 2 * d.radii)
    sub = d.subset(d.radii > 20)
    np.testing.assert_array_equal(sub.index, np.nonzero(d.radii > 20)[0])
    np.testing.assert_array_equal(d.subset(np.array([3, 7])).centers, d.centers[[3, 7]])


def test_tangent_points_touch_their_disks_at_right_angles():
    # A tangent from P touches the circle at T with (T - C) perpendicular to (T - P); two per
    # disk not containing P, none for the disk that contains it.
    d = disks((10, -10, 5), (20, 5, 3), (-12, -9, 4), (1, 1, 2))  # the last contains P
    p = np.array([1.5, 1.0])
    pts, owner, angle = d.tangent_points(p)
    assert sorted(owner.tolist()) == [0, 0, 1, 1, 2, 2]
    c, r = d.centers[owner], d.radii[owner]
    np.testing.assert_allclose(np.hypot(*(pts - c).T), r, rtol=1e-12)
    np.testing.assert_allclose(((pts - c) * (pts - p)).sum(1), 0, atol=1e-9)
    np.testing.assert_allclose(pts, c + r[:, None] * np.column_stack([np.cos(angle),
                                                                     np.sin(angle)]))
    assert np.all((angle >= 0) & (angle < 2 * math.pi))


def test_bitangents_touch_both_disks():
    # A bitangent's line lies at distance r_i from centre i and r_j from centre j, touching
    # at its ends. Disjoint pair: 4 (2 outer, 2 inner); overlapping pair: the 2 outer ones.
    d = disks((0, 0, 5), (20, 3, 3), (4, 1, 3))
    p, q, i, j, ai, aj = d.bitangents()
    pairs = sorted(zip(i.tolist(), j.tolist()))
    assert pairs.count((0, 1)) == 4 and pairs.count((1, 2)) == 4 and pairs.count((0, 2)) == 2
    for end, k, ang in ((p, i, ai), (q, j, aj)):
        np.testing.assert_allclose(np.hypot(*(end - d.centers[k]).T), d.radii[k], rtol=1e-12)
        np.testing.assert_allclose(end, d.centers[k] + d.radii[k, None] * np.column_stack(
            [np.cos(ang), np.sin(ang)]), atol=1e-9)
    u = (q - p) / np.hypot(*(q - p).T)[:, None]
    for k, rk in ((i, d.radii[i]), (j, d.radii[j])):
        cp = d.centers[k] - p
        cross = np.abs(u[:, 0] * cp[:, 1] - u[:, 1] * cp[:, 0])
        np.testing.assert_allclose(cross, rk, rtol=1e-9)


def test_generic_index_agrees_with_the_disk_index():
    # The generic BoxIndex (bounding boxes, subset, contains, segments_blocked) answers as the
    # disks' own DiskIndex (k-d tree on centres, matrix product) does.
    rng = np.random.default_rng(1)
    d = random_disks(rng, 200)
    fast, generic = d.spatial_index(), Obstacles.spatial_index(d)
    assert isinstance(fast, DiskIndex) and type(generic) is BoxIndex
    for _ in range(200):
        o = rng.uniform(0, 1000, 2)
        ends = o + rng.uniform(-80, 80, (20, 2))
        reach = float(np.hypot(*(ends - o).T).max())
        assert fast.point_free(o) == generic.point_free(o) == (not d.contains(o)[0])
        want = d.segments_blocked(np.broadcast_to(o, ends.shape), ends)
        np.testing.assert_array_equal(fast.segments_from_collide(o, ends, reach), want)
        np.testing.assert_array_equal(generic.segments_from_collide(o, ends, reach), want)
    a, b = rng.uniform(0, 1000, (100, 2)), rng.uniform(0, 1000, (100, 2))
    np.testing.assert_array_equal(fast.segments_collide(a, b), d.segments_blocked(a, b))
    np.testing.assert_array_equal(generic.segments_collide(a, b), d.segments_blocked(a, b))


def test_near_hull_keeps_every_disk_that_meets_the_hull():
    # Reference: a disk meets the convex polygon iff its centre is inside or within r of an
    # edge (computed here); the generic default may keep more, never fewer.
    rng = np.random.default_rng(2)
    d = random_disks(rng, 400)
    path = np.array([[100.0, 100.0], [400.0, 250.0], [600.0, 200.0], [900.0, 800.0]])
    from scipy.spatial import ConvexHull

    hull = path[ConvexHull(path).vertices]
    a, b = hull, np.roll(hull, -1, axis=0)
    ab = b - a
    t = np.clip((((d.centers[:, None] - a) * ab).sum(-1) / (ab * ab).sum(-1)), 0, 1)
    dist = np.hypot(*(d.centers[:, None] - (a + t[..., None] * ab)).transpose(2, 0, 1)).min(1)
    ca = d.centers[:, None] - a
    cross = ab[:, 0] * ca[..., 1] - ab[:, 1] * ca[..., 0]
    inside = np.all(cross > 0, axis=1) | np.all(cross < 0, axis=1)
    meets = set(np.nonzero(inside | (dist < d.radii))[0].tolist())
    exact = set(d.near_hull(path).index.tolist())
    assert meets <= exact and len(exact - meets) <= 2  # 1e-6 m slack at the boundary
    assert meets <= set(Obstacles.near_hull(d, path).index.tolist())


def test_rrt_star_through_the_generic_interface_finds_the_same_path():
    # The planner asks nothing of Disks beyond Obstacles: with only the abstract methods (and
    # the generic defaults) it takes the same decisions. On the paper city the steering
    # distance is the diagonal's tenth, so the default width does not enter.
    city, d = paper_city(1)
    from docopt_cli.planning.city import planning_area

    area = planning_area(city, START, GOAL)
    r = rrt_star(START, GOAL, d, area, samples=250, rng=np.random.default_rng(1),
                 do_shortcut=True)
    g = rrt_star(START, GOAL, GenericDisks(d), area, samples=250, rng=np.random.default_rng(1),
                 do_shortcut=True)
    assert r.success and g.success and r.tree_size == g.tree_size
    np.testing.assert_allclose(g.waypoints, r.waypoints, rtol=0, atol=1e-6)
    assert g.length == pytest.approx(r.length, rel=1e-12)
