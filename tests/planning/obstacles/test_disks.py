"""Segment-versus-disk geometry and the Obstacles interface, against closed forms and direct
numpy computations written here."""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning.obstacles import disks as disk_geometry
from docopt_cli.planning.obstacles.base import BoxIndex, Obstacles
from docopt_cli.planning.obstacles.disks import DiskIndex, Disks, points_in_disks, segments_collide
from docopt_cli.planning.sampling.rrt import rrt_star
from tests.planning.common import GOAL, START, disks, paper_city


class GenericDisks(Obstacles):
    """Disks seen only through the five abstract methods of Obstacles, as a new obstacle type
    would be: widths, near_hull, entered and spatial_index are the generic defaults."""

    def __init__(self, d: Disks):
        self.d = d
        self.index = d.index

    def __len__(self):
        return len(self.d)

    def contains(self, points):
        return self.d.contains(points)

    def segments_blocked(self, a, b):
        return self.d.segments_blocked(a, b)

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
    from docopt_cli.planning.cities import planning_area

    area = planning_area(city, START, GOAL)
    r = rrt_star(START, GOAL, d, area, samples=250, rng=np.random.default_rng(1),
                 do_shortcut=True)
    g = rrt_star(START, GOAL, GenericDisks(d), area, samples=250, rng=np.random.default_rng(1),
                 do_shortcut=True)
    assert r.success and g.success and r.tree_size == g.tree_size
    np.testing.assert_allclose(g.waypoints, r.waypoints, rtol=0, atol=1e-6)
    assert g.length == pytest.approx(r.length, rel=1e-12)


# --- points and segments against disks -------------------------------------------------------


def test_points_in_disks_strictly_inside():
    # Unit disk at the origin and a disk of radius 2 at (10, 0): the centre is inside, a point
    # on the circle (and within the 1e-9 graze tolerance of it) is outside.
    c, r = np.array([[0.0, 0.0], [10.0, 0.0]]), np.array([1.0, 2.0])
    p = np.array([[0, 0], [1, 0], [0, -1], [0.999999, 0], [1 - 1e-12, 0], [12, 0], [10, 1.99],
                  [5, 5]], dtype=float)
    inside = points_in_disks(p, c, r)
    assert inside.shape == (len(p), 2)
    np.testing.assert_array_equal(inside, [[1, 0], [0, 0], [0, 0], [1, 0], [0, 0], [0, 0],
                                           [0, 1], [0, 0]])
    assert points_in_disks([0.5, 0.0], c, r).shape == (1, 2)


def test_segment_distances_closed_forms():
    from docopt_cli.planning.obstacles.disks import segment_distances

    c = np.array([[0.0, 3.0], [-4.0, 3.0], [13.0, -4.0], [5.0, 0.0]])
    d = segment_distances([0.0, 0.0], [10.0, 0.0], c)
    # perpendicular foot inside the segment: |y|; beyond an end: distance to that end; on it: 0
    np.testing.assert_allclose(d, [[3.0, 5.0, 5.0, 0.0]])
    z = segment_distances(np.array([[1.0, 1.0]]), np.array([[1.0, 1.0]]), c)  # a point
    np.testing.assert_allclose(z, [np.hypot(*(c - [1.0, 1.0]).T)])
    assert segment_distances(np.zeros((7, 2)), np.ones((7, 2)), c).shape == (7, 4)


@pytest.mark.parametrize("n_disks", [1, 40])  # 40 pads with far disks (same answers)
def test_segments_collide_edge_cases(n_disks):
    rng = np.random.default_rng(3)
    far = rng.uniform(1e4, 2e4, (n_disks - 1, 2))
    c = np.concatenate([[[0.0, 0.0]], far])
    r = np.concatenate([[10.0], np.full(n_disks - 1, 5.0)])
    cases = [
        ((-20, 10), (20, 10), False),        # tangent at (0, 10): grazing is free
        ((-20, 10 - 1e-6), (20, 10 - 1e-6), True),  # 1e-6 m inside: collides
        ((-20, 10 + 1e-6), (20, 10 + 1e-6), False),
        ((-20, 0), (20, 0), True),           # through the centre
        ((-20, 0), (-5, 0), True),           # ends inside the disk
        ((3, 4), (30, 40), True),            # starts inside
        ((1, 1), (2, 2), True),              # wholly inside
        ((10, 0), (30, 0), False),           # starts on the circle, leaves outward
        ((3, 3), (3, 3), True),              # zero length, inside
        ((10, 0), (10, 0), False),           # zero length, on the circle
        ((20, 20), (20, 20), False),         # zero length, outside
        ((-20, 11), (-11, 0), False),        # misses near the circle
        ((0, -30), (0, -10 - 1e-6), False),  # stops just short
        ((0, -30), (0, -10 + 1e-3), True),   # ends just inside
        ((6, 8), (8, 6), True),              # chord between two circle points (inside between)
    ]
    a = np.array([x[0] for x in cases], dtype=float)
    b = np.array([x[1] for x in cases], dtype=float)
    want = np.array([x[2] for x in cases])
    np.testing.assert_array_equal(segments_collide(a, b, c, r), want)
    np.testing.assert_array_equal(segments_collide(b, a, c, r), want)  # direction is irrelevant
    one = segments_collide(a[3], b[3], c, r)
    assert one.shape == (1,) and one[0]
    assert segments_collide(a, b, c[:0], r[:0]).tolist() == [False] * len(a)
    assert segments_collide(a[:0], b[:0], c, r).shape == (0,)
    d = Disks(c, r, np.arange(len(r)))
    index = DiskIndex(d)
    for (p, q, hit) in cases:
        p, q = np.array(p, float), np.array(q, float)
        assert index.segments_from_collide(p, q[None], math.hypot(*(q - p)))[0] == hit
        assert index.segments_collide(p[None], q[None])[0] == hit


def all_pairs_collide(a, b, centers, radii, block=200):
    """Direct reference, written out here: segment k collides when some centre lies closer
    than the radius to it (clamped projection onto the segment); also returns the smallest
    relative gap |distance - radius| / radius of each segment (to skip the ambiguous ones)."""
    hit = np.zeros(len(a), dtype=bool)
    gap = np.full(len(a), np.inf)
    for i in range(0, len(a), block):
        p, q = a[i:i + block, None, :], b[i:i + block, None, :]
        v = q - p
        w = centers[None] - p
        vv = (v * v).sum(-1)
        t = np.clip(np.divide((w * v).sum(-1), vv, out=np.zeros(w.shape[:2]), where=vv > 0), 0, 1)
        dist = np.linalg.norm(p + t[..., None] * v - centers[None], axis=-1)
        hit[i:i + block] = (dist < radii).any(axis=1)
        gap[i:i + block] = (np.abs(dist - radii) / radii).min(axis=1)
    return hit, gap


def test_windowed_broad_phase_equals_all_pairs(monkeypatch):
    # 2,000 disks as in the dense city and about 2,000 segments of every kind: long ones
    # across the city (many windows), short ones, axis-parallel ones, zero-length ones, and
    # chords that enter a disk by 0.1 % of its radius or miss it by as little (where a broad
    # phase that loses a cell shows).

    rng = np.random.default_rng(11)
    n = 2000
    centers = np.column_stack([rng.uniform(0, 10000, n), rng.uniform(0, 5000, n)])
    radii = rng.uniform(20, 80, n)
    segs = []
    a = rng.uniform((0, 0), (10000, 5000), (400, 2))
    segs.append((a, rng.uniform((0, 0), (10000, 5000), (400, 2))))  # long
    a = rng.uniform((-100, -100), (10100, 5100), (600, 2))
    segs.append((a, a + rng.uniform(-200, 200, (600, 2))))  # short
    a = rng.uniform((0, 0), (10000, 5000), (200, 2))
    step = rng.uniform(-3000, 3000, 200)
    segs.append((a, a + np.column_stack([step, np.zeros(200)])))  # horizontal
    segs.append((a, a + np.column_stack([np.zeros(200), step])))  # vertical
    p = rng.uniform((0, 0), (10000, 5000), (100, 2))
    segs.append((p, p.copy()))  # zero length
    k = rng.integers(0, n, 600)
    th = rng.uniform(0, 2 * np.pi, 600)
    depth = rng.choice([1 - 1e-3, 1 + 1e-3], 600)  # distance of the chord's line / radius
    normal = np.column_stack([np.cos(th), np.sin(th)])
    along = np.column_stack([-np.sin(th), np.cos(th)])
    half = rng.uniform(5, 600, 600)[:, None]
    mid = centers[k] + (depth * radii[k])[:, None] * normal
    segs.append((mid - half * along, mid + half * along))  # near-tangent chords
    a = np.concatenate([s[0] for s in segs])
    b = np.concatenate([s[1] for s in segs])

    calls = []
    windowed = disk_geometry._collide_windowed
    monkeypatch.setattr(disk_geometry, "_collide_windowed",
                        lambda *args: calls.append(1) or windowed(*args))
    got = segments_collide(a, b, centers, radii)
    got_chunked = segments_collide(a, b, centers, radii, chunk=997)
    assert len(calls) == 2  # the grid branch was taken
    want, gap = all_pairs_collide(a, b, centers, radii)
    clear = gap > 1e-7  # beyond the graze tolerance
    assert clear.sum() > 0.99 * len(a) and 0.2 < want.mean() < 0.9
    np.testing.assert_array_equal(got[clear], want[clear])
    np.testing.assert_array_equal(got_chunked, got)


def test_disk_index_and_generic_index_against_the_plain_functions():
    # The disks' DiskIndex (k-d tree on centres, matrix product from a shared origin) and the
    # generic BoxIndex (bounding boxes, subset, contains, segments_blocked) both answer as the
    # plain all-disk functions do.
    rng = np.random.default_rng(5)
    d = random_disks(rng, 300)
    fast, generic = d.spatial_index(), Obstacles.spatial_index(d)
    assert isinstance(fast, DiskIndex) and type(generic) is BoxIndex
    empty = d.subset(np.zeros(len(d), dtype=bool))
    assert DiskIndex(empty).point_free([1.0, 2.0]) and BoxIndex(empty).point_free([1.0, 2.0])
    for _ in range(250):
        o = rng.uniform(-50, 1050, 2)
        reach = float(rng.uniform(0, 150))
        dist = np.hypot(*(d.centers - o).T)
        meets = set(np.nonzero(dist < reach + d.radii)[0].tolist())
        assert meets <= set(fast.near(o, reach).tolist())
        assert meets <= set(generic.near(o, reach).tolist())
        free = not points_in_disks(o, d.centers, d.radii).any()
        assert fast.point_free(o) == generic.point_free(o) == free
        ends = o + reach * rng.uniform(-0.7, 0.7, (15, 2))
        want = segments_collide(np.broadcast_to(o, ends.shape), ends, d.centers, d.radii)
        np.testing.assert_array_equal(fast.segments_from_collide(o, ends, reach), want)
        np.testing.assert_array_equal(generic.segments_from_collide(o, ends, reach), want)
    a, b = rng.uniform(0, 1000, (200, 2)), rng.uniform(0, 1000, (200, 2))
    want = segments_collide(a, b, d.centers, d.radii)
    np.testing.assert_array_equal(fast.segments_collide(a, b), want)
    np.testing.assert_array_equal(generic.segments_collide(a, b), want)


def test_broad_phase_finds_chords_across_the_corners_of_its_cells(monkeypatch):
    # White-box case for the grid: its cells are 2 r_max wide from one cell below the lowest
    # point, so with r_max = 80 m and a point at the origin, disks centred at (80 + 320 i,
    # 80 + 320 j) fill cells exactly. A chord that clips a disk near 45 degrees crosses its
    # cell's corner for less than the sample spacing; the disk must still be found from the
    # neighbouring cells (registration with a margin).

    rng = np.random.default_rng(0)
    ii, jj = np.meshgrid(np.arange(1, 11), np.arange(1, 11))
    centers = np.column_stack([80 + 320.0 * ii.ravel(), 80 + 320.0 * jj.ravel()])
    radii = np.full(len(centers), 80.0)
    m = 3000
    k = rng.integers(0, len(centers), m)
    th = rng.choice([0.25, 0.75, 1.25, 1.75], m) * np.pi + rng.uniform(-0.2, 0.2, m)
    normal = np.column_stack([np.cos(th), np.sin(th)])
    along = np.column_stack([-np.sin(th), np.cos(th)])
    mid = centers[k] + (0.999 * radii[k])[:, None] * normal
    a = np.concatenate([[[0.0, 0.0]], mid - rng.uniform(5, 300, m)[:, None] * along])
    b = np.concatenate([[[0.0, 0.0]], mid + rng.uniform(5, 300, m)[:, None] * along])
    calls = []
    windowed = disk_geometry._collide_windowed
    monkeypatch.setattr(disk_geometry, "_collide_windowed",
                        lambda *args: calls.append(1) or windowed(*args))
    got = segments_collide(a, b, centers, radii)
    assert calls  # the grid branch was taken
    want, _ = all_pairs_collide(a, b, centers, radii)
    assert want[1:].all() and not want[0]
    np.testing.assert_array_equal(got, want)
