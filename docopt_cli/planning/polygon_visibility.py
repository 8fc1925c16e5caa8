"""The exact shortest path among polygons: a visibility graph over convex vertices, solved on
the polygons the route needs (a relaxation loop), with an ellipse bound on the nodes.

Among disjoint simple polygons the shortest path from ``s`` to ``g`` is a polyline whose inner
vertices are convex vertices of the polygons, each segment touching its end polygons without
crossing them (both neighbours of an end vertex on one side of the segment's line). The graph's
nodes are ``s``, ``g`` and the convex vertices; its edges are the free segments between nodes
that are tangent at both ends; Dijkstra (scipy's) finds the path. The path is exact for the
polygons given (no arcs, no sampling).

Bounded memory, so that a whole city costs what the route needs:

- **Relaxation.** Planning among a subset ``S`` of the polygons gives a path no longer than the
  true optimum (fewer obstacles). Start with ``S`` the polygons the straight line enters, plan,
  check the path against *all* polygons through their grid index, add those it enters, and
  repeat. A path that enters none is feasible and no longer than the optimum: it is optimal.
  Each round adds at least one polygon, so the loop ends; in practice after a few rounds with
  the polygons near the route.
- **Ellipse.** Every point of a path of length at most ``L`` lies in the ellipse with foci
  ``s``, ``g`` and major axis ``L``: nodes outside it and segments ``P -> Q`` with
  ``|sP| + |PQ| + |Qg| > L`` cannot be on it. The graph among ``S`` is built for a bound ``L``
  slightly above the current lower bound and widened until the path found is no longer than
  ``L`` (then it is the shortest among ``S``).
- Candidate pairs are generated and tested in chunks, so memory stays bounded by the free
  edges kept.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .geometry import path_length
from .polygons import Polygons, tangent_at
from .result import PlanResult


class _SegmentCache:
    """What earlier rounds learnt about segments between nodes (keyed by the nodes' global
    vertex ids): a segment blocked by some polygons stays blocked when polygons are added, and
    one found free in round ``r`` needs testing only against the polygons added since."""

    def __init__(self, polygons: Polygons, max_entries: int = 3_000_000):
        self.polygons = polygons
        self.max_entries = max_entries  # about 100 bytes each
        self.blocked: set[int] = set()
        self.free: dict[int, int] = {}
        self.added: list[np.ndarray] = []  # polygon positions added in each round
        self._since: dict[int, Polygons] = {}

    def new_round(self, added: np.ndarray) -> None:
        self.added.append(np.asarray(added, dtype=np.int64))
        self._since = {}

    @property
    def round(self) -> int:
        return len(self.added) - 1

    def since(self, r: int) -> Polygons:
        """The polygons added after round ``r``."""
        if r not in self._since:
            self._since[r] = self.polygons.subset(np.unique(np.concatenate(self.added[r + 1:])))
        return self._since[r]

    def blocked_from(self, origin, ends, keys, sub: Polygons) -> np.ndarray:
        """Whether each segment ``origin -> ends[k]`` enters a polygon of ``sub`` (the round's
        polygons), using and updating what is known."""
        now = self.round
        known = np.fromiter((k in self.blocked for k in keys), dtype=bool, count=len(keys))
        seen = np.fromiter((self.free.get(k, -1) for k in keys), dtype=np.int64,
                           count=len(keys))
        out = known.copy()
        todo = ~known & (seen < now)
        for r in np.unique(seen[todo]):
            idx = np.nonzero(todo & (seen == r))[0]
            against = sub if r < 0 else self.since(int(r))
            hit = against.segments_blocked(np.broadcast_to(origin, (idx.size, 2)), ends[idx],
                                           ends_free=True)
            out[idx] = hit
        if len(self.blocked) + len(self.free) > self.max_entries:
            return out  # full: memory stays bounded, later rounds test again
        for k, b, t in zip(keys, out.tolist(), todo.tolist()):
            if t:
                if b:
                    self.blocked.add(k)
                    self.free.pop(k, None)
                else:
                    self.free[k] = now
        return out


def _graph(s, g, sub: Polygons, bound: float, vertex_ids=None, cache=None, stretch=None):
    """Shortest path among ``sub`` through nodes inside the ellipse of ``bound``, by A* with
    the straight distance to the goal as heuristic and edges tested when their first end is
    expanded (lazily): only nodes ``v`` with ``d(s, v) + |v g| <= bound`` are expanded, and
    from each only the tangent segments that could still improve a node within the bound.

    ``vertex_ids`` (global ids of ``sub``'s vertices) and ``cache`` (a :class:`_SegmentCache`)
    let rounds share their segment tests. ``stretch(theta)``, when given, multiplies the
    length of a segment of heading ``theta`` (at least 1: a uniform wind's cost per metre over
    its smallest value), so that edges are directed; lengths stay lower bounds of the cost, and
    the heuristic and the ellipse stay admissible.

    Returns ``(length, waypoints, nodes)`` or None when no path within ``bound`` exists.
    """
    import heapq

    V = sub.vertices
    cv = np.nonzero(sub.convex)[0]
    if cv.size:
        ell = np.hypot(*(V[cv] - s).T) + np.hypot(*(V[cv] - g).T)
        cv = cv[ell <= bound * (1 + 1e-12)]
    pts = np.concatenate([s[None, :], g[None, :], V[cv]])
    prev = np.concatenate([s[None, :], g[None, :], V[sub.prev[cv]]])
    nxt = np.concatenate([s[None, :], g[None, :], V[sub.next[cv]]])
    k = len(pts)
    ids = None
    if cache is not None and vertex_ids is not None:
        ids = np.concatenate([[0, 1], np.asarray(vertex_ids)[cv] + 2]).astype(np.int64)
        span = len(cache.polygons.vertices) + 2  # the same keys in every round
    h = np.hypot(*(pts - g).T)
    cost = np.full(k, np.inf)
    parent = np.full(k, -1, dtype=np.int64)
    closed = np.zeros(k, dtype=bool)
    cost[0] = 0.0
    heap = [(float(h[0]), 0)]
    limit = bound * (1 + 1e-12)
    while heap:
        f, v = heapq.heappop(heap)
        if closed[v] or f > cost[v] + h[v] + 1e-9 * (1.0 + f):
            continue  # a stale entry
        if f > limit:
            return None
        closed[v] = True
        if v == 1:
            path = [1]
            while path[-1] != 0:
                path.append(int(parent[path[-1]]))
            return float(cost[1]), pts[path[::-1]], k
        d = pts - pts[v]
        length = np.hypot(d[:, 0], d[:, 1])
        if stretch is not None:
            length = length * stretch(np.mod(np.arctan2(d[:, 0], d[:, 1]), 2.0 * math.pi))
        reach = cost[v] + length
        w = np.nonzero(~closed & (reach + h <= limit) & (reach < cost) & (length > 0))[0]
        if w.size == 0:
            continue
        dw = d[w]
        ok = tangent_at(pts[w], prev[w], nxt[w], -dw)
        if v > 1:
            ok &= tangent_at(np.broadcast_to(pts[v], dw.shape), np.broadcast_to(prev[v], dw.shape),
                             np.broadcast_to(nxt[v], dw.shape), dw)
        w = w[ok]
        if w.size == 0:
            continue
        if ids is not None and cache is not None:
            a, b = np.minimum(ids[v], ids[w]), np.maximum(ids[v], ids[w])
            free = ~cache.blocked_from(pts[v], pts[w], (a * span + b).tolist(), sub)
        else:
            free = ~sub.segments_blocked(np.broadcast_to(pts[v], (w.size, 2)), pts[w],
                                         ends_free=True)
        w = w[free]
        cost[w] = reach[w]
        parent[w] = v
        for j, fj in zip(w.tolist(), (reach[w] + h[w]).tolist()):
            heapq.heappush(heap, (fj, j))
    return None


def _near_path(polygons: Polygons, waypoints, margin: float) -> np.ndarray:
    """Positions of the polygons whose boxes come within ``margin`` [m] of the polyline."""
    a, b = waypoints[:-1], waypoints[1:]
    seg, edge = polygons.edges_near(a, b)  # a superset of the edges near the segments
    if seg.size == 0:
        return np.empty(0, np.int64)
    box = polygons.bounds()
    poly = polygons.poly_of[edge]
    cand = np.unique(poly)
    # Distance from each candidate box to the path: exact enough through the segments'
    # distance to the box centre less half its diagonal (a lower bound of the true distance).
    c = 0.5 * (box[cand, :2] + box[cand, 2:])
    r = 0.5 * np.hypot(box[cand, 2] - box[cand, 0], box[cand, 3] - box[cand, 1])
    ab = b - a
    len2 = np.maximum((ab * ab).sum(axis=1), 1e-300)
    t = np.clip(((c[:, None, :] - a[None]) * ab[None]).sum(-1) / len2[None], 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    dist = np.sqrt(((c[:, None, :] - closest) ** 2).sum(-1)).min(axis=1) - r
    return cand[dist <= margin]


def polygon_visibility_path(start, goal, polygons: Polygons, *, initial_slack=1e-3,
                            margin: float | None = None, max_rounds: int = 10_000,
                            time_limit: float | None = None, edge_cost=None) -> PlanResult:
    """Exact shortest path from ``start`` to ``goal`` among disjoint simple polygons.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every polygon (or on a boundary).
    polygons : Polygons
        Blocking polygons, disjoint (merged where they touch), without holes.
    initial_slack : float
        The first ellipse bound is the lower bound (the straight distance, later the last
        relaxed optimum) times ``1 + initial_slack``.
    margin : float, optional
        Each relaxation also adds the polygons whose boxes come within ``margin`` [m] of the
        path (fewer rounds, larger graphs; default 0).
    max_rounds : int
        Safety limit on relaxation and widening rounds.
    time_limit : float, optional
        Give up (``success`` False) after a round that ends past this many seconds [s].
    edge_cost : HeadingCost, optional
        A uniform wind's directed cost per metre against heading (convex in the displacement:
        free-space optima stay straight, so the graph over convex vertices still holds the
        optimum); the search then minimizes that cost, with every bound scaled by its smallest
        value over all headings.

    Returns
    -------
    PlanResult
        ``optimal_length`` equals ``length`` (the path is a polyline); ``tree_size`` is the
        number of nodes of the last graph.
    """
    t0 = time.perf_counter()
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    direct = math.hypot(*(g - s))
    unit, stretch, widest = 1.0, None, 1.0  # costs are lengths
    if edge_cost is not None:
        unit = float(edge_cost.per_metre)

        def stretch(theta):
            return edge_cost.per_metre_at(theta) / unit
        widest = float(np.max(edge_cost.per_metre_table)) / unit
    hit = polygons.entered(s[None, :], g[None, :])
    if len(polygons) == 0 or hit.size == 0:
        wp = np.array([s, g])
        cost = direct if edge_cost is None else float(edge_cost(s, g))
        return PlanResult(True, "the straight line is free", "visibility", wp, direct,
                          cost=cost, optimal_length=direct, tree_size=2,
                          planning_time=time.perf_counter() - t0)
    if stretch is not None:  # the straight line is the free-space optimum: a lower bound
        direct = direct * float(stretch(np.mod(math.atan2(*(g - s)), 2.0 * math.pi)))
    margin = 0.0 if margin is None else float(margin)
    active = np.zeros(len(polygons), dtype=bool)
    active[hit] = True
    vertex_ids = np.arange(len(polygons.vertices))
    counts = np.diff(polygons.offsets)
    cache = _SegmentCache(polygons)
    cache.new_round(hit)
    lower = direct
    bound = direct * (1 + initial_slack)
    relaxations = widenings = 0
    nodes = 0
    for _ in range(max_rounds):
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            return PlanResult(False, f"the exact planner gave up after {time_limit:g} s "
                              f"({relaxations} relaxation rounds, {int(active.sum())} of "
                              f"{len(polygons)} polygons)", "visibility", np.empty((0, 2)),
                              planning_time=time.perf_counter() - t0)
        sub = polygons.subset(active)
        b = sub.bounds()
        corners = np.stack([b[:, [0, 1]], b[:, [2, 1]], b[:, [0, 3]], b[:, [2, 3]]], axis=1)
        # Every node lies within this ellipse, so every path among them is this long at most
        # (times the widest stretch of a heading): with no path by then, there is none.
        complete_bound = widest * float((np.hypot(*(corners - s).T)
                                         + np.hypot(*(corners - g).T)).max())
        found = _graph(s, g, sub, bound, vertex_ids[np.repeat(active, counts)], cache, stretch)
        if found is None or found[0] > bound * (1 + 1e-12):
            if found is None and bound >= complete_bound:
                return PlanResult(False, "the goal cannot be reached: restricted airspace walls "
                                  "it in (or walls in the start)", "visibility",
                                  np.empty((0, 2)), planning_time=time.perf_counter() - t0)
            widenings += 1
            if found is not None:
                bound = found[0]  # a path of this length exists among these polygons
            else:
                bound = min(direct + 2.0 * (bound - direct), complete_bound)
            continue
        length, wp, nodes = found
        new = polygons.entered(wp[:-1], wp[1:])
        new = new[~active[new]]
        if new.size and margin > 0:
            # Also the polygons close to the path: they are the next ones it would meet.
            near = _near_path(polygons, wp, margin)
            new = np.union1d(new, near[~active[near]])
        if new.size == 0:
            what = "shortest path" if edge_cost is None else "minimum-cost path in this wind"
            return PlanResult(True, f"exact {what} ({relaxations + 1} relaxation rounds, "
                              f"{int(active.sum())} of {len(polygons)} polygons, {nodes} nodes)",
                              "visibility", wp, path_length(wp), cost=length * unit,
                              optimal_length=path_length(wp), tree_size=nodes,
                              planning_time=time.perf_counter() - t0)
        relaxations += 1
        active[new] = True
        cache.new_round(new)
        lower = max(lower, length)  # more polygons never make the optimum shorter
        bound = lower * (1 + initial_slack) + (lower - direct) * 0.05
    return PlanResult(False, f"the exact planner stopped after {max_rounds} rounds", "visibility",
                      np.empty((0, 2)), planning_time=time.perf_counter() - t0)
