"""Independent brute-force references for testing a 2-D path planner among disks.

Everything here uses only numpy, scipy and the standard library, and shares no
code with the package under test.  All lengths and coordinates are in metres.
"""
import math

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree


def _point_segment_distance(p, a, b):
    """Distance (m) from points ``p`` (..., 2) to closed segments ``a``-``b`` (broadcast)."""
    ab = b - a
    den = np.sum(ab * ab, axis=-1)
    num = np.sum((p - a) * ab, axis=-1)
    t = np.divide(num, den, out=np.zeros(np.broadcast(num, den).shape), where=den > 0)
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def segment_penetration(a, b, centers, radii):
    """Largest depth by which the closed segment ``a``-``b`` enters any disk.

    The centre of each disk is projected onto the segment's line, the parameter
    ``t`` is clamped to [0, 1], and the distance to that closest point is taken.

    Parameters
    ----------
    a, b : array_like, shape (2,)
        Segment end points (m).
    centers : array_like, shape (n, 2)
        Disk centres (m).
    radii : array_like, shape (n,)
        Disk radii (m).

    Returns
    -------
    float
        ``max(radius - distance(centre, segment))`` over disks, clipped at 0 (m).
    """
    c = np.asarray(centers, float).reshape(-1, 2)
    r = np.asarray(radii, float).reshape(-1)
    if r.size == 0:
        return 0.0
    d = _point_segment_distance(c, np.asarray(a, float), np.asarray(b, float))
    return float(max(0.0, np.max(r - d)))


def path_penetration(waypoints, centers, radii):
    """Largest penetration depth (m) of a polyline into any disk, exactly.

    A ``cKDTree`` on the centres gives, for each segment, only the disks whose
    centre lies within (half the segment length + the largest radius) of the
    segment midpoint; every point of the segment is within half its length of
    the midpoint, so no penetrating disk is missed.  The candidate pairs are
    then evaluated exactly with the clamped-projection distance.

    Parameters
    ----------
    waypoints : array_like, shape (k, 2)
        Polyline vertices (m).
    centers : array_like, shape (n, 2)
        Disk centres (m).
    radii : array_like, shape (n,)
        Disk radii (m).

    Returns
    -------
    float
        Max over segments and disks of ``radius - distance``, clipped at 0 (m).
    """
    w = np.asarray(waypoints, float).reshape(-1, 2)
    c = np.asarray(centers, float).reshape(-1, 2)
    r = np.asarray(radii, float).reshape(-1)
    if r.size == 0 or len(w) == 0:
        return 0.0
    w = np.vstack([w, w]) if len(w) == 1 else w
    a, b = w[:-1], w[1:]
    mid, half = 0.5 * (a + b), 0.5 * np.linalg.norm(b - a, axis=1)
    lists = cKDTree(c).query_ball_point(mid, r=half + r.max() + 1e-12)
    counts = np.array([len(x) for x in lists])
    if counts.sum() == 0:
        return 0.0
    seg = np.repeat(np.arange(len(a)), counts)
    disk = np.concatenate([np.asarray(x, int) for x in lists])
    d = _point_segment_distance(c[disk], a[seg], b[seg])
    return float(max(0.0, np.max(r[disk] - d)))


def path_penetration_dense(waypoints, centers, radii, spacing):
    """Penetration depth (m) of a polyline estimated by dense point sampling.

    Each segment is sampled uniformly (end points included) with at most
    ``spacing`` metres between samples; the result is the largest
    ``radius - distance(sample, centre)`` over samples and disks, clipped at 0.
    It never exceeds :func:`path_penetration` and is below it by at most
    ``spacing / 2``.

    Parameters
    ----------
    waypoints : array_like, shape (k, 2)
        Polyline vertices (m).
    centers : array_like, shape (n, 2)
        Disk centres (m).
    radii : array_like, shape (n,)
        Disk radii (m).
    spacing : float
        Maximum distance between consecutive samples (m).

    Returns
    -------
    float
        Sampled penetration depth (m).
    """
    w = np.asarray(waypoints, float).reshape(-1, 2)
    c = np.asarray(centers, float).reshape(-1, 2)
    r = np.asarray(radii, float).reshape(-1)
    if r.size == 0 or len(w) == 0:
        return 0.0
    pts = [w[:1]]
    for a, b in zip(w[:-1], w[1:]):
        m = max(1, math.ceil(np.linalg.norm(b - a) / spacing))
        t = np.arange(1, m + 1)[:, None] / m
        pts.append(a + t * (b - a))
    pts = np.concatenate(pts)
    lists = cKDTree(c).query_ball_point(pts, r=r.max())
    counts = np.array([len(x) for x in lists])
    if counts.sum() == 0:
        return 0.0
    p = np.repeat(np.arange(len(pts)), counts)
    disk = np.concatenate([np.asarray(x, int) for x in lists])
    d = np.linalg.norm(pts[p] - c[disk], axis=1)
    return float(max(0.0, np.max(r[disk] - d)))


def _hits_polygon_interior(p, q, c, apothem, normals, tol):
    """True where open segments p-q (K, 2) cross the interior of regular polygons.

    Cyrus-Beck clipping of each segment against the half-planes
    ``normal . (x - c) <= apothem - tol`` (the polygon shrunk by ``tol``); a
    crossing is a sub-interval of positive length.  ``c``/``apothem`` are per row.
    """
    out = np.zeros(len(p), bool)
    step = max(1, 400000 // len(normals))
    for s in range(0, len(p), step):
        sl = slice(s, s + step)
        av = (p[sl] - c[sl]) @ normals.T - (apothem[sl] - tol)[:, None]
        bv = (q[sl] - p[sl]) @ normals.T
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = -av / bv
        lo = np.max(np.where(bv < 0, ratio, 0.0), axis=1).clip(0.0)
        hi = np.min(np.where(bv > 0, ratio, 1.0), axis=1).clip(None, 1.0)
        parallel_out = np.any((bv == 0) & (av >= 0), axis=1)
        out[sl] = (lo < hi) & ~parallel_out
    return out


def brute_force_shortest_length(start, goal, centers, radii, n=720):
    """Shortest collision-free length (m) from ``start`` to ``goal`` among disks.

    Each disk is replaced by the regular ``n``-gon circumscribing it (vertex
    radius ``r / cos(pi / n)``, vertex ``k`` at angle ``2 pi k / n``), which
    contains the disk.  The nodes of a polygonal visibility graph are start,
    goal and every polygon vertex not strictly inside another polygon.  Two
    nodes are joined when the open segment between them misses every polygon
    interior (touching a vertex or running along an edge is allowed):

    * for the polygon owning an end vertex, the segment enters its interior
      iff its direction lies strictly inside the vertex's interior angle
      (convexity makes this local test exact);
    * for any other polygon, a centre-to-segment distance below the apothem
      ``r`` means blocked, above the vertex radius means clear, and the thin
      band in between is settled by exact Cyrus-Beck half-plane clipping.

    Dijkstra (``scipy.sparse.csgraph``) on the graph gives the answer.  As the
    polygons contain the disks it is an upper bound of the true length,
    converging as ``n`` grows (error about ``r (1/cos(pi/n) - 1)`` per disk).

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points (m).
    centers : array_like, shape (m, 2)
        Disk centres (m).
    radii : array_like, shape (m,)
        Disk radii (m).
    n : int, optional
        Number of polygon vertices per disk.

    Returns
    -------
    float
        Shortest length (m), or ``math.inf`` when the goal is unreachable,
        including when start or goal is strictly inside a polygon (so a point
        closer than ``r / cos(pi / n)`` to a centre may give ``inf``).
    """
    s, g = np.asarray(start, float), np.asarray(goal, float)
    c, r = np.asarray(centers, float).reshape(-1, 2), np.asarray(radii, float).reshape(-1)
    m = len(r)
    if np.array_equal(s, g):
        return 0.0
    scale = max(1.0, np.abs(np.vstack([s, g, c])).max() + (r.max() if m else 0.0))
    tol = 1e-9 * scale
    R = r / math.cos(math.pi / n)
    theta = 2 * math.pi * np.arange(n) / n
    radial = np.column_stack([np.cos(theta), np.sin(theta)])          # outward at vertex k
    normals = np.column_stack([np.cos(theta + math.pi / n), np.sin(theta + math.pi / n)])
    nodes = np.vstack([s, g, (c[:, None, :] + R[:, None, None] * radial).reshape(-1, 2)])
    owner = np.concatenate([[-1, -1], np.repeat(np.arange(m), n)])
    rad = np.vstack([np.zeros((2, 2)), np.tile(radial, (m, 1))])
    # Drop vertices strictly inside another polygon (gauge via the nearest edge normal).
    keep = np.ones(len(nodes), bool)
    for q in range(m):
        v = nodes - c[q]
        alpha = np.arctan2(v[:, 1], v[:, 0]) % (2 * math.pi)
        gauge = np.hypot(v[:, 0], v[:, 1]) * np.cos(alpha % (2 * math.pi / n) - math.pi / n)
        keep &= ~((gauge < r[q] - tol) & (owner != q) & (owner >= 0))
    idx = np.flatnonzero(keep)
    nodes, owner, rad = nodes[idx], owner[idx], rad[idx]
    N = len(nodes)
    sin_half = math.sin(math.pi / n) + 1e-9
    block = max(1, int(3e6 // (N * max(m, 4))))
    rows, cols, lens = [], [], []
    for i0 in range(0, N, block):
        I = np.arange(i0, min(N, i0 + block))
        J = np.arange(i0 + 1, N)  # upper triangle only
        U = nodes[None, J, :] - nodes[I, None, :]
        L = np.linalg.norm(U, axis=2)
        ok = J[None, :] > I[:, None]
        ok &= ~(-np.einsum("ijk,ik->ij", U, rad[I]) > L * sin_half)  # enters own polygon at i
        ok &= ~(np.einsum("ijk,jk->ij", U, rad[J]) > L * sin_half)  # enters own polygon at j
        ii, jj = np.nonzero(ok)
        ii, jj = I[ii], J[jj]
        p, q = nodes[ii], nodes[jj]
        if m and len(ii):
            D = _point_segment_distance(c[None, :, :], p[:, None, :], q[:, None, :])
            own = (owner[ii][:, None] == np.arange(m)) | (owner[jj][:, None] == np.arange(m))
            blocked = np.any((D < r - tol) & ~own, axis=1)
            amb = (D >= r - tol) & (D < R + tol) & ~own & ~blocked[:, None]
            ka, qa = np.nonzero(amb)
            if len(ka):
                hit = _hits_polygon_interior(p[ka], q[ka], c[qa], r[qa], normals, tol)
                blocked[ka[hit]] = True
            good = ~blocked
            ii, jj = ii[good], jj[good]
        rows.append(ii), cols.append(jj), lens.append(np.linalg.norm(nodes[jj] - nodes[ii], axis=1))
    if not rows:
        return math.inf
    ii, jj, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(lens)
    w = np.maximum(w, 1e-300)  # keep zero-length edges (coincident vertices) as edges
    dist = dijkstra(csr_matrix((w, (ii, jj)), shape=(N, N)), directed=False, indices=0)
    return float(dist[1])  # np.inf (== math.inf) when unreachable
