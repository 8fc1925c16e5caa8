"""Gaps of the exact disk planner found by a mutation audit: its ellipse pruning bounds, starts
and goals close to a large disk, and the penetration of every planner's path into every disk.

The references here are independent of the package: a tangent graph built from scratch in this
file (point-to-circle tangents and the four bitangents of every pair, by the textbook
construction; arcs tested by dense sampling of each circle; scipy's Dijkstra), closed forms
for one disk, and a segment-to-disk distance written out below (clamped projection).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from docopt_cli.planning import exact
from docopt_cli.planning.costs import GraphCosts
from docopt_cli.planning.exact import _tangent_numba, tangent, visibility_path
from docopt_cli.planning.exact.disks import _Relaxation
from docopt_cli.planning.obstacles.disks import Disks
from docopt_cli.planning.sampling.rrt import rrt_star

TWO_PI = 2.0 * math.pi
needs_numba = pytest.mark.skipif(not _tangent_numba.AVAILABLE, reason="numba is not installed")


# --------------------------------------------------------------------------- references


def _u(a):
    return np.array([math.cos(a), math.sin(a)])


def segment_disk_distance(a, b, c):
    """Distance [m] from centre ``c`` to the closed segment ``a``-``b`` (clamped projection)."""
    ab = b - a
    den = float(ab @ ab)
    t = 0.0 if den == 0.0 else min(1.0, max(0.0, float((c - a) @ ab) / den))
    return float(np.hypot(*(a + t * ab - c)))


def segment_disk_distances(a, b, centers):
    """Distances [m] from each centre (m, 2) to each closed segment ``a[k]``-``b[k]`` (n, 2):
    shape (n, m), the same clamped projection, vectorized."""
    ab = (b - a)[:, None, :]
    ac = centers[None, :, :] - a[:, None, :]
    num = np.sum(ac * ab, axis=-1)
    den = np.broadcast_to(np.sum(ab * ab, axis=-1), num.shape)
    t = np.clip(np.divide(num, den, out=np.zeros(num.shape), where=den > 0), 0.0, 1.0)
    return np.hypot(*np.moveaxis(ac - t[..., None] * ab, -1, 0))


def penetration(waypoints, centers, radii):
    """Largest depth [m] by which the polyline enters any disk (0 when it stays out)."""
    wp = np.asarray(waypoints, float)
    d = segment_disk_distances(wp[:-1], wp[1:], np.asarray(centers, float))
    return max(0.0, float(np.max(np.asarray(radii)[None, :] - d)))


def tangent_graph(s, g, centers, radii, tol=1e-7):
    """Nodes, segment edges and arc edges of the tangent graph among the disks, built from the
    textbook construction: the tangent points from ``s`` and ``g`` to each circle (``cos a =
    r / d`` about the direction to the point; a point on a circle is a node of it), the outer
    bitangents (normal ``n`` with ``(c_j - c_i) . n = r_i - r_j``, touching at ``c + r n``) and
    the inner ones (``(c_j - c_i) . n = r_i + r_j``, touching at ``c_i + r_i n`` and ``c_j - r_j
    n``). A segment is kept when every centre is at least ``r - tol`` from it; an arc between
    angularly consecutive nodes of a circle when no sample of the circle inside it (every 1e-4
    rad) lies inside another disk."""
    m = len(radii)
    xy, circle, angle = [np.asarray(s, float), np.asarray(g, float)], [-1, -1], [0.0, 0.0]
    segments = []

    def node(p, k, a):
        xy.append(np.asarray(p, float))
        circle.append(k)
        angle.append(a % TWO_PI)
        return len(xy) - 1

    for pid, p in ((0, xy[0]), (1, xy[1])):
        for k in range(m):
            v = p - centers[k]
            d = float(np.hypot(*v))
            phi = math.atan2(v[1], v[0])
            if d <= radii[k] * (1 + 1e-12):
                segments.append((pid, node(p, k, phi)))  # on the circle: a node of it
                continue
            half = math.acos(radii[k] / d)
            for sgn in (1, -1):
                a = phi + sgn * half
                segments.append((pid, node(centers[k] + radii[k] * _u(a), k, a)))
    segments.append((0, 1))
    for i in range(m):
        for j in range(i + 1, m):
            v = centers[j] - centers[i]
            d = float(np.hypot(*v))
            theta = math.atan2(v[1], v[0])
            if d > abs(radii[i] - radii[j]):
                b = math.acos((radii[i] - radii[j]) / d)
                for sgn in (1, -1):
                    n = theta + sgn * b
                    segments.append((node(centers[i] + radii[i] * _u(n), i, n),
                                     node(centers[j] + radii[j] * _u(n), j, n)))
            if d > radii[i] + radii[j]:
                b = math.acos((radii[i] + radii[j]) / d)
                for sgn in (1, -1):
                    n = theta + sgn * b
                    segments.append((node(centers[i] + radii[i] * _u(n), i, n),
                                     node(centers[j] - radii[j] * _u(n), j, n + math.pi)))
    xy = np.array(xy)
    circle = np.array(circle)
    angle = np.array(angle)
    ia, ib = np.array(segments).T
    ok = np.all(segment_disk_distances(xy[ia], xy[ib], centers) >= radii[None, :] - tol, axis=1)
    free = [(int(a), int(b)) for a, b in zip(ia[ok], ib[ok])]
    arcs = []
    n_t = 62832  # samples of each circle (every 1e-4 rad)
    t = np.arange(n_t) * (TWO_PI / n_t)
    for k in range(m):
        on = np.nonzero(circle == k)[0]
        if len(on) < 2:
            continue
        pts = centers[k] + radii[k] * np.column_stack([np.cos(t), np.sin(t)])
        bad = np.zeros(n_t, bool)
        for j in range(m):
            if j != k:
                bad |= np.hypot(*(pts - centers[j]).T) < radii[j] - tol
        cum = np.concatenate([[0], np.cumsum(np.concatenate([bad, bad]))])
        order = on[np.argsort(angle[on])]
        for a, b in zip(order, np.roll(order, -1)):
            lo, width = angle[a], (angle[b] - angle[a]) % TWO_PI
            i0 = math.ceil(lo / (TWO_PI / n_t))
            i1 = math.floor((lo + width) / (TWO_PI / n_t))
            inside = cum[min(i1 + 1, 2 * n_t)] - cum[min(i0, 2 * n_t)] if i1 >= i0 else 0
            ends = centers[k] + radii[k] * np.array([_u(lo), _u(lo + width)])
            ends_bad = any(np.hypot(*(e - centers[j])) < radii[j] - tol
                           for e in ends for j in range(m) if j != k)
            if not inside and not ends_bad:
                arcs.append((a, b, radii[k] * width))
    return xy, free, arcs


def brute_shortest(s, g, centers, radii):
    """The shortest length [m] through :func:`tangent_graph` (inf when unreachable)."""
    key = (tuple(np.ravel(s)), tuple(np.ravel(g)), np.asarray(centers).tobytes(),
           np.asarray(radii).tobytes())
    if key not in _BRUTE:
        _BRUTE[key] = _brute_shortest(s, g, centers, radii)
    return _BRUTE[key]


_BRUTE: dict = {}


def _brute_shortest(s, g, centers, radii):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    xy, segs, arcs = tangent_graph(s, g, centers, radii)
    n = len(xy)
    rows = [a for a, _ in segs] + [a for a, _, _ in arcs]
    cols = [b for _, b in segs] + [b for _, b, _ in arcs]
    w = [float(np.hypot(*(xy[a] - xy[b]))) for a, b in segs] + [w for _, _, w in arcs]
    w = np.maximum(np.array(w), 1e-300)  # zero-length edges stay edges
    graph = coo_matrix((w, (rows, cols)), shape=(n, n)).tocsr()
    return float(dijkstra(graph, directed=False, indices=0)[1])


def _disks(rows):
    a = np.array(rows, float).reshape(-1, 3)
    return Disks(a[:, :2].copy(), a[:, 2].copy(), np.arange(len(a)))


# --------------------------------------------------------------------------- ends near a disk


def _one_disk_closed_form(ds, dg, r, between):
    """Shortest path round one disk of radius ``r`` between points at ``ds`` and ``dg`` from
    its centre seen ``between`` [rad] apart from it: two tangents and the arc between them."""
    arc = between - math.acos(r / ds) - math.acos(r / dg)
    if arc <= 0:
        return None  # the straight line is free
    return math.sqrt(ds * ds - r * r) + math.sqrt(dg * dg - r * r) + r * arc


PLANNERS = ["relaxation", pytest.param("compiled", marks=needs_numba)]


@pytest.mark.parametrize("kernel", PLANNERS)
@pytest.mark.parametrize("gap", [0.0, 1e-9, 1e-6, 1e-3, 0.5])
def test_start_just_off_a_large_disk_matches_the_closed_form(kernel, gap, monkeypatch):
    monkeypatch.setattr(exact, "EXACT_KERNEL", kernel)
    r = 2000.0
    d = _disks([(0.0, 0.0, r)])
    ds, dg, between = r + gap, 3500.0, math.radians(170.0)
    s = ds * _u(-math.pi / 2)
    g = dg * _u(-math.pi / 2 + between)
    expected = _one_disk_closed_form(ds, dg, r, between)
    res = visibility_path(s, g, d)
    assert res.success, res.message
    # A start within the graze tolerance (1e-9 relative) counts as on the circle: the length
    # then differs from the closed form by at most that gap.
    assert res.optimal_length == pytest.approx(expected, rel=1e-9, abs=2 * gap + 1e-6)
    assert penetration(res.waypoints, d.centers, d.radii) <= 1e-6
    assert np.allclose(res.waypoints[0], s) and np.allclose(res.waypoints[-1], g)


def _scene(seed, gap_s, gap_g):
    """A large disk, a second one, small disks about them, and a start and goal ``gap_s`` and
    ``gap_g`` [m] off the large disks at random angles, outside every disk."""
    rng = np.random.default_rng(seed)
    big = [(0.0, 0.0, rng.uniform(400, 900)), (rng.uniform(1800, 2600), rng.uniform(-600, 600),
                                                rng.uniform(300, 700))]
    rows = list(big)
    while len(rows) < 9:
        c = rng.uniform((-1200, -1200), (3500, 1200))
        r = rng.uniform(30, 150)
        # Apart from the others by at least 2 m, or overlapping by at least 2 m: the arc test
        # of the reference samples every 1e-4 rad.
        gaps = [math.hypot(c[0] - x, c[1] - y) - r - q for x, y, q in rows]
        if all(abs(x) > 2.0 for x in gaps):
            rows.append((c[0], c[1], r))
    arr = np.array(rows)
    for _ in range(1000):
        a_s, a_g = rng.uniform(0, TWO_PI, 2)
        s = arr[0, :2] + (arr[0, 2] + gap_s) * _u(a_s)
        g = arr[1, :2] + (arr[1, 2] + gap_g) * _u(a_g)
        others_s = np.hypot(*(arr[1:, :2] - s).T) - arr[1:, 2]
        others_g = np.hypot(*(np.delete(arr, 1, 0)[:, :2] - g).T) - np.delete(arr, 1, 0)[:, 2]
        if others_s.min() > 5.0 and others_g.min() > 5.0:
            return arr, s, g
    raise AssertionError("no free ends")


@pytest.mark.parametrize("kernel", PLANNERS)
@pytest.mark.parametrize("seed, gap_s, gap_g", [(0, 1e-3, 1e-3), (1, 0.0, 0.25), (2, 1e-6, 0.0),
                                                (3, 0.01, 2.0), (4, 0.0, 0.0), (5, 1e-4, 3.0)])
def test_ends_close_to_large_disks_match_a_brute_force_tangent_graph(kernel, seed, gap_s, gap_g,
                                                                     monkeypatch):
    monkeypatch.setattr(exact, "EXACT_KERNEL", kernel)
    rows, s, g = _scene(seed, gap_s, gap_g)
    d = _disks(rows)
    expected = brute_shortest(s, g, d.centers, d.radii)
    res = visibility_path(s, g, d, initial_slack=1e-6)
    assert res.success, res.message
    assert res.optimal_length == pytest.approx(expected, rel=1e-8, abs=1e-5)
    assert penetration(res.waypoints, d.centers, d.radii) <= 1e-6
    # The sampled arcs circumscribe their circles: a little longer, never shorter.
    assert res.length >= expected * (1 - 1e-9)


@pytest.mark.parametrize("kernel", PLANNERS)
@pytest.mark.parametrize("overlap", [30.0, 300.0])
def test_round_overlapping_disks_along_the_union(kernel, overlap, monkeypatch):
    # Two large disks overlapping by ``overlap`` [m] and a small one beside them: the path
    # round the union follows its boundary, never the arc of one circle inside the other.
    monkeypatch.setattr(exact, "EXACT_KERNEL", kernel)
    r1, r2 = 800.0, 600.0
    rows = [(0.0, 0.0, r1), (r1 + r2 - overlap, 0.0, r2), (700.0, -1250.0, 120.0)]
    d = _disks(rows)
    # The last pair lies just off the first circle on either side of the second disk: the
    # arc of the first circle between them runs inside the second disk.
    off = (r1 + 5.0) * np.array([math.cos(math.radians(40)), math.sin(math.radians(40))])
    for s, g in (((-900.0, 300.0), (2300.0, 250.0)), ((-850.0, -400.0), (2200.0, -300.0)),
                 ((300.0, 805.0), (1200.0, -620.0)), (tuple(off), (off[0], -off[1]))):
        s, g = np.array(s), np.array(g)
        expected = brute_shortest(s, g, d.centers, d.radii)
        res = visibility_path(s, g, d)
        assert res.success, res.message
        assert res.optimal_length == pytest.approx(expected, rel=1e-8, abs=1e-5)
        assert penetration(res.waypoints, d.centers, d.radii) <= 1e-6


def test_closed_form_and_brute_force_agree():
    # The reference checked against the one-disk closed form, so that the two tests above rest
    # on something: a disk of 1 km, the ends 1.5 km and 2 km from its centre, 160 deg apart.
    d = _disks([(0.0, 0.0, 1000.0)])
    s, g = 1500.0 * _u(0.0), 2000.0 * _u(math.radians(160))
    assert brute_shortest(s, g, d.centers, d.radii) == pytest.approx(
        _one_disk_closed_form(1500.0, 2000.0, 1000.0, math.radians(160)), rel=1e-12)


# --------------------------------------------------------------------------- the ellipse bounds


def _min_sum_over_disk(s, g, c, r, n=20000):
    """min |x - s| + |x - g| over the closed disk (c, r), by dense sampling of its boundary (the
    minimum is on the boundary unless the segment s-g meets the disk, where it is |s - g|)."""
    t = np.linspace(0.0, TWO_PI, n, endpoint=False)
    pts = c + r * np.column_stack([np.cos(t), np.sin(t)])
    best = float(np.min(np.hypot(*(pts - s).T) + np.hypot(*(pts - g).T)))
    if segment_disk_distance(s, g, c) <= r:
        best = min(best, float(np.hypot(*(g - s))))
    return best


@pytest.mark.parametrize("seed", range(4))
def test_the_disk_bound_never_exceeds_the_shortest_visit(seed):
    # A disk can be left out when every path that touches it is longer than the bound: the
    # relaxation's lower bound of each disk must not exceed the shortest s -> x -> g over its
    # points x. Disks on the line beyond the goal make the true minimum equal the bound
    # (directions to s and g coincide), so a looser or tighter formula shows.
    rng = np.random.default_rng(seed)
    s, g = np.array([0.0, 0.0]), np.array([1000.0, 0.0])
    rows = [(rng.uniform(-2000, 3000), rng.uniform(-1500, 1500), rng.uniform(5, 300))
            for _ in range(30)]
    rows += [(1500.0 + 400 * k, 0.0, 50.0 + 20 * k) for k in range(3)]  # beyond the goal
    rows += [(-300.0, 0.0, 120.0)]  # behind the start
    d = _disks(rows)
    relax = _Relaxation(s, g, d, GraphCosts(None), None, 0)
    for k in range(len(d)):
        true_min = _min_sum_over_disk(s, g, d.centers[k], d.radii[k])
        assert relax.lower[k] <= true_min + 1e-6
    # ... and it is tight where the minimum is attained on the line (2 r below the centre's).
    for k in range(30, 34):
        assert relax.lower[k] == pytest.approx(_min_sum_over_disk(s, g, d.centers[k],
                                                                  d.radii[k]), abs=1e-3)


def _key(p, q):
    a, b = tuple(np.round(p, 5)), tuple(np.round(q, 5))
    return (a, b) if a <= b else (b, a)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("factor", [1.02, 1.1, 1.4, 2.0])
@pytest.mark.parametrize("count, radii", [(12, (40, 250)), (5, (200, 700))])
def test_the_pruned_graph_keeps_every_segment_within_the_bound(seed, factor, count, radii):
    # Every free tangent segment P-Q of the full graph (the reference's) on a path s -> P -> Q
    # -> g no longer than the bound (either way round) must be in the pruned graph: the
    # ellipse bounds of the disks, of the pairs and of the segments may only leave out
    # segments that no path within the bound uses.
    rng = np.random.default_rng(10 + seed)
    s, g = np.array([0.0, 0.0]), np.array([2000.0, 300.0])
    rows = []
    while len(rows) < count:
        c = rng.uniform((-600, -900), (2600, 1200))
        r = rng.uniform(*radii)
        if all(math.hypot(c[0] - x, c[1] - y) > r + q + 2.0 for x, y, q in rows) and \
                min(math.hypot(*(c - s)), math.hypot(*(c - g))) > r + 5.0:
            rows.append((c[0], c[1], r))
    d = _disks(rows)
    direct = float(np.hypot(*(g - s)))
    bound = direct * factor
    relax = _Relaxation(s, g, d, GraphCosts(None), None, 0)
    relax.add(np.arange(len(d)))
    relax.rebuild(bound)
    have = {_key(p, q) for p, q in zip(relax.P, relax.Q)}
    xy, segs, _ = tangent_graph(s, g, d.centers, d.radii)
    needed = 0
    for a, b in segs:
        p, q = xy[a], xy[b]
        lpq = float(np.hypot(*(q - p)))
        via = min(np.hypot(*(p - s)) + lpq + np.hypot(*(g - q)),
                  np.hypot(*(q - s)) + lpq + np.hypot(*(g - p)))
        if via <= bound * (1 - 1e-9) and lpq > 0:
            needed += 1
            assert _key(p, q) in have, (p, q, via, bound)
    assert needed > 0


@needs_numba
@pytest.mark.parametrize("seed", range(4))
def test_the_kernel_finds_the_optimum_with_a_bound_just_above_it(seed):
    # A bound at the optimum plus 1e-7 must keep the optimum (the kernel's pruning never
    # overestimates what a path through a circle costs); just below it nothing is found.
    rows, s, g = _scene(20 + seed, 0.5, 0.5)
    d = _disks(rows)
    best = brute_shortest(s, g, d.centers, d.radii)
    found = tangent.tangent_search(s, g, d, bound=best * (1 + 1e-7))
    assert found.success, found.message
    assert found.length == pytest.approx(best, rel=1e-8)
    if best > np.hypot(*(g - s)) * (1 + 1e-6):
        below = tangent.tangent_search(s, g, d, bound=best * (1 - 1e-6))
        assert not below.success


@pytest.mark.parametrize("seed", range(3))
def test_the_relaxation_widens_its_bound_to_the_optimum(seed, monkeypatch):
    # With the tightest first bound (no slack) the optimum lies outside the first ellipse and
    # the bound must widen until it holds it; the answer is still the brute force's.
    monkeypatch.setattr(exact, "EXACT_KERNEL", "relaxation")
    rows, s, g = _scene(30 + seed, 1.0, 1.0)
    d = _disks(rows)
    res = visibility_path(s, g, d, initial_slack=0.0, time_limit=20.0)  # not for ever
    assert res.success
    assert res.optimal_length == pytest.approx(brute_shortest(s, g, d.centers, d.radii),
                                               rel=1e-8)


# --------------------------------------------------------------------------- every planner's path


def _planner_scene(seed):
    rng = np.random.default_rng(40 + seed)
    rows = []
    while len(rows) < 25:
        c = rng.uniform((200, -700), (2800, 700))
        r = rng.uniform(40, 160)
        if all(math.hypot(c[0] - x, c[1] - y) > r + q + 3.0 for x, y, q in rows):
            rows.append((c[0], c[1], r))
    return _disks(rows), np.array([0.0, 0.0]), np.array([3000.0, 0.0])


@pytest.mark.parametrize("seed", range(2))
@pytest.mark.parametrize("planner", ["exact", "exact_compiled", "rrt_star", "rrt_star_shortcut",
                                     "informed", "informed_shortcut", "uniform"])
def test_no_planner_path_enters_a_disk(seed, planner, monkeypatch):
    d, s, g = _planner_scene(seed)
    area = (-500.0, -1500.0, 3500.0, 1500.0)
    rng = np.random.default_rng(seed)
    if planner.startswith("exact"):
        if planner == "exact_compiled":
            if not _tangent_numba.AVAILABLE:
                pytest.skip("numba is not installed")
            monkeypatch.setattr(exact, "EXACT_KERNEL", "compiled")
        res = visibility_path(s, g, d)
    else:
        res = rrt_star(s, g, d, area, samples=600, rng=rng,
                       sampling="uniform" if planner == "uniform" else "gaussian",
                       informed=planner.startswith("informed"),
                       do_shortcut=planner.endswith("shortcut"))
    assert res.success, res.message
    wp = res.waypoints
    assert np.array_equal(wp[0], s) and np.array_equal(wp[-1], g)
    assert penetration(wp, d.centers, d.radii) <= 1e-6
    # Its reported length is that of its waypoints, and no path beats the exact optimum.
    assert res.length == pytest.approx(float(np.sum(np.hypot(*np.diff(wp, axis=0).T))),
                                       rel=1e-9)
    assert res.length >= brute_shortest(s, g, d.centers, d.radii) * (1 - 1e-9)
