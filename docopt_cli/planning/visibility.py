"""The exact shortest path among disks: the tangent visibility graph and Dijkstra.

A shortest path among disjoint or overlapping disks consists of straight segments tangent to
the disks (or ending at the start or goal) and arcs along disk boundaries. The graph's nodes
are the start, the goal and the tangent points; its edges are the collision-free tangent
segments (point-to-disk and the four bitangents of each pair of disks) and the arcs between
angularly consecutive tangent points on a circle that no other disk covers.

Pruning: every point of a path of length at most ``L`` lies in the ellipse with foci at the
start and the goal and major axis ``L``. A disk whose ``|c - s| + |c - g| - 2 r`` exceeds ``L``
cannot touch such a path, and a segment ``P -> Q`` whose ``|s - P| + |PQ| + |Q - g|`` exceeds
``L`` cannot be on it. The planner solves with a bound ``L`` slightly above the straight
distance, and widens it until the path found is no longer than the bound; that path is then
the shortest among all disks (it avoids the pruned ones because it lies inside the ellipse).

The graph's segments come through the :class:`~.geometry.Obstacles` interface (tangent points,
bitangents, exact segment tests). The arcs (:func:`_disk_arcs`, :func:`_arc_points`), the
ellipse bound of a disk and the overlap graph of :func:`separated` are disk geometry; polygons
will bring their own boundary walk (edges between tangent vertices) and bounds.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from .geometry import TWO_PI, Disks, path_length
from .result import PlanResult


def _blocked_intervals(k, centers, radii):
    """Angular intervals ``(lo, width)`` of circle ``k`` covered by other disks."""
    dv = centers - centers[k]
    d = np.hypot(dv[:, 0], dv[:, 1])
    r = radii[k]
    overlap = (d < r + radii) & (d > np.abs(r - radii))
    overlap[k] = False
    if not overlap.any():
        return np.empty(0), np.empty(0)
    dd, rr = d[overlap], radii[overlap]
    half = np.arccos(np.clip((r * r + dd * dd - rr * rr) / (2 * r * dd), -1.0, 1.0))
    centre = np.arctan2(dv[overlap, 1], dv[overlap, 0])
    return np.mod(centre - half, TWO_PI), 2 * half


def _disk_arcs(disks: Disks, node_circle, node_angle):
    """The arcs of the tangent graph: on each circle, between angularly consecutive nodes,
    where no other disk covers the circle.

    Returns node ids ``u, v`` (the arc runs counter-clockwise from ``u`` to ``v``), angular
    widths [rad] and lengths [m].
    """
    centers, radii = disks.centers, disks.radii
    arc_u, arc_v, arc_d = [], [], []
    on_circle = node_circle >= 0
    order = np.lexsort((node_angle, node_circle))
    order = order[on_circle[order]]
    circles_sorted = node_circle[order]
    bounds = np.searchsorted(circles_sorted, np.arange(len(radii) + 1))
    for k in range(len(radii)):
        idx = order[bounds[k]:bounds[k + 1]]
        if idx.size < 2:
            continue
        ang = node_angle[idx]
        nxt = np.roll(idx, -1)
        delta = np.mod(np.roll(ang, -1) - ang, TWO_PI)
        if idx.size == 2:
            delta = np.where(delta == 0, TWO_PI, delta)
        lo, width = _blocked_intervals(k, centers, radii)
        if lo.size:
            rel = np.mod(lo[None, :] - ang[:, None], TWO_PI)
            blocked = ((rel < delta[:, None]) | (rel + width[None, :] > TWO_PI)).any(axis=1)
            ok = ~blocked
            idx, nxt, delta = idx[ok], nxt[ok], delta[ok]
        arc_u.append(idx)
        arc_v.append(nxt)
        arc_d.append(delta)
    if not arc_u:
        return np.empty(0, dtype=int), np.empty(0, dtype=int), np.empty(0), np.empty(0)
    u, v, d = np.concatenate(arc_u), np.concatenate(arc_v), np.concatenate(arc_d)
    return u, v, d, np.maximum(radii[node_circle[u]] * d, 1e-12)


def _graph(start, goal, disks: Disks, bound: float):
    """Build and solve the pruned tangent graph. Returns (length, node path, node data) or
    None when the goal is not reachable in this graph."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    s, g = start, goal
    seg_p: list = []
    seg_q: list = []
    seg_cp: list = []
    seg_cq: list = []
    seg_ap: list = []
    seg_aq: list = []
    # Start and goal: straight segment, and tangents to every circle.
    seg_p.append(s[None, :])
    seg_q.append(g[None, :])
    seg_cp.append([-1])
    seg_cq.append([-2])
    seg_ap.append([0.0])
    seg_aq.append([0.0])
    for point, pid in ((s, -1), (g, -2)):
        pts, cid, ang = disks.tangent_points(point)
        seg_p.append(np.broadcast_to(point, pts.shape))
        seg_q.append(pts)
        seg_cp.append(np.full(len(cid), pid))
        seg_cq.append(cid)
        seg_ap.append(np.zeros(len(cid)))
        seg_aq.append(ang)
    if len(disks) > 1:
        p, q, ci, cj, ai, aj = disks.bitangents()
        seg_p.append(p)
        seg_q.append(q)
        seg_cp.append(ci)
        seg_cq.append(cj)
        seg_ap.append(ai)
        seg_aq.append(aj)
    P = np.concatenate(seg_p)
    Q = np.concatenate(seg_q)
    CP = np.concatenate([np.asarray(c) for c in seg_cp]).astype(int)
    CQ = np.concatenate([np.asarray(c) for c in seg_cq]).astype(int)
    AP = np.concatenate([np.asarray(a, dtype=float) for a in seg_ap])
    AQ = np.concatenate([np.asarray(a, dtype=float) for a in seg_aq])

    # Ellipse pruning, then the exact collision test on what is left.
    length = np.hypot(*(Q - P).T)
    via_p = np.hypot(*(P - s).T) + length + np.hypot(*(g - Q).T)
    via_q = np.hypot(*(Q - s).T) + length + np.hypot(*(g - P).T)
    keep = np.minimum(via_p, via_q) <= bound * (1 + 1e-12)
    P, Q, CP, CQ, AP, AQ, length = (x[keep] for x in (P, Q, CP, CQ, AP, AQ, length))
    free = ~disks.segments_blocked(P, Q)
    P, Q, CP, CQ, AP, AQ, length = (x[free] for x in (P, Q, CP, CQ, AP, AQ, length))
    m = len(P)
    if m == 0:
        return None

    # Nodes: 0 start, 1 goal, then one per segment end on a circle.
    def node_ids(cids, offset):
        ids = np.where(cids == -1, 0, np.where(cids == -2, 1, offset + np.arange(m)))
        return ids

    u = node_ids(CP, 2)
    v = node_ids(CQ, 2 + m)
    n_nodes = 2 + 2 * m
    node_circle = np.concatenate([[-1, -2], CP, CQ])
    node_angle = np.concatenate([[0.0, 0.0], AP, AQ])
    node_xy = np.concatenate([s[None, :], g[None, :], P, Q])
    arc_u, arc_v, arc_d, arc_w = _disk_arcs(disks, node_circle, node_angle)
    edges_u, edges_v, edges_w = [u, arc_u], [v, arc_v], [length, arc_w]

    eu = np.concatenate(edges_u)
    ev = np.concatenate(edges_v)
    ew = np.concatenate(edges_w)
    lo_, hi_ = np.minimum(eu, ev), np.maximum(eu, ev)
    key = lo_ * n_nodes + hi_
    uniq, inv = np.unique(key, return_inverse=True)
    best = np.full(len(uniq), np.inf)
    np.minimum.at(best, inv, ew)
    graph = coo_matrix((best, (uniq // n_nodes, uniq % n_nodes)), shape=(n_nodes, n_nodes))
    dist, pred = dijkstra(graph.tocsr(), directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        return None
    path = [1]
    while path[-1] != 0:
        path.append(int(pred[path[-1]]))
    path.reverse()
    # The edge used between consecutive path nodes: the lightest with that pair of ends.
    steps: list[tuple] = []
    for a, b in itertools.pairwise(path):
        pair = np.nonzero(((arc_u == a) & (arc_v == b)) | ((arc_u == b) & (arc_v == a)))[0]
        seg = np.nonzero(((u == a) & (v == b)) | ((u == b) & (v == a)))[0]
        seg_w = length[seg].min() if seg.size else math.inf
        if pair.size and arc_w[pair].min() < seg_w:
            e = pair[np.argmin(arc_w[pair])]
            # arc e runs counter-clockwise from arc_u[e] by arc_d[e]
            steps.append(("arc", node_circle[a], node_angle[a], arc_d[e],
                          1.0 if arc_u[e] == a else -1.0))
        else:
            steps.append(("segment",))
    return float(dist[1]), path, (node_xy, steps)


def _arc_points(center, radius, a0, delta, direction, step):
    """Vertices of the circumscribed polyline along an arc (its edges are tangent to the
    circle, so it never enters the disk), excluding both ends."""
    n = max(1, math.ceil(abs(delta) / step))
    d = delta / n
    k = np.arange(n)
    ang = a0 + direction * (k + 0.5) * d
    rad = radius / math.cos(d / 2)
    return center[None, :] + rad * np.column_stack([np.cos(ang), np.sin(ang)])


def _waypoints(path, data, disks, step):
    node_xy, steps = data
    pts = [node_xy[path[0]]]
    for b, how in zip(path[1:], steps):
        if how[0] == "arc":
            _, k, a0, d_ang, direction = how
            sub = step
            for _ in range(8):  # refine where a vertex would enter an overlapping disk
                verts = _arc_points(disks.centers[k], disks.radii[k], a0, d_ang, direction, sub)
                if not disks.contains(verts).any():
                    break
                sub /= 4
            pts.extend(verts)
        pts.append(node_xy[b])
    return np.array(pts)


def separated(start, goal, disks: Disks) -> bool:
    """Whether the union of the disks separates ``start`` from ``goal`` (walls one in).

    The union separates them only if one connected component of overlapping disks does
    (Janiszewski's theorem: two disjoint closed sets, neither separating two points, do not
    separate them together). A component can only enclose a point inside its bounding box,
    and it does when its own tangent graph, with no pruning, has no path from start to goal.
    """
    if len(disks) < 3:
        return False
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    c, r = disks.centers, disks.radii  # overlapping disks: disk geometry
    pairs = cKDTree(c).query_pairs(2.0 * float(r.max()), output_type="ndarray")
    if len(pairs) == 0:
        return False
    i, j = pairs[:, 0], pairs[:, 1]
    touch = np.hypot(*(c[i] - c[j]).T) < r[i] + r[j]
    i, j = i[touch], j[touch]
    n = len(r)
    graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    sizes = np.bincount(label, minlength=count)
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    for comp in np.nonzero(sizes >= 3)[0]:
        members = label == comp
        box = disks.subset(members).bounds()
        lo, hi = box[:, :2].min(axis=0), box[:, 2:].max(axis=0)
        inside = [bool(np.all(p >= lo) and np.all(p <= hi)) for p in (s, g)]
        if any(inside) and _graph(s, g, disks.subset(members), math.inf) is None:
            return True
    return False


def visibility_path(start, goal, disks: Disks, *, arc_step=math.radians(1.0),
                    initial_slack=1e-3) -> PlanResult:
    """Exact shortest path from ``start`` to ``goal`` among ``disks``.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m]; they must lie outside every disk.
    disks : Disks
        Blocking disks.
    arc_step : float
        Largest angle subtended by one segment of a sampled arc [rad].
    initial_slack : float
        The first pruning bound is the straight distance times ``1 + initial_slack``.

    Returns
    -------
    PlanResult
        ``optimal_length`` is the exact length; ``length`` that of the sampled waypoints.
    """
    t0 = time.perf_counter()
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    direct = math.hypot(*(g - s))
    if len(disks) == 0 or not disks.segments_blocked(s, g)[0]:
        wp = np.array([s, g])
        return PlanResult(True, "the straight line is free", "visibility", wp, direct,
                          direct, direct, tree_size=2,
                          planning_time=time.perf_counter() - t0)
    if separated(s, g, disks):
        return PlanResult(False, "the goal cannot be reached: restricted airspace walls it in "
                          "(or walls in the start)", "visibility", np.empty((0, 2)),
                          planning_time=time.perf_counter() - t0)
    lower = (np.hypot(*(disks.centers - s).T) + np.hypot(*(disks.centers - g).T)
             - 2 * disks.radii)
    reach = np.max(np.hypot(*(disks.centers - s).T) + disks.radii)
    reach_g = np.max(np.hypot(*(disks.centers - g).T) + disks.radii)
    complete_bound = 3 * reach + reach_g + direct
    bound = direct * (1 + initial_slack)
    rounds = 0
    while True:
        rounds += 1
        active = lower <= bound
        sub = disks.subset(active)
        found = _graph(s, g, sub, bound)
        complete = bool(active.all()) and bound >= complete_bound
        if found is not None and (found[0] <= bound * (1 + 1e-12) or complete):
            length, path, data = found
            wp = _waypoints(path, data, sub, arc_step)
            return PlanResult(True, f"exact shortest path ({rounds} pruning rounds, "
                              f"{int(active.sum())} of {len(disks)} disks)", "visibility", wp,
                              path_length(wp), path_length(wp), length,
                              tree_size=len(data[0]), planning_time=time.perf_counter() - t0)
        if found is None and complete:
            return PlanResult(False, "the goal cannot be reached: restricted airspace walls it "
                              "in (or walls in the start)", "visibility", np.empty((0, 2)),
                              planning_time=time.perf_counter() - t0)
        # Widen the bound. A path found among the active disks that also misses all the
        # others is feasible, so the optimum is no longer: its length is the final bound.
        # Otherwise grow geometrically in the excess over the straight line, so that it ends.
        if found is not None:
            wp = _waypoints(found[1], found[2], sub, arc_step)
            feasible = not disks.segments_blocked(wp[:-1], wp[1:]).any()
            bound = found[0] if feasible else max(found[0], direct + 2 * (bound - direct))
        else:
            bound = direct + 4 * (bound - direct)
        bound = min(bound, complete_bound)
