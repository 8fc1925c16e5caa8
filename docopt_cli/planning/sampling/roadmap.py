"""An informed batch roadmap: the first path of informed RRT* on large dense cities.

One tree grown sample by sample in Python reaches across a dense city late in a one-second
budget, and the route it happens to take (the side on which it passes each building) is one
that shortening cannot leave. A roadmap of a batch of samples tests its edges all at once, and
its shortest path weighs every route the samples allow. Each batch:

1. Draw ``batch`` uniform samples of the informed ellipse ``|x - s| + |x - g| <= c`` within
   the planning area (Gammell et al. 2014), drop those inside obstacles, and keep the earlier
   batches' nodes that lie in it, the incumbent path's vertices, and its edges.
2. Join every node to its ``neighbours`` nearest (PRM*'s k-nearest roadmap, Karaman &
   Frazzoli 2011), test the edges against the obstacles in a few large calls (all of them
   again each batch: the earlier batches' edges are not kept), and find the shortest path
   from the start with Dijkstra's algorithm.
3. Any-angle rounds: a roadmap path zigzags between its samples (several per cent longer
   than a taut line), and that noise hides which route is shorter. Each round tests, for
   every node, the segments to its 2nd, 4th, 6th ... ancestor in the shortest-path tree, one
   level after another while they stay free, adds the free ones as edges, and runs Dijkstra
   again: every branch of the tree straightens, not only the goal's, so the routes compete
   at nearly their taut lengths.
4. The goal's path, shortened (``shorten``), becomes the incumbent if it is shorter; its
   length ``c`` bounds the next batch's ellipse.

Before the first path, ``c`` is the straight distance times ``1 + slack``, the slack
multiplied by :data:`WIDEN` after each batch without a path (until the ellipse holds the
whole area): narrow ellipses first, where samples are dense. It is a sampling planner
throughout (only samples, their edges and shortening; nothing of the exact planner), for
any :class:`~docopt_cli.planning.obstacles.base.Obstacles` (disks, polygons or another
kind), for costs proportional to length.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from ..obstacles.base import Obstacles
from ..paths import path_length
from ..result import PlanResult
from .informed import ellipse_points

#: Samples drawn a batch.
BATCH = 12000
#: Nearest neighbours each node is joined to.
NEIGHBOURS = 16
#: Any-angle rounds a batch.
ROUNDS = 3
#: Ancestor levels a round tests.
LEVELS = 8
#: Generations between the ancestors a round tests (the 2nd, 4th, ... 16th with 2 and 8
#: levels); 0 doubles them (the 2nd, 4th, 8th ... 256th).
STRIDE = 2
#: Relative slack of the first ellipse over the straight distance.
SLACK = 0.01
#: Factor of the slack after a batch that found no path.
WIDEN = 4.0
#: Edges tested at once (the deadline is checked between chunks).
EDGE_CHUNK = 16384
#: Memory of a roadmap node with its edges, tested and untested, a neighbour [bytes] (peak
#: measured by tracemalloc: about 1,560 bytes a node with 16 neighbours).
NODE_BYTES = 100


def _dijkstra(points, ea, eb, m):
    """Distances and predecessors from node 0 over the undirected edges ``ea - eb``."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    w = np.hypot(*(points[ea] - points[eb]).T)
    graph = csr_matrix((w, (ea, eb)), shape=(m, m))
    return dijkstra(graph, directed=False, indices=0, return_predecessors=True)


def _unique_edges(ea, eb, m):
    """Undirected edges without repeats (the sparse matrix would add the weights of
    repeats) or loops, sorted by their key ``min * m + max``."""
    lo, hi = np.minimum(ea, eb), np.maximum(ea, eb)
    key = np.sort(lo[lo != hi] * m + hi[lo != hi])
    if key.size:
        key = key[np.concatenate([[True], key[1:] != key[:-1]])]
    return key // m, key % m


def _free(obstacles, a, b, late):
    """Whether each segment ``a[k] -> b[k]`` misses the obstacles, tested
    :data:`EDGE_CHUNK` at a time until ``late()``: the untested count as blocked (a sparser
    roadmap, never a colliding edge)."""
    out = np.zeros(len(a), dtype=bool)
    for k in range(0, len(a), EDGE_CHUNK):
        if k and late():
            break
        out[k:k + EDGE_CHUNK] = ~obstacles.segments_blocked(a[k:k + EDGE_CHUNK],
                                                            b[k:k + EDGE_CHUNK])
    return out


def _straighten(points, ea, eb, dist, pred, obstacles, levels, late):
    """One any-angle round: the free segments from each reached node to its ancestors in the
    shortest-path tree, :data:`STRIDE` generations apart (a level tested only where the one
    before was free), as new edges."""
    m = len(points)
    parent = np.where(pred >= 0, pred, np.arange(m))
    node = np.nonzero((parent != np.arange(m)) & np.isfinite(dist))[0]
    anc = parent[node] if STRIDE == 0 else node
    jump = parent
    new_a, new_b = [], []
    for _ in range(levels):
        if STRIDE == 0:
            anc = jump[anc]
            jump = jump[jump]
        else:
            for _ in range(STRIDE):
                anc = parent[anc]
        keep = anc != node
        node, anc = node[keep], anc[keep]
        if not node.size:
            break
        if late():
            break
        free = _free(obstacles, points[node], points[anc], late)
        new_a.append(node[free])
        new_b.append(anc[free])
        node, anc = node[free], anc[free]
        at_root = anc == 0
        node, anc = node[~at_root], anc[~at_root]
    if not new_a:
        return ea, eb, 0
    na, nb = np.concatenate(new_a), np.concatenate(new_b)
    ea, eb = _unique_edges(np.concatenate([ea, na]), np.concatenate([eb, nb]), m)
    return ea, eb, len(na)



def roadmap_path(start, goal, obstacles: Obstacles, area, *, rng: np.random.Generator,
                 samples: int | None = None, deadline: float | None = None,
                 shorten: Callable[[np.ndarray, float | None], np.ndarray] | None = None,
                 batch: int | None = None, neighbours: int | None = None,
                 rounds: int | None = None, levels: int | None = None,
                 slack: float | None = None, memory_limit: float | None = None) -> PlanResult:
    """The informed batch roadmap (module docstring) from ``start`` to ``goal``.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every obstacle.
    obstacles : Obstacles
        Restricted airspace.
    area : (xmin, ymin, xmax, ymax)
        Planning area for the samples [m].
    rng : numpy.random.Generator
        Source of the samples.
    samples : int, optional
        Samples to draw at most (those in the area and the ellipse, free or not).
    deadline : float, optional
        A ``time.perf_counter()`` value: no batch starts after it, and ``shorten`` is given
        it. One of ``samples`` and ``deadline`` is needed.
    shorten : callable, optional
        ``shorten(waypoints, deadline)``: a shorter collision-free path (for instance
        :func:`~docopt_cli.planning.sampling.shortcut.shortcut`); none by default.
    batch, neighbours, rounds, levels, slack : optional
        :data:`BATCH`, :data:`NEIGHBOURS`, :data:`ROUNDS`, :data:`LEVELS` and :data:`SLACK`
        by default.
    memory_limit : float, optional
        Bytes the roadmap may take (:data:`NODE_BYTES` a node and neighbour): batches
        shrink to fit.

    Returns
    -------
    PlanResult
        ``planner`` "roadmap"; ``waypoints`` the best path (shortened); ``samples`` those
        drawn; ``tree_size`` the nodes of the last roadmap; ``history`` a row (samples,
        best length, time) after each batch.
    """
    t0 = time.perf_counter()
    batch = BATCH if batch is None else batch
    neighbours = NEIGHBOURS if neighbours is None else neighbours
    rounds = ROUNDS if rounds is None else rounds
    levels = LEVELS if levels is None else levels
    slack = SLACK if slack is None else slack
    if samples is None and deadline is None:
        raise ValueError("roadmap_path needs a sample budget or a deadline")
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    c_min = math.hypot(*(g - s))
    xmin, ymin, xmax, ymax = area
    c_area = max(math.hypot(*(s - corner)) + math.hypot(*(g - corner))
                 for corner in ((xmin, ymin), (xmin, ymax), (xmax, ymin), (xmax, ymax)))
    max_nodes = math.inf if memory_limit is None else \
        max(int(memory_limit // (NODE_BYTES * neighbours)), 2)
    best, best_len = None, math.inf
    kept = np.empty((0, 2))  # earlier batches' free samples
    drawn, batches, size = 0, 0, 0
    history: list[tuple[float, float, float]] = []
    widen = slack

    def late():
        return deadline is not None and time.perf_counter() > deadline

    while not late() and (samples is None or drawn < samples):
        c = best_len if best is not None else c_min * (1.0 + widen)
        want = batch if samples is None else min(batch, samples - drawn)
        want = int(min(want, max_nodes - len(kept) - (0 if best is None else len(best))))
        if want < 1:
            break
        new = ellipse_points(s, g, min(c, c_area), area, want, rng)
        if not len(new):  # the ellipse and the area (almost) miss each other
            break
        drawn += len(new)
        new = new[~obstacles.contains(new)] if len(new) else new
        if late():
            break
        batches += 1
        if len(kept):
            inside = np.hypot(*(kept - s).T) + np.hypot(*(kept - g).T) <= c
            kept = kept[inside]
        kept = np.concatenate([kept, new])
        chain = np.empty((0, 2)) if best is None else best[1:-1]
        points = np.concatenate([s[None], g[None], kept, chain])
        m = len(points)
        size = m
        ea, eb = _knn_edges(points, neighbours)
        free = _free(obstacles, points[ea], points[eb], late)
        ea, eb = ea[free], eb[free]
        if best is not None:  # the incumbent's own edges (collision-free)
            ids = np.concatenate([[0], np.arange(m - len(chain), m), [1]])
            ea, eb = _unique_edges(np.concatenate([ea, ids[:-1]]),
                                   np.concatenate([eb, ids[1:]]), m)
        dist, pred = _dijkstra(points, ea, eb, m)
        if not np.isfinite(dist[1]):
            if best is None and c < c_area:
                widen *= WIDEN
            history.append((drawn, best_len, time.perf_counter() - t0))
            continue
        for _ in range(rounds):
            if late():
                break
            ea, eb, added = _straighten(points, ea, eb, dist, pred, obstacles, levels, late)
            if not added:
                break
            dist, pred = _dijkstra(points, ea, eb, m)
        path = [1]
        while path[-1] != 0:
            path.append(int(pred[path[-1]]))
        way = points[path[::-1]]
        if shorten is not None:
            way = shorten(way, deadline)
        length = path_length(way)
        if length < best_len:
            best, best_len = _dedupe(way), length
        history.append((drawn, best_len, time.perf_counter() - t0))
    elapsed = time.perf_counter() - t0
    hist = np.array(history) if history else np.empty((0, 3))
    if best is None:
        return PlanResult(False, f"the roadmap found no path ({drawn} samples in {batches} "
                          f"batches, {elapsed:.2f} s)", "roadmap", np.empty((0, 2)),
                          samples=drawn, tree_size=size, planning_time=elapsed, history=hist)
    return PlanResult(True, f"path found by the roadmap ({drawn} samples in {batches} "
                      f"batches)", "roadmap", best, best_len, best_len, samples=drawn,
                      tree_size=size, planning_time=elapsed, history=hist)


def _knn_edges(points, k):
    """Each point's edges to its ``k`` nearest others, undirected, without repeats."""
    from scipy.spatial import cKDTree

    m = len(points)
    k = min(k, m - 1)
    if k < 1:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    _, near = cKDTree(points).query(points, k + 1)
    return _unique_edges(np.repeat(np.arange(m), k), near[:, 1:].ravel(), m)


def _dedupe(way):
    """The path without repeated consecutive vertices (a zero-length edge): of each run of
    equal vertices the last is kept (the same coordinates, so the ends stay the ends)."""
    keep = np.ones(len(way), dtype=bool)
    keep[:-1] = (np.diff(way, axis=0) != 0).any(axis=1)
    return way[keep]
