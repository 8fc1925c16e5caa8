"""Independent brute-force references for planning among polygons.

Uses shapely (GEOS) for the geometric predicates, numpy and scipy, and nothing from the package
under test. Lengths and coordinates in metres.
"""
import itertools
import math

import numpy as np
import shapely
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra


def _visible_pairs(start, goal, polygons):
    """The nodes (start, goal, every vertex of every polygon) and the pairs ``i < j`` whose
    open segment shares no point with the interior of any polygon (DE-9IM through GEOS's
    ``relate``: running along an edge or through a vertex is allowed)."""
    polys = list(polygons)
    nodes = [tuple(start), tuple(goal)]
    for p in polys:
        nodes.extend(tuple(c) for c in list(p.exterior.coords)[:-1])
    nodes = np.array(nodes, float)
    n = len(nodes)
    ii, jj = np.array(list(itertools.combinations(range(n), 2))).T
    lines = shapely.linestrings(np.stack([nodes[ii], nodes[jj]], axis=1))
    free = np.ones(len(ii), bool)
    tree = shapely.STRtree(polys)
    for line_idx, poly_idx in tree.query(lines).T:
        if free[line_idx] and shapely.relate_pattern(lines[line_idx], polys[poly_idx],
                                                     "T********"):
            free[line_idx] = False
    return nodes, ii[free], jj[free]


def brute_force_polygon_length(start, goal, polygons):
    """Shortest length from ``start`` to ``goal`` among shapely polygons (without holes).

    The graph's nodes are the start, the goal and *every* vertex of every polygon (convex or
    not, no tangency filter); two nodes are joined when the open segment between them shares
    no point with the interior of any polygon. Dijkstra gives the answer; ``math.inf`` when
    the goal is not reached.
    """
    nodes, ii, jj = _visible_pairs(start, goal, polygons)
    n = len(nodes)
    w = np.linalg.norm(nodes[jj] - nodes[ii], axis=1)
    graph = csr_matrix((np.maximum(w, 1e-300), (ii, jj)), shape=(n, n))
    return float(dijkstra(graph, directed=False, indices=0)[1])


def brute_force_polygon_cost(start, goal, polygons, per_metre):
    """Least cost from ``start`` to ``goal`` among shapely polygons when a straight segment
    costs its length times ``per_metre(heading)`` (heading in radians clockwise from north,
    the direction flown): the same all-vertex visibility graph as
    :func:`brute_force_polygon_length`, directed, each direction weighted by its heading."""
    nodes, ii, jj = _visible_pairs(start, goal, polygons)
    n = len(nodes)
    d = nodes[jj] - nodes[ii]
    length = np.hypot(d[:, 0], d[:, 1])
    forward = np.mod(np.arctan2(d[:, 0], d[:, 1]), 2 * math.pi)
    backward = np.mod(forward + math.pi, 2 * math.pi)
    rows = np.concatenate([ii, jj])
    cols = np.concatenate([jj, ii])
    w = np.concatenate([length * per_metre(forward), length * per_metre(backward)])
    graph = csr_matrix((np.maximum(w, 1e-300), (rows, cols)), shape=(n, n))
    return float(dijkstra(graph, directed=True, indices=0)[1])


def path_penetration(waypoints, polygons):
    """Largest depth [m] by which a polyline enters any polygon: the largest distance from
    the polygon's boundary of a point of the path inside it (0 when the path stays out)."""
    line = shapely.LineString(waypoints)
    worst = 0.0
    for p in polygons:
        inside = line.intersection(p)
        if inside.is_empty or inside.length == 0:
            continue
        # Sample the part inside densely enough to find its deepest point within 1 % of it.
        for part in getattr(inside, "geoms", [inside]):
            if part.length == 0:
                continue
            k = max(2, math.ceil(part.length / 0.05))
            pts = shapely.points(np.array([part.interpolate(t, normalized=True).coords[0]
                                           for t in np.linspace(0, 1, k)]))
            worst = max(worst, float(np.max(shapely.distance(pts, p.exterior))))
    return worst


def random_polygons(rng, n, extent=1000.0, size=(20.0, 120.0), concave=0.3):
    """``n`` random simple polygons (star-shaped, some concave), merged where they overlap,
    holes filled: a shapely list of disjoint polygons."""
    shapes = []
    for _ in range(n):
        c = rng.uniform(0, extent, 2)
        k = int(rng.integers(3, 9))
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        r = rng.uniform(*size) * (1 - concave * rng.uniform(0, 1, k))
        shapes.append(shapely.Polygon(c + np.column_stack([r * np.cos(ang), r * np.sin(ang)])))
    merged = shapely.unary_union([s for s in shapes if s.is_valid and s.area > 0])
    parts = list(getattr(merged, "geoms", [merged]))
    return [shapely.Polygon(p.exterior) for p in parts]
