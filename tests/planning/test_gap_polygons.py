"""Gaps of the polygon planners and of the roadmap found by a mutation audit: starts, goals and
waypoints exactly on a building's boundary, segments that end inside an edge, and the
roadmap's neighbour graph itself.

References, independent of the package: shapely's DE-9IM (``relate_pattern(line, polygon,
"T********")``: the segment meets the polygon's interior) on blocks with integer corners and
ends on half-integer points of their edges, where every predicate is exact; the all-vertex
visibility graph of tests/brute_polygons.py (GEOS predicates, scipy's Dijkstra); a brute-force
k-nearest-neighbour graph (all pairwise distances, sorted) and a heap Dijkstra written here.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from docopt_cli.planning.exact import exact_path  # noqa: E402
from docopt_cli.planning.exact.polygons_wind import polygon_visibility_path  # noqa: E402
from docopt_cli.planning.obstacles.polygons import Polygons  # noqa: E402
from docopt_cli.planning.sampling import roadmap  # noqa: E402
from docopt_cli.planning.sampling.rrt import rrt_star  # noqa: E402
from tests.brute_polygons import brute_force_polygon_length, path_penetration  # noqa: E402


def _polys(shapes):
    return Polygons.from_rings([np.asarray(p.exterior.coords) for p in shapes])


def _blocks(rng, n=8, span=60):
    """Disjoint axis-aligned blocks with integer corners (1 apart at least), and L-shapes."""
    shapes = []
    while len(shapes) < n:
        x0, y0 = (int(v) for v in rng.integers(0, span, 2))
        w, h = (int(v) for v in rng.integers(3, 12, 2))
        p = shapely.box(x0, y0, x0 + w, y0 + h)
        if rng.uniform() < 0.4:  # an L: a corner block cut away
            p = shapely.Polygon(p.difference(shapely.box(x0 + w // 2, y0 + h // 2,
                                                         x0 + w, y0 + h)).exterior)
        if all(p.distance(q) >= 1.0 for q in shapes):
            shapes.append(p)
    return shapes


def _edge_points(shapes, rng, k):
    """``k`` points on the shapes' edges: corners and half-integer points inside edges."""
    out = []
    for _ in range(k):
        ring = np.asarray(shapes[int(rng.integers(len(shapes)))].exterior.coords)
        i = int(rng.integers(len(ring) - 1))
        a, b = ring[i], ring[i + 1]
        length = round(float(max(abs(b - a))))  # axis-aligned: a unit step is exact
        k_half = int(rng.integers(0, 2 * length + 1))  # half-integer points along the edge
        out.append(a + (k_half / 2.0) * ((b - a) / length))
    return np.array(out)


def _enters_interior(a, b, shapes):
    line = shapely.LineString([a, b]) if not np.array_equal(a, b) else shapely.Point(a)
    return any(shapely.relate_pattern(line, p, "T********") for p in shapes)


@pytest.mark.parametrize("seed", range(4))
def test_segments_ending_on_edges_against_shapely(seed):
    # Ends on corners and inside edges, the other end on an edge, a corner or anywhere: the
    # segment is blocked exactly when it meets an interior (a boundary point is outside).
    rng = np.random.default_rng(seed)
    shapes = _blocks(rng)
    P = _polys(shapes)
    on = _edge_points(shapes, rng, 1200)
    other = np.concatenate([_edge_points(shapes, rng, 600),
                            rng.integers(-10, 160, (600, 2)) / 2.0])  # half-integer points
    rng.shuffle(other)
    a, b = on, other
    # Some segments run along an edge, ending inside it (half a unit on).
    along = _edge_points(shapes, rng, 200)
    ring_dirs = []
    for p in along:
        for s in shapes:
            if s.boundary.distance(shapely.Point(p)) == 0:
                ring = np.asarray(s.exterior.coords)
                for u, v in zip(ring[:-1], ring[1:]):
                    if shapely.LineString([u, v]).distance(shapely.Point(p)) == 0:
                        d = (v - u) / np.hypot(*(v - u))
                        ring_dirs.append((p, p + 0.5 * d))
                        break
                break
    a = np.concatenate([a, [x for x, _ in ring_dirs]])
    b = np.concatenate([b, [y for _, y in ring_dirs]])
    ours = P.segments_blocked(a, b)
    theirs = np.array([_enters_interior(p, q, shapes) for p, q in zip(a, b)])
    bad = np.nonzero(ours != theirs)[0]
    assert bad.size == 0, [(a[k].tolist(), b[k].tolist(), bool(theirs[k])) for k in bad[:5]]
    assert theirs.sum() > 100 and (~theirs).sum() > 100


@pytest.mark.parametrize("seed", range(3))
def test_points_on_boundaries_are_outside(seed):
    rng = np.random.default_rng(10 + seed)
    shapes = _blocks(rng)
    P = _polys(shapes)
    on = _edge_points(shapes, rng, 500)
    assert not P.contains(on).any()
    inside = np.array([np.asarray(s.representative_point().coords[0]) for s in shapes])
    assert P.contains(inside).all()


def _ends_on_boundaries(seed):
    rng = np.random.default_rng(20 + seed)
    shapes = _blocks(rng, n=10)
    s, g = _edge_points(shapes, rng, 2)
    while np.hypot(*(g - s)) < 20:
        s, g = _edge_points(shapes, rng, 2)
    return shapes, s, g


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("planner", ["visibility", "route_mesh"])
def test_ends_on_a_boundary_match_the_brute_force(seed, planner):
    shapes, s, g = _ends_on_boundaries(seed)
    P = _polys(shapes)
    ref = brute_force_polygon_length(s, g, shapes)
    res = polygon_visibility_path(s, g, P) if planner == "visibility" else exact_path(s, g, P)
    if not np.isfinite(ref):
        assert not res.success
        return
    assert res.success, res.message
    wp = res.waypoints
    assert np.array_equal(wp[0], s) and np.array_equal(wp[-1], g)
    assert res.length == pytest.approx(ref, rel=1e-9, abs=1e-9)
    assert path_penetration(wp, shapes) < 1e-6
    # Every waypoint in between is a corner of a building (on its boundary), and no segment
    # of the path meets an interior.
    for p in wp[1:-1]:
        assert min(s_.boundary.distance(shapely.Point(p)) for s_ in shapes) < 1e-9
    assert not any(_enters_interior(p, q, [x.buffer(-1e-7, join_style="mitre")
                                           for x in shapes]) for p, q in zip(wp[:-1], wp[1:]))


@pytest.mark.parametrize("seed", range(2))
def test_sampling_planners_from_a_boundary_never_enter(seed):
    shapes, s, g = _ends_on_boundaries(seed)
    P = _polys(shapes)
    if not np.isfinite(brute_force_polygon_length(s, g, shapes)):
        pytest.skip("walled in")
    for informed, shortcut in ((False, False), (True, True)):
        res = rrt_star(s, g, P, (-10.0, -10.0, 80.0, 80.0), samples=300,
                       rng=np.random.default_rng(seed), informed=informed,
                       do_shortcut=shortcut, sampling="uniform")
        if not res.success:
            continue
        assert np.array_equal(res.waypoints[0], s) and np.array_equal(res.waypoints[-1], g)
        assert path_penetration(res.waypoints, shapes) < 1e-6
        assert res.length >= brute_force_polygon_length(s, g, shapes) * (1 - 1e-9)


def test_a_goal_in_the_middle_of_a_long_edge():
    # Closed form: a 10 x 4 block from (0, 0); the start (-3, 2) west of it, the goal (5, 4)
    # at the middle of its north edge: to the corner (0, 4), then along the edge, 5 m.
    shapes = [shapely.box(0, 0, 10, 4)]
    P = _polys(shapes)
    for res in (polygon_visibility_path((-3.0, 2.0), (5.0, 4.0), P),
                exact_path((-3.0, 2.0), (5.0, 4.0), P)):
        assert res.success
        assert res.length == pytest.approx(math.hypot(3, 2) + 5.0, rel=1e-12)
    # The goal on the south edge instead: round the south-west corner.
    res = exact_path((-3.0, 2.0), (5.0, 0.0), P)
    assert res.length == pytest.approx(math.hypot(3, 2) + 5.0, rel=1e-12)
    # From the middle of the north edge to the middle of the south edge: round the shorter
    # end (the west one, 5 + 4 + 5 = 14, equal to the east) and never through.
    res = exact_path((5.0, 4.0), (5.0, 0.0), P)
    assert res.length == pytest.approx(14.0, rel=1e-12)
    assert path_penetration(res.waypoints, shapes) < 1e-9


# --------------------------------------------------------------------------- the roadmap graph


def _brute_knn(points, k):
    """Undirected edges {i, j}: j among the k nearest others of i, or i among j's (all
    pairwise distances, sorted)."""
    d = np.hypot(*(points[:, None, :] - points[None, :, :]).T).T
    np.fill_diagonal(d, np.inf)
    edges = set()
    for i in range(len(points)):
        for j in np.argsort(d[i], kind="stable")[:k]:
            edges.add((min(i, int(j)), max(i, int(j))))
    return edges


@pytest.mark.parametrize("k", [1, 3, 16, 60])
def test_knn_edges_are_the_brute_force_neighbours(k):
    rng = np.random.default_rng(k)
    points = rng.uniform(0, 1000, (50, 2))
    ea, eb = roadmap._knn_edges(points, k)
    ours = list(zip(ea.tolist(), eb.tolist()))
    assert len(ours) == len(set(ours))  # no repeats
    assert all(a < b for a, b in ours)  # no loops, each once
    assert set(ours) == _brute_knn(points, min(k, len(points) - 1))


def _heap_dijkstra(n, edges, w):
    adj = [[] for _ in range(n)]
    for (a, b), x in zip(edges, w):
        adj[a].append((b, x))
        adj[b].append((a, x))
    dist = [math.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for v, x in adj[u]:
            if d + x < dist[v]:
                dist[v] = d + x
                heapq.heappush(heap, (d + x, v))
    return dist


def test_roadmap_graph_in_use_is_the_free_knn_graph(monkeypatch):
    # The roadmap's first batch: its graph must be the brute-force k-nearest graph of its
    # points with the blocked edges removed (shapely), and its Dijkstra distances a heap
    # Dijkstra's on that graph.
    rng = np.random.default_rng(5)
    shapes = _blocks(rng, n=8)
    P = _polys(shapes)
    s, g = np.array([-5.0, -5.0]), np.array([75.0, 75.0])
    seen = []
    real_dijkstra = roadmap._dijkstra

    def spy(points, ea, eb, m):
        dist, pred = real_dijkstra(points, ea, eb, m)
        seen.append((points.copy(), ea.copy(), eb.copy(), dist.copy()))
        return dist, pred

    monkeypatch.setattr(roadmap, "_dijkstra", spy)
    res = roadmap.roadmap_path(s, g, P, (-10.0, -10.0, 80.0, 80.0),
                               rng=np.random.default_rng(0), samples=300, batch=300)
    assert seen
    points, ea, eb, dist = seen[0]
    assert np.array_equal(points[0], s) and np.array_equal(points[1], g)
    # README, Metropolitan scale: "each node joined to its 16 nearest".
    free = {e for e in _brute_knn(points, 16)
            if not _enters_interior(points[e[0]], points[e[1]], shapes)}
    assert set(zip(ea.tolist(), eb.tolist())) == free
    edges = sorted(free)
    w = [float(np.hypot(*(points[a] - points[b]))) for a, b in edges]
    ref = _heap_dijkstra(len(points), edges, w)
    finite = np.isfinite(ref)
    assert np.array_equal(np.isfinite(dist), finite)
    assert np.allclose(dist[finite], np.array(ref)[finite], rtol=1e-12)
    if res.success:
        assert path_penetration(res.waypoints, shapes) < 1e-6
        assert res.length >= brute_force_polygon_length(s, g, shapes) * (1 - 1e-9)
