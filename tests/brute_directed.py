"""Independent brute-force reference for minimum-cost paths among disks with a directed,
heading-dependent cost per metre (a uniform wind).

Everything here uses only numpy, scipy and the standard library, and shares no code with the
package under test (nor with tests/brute_planning.py, whose approach it extends to directed
costs). Lengths in metres; headings in radians clockwise from north (x east, y north), as a
course is measured.

Each disk is replaced by a regular polygon, either circumscribing it (it contains the disk, so
every path found is feasible among the disks and the answer is an upper bound) or inscribed in
it (it lies inside the disk, so the answer is a lower bound). The nodes of a visibility graph
are the start, the goal and every polygon vertex not strictly inside another polygon; two nodes
are joined, in both directions, when the open segment between them misses every polygon
interior. The edge ``p -> q`` costs ``|q - p| * per_metre(heading(p -> q))`` and the reverse
edge the cost at the opposite heading; Dijkstra on the directed graph gives the answer. As the
number of sides grows, both bounds converge to the minimum cost among the disks.
"""

import math

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra


def heading_of(d):
    """Headings [rad, clockwise from north, in [0, 2 pi)] of displacement vectors (..., 2)."""
    return np.mod(np.arctan2(d[..., 0], d[..., 1]), 2.0 * math.pi)


def _polygons(centers, radii, n, inscribed):
    """Vertices (m, n, 2) of regular n-gons, vertex k at the polar angle 2 pi k / n, and the
    apothem (distance from the centre to each edge) of each."""
    k = 2.0 * math.pi * np.arange(n) / n
    vertex_radius = radii if inscribed else radii / math.cos(math.pi / n)
    apothem = vertex_radius * math.cos(math.pi / n)
    unit = np.stack([np.cos(k), np.sin(k)], axis=1)
    return centers[:, None, :] + vertex_radius[:, None, None] * unit[None, :, :], \
        vertex_radius, apothem


def _crosses_interior(p, q, center, apothem, normals, tol):
    """Whether each open segment ``p[k] -> q[k]`` crosses the interior of the regular polygon
    ``{x : normals . (x - center[k]) < apothem[k]}`` (shrunk by ``tol``): Cyrus-Beck clipping,
    a crossing being a sub-interval of positive length."""
    out = np.zeros(len(p), dtype=bool)
    step = max(1, 200_000 // len(normals))
    for s in range(0, len(p), step):
        sl = slice(s, s + step)
        start = (p[sl] - center[sl]) @ normals.T - (apothem[sl] - tol)[:, None]
        slope = (q[sl] - p[sl]) @ normals.T
        with np.errstate(divide="ignore", invalid="ignore"):
            t = -start / slope
        enter = np.max(np.where(slope < 0, t, -np.inf), axis=1)
        leave = np.min(np.where(slope > 0, t, np.inf), axis=1)
        lo = np.maximum(enter, 0.0)
        hi = np.minimum(leave, 1.0)
        parallel_outside = np.any((slope == 0) & (start >= 0), axis=1)
        out[sl] = (lo < hi - 1e-12) & ~parallel_outside
    return out


def brute_force_min_cost(start, goal, centers, radii, per_metre, n=256, inscribed=False):
    """Minimum cost from ``start`` to ``goal`` among polygonized disks, with a directed cost.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points (m).
    centers : array_like, shape (m, 2)
        Disk centres (m).
    radii : array_like, shape (m,)
        Disk radii (m).
    per_metre : callable
        ``per_metre(heading)`` for an array of headings [rad, clockwise from north]: the cost
        of a metre flown on that heading.
    n : int
        Sides of each polygon.
    inscribed : bool
        Polygons inscribed in the disks (a lower bound) instead of circumscribing them (an
        upper bound).

    Returns
    -------
    float
        The minimum cost, or ``math.inf`` when the goal cannot be reached (including when the
        start or goal lies strictly inside a polygon).
    """
    s = np.asarray(start, float)
    g = np.asarray(goal, float)
    c = np.asarray(centers, float).reshape(-1, 2)
    r = np.asarray(radii, float).reshape(-1)
    m = len(r)
    scale = max(1.0, float(np.abs(np.vstack([s, g, c])).max()) + (float(r.max()) if m else 0))
    tol = 1e-9 * scale
    verts, vertex_radius, apothem = _polygons(c, r, n, inscribed)
    normals = np.stack([np.cos(2 * math.pi * (np.arange(n) + 0.5) / n),
                        np.sin(2 * math.pi * (np.arange(n) + 0.5) / n)], axis=1)
    nodes = np.vstack([s, g, verts.reshape(-1, 2)])
    owner = np.concatenate([[-1, -1], np.repeat(np.arange(m), n)])
    # Drop nodes strictly inside a polygon other than their own.
    keep = np.ones(len(nodes), dtype=bool)
    for k in range(m):
        inside = np.all((nodes - c[k]) @ normals.T < apothem[k] - tol, axis=1)
        keep &= ~(inside & (owner != k))
    if not (keep[0] and keep[1]):
        return math.inf
    nodes, owner = nodes[keep], owner[keep]
    count = len(nodes)
    rows, cols, costs = [], [], []
    block = max(1, 400_000 // max(count, 1))
    for i0 in range(0, count, block):
        i = np.arange(i0, min(count, i0 + block))
        ii, jj = np.meshgrid(i, np.arange(count), indexing="ij")
        ii, jj = ii.ravel(), jj.ravel()
        upper = jj > ii
        ii, jj = ii[upper], jj[upper]
        p, q = nodes[ii], nodes[jj]
        blocked = np.zeros(len(ii), dtype=bool)
        for k in range(m):
            # Distance from the centre to the segment decides most pairs; the band between
            # the apothem and the vertex radius (and the polygon's own vertices) is clipped.
            d = q - p
            dd = (d * d).sum(axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                t = np.clip(np.where(dd > 0, ((c[k] - p) * d).sum(axis=1) / dd, 0.0), 0, 1)
            dist = np.hypot(*(p + t[:, None] * d - c[k]).T)
            own = (owner[ii] == k) | (owner[jj] == k)
            sure = (dist < apothem[k] - tol) & ~own
            maybe = ~sure & ~blocked & (dist < vertex_radius[k] + tol)
            blocked |= sure
            idx = np.nonzero(maybe)[0]
            if idx.size:
                hit = _crosses_interior(p[idx], q[idx], np.broadcast_to(c[k], (idx.size, 2)),
                                        np.full(idx.size, apothem[k]), normals, tol)
                blocked[idx[hit]] = True
        ii, jj = ii[~blocked], jj[~blocked]
        d = nodes[jj] - nodes[ii]
        length = np.hypot(d[:, 0], d[:, 1])
        forward = length * np.asarray(per_metre(heading_of(d)), float)
        backward = length * np.asarray(per_metre(heading_of(-d)), float)
        rows += [ii, jj]
        cols += [jj, ii]
        costs += [forward, backward]
    if not rows:
        return math.inf
    u, v, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(costs)
    ok = np.isfinite(w)
    w = np.maximum(w[ok], 1e-300)  # keep zero-length edges as edges
    graph = csr_matrix((w, (u[ok], v[ok])), shape=(count, count))
    dist = dijkstra(graph, directed=True, indices=0)
    return float(dist[1])
