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

from ..constants import TWO_PI
from ..obstacles.polygons import Polygons, tangent_at
from ..paths import path_length
from ..result import MESSAGES, PlanResult, PlanStatus


class _SegmentCache:
    """What earlier rounds learnt about segments between nodes (keyed by the nodes' global
    vertex ids): a segment blocked by some polygons stays blocked when polygons are added, and
    one found free in round ``r`` needs testing only against the polygons added since.

    The keys live in a sorted array (looked up with a binary search, a batch at a time); new
    entries wait in a list and are merged when it grows or a search ends.
    """

    #: Status of a blocked segment (free ones store the round they were found free in).
    BLOCKED = -2

    def __init__(self, polygons: Polygons, max_entries: int = 3_000_000):
        self.polygons = polygons
        self.max_entries = max_entries  # about 16 bytes each
        self.keys = np.empty(0, np.int64)
        self.status = np.empty(0, np.int64)
        self._new_keys: list[np.ndarray] = []
        self._new_status: list[np.ndarray] = []
        self._new_count = 0
        self.added: list[np.ndarray] = []  # polygon positions added in each round
        self._since: dict[int, Polygons] = {}

    def new_round(self, added: np.ndarray) -> None:
        self.merge()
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

    def merge(self) -> None:
        """Fold the new entries into the sorted store (a later entry of a key wins)."""
        if not self._new_count:
            return
        keys = np.concatenate([self.keys, *self._new_keys])
        status = np.concatenate([self.status, *self._new_status])
        self._new_keys, self._new_status, self._new_count = [], [], 0
        order = np.argsort(keys, kind="stable")
        keys, status = keys[order], status[order]
        last = np.ones(len(keys), dtype=bool)
        last[:-1] = keys[1:] != keys[:-1]
        self.keys, self.status = keys[last], status[last]

    def lookup(self, keys: np.ndarray) -> np.ndarray:
        """The stored status of each key: :data:`BLOCKED`, the round it was found free in,
        or -1 when unknown."""
        out = np.full(len(keys), -1, dtype=np.int64)
        if len(self.keys) == 0 or len(keys) == 0:
            return out
        at = np.minimum(np.searchsorted(self.keys, keys), len(self.keys) - 1)
        hit = self.keys[at] == keys
        out[hit] = self.status[at[hit]]
        return out

    def blocked(self, origins, ends, keys, sub: Polygons) -> np.ndarray:
        """Whether each segment ``origins[k] -> ends[k]`` enters a polygon of ``sub`` (the
        round's polygons), using and updating what is known."""
        now = self.round
        seen = self.lookup(keys)
        out = seen == self.BLOCKED
        todo = ~out & (seen < now)
        for r in np.unique(seen[todo]):
            idx = np.nonzero(todo & (seen == r))[0]
            against = sub if r < 0 else self.since(int(r))
            out[idx] = against.segments_blocked(origins[idx], ends[idx], ends_free=True)
        if len(self.keys) + self._new_count > self.max_entries:
            return out  # full: memory stays bounded, later rounds test again
        t = np.nonzero(todo)[0]
        if t.size:
            self._new_keys.append(keys[t])
            self._new_status.append(np.where(out[t], self.BLOCKED, now))
            self._new_count += t.size
            if self._new_count > max(100_000, len(self.keys) // 4):
                self.merge()
        return out


class _Occluders:
    """Directions from a node that certainly enter a polygon before a given distance: the
    angles its nearest polygon edges subtend.

    A segment from ``v`` whose direction lies strictly inside the angle an edge subtends from
    ``v``, and that ends beyond the edge, crosses the edge properly in the edge's interior: it
    enters that polygon, whatever the polygon's shape. For each node the ``nearest`` edges (by
    their midpoints) give angular intervals, shrunk at each end so that the edge's ends lie
    at least :data:`MARGIN` from the segment's line; edges that pass within ``MARGIN`` of
    ``v``, or seen so obliquely that a crossing could be shallower than ``MARGIN``, are left
    out. A candidate farther than every kept edge (plus ``MARGIN / sin`` of the most oblique
    incidence) whose direction falls in the union of the intervals is blocked; the exact test
    would find the same crossing, with margins far above its tolerance.
    """

    #: Smallest clearance [m] of every crossing the filter relies on (the exact test's
    #: tolerance is 1e-6 m).
    MARGIN = 1e-2

    def __init__(self, sub: Polygons, nearest: int = 48):
        from scipy.spatial import cKDTree

        self.a = sub.vertices
        self.b = sub.vertices[sub.next]
        self.k = min(nearest, len(self.a))
        self.tree = cKDTree(0.5 * (self.a + self.b)) if self.k else None

    def blocked(self, src_pts, rows, target):
        """Whether the segment from ``src_pts[rows[j]]`` to ``target[j]`` certainly enters a
        polygon (False where the filter cannot tell)."""
        out = np.zeros(len(rows), dtype=bool)
        if self.tree is None or len(rows) == 0:
            return out
        m = len(src_pts)
        _, e = self.tree.query(src_pts, k=self.k)
        e = np.asarray(e, dtype=np.int64).reshape(m, self.k)
        row = np.repeat(np.arange(m), self.k)
        a, b = self.a[e.ravel()] - src_pts[row], self.b[e.ravel()] - src_pts[row]
        ra, rb = np.hypot(a[:, 0], a[:, 1]), np.hypot(b[:, 0], b[:, 1])
        ab = b - a
        ell = np.hypot(ab[:, 0], ab[:, 1])
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]  # > 0: b counter-clockwise of a
        perp = np.abs(cross) / np.where(ell > 0, ell, 1.0)  # distance of v from the line
        rmax = np.maximum(ra, rb)
        rmin = np.minimum(ra, rb)
        tol = self.MARGIN
        # sin of the most oblique incidence is perp / rmax; keep edges seen at 0.01 or more.
        use = (ell > 0) & (rmin > 10.0 * tol) & (perp > 0.01 * rmax) & (perp > tol)
        lo_vec = np.where((cross > 0)[:, None], a, b)
        width = np.arccos(np.clip((a * b).sum(axis=1) / np.maximum(ra * rb, 1e-300), -1, 1))
        r_lo = np.where(cross > 0, ra, rb)
        r_hi = np.where(cross > 0, rb, ra)
        d_lo = 2.0 * tol / np.maximum(r_lo, 1e-300)
        d_hi = 2.0 * tol / np.maximum(r_hi, 1e-300)
        lo = np.mod(np.arctan2(lo_vec[:, 1], lo_vec[:, 0]) + d_lo, TWO_PI)
        width = width - d_lo - d_hi
        use &= width > 0
        # Beyond every kept edge by enough that the crossing is at least tol deep.
        reach = np.where(use, rmax * (1.0 + 100.0 * tol / np.maximum(perp, 1e-300)) + tol,
                         0.0)
        far = reach.reshape(m, self.k).max(axis=1)
        row, lo, width = row[use], lo[use], width[use]
        if row.size == 0:
            return out
        # Merge the intervals of each node into runs (as _SubsetIndex does for circles).
        wrap = lo + width > TWO_PI
        key = np.concatenate([row, row[wrap]]).astype(float) * (2.0 * TWO_PI)
        s_lo = np.concatenate([lo, np.zeros(int(wrap.sum()))])
        s_hi = np.concatenate([np.minimum(lo + width, TWO_PI), lo[wrap] + width[wrap] - TWO_PI])
        enc_lo, enc_hi = key + s_lo, key + s_hi
        order = np.argsort(enc_lo)
        enc_lo, enc_hi = enc_lo[order], enc_hi[order]
        run_hi = np.maximum.accumulate(enc_hi)
        new_run = np.ones(len(enc_lo), dtype=bool)
        new_run[1:] = enc_lo[1:] > run_hi[:-1]
        first = np.nonzero(new_run)[0]
        last = np.append(first[1:], len(enc_lo)) - 1
        run_lo, run_hi = enc_lo[first], run_hi[last]
        d = target - src_pts[rows]
        dist = np.hypot(d[:, 0], d[:, 1])
        ang = np.mod(np.arctan2(d[:, 1], d[:, 0]), TWO_PI)
        enc = rows * (2.0 * TWO_PI) + ang
        at = np.maximum(np.searchsorted(run_lo, enc, side="right") - 1, 0)
        # Closed ends: the intervals were shrunk already (and a split at 0 is no end).
        out = (run_lo[at] <= enc) & (enc <= run_hi[at]) & (dist > far[rows])
        return out


#: Open nodes expanded together, as one batch of array operations.
BATCH = 32


def _turns(pts, prev, nxt, parent, src):
    """What the taut test needs of each source node: the unit vector of its arrival from its
    parent, of its two polygon edges, and the side ``sigma`` (+1 left, -1 right) its polygon
    lies on; ``sigma`` is 0 where nothing is pruned (the start, the goal, no parent yet, or an
    arrival along both edges)."""
    def unit(x):
        n = np.hypot(x[:, 0], x[:, 1])
        return x / np.where(n > 0, n, 1.0)[:, None]

    par = parent[src]
    a = unit(pts[src] - pts[np.maximum(par, 0)])
    e1, e2 = unit(prev[src] - pts[src]), unit(nxt[src] - pts[src])
    side = (a[:, 0] * e1[:, 1] - a[:, 1] * e1[:, 0]) + (a[:, 0] * e2[:, 1] - a[:, 1] * e2[:, 0])
    sigma = np.where(np.abs(side) > 1e-12, np.sign(side), 0.0)
    sigma[(src <= 1) | (par < 0)] = 0.0
    return a, e1, e2, sigma


def _taut(turns, rows, out, length):
    """Whether the path that reaches source ``rows[j]`` (of :func:`_turns`) and leaves along
    ``out[j]`` (of ``length[j]``) is tangent and taut there: it turns towards the source's
    polygon (or goes straight on) and keeps the polygon on that side of the outgoing line,
    as of the incoming one.

    A shortest path is taut at every vertex: where it turns away from the polygon, or past
    it, a short cut near the vertex is free and shorter. So an optimal continuation from a
    node reached optimally is taut with respect to any optimal parent; a node reached at a
    higher cost is expanded again when its cost falls. Only clear failures are pruned.
    """
    a, e1, e2, sigma = (x[rows] for x in turns)
    bx, by = out[:, 0], out[:, 1]
    tiny = 1e-9 * length
    turn = sigma * (a[:, 0] * by - a[:, 1] * bx)
    c1 = sigma * (bx * e1[:, 1] - by * e1[:, 0])
    c2 = sigma * (bx * e2[:, 1] - by * e2[:, 0])
    return (sigma == 0) | ((turn >= -tiny) & (c1 >= -tiny) & (c2 >= -tiny))


def _graph(s, g, sub: Polygons, bound: float, vertex_ids=None, cache=None, stretch=None):
    """Shortest path among ``sub`` through nodes inside the ellipse of ``bound``, by A* with
    the straight distance to the goal as heuristic and edges tested when their first end is
    expanded (lazily): only nodes ``v`` with ``d(s, v) + |v g| <= bound`` are expanded, and
    from each only the tangent segments that could still improve a node within the bound.

    The open nodes are expanded up to :data:`BATCH` at a time, in the order of ``g + h``, with
    their segments tested together. A node of a batch may be reached more cheaply by another
    one of the same batch after it was expanded; it is then opened again (A* with
    re-expansion, exact for a consistent heuristic). The search stops when the cheapest open
    node's ``g + h`` reaches the goal's cost: no open node can then improve it.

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
    expanded = np.full(k, np.inf)  # the cost each node had when last expanded
    parent = np.full(k, -1, dtype=np.int64)
    cost[0] = 0.0
    heap = [(float(h[0]), 0)]
    occluders = _Occluders(sub)
    limit = bound * (1 + 1e-12)
    try:
        while heap:
            batch: list[int] = []
            while heap and len(batch) < BATCH:
                f, node = heap[0]
                if cost[node] >= expanded[node] or f > cost[node] + h[node] + 1e-9 * (1.0 + f):
                    heapq.heappop(heap)  # stale: superseded, or already expanded at this cost
                    continue
                if f >= cost[1] * (1 - 1e-15) or f > limit:
                    break  # no open node can improve the goal
                heapq.heappop(heap)
                batch.append(node)
            if not batch:
                break
            src = np.array(batch, dtype=np.int64)
            expanded[src] = cost[src]
            upper = min(limit, float(cost[1]))
            d = pts[None, :, :] - pts[src][:, None, :]  # (batch, k, 2)
            length = np.hypot(d[..., 0], d[..., 1])
            if stretch is not None:
                length = length * stretch(np.mod(np.arctan2(d[..., 0], d[..., 1]),
                                                 2.0 * math.pi))
            reach = cost[src][:, None] + length
            bi, w = np.nonzero((reach + h[None, :] <= upper) & (reach < cost[None, :])
                               & (length > 0))
            if w.size == 0:
                continue
            v = src[bi]
            dw = pts[w] - pts[v]
            # The source's side first (tangent, and taut after its parent), then the target's.
            inner = np.nonzero(v > 1)[0]
            if inner.size:
                vi = v[inner]
                if stretch is None:
                    turns = _turns(pts, prev, nxt, parent, src)
                    ok = _taut(turns, bi[inner], dw[inner], length[bi[inner], w[inner]])
                    loose = turns[3][bi[inner]] == 0  # no taut test: the tangent one
                    if loose.any():
                        li = np.nonzero(loose)[0]
                        ok[li] = tangent_at(pts[vi[li]], prev[vi[li]], nxt[vi[li]],
                                            dw[inner[li]])
                else:
                    ok = tangent_at(pts[vi], prev[vi], nxt[vi], dw[inner])
                keep = np.ones(len(v), dtype=bool)
                keep[inner[~ok]] = False
                bi, v, w, dw = bi[keep], v[keep], w[keep], dw[keep]
            ok = tangent_at(pts[w], prev[w], nxt[w], -dw)
            bi, v, w = bi[ok], v[ok], w[ok]
            if w.size == 0:
                continue
            hidden = occluders.blocked(pts[src], bi, pts[w])
            bi, v, w = bi[~hidden], v[~hidden], w[~hidden]
            if w.size == 0:
                continue
            if ids is not None and cache is not None:
                a, b = np.minimum(ids[v], ids[w]), np.maximum(ids[v], ids[w])
                free = ~cache.blocked(pts[v], pts[w], a * span + b, sub)
            else:
                free = ~sub.segments_blocked(pts[v], pts[w], ends_free=True)
            bi, v, w = bi[free], v[free], w[free]
            if w.size == 0:
                continue
            r = reach[bi, w]
            order = np.lexsort((r, w))  # the cheapest source of each target first
            v, w, r = v[order], w[order], r[order]
            first = np.ones(len(w), dtype=bool)
            first[1:] = w[1:] != w[:-1]
            v, w, r = v[first], w[first], r[first]
            cost[w] = r
            parent[w] = v
            for j, fj in zip(w.tolist(), (r + h[w]).tolist()):
                heapq.heappush(heap, (fj, j))
    finally:
        if cache is not None:
            cache.merge()
    if not np.isfinite(cost[1]):
        return None
    path = [1]
    while path[-1] != 0:
        path.append(int(parent[path[-1]]))
    return float(cost[1]), pts[path[::-1]], k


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
        widest = edge_cost.per_metre_max / unit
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
    # A path that follows the straight line and, at each polygon it meets, goes the shorter
    # way round its boundary from where the line first enters it to where the line last
    # leaves it (at most half the perimeter) is free (the polygons are disjoint): the optimum
    # is this long at most (times the widest stretch of a heading), so with no path by then
    # there is none.
    edges = polygons.vertices[polygons.next] - polygons.vertices
    perimeter = np.bincount(polygons.poly_of, np.hypot(*edges.T), len(polygons))
    complete_bound = widest * (math.hypot(*(g - s)) + 0.5 * float(perimeter[hit].sum()))
    relaxations = widenings = 0
    nodes = 0
    for _ in range(max_rounds):
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            return PlanResult(False, f"the exact planner gave up after {time_limit:g} s "
                              f"({relaxations} relaxation rounds, {int(active.sum())} of "
                              f"{len(polygons)} polygons)", "visibility", np.empty((0, 2)),
                              planning_time=time.perf_counter() - t0,
                              status=PlanStatus.TIME_LIMIT)
        sub = polygons.subset(active)
        found = _graph(s, g, sub, bound, vertex_ids[np.repeat(active, counts)], cache, stretch)
        if found is None or found[0] > bound * (1 + 1e-12):
            if found is None and bound >= complete_bound:
                return PlanResult(False, MESSAGES[PlanStatus.WALLED_IN], "visibility",
                                  np.empty((0, 2)), planning_time=time.perf_counter() - t0,
                                  status=PlanStatus.WALLED_IN)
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
