"""RRT*, informed RRT* and RRT-Connect in the plane among any obstacles (through the
:class:`~..obstacles.base.Obstacles` interface; shortcutting is :mod:`.shortcut`, the informed
samplers :mod:`.informed`).

RRT* (Karaman & Frazzoli 2011): each sample is steered from its nearest tree node by at most
``steer`` metres, joined to the cheapest collision-free neighbour within the shrinking radius
``r_n = min(steer, gamma sqrt(log n / n))``, and the neighbours are rewired through it when
that is cheaper. Informed RRT* (Gammell et al. 2014) samples, once a path of cost ``c`` exists,
only the ellipse of points that could lie on a shorter one. Sampling is uniform over the
planning area, or Gaussian about the start-goal line (the paper's choice; our reading of its
reference: uniform along the line, normal across it).

With ``informed`` and no ``initial_path``, a first-path phase finds the first incumbent
(informed sampling starts in its ellipse). By default it is the informed batch roadmap
(:mod:`.roadmap`): batches of samples of a narrow ellipse, widened until a path exists, then
of the incumbent's ellipse, joined to their nearest neighbours, tested all at once and
searched with Dijkstra's algorithm, their paths straightened and shortened. In wind, or with
``first_path="connect"``, it is bidirectional: RRT-Connect (Kuffner & LaValle 2000) grows a
tree from each end, each extension of one followed by a greedy "connect" of the other toward
the new node, in a few runs within :data:`CONNECT_SHARE` of the budget; the shortest of their
paths, shortened, is the first incumbent. One tree from the start alone often finds no path
in time across a large dense city.

Edge costs are a function of the edge (``edge_cost(a, b)``), DOC in USD by default through
the cruise solver; the informed ellipse needs a cost per metre that bounds every edge's cost
from below (``edge_cost.per_metre``).

Budgets: a time budget covers the whole call (index, sampling, shortcutting), with every
phase checking the one deadline (shortcutting after each vertex), samples first; a memory
limit bounds the tree (refused up front without a time budget, a full tree stops sampling
with one).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..costs import LengthCost
from ..obstacles.base import Obstacles
from ..paths import path_length
from ..result import PlanResult, PlanStatus
from .informed import ellipse_sample
from .roadmap import roadmap_path
from .shortcut import shortcut


def _line_frame(start, goal, sigma):
    """Gaussian sampling's frame: the start-goal vector, its unit normal, and the standard
    deviation across it [m] (0.15 of the length by default)."""
    axis = goal - start
    length = math.hypot(*axis)
    u = axis / length
    return axis, np.array([-u[1], u[0]]), sigma if sigma is not None else 0.15 * length


def _sampler(kind, start, goal, area, rng, sigma):
    xmin, ymin, xmax, ymax = area
    if kind == "uniform":
        def draw_uniform():
            return np.array([rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)])
        return draw_uniform
    if kind != "gaussian":
        raise ValueError(f"sampling must be 'gaussian' or 'uniform', not {kind!r}")
    axis, n, sd = _line_frame(start, goal, sigma)

    def draw():
        for _ in range(100):
            p = start + rng.uniform(-0.05, 1.05) * axis + rng.normal(0.0, sd) * n
            if xmin <= p[0] <= xmax and ymin <= p[1] <= ymax:
                return p
        return np.array([rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)])
    return draw


def _batch_sampler(kind, start, goal, area, rng, sigma):
    """:func:`_sampler`'s distribution, ``k`` samples a call (shape (k, 2))."""
    lo, hi = np.array(area[:2], dtype=float), np.array(area[2:], dtype=float)
    if kind == "uniform":
        return lambda k: rng.uniform(lo, hi, (k, 2))
    if kind != "gaussian":
        raise ValueError(f"sampling must be 'gaussian' or 'uniform', not {kind!r}")
    axis, n, sd = _line_frame(start, goal, sigma)

    def draw(k):
        out = np.empty((k, 2))
        todo = np.arange(k)
        for _ in range(100):
            m = len(todo)
            p = start + rng.uniform(-0.05, 1.05, m)[:, None] * axis \
                + rng.normal(0.0, sd, m)[:, None] * n
            inside = ((p >= lo) & (p <= hi)).all(axis=1)
            out[todo[inside]] = p[inside]
            todo = todo[~inside]
            if not todo.size:
                return out
        out[todo] = rng.uniform(lo, hi, (len(todo), 2))
        return out
    return draw


def default_steer(obstacles: Obstacles, area) -> float:
    """The default longest edge [m]: a tenth of the area's diagonal, or twice the mean free
    path among the obstacles (area over number times mean width) if shorter (edges much
    longer than the free path are mostly blocked)."""
    xmin, ymin, xmax, ymax = area
    diag = math.hypot(xmax - xmin, ymax - ymin)
    area_m2 = (xmax - xmin) * (ymax - ymin)
    width = float(obstacles.widths().mean()) if len(obstacles) else 0.0
    free_path = area_m2 / (len(obstacles) * width) if width > 0 else math.inf
    return min(diag / 10.0, 2.0 * free_path)


class _GrowingTree:
    """A tree of RRT-Connect: nodes in arrays grown by doubling, each with its parent and its
    length along the tree from the root, and nearest-node queries through a k-d tree on the
    older nodes plus a vectorized scan of the newer ones (the k-d tree is rebuilt once they
    exceed a quarter of it)."""

    def __init__(self, root):
        self.nodes = np.empty((1024, 2))
        self.parent = np.full(1024, -1, dtype=np.int64)
        self.length = np.zeros(1024)
        self.nodes[0], self.n = root, 1
        self.kd = None
        self.built = 0  # nodes in the k-d tree

    def _append(self, points, parents, lengths) -> np.ndarray:
        k, n = len(points), self.n
        while n + k > len(self.nodes):
            self.nodes = np.concatenate([self.nodes, np.empty_like(self.nodes)])
            self.parent = np.concatenate([self.parent, np.full(len(self.parent), -1,
                                                               dtype=np.int64)])
            self.length = np.concatenate([self.length, np.zeros(len(self.length))])
        self.nodes[n:n + k], self.parent[n:n + k], self.length[n:n + k] = \
            points, parents, lengths
        self.n = n + k
        if self.n - self.built > max(CONNECT_SCAN, self.built // 4):
            from scipy.spatial import cKDTree

            self.kd, self.built = cKDTree(self.nodes[:self.n]), self.n
        return np.arange(n, n + k)

    def add(self, points, parents) -> np.ndarray:
        """Append ``points``, each a child of the node in ``parents``; their ids."""
        edge = np.hypot(*(points - self.nodes[parents]).T)
        return self._append(points, parents, self.length[parents] + edge)

    def add_chain(self, points, first_parent: int) -> int:
        """Append ``points`` as a chain hanging from node ``first_parent``; the last's id."""
        n = self.n
        prev = np.concatenate([self.nodes[first_parent][None, :], points[:-1]])
        lengths = self.length[first_parent] + np.cumsum(np.hypot(*(points - prev).T))
        parents = np.arange(n - 1, n + len(points) - 1)
        parents[0] = first_parent
        return int(self._append(points, parents, lengths)[-1])

    def nearest(self, points) -> tuple[np.ndarray, np.ndarray]:
        """The node nearest each of ``points`` (shape (m, 2)) and its distance [m]."""
        m = len(points)
        best = np.zeros(m, dtype=np.int64)
        best_d = np.full(m, np.inf)
        if self.kd is not None:
            best_d, best = self.kd.query(points)
        if self.n > self.built:
            tail = self.nodes[self.built:self.n]
            dx = points[:, 0, None] - tail[None, :, 0]
            dy = points[:, 1, None] - tail[None, :, 1]
            d2 = dx * dx + dy * dy
            j = np.argmin(d2, axis=1)
            dj = np.sqrt(d2[np.arange(m), j])
            closer = dj < best_d  # ties to the older node
            best = np.where(closer, self.built + j, best)
            best_d = np.where(closer, dj, best_d)
        return np.asarray(best, dtype=np.int64), np.asarray(best_d, dtype=float)

    def chain(self, node: int) -> np.ndarray:
        """The nodes from ``node`` up to the root."""
        out = []
        while node >= 0:
            out.append(node)
            node = int(self.parent[node])
        return self.nodes[out]


def _connect_search(s, g, index, draw, *, step, samples, t0, deadline, max_nodes, batch):
    """RRT-Connect (Kuffner & LaValle 2000, the EXTEND / CONNECT form): one tree is extended
    by at most ``step`` toward each sample, the other is connected toward each new node
    (extended ``step`` at a time until it reaches it or is blocked), and the trees swap roles.

    Samples come ``batch`` at a time, so that their extensions, and then the steps of their
    connects, are tested together (one call of ``index.segments_collide`` each; the nodes a
    batch adds serve the next one); the search stops after the first batch in which the trees
    connect, with the shortest of its connections.

    Returns the path (start first, or None), the samples drawn, the nodes of both trees, and
    the history rows ``(samples, best length, elapsed since t0)`` after each batch.
    """
    trees = [_GrowingTree(s), _GrowingTree(g)]
    history = []
    a = 0  # the tree extended toward the samples (0: the start's)
    drawn = 0
    # (length, (node in the start's tree, node in the goal's)) of the shortest connection
    best: tuple[float, tuple[int, int] | None] = (math.inf, None)
    while best[1] is None and drawn < samples and trees[0].n + trees[1].n < max_nodes:
        if time.perf_counter() > deadline:
            break
        k = min(batch, samples - drawn)
        drawn += k
        ta, tb = trees[a], trees[1 - a]
        x_rand = draw(k)
        near, d = ta.nearest(x_rand)
        q = ta.nodes[near]
        far = d > step
        x_new = np.where(far[:, None], q + (x_rand - q) * (step / np.where(far, d, 1.0))[:, None],
                         x_rand)
        ok = d > 0.0
        ok[ok] = ~index.segments_collide(q[ok], x_new[ok])
        if ok.any():
            new = ta.add(x_new[ok], near[ok])
            for j, last in _connect(tb, x_new[ok], index, step):
                pair = (int(new[j]), last) if a == 0 else (last, int(new[j]))
                total = trees[0].length[pair[0]] + trees[1].length[pair[1]]
                if total < best[0]:
                    best = (total, pair)
        history.append((drawn, best[0], time.perf_counter() - t0))
        a = 1 - a
    n_nodes = trees[0].n + trees[1].n
    if best[1] is None:
        return None, drawn, n_nodes, history
    u, v = best[1]
    path = np.concatenate([trees[0].chain(u)[::-1], trees[1].chain(v)[1:]])
    return path, drawn, n_nodes, history


def _connect(tree, targets, index, step):
    """Extend ``tree`` toward each of ``targets`` by steps of at most ``step`` [m] until it
    reaches it or is blocked, all targets together (the steps of each in batches that double
    while they are free): the (target, node there) pairs reached."""
    node, d = tree.nearest(targets)
    origin = tree.nodes[node]
    reached = [(int(j), int(node[j])) for j in np.nonzero(d == 0.0)[0]]  # already there
    live = np.nonzero(d > 0.0)[0]
    steps = CONNECT_BATCH
    while live.size:
        dl = d[live]
        m = np.minimum(np.ceil(dl / step).astype(np.int64), steps)  # steps tested now
        owner = np.repeat(np.arange(live.size), m)
        first = np.cumsum(m) - m
        i = np.arange(int(m.sum())) - first[owner] + 1
        t = np.minimum(i * step / dl[owner], 1.0)
        tgt, org = targets[live[owner]], origin[live[owner]]
        ends = org + t[:, None] * (tgt - org)
        ends[t == 1.0] = tgt[t == 1.0]  # the trees meet exactly there
        starts = np.concatenate([org[:1], ends[:-1]])
        starts[first] = org[first]
        hit = index.segments_collide(starts, ends)
        # The free steps of each target: those before its first blocked one.
        free = m.copy()
        hits = np.nonzero(hit)[0]
        if hits.size:
            own = owner[hits]
            at = np.unique(own, return_index=True)[1]
            free[own[at]] = i[hits[at]] - 1
        cont = []
        for r in range(live.size):
            f, lo = int(free[r]), int(first[r])
            if f:
                node[live[r]] = tree.add_chain(ends[lo:lo + f], int(node[live[r]]))
            if f == m[r]:
                if t[lo + f - 1] == 1.0:
                    reached.append((int(live[r]), int(node[live[r]])))
                else:
                    cont.append(r)
        live = live[cont]
        if live.size:
            origin[live] = tree.nodes[node[live]]
            d[live] = np.hypot(*(targets[live] - origin[live]).T)
            there = d[live] == 0.0  # a step short of the target by rounding only
            reached.extend((int(j), int(node[j])) for j in live[there])
            live = live[~there]
        steps *= 2
    return reached


def rrt_connect(start, goal, obstacles: Obstacles, area, *, samples: int = 1000,
                rng: np.random.Generator | None = None, sampling: str = "gaussian",
                steer: float | None = None, sigma: float | None = None,
                time_limit: float | None = None, memory_limit: float | None = None,
                index=None) -> PlanResult:
    """RRT-Connect (Kuffner & LaValle 2000) from ``start`` to ``goal`` among ``obstacles``:
    a feasible path, fast, with no claim to be short (the first-path phase of informed
    :func:`rrt_star`).

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every obstacle.
    obstacles : Obstacles
        Restricted airspace (disks or polygons).
    area : (xmin, ymin, xmax, ymax)
        Planning area for the samples [m].
    samples : int
        Sample budget (each sample: one extension and one connect).
    rng : numpy.random.Generator
        Source of randomness (seeded by the caller, for reproducible plans).
    sampling : {"gaussian", "uniform"}
        As in :func:`rrt_star`.
    steer : float, optional
        Step of the extensions and connects [m]; :func:`default_steer` by default.
    sigma : float, optional
        Standard deviation of Gaussian sampling across the line [m] (see :func:`rrt_star`).
    time_limit : float, optional
        Wall-time budget of the search [s].
    memory_limit : float, optional
        Bytes the two trees may take (:data:`NODE_BYTES` a node).
    index : optional
        ``obstacles.spatial_index()``, if the caller has built it.

    Returns
    -------
    PlanResult
        ``planner`` "rrt_connect"; ``waypoints`` the trees' path, not shortened; ``samples``
        those drawn until the trees connected; ``tree_size`` the nodes of both trees;
        ``history`` a row after each batch of :data:`CONNECT_SAMPLES` samples.
    """
    t0 = time.perf_counter()
    if samples < 1:
        raise ValueError("samples must be at least 1")
    rng = rng if rng is not None else np.random.default_rng()
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    step = float(steer) if steer is not None else default_steer(obstacles, area)
    if not step > 0:
        raise ValueError("steer must be positive")
    index = index if index is not None else obstacles.spatial_index()
    draw = _batch_sampler(sampling, s, g, area, rng, sigma)
    max_nodes = math.inf if memory_limit is None else max(int(memory_limit // NODE_BYTES), 2)
    deadline = math.inf if time_limit is None else t0 + time_limit
    path, drawn, nodes, history = _connect_search(
        s, g, index, draw, step=step, samples=samples, t0=t0, deadline=deadline,
        max_nodes=max_nodes, batch=CONNECT_SAMPLES)
    elapsed = time.perf_counter() - t0
    history = np.array(history) if history else np.empty((0, 3))
    if path is None:
        return PlanResult(False, f"RRT-Connect found no path within the budget ({drawn} "
                          f"samples, {elapsed:.2f} s)", "rrt_connect", np.empty((0, 2)),
                          samples=drawn, tree_size=nodes, planning_time=elapsed,
                          history=history)
    length = path_length(path)
    return PlanResult(True, f"path found by RRT-Connect ({drawn} samples, {nodes} tree "
                      "nodes)", "rrt_connect", path, length,
                      length, samples=drawn, tree_size=nodes, planning_time=elapsed,
                      history=history)


#: Share of a time budget kept for the final shortcut (with ``do_shortcut``).
SHORTCUT_SHARE = 0.15
#: With a time budget, shortening new best paths during sampling may take at most this share
#: of the time spent so far (the samples come first).
INCUMBENT_SHARE = 0.2
#: Neighbours tested at once when looking for a new node's parent (cheapest first).
PARENT_BATCH = 4
#: Memory of one tree node (coordinates, parent, cost, its list of children) [bytes].
NODE_BYTES = 160
#: Share of the time budget in which informed RRT* without an initial path runs RRT-Connect
#: for a first one (without a time budget: this share of the samples, on top of the tree's).
CONNECT_SHARE = 0.4
#: Share of the time budget in which informed RRT* without an initial path runs the informed
#: batch roadmap for a first one, shortening included (``first_path="roadmap"``).
ROADMAP_SHARE = 0.7
#: RRT-Connect runs at most in that share (each from scratch, the shortest path kept).
CONNECT_RUNS = 3
#: Samples of the first RRT-Connect run at most; each next run may take twice as many (a run
#: that is slow to connect is dropped for a fresh one: the samples it takes vary widely).
CONNECT_CAP = 512
#: Share of the time budget that shortening that path may take after the search.
FIRST_SHORTCUT_SHARE = 0.2
#: RRT-Connect's step, as a share of RRT*'s ``steer``.
CONNECT_STEP = 0.25
#: Samples of RRT-Connect drawn and tested at once.
CONNECT_SAMPLES = 32
#: Steps of an RRT-Connect connect tested together at first (the batch doubles after each).
CONNECT_BATCH = 1
#: Newest nodes of an RRT-Connect tree scanned outside its k-d tree, at least.
CONNECT_SCAN = 256


def _measure(w, aware, per_metre) -> float:
    """What a path costs for comparing paths: its length (times the cost per metre) where
    the cost is proportional to length (``aware`` None), else its cost (in wind, where
    shortening must not undo a detour that pays)."""
    if aware is None:
        return path_length(w) * (per_metre or 1.0)
    return float(np.sum(aware(w[:-1], w[1:])))


def _best_goal(goal_links: dict[int, float], cost) -> tuple[int | None, float]:
    """The tree node whose path to the goal is cheapest, and that path's cost; ``(None,
    inf)`` before any node links to the goal."""
    if not goal_links:
        return None, math.inf
    ids = np.fromiter(goal_links.keys(), dtype=np.int64)
    tot = cost[ids] + np.fromiter(goal_links.values(), dtype=float)
    k = int(np.argmin(tot))
    return int(ids[k]), float(tot[k])


def _tree_path(node: int, nodes, parent, g):
    """The waypoints from the root through the tree to ``node``, then the goal ``g``."""
    out = [g]
    while node >= 0:
        out.append(nodes[node])
        node = int(parent[node])
    return np.array(out[::-1])


def _first_path(s, g, obstacles: Obstacles, area, rng, samples: int, time_limit, t0: float,
                first_path: str, aware, per_metre, sampling: str, steer: float, sigma,
                memory_limit, index):
    """Informed RRT*'s first path, before the tree samples its ellipse: by the informed batch
    roadmap (``first_path`` "roadmap", for costs proportional to length) or by RRT-Connect,
    each in its share of the budgets (see :func:`rrt_star`). Returns ``(initial_path,
    first_samples, first_note, first_found)``: the path (shortened) or None, the samples it
    took, the note for the result's message, and whether a path was found."""
    initial_path = None
    first_samples = 0
    first_note = ""
    first_found = False
    if first_path == "roadmap" and aware is None and per_metre is not None:
        # The informed batch roadmap finds the first path (shortened) in a share of the budget.
        phase_end = None if time_limit is None else t0 + ROADMAP_SHARE * time_limit
        run = roadmap_path(s, g, obstacles, area, rng=rng, deadline=phase_end,
                           samples=math.ceil(CONNECT_SHARE * samples),
                           shorten=lambda w, until: shortcut(w, obstacles, deadline=until),
                           memory_limit=memory_limit)
        first_samples = run.samples
        if run.success:
            initial_path = run.waypoints
            first_found = True
            first_note = (f"; first path by the informed roadmap ({run.samples} samples in "
                          f"{len(run.history)} batches)")
        else:
            first_note = f"; the informed roadmap found no first path in {run.samples} samples"
    else:
        # Informed RRT* needs a first path: RRT-Connect finds one in a share of the budget, and
        # it is shortened in another (the tree then samples its ellipse).
        share = math.ceil(CONNECT_SHARE * samples)
        phase_end = None if time_limit is None else t0 + CONNECT_SHARE * time_limit
        best, found, runs = None, 0, 0
        while first_samples < share and runs < CONNECT_RUNS:
            left = None if phase_end is None else phase_end - time.perf_counter()
            if left is not None and left <= 0:
                break
            run = rrt_connect(s, g, obstacles, area, rng=rng, sampling=sampling,
                              samples=min(share - first_samples, CONNECT_CAP << runs),
                              steer=CONNECT_STEP * steer, sigma=sigma, time_limit=left,
                              memory_limit=memory_limit, index=index)
            runs += 1
            if run.success and best is None:
                found = first_samples + run.samples
            if run.success and (best is None or run.length < best.length):
                best = run
            first_samples += run.samples
        if best is not None:
            until = None if time_limit is None else \
                time.perf_counter() + FIRST_SHORTCUT_SHARE * time_limit
            initial_path = shortcut(best.waypoints, obstacles, edge_cost=aware,
                                    deadline=until)
            first_found = True
            first_note = (f"; first path by RRT-Connect after {found} samples (the shortest "
                          f"of {runs} runs)")
        else:
            first_note = f"; RRT-Connect found no first path in {first_samples} samples"
    return initial_path, first_samples, first_note, first_found


def rrt_star(start, goal, obstacles: Obstacles, area, *, samples: int = 1000,
             rng: np.random.Generator | None = None, sampling: str = "gaussian",
             informed: bool = False, steer: float | None = None, rewire_factor: float = 1.1,
             sigma: float | None = None, goal_bias: float = 0.05,
             time_limit: float | None = None, do_shortcut: bool = False, edge_cost=None,
             batch: int = 25, progress=None, shortcut_candidates: int = 4,
             memory_limit: float | None = None, initial_path=None,
             first_path: str = "roadmap") -> PlanResult:
    """RRT* (or informed RRT*) from ``start`` to ``goal`` among ``obstacles``.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every obstacle.
    obstacles : Obstacles
        Restricted airspace (blocking disks).
    area : (xmin, ymin, xmax, ymax)
        Planning area for the samples [m].
    samples : int
        Sample budget of the tree (informed, the RRT-Connect phase may draw 40 % more).
    rng : numpy.random.Generator
        Source of randomness (seeded by the caller, for reproducible plans).
    sampling : {"gaussian", "uniform"}
        Sampling before a path exists (informed) or throughout (plain RRT*).
    informed : bool
        Sample only the improving ellipse once a path exists. Without an ``initial_path``
        (and with obstacles), the first path comes from the informed batch roadmap (see
        ``first_path``) or from RRT-Connect (:func:`rrt_connect`, up to :data:`CONNECT_RUNS`
        runs in :data:`CONNECT_SHARE` of the time and sample budgets, the shortest kept,
        shortened in at most :data:`FIRST_SHORTCUT_SHARE` of the time), and used as an
        ``initial_path``; its samples come on top of ``samples`` (at most 40 % more without
        a time budget) and count in the result's.
    steer : float, optional
        Longest new edge [m]; by default a tenth of the area's diagonal or the mean free path
        among the obstacles (area over number times mean width) twice, whichever is shorter.
    rewire_factor : float
        Multiplier of the RRT* radius constant ``gamma`` (above 1 for asymptotic optimality).
    sigma : float, optional
        Standard deviation of Gaussian sampling across the line [m]; 0.15 of its length
        by default.
    goal_bias : float
        Probability of sampling the goal itself.
    time_limit : float, optional
        Wall-time budget [s] of the whole call (index, sampling and shortcutting); planning
        stops at the sample or time budget, whichever is first. With ``do_shortcut`` the last
        15 % is kept for shortening the best paths, and shortening new best paths while
        sampling (informed) may take at most a fifth of the time so far. Informed, the
        roadmap's first path takes at most 70 % of it, shortening included (RRT-Connect's
        40 %, and its shortening 20 %). On a large city of disks the compiled segment test
        is loaded before the clock starts (start-up: numba's import, about half a second in
        a fresh process).
    do_shortcut : bool
        Shorten the final path (and, when informed, each new best path).
    edge_cost : EdgeCost, optional
        ``edge_cost(a, b)`` for arrays of points (:class:`~..costs.EdgeCost`); lengths by
        default.
    batch : int
        Samples between entries of ``history`` and ``progress`` calls.
    progress : callable, optional
        ``progress(samples_done, samples)``.
    shortcut_candidates : int
        With shortcutting, how many of the cheapest tree paths to the goal are shortened.
    memory_limit : float, optional
        Bytes the tree may take: without a time budget a sample budget that would need more
        is refused (``success`` False, with the reason); with one the tree stops growing there.
    initial_path : array_like, shape (k, 2), optional
        A collision-free path to start from (the first incumbent: informed sampling starts in
        its ellipse, and the result is never worse than it). It replaces the first-path
        phase.
    first_path : {"roadmap", "connect"}
        Informed, without an ``initial_path``: where the first path comes from. "roadmap"
        (for costs proportional to length; in wind RRT-Connect runs): the informed batch
        roadmap (:func:`~docopt_cli.planning.sampling.roadmap.roadmap_path`) in
        :data:`ROADMAP_SHARE` of the time budget and :data:`CONNECT_SHARE` of the samples,
        whichever ends first, its paths shortened. "connect": RRT-Connect.

    Returns
    -------
    PlanResult
    """
    if informed and initial_path is None and first_path == "roadmap" and (
            edge_cost is None or edge_cost.proportional):
        obstacles.preload()  # start-up: before the clock
    t0 = time.perf_counter()
    if samples < 1:
        raise ValueError("samples must be at least 1")
    name = "informed_rrt_star" if informed else "rrt_star"
    max_nodes = samples + 1
    if memory_limit is not None:
        fits = int(memory_limit // NODE_BYTES)
        if samples + 1 > fits:
            if time_limit is None:
                return PlanResult(False, f"{name} with {samples:,} samples would need about "
                                  f"{(samples + 1) * NODE_BYTES / 1e9:.2f} GB for its tree, more "
                                  f"than planner.memory_limit ({memory_limit / 1e9:.2f} GB): "
                                  "lower planner.samples or set a time_limit", name,
                                  np.empty((0, 2)), planning_time=time.perf_counter() - t0,
                                  status=PlanStatus.MEMORY_LIMIT)
            max_nodes = max(fits, 2)
    rng = rng if rng is not None else np.random.default_rng()
    cost_fn = edge_cost if edge_cost is not None else LengthCost()
    per_metre = cost_fn.per_metre
    # Paths are compared by length where the cost is proportional to it, else by cost (in
    # wind, where shortening must not undo a detour that pays).
    aware = None if cost_fn.proportional else cost_fn
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    xmin, ymin, xmax, ymax = area
    steer = float(steer) if steer is not None else default_steer(obstacles, area)
    gamma = rewire_factor * 2.0 * math.sqrt(1.5) * math.sqrt((xmax - xmin) * (ymax - ymin)
                                                            / math.pi)
    index = obstacles.spatial_index()
    draw = _sampler(sampling, s, g, area, rng, sigma)

    cap = min(samples, 4096) + 2  # grown by doubling
    nodes = np.empty((cap, 2))
    parent = np.full(cap, -1, dtype=np.int64)
    cost = np.full(cap, np.inf)
    children: list[list[int]] = [[]]
    nodes[0], cost[0], n = s, 0.0, 1
    goal_links: dict[int, float] = {}  # node -> cost of its edge to the goal
    history = []
    incumbent = None  # best shortcut path (informed + shortcut), or the initial path
    incumbent_len = math.inf
    # With a time budget, the end of the first-path phase and of the sampling.
    deadline = sampling_end = math.inf
    if time_limit is not None:
        deadline = t0 + time_limit
        sampling_end = deadline - (SHORTCUT_SHARE * time_limit if do_shortcut else 0.0)
    first_samples = 0  # samples of the first-path phase
    first_note = ""
    first_found = False  # the first-path phase found the initial path
    if first_path not in ("roadmap", "connect"):
        raise ValueError(f"unknown first_path {first_path!r}: 'roadmap' or 'connect'")
    if informed and initial_path is None and len(obstacles):
        initial_path, first_samples, first_note, first_found = _first_path(
            s, g, obstacles, area, rng, samples, time_limit, t0, first_path, aware, per_metre,
            sampling, steer, sigma, memory_limit, index)
    if initial_path is not None:
        incumbent = np.asarray(initial_path, dtype=float)
        incumbent_len = _measure(incumbent, aware, per_metre)
        if not math.isfinite(incumbent_len):  # it cannot be flown (against the wind)
            incumbent, incumbent_len = None, math.inf
            if first_found:
                first_note += " (it cannot be flown: not kept)"
    no_headway = 0  # edges that cannot be flown (no airspeed makes headway against the wind)
    best_seen = math.inf

    incumbent_time = 0.0  # spent shortening new best paths while sampling
    full = False
    drawn = 0
    if first_samples:
        history.append((first_samples, incumbent_len, time.perf_counter() - t0))
    for drawn in range(1, samples + 1):
        if time.perf_counter() > sampling_end:
            # The time kept for shortening is of no use without a path: sample on then.
            if goal_links or incumbent is not None or time.perf_counter() > deadline:
                drawn -= 1
                break
        if n >= max_nodes:
            full = True
            drawn -= 1
            break
        c_best = min(best_seen, incumbent_len)
        if informed and c_best < math.inf and per_metre is not None:
            x_rand = ellipse_sample(s, g, c_best / per_metre, area, rng)
            if x_rand is None:
                continue
        elif rng.uniform() < goal_bias:
            x_rand = g
        else:
            x_rand = draw()
        d2 = ((nodes[:n] - x_rand) ** 2).sum(axis=1)
        near_i = int(np.argmin(d2))
        d = math.sqrt(d2[near_i])
        x_new = x_rand if d <= steer else nodes[near_i] + (x_rand - nodes[near_i]) * (steer / d)
        if not index.point_free(x_new):
            continue
        radius = min(steer, gamma * math.sqrt(math.log(n + 1) / (n + 1)))
        d2n = ((nodes[:n] - x_new) ** 2).sum(axis=1)
        nbr = np.nonzero(d2n <= radius * radius)[0]
        if near_i not in nbr:
            nbr = np.append(nbr, near_i)
        # The parent: the cheapest collision-free neighbour. Testing the neighbours in order
        # of cost, a few at a time, finds it with fewer collision tests (the same parent, ties
        # to the earlier neighbour as argmin breaks them).
        to_new = cost_fn(nodes[nbr], x_new)
        total = cost[nbr] + to_new
        order = np.argsort(total, kind="stable")
        if not np.isfinite(total).all():  # no edge against a wind it cannot beat
            no_headway += int(np.isinf(to_new).sum())
            order = order[np.isfinite(total[order])]
        status = np.zeros(len(nbr), dtype=np.int8)  # 0 untested, 1 free, 2 blocked
        pick = -1
        for b0 in range(0, len(order), PARENT_BATCH):
            part = order[b0:b0 + PARENT_BATCH]
            hit = index.segments_from_collide(x_new, nodes[nbr[part]],
                                              math.sqrt(d2n[nbr[part]].max()))
            status[part] = np.where(hit, 2, 1)
            if not hit.all():
                pick = int(part[int(np.argmin(hit))])
                break
        if pick < 0:
            continue
        if n == cap:
            cap *= 2
            nodes = np.concatenate([nodes, np.empty_like(nodes)])
            parent = np.concatenate([parent, np.full(len(parent), -1, dtype=np.int64)])
            cost = np.concatenate([cost, np.full(len(cost), np.inf)])
        children.append([])
        new = n
        nodes[new], parent[new], cost[new] = x_new, nbr[pick], total[pick]
        children[int(nbr[pick])].append(new)
        n += 1
        # Rewire the neighbours through the new node (only those it would improve need a
        # collision test).
        from_new = cost_fn(np.broadcast_to(x_new, nodes[nbr].shape), nodes[nbr])
        better = (cost[new] + from_new < cost[nbr] - 1e-12) & (status != 2)
        untested = np.nonzero(better & (status == 0))[0]
        if untested.size:
            hit = index.segments_from_collide(x_new, nodes[nbr[untested]],
                                              math.sqrt(d2n[nbr[untested]].max()))
            status[untested] = np.where(hit, 2, 1)
            better &= status != 2
        for j, c_new in zip(nbr[better], (cost[new] + from_new)[better]):
            j = int(j)
            if j == parent[new]:
                continue
            delta = c_new - cost[j]
            children[int(parent[j])].remove(j)
            parent[j] = new
            children[new].append(j)
            stack = [j]
            while stack:
                q = stack.pop()
                cost[q] += delta
                stack.extend(children[q])
        # Link to the goal.
        dg = math.hypot(*(g - x_new))
        if dg <= steer and not index.segments_from_collide(x_new, g[None, :], dg)[0]:
            link = float(cost_fn(x_new, g))
            if math.isfinite(link):
                goal_links[new] = link
            else:
                no_headway += 1
        if goal_links:
            node, c = _best_goal(goal_links, cost)
            if c < best_seen - 1e-9 * c:
                best_seen = c
                now = time.perf_counter()
                # With a time budget, shortening while sampling is capped (samples first).
                may = time_limit is None or incumbent_time <= INCUMBENT_SHARE * (now - t0)
                if informed and do_shortcut and per_metre is not None and may:
                    assert node is not None  # goal_links is not empty
                    sc = shortcut(_tree_path(node, nodes, parent, g), obstacles, rounds=2,
                                  subdivide_rounds=0,
                                  deadline=None if time_limit is None else sampling_end,
                                  edge_cost=aware)
                    sc_len = _measure(sc, aware, per_metre)
                    if sc_len < incumbent_len:
                        incumbent, incumbent_len = sc, sc_len
                    incumbent_time += time.perf_counter() - now
        if drawn % batch == 0:
            history.append((first_samples + drawn, min(best_seen, incumbent_len),
                            time.perf_counter() - t0))
            if progress is not None:
                progress(drawn, samples)

    drawn += first_samples
    history.append((drawn, min(best_seen, incumbent_len), time.perf_counter() - t0))
    tree = np.stack([nodes[1:n], nodes[parent[1:n]]], axis=1) if n > 1 else np.empty((0, 2, 2))
    tree_arrays = dict(tree=tree, tree_nodes=nodes[:n].copy(), tree_parent=parent[:n].copy(),
                       tree_cost=cost[:n].copy())
    node, c = _best_goal(goal_links, cost)
    if node is None and incumbent is None:
        closest = float(np.sqrt(((nodes[:n] - g) ** 2).sum(axis=1)).min())
        why = f"; the tree stopped at {max_nodes:,} nodes (planner.memory_limit)" if full \
            else ""
        if no_headway:
            why += (f"; {no_headway:,} edges could not be flown: no airspeed the aircraft may "
                    "fly makes headway against the wind there")
        return PlanResult(False, f"no path found within the budget ({drawn} samples, "
                          f"{time.perf_counter() - t0:.2f} s): the tree came within "
                          f"{closest / 1000:.2f} km of the goal ({math.hypot(*(g - s)) / 1000:.2f}"
                          f" km from the start){why}{first_note}", name, np.empty((0, 2)),
                          samples=drawn, tree_size=n, planning_time=time.perf_counter() - t0,
                          history=np.array(history), **tree_arrays)
    if do_shortcut:
        # Shorten the few best tree paths to the goal (they may lie in different homotopy
        # classes) and the incumbent, and keep the shortest; with a time budget each gets an
        # equal share of what is left.
        candidates = [incumbent] if incumbent is not None else []
        if goal_links:
            ids = np.fromiter(goal_links.keys(), dtype=np.int64)
            tot = cost[ids] + np.fromiter(goal_links.values(), dtype=float)
            for k in ids[np.argsort(tot)[:shortcut_candidates]]:
                candidates.append(_tree_path(int(k), nodes, parent, g))
        short = []
        for k, w in enumerate(candidates):
            until = None
            if time_limit is not None:
                now = time.perf_counter()
                until = now + max(deadline - now, 0.0) / (len(candidates) - k)
            short.append(shortcut(w, obstacles, deadline=until, edge_cost=aware))
        wp = min(short, key=lambda w: _measure(w, aware, per_metre))
    elif node is None:
        assert incumbent is not None
        wp = incumbent
    else:
        wp = _tree_path(node, nodes, parent, g)
        if incumbent is not None and _measure(incumbent, aware, per_metre) < \
                _measure(wp, aware, per_metre):
            wp = incumbent
    total = float(np.sum(cost_fn(wp[:-1], wp[1:])))
    if progress is not None:
        progress(samples, samples)
    return PlanResult(True, f"path found ({drawn} samples, {n} tree nodes){first_note}", name,
                      wp, path_length(wp), total, samples=drawn, tree_size=n,
                      planning_time=time.perf_counter() - t0,
                      history=np.array(history), **tree_arrays)

